/* Hill MTU laws (thesis Eq. 3.1–3.4, GH2010), force-velocity inversion, isometric and quick-release
 * behaviour, MTU geometry (virtual work, GH2010 sign conventions) and the `muscles:` reader. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/sim.h"
#include "muscle/muscle.h"

/* SOL of GH2010 with the thesis's N = 1.8 unless a test changes it. */
static hw_hill_params sol(void)
{
    hw_hill_params p = hw_hill_default_params();
    p.Fmax = 4000;
    p.l_opt = 0.04;
    p.v_max = 6 * 0.04;
    p.l_slack = 0.26;
    p.N = 1.8;
    return p;
}

static void test_defaults_valid(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    char err[256];
    assert_int_equal(hw_hill_check(&p, err, sizeof err), 0);
    p.l_opt = 0;
    assert_int_equal(hw_hill_check(&p, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "l_opt"));
    p = sol();
    p.se_kind = HW_SE_LINEAR; /* k_se = 0 */
    assert_int_equal(hw_hill_check(&p, err, sizeof err), HW_ERR_INVALID);
    p = sol();
    p.Fmax = NAN;
    assert_int_equal(hw_hill_check(&p, err, sizeof err), HW_ERR_INVALID);
}

/* Eq. 3.2: c = ln 0.05 makes f_l(l_opt(1 ± w)) = 0.05 exactly; only rounding (1e-14). */
static void test_force_length(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    assert_true(fabs(hw_hill_fl(&p, p.l_opt) - 1.0) < 1e-15);
    assert_true(fabs(hw_hill_fl(&p, p.l_opt * (1 + p.w)) - 0.05) < 1e-14);
    assert_true(fabs(hw_hill_fl(&p, p.l_opt * (1 - p.w)) - 0.05) < 1e-14);
    /* symmetric bell, decreasing away from l_opt */
    assert_true(hw_hill_fl(&p, 1.1 * p.l_opt) < 1.0);
    assert_true(fabs(hw_hill_fl(&p, 1.2 * p.l_opt) - hw_hill_fl(&p, 0.8 * p.l_opt)) < 1e-15);
}

/* Eq. 3.3 special values; tolerances are rounding (1e-14). */
static void test_force_velocity(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    const double V = p.v_max;
    assert_true(fabs(hw_hill_fv(&p, 0.0) - 1.0) < 1e-15);
    assert_true(fabs(hw_hill_fv(&p, -V)) < 1e-15);
    assert_true(fabs(hw_hill_fv(&p, -2 * V)) < 1e-15); /* beyond v_max shortening: no force */
    /* thesis: N is the force reached at a lengthening velocity −v_max(thesis) = +V */
    assert_true(fabs(hw_hill_fv(&p, V) - p.N) < 1e-14);
    /* the thesis law tends to N + (N−1)/(7.56K) (1.821): at 0.5V it is already within 2 % of N */
    assert_true(fabs(hw_hill_fv(&p, 0.5 * V) - p.N) < 0.02 * p.N);
    /* Hill branch against the classical hyperbola (F + a)(v + b) = (F0 + a)b with a = F0/K,
     * b = V/K: at v = −V/2, f = ((1 + 1/K)·(V/K)/(V/2 + V/K)) − 1/K */
    double f_hill = (1 + 1 / p.K) * (V / p.K) / (V / 2 + V / p.K) - 1 / p.K;
    assert_true(fabs(hw_hill_fv(&p, -V / 2) - f_hill) < 1e-14);
    /* monotone increasing on a dense grid, and C¹ at V (one-sided slopes agree to 1e-4 rel.: the
     * finite-difference error at h = 1e-7 V is ~1e-6) */
    double prev = -1;
    for (int i = 0; i <= 4000; i++) {
        double v = -1.5 * V + i * (11.0 * V) / 4000;
        double f = hw_hill_fv(&p, v);
        assert_true(isfinite(f));
        assert_true(f >= prev);
        prev = f;
    }
    double h = 1e-7 * V;
    double sl = (hw_hill_fv(&p, V) - hw_hill_fv(&p, V - h)) / h;
    double sr = (hw_hill_fv(&p, V + h) - hw_hill_fv(&p, V)) / h;
    assert_true(fabs(sl - sr) < 1e-4 * sl);
    /* regularised continuation stays bounded and finite up to and beyond its pole at 10 V */
    assert_true(isfinite(hw_hill_fv(&p, 10 * V)));
    assert_true(isfinite(hw_hill_fv(&p, 1e6 * V)));
}

/* Forward/inverse round trip of f_v itself: f → v → f over [0, 60] (the inverse is exact for
 * f ≤ N; the tanh/atanh pair loses ~1e-12 relative near saturation). */
static void test_fv_inverse_round_trip(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    for (int i = 0; i <= 60000; i++) {
        double f = i * 0.001;
        double v = hw_hill_fv_inverse(&p, f);
        assert_true(isfinite(v));
        assert_true(v >= -p.v_max && v <= (1 + HW_HILL_VSAT) * p.v_max);
        double back = hw_hill_fv(&p, v);
        if (f < 3.0) assert_true(fabs(back - f) < 1e-9 * (1 + f));
    }
    assert_true(fabs(hw_hill_fv_inverse(&p, -1.0) + p.v_max) < 1e-15);
    assert_true(isfinite(hw_hill_fv_inverse(&p, NAN)));
    assert_true(isfinite(hw_hill_fv_inverse(&p, 1e300)));
}

/* Force balance round trip on a dense grid of (a, l_CE, F), including a = 0 and f_l ≈ 0: build l_MTU
 * so that F_SE = F, evaluate the derivatives and check (i) all outputs finite, (ii) F_SE = F,
 * (iii) wherever the law is not regularised, (a·f_l·Fmax + F_PE)·f_v(v_CE) = F_SE + F_BE to 1e-9
 * relative (rounding through sqrt in hw_hill_se_length and the rational inverse), (iv) continuity in F:
 * between neighbouring forces 0.2 % Fmax apart v_CE changes by no more than the steepest slope of the
 * inverse law allows (a discontinuity anywhere, e.g. at f_v = 1, N or the floor, would fail). */
