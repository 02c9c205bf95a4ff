/* Participant scaling against dimensional analysis (model/walker.h hw_walker_model_load_as,
 * `anthropometry: {similarity: froude}`): with gravity fixed, a body scaled by λ in length and μ in
 * mass whose forces scale by μ, lengths by λ and times by √λ obeys the same equations in the units
 * (λ, μ, √λ) — so participant 1's walker scaled to participant 5 must walk participant 1's gait:
 * the same joint angles at times √λ as late, the hip λ as far, the metabolic energy μλ as large,
 * the same state transitions at times √λ as late.  Any rule the scaling misses (a stiffness per kg
 * instead of per kg·m, an absolute delay or ground speed) breaks the match within a stride.  Also the
 * parameter reader (hw_walker_get_param) and a parameter file applied for the model's own body
 * (hw_walker_model_load_as_base_params). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/walker.h"

#define ENDO "data/models/endo2012_walker_spec_ap.yaml"
#define P1OPT "data/params/endo2012_spec_ap_p1_optimal.yaml"

static hw_walker_model A, B;
static hw_walker WA, WB;

/* Participant 1's optimum (81.9 kg, leg 0.99 m) and the same walker scaled to participant 5
 * (50.1 kg, 0.75 m): 3 s against 3 √λ s, sampled at 1 ms against √λ ms. */
static void test_similar_walk(void **state)
{
    (void)state;
    char err[1024];
    const double lam = 0.75 / 0.99, mu = 50.1 / 81.9, rt = sqrt(lam);
    if (hw_walker_model_load(&A, ENDO, P1OPT, err, sizeof err) != 0 ||
        hw_walker_model_load_as_base_params(&B, ENDO, P1OPT, 50.1, 0.75, err, sizeof err) != 0)
        fail_msg("%s", err);
    /* tolerances 100× tighter than the model's: the match then holds to ~1e-5 rad (at the model's
     * own 1e-6 the two integrations drift apart by ~2e-3 rad in 3 s, 2e-4 at 1e-7: numerical, it
     * shrinks with the tolerance) */
    hw_walker_model *ms[2] = {&A, &B};
    for (int k = 0; k < 2; k++) {
        ms[k]->cfg.rtol *= 0.01;
        ms[k]->cfg.atol *= 0.01;
        ms[k]->atol_q *= 0.01;
        ms[k]->atol_qd *= 0.01;
        ms[k]->atol_a *= 0.01;
        ms[k]->atol_lce *= 0.01;
        ms[k]->atol_energy *= 0.01;
    }
    A.duration = 3.0;
    B.duration = 3.0 * rt;
    B.output_dt = A.output_dt * rt;
    assert_int_equal(hw_walker_init(&WA, &A, err, sizeof err), 0);
    assert_int_equal(hw_walker_init(&WB, &B, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&WA), 0);
    assert_int_equal(hw_walker_run(&WB), 0);
    assert_int_equal(WA.outcome, HW_WALKER_COMPLETED);
    assert_int_equal(WB.outcome, HW_WALKER_COMPLETED);
    const int n = WA.nrec < WB.nrec ? WA.nrec : WB.nrec;
    assert_true(n > 2900);
    double dq = 0, dx = 0, de = 0;
    for (int i = 0; i < n; i++) {
        const hw_walker_sample *a = &WA.rec[i], *b = &WB.rec[i];
        if (fabs(b->t - rt * a->t) > 1e-9)
            fail_msg("sample %d at %.12g s and %.12g s (expected the second √λ times the first)", i,
                     a->t, b->t);
        for (int q = 2; q < WA.nq; q++)
            dq = fmax(dq, fabs(b->q[q] - a->q[q]));
        dx = fmax(dx, fabs(b->q[0] / lam - a->q[0]));
        de = fmax(de, fabs(b->metab / (mu * lam) - a->metab) / fmax(1.0, a->metab));
    }
    /* a missing rule (an absolute delay, ground speed or soft-limit rate, a stiffness per kg
     * instead of per kg·m) gives degrees within a stride */
    if (!(dq < 1e-4 && dx < 1e-4 && de < 1e-4))
        fail_msg("scaled walk differs: angles by %.3g rad, hip travel by %.3g m (in participant 1 "
                 "units), metabolic energy by %.3g (relative)", dq, dx, de);
    assert_true(WA.rec[n - 1].q[0] > 3.0); /* it walked */
    /* the same state transitions at √λ times the times */
    assert_true(WA.cd.nlog > 20);
    assert_int_equal(WA.cd.nlog, WB.cd.nlog);
    for (int i = 0; i < WA.cd.nlog; i++) {
        const hw_ctrl_record *a = &WA.cd.log[i], *b = &WB.cd.log[i];
        assert_int_equal(a->machine, b->machine);
        assert_int_equal(a->leg, b->leg);
        assert_int_equal(a->to, b->to);
        if (fabs(b->t - rt * a->t) > 2e-3)
            fail_msg("transition %d at %.6g s and %.6g s (expected %.6g)", i, a->t, b->t, rt * a->t);
    }
    hw_walker_deinit(&WA);
    hw_walker_deinit(&WB);
}

