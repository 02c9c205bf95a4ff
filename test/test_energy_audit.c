/* Energy audit of a muscle-driven single-joint leg: a pendulum (the shank about the knee)
 * driven by a Hill MTU (muscle/muscle.h: GH2010 quadratic tendon, f_l, f_v, PE; buffer elasticity
 * off) through a GH2010 cos-law moment arm with ρ = 0.7, plus a rotary SEC (muscle/sec.h) and a
 * viscous joint damper.  With E = ½Iω² + m g d (1 − cos θ) + E_SE + E_SEC,
 *     dE/dt = P_CE − b ω²,   P_CE = −(F_SE + F_BE)·v_CE   (the contractile side: CE + PE under f_v)
 * holds exactly if the torque is −F·∂l/∂θ (HW_TORQUE_CONSISTENT), the state derivative l̇_CE is the v_CE
 * of the force balance, and the SEC is a conservative spring that releases at zero stretch.  Both
 * works are integrated as quadratures; the audit must close to integrator tolerance.  With the
 * GH2010 Simulink torque arm (no ρ) it must NOT close: the test fails when energy is created. */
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
#include "muscle/sec.h"

typedef struct leg {
    hw_hill_params p;
    hw_mtu_geom g;
    hw_sec_def sd;
    hw_sec_state ss;
    double I, mgd, b;
    int bad;
} leg;

static double stim(double t)
{
    return 0.35 + 0.3 * sin(2.0 * HW_PI * 1.5 * t);
}

/* y = (θ, ω, a, l_CE, W_CE, D, W_joint) */
static int leg_rhs(double t, const double *y, double *yd, void *u)
{
    leg *L = u;
    double l_mtu = hw_geom_length(&L->g, y, NULL, NULL);
    hw_hill_out o;
    if (hw_hill_derivs(&L->p, l_mtu, stim(t), y[2], y[3], &o)) {
        L->bad++;
        return 1;
    }
    double Q[1] = {0.0};
    hw_geom_add_torques(&L->g, y, o.F_se, Q);
    hw_sec_out so;
    hw_sec_eval(&L->sd, &L->ss, y, y + 1, &so);
    yd[0] = y[1];
    yd[1] = (Q[0] + so.tau[0] - L->mgd * sin(y[0]) - L->b * y[1]) / L->I;
    yd[2] = o.da;
    yd[3] = o.dl_ce;
    yd[4] = -(o.F_se + o.F_be) * o.v_ce;
    yd[5] = L->b * y[1] * y[1];
    yd[6] = Q[0] * y[1];
    return 0;
}

static int leg_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    leg *L = u;
    g[0] = hw_sec_root(&L->sd, &L->ss, y);
    return 0;
}

static int leg_handler(double t, double *y, const int *fired, void *u)
{
    (void)y;
    leg *L = u;
    if (fired[0] < 0)
        hw_sec_on_root(&L->ss, t);
    return HW_SIM_CONTINUE;
}

/* Elastic energy of the GH2010 quadratic tendon: ∫ Fmax ((x − l_s)/(l_s ε))² dx = Fmax Δ³/(3 l_s² ε²). */
static double e_se(const hw_hill_params *p, double l_se)
{
    double d = l_se - p->l_slack;
    return d > 0 ? p->Fmax * d * d * d / (3.0 * p->l_slack * p->l_slack * p->eps_ref * p->eps_ref) : 0.0;
}

static double energy(const leg *L, const double *y)
{
    double l_mtu = hw_geom_length(&L->g, y, NULL, NULL);
    hw_sec_out so;
    hw_sec_eval(&L->sd, &L->ss, y, NULL, &so);
    return 0.5 * L->I * y[1] * y[1] + L->mgd * (1.0 - cos(y[0])) + e_se(&L->p, l_mtu - y[3]) + so.energy;
}

static void setup_leg(leg *L, hw_torque_arm arm)
{
    memset(L, 0, sizeof *L);
    L->p = hw_hill_default_params();
    L->p.Fmax = 1500.0;
    L->p.l_opt = 0.10;
    L->p.v_max = 1.2; /* 12 l_opt/s */
    L->p.l_slack = 0.30;
    L->p.use_be = 0;
    L->g.nj = 1;
    L->g.l_ref = L->p.l_opt + L->p.l_slack;
    L->g.torque_arm = arm;
    hw_mtu_joint *j = &L->g.j[0];
    j->q = 0;
    j->dphi_dq = 1.0;
    j->phi_q0 = HW_PI / 2; /* φ = 90° + θ */
    j->kind = HW_ARM_COS;
    j->r = 0.05;
    j->phi_max = 100.0 * HW_DEG;
    j->phi_ref = 90.0 * HW_DEG;
    j->rho = 0.7;
    j->d = 1.0;
    assert_int_equal(hw_hill_finalize(&L->p, NULL, 0), 0);
    hw_geom_finalize(&L->g);
    L->sd.nj = 1;
    L->sd.R[0] = 1.0; /* stretched as the muscle drives θ up: resists it */
    L->sd.k = 40.0;
    L->sd.junction = -1;
    hw_sec_state_init(&L->ss);
    L->I = 0.3;
    L->mgd = 3.0 * 9.81 * 0.25;
    L->b = 0.8;
}