static void test_inversion_round_trip_grid(void **state)
{
    (void)state;
    for (int kind = 0; kind < 2; kind++) {
        hw_hill_params p = sol();
        if (kind == 1) {
            p.se_kind = HW_SE_LINEAR;
            p.k_se = 180000;
        }
        const double as[] = {0.0, 1e-6, 0.01, 0.1, 0.5, 1.0};
        for (size_t ia = 0; ia < sizeof as / sizeof as[0]; ia++) {
            for (int il = 0; il <= 60; il++) {
                double l_ce = p.l_opt * (0.1 + il * 0.03); /* 0.1 .. 1.9 l_opt: f_l down to 1e-7 */
                double v_prev = NAN;
                for (int iF = 0; iF <= 1000; iF++) {
                    double F = p.Fmax * iF * 0.002;
                    double l_mtu = l_ce + hw_hill_se_length(&p, F);
                    hw_hill_out o;
                    assert_int_equal(hw_hill_derivs(&p, l_mtu, 0.5, as[ia], l_ce, &o), 0);
                    const double v[] = {o.da, o.dl_ce, o.F_se, o.F_ce, o.F_pe, o.F_be, o.v_ce, o.f_l,
                                        o.f_v};
                    assert_true(hw_all_finite(v, 9));
                    assert_true(fabs(o.F_se - F) < 1e-9 * p.Fmax);
                    assert_true(o.v_ce >= -p.v_max && o.v_ce <= 10 * p.v_max);
                    if (o.regularised == 0) {
                        double lhs = (as[ia] * o.f_l * p.Fmax + o.F_pe) * hw_hill_fv(&p, o.v_ce);
                        assert_true(fabs(lhs - (o.F_se + o.F_be)) < 1e-9 * (o.F_se + o.F_be + 1));
                    }
                    /* Lipschitz continuity in F: the steepest slope of v(f) is at f = N,
                     * dv/df = v_max(1 + 7.56K)/(N − 1); a jump would break this bound */
                    double den = as[ia] * o.f_l * p.Fmax + o.F_pe;
                    if (den < HW_HILL_DEN_MIN * p.Fmax) den = HW_HILL_DEN_MIN * p.Fmax;
                    const double lip = p.v_max * (1 + 7.56 * p.K) / (p.N - 1);
                    if (!isnan(v_prev))
                        assert_true(fabs(o.v_ce - v_prev) <= lip * (0.002 * p.Fmax) / den * (1 + 1e-6) + 1e-12);
                    v_prev = o.v_ce;
                }
            }
        }
    }
}

/* a = 0 exactly with a slack and with a taut tendon, l_CE deep on both flanks, and bad input. */
static void test_degenerate_inputs(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    hw_hill_out o;
    /* slack tendon: v_CE = −v_max (f_v = 0), no NaN */
    assert_int_equal(hw_hill_derivs(&p, 0.2, 0.01, 0.0, p.l_opt, &o), 0);
    assert_true(fabs(o.v_ce + p.v_max) < 1e-15);
    /* taut tendon, a = 0, l_CE < l_opt (no PE): the denominator floor acts, v saturates < 10 v_max */
    assert_int_equal(hw_hill_derivs(&p, p.l_opt + p.l_slack * 1.04, 0.01, 0.0, 0.9 * p.l_opt, &o), 0);
    assert_true(o.regularised & 1);
    assert_true(o.v_ce > p.v_max && o.v_ce <= 10 * p.v_max);
    assert_true(fabs(o.F_ce) < 1e-12);
    /* stimulation clamp */
    assert_int_equal(hw_hill_derivs(&p, 0.3, 5.0, 0.2, p.l_opt, &o), 0);
    assert_true(fabs(o.stim - 1.0) < 1e-15 && fabs(o.da - 80.0) < 1e-12);
    assert_int_equal(hw_hill_derivs(&p, 0.3, -1.0, 0.2, p.l_opt, &o), 0);
    assert_true(fabs(o.stim - 0.01) < 1e-15);
    /* out of domain: recoverable (1), finite outputs */
    assert_int_equal(hw_hill_derivs(&p, 0.3, 0.5, 0.2, -0.01, &o), 1);
    assert_true(isfinite(o.dl_ce) && isfinite(o.da));
    assert_int_equal(hw_hill_derivs(&p, NAN, 0.5, 0.2, 0.04, &o), 1);
    assert_true(isfinite(o.dl_ce) && isfinite(o.F_se));
}

/* hw_hill_mtu_force is hw_hill_derivs' F_SE bit for bit (the walker's record and force sensors rely
 * on it): over a grid of MTU lengths (slack to 2x eps_ref stretch), CE lengths on both flanks,
 * activations including 0 and < 0, several stimulations, and the rejected inputs (F = 0).  Linear
 * SE law too.  A version that subtracted in another order or forgot the rejection would differ. */
static void test_mtu_force_matches_derivs(void **state)
{
    (void)state;
    for (int kind = 0; kind < 2; kind++) {
        hw_hill_params p = sol();
        if (kind) {
            p.se_kind = HW_SE_LINEAR;
            p.k_se = 2e5;
        }
        const double stims[3] = {0.0, 0.3, 1.0};
        long nonzero = 0;
        for (int il = 0; il <= 40; il++)
            for (int ic = 0; ic <= 30; ic++)
                for (int ia = 0; ia < 4; ia++)
                    for (int is = 0; is < 3; is++) {
                        const double lm = p.l_slack * (0.98 + 0.1 * il / 40.0) + p.l_opt;
                        const double lce = p.l_opt * (0.3 + 1.4 * ic / 30.0);
                        const double a = ia == 0 ? 0.0 : ia == 1 ? -0.01 : 0.3 * ia;
                        hw_hill_out o;
                        hw_hill_derivs(&p, lm, stims[is], a, lce, &o);
                        const double F = hw_hill_mtu_force(&p, lm, a, lce);
                        assert_memory_equal(&F, &o.F_se, sizeof F);
                        nonzero += F > 0;
                    }
        assert_true(nonzero > 1000); /* the grid reaches taut tendons, not only slack ones */
        const double bad[4][3] = {{NAN, 0.2, 0.04}, {0.3, INFINITY, 0.04}, {0.3, 0.2, -0.01},
                                  {0.3, 0.2, 0.0}};
        for (int b = 0; b < 4; b++) {
            hw_hill_out o;
            assert_int_equal(hw_hill_derivs(&p, bad[b][0], 0.5, bad[b][1], bad[b][2], &o), 1);
            assert_true(hw_hill_mtu_force(&p, bad[b][0], bad[b][1], bad[b][2]) == o.F_se);
            assert_true(o.F_se == 0.0);
        }
    }
}

/* (a, l_CE) of one MTU at fixed l_MTU and stimulation, integrated by the CVODE driver. */
typedef struct iso_ctx {
    hw_hill_params p;
    double l_mtu, stim;
} iso_ctx;

static int iso_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    const iso_ctx *c = user;
    hw_hill_out o;
    int st = hw_hill_derivs(&c->p, c->l_mtu, c->stim, y[0], y[1], &o);
    yd[0] = o.da;
    yd[1] = o.dl_ce;
    return st;
}

/* Isometric MTU at constant stimulation S: a → S and l_CE → the static equilibrium, where
 * F_SE = a·Fmax·f_l + F_PE (f_v = 1).  After 3 s (300 activation time constants, and > 30 of the
 * slowest CE time constant, ~0.1 s when approached from the shortening side) the residual is below
 * 1e-6·Fmax at rtol 1e-9; the check uses 1e-5·Fmax.  Three MTU lengths put the CE on the ascending
 * limb, near l_opt and on the PE (descending) side. */
