/* Robustness maps (study/sweep.c, report/sweep_out.c, `hillwalk sweep`): the grid values; a scale of
 * 1 and a parameter set to its own value give the unperturbed walk bit for bit, and a scaled gain
 * equals the same value set by its path; a map (grid or random samples, over gains, terrain and
 * push axes) is bit-identical with 1 and 2 worker processes and the samples are a function of the
 * seed; bad axes and malformed --vary specs are refused with a message naming them; the CLI (both
 * the --vary and the --param forms) writes one CSV row per walk and the same files with any worker
 * count, and exits 2 on usage errors. */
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
    hw_sweep_opts o1 = {1, 0, 1.0, NULL, NULL}, o2 = {2, 0, 1.0, NULL, NULL};
    assert_int_equal(hw_sweep_run(&s1, &BASE, ax, 2, &o1, err, sizeof err), 0);
    assert_int_equal(hw_sweep_run(&s2, &BASE, ax, 2, &o2, err, sizeof err), 0);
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

/* Random samples: the same set for a seed with 1 and 2 workers, inside the ranges, another set for
 * another seed; an integer axis (a terrain seed) takes rounded values; terrain and push axes. */
static void test_samples(void **state)
{
    (void)state;
    char err[1024];
    hw_sweep_axis ax[3];
    assert_int_equal(hw_sweep_axis_init(&ax[0], &BASE, "ground.terrain.step.height", -0.02, 0.02, 1, err,
                                        sizeof err), 0);
    assert_int_equal(hw_sweep_axis_init(&ax[1], &BASE, "push.force", -100, 100, 1, err, sizeof err), 0);
    assert_int_equal(hw_sweep_axis_init(&ax[2], &BASE, "ground.terrain.random.seed", 1, 9, 1, err,
                                        sizeof err), 0);
    assert_true(!ax[0].integer && !ax[1].integer && ax[2].integer);
    M = BASE;
    assert_int_equal(hw_walker_set_param(&M, "ground.terrain.step.x", 0.5, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&M, "push.t", 0.5, err, sizeof err), 0);
    hw_sweep s1, s2, s3;
    hw_sweep_opts o1 = {1, 3, 5.0, NULL, NULL}, o2 = {2, 3, 5.0, NULL, NULL}, o3 = {1, 3, 6.0, NULL, NULL};
    assert_int_equal(hw_sweep_run(&s1, &M, ax, 3, &o1, err, sizeof err), 0);
    assert_int_equal(hw_sweep_run(&s2, &M, ax, 3, &o2, err, sizeof err), 0);
    assert_int_equal(s1.npoints, 3);
    assert_memory_equal(s1.pt, s2.pt, sizeof(hw_sweep_point) * 3);
    for (int p = 0; p < 3; p++) {
        assert_int_equal(s1.pt[p].status, 0);
        assert_true(fabs(s1.pt[p].v[0]) <= 0.02 && fabs(s1.pt[p].v[1]) <= 100.0);
        assert_true(s1.pt[p].v[2] == round(s1.pt[p].v[2]));
        assert_true(s1.pt[p].v[0] == hw_sweep_sample_value(&ax[0], 5.0, p, 0));
    }
    assert_true(s1.pt[0].v[0] != s1.pt[1].v[0]);
    assert_int_equal(hw_sweep_run(&s3, &M, ax, 3, &o3, err, sizeof err), 0);
    assert_true(s3.pt[0].v[0] != s1.pt[0].v[0]);
    hw_sweep_free(&s1);
    hw_sweep_free(&s2);
    hw_sweep_free(&s3);
}

