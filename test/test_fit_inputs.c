/* `hillwalk fit` says what it took from where: a data file whose joint powers contradict its knee
 * moment (the moment's sign flipped) still fits but warns naming the knee; a file without stride
 * time or speed says which values were used instead; comparison.md names the data set used, never
 * "Winter's" for another one; fit and energetics write report.html.  The data are Winter's own cycle
 * with powers computed as −M·dθ/dt. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/refdata.h"
#include "test/util.h"

static hw_refdata R;

/* Winter's cycle in SI with power columns (stride time T), knee moment times knee_sign; meta line
 * with stride time and speed only when with_meta. */
static int write_data(const char *path, double knee_sign, int with_meta)
{
    char err[256];
    if (hw_refdata_load(&R, "data/reference/winter1991_normal.csv", err, sizeof err)) return -1;
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    const double T = R.stride_time;
    fprintf(f, "#! hillwalk-refdata 1\n#! units angle=rad moment=Nm/kg power=W/kg grf=N/kg\n");
    if (with_meta) fprintf(f, "#! meta stride_time_s=%.6g speed_m_per_s=%.6g\n", T, R.speed);
    fprintf(f, "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment,hip_power,knee_power,"
               "ankle_power,grf_x,grf_y\n");
    double d[3][HW_REF_N];
    for (int j = 0; j < 3; j++) hw_refdata_dpercent(R.v[HW_REF_HIP_ANGLE + j], d[j]);
    for (int i = 0; i < HW_REF_N; i++) {
        fprintf(f, "%d", i);
        for (int j = 0; j < 3; j++) fprintf(f, ",%.9g", R.v[HW_REF_HIP_ANGLE + j][i]);
        for (int j = 0; j < 3; j++) fprintf(f, ",%.9g", (j == 1 ? knee_sign : 1) * R.v[HW_REF_HIP_MOMENT + j][i]);
        for (int j = 0; j < 3; j++) fprintf(f, ",%.9g", -R.v[HW_REF_HIP_MOMENT + j][i] * d[j][i] * 100.0 / T);
        fprintf(f, ",%.9g,%.9g\n", R.v[HW_REF_GRF_X][i], R.v[HW_REF_GRF_Y][i]);
    }
    return fclose(f) ? -1 : 0;
}

static void test_fit_warns_and_names(void **state)
{
    (void)state;
    static char out[32768];
    char dir[64], data[128], cmd[512], path[160];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "fitin"), 0);
    const char *quick = "--ga-pop 8 --ga-gens 1 --local-evals 20";

    /* consistent file: no warning */
    snprintf(data, sizeof data, "%s/ok.csv", dir);
    assert_int_equal(write_data(data, 1, 1), 0);
    snprintf(cmd, sizeof cmd, "fit --data %s %s --out %s/a", data, quick, dir);
    int st = hwt_run(cmd, out, sizeof out);
    if (st) fprintf(stderr, "%s\n", out);
    assert_int_equal(st, 0);
    assert_null(strstr(out, "warning"));
    assert_null(strstr(out, "note: "));

    /* the knee moment's sign flipped: it still fits (exit 0) but says so, naming the knee only */
    snprintf(data, sizeof data, "%s/flip.csv", dir);
    assert_int_equal(write_data(data, -1, 1), 0);
    snprintf(cmd, sizeof cmd, "fit --data %s %s --out %s/b", data, quick, dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
    if (!strstr(out, "warning: ")) fprintf(stderr, "%s\n", out);
    assert_non_null(strstr(out, "hillwalk fit: warning: "));
    assert_non_null(strstr(out, "knee: knee_power contradicts knee_moment"));
    assert_null(strstr(out, "hip: "));
    assert_null(strstr(out, "ankle: "));

    /* no stride time, no speed: which values were used is said */
    snprintf(data, sizeof data, "%s/nometa.csv", dir);
    assert_int_equal(write_data(data, 1, 0), 0);
    snprintf(cmd, sizeof cmd, "fit --data %s %s --out %s/c", data, quick, dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, "gives no stride time"));
    assert_non_null(strstr(out, "using Winter 1991's 1.14 s"));
    assert_non_null(strstr(out, "gives no walking speed"));
    assert_non_null(strstr(out, "using participant 1's"));

    /* comparison.md names this data set (the file: it has no source line), not Winter */
    snprintf(path, sizeof path, "%s/c/comparison.md", dir);
    char *md = hwt_read_file(path, NULL);
    if (md) { /* written when the thesis tables are present (they are in the repository) */
        assert_non_null(strstr(md, "(no source line in the file)"));
        assert_null(strstr(md, "Winter"));
        assert_null(strstr(md, "{ref}"));
        free(md);
    }
    snprintf(path, sizeof path, "%s/a/comparison.md", dir);
    md = hwt_read_file(path, NULL);
    assert_non_null(md);
    assert_null(strstr(md, "Winter"));
    free(md);
    /* fit and energetics write report.html themselves */
    snprintf(path, sizeof path, "%s/a/report.html", dir);
    assert_true(hwt_count_in_file(path, "<img src=\"fig2_6a_knee_moment.svg\"", NULL) == 1);
    snprintf(cmd, sizeof cmd, "energetics --points 5 --samples 200 --out %s/e", dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/e/report.html", dir);
    assert_true(hwt_count_in_file(path, "<img src=\"energetics.svg\"", NULL) == 1);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_warns_and_names),
    };
    return cmocka_run_group_tests_name("fit_inputs", tests, NULL, NULL);
}