static void test_isometric_settles(void **state)
{
    (void)state;
    const double lens[] = {0.285, 0.30, 0.325}; /* CE ends at 0.57, 0.81, 1.39 l_opt */
    const double stims[] = {0.2, 0.6, 1.0};
    for (int k = 0; k < 3; k++) {
        iso_ctx c = {sol(), lens[k], stims[k]};
        const hw_hill_params *pp = &c.p;
        hw_sim_config cfg = hw_sim_default_config();
        cfg.rtol = 1e-9;
        cfg.atol = 1e-12;
        char err[256];
        hw_sim *sim = hw_sim_create(&cfg, iso_rhs, &c, err, sizeof err);
        assert_non_null(sim);
        assert_int_equal(hw_sim_add_part(sim, "a", 1), 0);
        assert_int_equal(hw_sim_add_part(sim, "l_ce", 1), 1);
        assert_int_equal(hw_sim_depends(sim, 1, 1, 0, 2), 0);
        /* start with a slack tendon, so that the CE approaches equilibrium while shortening (the
         * eccentric branch is ~5x flatter and would converge slower) */
        double y0[2] = {0.01, lens[k] - pp->l_slack};
        assert_int_equal(hw_sim_start(sim, 0, y0), 0);
        assert_int_equal(hw_sim_run(sim, 3.0), HW_SIM_REACHED_END);
        double a = hw_sim_state(sim)[0], l = hw_sim_state(sim)[1];
        hw_sim_destroy(&sim);
        hw_hill_out o;
        hw_hill_derivs(pp, lens[k], stims[k], a, l, &o);
        assert_true(fabs(a - stims[k]) < 1e-8);
        double target = a * pp->Fmax * hw_hill_fl(pp, l) + hw_hill_pe_force(pp, l) - hw_hill_be_force(pp, l);
        assert_true(fabs(o.F_se - target) < 1e-5 * pp->Fmax);
        assert_true(fabs(o.v_ce) < 1e-5 * pp->v_max);
        assert_true(o.F_se > 0.05 * pp->Fmax); /* a real contraction, not a trivial zero */
        /* agrees with the bisection solver (1e-7 m: the CE's residual approach is ~1e-5 of 0.04 m
         * times the 1e-3 scale of the remaining exponential) */
        double leq;
        assert_int_equal(hw_hill_equilibrium(pp, lens[k], stims[k], &leq), 0);
        assert_true(fabs(leq - l) < 1e-7);
    }
}

/* Quick release against a constant load F_L (a = 1, l_CE near l_opt): the SE jumps to the length that
 * carries F_L, and the CE shortens at the Hill speed v = V(1 − f)/(1 + K f), f = F_L/(Fmax·f_l),
 * written here in Hill's own form (F + a)(v + b) = (F0 + a)·b, a = F0/K, b = V/K.  The release is
 * integrated for 20 ms with the MTU length moved so that F_SE stays F_L (the load does not
 * accelerate: massless), and the mean CE speed over the window is compared with the hyperbola at the
 * mean f_l: the O(Δf_l²) error of that average is < 0.5 % here, the tolerance is 1 %. */
static void test_quick_release_hill_hyperbola(void **state)
{
    (void)state;
    hw_hill_params p = sol();
    p.use_pe = 0;
    const double loads[] = {0.1, 0.3, 0.5, 0.7, 0.9};
    for (int i = 0; i < 5; i++) {
        const double FL = loads[i] * p.Fmax, lse = hw_hill_se_length(&p, FL);
        double a = 1.0, l = 1.02 * p.l_opt;
        const double l0 = l, dt = 1e-5;
        double fl_sum = 0;
        const int steps = 2000;
        for (int s = 0; s < steps; s++) {
            /* midpoint rule with the MTU length following the CE (constant SE length) */
            hw_hill_out o1, o2;
            hw_hill_derivs(&p, l + lse, 1.0, a, l, &o1);
            hw_hill_derivs(&p, l + 0.5 * dt * o1.dl_ce + lse, 1.0, a, l + 0.5 * dt * o1.dl_ce, &o2);
            assert_true(fabs(o2.F_se - FL) < 1e-9 * p.Fmax);
            fl_sum += o2.f_l;
            l += dt * o2.dl_ce;
        }
        const double v_mean = (l - l0) / (steps * dt);
        const double f = FL / (p.Fmax * fl_sum / steps);
        const double Fa = 1.0 / p.K, b = p.v_max / p.K; /* normalised Hill constants */
        const double v_hill = -((1.0 + Fa) * b / (f + Fa) - b);
        assert_true(v_mean < 0);
        assert_true(fabs(v_mean - v_hill) < 0.01 * fabs(v_hill));
    }
}

/* Energy audit of a muscle-driven pendulum (1 DOF, θ from the downward vertical, I = m·L²): one MTU
 * with a constant arm crosses the joint, stimulation varies in time.  With the consistent torque arm,
 * d/dt(E_kin + E_pot + E_SE) = −F·v_MTU + F·v_SE = −F_SE·v_CE, so E_kin + E_pot + E_SE + W_CE is
 * constant, W_CE = ∫ F_SE·v_CE dt (work absorbed by CE + PE + BE, integrated as a quadrature).  CVODE
 * at rtol 1e-10 keeps the invariant to ~1e-8 of the energy flow; tolerance 1e-6 relative to ∫|P|. */
typedef struct pend_ctx {
    hw_hill_params p;
    hw_mtu_geom g;
    double m, L, I, grav;
} pend_ctx;

static double se_energy(const hw_hill_params *p, double l_se)
{
    double e = (l_se - p->l_slack) / p->l_slack;
    return e > 0 ? p->Fmax * p->l_slack * e * e * e / (3 * p->eps_ref * p->eps_ref) : 0.0;
}

/* y = (θ, ω, a, l_CE, W_CE, ∫|P|) */
static int pend_rhs(double t, const double *y, double *yd, void *user)
{
    const pend_ctx *c = user;
    double q[1] = {y[0]}, qd[1] = {y[1]}, v;
    double l = hw_geom_length(&c->g, q, qd, &v, NULL);
    hw_hill_out o;
    int st = hw_hill_derivs(&c->p, l, 0.5 + 0.45 * sin(2 * HW_PI * 1.5 * t), y[2], y[3], &o);
    double Q[1] = {0};
    hw_geom_add_torques(&c->g, q, o.F_se, Q);
    yd[0] = y[1];
    yd[1] = (Q[0] - c->m * c->grav * c->L * sin(y[0])) / c->I;
    yd[2] = o.da;
    yd[3] = o.dl_ce;
    yd[4] = o.F_se * o.v_ce;
    yd[5] = fabs(o.F_se * o.v_ce);
    return st;
}

static double pend_energy(const pend_ctx *c, const double *y)
{
    double q[1] = {y[0]};
    double l = hw_geom_length(&c->g, q, NULL, NULL, NULL);
    return 0.5 * c->I * y[1] * y[1] + c->m * c->grav * c->L * (1 - cos(y[0])) + se_energy(&c->p, l - y[3]) +
           y[4];
}

