/* The robustness check (study/robust.h, `hillwalk robust`):
 *  - the perturbation: σ = ±1, a pure function of name and trial, balanced over trials and
 *    independent between names; a trial moves every named parameter of the loaded model by exactly
 *    the relative scale (read back with hw_walker_get_param), the HAT angle by ± the offset;
 *  - trial 0 and scale 0 are the walk as loaded, bit for bit (against a plain hw_walker_run), and
 *    the walks are the same with 1 and 2 worker processes;
 *  - independent truth about the shipped walkers: the Chapter 3 walker's starting walker
 *    (endo2012_p1_walker.yaml, found by continuation: a knife-edge walker, which also falls at 10×
 *    tighter tolerances) falls in some of 6 copies at 1e-13, while the spec-AP variant's optimum
 *    (the lead's probe: all 27 parameters × (1 ± k·1e-13) left it walking in 6 of 6) walks 20 s
 *    in all 6;
 *  - bad input: a file with neither set: nor parameters:, a name the model does not know, with
 *    file:line; the command's usage errors exit 2, runtime errors 1. */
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
#include "gait/refdata.h"
#include "model/walker.h"
#include "study/robust.h"
#include "test/util.h"

static hw_walker_model M, M2;
static hw_robust_keys K;
static hw_refdata REF;

static void test_sign(void **state)
{
    (void)state;
    int plus = 0, agree = 0;
    for (int k = 1; k <= 2000; k++) {
        int a = hw_robust_sign("controllers.terms.sol_kf.kp", k);
        int b = hw_robust_sign("controllers.terms.gas_kf.kp", k);
        assert_true(a == 1 || a == -1);
        assert_int_equal(a, hw_robust_sign("controllers.terms.sol_kf.kp", k)); /* pure */
        plus += a > 0;
        agree += a == b;
    }
    /* a fair coin: 2000 tosses within 4.5 sigma (sigma 22) of 1000 */
    assert_in_range(plus, 900, 1100);
    assert_in_range(agree, 900, 1100);
    assert_true(hw_robust_factor("x", 0, 0.5) == 1.0);
    double f = hw_robust_factor("x", 3, 1e-3);
    assert_true(f == 1.0 + 1e-3 || f == 1.0 - 1e-3);
}

static void test_apply_exact(void **state)
{
    (void)state;
    char err[1024];
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    assert_int_equal(hw_robust_keys_load(&K, "data/studies/gh2010_reflex.yaml", err, sizeof err), 0);
    assert_int_equal(K.n, 8);
    assert_int_equal(hw_robust_keys_values(&K, &M, err, sizeof err), 0);
    assert_true(K.value[0] == 1.2); /* controllers.terms.sol_kf.kp as published */
    M2 = M;
    assert_int_equal(hw_robust_apply(&M2, &K, 5, 1e-3, 2e-9, err, sizeof err), 0);
    for (int i = 0; i < K.n; i++) {
        double v;
        assert_int_equal(hw_walker_get_param(&M2, K.key[i], &v, err, sizeof err), 0);
        double want = K.value[i] * (1.0 + 1e-3 * hw_robust_sign(K.key[i], 5));
        if (v != want)
            fail_msg("%s: %.17g, expected %.17g", K.key[i], v, want);
    }
    assert_true(fabs(fabs(M2.skel.q0[2] - M.skel.q0[2]) - 2e-9) < 1e-15);
    /* the prosthesis controller's parameters are numbers a check can perturb */
    double kag;
    assert_int_equal(hw_walker_model_load(&M, "data/models/endo2012_amputee_walker.yaml", NULL, err,
                                          sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&M, "prosthesis.params.k_ag", 31.5, err, sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&M, "prosthesis.params.k_ag", &kag, err, sizeof err), 0);
    assert_true(kag == 31.5);
    /* a params file's keys: run.* and integrator.* are not perturbed */
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_keys"), 0);
    snprintf(path, sizeof path, "%s/p.yaml", dir);
    assert_int_equal(hwt_write_file(path, "set:\n  run.duration: 3\n  integrator.rtol: 1e-6\n"
                                          "  controllers.terms.vas_kf.kp: 1.15\n"), 0);
    assert_int_equal(hw_robust_keys_load(&K, path, err, sizeof err), 0);
    assert_int_equal(K.n, 1);
    assert_string_equal(K.key[0], "controllers.terms.vas_kf.kp");
    assert_int_equal(K.line[0], 4);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void same_walk(const hw_robust_walk *a, const hw_robust_walk *b)
{
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->outcome, b->outcome);
    assert_true(a->time == b->time);
    assert_true(a->speed == b->speed);
    assert_true(a->cot == b->cot);
    assert_true(a->R_mean == b->R_mean || (isnan(a->R_mean) && isnan(b->R_mean)));
}

