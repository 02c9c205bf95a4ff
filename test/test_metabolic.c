/* Muscle metabolics (thesis Eq. 3.13): Minetti & Alexander 1997 P(u) against hand-computed values,
 * its lengthening branch, Umberger 2003 and Bhargava 2004 closed forms, and the cost of an isometric
 * contraction integrated as a quadrature state with the CVODE driver. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/sim.h"
#include "muscle/muscle.h"

static hw_hill_params sol(void)
{
    hw_hill_params p = hw_hill_default_params();
    p.Fmax = 4000;
    p.l_opt = 0.04;
    p.v_max = 6 * 0.04;
    p.l_slack = 0.26;
    p.slow_twitch = 0.89;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    return p;
}

/* P(u) = (0.054 + 0.506u + 2.46u²)/(1 − 1.13u + 12.8u² − 1.64u³), by hand:
 *   u = 0:   0.054/1                                                    = 0.054
 *   u = 0.5: (0.054 + 0.253 + 0.615)/(1 − 0.565 + 3.2 − 0.205) = 0.922/3.43 = 0.268804664723...
 *   u = 1:   (0.054 + 0.506 + 2.46)/(1 − 1.13 + 12.8 − 1.64)   = 3.02/11.03 = 0.273798730734...
 * Tolerance: rounding of a rational function, 1e-15. */
static void test_minetti_published_values(void **state)
{
    (void)state;
    assert_true(fabs(hw_metab_minetti_P(0.0) - 0.054) < 1e-15);
    assert_true(fabs(hw_metab_minetti_P(0.5) - 0.922 / 3.43) < 1e-15);
    assert_true(fabs(hw_metab_minetti_P(1.0) - 3.02 / 11.03) < 1e-15);
    /* clamp at u = 1 */
    assert_true(fabs(hw_metab_minetti_P(3.0) - 3.02 / 11.03) < 1e-15);
}

/* Lengthening branch (documented in metabolic.c): the rational function continued to its minimum at
 * u* ≈ −0.1219 (P = 0.0216942) and held beyond; continuous at 0, flat at u*, never above P(0),
 * finite for any input. */
static void test_minetti_lengthening_branch(void **state)
{
    (void)state;
    const double u = -0.05;
    const double hand = (0.054 - 0.0253 + 2.46 * 0.0025) / (1 + 0.0565 + 12.8 * 0.0025 + 1.64 * 1.25e-4);
    assert_true(fabs(hw_metab_minetti_P(u) - hand) < 1e-15);
    assert_true(fabs(hw_metab_minetti_P(-1e-12) - 0.054) < 1e-11);
    const double Pstar = hw_metab_minetti_P(-0.12191203558926104);
    assert_true(fabs(Pstar - 0.021694185597) < 1e-11);
    assert_true(fabs(hw_metab_minetti_P(-0.5) - Pstar) < 1e-15);
    assert_true(fabs(hw_metab_minetti_P(-1.0) - Pstar) < 1e-15);
    assert_true(fabs(hw_metab_minetti_P(-1e9) - Pstar) < 1e-15);
    assert_true(isfinite(hw_metab_minetti_P(NAN)));
    /* continuity near u* (a kink would show as a jump in the difference quotient) and bounds */
    double prev = hw_metab_minetti_P(-1.0);
    for (int i = 0; i <= 20000; i++) {
        double x = -1.0 + i * 1e-4, P = hw_metab_minetti_P(x);
        assert_true(fabs(P - prev) < 1e-4); /* |P'| < 0.6 on [−1, 1], step 1e-4 */
        assert_true(P > 0.02 && P <= 0.274);
        if (x < 0) assert_true(P <= 0.054 + 1e-15);
        prev = P;
    }
}

/* m = ρ·(Fmax/σ)·l_opt = 1059.7·(4000/0.25e6)·0.04 = 0.6782080 kg for SOL. */
static void test_muscle_mass(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    assert_true(fabs(hw_metab_muscle_mass(&p) - 0.678208) < 1e-12);
    p.mass = 1.5;
    assert_true(fabs(hw_metab_muscle_mass(&p) - 1.5) < 1e-15);
}