/* Returns the audit residual ΔE − (W_CE − D) and the works, after T seconds. */
static double run_leg(hw_torque_arm arm, double *W_ce, double *D, double *W_joint, double *dKEPE,
                      long *releases)
{
    static leg L;
    setup_leg(&L, arm);
    double y0[7] = {0.1, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0};
    double l_mtu = hw_geom_length(&L.g, y0, NULL, NULL);
    assert_int_equal(hw_hill_equilibrium(&L.p, l_mtu, y0[2], &y0[3]), 0);
    hw_sec_engage(&L.sd, &L.ss, y0, 0.0);
    hw_sim_config c = hw_sim_default_config();
    c.rtol = 1e-9;
    c.atol = 1e-12;
    char err[256] = "";
    hw_sim *sim = hw_sim_create(&c, leg_rhs, &L, err, sizeof err);
    if (!sim)
        fail_msg("%s", err);
    assert_true(hw_sim_add_part(sim, "leg", 7) >= 0);
    int dir = -1;
    assert_true(hw_sim_add_events(sim, 1, &dir, leg_roots, leg_handler, &L) >= 0);
    double E0 = energy(&L, y0), KP0 = 0.5 * L.I * y0[1] * y0[1] + L.mgd * (1 - cos(y0[0]));
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    if (hw_sim_run(sim, 3.0) != HW_SIM_REACHED_END)
        fail_msg("run failed: %s", hw_sim_message(sim));
    const double *y = hw_sim_state(sim);
    double E1 = energy(&L, y);
    *W_ce = y[4];
    *D = y[5];
    *W_joint = y[6];
    *dKEPE = 0.5 * L.I * y[1] * y[1] + L.mgd * (1 - cos(y[0])) - KP0;
    *releases = L.ss.n_release;
    hw_sim_destroy(&sim);
    return (E1 - E0) - (*W_ce - *D);
}

/* Consistent torque arm: the audit closes.  Bound 1e-6 of the gross work |W_CE| + D (rtol 1e-9 on
 * states whose energies are ~1–10 J; the quadratures carry the same relative error). */
static void test_energy_audit_closes(void **state)
{
    (void)state;
    double Wce, D, Wj, dKP;
    long rel;
    double r = run_leg(HW_TORQUE_CONSISTENT, &Wce, &D, &Wj, &dKP, &rel);
    double scale = fabs(Wce) + D;
    printf("  audit: W_CE %.6f J, dissipated %.6f J, joint work %.6f J, residual %.3e J, SEC releases %ld\n",
           Wce, D, Wj, r, rel);
    assert_true(D > 0.1 && fabs(Wce) > 0.1); /* the audit has something to balance */
    assert_true(rel >= 1);                   /* the clutch cycled through its release event */
    assert_true(fabs(r) < 1e-6 * scale);
    /* joint-level audit: Δ(KE + PE) = W_joint + W_SEC − D, with W_SEC = −ΔE_SEC = 0 after release */
    assert_true(fabs(dKP - (Wj - D)) < 1e-6 * scale);
}

/* GH2010 Simulink torque arm (τ = r cos(φ − φ_max) F, no ρ): the torque is 1/ρ = 1.43× the virtual-work
 * torque, so the audit is off by ~(1/ρ − 1)·W_joint — far outside the tolerance above. */
static void test_energy_audit_detects_inconsistent_arm(void **state)
{
    (void)state;
    double Wce, D, Wj, dKP;
    long rel;
    double r = run_leg(HW_TORQUE_GH2010, &Wce, &D, &Wj, &dKP, &rel);
    assert_true(fabs(r) > 1e-3 * (fabs(Wce) + D));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_audit_closes),
        cmocka_unit_test(test_energy_audit_detects_inconsistent_arm),
    };
    return cmocka_run_group_tests_name("energy_audit", tests, NULL, NULL);
}
