/* The Chapter 3 outputs (report/ch3_out.h) of a walker run folder:
 *  - a 20 s GH2010 walk (`simulate --ch3`): every table, comparison.md and the four figures exist,
 *    the CSVs have their columns, and every model number that summary.json also has equals it;
 *  - the Endo 2012 walker with its start values (it falls at ~1.1 s): the stride tables say "no
 *    complete stride", the COT is over the whole run and still equals summary.json, no gait-cycle
 *    figure is drawn, the state timeline is;
 *  - the per-unit energetics behind Table 3.7: the muscles' metabolic energies summed at the output
 *    times agree with the integrator's metabolic quadrature (independent: the ODE state), and each
 *    clutch's positive work is at least the fall of its stored energy from its largest value;
 *  - Fig. 3-5 from an archive file: the points plotted, and a file without the columns refused
 *    naming its line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "report/ch3_out.h"
#include "test/util.h"

/* summary.json's number under "key" (NaN if absent or null). */
static double json_num(const char *js, const char *key)
{
    char needle[96];
    snprintf(needle, sizeof needle, "\"%s\":", key);
    const char *p = strstr(js, needle);
    if (!p)
        return NAN;
    p += strlen(needle);
    char *e;
    double v = strtod(p, &e);
    return e == p ? (double)NAN : v;
}

/* Column col (0-based) of the CSV row whose first cell is key, as text into out. */
static int csv_cell(const char *csv, const char *key, int col, char *out, size_t n)
{
    char k[96];
    snprintf(k, sizeof k, "\n%s,", key);
    const char *p = strstr(csv, k);
    if (!p)
        return -1;
    p++;
    for (int c = 0; c < col; c++) {
        p = strpbrk(p, ",\n");
        if (!p || *p == '\n')
            return -1;
        p++;
    }
    size_t L = strcspn(p, ",\n");
    snprintf(out, n, "%.*s", (int)L, p);
    return 0;
}

static double csv_num(const char *csv, const char *key, int col)
{
    char cell[128];
    if (csv_cell(csv, key, col, cell, sizeof cell) != 0)
        return -12345.0; /* absent: fails any comparison below */
    return strtod(cell, NULL);
}

static char *read_in(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return hwt_read_file(path, NULL);
}

static void assert_close(double a, double b)
{
    if (!(fabs(a - b) <= 1e-9 * fmax(1.0, fabs(b))))
        fprintf(stderr, "%.12g != %.12g\n", a, b);
    assert_true(fabs(a - b) <= 1e-9 * fmax(1.0, fabs(b)));
}

/* Every table file has the header and one line per row with the same number of cells. */
static void assert_table(const char *dir, const char *base, int rows)
{
    char name[64];
    snprintf(name, sizeof name, "%s.csv", base);
    char *c = read_in(dir, name);
    assert_non_null(c);
    int lines = 0, cells0 = -1;
    for (char *l = c; *l;) {
        char *e = strchr(l, '\n');
        assert_non_null(e); /* every line ends */
        if (*l != '#') {
            int cells = 1;
            for (char *q = l; q < e; q++)
                cells += *q == ',';
            if (cells0 < 0)
                cells0 = cells;
            assert_int_equal(cells, cells0);
            lines++;
        }
        l = e + 1;
    }
    assert_int_equal(lines, rows + 1);
    free(c);
    snprintf(name, sizeof name, "%s.md", base);
    char *m = read_in(dir, name);
    assert_non_null(m);
    assert_non_null(strstr(m, "| quantity |") ? m : strstr(m, "| unit |"));
    free(m);
}

static void assert_svg(const char *dir, const char *name, int present)
{
    char *s = read_in(dir, name);
    if (!present) {
        assert_null(s);
        return;
    }
    assert_non_null(s);
    assert_non_null(strstr(s, "<svg"));
    assert_non_null(strstr(s, "</svg>"));
    free(s);
}

