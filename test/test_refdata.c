/* Reference-data loader (gait/refdata.c): the shipped Winter file, periodic resampling against a
 * closed form, the 50 % shift of the second leg, every validation error path with file:line:column,
 * the joint powers' sign check against moment × angular velocity, and the participants file
 * (Table A.1). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gait/refdata.h"

static hw_refdata R; /* large: keep off the stack */

static void test_winter_file_loads(void **state)
{
    (void)state;
    char err[512] = "";
    int st = hw_refdata_load(&R, "data/reference/winter1991_normal.csv", err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(R.nrows, 51);
    unsigned want = (1u << HW_REF_HIP_ANGLE) | (1u << HW_REF_KNEE_ANGLE) |
                    (1u << HW_REF_ANKLE_ANGLE) | (1u << HW_REF_HIP_MOMENT) |
                    (1u << HW_REF_KNEE_MOMENT) | (1u << HW_REF_ANKLE_MOMENT) |
                    (1u << HW_REF_GRF_X) | (1u << HW_REF_GRF_Y);
    assert_int_equal(R.has, want);
    assert_true(R.has_sd & (1u << HW_REF_KNEE_ANGLE));
    assert_true(fabs(R.stride_time - 1.1396) < 1e-12);
    assert_true(fabs(R.speed - 1.325) < 1e-12);
    /* A Hermite interpolant passes through its knots: the 14 % row of Winter's table (knee 21.67°,
       knee moment 0.615 N·m/kg) comes back to rounding. */
    assert_true(fabs(R.v[HW_REF_KNEE_ANGLE][14] - 21.67 * HW_DEG) < 1e-12);
    assert_true(fabs(R.v[HW_REF_KNEE_MOMENT][14] - 0.615) < 1e-12);
    /* the cycle is closed with the 0 % row (the source's 100 % row differs slightly) */
    assert_true(R.v[HW_REF_HIP_ANGLE][100] == R.v[HW_REF_HIP_ANGLE][0]);
    /* Winter's vertical GRF of one leg peaks near 1.1 body weights (10.82 N/kg at 14 %) */
    assert_true(fabs(R.v[HW_REF_GRF_Y][14] - 10.82) < 1e-12);
}

/* Builds a file from a sine of period 100 % sampled every `step` percent. */
static void sine_file(char *buf, size_t n, int step, int close100)
{
    size_t l = (size_t)snprintf(buf, n,
                                "#! hillwalk-refdata 1\n#! units angle=rad moment=Nm/kg\n"
                                "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,"
                                "ankle_moment\n");
    for (int p = 0; p <= 100; p += step) {
        if (p == 100 && !close100)
            break;
        double s = sin(2 * HW_PI * p / 100.0), c = cos(2 * HW_PI * p / 100.0);
        l += (size_t)snprintf(buf + l, n - l, "%d,%.17g,%.17g,0,0,%.17g,0\n", p, s, c, s + c);
    }
}

static void test_resampling_matches_closed_form(void **state)
{
    (void)state;
    static char buf[16384];
    char err[256];
    double worst[2] = {0, 0};
    const int steps[2] = {5, 10};
    for (int k = 0; k < 2; k++) {
        sine_file(buf, sizeof buf, steps[k], k == 0);
        assert_int_equal(hw_refdata_parse(&R, buf, "sine", err, sizeof err), 0);
        for (int i = 0; i <= 100; i++) {
            double e = fabs(R.v[HW_REF_HIP_ANGLE][i] - sin(2 * HW_PI * i / 100.0));
            if (e > worst[k])
                worst[k] = e;
        }
    }
    /* Catmull–Rom on a sine of unit amplitude with knot spacing h (fraction of the period ε = h/100):
       the slope error is ~(2πε)²/6 and the value error below ~(2πε)²·(2πε)/8 ≈ 1.2e-3 for ε = 0.05;
       allow 3e-3 (5 %) and 2e-2 (10 %).  The error must also shrink with h like h³ (ratio ~8):
       accept > 4. */
    assert_true(worst[0] < 3e-3);
    assert_true(worst[1] < 2e-2);
    assert_true(worst[1] / worst[0] > 4.0);
}

static void test_other_leg_is_shifted_half_cycle(void **state)
{
    (void)state;
    char err[256];
    assert_int_equal(hw_refdata_load(&R, "data/reference/winter1991_normal.csv", err, sizeof err), 0);
    double o[HW_REF_N];
    hw_refdata_other_leg(&R, HW_REF_GRF_Y, o);
    assert_true(o[0] == R.v[HW_REF_GRF_Y][50]);
    assert_true(o[60] == R.v[HW_REF_GRF_Y][10]);
    assert_true(o[100] == o[0]);
    /* both legs together carry about one body weight on average (periodic motion: mean vertical
       acceleration 0).  Winter's table gives 9.54 N/kg (2.8 % short of g; the COM reconstruction
       removes the mean, see clamped.c): accept 5 %, and check the number itself to 0.02 N/kg
       (interpolation changes the mean of the 2 % samples slightly) */
    double mean = 0;
    for (int i = 0; i < 100; i++)
        mean += (R.v[HW_REF_GRF_Y][i] + o[i]) / 100.0;
    assert_true(fabs(mean - 9.81) < 0.05 * 9.81);
    assert_true(fabs(mean - 9.538) < 0.02);
}

/* Expect a parse failure whose message contains every fragment. */
static void expect_error(const char *text, int status, const char *f1, const char *f2)
{
    char err[512] = "";
    int st = hw_refdata_parse(&R, text, "bad.csv", err, sizeof err);
    if (st != status || !strstr(err, f1) || (f2 && !strstr(err, f2)))
        print_error("status %d, message: %s\n", st, err);
    assert_int_equal(st, status);
    assert_non_null(strstr(err, f1));
    if (f2)
        assert_non_null(strstr(err, f2));
}

#define HDR "#! hillwalk-refdata 1\n#! units angle=deg moment=Nm/kg\n"
#define COLS "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment\n"
#define ROWS "0,1,2,3,4,5,6\n25,1,2,3,4,5,6\n50,1,2,3,4,5,6\n75,1,2,3,4,5,6\n"

static void test_error_paths_name_line_and_column(void **state)
{
    (void)state;
    /* the good file parses */
    char err[256];
    assert_int_equal(hw_refdata_parse(&R, HDR COLS ROWS, "ok.csv", err, sizeof err), 0);
    /* missing required column: header on line 3 */
    expect_error(HDR "percent,hip_angle,knee_angle,ankle_angle,hip_moment,ankle_moment\n" ROWS,
                 HW_ERR_PARSE, "bad.csv:3:", "knee_moment");
    /* unknown column: 8th column of line 3 */
    expect_error(HDR "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment,"
                     "toe_angle\n0,1,2,3,4,5,6,7\n",
                 HW_ERR_PARSE, "bad.csv:3: column 8", "toe_angle");
    /* NaN on line 5, column 3 */
    expect_error(HDR COLS "0,1,2,3,4,5,6\n25,1,2,3,4,5,6\n50,1,nan,3,4,5,6\n75,1,2,3,4,5,6\n",
                 HW_ERR_NONFINITE, "bad.csv:6: column 3 (knee_angle)", "non-finite");
    /* percent out of order on line 6 */
    expect_error(HDR COLS "0,1,2,3,4,5,6\n25,1,2,3,4,5,6\n20,1,2,3,4,5,6\n75,1,2,3,4,5,6\n",
                 HW_ERR_PARSE, "bad.csv:6: column 1 (percent)", "increasing");
    /* first percent not 0 */
    expect_error(HDR COLS "5,1,2,3,4,5,6\n25,1,2,3,4,5,6\n50,1,2,3,4,5,6\n75,1,2,3,4,5,6\n",
                 HW_ERR_PARSE, "bad.csv:4: column 1 (percent)", "expected 0");
    /* wrong units marker: "moment=Nm" on line 2, the value starts at column 27 */
    expect_error("#! hillwalk-refdata 1\n#! units angle=deg moment=Nm\n" COLS ROWS, HW_ERR_PARSE,
                 "bad.csv:2: column 27", "expected Nm/kg");
    /* missing units line */
    expect_error("#! hillwalk-refdata 1\n" COLS ROWS, HW_ERR_PARSE, "bad.csv:2:", "units");
    /* missing format line */
    expect_error("#! units angle=deg moment=Nm/kg\n" COLS ROWS, HW_ERR_PARSE, "bad.csv:2:",
                 "hillwalk-refdata");
    /* wrong number of fields */
    expect_error(HDR COLS "0,1,2,3,4,5\n", HW_ERR_PARSE, "bad.csv:4:", "6 columns, expected 7");
    /* not a number */
    expect_error(HDR COLS "0,1,2,x3,4,5,6\n", HW_ERR_PARSE, "bad.csv:4: column 4 (ankle_angle)",
                 "not a number");
    /* too few rows */
    expect_error(HDR COLS "0,1,2,3,4,5,6\n", HW_ERR_PARSE, "bad.csv:3:", "at least 4");
    /* grf column without grf units */
    expect_error(HDR "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment,"
                     "grf_y\n",
                 HW_ERR_PARSE, "bad.csv:3: column 8", "grf=");
    /* sd without its column, duplicate column */
    expect_error(HDR COLS "" , HW_ERR_PARSE, "bad.csv", "at least 4");
    expect_error(HDR "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment,"
                     "knee_angle\n",
                 HW_ERR_PARSE, "column 8", "duplicate");
    /* unreadable file */
    char e2[256];
    assert_int_equal(hw_refdata_load(&R, "no/such/file.csv", e2, sizeof e2), HW_ERR_IO);
    assert_non_null(strstr(e2, "no/such/file.csv"));
}

/* A cycle whose powers are −M·dθ/dt at stride time T (closed form, every 2 %); knee_moment_sign
 * flips the knee's moment column only, power_scale scales every power column, with_power 0 leaves
 * the power columns out. */
static void power_file(char *buf, size_t n, double knee_moment_sign, double power_scale, int with_power)
{
    const double T = 1.2, w = 2 * HW_PI / 100.0; /* per percent */
    size_t u = (size_t)snprintf(buf, n, "#! hillwalk-refdata 1\n#! units angle=rad moment=Nm/kg%s\n"
                                "#! meta stride_time_s=1.2 speed_m_per_s=1.3\n"
                                "percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment%s\n",
                                with_power ? " power=W/kg" : "", with_power ? ",hip_power,knee_power,ankle_power" : "");
    for (int p = 0; p <= 100; p += 2) {
        double th[3], dth[3], m[3];
        for (int j = 0; j < 3; j++) {
            th[j] = (0.3 + 0.1 * j) * sin(w * p + j);
            dth[j] = (0.3 + 0.1 * j) * w * cos(w * p + j) * 100.0 / T; /* rad/s */
            m[j] = (0.5 + 0.2 * j) * sin(w * p + j + 0.4);
        }
        u += (size_t)snprintf(buf + u, n - u, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", p, th[0], th[1], th[2], m[0],
                              knee_moment_sign * m[1], m[2]);
        if (with_power)
            u += (size_t)snprintf(buf + u, n - u, ",%.9g,%.9g,%.9g", -m[0] * dth[0] * power_scale,
                                  -m[1] * dth[1] * power_scale, -m[2] * dth[2] * power_scale);
        u += (size_t)snprintf(buf + u, n - u, "\n");
    }
}

static void test_power_sign_check(void **state)
{
    (void)state;
    static char buf[16384];
    char err[256], msg[1024];
    double corr[3];
    /* consistent: no warning, correlations near 1 */
    power_file(buf, sizeof buf, 1, 1, 1);
    assert_int_equal(hw_refdata_parse(&R, buf, "pow", err, sizeof err), 0);
    assert_int_equal(hw_refdata_check_powers(&R, corr, msg, sizeof msg), 0);
    for (int j = 0; j < 3; j++) assert_true(corr[j] > 0.99);
    assert_string_equal(msg, "");
    /* the knee's moment sign flipped: one warning, naming the knee and its columns */
    power_file(buf, sizeof buf, -1, 1, 1);
    assert_int_equal(hw_refdata_parse(&R, buf, "pow", err, sizeof err), 0);
    assert_int_equal(hw_refdata_check_powers(&R, corr, msg, sizeof msg), 1);
    assert_true(corr[1] < -0.99 && corr[0] > 0.99 && corr[2] > 0.99);
    assert_true(strncmp(msg, "knee: knee_power contradicts knee_moment", 40) == 0);
    assert_non_null(strstr(msg, "knee_angle"));
    assert_null(strchr(msg, '\n'));
    /* powers twice too large for the stated stride time: every joint warns about size */
    power_file(buf, sizeof buf, 1, 2, 1);
    assert_int_equal(hw_refdata_parse(&R, buf, "pow", err, sizeof err), 0);
    assert_int_equal(hw_refdata_check_powers(&R, NULL, msg, sizeof msg), 3);
    assert_non_null(strstr(msg, "ankle: ankle_power is 2.00 times"));
    /* no power columns: nothing to check */
    power_file(buf, sizeof buf, -1, 1, 0);
    assert_int_equal(hw_refdata_parse(&R, buf, "pow", err, sizeof err), 0);
    assert_int_equal(hw_refdata_check_powers(&R, corr, msg, sizeof msg), 0);
    assert_true(isnan(corr[0]) && isnan(corr[1]) && isnan(corr[2]));
}

static void test_label(void **state)
{
    (void)state;
    char b[64];
    hw_refdata_label("Winter DA (1991) Biomechanics and Motor Control of Human Gait, 2nd ed.", b, sizeof b);
    assert_string_equal(b, "Winter 1991");
    hw_refdata_label("data/reference/my_lab.csv", b, sizeof b);
    assert_string_equal(b, "my_lab.csv");
    hw_refdata_label("Fukuchi et al. 2018, running and walking", b, sizeof b);
    assert_string_equal(b, "Fukuchi 2018");
    hw_refdata_label("", b, sizeof b);
    assert_string_equal(b, "reference");
    hw_refdata_label("lab data, 12 subjects", b, sizeof b);
    assert_string_equal(b, "lab data");
}

static void test_participants(void **state)
{
    (void)state;
    hw_participant p[HW_MAX_PARTICIPANTS];
    int n = 0;
    char err[256];
    assert_int_equal(hw_refdata_participants_load("data/participants.csv", p, HW_MAX_PARTICIPANTS,
                                                  &n, err, sizeof err),
                     0);
    assert_int_equal(n, 9);
    /* Table A.1, participant 1 and 9 */
    assert_int_equal(p[0].id, 1);
    assert_true(p[0].mass == 81.9 && p[0].leg_length == 0.99 && p[0].cm_height == 1.08);
    assert_true(p[8].mass == 62.7 && p[8].speed == 1.38);
    /* Table A.1 prints the mean mass as 65.3 kg; the nine masses give 65.36 (the thesis truncates):
       0.1 kg tolerance */
    double mean = 0;
    for (int i = 0; i < n; i++)
        mean += p[i].mass / n;
    assert_true(fabs(mean - 65.3) < 0.1);
    assert_int_equal(hw_refdata_participants_load("data/reference/winter1991_normal.csv", p,
                                                  HW_MAX_PARTICIPANTS, &n, err, sizeof err),
                     HW_ERR_PARSE);
    assert_non_null(strstr(err, "header"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_winter_file_loads),
        cmocka_unit_test(test_resampling_matches_closed_form),
        cmocka_unit_test(test_other_leg_is_shifted_half_cycle),
        cmocka_unit_test(test_error_paths_name_line_and_column),
        cmocka_unit_test(test_power_sign_check),
        cmocka_unit_test(test_label),
        cmocka_unit_test(test_participants),
    };
    return cmocka_run_group_tests_name("refdata", tests, NULL, NULL);
}