/* The scaled values themselves, read back by their parameter paths. */
static void test_scaled_values(void **state)
{
    (void)state;
    char err[1024];
    const double lam = 0.75 / 0.99, mu = 50.1 / 81.9;
    if (hw_walker_model_load(&A, ENDO, P1OPT, err, sizeof err) != 0 ||
        hw_walker_model_load_as_base_params(&B, ENDO, P1OPT, 50.1, 0.75, err, sizeof err) != 0)
        fail_msg("%s", err);
    static const struct {
        const char *path;
        double mass_exp, length_exp;
    } rule[] = {
        {"secs.AD_$leg.stiffness", 1, 1},           /* N·m/rad */
        {"secs.KHP_$leg.stiffness", 1, -1},         /* N/m */
        {"muscles.list.AP_$leg.k_se", 1, -1},
        {"muscles.list.HE_$leg.Fmax", 1, 0},
        {"muscles.list.AP_$leg.l_opt", 0, 1},
        {"muscles.list.AP_$leg.v_max", 0, -0.5},    /* l_opt/s */
        {"muscles.list.AP_$leg.tau", 0, 0.5},
        {"ligaments.lig_$leg.stiffness", 1, 1},
        {"ligaments.lig_$leg.angle", 0, 0},
        {"achilles.achilles_l.stiffness", 1, -1},
        {"controllers.terms.ap_f.delay+controllers.terms.ap_v.delay", 0, 0.5},
        {"controllers.terms.hat_pd.kd", 0, 0.5},
        {"controllers.terms.hat_pd.kp", 0, 0},
        {"controllers.terms.ankle_pd.kp", 1, 1},     /* an ideal torque, N·m/rad */
        {"controllers.terms.ankle_pd.kd", 1, 1.5},
        {"state_machines.knee.transitions.theta_k.ref", 0, 0},
        {"run.fall_height", 0, 1},
    };
    for (size_t i = 0; i < sizeof rule / sizeof rule[0]; i++) {
        double a, b;
        if (hw_walker_get_param(&A, rule[i].path, &a, err, sizeof err) != 0 ||
            hw_walker_get_param(&B, rule[i].path, &b, err, sizeof err) != 0)
            fail_msg("%s", err);
        const double want = a * pow(mu, rule[i].mass_exp) * pow(lam, rule[i].length_exp);
        if (!(fabs(b - want) <= 1e-12 * fabs(want)))
            fail_msg("%s: %.12g for participant 5, expected %.12g (participant 1's %.12g × μ^%g λ^%g)",
                     rule[i].path, b, want, a, rule[i].mass_exp, rule[i].length_exp);
    }
    /* the shipped optimum read back as written */
    double v;
    assert_int_equal(hw_walker_get_param(&A, "secs.AD_$leg.stiffness", &v, err, sizeof err), 0);
    assert_true(v == 1029.8730384431699);
    assert_int_equal(hw_walker_get_param(&A, "controllers.terms.thigh_pd1.kp+controllers.terms."
                                             "thigh_pd2.kp", &v, err, sizeof err), 0);
    assert_true(v == 0.9233492067166793);
    /* unknown paths, and '+'-joined paths that differ */
    assert_int_equal(hw_walker_get_param(&A, "secs.XX_$leg.stiffness", &v, err, sizeof err),
                     HW_ERR_NOTFOUND);
    assert_non_null(strstr(err, "secs.XX_l.stiffness"));
    assert_int_equal(hw_walker_get_param(&A, "controllers.terms.hat_pd.kp+controllers.terms.hat_pd.kd",
                                         &v, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "differ"));
    /* without a participant the base-params loader is the plain one */
    assert_int_equal(hw_walker_model_load_as_base_params(&B, ENDO, P1OPT, 0, 0, err, sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&B, "secs.AD_$leg.stiffness", &v, err, sizeof err), 0);
    assert_true(v == 1029.8730384431699);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scaled_values),
        cmocka_unit_test(test_similar_walk),
    };
    return cmocka_run_group_tests_name("similarity", tests, NULL, NULL);
}