static void test_energy_audit_pendulum(void **state)
{
    (void)state;
    pend_ctx c;
    c.p = sol();
    c.p.Fmax = 1500;
    c.m = 5;
    c.L = 0.4;
    c.I = c.m * c.L * c.L;
    c.grav = 9.81;
    memset(&c.g, 0, sizeof c.g);
    c.g.nj = 1;
    c.g.j[0] = (hw_mtu_joint){0, 1.0, 0.0, HW_ARM_CONST, 0.05, 0.0, 0.0, 0.7, 1.0};
    c.g.l_ref = c.p.l_opt + c.p.l_slack;
    c.g.torque_arm = HW_TORQUE_CONSISTENT;
    hw_sim_config cfg = hw_sim_default_config();
    cfg.rtol = 1e-10;
    cfg.atol = 1e-12;
    char err[256];
    hw_sim *sim = hw_sim_create(&cfg, pend_rhs, &c, err, sizeof err);
    assert_non_null(sim);
    assert_int_equal(hw_sim_add_part(sim, "pend", 6), 0);
    double y0[6] = {-0.3, 0.0, 0.3, 1.0 * c.p.l_opt, 0, 0};
    assert_int_equal(hw_sim_start(sim, 0, y0), 0);
    const double E0 = pend_energy(&c, y0);
    double worst = 0;
    for (int k = 1; k <= 20; k++) {
        assert_int_equal(hw_sim_run(sim, 0.1 * k), HW_SIM_REACHED_END);
        double d = fabs(pend_energy(&c, hw_sim_state(sim)) - E0);
        if (d > worst) worst = d;
    }
    const double flow = hw_sim_state(sim)[5];
    hw_sim_destroy(&sim);
    assert_true(flow > 1.0); /* the muscle really works: > 1 J through the CE */
    assert_true(worst < 1e-6 * flow);
}

/* ---- geometry ------------------------------------------------------------------------------- */

static hw_skeleton g_skel;
static hw_muscle_set g_set;

static int load_gh2010(void **state)
{
    (void)state;
    char err[512];
    if (hw_skeleton_load(&g_skel, "data/models/skeleton7.yaml", err, sizeof err)) {
        fprintf(stderr, "skeleton: %s\n", err);
        return -1;
    }
    hw_doc *doc = hw_doc_load("data/models/gh2010_muscles.yaml", err, sizeof err);
    if (!doc) {
        fprintf(stderr, "doc: %s\n", err);
        return -1;
    }
    int st = hw_muscles_from_doc(&g_set, doc, &g_skel, err, sizeof err);
    hw_doc_destroy(&doc);
    if (st) fprintf(stderr, "muscles: %s\n", err);
    return st ? -1 : 0;
}

static void test_gh2010_fragment_loaded(void **state)
{
    (void)state;
    assert_int_equal(g_set.n, 14);
    int i = hw_muscle_index(&g_set, "SOL_l");
    assert_true(i >= 0);
    const hw_muscle_def *m = &g_set.m[i];
    assert_true(fabs(m->p.Fmax - 4000) < 1e-12 && fabs(m->p.v_max - 0.24) < 1e-12);
    assert_true(fabs(m->p.N - 1.5) < 1e-15 && fabs(m->p.slow_twitch - 0.89) < 1e-15);
    assert_true(fabs(m->g.l_ref - 0.30) < 1e-12);
    assert_int_equal(m->g.nj, 1);
    assert_int_equal(m->g.j[0].q, hw_skeleton_q_index(&g_skel, "ankle_l"));
    i = hw_muscle_index(&g_set, "HAM_r");
    assert_int_equal(g_set.m[i].g.nj, 2);
    assert_int_equal(g_set.m[i].g.j[1].kind, HW_ARM_CONST);
    assert_int_equal(hw_muscle_index(&g_set, "nope"), -1);
}

/* q with the given clinical angles (deg) for the left leg. */
static void clinical_q(double *q, double hip, double knee, double ankle)
{
    memset(q, 0, sizeof(double) * HW_MAX_Q);
    const char *nm[3] = {"hip_l", "knee_l", "ankle_l"};
    const double v[3] = {hip, knee, ankle};
    for (int k = 0; k < 3; k++) {
        int qi = hw_skeleton_q_index(&g_skel, nm[k]);
        int b = qi - 2;
        q[qi] = (v[k] * HW_DEG - g_skel.body[b].joint_offset) / g_skel.body[b].joint_sign;
    }
}

/* At φ = φ_ref for every spanned joint, l_MTU = l_opt + l_slack (exact up to rounding). */
static void test_length_at_reference(void **state)
{
    (void)state;
    double q[HW_MAX_Q];
    /* SOL: φ_ref = 80° → dorsiflexion 10° */
    clinical_q(q, 0, 0, 10);
    const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, "SOL_l")];
    assert_true(fabs(hw_geom_length(&m->g, q, NULL, NULL, NULL) - 0.30) < 1e-12);
    /* GAS: ankle 80° (dorsi 10°), knee 165° (flexion 15°) */
    clinical_q(q, 0, 15, 10);
    m = &g_set.m[hw_muscle_index(&g_set, "GAS_l")];
    assert_true(fabs(hw_geom_length(&m->g, q, NULL, NULL, NULL) - (0.05 + 0.40)) < 1e-12);
    /* HAM: knee 180° (straight), hip 155° (flexion 25°) */
    clinical_q(q, 25, 0, 0);
    m = &g_set.m[hw_muscle_index(&g_set, "HAM_l")];
    assert_true(fabs(hw_geom_length(&m->g, q, NULL, NULL, NULL) - (0.10 + 0.31)) < 1e-12);
}

/* Sign conventions in clinical terms: each muscle lengthens when the joint moves against its action,
 * and its torque points along its action. */
static void test_signs_clinical(void **state)
{
    (void)state;
    struct {
        const char *m;
        int joint; /* 0 hip, 1 knee, 2 ankle */
        double s;  /* +1: the muscle produces + clinical motion (hip flex, knee flex, dorsiflex) */
    } c[] = {{"SOL_l", 2, -1}, {"TA_l", 2, +1}, {"GAS_l", 2, -1}, {"GAS_l", 1, +1}, {"VAS_l", 1, -1},
             {"HAM_l", 1, +1}, {"HAM_l", 0, -1}, {"GLU_l", 0, -1}, {"HFL_l", 0, +1}};
    const char *jn[3] = {"hip_l", "knee_l", "ankle_l"};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, c[k].m)];
        double q0[HW_MAX_Q], q1[HW_MAX_Q];
        double ang[3] = {10, 10, 0}, ang1[3] = {10, 10, 0};
        ang1[c[k].joint] += 1.0; /* +1° of clinical motion */
        clinical_q(q0, ang[0], ang[1], ang[2]);
        clinical_q(q1, ang1[0], ang1[1], ang1[2]);
        double dl = hw_geom_length(&m->g, q1, NULL, NULL, NULL) - hw_geom_length(&m->g, q0, NULL, NULL, NULL);
        /* moving along the action shortens the muscle */
        assert_true(dl * c[k].s < 0);
        /* torque on q, converted to clinical: τ_clin = τ_q·dq/dθ = τ_q·sign */
        double Q[HW_MAX_Q] = {0};
        hw_geom_add_torques(&m->g, q0, 1000.0, Q);
        int qi = hw_skeleton_q_index(&g_skel, jn[c[k].joint]);
        double tclin = Q[qi] * g_skel.body[qi - 2].joint_sign;
        assert_true(tclin * c[k].s > 0);
    }
}