static void test_parse_vary(void **state)
{
    (void)state;
    char name[HW_SWEEP_NAME_MAX], err[512];
    double lo, hi;
    int steps;
    assert_int_equal(hw_sweep_parse_vary("gains=0.9:1.1:5", 0, name, sizeof name, &lo, &hi, &steps, err,
                                         sizeof err), 0);
    assert_string_equal(name, "gains");
    assert_true(lo == 0.9 && hi == 1.1 && steps == 5);
    assert_int_equal(hw_sweep_parse_vary("ground.terrain.step.height=-0.05:0.05", 1, name, sizeof name,
                                         &lo, &hi, &steps, err, sizeof err), 0);
    assert_true(lo == -0.05 && hi == 0.05 && steps == 0);
    static const struct {
        const char *spec, *expect;
    } bad[] = {
        {"gains", "--vary 'gains': expected NAME=LO:HI:N"},
        {"=1:2:3", "expected NAME=LO:HI:N"},
        {"gains=1:2", "LO:HI alone needs --seeds K"},
        {"gains=1:x:3", "LO and HI must be finite numbers"},
        {"gains=1:2:0", "N must be an integer 1..1000, got '0'"},
        {"gains=1:2:2.5", "N must be an integer"},
        {"gains=1:2:3:4", "expected NAME=LO:HI:N after '='"},
        {"gains=nan:2:3", "LO and HI must be finite"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(hw_sweep_parse_vary(bad[i].spec, 0, name, sizeof name, &lo, &hi, &steps, err,
                                             sizeof err), HW_ERR_INVALID);
        if (!strstr(err, bad[i].expect))
            fail_msg("'%s': expected '%s', got '%s'", bad[i].spec, bad[i].expect, err);
    }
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
            assert_non_null(strstr(a, ",r_angles,r_moments\n"));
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
    /* the --vary form: the same files with 1 and 2 workers; the same axis as the old form */
    const char *vary = "--vary gains=0.98:1.02:3 --vary initial.qd.x=1.2:1.3:2 --duration 1.2";
    for (int w = 1; w <= 2; w++) {
        snprintf(cmd, sizeof cmd, "sweep %s --workers %d --color %s --out %s/v%d", vary, w,
                 w == 1 ? "speed" : "cot", dir, w);
        if (hwt_run(cmd, out, sizeof out) != 0)
            fail_msg("%s: %s", cmd, out);
    }
    snprintf(p1, sizeof p1, "%s/v1/sweep.csv", dir);
    snprintf(p2, sizeof p2, "%s/v2/sweep.csv", dir);
    {
        size_t n1 = 0, n2 = 0;
        char *a = hwt_read_file(p1, &n1), *b = hwt_read_file(p2, &n2);
        assert_non_null(a);
        assert_non_null(b);
        assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
        assert_true(strncmp(a, "gains,initial.qd.x,outcome,status,time_s,distance_m,speed_m_s,steps,"
                               "strides,cot,r_angles,r_moments\n", 92) == 0);
        free(a);
        free(b);
    }
    snprintf(cmd, sizeof cmd, "sweep --vary gains=0.98:1.02 --vary push.force=-50:50 --seeds 3 "
                              "--duration 1.2 --out %s/s", dir);
    if (hwt_run(cmd, out, sizeof out) != 0)
        fail_msg("%s: %s", cmd, out);
    assert_non_null(strstr(out, "3 walks of 1.2 s"));
    static const struct {
        const char *args, *expect;
    } vbad[] = {
        {"sweep --vary gains --out /tmp/x", "--vary 'gains': expected NAME=LO:HI or NAME=LO:HI:N"},
        {"sweep --vary gains=1:2 --out /tmp/x", "LO:HI alone needs --seeds K"},
        {"sweep --vary gains=1:2:0 --out /tmp/x", "N must be an integer 1..1000"},
        {"sweep --vary gains=1:2:2 --param gains --from 1 --to 2 --steps 2 --out /tmp/x", "not both"},
        {"sweep --vary a=1:2:2 --vary b=1:2:2 --vary c=1:2:2 --vary d=1:2:2 --vary e=1:2:2 --out /tmp/x",
         "at most 4 axes"},
        {"sweep --vary gains=1:2:2 --seeds 0 --out /tmp/x", "--seeds: expected 1..100000"},
        {"sweep --vary gains=1:2:2 --color red --out /tmp/x", "--color: expected speed or cot"},
    };
    for (size_t i = 0; i < sizeof vbad / sizeof vbad[0]; i++) {
        int st = hwt_run(vbad[i].args, out, sizeof out);
        if (st != 2 || !strstr(out, vbad[i].expect) || !strstr(out, "usage:"))
            fail_msg("'%s': exit %d, '%s' (expected 2 and '%s')", vbad[i].args, st, out, vbad[i].expect);
    }
    snprintf(cmd, sizeof cmd, "sweep --vary ground.terrain.step.hieght=0:1:2 --out %s/x", dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 1);
    assert_non_null(strstr(out, "ground.terrain.step.height"));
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
        cmocka_unit_test(test_samples),
        cmocka_unit_test(test_parse_vary),
        cmocka_unit_test(test_bad_axes),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