/* Eq. 3.13 rate: P(−v/v_max)·a·Fmax·v_max (hw_metab_in: v_n = v/v_max). */
static void test_minetti_rate(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    hw_metab_in in = {.stim = 0.5, .a = 0.5, .l_ce = p.l_opt, .v_n = -0.5, .F_ce = 0, .f_l = 1};
    double r = hw_metab_rate(HW_METAB_MINETTI, &p, &in);
    assert_true(fabs(r - 0.922 / 3.43 * 0.5 * p.Fmax * p.v_max) < 1e-12 * r);
    in.a = 0;
    assert_true(hw_metab_rate(HW_METAB_MINETTI, &p, &in) == 0.0);
}

/* hw_metab_rate (Minetti) against Eq. 3.13 written out, P(−v_CE/v_max)·a·Fmax·v_max, at 20 000
 * random states (v_CE from −1.2 to 1.2 v_max: both clamps of P; a from −0.05: the negative part;
 * Fmax and v_max of two muscles), with v_n = v_CE/v_max as hw_hill_derivs forms it.  Tolerance
 * 4 eps relative: the law multiplies a by Fmax·v_max formed once (hw_hill_finalize).  A parameter
 * set changed without hw_hill_finalize (stale Fmax·v_max) fails it, so the test can fail. */
static void test_minetti_rate_law(void **state)
{
    (void)state;
    const double eps = 2.220446049250313e-16;
    hw_hill_params ps[2] = {sol(), sol()};
    ps[1].Fmax = 1275.0;
    ps[1].v_max = 12 * 0.09;
    assert_int_equal(hw_hill_finalize(&ps[1], NULL, 0), 0);
    uint64_t r = 777;
    long stale_fail = 0, n = 0;
    for (int k = 0; k < 2; k++) {
        const hw_hill_params *p = &ps[k];
        hw_hill_params stale = *p;
        stale.Fmax *= 1.001; /* not finalized again */
        for (int it = 0; it < 10000; it++) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            const double u1 = (double)(r >> 11) * 0x1.0p-53;
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            const double u2 = (double)(r >> 11) * 0x1.0p-53;
            const double v_ce = p->v_max * (2.4 * u1 - 1.2), a = 1.05 * u2 - 0.05;
            const hw_metab_in in = {.stim = u2, .a = a, .l_ce = p->l_opt, .v_n = v_ce / p->v_max,
                                    .F_ce = 0.0, .f_l = 1.0};
            const double want = hw_metab_minetti_P(-v_ce / p->v_max) * fmax(a, 0.0) * p->Fmax * p->v_max;
            const double got = hw_metab_rate(HW_METAB_MINETTI, p, &in);
            assert_true(fabs(got - want) <= 4 * eps * want);
            const double want_s = hw_metab_minetti_P(-v_ce / p->v_max) * fmax(a, 0.0) * stale.Fmax * p->v_max;
            stale_fail += fabs(hw_metab_rate(HW_METAB_MINETTI, &stale, &in) - want_s) > 4 * eps * want_s;
            n += a > 0;
        }
    }
    assert_true(stale_fail == n);
}

/* Umberger et al. 2003, hand-computed:
 *   isometric at l_opt, u = a = 1, 50 % FT: ḣ = (1.28·50 + 25)·1·1.5 = 133.5 W/kg, ẇ = 0;
 *   shortening at ṽ = −2 l_opt/s (ṽ_max,FT = 12, ṽ_max,ST = 4.8): α_ST = 100/4.8, α_FT = 153/12,
 *     ḣ_SL = (α_ST·2·0.5 + α_FT·2·0.5)·1²·1.5 = 50.375 W/kg, ẇ = F_CE·2·l_opt/m;
 *   at rest (u = a = 0) the heat floor of 1 W/kg applies;
 *   beyond l_opt (f_l = 0.6): ḣ_AM × (0.4 + 0.6·0.6). */