/* Virtual work τ·δq = −F·δl for the consistent torque arm (central differences: error O(δ²) ≈ 1e-10
 * of the arm at δ = 1e-5 rad; tolerance 1e-8 m relative), and GH2010's arm r·cos(φ − φ_max) without ρ.
 * Also v_MTU = Σ ∂l/∂q·q̇. */
static void test_virtual_work(void **state)
{
    (void)state;
    for (int i = 0; i < g_set.n; i++) {
        hw_mtu_geom g = g_set.m[i].g;
        double q[HW_MAX_Q], qd[HW_MAX_Q] = {0};
        clinical_q(q, 20, 30, -5);
        for (int k = 0; k < HW_MAX_Q; k++) qd[k] = 0.3 * (k % 3) - 0.4;
        /* right-leg muscles span right joints: set them too */
        const char *rn[3] = {"hip_r", "knee_r", "ankle_r"};
        for (int k = 0; k < 3; k++) q[hw_skeleton_q_index(&g_skel, rn[k])] = 0.2 - 0.15 * k;
        double v, dl[HW_MTU_MAX_JOINTS];
        hw_geom_length(&g, q, qd, &v, dl);
        double vsum = 0;
        for (int j = 0; j < g.nj; j++) vsum += dl[j] * qd[g.j[j].q];
        assert_true(fabs(v - vsum) < 1e-15);
        const double F = 1234.0, h = 1e-5;
        g.torque_arm = HW_TORQUE_CONSISTENT;
        for (int j = 0; j < g.nj; j++) {
            double qp[HW_MAX_Q], qm[HW_MAX_Q];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            qp[g.j[j].q] += h;
            qm[g.j[j].q] -= h;
            double dldq = (hw_geom_length(&g, qp, NULL, NULL, NULL) - hw_geom_length(&g, qm, NULL, NULL, NULL)) / (2 * h);
            double Q[HW_MAX_Q] = {0};
            hw_geom_add_torques(&g, q, F, Q);
            assert_true(fabs(Q[g.j[j].q] + F * dldq) < 1e-8 * F);
            assert_true(fabs(dl[j] - dldq) < 1e-9);
            /* GH2010 arm: |τ| = r·|cos(φ − φ_max)|·F for cos joints, r·F for constant ones */
            hw_mtu_geom g2 = g;
            g2.torque_arm = HW_TORQUE_GH2010;
            double phi = hw_geom_phi(&g2, j, q);
            double arm = g.j[j].kind == HW_ARM_COS ? g.j[j].r * fabs(cos(phi - g.j[j].phi_max)) : g.j[j].r;
            assert_true(fabs(fabs(hw_geom_moment_arm(&g2, j, q)) - arm) < 1e-15);
        }
    }
}

/* hw_geom_length_pre (precomputed joint constants) is hw_geom_length bit for bit, length and
 * dl_dq, for every GH2010 muscle over a grid of joint angles (-90..90 deg at every spanned joint,
 * both legs), and a prepared constant set that is stale (another muscle's) gives other lengths, so
 * the comparison can fail. */
static void test_length_pre_bitwise(void **state)
{
    (void)state;
    long differ = 0;
    for (int i = 0; i < g_set.n; i++) {
        const hw_mtu_geom *g = &g_set.m[i].g;
        hw_mtu_geom_pre pre, other;
        hw_geom_prepare(g, &pre);
        hw_geom_prepare(&g_set.m[(i + 1) % g_set.n].g, &other);
        for (int k = 0; k < 400; k++) {
            double q[HW_MAX_Q] = {0};
            for (int c = 3; c < g_skel.nq; c++) q[c] = HW_PI / 2 * sin(0.37 * k * c + 0.1 * c);
            double dl0[HW_MTU_MAX_JOINTS], dl1[HW_MTU_MAX_JOINTS];
            double l0 = hw_geom_length(g, q, NULL, NULL, dl0);
            double l1 = hw_geom_length_pre(g, &pre, q, dl1);
            assert_memory_equal(&l0, &l1, sizeof l0);
            assert_memory_equal(dl0, dl1, sizeof(double) * (size_t)g->nj);
            assert_true(hw_geom_length_pre(g, &pre, q, NULL) == l0);
            differ += hw_geom_length_pre(g, &other, q, NULL) != l0;
        }
    }
    assert_true(differ > 0);
}

/* hw_geom_length_cs (sin/cos of the coordinates given, angle addition) against hw_geom_length for
 * every GH2010 muscle over the grid of test_length_pre_bitwise.  Tolerance 1e-15 m on l and on each
 * dl_dq: the identity's sin/cos carry a few 1e-16 absolute error, times |d rho r| <= 0.06 m, plus the
 * rounding of the length sum (ulp(0.3 m) = 5.6e-17 m), so 1e-15 m is ~10x the expected worst case
 * and 1e-9 of a 1 um change.  Swapped sin and cos must fail it (the check can fail). */
static void test_length_cs_identity(void **state)
{
    (void)state;
    double worst = 0.0;
    long swapped_fail = 0;
    for (int i = 0; i < g_set.n; i++) {
        const hw_mtu_geom *g = &g_set.m[i].g;
        hw_mtu_geom_pre pre;
        hw_geom_prepare(g, &pre);
        int has_cos = 0;
        for (int j = 0; j < g->nj; j++) has_cos |= g->j[j].kind == HW_ARM_COS;
        for (int k = 0; k < 400; k++) {
            double q[HW_MAX_Q] = {0}, cs[HW_MAX_Q][2], sw[HW_MAX_Q][2];
            for (int c = 3; c < g_skel.nq; c++) {
                q[c] = HW_PI / 2 * sin(0.37 * k * c + 0.1 * c);
                cs[c][0] = sw[c][1] = cos(q[c]);
                cs[c][1] = sw[c][0] = sin(q[c]);
            }
            double dl0[HW_MTU_MAX_JOINTS], dl1[HW_MTU_MAX_JOINTS];
            double l0 = hw_geom_length(g, q, NULL, NULL, dl0);
            double l1 = hw_geom_length_cs(g, &pre, q, (const double (*)[2])cs, dl1);
            worst = fmax(worst, fabs(l1 - l0));
            assert_true(fabs(l1 - l0) < 1e-15);
            for (int j = 0; j < g->nj; j++) {
                worst = fmax(worst, fabs(dl1[j] - dl0[j]));
                assert_true(fabs(dl1[j] - dl0[j]) < 1e-15);
            }
            if (has_cos)
                swapped_fail += fabs(hw_geom_length_cs(g, &pre, q, (const double (*)[2])sw, NULL) - l0) >= 1e-15;
        }
    }
    fprintf(stderr, "largest |difference| %.3g m\n", worst);
    assert_true(swapped_fail > 0);
}

