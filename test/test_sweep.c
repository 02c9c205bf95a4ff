/* Robustness maps (study/sweep.c, report/sweep_out.c, `hillwalk sweep`): the grid values; a scale of
 * 1 and a parameter set to its own value give the unperturbed walk bit for bit, and a scaled gain
 * equals the same value set by its path; a map is bit-identical with 1 and 2 worker processes; bad
 * axes are refused with a message naming them; the CLI writes one CSV row per walk and the same
 * files with any worker count, and exits 2 on usage errors. */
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
#include "study/sweep.h"
#include "test/util.h"

#define MODEL "data/models/gh2010.yaml"
#define WALK_S 1.2 /* s per walk: a step and a half, enough for every perturbation to show */

static hw_walker_model BASE, M;

static int setup(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&BASE, MODEL, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    BASE.duration = WALK_S;
    return 0;
}

/* Time walked, distance and final x of a walk of m (compared bit for bit). */
static void walk(const hw_walker_model *m, double *t, double *d, double *x_end)
{
    hw_walker w;
    char err[1024];
    assert_int_equal(hw_walker_init(&w, m, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    hw_gait_summary *g = malloc(sizeof *g);
    assert_non_null(g);
    assert_int_equal(hw_gait_summarise_ref(&w, NULL, g, err, sizeof err), 0);
    *t = g->time;
    *d = g->distance;
    *x_end = hw_walker_state(&w)[0];
    free(g);
    hw_walker_deinit(&w);
}

static void test_axis_values(void **state)
{
    (void)state;
    hw_sweep_axis a;
    char err[512];
    assert_int_equal(hw_sweep_axis_init(&a, &BASE, "gains", 0.9, 1.1, 5, err, sizeof err), 0);
    assert_int_equal(a.kind, HW_SWEEP_GAINS_SCALE);
    assert_true(hw_sweep_axis_value(&a, 0) == 0.9);
    assert_true(hw_sweep_axis_value(&a, 4) == 1.1);
    assert_true(fabs(hw_sweep_axis_value(&a, 2) - 1.0) < 1e-15);
    assert_int_equal(hw_sweep_axis_init(&a, &BASE, "gain:sol_kf", 1.2, 0.8, 1, err, sizeof err), 0);
    assert_int_equal(a.kind, HW_SWEEP_TERM_SCALE);
    assert_string_equal(a.term, "sol_kf");
    assert_true(hw_sweep_axis_value(&a, 0) == 1.2);
}

static void test_scale_one_is_identity(void **state)
{
    (void)state;
    char err[1024];
    double t0, d0, x0, t, d, x;
    walk(&BASE, &t0, &d0, &x0);
    static const char *const names[] = {"gains", "gain:sol_kf", "controllers.terms.sol_kf.kp"};
    static const double one[] = {1.0, 1.0, 1.2};
    for (int k = 0; k < 3; k++) {
        hw_sweep_axis a;
        assert_int_equal(hw_sweep_axis_init(&a, &BASE, names[k], one[k], one[k], 1, err, sizeof err), 0);
        M = BASE;
        assert_int_equal(hw_sweep_apply(&M, &a, one[k], err, sizeof err), 0);
        walk(&M, &t, &d, &x);
        assert_true(t == t0 && d == d0 && x == x0);
    }
    /* gain:sol_kf 1.05 = controllers.terms.sol_kf.kp 1.2·1.05, and it changes the walk */
    hw_sweep_axis a;
    assert_int_equal(hw_sweep_axis_init(&a, &BASE, "gain:sol_kf", 1.05, 1.05, 1, err, sizeof err), 0);
    M = BASE;
    assert_int_equal(hw_sweep_apply(&M, &a, 1.05, err, sizeof err), 0);
    walk(&M, &t, &d, &x);
    hw_walker_model *B = malloc(sizeof *B);
    assert_non_null(B);
    *B = BASE;
    assert_int_equal(hw_walker_set_param(B, "controllers.terms.sol_kf.kp", 1.2 * 1.05, err, sizeof err), 0);
    double t2, d2, x2;
    walk(B, &t2, &d2, &x2);
    free(B);
    assert_true(t == t2 && d == d2 && x == x2);
    assert_true(x != x0);
}

static void test_workers_identical(void **state)
{
    (void)state;
    char err[1024];
    hw_sweep_axis ax[2];
    assert_int_equal(hw_sweep_axis_init(&ax[0], &BASE, "gain:sol_kf", 0.9, 1.1, 2, err, sizeof err), 0);
    assert_int_equal(hw_sweep_axis_init(&ax[1], &BASE, "initial.qd.x", 1.2, 1.4, 2, err, sizeof err), 0);
    hw_sweep s1, s2;
    assert_int_equal(hw_sweep_run(&s1, &BASE, ax, 2, 1, err, sizeof err), 0);
    assert_int_equal(hw_sweep_run(&s2, &BASE, ax, 2, 2, err, sizeof err), 0);
    assert_int_equal(s1.npoints, 4);
    assert_int_equal(s2.npoints, 4);
    /* first axis fastest */
    assert_true(s1.pt[1].v[0] == 1.1 && s1.pt[1].v[1] == 1.2 && s1.pt[2].v[0] == 0.9);
    for (int p = 0; p < 4; p++) {
        assert_int_equal(s1.pt[p].status, 0);
        assert_true(s1.pt[p].time > 0.0);
    }
    assert_memory_equal(s1.pt, s2.pt, sizeof(hw_sweep_point) * 4);
    /* every point is the walk of its own model */
    M = BASE;
    assert_int_equal(hw_sweep_apply(&M, &ax[0], 1.1, err, sizeof err), 0);
    assert_int_equal(hw_sweep_apply(&M, &ax[1], 1.4, err, sizeof err), 0);
    double t, d, x;
    walk(&M, &t, &d, &x);
    assert_true(s1.pt[3].time == t && s1.pt[3].distance == d);
    hw_sweep_free(&s1);
    hw_sweep_free(&s2);
}

static void test_bad_axes(void **state)
{
    (void)state;
    char err[1024];
    hw_sweep_axis a;
    static const struct {
        const char *name;
        double from, to;
        int steps;
        const char *expect;
    } bad[] = {
        {"gain:nope", 1, 2, 3, "sweep axis 'gain:nope': no controller term named 'nope'"},
        {"controllers.terms.sol_kf.kq", 1, 2, 3, "sweep axis 'controllers.terms.sol_kf.kq' = 1:"},
        {"integrator.rtol", 1e-6, -1, 3, "sweep axis 'integrator.rtol' = -1: integrator.rtol: expected"},
        {"gains", 1, 2, 0, "sweep axis 'gains': expected 1..1000 steps, got 0"},
        {"", 1, 2, 3, "sweep axis: expected a parameter path"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_true(hw_sweep_axis_init(&a, &BASE, bad[i].name, bad[i].from, bad[i].to, bad[i].steps,
                                       err, sizeof err) < 0);
        if (!strstr(err, bad[i].expect))
            fail_msg("expected '%s', got '%s'", bad[i].expect, err);
    }
}

static void test_cli(void **state)
{
    (void)state;
    char dir[256], out[8192], cmd[2048], p1[512], p2[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "sweep"), 0);
    const char *axes = "--param gains --from 0.98 --to 1.02 --steps 3 --duration 1.2";
    snprintf(cmd, sizeof cmd, "sweep %s --workers 1 --out %s/w1", axes, dir);
    if (hwt_run(cmd, out, sizeof out) != 0)
        fail_msg("%s: %s", cmd, out);
    snprintf(cmd, sizeof cmd, "sweep %s --workers 2 --out %s/w2", axes, dir);
    if (hwt_run(cmd, out, sizeof out) != 0)
        fail_msg("%s: %s", cmd, out);
    static const char *const files[] = {"sweep.csv", "sweep.svg"};
    for (int k = 0; k < 2; k++) {
        snprintf(p1, sizeof p1, "%s/w1/%s", dir, files[k]);
        snprintf(p2, sizeof p2, "%s/w2/%s", dir, files[k]);
        size_t n1 = 0, n2 = 0;
        char *a = hwt_read_file(p1, &n1), *b = hwt_read_file(p2, &n2);
        assert_non_null(a);
        assert_non_null(b);
        assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
        if (k == 0) {
            assert_true(strncmp(a, "gains,outcome,status,time_s,distance_m,speed_m_s", 48) == 0);
            int lines = 0;
            for (const char *c = a; *c; c++)
                lines += *c == '\n';
            assert_int_equal(lines, 4); /* header + 3 walks */
            assert_non_null(strstr(a, "\n1,completed,0,1.2000,"));
        } else {
            assert_non_null(strstr(a, "<svg"));
            assert_non_null(strstr(a, "</svg>"));
        }
        free(a);
        free(b);
    }
    static const char *const usage[] = {
        "sweep --param gains --from 1 --to 2 --out /tmp/x",           /* no --steps */
        "sweep --param gains --from 1 --to 2 --steps 0 --out /tmp/x", /* steps out of range */
        "sweep --param gains --from a --to 2 --steps 2 --out /tmp/x",
        "sweep --param gains --from 1 --to 2 --steps 2",              /* no --out */
        "sweep --param gains --from 1 --to 2 --steps 2 --param2 gains --out /tmp/x",
        "sweep --param gains --from 1 --to 2 --steps 2 --workers -1 --out /tmp/x",
        "sweep --frobnicate",
    };
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        int st = hwt_run(usage[i], out, sizeof out);
        if (st != 2 || !strstr(out, "usage:"))
            fail_msg("'%s': exit %d, '%s'", usage[i], st, out);
    }
    snprintf(cmd, sizeof cmd, "sweep --param gain:nope --from 1 --to 2 --steps 2 --out %s/x", dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 1);
    assert_non_null(strstr(out, "no controller term named 'nope'"));
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_values),
        cmocka_unit_test(test_scale_one_is_identity),
        cmocka_unit_test(test_workers_identical),
        cmocka_unit_test(test_bad_axes),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