static void test_gh2010_run_folder(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], args[512], run[128];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3gh"), 0);
    snprintf(run, sizeof run, "%s/run", dir);
    snprintf(args, sizeof args, "simulate --ch3 --quiet --out %s", run);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    char *js = read_in(run, "summary.json");
    assert_non_null(js);
    assert_true(json_num(js, "strides_analysed") >= 5);
    assert_table(run, "table3_2", 3);
    assert_table(run, "table3_3", 3);
    assert_table(run, "table3_4", 3);
    assert_table(run, "table3_5", 2);
    char *t;
    assert_non_null(t = read_in(run, "table3_2.csv"));
    assert_close(csv_num(t, "speed", 2), json_num(js, "speed_m_per_s"));
    assert_close(csv_num(t, "step_length", 2), json_num(js, "step_length_m"));
    assert_close(csv_num(t, "stride_time", 2), json_num(js, "stride_time_s"));
    assert_true(csv_num(t, "speed", 3) >= 0 && csv_num(t, "speed", 3) < 0.1); /* stride SD */
    free(t);
    assert_non_null(t = read_in(run, "table3_3.csv"));
    assert_close(csv_num(t, "R_ankle_angle", 2), json_num(js, "R_ankle_angle"));
    assert_close(csv_num(t, "R_knee_angle", 2), json_num(js, "R_knee_angle"));
    assert_close(csv_num(t, "R_hip_angle", 2), json_num(js, "R_hip_angle"));
    assert_close(csv_num(t, "R_ankle_angle", 4), 0.95); /* the thesis's participant 1 */
    free(t);
    assert_non_null(t = read_in(run, "table3_4.csv"));
    assert_close(csv_num(t, "R_hip_torque", 2), json_num(js, "R_hip_moment"));
    assert_close(csv_num(t, "R_knee_torque", 4), 0.77);
    free(t);
    assert_non_null(t = read_in(run, "table3_5.csv"));
    assert_close(csv_num(t, "cot_metabolic", 2), json_num(js, "cot_metabolic"));
    assert_close(csv_num(t, "cot_mechanical", 2), json_num(js, "cot_mechanical"));
    assert_close(csv_num(t, "cot_mechanical", 4), 0.039);
    free(t);
    /* Table 3.7: GH2010's left-leg muscles (no thesis unit, no clutch) */
    assert_non_null(t = read_in(run, "table3_7.csv"));
    assert_true(csv_num(t, "SOL", 4) > 0 && csv_num(t, "SOL", 4) < 0.1);
    free(t);
    char *cmp = read_in(run, "comparison.md");
    assert_non_null(cmp);
    assert_non_null(strstr(cmp, "Winter 1991"));
    assert_non_null(strstr(cmp, "## Table 3.7"));
    assert_null(strstr(cmp, "no complete stride"));
    free(cmp);
    static const char *const figs[] = {"fig3_7_angles.svg", "fig3_8_states.svg", "fig3_9_torques.svg",
                                       "fig3_10_grf.svg"};
    for (int i = 0; i < 4; i++)
        assert_svg(run, figs[i], 1);
    free(js);
    /* --ch3 without --out is a usage error */
    assert_int_equal(hwt_run("simulate --ch3 --duration 0.1 --quiet", out, sizeof out), 2);
    hwt_rmtree(dir);
}

static void test_endo_fall_no_stride(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], args[512], run[128];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3endo"), 0);
    snprintf(run, sizeof run, "%s/run", dir);
    snprintf(args, sizeof args, "simulate --model data/models/endo2012_walker.yaml --duration 3 --ch3 --quiet --out %s", run);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    char *js = read_in(run, "summary.json");
    assert_non_null(js);
    if (json_num(js, "strides_analysed") > 0) { /* the start values walk now: nothing to check here */
        fprintf(stderr, "test_ch3: the Endo walker's start values now walk a stride; the no-stride case is not exercised\n");
        free(js);
        hwt_rmtree(dir);
        return;
    }
    for (int i = 0; i < 3; i++) {
        static const char *const b[3] = {"table3_2", "table3_3", "table3_4"};
        assert_table(run, b[i], 3);
        char name[64];
        snprintf(name, sizeof name, "%s.md", b[i]);
        int lines = 0;
        assert_int_equal(hwt_count_in_file((snprintf(args, sizeof args, "%s/%s", run, name), args),
                                           "no complete stride", &lines), 3);
    }
    char *t = read_in(run, "table3_5.csv");
    assert_non_null(t);
    assert_close(csv_num(t, "cot_metabolic", 2), json_num(js, "cot_metabolic"));
    free(t);
    assert_table(run, "table3_7", 9); /* 3 Hill muscles + 6 clutches of the left leg */
    assert_non_null(t = read_in(run, "table3_7.csv"));
    assert_close(csv_num(t, "ankle_plantar_flexor", 5), 0.060);
    assert_close(csv_num(t, "ankle_dorsiflexor", 5), 0.007);
    free(t);
    char *cmp = read_in(run, "comparison.md");
    assert_non_null(cmp);
    assert_non_null(strstr(cmp, "no complete stride"));
    free(cmp);
    assert_svg(run, "fig3_7_angles.svg", 0);
    assert_svg(run, "fig3_10_grf.svg", 0);
    assert_svg(run, "fig3_8_states.svg", 1);
    free(js);
    hwt_rmtree(dir);
}