static void test_base_and_workers(void **state)
{
    (void)state;
    char err[1024];
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    M.duration = 3.0;
    assert_int_equal(hw_refdata_load(&REF, "data/reference/winter1991_normal.csv", err, sizeof err), 0);
    assert_int_equal(hw_robust_keys_load(&K, "data/studies/gh2010_reflex.yaml", err, sizeof err), 0);
    assert_int_equal(hw_robust_keys_values(&K, &M, err, sizeof err), 0);
    /* the plain walk */
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    static hw_gait_summary g;
    assert_int_equal(hw_gait_summarise_ref(&w, &REF, &g, err, sizeof err), 0);
    hw_robust_def d = {.trials = 3, .nscales = 2, .scale = {0.0, 0.02}, .tight = 0.1, .workers = 1,
                       .ref = &REF};
    hw_robust r1, r2;
    assert_int_equal(hw_robust_run(&r1, &M, &K, &d, err, sizeof err), 0);
    assert_int_equal(r1.base.outcome, w.outcome);
    assert_true(r1.base.time == w.t_end);
    assert_true(r1.base.speed == g.speed);
    assert_true(r1.base.cot == g.cot_metab);
    assert_true(r1.base.R_mean == g.R_angle_mean);
    hw_walker_deinit(&w);
    for (int k = 1; k <= 3; k++) /* scale 0: the walk as loaded */
        same_walk(hw_robust_at(&r1, 0, k), &r1.base);
    /* the tight walk is another walk, close to it */
    assert_int_equal(r1.tight.status, 0);
    assert_true(r1.tight.speed != r1.base.speed);
    assert_true(fabs(r1.tight.speed - r1.base.speed) < 1e-3);
    /* 2 % moves the walk */
    assert_true(hw_robust_at(&r1, 1, 1)->time != r1.base.time ||
                hw_robust_at(&r1, 1, 1)->speed != r1.base.speed);
    d.workers = 2;
    assert_int_equal(hw_robust_run(&r2, &M, &K, &d, err, sizeof err), 0);
    same_walk(&r1.base, &r2.base);
    same_walk(&r1.tight, &r2.tight);
    for (int s = 0; s < 2; s++)
        for (int k = 1; k <= 3; k++)
            same_walk(hw_robust_at(&r1, s, k), hw_robust_at(&r2, s, k));
    hw_robust_stats st;
    hw_robust_stats_of(hw_robust_at(&r1, 0, 1), 3, 1.0, 0.0, &st);
    assert_int_equal(st.n, 3);
    assert_int_equal(st.completed, r1.base.outcome == HW_WALKER_COMPLETED ? 3 : 0);
    assert_int_equal(st.in_window, st.completed);
    hw_robust_free(&r1);
    hw_robust_free(&r2);
}

/* N copies at scale S of params P on model F: how many walk 20 s. */
static int walked(const char *model, const char *params, int trials, double scale)
{
    char err[1024];
    assert_int_equal(hw_walker_model_load(&M, model, params, err, sizeof err), 0);
    assert_int_equal(hw_robust_keys_load(&K, params, err, sizeof err), 0);
    assert_int_equal(K.n, 27);
    assert_int_equal(hw_robust_keys_values(&K, &M, err, sizeof err), 0);
    assert_true(M.duration == 20.0);
    hw_robust_def d = {.trials = trials, .nscales = 1, .scale = {scale}, .workers = 2, .ref = NULL};
    hw_robust r;
    assert_int_equal(hw_robust_run(&r, &M, &K, &d, err, sizeof err), 0);
    assert_int_equal(r.base.outcome, HW_WALKER_COMPLETED);
    hw_robust_stats st;
    hw_robust_stats_of(r.walk, trials, 1.0, 0.0, &st);
    printf("# %s: %d of %d copies at %g walk 20 s\n", params, st.completed, trials, scale);
    hw_robust_free(&r);
    return st.completed;
}

static void test_knife_edge(void **state)
{
    (void)state;
    assert_true(walked("data/models/endo2012_walker.yaml", "data/params/endo2012_p1_walker.yaml", 6,
                       1e-13) < 6);
    assert_int_equal(walked("data/models/endo2012_walker_spec_ap.yaml",
                            "data/params/endo2012_spec_ap_p1_optimal.yaml", 6, 1e-13), 6);
}

static void test_bad_input(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024], want[600], args[2048], out[8192];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_bad"), 0);
    snprintf(path, sizeof path, "%s/none.yaml", dir);
    assert_int_equal(hwt_write_file(path, "# nothing to perturb\nname: x\n"), 0);
    assert_int_not_equal(hw_robust_keys_load(&K, path, err, sizeof err), 0);
    snprintf(want, sizeof want, "%s:2: neither 'set:'", path);
    if (strncmp(err, want, strlen(want)) != 0)
        fail_msg("'%s' (expected '%s...')", err, want);
    snprintf(path, sizeof path, "%s/unknown.yaml", dir);
    assert_int_equal(hwt_write_file(path, "set:\n  controllers.terms.sol_kf.kp: 1.2\n"
                                          "  controllers.terms.nope.kp: 1\n"), 0);
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    assert_int_equal(hw_robust_keys_load(&K, path, err, sizeof err), 0);
    assert_int_not_equal(hw_robust_keys_values(&K, &M, err, sizeof err), 0);
    snprintf(want, sizeof want, "%s:3: ", path);
    if (strncmp(err, want, strlen(want)) != 0 || !strstr(err, "controllers.terms.nope.kp"))
        fail_msg("'%s' (expected '%s... nope')", err, want);
    /* the command: the same message and exit 1; usage errors exit 2 */
    snprintf(args, sizeof args, "robust --perturb %s --out %s/o", path, dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    if (!strstr(out, want))
        fail_msg("'%s' (expected '%s')", out, want);
    const char *usage[] = {"robust", "robust --out x", "robust --perturb p --out x --trials 0",
                           "robust --perturb p --out x --scale 1.5", "robust --perturb p --out x --scale",
                           "robust --perturb p --out x --window 2:1", "robust --perturb p --out x --tight 1",
                           "robust --perturb p --out x --tolerances 0", "robust --perturb p --out x --frob 1"};
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        int st = hwt_run(usage[i], out, sizeof out);
        if (st != 2 || !strstr(out, "usage:"))
            fail_msg("'%s': exit %d, output '%s'", usage[i], st, out);
    }
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sign),
        cmocka_unit_test(test_apply_exact),
        cmocka_unit_test(test_base_and_workers),
        cmocka_unit_test(test_knife_edge),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("perturb", tests, NULL, NULL);
}