/* Uniform double in [lo, hi) from a 64-bit LCG (deterministic, seeded by the caller). */
static double urand(uint64_t *st, double lo, double hi)
{
    *st = *st * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(*st >> 11) * 0x1.0p-53;
}

/* The parameter sets of the optimised-law tests: every GH2010 muscle, plus SOL with a linear SE and
 * with PE/BE off (their branches). */
static int pre_param_sets(hw_hill_params *ps, int max)
{
    int n = 0;
    for (int i = 0; i < g_set.n && n < max; i++) ps[n++] = g_set.m[i].p;
    hw_hill_params p = sol();
    if (n < max) ps[n++] = p;
    p.se_kind = HW_SE_LINEAR;
    p.k_se = 2e5;
    if (n < max) ps[n++] = p;
    p = sol();
    p.use_pe = p.use_be = 0;
    if (n < max) ps[n++] = p;
    return n;
}

/* hw_hill_derivs_pre against the straightforward hw_hill_derivs at 20 000 random inputs per
 * parameter set (l_CE in 0.2..1.8 l_opt: BE, PE and both f_l flanks; l_MTU from slack to 7 % tendon
 * strain: f up to ~3 and more at low a, the continuation above v_max; a from -0.05 to 1, a = 0 for the denominator
 * floor; stimulations beyond the clamp).  Tolerances, with eps = DBL_EPSILON:
 *  - each replaced division x/y -> x·(1/y) changes a result by at most ~1.5 ulp, and the product
 *    chains add ~1 ulp per factor; so da, F_SE, F_PE, F_BE (squares: twice the relative error of
 *    their argument) agree to 8 eps relative;
 *  - f_l = exp(c|x|³): x agrees to ~2 ulp, |x|³ to ~6, and exp maps a relative error δ of its
 *    argument to an absolute δ·|c x³| = δ·|ln f_l| in ln f_l: tolerance 8 eps·(1 + |ln f_l|) relative;
 *  - f = (F_SE + F_BE)/den then agrees to 32 eps relative (the sum of the above with margin, for
 *    f_l not far below 1e-3; the test checks that bound on f_v where f_v = f);
 *  - v_CE: the straightforward inverse evaluated at f·(1 ± 32 eps) brackets the reference's
 *    sensitivity to that change of f, plus 8 eps·(v_max + |v_CE|) for the inverse's own rounding
 *    (v_max·v_n instead of V·(f − 1)/(1 + K f), v_max·(1 + 9 tanh) instead of V + 9V tanh, ...);
 *  - the regularisation flags and the return value are equal (no input lands within 1e-9 of a
 *    branch boundary; such inputs are skipped, and the count checked).
 * A stale constant set (another muscle's) must fail the comparison (the test can fail). */
static void test_hill_pre_matches_derivs(void **state)
{
    (void)state;
    hw_hill_params ps[HW_MAX_MUSCLES + 3];
    const int np = pre_param_sets(ps, HW_MAX_MUSCLES + 3);
    assert_true(np >= 10);
    const double eps = 2.220446049250313e-16;
    uint64_t rs = 12345;
    long checked = 0, skipped = 0, stale_fail = 0, reg_seen[3] = {0, 0, 0};
    double worst_v = 0.0; /* |Δv_CE| / v_max, reported */
    for (int k = 0; k < np; k++) {
        const hw_hill_params *p = &ps[k];
        hw_hill_pre pre, stale;
        hw_hill_prepare(p, &pre);
        hw_hill_prepare(&ps[(k + 1) % np], &stale);
        for (int it = 0; it < 20000; it++) {
            const double lce = p->l_opt * urand(&rs, 0.2, 1.8);
            const double lm = lce + p->l_slack * urand(&rs, 0.97, 1.07);
            const double a = it % 50 == 0 ? 0.0 : urand(&rs, -0.05, 1.0);
            const double stim = urand(&rs, -0.1, 1.2);
            hw_hill_out r, o;
            const int sr = hw_hill_derivs(p, lm, stim, a, lce, &r);
            const int so = hw_hill_derivs_pre(p, &pre, lm, stim, a, lce, &o);
            /* the reference's f, from its own outputs, to find inputs at a branch boundary */
            const double den = (a > 0 ? a : 0.0) * r.f_l * p->Fmax + r.F_pe;
            const double f = (r.F_se + r.F_be) / fmax(den, HW_HILL_DEN_MIN * p->Fmax);
            if (fabs(f - p->N) < 1e-9 || fabs(f - 1.0) < 1e-9 ||
                fabs(den - HW_HILL_DEN_MIN * p->Fmax) < 1e-9 * p->Fmax) {
                skipped++;
                continue;
            }
            checked++;
            assert_int_equal(sr, so);
            assert_int_equal(r.regularised, o.regularised);
            for (int b = 0; b < 3; b++) reg_seen[b] += (r.regularised >> b) & 1;
            assert_memory_equal(&r.stim, &o.stim, sizeof r.stim);
            assert_memory_equal(&r.l_se, &o.l_se, sizeof r.l_se);
            assert_true(fabs(o.da - r.da) <= 8 * eps * fabs(r.da));
            assert_true(fabs(o.F_se - r.F_se) <= 8 * eps * r.F_se);
            assert_true(fabs(o.F_pe - r.F_pe) <= 8 * eps * r.F_pe);
            assert_true(fabs(o.F_be - r.F_be) <= 8 * eps * r.F_be);
            assert_true(fabs(o.f_l - r.f_l) <= 8 * eps * (1.0 + fabs(log(r.f_l))) * r.f_l);
            if (!(r.regularised & 2)) assert_true(fabs(o.f_v - r.f_v) <= 32 * eps * r.f_v);
            const double v1 = hw_hill_fv_inverse(p, f * (1 - 32 * eps));
            const double v2 = hw_hill_fv_inverse(p, f * (1 + 32 * eps));
            const double tol_v = fabs(v2 - v1) + 8 * eps * (p->v_max + fabs(r.v_ce));
            assert_true(fabs(o.v_ce - r.v_ce) <= tol_v);
            assert_true(o.dl_ce == o.v_ce);
            assert_true(fabs(o.v_n * p->v_max - o.v_ce) <= 2 * eps * fabs(o.v_ce));
            worst_v = fmax(worst_v, fabs(o.v_ce - r.v_ce) / p->v_max);
            /* F_CE = a·Fmax·f_l·f_v: the f_l and f_v bounds plus 3 roundings */
            const double tol_fl = 8 * eps * (1.0 + fabs(log(r.f_l)));
            const double tol_fv = (r.regularised & 2) ? fabs(hw_hill_fv(p, r.v_ce + tol_v) - hw_hill_fv(p, r.v_ce - tol_v)) / r.f_v + 8 * eps : 32 * eps;
            assert_true(fabs(o.F_ce - r.F_ce) <= (tol_fl + tol_fv + 4 * eps) * fabs(r.F_ce));
            hw_hill_out x;
            hw_hill_derivs_pre(p, &stale, lm, stim, a, lce, &x);
            stale_fail += fabs(x.v_ce - r.v_ce) > tol_v || fabs(x.F_se - r.F_se) > 8 * eps * r.F_se;
        }
        /* rejected inputs: the same zero forces and return value */
        const double bad[4][3] = {{NAN, 0.2, 0.04}, {0.3, INFINITY, 0.04}, {0.3, 0.2, -0.01},
                                  {0.3, 0.2, 0.0}};
        for (int b = 0; b < 4; b++) {
            hw_hill_out r, o;
            assert_int_equal(hw_hill_derivs(p, bad[b][0], 0.5, bad[b][1], bad[b][2], &r), 1);
            assert_int_equal(hw_hill_derivs_pre(p, &pre, bad[b][0], 0.5, bad[b][1], bad[b][2], &o), 1);
            assert_true(o.F_se == 0.0 && o.F_ce == 0.0 && o.v_ce == 0.0 && o.dl_ce == 0.0);
            assert_true(fabs(o.da - r.da) <= 8 * eps * fabs(r.da));
        }
    }
    fprintf(stderr, "hill_pre: %ld inputs checked, %ld at a branch boundary skipped; floor/continuation/"
                    "slack seen %ld/%ld/%ld; largest |dv_CE|/v_max %.3g\n",
            checked, skipped, reg_seen[0], reg_seen[1], reg_seen[2], worst_v);
    assert_true(skipped < checked / 1000);
    assert_true(reg_seen[0] > 0 && reg_seen[1] > 0 && reg_seen[2] > 0); /* every branch reached */
    assert_true(stale_fail > checked / 2);
}