static void test_umberger_closed_forms(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    p.v_max = 12 * p.l_opt;
    p.slow_twitch = 0.5;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    const double m = hw_metab_muscle_mass(&p);
    hw_metab_in in = {1, 1, p.l_opt, 0, p.Fmax, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_UMBERGER, &p, &in) - m * 133.5) < 1e-9);
    in.v_n = -2 * p.l_opt / p.v_max; /* −2 l_opt/s */
    in.F_ce = 1000;
    double want = m * (133.5 + (100.0 / 4.8 + 153.0 / 12.0) * 1.5) + 1000 * 2 * p.l_opt;
    assert_true(fabs(want - (m * (133.5 + 50.375) + 80.0)) < 1e-9); /* the hand value above */
    assert_true(fabs(hw_metab_rate(HW_METAB_UMBERGER, &p, &in) - want) < 1e-9);
    hw_metab_in rest = {0, 0, p.l_opt, 0, 0, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_UMBERGER, &p, &rest) - m * 1.0) < 1e-12);
    hw_metab_in longer = {1, 1, 1.2 * p.l_opt, 0, 0, 0.6};
    assert_true(fabs(hw_metab_rate(HW_METAB_UMBERGER, &p, &longer) - m * 133.5 * 0.76) < 1e-9);
    /* A = (u + a)/2 when the excitation is below the activation (deactivating) */
    hw_metab_in deact = {0.2, 0.6, p.l_opt, 0, 0, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_UMBERGER, &p, &deact) - m * 89 * pow(0.4, 0.6) * 1.5) < 1e-9);
}

/* Bhargava et al. 2004, hand-computed with r = 0.5, u = 1 (sin(π/2) = 1, 1 − cos(π/2) = 1):
 *   isometric at l_opt: Ȧ + Ṁ = m·(40·0.5 + 133·0.5 + 74·0.5 + 111·0.5) = 179·m;
 *   at 1.25 l_opt the maintenance factor is 0.5: m·(86.5 + 46.25);
 *   shortening v = −0.1 m/s, a = 1, f_l = 1, F_CE = 2000: Ṡ = (0.16·4000 + 0.18·2000)·0.1 = 100 W,
 *   Ẇ = 2000·0.1 = 200 W. */
static void test_bhargava_closed_forms(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    p.slow_twitch = 0.5;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    const double m = hw_metab_muscle_mass(&p);
    hw_metab_in in = {1, 1, p.l_opt, 0, p.Fmax, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_BHARGAVA, &p, &in) - 179 * m) < 1e-9);
    in.l_ce = 1.25 * p.l_opt;
    assert_true(fabs(hw_metab_rate(HW_METAB_BHARGAVA, &p, &in) - m * (86.5 + 46.25)) < 1e-9);
    hw_metab_in sh = {1, 1, p.l_opt, -0.1 / p.v_max, 2000, 1}; /* v_CE = −0.1 m/s */
    assert_true(fabs(hw_metab_rate(HW_METAB_BHARGAVA, &p, &sh) - (179 * m + 100 + 200)) < 1e-9);
    /* lengthening: Ṡ = −0.157·F_CE·v, Ẇ = −F_CE·v */
    hw_metab_in le = {1, 1, p.l_opt, 0.1 / p.v_max, 2000, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_BHARGAVA, &p, &le) - (179 * m - 0.157 * 2000 * 0.1 - 200)) < 1e-9);
    hw_metab_in off = {0, 0, p.l_opt, 0, 0, 1};
    assert_true(fabs(hw_metab_rate(HW_METAB_BHARGAVA, &p, &off)) < 1e-15);
}

static void test_kind_names(void **state)
{
    (void)state;
    hw_metab_kind k;
    assert_int_equal(hw_metab_kind_parse("umberger", &k), 0);
    assert_int_equal(k, HW_METAB_UMBERGER);
    assert_int_equal(hw_metab_kind_parse("bhargava", &k), 0);
    assert_int_equal(k, HW_METAB_BHARGAVA);
    assert_int_equal(hw_metab_kind_parse("minetti", &k), 0);
    assert_int_equal(k, HW_METAB_MINETTI);
    assert_int_equal(hw_metab_kind_parse("x", &k), HW_ERR_NOTFOUND);
    assert_string_equal(hw_metab_kind_name(HW_METAB_BHARGAVA), "bhargava");
}

/* ---- isometric contraction integrated with the CVODE driver ---------------------------------- */

