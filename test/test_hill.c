/* Hill MTU laws (thesis Eq. 3.1–3.4, GH2010): the laws against their special values and against the
 * straightforward formulas written out here, the force-velocity inversion, isometric and
 * quick-release behaviour, and an energy audit.  (Geometry: test_muscle_geom.c; the `muscles:`
 * reader: test_muscle_load.c.) */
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
#include "test/util.h"

/* SOL of GH2010 with the thesis's N = 1.8 unless a test changes it. */
static hw_hill_params sol(void)
{
    hw_hill_params p = hw_hill_default_params();
    p.Fmax = 4000;
    p.l_opt = 0.04;
    p.v_max = 6 * 0.04;
    p.l_slack = 0.26;
    p.N = 1.8;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    return p;
}

/* p with a linear series element of stiffness k_se (N/m), finalized. */
static hw_hill_params linear_se(hw_hill_params p, double k_se)
{
    p.se_kind = HW_SE_LINEAR;
    p.k_se = k_se;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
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
    /* hw_hill_finalize checks first and leaves the derived constants of an invalid set alone */
    p = sol();
    const hw_hill_params before = p;
    p.l_opt = -1;
    assert_int_equal(hw_hill_finalize(&p, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "l_opt"));
    assert_true(p.inv_lw == before.inv_lw && p.l_min == before.l_min);
    p.l_opt = 0.05;
    assert_int_equal(hw_hill_finalize(&p, err, sizeof err), 0);
    assert_true(p.inv_lw == 1.0 / (0.05 * p.w) && p.l_min == 0.05 * (1 - p.w));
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
        const hw_hill_params p = kind ? linear_se(sol(), 180000) : sol();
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
        const hw_hill_params p = kind ? linear_se(sol(), 2e5) : sol();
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
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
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
    double q[1] = {y[0]};
    double l = hw_geom_length(&c->g, q, NULL, NULL);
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
    double l = hw_geom_length(&c->g, q, NULL, NULL);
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
    c.g.j[0] = (hw_mtu_joint){.q = 0, .dphi_dq = 1.0, .phi_q0 = 0.0, .kind = HW_ARM_CONST, .r = 0.05,
                              .phi_max = 0.0, .phi_ref = 0.0, .rho = 0.7, .d = 1.0};
    c.g.l_ref = c.p.l_opt + c.p.l_slack;
    c.g.torque_arm = HW_TORQUE_CONSISTENT;
    assert_int_equal(hw_hill_finalize(&c.p, NULL, 0), 0);
    hw_geom_finalize(&c.g);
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

/* Uniform double in [lo, hi) from a 64-bit LCG (deterministic, seeded by the caller). */
static double urand(uint64_t *st, double lo, double hi)
{
    *st = *st * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(*st >> 11) * 0x1.0p-53;
}

/* ---- hw_hill_derivs against the straightforward laws ------------------------------------------- */

/* The laws of muscle.h's header written out with their divisions, and hill.c's regularisation: the
 * independent reference for hw_hill_derivs (it reads no derived constant). */
static double ref_fl(const hw_hill_params *p, double l)
{
    const double x = fabs((l - p->l_opt) / (p->l_opt * p->w));
    return exp(p->c * x * x * x);
}

static double ref_se(const hw_hill_params *p, double l_se)
{
    const double dl = l_se - p->l_slack;
    if (!(dl > 0)) return 0.0;
    if (p->se_kind == HW_SE_LINEAR) return p->k_se * dl;
    const double e = dl / p->l_slack / p->eps_ref;
    return p->Fmax * e * e;
}

static double ref_pe(const hw_hill_params *p, double l)
{
    if (!p->use_pe || l <= p->l_opt) return 0.0;
    const double x = (l - p->l_opt) / (p->l_opt * p->w);
    return p->Fmax * x * x;
}

static double ref_be(const hw_hill_params *p, double l)
{
    const double lmin = p->l_opt * (1.0 - p->w);
    if (!p->use_be || l >= lmin) return 0.0;
    const double x = (l - lmin) / (p->l_opt * p->w * 0.5);
    return p->Fmax * x * x;
}

static double ref_fv_inverse(const hw_hill_params *p, double f)
{
    const double V = p->v_max, K = p->K, N = p->N;
    if (!(f > 0)) return -V;
    if (f < 1.0) return V * (f - 1.0) / (1.0 + K * f);
    if (f <= N) {
        const double g = (f - N) / (N - 1.0);
        return V * (1.0 + g) / (1.0 - 7.56 * K * g);
    }
    const double s = (N - 1.0) / (V * (1.0 + 7.56 * K)), D = HW_HILL_VSAT * V;
    const double v = V + D * tanh((f - N) / (s * D));
    return fmin(v, (1.0 + HW_HILL_VSAT) * V);
}

static int ref_derivs(const hw_hill_params *p, double l_mtu, double stim, double a, double l_ce,
                      hw_hill_out *o)
{
    memset(o, 0, sizeof *o);
    o->stim = fmin(fmax(stim, p->s_min), p->s_max); /* fmax: NaN → s_min */
    o->da = isfinite(a) ? (o->stim - a) / p->tau : 0.0;
    if (!(isfinite(l_mtu) && isfinite(stim) && isfinite(a) && isfinite(l_ce) && l_ce > 0)) {
        o->l_se = p->l_slack;
        o->f_v = 1.0;
        return 1;
    }
    const double ae = fmax(a, 0.0);
    o->l_se = l_mtu - l_ce;
    o->F_se = ref_se(p, o->l_se);
    o->F_pe = ref_pe(p, l_ce);
    o->F_be = ref_be(p, l_ce);
    o->f_l = ref_fl(p, l_ce);
    const double den = ae * o->f_l * p->Fmax + o->F_pe, den_min = HW_HILL_DEN_MIN * p->Fmax;
    const double f = (o->F_se + o->F_be) / fmax(den, den_min);
    o->regularised = (den < den_min) | (f > p->N) << 1 | (f <= 0) << 2;
    o->v_ce = o->dl_ce = ref_fv_inverse(p, f);
    o->v_n = o->v_ce / p->v_max;
    o->f_v = (o->regularised & 2) ? hw_hill_fv(p, o->v_ce) : fmax(f, 0.0);
    o->F_ce = ae * p->Fmax * o->f_l * o->f_v;
    return 0;
}

/* The derived constants of `from` in a copy of p: a parameter set not finalized after a change. */
static hw_hill_params stale_copy(const hw_hill_params *p, const hw_hill_params *from)
{
    hw_hill_params s = *p;
    s.inv_lw = from->inv_lw, s.inv_lw_half = from->inv_lw_half, s.l_min = from->l_min;
    s.inv_se = from->inv_se, s.inv_tau = from->inv_tau, s.den_min = from->den_min;
    s.inv_n1 = from->inv_n1, s.k756 = from->k756, s.inv_sd = from->inv_sd;
    s.fmax_vmax = from->fmax_vmax;
    return s;
}

/* The parameter sets of the comparisons: every GH2010 muscle (data/models/gh2010_muscles.yaml), plus
 * SOL with a linear SE and with PE/BE off (their branches). */
static int param_sets(hw_hill_params *ps, int max)
{
    static hw_skeleton s;
    static hw_muscle_set set;
    assert_int_equal(hwt_load_gh2010_muscles(&s, &set), 0);
    int n = 0;
    for (int i = 0; i < set.n && n < max; i++) ps[n++] = set.m[i].p;
    if (n < max) ps[n++] = sol();
    if (n < max) ps[n++] = linear_se(sol(), 2e5);
    hw_hill_params p = sol();
    p.use_pe = p.use_be = 0;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    if (n < max) ps[n++] = p;
    return n;
}

static const double EPS = 2.220446049250313e-16, TINY = 2.2250738585072014e-308;

/* hw_hill_derivs(p, ...) against ref_derivs at one input.  Tolerances:
 *  - each division x/y replaced by x·(1/y) changes a result by at most ~1.5 ulp, and the product
 *    chains add ~1 ulp per factor: da, F_SE, F_PE, F_BE (squares: twice the relative error of their
 *    argument) agree to 8 eps relative;
 *  - f_l = exp(c|x|³): x agrees to ~2 ulp, |x|³ to ~6, and exp maps a relative error δ of its
 *    argument to an absolute δ·|c x³| = δ·|ln f_l| in ln f_l: 8 eps·(1 + |ln f_l|) relative (plus
 *    the smallest normal number, for f_l underflowing);
 *  - f = (F_SE + F_BE)/den then agrees to tol_f = 32 eps relative plus f_l's share of den;
 *  - v_CE: the reference inverse at f·(1 ± tol_f) brackets its sensitivity to that change of f, plus
 *    8 eps·(v_max + |v_CE|) for the inverse's own rounding (v_max·v_n instead of V·(f − 1)/(1 + K f),
 *    ...); the bracket spans both branches at a branch point, where the law is continuous;
 *  - the regularisation flags and f_v are compared away from a branch point (f within 1e-9 of 1 or
 *    N, or the denominator within 1e-9 Fmax of its floor); returns 1 at such an input. */
static int check_one(const hw_hill_params *p, double lm, double stim, double a, double lce,
                     double *worst_v)
{
    hw_hill_out r, o;
    assert_int_equal(hw_hill_derivs(p, lm, stim, a, lce, &o), ref_derivs(p, lm, stim, a, lce, &r));
    const double v[] = {o.da, o.dl_ce, o.F_se, o.F_ce, o.F_pe, o.F_be, o.v_ce, o.f_l, o.f_v, o.v_n};
    assert_true(hw_all_finite(v, 10));
    assert_memory_equal(&r.stim, &o.stim, sizeof r.stim);
    assert_memory_equal(&r.l_se, &o.l_se, sizeof r.l_se);
    assert_true(fabs(o.da - r.da) <= 8 * EPS * fabs(r.da));
    assert_true(fabs(o.F_se - r.F_se) <= 8 * EPS * r.F_se);
    assert_true(fabs(o.F_pe - r.F_pe) <= 8 * EPS * r.F_pe);
    assert_true(fabs(o.F_be - r.F_be) <= 8 * EPS * r.F_be);
    const double tol_fl = r.f_l > 0 ? 8 * EPS * (1.0 + fabs(log(r.f_l))) : 0.0;
    assert_true(fabs(o.f_l - r.f_l) <= tol_fl * r.f_l + TINY);
    assert_true(o.dl_ce == o.v_ce && o.v_ce == p->v_max * o.v_n);
    const double ae = fmax(a, 0.0), act = ae * r.f_l * p->Fmax, den = act + r.F_pe;
    const double dm = HW_HILL_DEN_MIN * p->Fmax, f = (r.F_se + r.F_be) / fmax(den, dm);
    const double tol_f = 32 * EPS + (den > dm ? tol_fl * act / den : 0.0);
    const double v1 = ref_fv_inverse(p, f * (1 - tol_f)), v2 = ref_fv_inverse(p, f * (1 + tol_f));
    const double tol_v = fabs(v2 - v1) + 8 * EPS * (p->v_max + fabs(r.v_ce));
    assert_true(fabs(o.v_ce - r.v_ce) <= tol_v);
    *worst_v = fmax(*worst_v, fabs(o.v_ce - r.v_ce) / p->v_max);
    const int boundary = isfinite(lm) && isfinite(a) && lce > 0 &&
                         (fabs(f - p->N) < 1e-9 || fabs(f - 1.0) < 1e-9 || fabs(den - dm) < 1e-9 * p->Fmax);
    if (boundary) return 1;
    assert_int_equal(r.regularised, o.regularised);
    if (!(r.regularised & 2)) assert_true(fabs(o.f_v - r.f_v) <= tol_f * r.f_v);
    /* F_CE = a·Fmax·f_l·f_v: the f_l and f_v bounds plus 3 roundings */
    const double tol_fv = (r.regularised & 2) ? fabs(hw_hill_fv(p, r.v_ce + tol_v) -
                                                     hw_hill_fv(p, r.v_ce - tol_v)) / r.f_v + 8 * EPS
                                              : tol_f;
    assert_true(fabs(o.F_ce - r.F_ce) <= (tol_fl + tol_fv + 4 * EPS) * fabs(r.F_ce) + TINY);
    return 0;
}

/* 20 000 random inputs per parameter set: l_CE in 0.2..1.8 l_opt (BE, PE and both f_l flanks),
 * l_MTU from slack to 7 % tendon strain (f up to ~3 and more at low a: the continuation above v_max),
 * a from −0.05 to 1 with a = 0 every 50th input (the denominator floor), stimulations beyond the
 * clamp; and the rejected inputs.  Every branch is reached, inputs at a branch point are rare, and
 * a parameter set with another's derived constants fails the comparison (the test can fail). */
static void test_derivs_law_random(void **state)
{
    (void)state;
    hw_hill_params ps[HW_MAX_MUSCLES + 3];
    const int np = param_sets(ps, HW_MAX_MUSCLES + 3);
    assert_true(np >= 10);
    uint64_t rs = 12345;
    long checked = 0, boundary = 0, stale_fail = 0, reg_seen[3] = {0, 0, 0};
    double worst_v = 0.0;
    for (int k = 0; k < np; k++) {
        const hw_hill_params *p = &ps[k];
        const hw_hill_params stale = stale_copy(p, &ps[(k + 1) % np]);
        for (int it = 0; it < 20000; it++) {
            const double lce = p->l_opt * urand(&rs, 0.2, 1.8);
            const double lm = lce + p->l_slack * urand(&rs, 0.97, 1.07);
            const double a = it % 50 == 0 ? 0.0 : urand(&rs, -0.05, 1.0);
            const double stim = urand(&rs, -0.1, 1.2);
            boundary += check_one(p, lm, stim, a, lce, &worst_v);
            checked++;
            hw_hill_out r, x;
            ref_derivs(p, lm, stim, a, lce, &r);
            for (int b = 0; b < 3; b++) reg_seen[b] += (r.regularised >> b) & 1;
            hw_hill_derivs(&stale, lm, stim, a, lce, &x);
            stale_fail += fabs(x.v_ce - r.v_ce) > 1e-9 * p->v_max || fabs(x.F_se - r.F_se) > 8 * EPS * r.F_se;
        }
        const double bad[4][3] = {{NAN, 0.2, 0.04}, {0.3, INFINITY, 0.04}, {0.3, 0.2, -0.01},
                                  {0.3, 0.2, 0.0}};
        for (int b = 0; b < 4; b++) {
            check_one(p, bad[b][0], 0.5, bad[b][1], bad[b][2], &worst_v);
            hw_hill_out o;
            hw_hill_derivs(p, bad[b][0], 0.5, bad[b][1], bad[b][2], &o);
            assert_true(o.F_se == 0.0 && o.F_ce == 0.0 && o.v_ce == 0.0 && o.dl_ce == 0.0);
        }
    }
    fprintf(stderr, "derivs: %ld inputs, %ld at a branch point; floor/continuation/slack seen "
                    "%ld/%ld/%ld; largest |dv_CE|/v_max %.3g\n",
            checked, boundary, reg_seen[0], reg_seen[1], reg_seen[2], worst_v);
    assert_true(boundary < checked / 1000);
    assert_true(reg_seen[0] > 0 && reg_seen[1] > 0 && reg_seen[2] > 0);
    assert_true(stale_fail > checked / 2);
}

/* The edges, for every parameter set: (a) a = 0 exactly, slack and taut tendon, CE on every limb
 * (a slack tendon gives v_CE = −v_max exactly); (b) f_l → 0: CE at 0.02..0.05 l_opt and 2.5..8 l_opt
 * (f_l down to 0 by underflow); (c) v_CE at the branch points of the inversion, f = 1 (v = 0) and
 * f = N (v = v_max), reached within a few 1e-15 from both sides through the force balance (CE at
 * l_opt: f_l = 1, no PE or BE), where v_CE must be continuous; and the inverse itself at f = 1, N and
 * the next doubles. */
static void test_derivs_law_edges(void **state)
{
    (void)state;
    hw_hill_params ps[HW_MAX_MUSCLES + 3];
    const int np = param_sets(ps, HW_MAX_MUSCLES + 3);
    double worst_v = 0.0;
    long at_branch = 0;
    for (int k = 0; k < np; k++) {
        const hw_hill_params *p = &ps[k];
        const double V = p->v_max;
        /* (a) */
        const double lces[] = {0.1, 0.3, 0.5, 0.9, 1.0, 1.1, 1.5, 1.9};
        const double Fs[] = {-1.0, 0.0, 0.01, 0.3, 1.0, 2.0}; /* F/Fmax; −1: slack tendon */
        for (size_t i = 0; i < sizeof lces / sizeof lces[0]; i++)
            for (size_t j = 0; j < sizeof Fs / sizeof Fs[0]; j++) {
                const double lce = lces[i] * p->l_opt;
                const double lm = lce + (Fs[j] < 0 ? 0.9 * p->l_slack : hw_hill_se_length(p, Fs[j] * p->Fmax));
                check_one(p, lm, 0.3, 0.0, lce, &worst_v);
                hw_hill_out o;
                hw_hill_derivs(p, lm, 0.3, 0.0, lce, &o);
                assert_true(o.F_ce == 0.0);
                if (Fs[j] < 0 && lce >= p->l_opt * (1 - p->w)) assert_true(o.v_ce == -V);
            }
        /* (b) */
        const double far[] = {0.02, 0.05, 2.5, 4.0, 8.0};
        for (size_t i = 0; i < sizeof far / sizeof far[0]; i++)
            for (int ia = 0; ia < 3; ia++)
                for (int iF = 0; iF < 2; iF++) {
                    const double lce = far[i] * p->l_opt, a = ia == 0 ? 0.01 : 0.5 * ia;
                    const double lm = lce + hw_hill_se_length(p, (iF ? 0.5 : 0.01) * p->Fmax);
                    check_one(p, lm, 0.5, a, lce, &worst_v);
                    hw_hill_out o;
                    hw_hill_derivs(p, lm, 0.5, a, lce, &o);
                    assert_true(o.f_l >= 0.0 && o.f_l < 1e-6);
                }
        /* (c); continuity: |v − v(f0)| within the steepest slope of v(f) (at f = N) times |f − f0| */
        const double lip = V * (1 + 7.56 * p->K) / (p->N - 1), targets[2] = {1.0, p->N};
        for (int b = 0; b < 2; b++)
            for (int d = -6; d <= 6; d++) {
                const double a = 0.5, F = targets[b] * a * p->Fmax * (1.0 + 1e-15 * d);
                const double lm = p->l_opt + hw_hill_se_length(p, F);
                at_branch += check_one(p, lm, 0.5, a, p->l_opt, &worst_v);
                hw_hill_out o;
                hw_hill_derivs(p, lm, 0.5, a, p->l_opt, &o);
                const double f = o.F_se / (a * p->Fmax); /* f_l = 1, no PE or BE at l_opt */
                assert_true(fabs(f - targets[b]) < 1e-13);
                assert_true(fabs(o.v_ce - (b ? V : 0.0)) <= lip * fabs(f - targets[b]) + 8 * EPS * V);
            }
        for (int b = 0; b < 2; b++) {
            const double f0 = targets[b], fs[3] = {nextafter(f0, 0.0), f0, nextafter(f0, 10.0)};
            for (int i = 0; i < 3; i++) {
                const double v = hw_hill_fv_inverse(p, fs[i]), r = ref_fv_inverse(p, fs[i]);
                assert_true(fabs(v - r) <= 8 * EPS * V);
                assert_true(fabs(v - (b ? V : 0.0)) <= lip * fabs(fs[i] - f0) + 8 * EPS * V);
            }
        }
    }
    assert_true(at_branch > 0); /* the edge inputs reach the branch points */
    fprintf(stderr, "derivs edges: largest |dv_CE|/v_max %.3g\n", worst_v);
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
        cmocka_unit_test(test_derivs_law_random),
        cmocka_unit_test(test_derivs_law_edges),
        cmocka_unit_test(test_isometric_settles),
        cmocka_unit_test(test_quick_release_hill_hyperbola),
        cmocka_unit_test(test_energy_audit_pendulum),
    };
    return cmocka_run_group_tests_name("hill", laws, NULL, NULL);
}