/* hw_metab_rate_pre (Minetti: P(−v_n)·a·(Fmax·v_max)) against hw_metab_rate at random inputs for
 * every parameter set of test_hill_pre_matches_derivs; v_n = v_CE/v_max (so u differs from
 * hw_metab_rate's −v_CE/v_max by at most 1 ulp).  Tolerance: P evaluated at u·(1 ± 2 eps) brackets
 * the effect of that ulp, plus 4 eps relative for (Fmax·v_max) instead of ·Fmax·v_max.  The other
 * kinds must be bit-identical (they call hw_metab_rate).  A stale Fmax·v_max must fail. */
static void test_metab_pre_matches(void **state)
{
    (void)state;
    hw_hill_params ps[HW_MAX_MUSCLES + 3];
    const int np = pre_param_sets(ps, HW_MAX_MUSCLES + 3);
    const double eps = 2.220446049250313e-16;
    uint64_t rs = 777;
    long stale_fail = 0, n = 0;
    for (int k = 0; k < np; k++) {
        const hw_hill_params *p = &ps[k];
        hw_hill_pre pre, stale;
        hw_hill_prepare(p, &pre);
        stale = pre;
        stale.fmax_vmax *= 1.0 + 1e-12;
        for (int it = 0; it < 5000; it++) {
            hw_metab_in in;
            in.stim = urand(&rs, 0.0, 1.0);
            in.a = it % 20 == 0 ? -0.01 : urand(&rs, 0.0, 1.0);
            in.l_ce = p->l_opt * urand(&rs, 0.4, 1.6);
            in.v_ce = p->v_max * urand(&rs, -1.2, 1.2);
            in.f_l = hw_hill_fl(p, in.l_ce);
            in.F_ce = (in.a > 0 ? in.a : 0.0) * p->Fmax * in.f_l * hw_hill_fv(p, in.v_ce);
            const double vn = in.v_ce / p->v_max;
            const double r = hw_metab_rate(HW_METAB_MINETTI, p, &in);
            const double o = hw_metab_rate_pre(HW_METAB_MINETTI, p, &pre, &in, vn);
            const double u = -in.v_ce / p->v_max, aF = (in.a > 0 ? in.a : 0.0) * p->Fmax * p->v_max;
            const double tol = fabs(hw_metab_minetti_P(u * (1 + 2 * eps)) -
                                    hw_metab_minetti_P(u * (1 - 2 * eps))) * aF + 4 * eps * fabs(r);
            assert_true(fabs(o - r) <= tol);
            stale_fail += fabs(hw_metab_rate_pre(HW_METAB_MINETTI, p, &stale, &in, vn) - r) > tol;
            for (int kind = 1; kind <= 2; kind++) {
                const double r2 = hw_metab_rate((hw_metab_kind)kind, p, &in);
                const double o2 = hw_metab_rate_pre((hw_metab_kind)kind, p, &pre, &in, vn);
                assert_memory_equal(&r2, &o2, sizeof r2);
            }
            n += in.a > 0;
        }
    }
    assert_true(stale_fail > n / 2);
}

/* hw_geom_arms_from_dl_pre against hw_geom_arms_from_dl for every GH2010 muscle (GH2010 torque arm:
 * a product with −1/ρ instead of the division by ρ: at most 1 ulp apart, tolerance 2 eps relative)
 * and with the consistent arm (bit for bit).  A stale constant set (another ρ) must fail. */
static void test_arms_pre(void **state)
{
    (void)state;
    const double eps = 2.220446049250313e-16;
    long stale_fail = 0, n = 0;
    for (int i = 0; i < g_set.n; i++)
        for (int mode = 0; mode < 2; mode++) {
            hw_mtu_geom g = g_set.m[i].g;
            g.torque_arm = mode ? HW_TORQUE_CONSISTENT : HW_TORQUE_GH2010;
            hw_mtu_geom_pre pre, stale;
            hw_geom_prepare(&g, &pre);
            hw_mtu_geom gs = g;
            for (int j = 0; j < gs.nj; j++) gs.j[j].rho *= 1.25;
            hw_geom_prepare(&gs, &stale);
            for (int k = 0; k < 400; k++) {
                double q[HW_MAX_Q] = {0}, dl[HW_MTU_MAX_JOINTS], a0[HW_MTU_MAX_JOINTS],
                       a1[HW_MTU_MAX_JOINTS], a2[HW_MTU_MAX_JOINTS];
                for (int c = 3; c < g_skel.nq; c++) q[c] = HW_PI / 2 * sin(0.37 * k * c + 0.1 * c);
                hw_geom_length(&g, q, NULL, NULL, dl);
                hw_geom_arms_from_dl(&g, dl, a0);
                hw_geom_arms_from_dl_pre(&g, &pre, dl, a1);
                hw_geom_arms_from_dl_pre(&g, &stale, dl, a2);
                for (int j = 0; j < g.nj; j++) {
                    if (mode) assert_memory_equal(&a0[j], &a1[j], sizeof a0[j]);
                    assert_true(fabs(a1[j] - a0[j]) <= 2 * eps * fabs(a0[j]));
                    stale_fail += !mode && fabs(a2[j] - a0[j]) > 2 * eps * fabs(a0[j]);
                    n += !mode;
                }
            }
        }
    assert_true(stale_fail > n / 2);
}