typedef struct iso_ctx {
    hw_hill_params p;
    double l_mtu, stim;
} iso_ctx;

/* y = (a, l_CE, E): the MTU state and the metabolic energy quadrature. */
static int iso_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    const iso_ctx *c = user;
    hw_hill_out o;
    int st = hw_hill_derivs(&c->p, c->l_mtu, c->stim, y[0], y[1], &o);
    yd[0] = o.da;
    yd[1] = o.dl_ce;
    hw_metab_in in = hw_metab_in_from(&o, y[0], y[1]);
    yd[2] = hw_metab_rate(HW_METAB_MINETTI, &c->p, &in);
    return st;
}

/* From the static equilibrium (a = S, v_CE = 0) the cost over T is a·Fmax·|v_max|·P(0)·T exactly;
 * CVODE at rtol 1e-9 reproduces it to < 1e-7 relative (the state does not move; only the quadrature
 * integrates a constant).  From rest (a = 0.01, slack tendon), the cost of the last second, after
 * 300 activation time constants, equals the same closed form to 1e-5 (CE transient decayed). The
 * declared Jacobian pattern (ȧ: a; l̇_CE and Ė: a, l_CE) is checked against finite differences. */
static void test_isometric_cost_cvode(void **state)
{
    (void)state;
    iso_ctx c = {sol(), 0.30, 0.6};
    const double T = 2.0, closed = c.stim * c.p.Fmax * c.p.v_max * hw_metab_minetti_P(0) * T;
    for (int solver = 0; solver < 2; solver++) {
        hw_sim_config cfg = hw_sim_default_config();
        cfg.rtol = 1e-9;
        cfg.atol = 1e-12;
        cfg.solver = solver ? HW_SOLVER_DENSE : HW_SOLVER_KLU;
        char err[256];
        hw_sim *sim = hw_sim_create(&cfg, iso_rhs, &c, err, sizeof err);
        assert_non_null(sim);
        int ia = hw_sim_add_part(sim, "a", 1), il = hw_sim_add_part(sim, "l_ce", 1);
        int ie = hw_sim_add_part(sim, "energy", 1);
        assert_true(ia == 0 && il == 1 && ie == 2);
        assert_int_equal(hw_sim_depends(sim, il, 1, ia, 2), 0);
        assert_int_equal(hw_sim_depends(sim, ie, 1, ia, 2), 0);
        double leq;
        assert_int_equal(hw_hill_equilibrium(&c.p, c.l_mtu, c.stim, &leq), 0);
        double y0[3] = {c.stim, leq, 0};
        assert_int_equal(hw_sim_start(sim, 0, y0), 0);
        int row = -1, col = -1;
        assert_int_equal(hw_sim_check_pattern(sim, 0, y0, 1e-9, &row, &col), 0);
        assert_int_equal(hw_sim_run(sim, T), HW_SIM_REACHED_END);
        const double *y = hw_sim_state(sim);
        assert_true(fabs(y[2] - closed) < 1e-7 * closed);

        /* from rest */
        double y1[3] = {0.01, c.l_mtu - c.p.l_slack, 0};
        assert_int_equal(hw_sim_start(sim, 0, y1), 0);
        assert_int_equal(hw_sim_run(sim, 3.0), HW_SIM_REACHED_END);
        double E3 = hw_sim_state(sim)[2];
        assert_int_equal(hw_sim_run(sim, 4.0), HW_SIM_REACHED_END);
        double E4 = hw_sim_state(sim)[2];
        assert_true(fabs((E4 - E3) - closed / T) < 1e-5 * closed / T);
        hw_sim_destroy(&sim);
        assert_null(sim);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_minetti_published_values),
        cmocka_unit_test(test_minetti_lengthening_branch),
        cmocka_unit_test(test_muscle_mass),
        cmocka_unit_test(test_minetti_rate),
        cmocka_unit_test(test_minetti_rate_law),
        cmocka_unit_test(test_umberger_closed_forms),
        cmocka_unit_test(test_bhargava_closed_forms),
        cmocka_unit_test(test_kind_names),
        cmocka_unit_test(test_isometric_cost_cvode),
    };
    return cmocka_run_group_tests_name("metabolic", tests, NULL, NULL);
}