static hw_walker_model M;

static void test_unit_energetics(void **state)
{
    (void)state;
    static const char *const models[2] = {"data/models/gh2010.yaml", "data/models/endo2012_walker.yaml"};
    for (int k = 0; k < 2; k++) {
        char err[1024] = "";
        assert_int_equal(hw_walker_model_load(&M, models[k], NULL, err, sizeof err), 0);
        M.duration = 3.0;
        hw_walker w;
        assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
        assert_int_equal(hw_walker_run(&w), 0);
        double sum = 0.0;
        for (int i = 0; i < M.mus.n; i++) {
            assert_true(w.mus_metab[i] >= 0.0);
            sum += w.mus_metab[i];
        }
        const double exact = w.rec[w.nrec - 1].metab;
        fprintf(stderr, "%s: muscles' metabolic energy at the output times %.6g J, quadrature %.6g J\n",
                M.name, sum, exact);
        assert_true(exact > 10.0);
        assert_true(fabs(sum - exact) <= 2e-3 * exact);
        double wsum = 0.0;
        for (int i = 0; i < M.secs.n; i++) {
            assert_true(w.sec_w_pos[i] >= w.sec_e_max[i] - w.sec_e_prev[i] - 1e-12);
            wsum += w.sec_w_pos[i];
        }
        if (M.secs.n > 0)
            assert_true(wsum > 0.0); /* the Endo walker's clutches give energy back */
        hw_walker_deinit(&w);
    }
}

static void test_fig3_5(void **state)
{
    (void)state;
    char dir[64], path[256], err[512] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3f35"), 0);
    snprintf(path, sizeof path, "%s/archive.csv", dir);
    assert_int_equal(hwt_write_file(path, "generation,index,cot_metab,R_mean\n0,0,0.25,0.9\n0,1,nan,nan\n"
                                          "1,0,0.30,0.85\n1,1,0.22,0.93\n"), 0);
    assert_int_equal(hw_ch3_fig3_5(dir, path, 0.19, 0.28, (hw_ch3_point){0.93, 0.22},
                                   (hw_ch3_point){0.89, 0.21}, err, sizeof err), 0);
    char *c = read_in(dir, "fig3_5_walkers.csv");
    assert_non_null(c);
    int walkers = 0;
    for (const char *p = c; (p = strstr(p, "\nwalker,")) != NULL; p++)
        walkers++;
    assert_int_equal(walkers, 3);
    assert_non_null(strstr(c, "\noptimum,0.93,0.22\n"));
    assert_non_null(strstr(c, "\ngh2010,0.89,0.21\n"));
    free(c);
    assert_svg(dir, "fig3_5_walkers.svg", 1);
    assert_int_equal(hwt_write_file(path, "generation,index,cot\n0,0,0.2\n"), 0);
    assert_int_equal(hw_ch3_fig3_5(dir, path, 0.19, 0.28, (hw_ch3_point){NAN, NAN}, (hw_ch3_point){NAN, NAN},
                                   err, sizeof err), HW_ERR_PARSE);
    assert_non_null(strstr(err, "archive.csv:1:"));
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gh2010_run_folder),
        cmocka_unit_test(test_endo_fall_no_stride),
        cmocka_unit_test(test_unit_energetics),
        cmocka_unit_test(test_fig3_5),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