static void test_pattern(void **state)
{
    (void)state;
    const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, "GAS_l")];
    int cols[8];
    int n = hw_muscle_pattern(&m->g, 20, 21, 0, cols, 8);
    assert_int_equal(n, 4);
    assert_int_equal(cols[0], 20);
    assert_int_equal(cols[1], 21);
    assert_int_equal(cols[2], hw_skeleton_q_index(&g_skel, "ankle_l"));
    assert_int_equal(cols[3], hw_skeleton_q_index(&g_skel, "knee_l"));
    assert_int_equal(hw_muscle_pattern(&m->g, 20, 21, 0, cols, 3), 3); /* capacity respected */
}

/* ---- `muscles:` error paths --------------------------------------------------------------------- */

static const char *const good_muscle =
    "muscles:\n"
    "  list:\n"
    "    - name: M\n"
    "      Fmax: 1000\n"
    "      l_opt: 0.1\n"
    "      v_max: 10\n"
    "      l_slack: 0.2\n"
    "      joints:\n"
    "        - {joint: knee_l, r: 0.05, phi_ref: 0, action: 1}\n";

/* Parse text as "bad.yaml" and expect status st with "bad.yaml:<line>:" and `what` in the message. */
static void expect_error(const char *text, int line, const char *what)
{
    char err[512] = "";
    hw_doc *doc = hw_doc_parse(text, strlen(text), "bad.yaml", err, sizeof err);
    assert_non_null(doc);
    hw_muscle_set set;
    int st = hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err);
    hw_doc_destroy(&doc);
    if (st >= 0 || !strstr(err, what)) fprintf(stderr, "got %d: %s\n", st, err);
    assert_true(st < 0);
    char loc[32];
    snprintf(loc, sizeof loc, "bad.yaml:%d:", line);
    if (!strstr(err, loc)) fprintf(stderr, "expected %s in: %s\n", loc, err);
    assert_non_null(strstr(err, loc));
    assert_non_null(strstr(err, what));
    assert_int_equal(set.n, 0);
}

static char *replace(const char *src, const char *from, const char *to)
{
    static char buf[4096];
    const char *p = strstr(src, from);
    assert_non_null(p);
    snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - src), src, to, p + strlen(from));
    return buf;
}

static void test_yaml_good_and_errors(void **state)
{
    (void)state;
    char err[512];
    hw_doc *doc = hw_doc_parse(good_muscle, strlen(good_muscle), "good.yaml", err, sizeof err);
    assert_non_null(doc);
    hw_muscle_set set;
    assert_int_equal(hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err), 0);
    hw_doc_destroy(&doc);
    assert_int_equal(set.n, 1);
    assert_true(fabs(set.m[0].p.v_max - 1.0) < 1e-15);
    assert_int_equal(set.m[0].g.j[0].kind, HW_ARM_CONST);

    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: 0"), 4, "Fmax");
    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: -3"), 4, "> 0");
    expect_error(replace(good_muscle, "l_opt: 0.1", "l_opt: 0"), 5, "l_opt");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: -0.2"), 7, "l_slack");
    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: 1000\n      colour: red"), 5, "colour");
    expect_error(replace(good_muscle, "knee_l", "elbow_l"), 9,
                 "unknown joint 'elbow_l' (expected one of: hip_l, knee_l, ankle_l, hip_r");
    expect_error(replace(good_muscle, "action: 1", "action: 2"), 9, "action");
    expect_error(replace(good_muscle, "r: 0.05", "r: 0"), 9, "moment arm");
    expect_error(replace(good_muscle, "r: 0.05", "r: 0.05, wobble: 1"), 9, "wobble");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: linear"), 3, "k_se");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: linear\n      k_se: -5"), 9,
                 "k_se");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: cubic"), 8, "cubic");
    expect_error(replace(good_muscle, "      Fmax: 1000\n", ""), 3, "Fmax");
    expect_error(replace(good_muscle, "  list:", "  metabolics: guess\n  list:"), 2, "guess");
    expect_error(replace(good_muscle, "  list:", "  extra: 1\n  list:"), 2, "extra");
    expect_error(replace(good_muscle, "{joint: knee_l, r: 0.05, phi_ref: 0, action: 1}",
                         "{joint: knee_l, arm: cos, r: 0.05, phi_ref: 0, action: 1}"),
                 9, "phi_max");
    /* duplicate names */
    char dup[2048];
    snprintf(dup, sizeof dup, "%s%s", good_muscle, strstr(good_muscle, "    - name: M"));
    expect_error(dup, 10, "duplicate");
    /* no muscles section: zero muscles, not an error */
    doc = hw_doc_parse("other: 1\n", 9, "none.yaml", err, sizeof err);
    assert_non_null(doc);
    assert_int_equal(hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err), 0);
    assert_int_equal(set.n, 0);
    hw_doc_destroy(&doc);
}

int main(void)
{
    const struct CMUnitTest laws[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_force_length),
        cmocka_unit_test(test_force_velocity),
        cmocka_unit_test(test_fv_inverse_round_trip),
        cmocka_unit_test(test_inversion_round_trip_grid),
        cmocka_unit_test(test_degenerate_inputs),
        cmocka_unit_test(test_mtu_force_matches_derivs),
        cmocka_unit_test(test_isometric_settles),
        cmocka_unit_test(test_quick_release_hill_hyperbola),
        cmocka_unit_test(test_energy_audit_pendulum),
    };
    const struct CMUnitTest geom[] = {
        cmocka_unit_test(test_gh2010_fragment_loaded), cmocka_unit_test(test_length_at_reference),
        cmocka_unit_test(test_signs_clinical),         cmocka_unit_test(test_virtual_work),
        cmocka_unit_test(test_pattern), cmocka_unit_test(test_length_pre_bitwise),
        cmocka_unit_test(test_length_cs_identity),                cmocka_unit_test(test_yaml_good_and_errors),
        cmocka_unit_test(test_hill_pre_matches_derivs), cmocka_unit_test(test_metab_pre_matches),
        cmocka_unit_test(test_arms_pre),
    };
    int fails = cmocka_run_group_tests_name("hill", laws, NULL, NULL);
    fails += cmocka_run_group_tests_name("muscle_geometry", geom, load_gh2010, NULL);
    return fails;
}
