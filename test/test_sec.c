/* muscle/sec.h: series-elastic clutches (Eq. 2.1–2.3), the Achilles junction, the hip ligament and
 * the GH2010 joint soft limits.  Physics is checked against closed
 * forms (harmonic half-periods, Eq. 2.4 numbers), conservation (energy returned = energy stored,
 * power balance), an independent bisection of the junction force balance, virtual work (torque =
 * −∂V/∂θ by finite differences) and continuity sweeps (the model-file sections: test_sec_load). */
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
#include "test/util.h"

/* ---- SEC pure law ------------------------------------------------------------------------------ */

static hw_sec_def mono(double R, double k)
{
    hw_sec_def d;
    memset(&d, 0, sizeof d);
    snprintf(d.name, sizeof d.name, "mono");
    d.nj = 1;
    d.R[0] = R;
    d.k = k;
    d.junction = -1;
    return d;
}

static hw_sec_def biart(double R1, double R2, double k)
{
    hw_sec_def d = mono(R1, k);
    d.nj = 2;
    d.R[1] = R2;
    d.body[0] = 1;
    d.body[1] = 2;
    return d;
}

static void test_sec_mono_sign_and_magnitude(void **state)
{
    (void)state;
    /* knee-extensor-like: flexion (θ up) stretches it; k = 100 N·m/rad */
    hw_sec_def d = mono(1.0, 100.0);
    hw_sec_state st;
    hw_sec_state_init(&st);
    hw_sec_out o;
    double th = 0.3;
    assert_int_equal(hw_sec_eval(&d, &st, &th, NULL, &o), 0);
    assert_true(o.F == 0.0 && o.tau[0] == 0.0); /* disengaged: no torque */
    double th0 = 0.2;
    hw_sec_engage(&d, &st, &th0, 1.5);
    assert_int_equal(st.engaged, 1);
    assert_true(st.t_engage == 1.5);
    /* s = 0.1 rad → F = 10 N·m, τ = −10 N·m (resists further flexion) — exact in binary up to 1 ulp */
    assert_int_equal(hw_sec_eval(&d, &st, &th, NULL, &o), 0);
    assert_true(fabs(o.s - 0.1) < 1e-15 && fabs(o.F - 10.0) < 1e-12 && fabs(o.tau[0] + 10.0) < 1e-12);
    assert_true(fabs(o.energy - 0.5) < 1e-12);
    /* shortened below equilibrium: pull only → zero torque, root negative */
    double th2 = 0.1;
    assert_int_equal(hw_sec_eval(&d, &st, &th2, NULL, &o), 0);
    assert_true(o.F == 0.0 && o.tau[0] == 0.0 && o.energy == 0.0);
    assert_true(hw_sec_root(&d, &st, &th2) < 0.0);
    /* dorsiflexor-like: plantarflexion (θ down) stretches it → positive (dorsiflexing) torque */
    hw_sec_def df = mono(-1.0, 100.0);
    hw_sec_state sd;
    hw_sec_state_init(&sd);
    double z = 0.0, pf = -0.05;
    hw_sec_engage(&df, &sd, &z, 0.0);
    hw_sec_eval(&df, &sd, &pf, NULL, &o);
    assert_true(fabs(o.tau[0] - 5.0) < 1e-12);
    /* non-finite input: recoverable status, zero output */
    double bad = NAN;
    assert_int_equal(hw_sec_eval(&d, &st, &bad, NULL, &o), 1);
    assert_true(o.F == 0.0);
    /* a junction SEC is left to hw_junction_*: no force and no root from the plain SEC calls */
    d.junction = 0;
    assert_int_equal(hw_sec_eval(&d, &st, &th, NULL, &o), 0);
    assert_true(o.F == 0.0 && o.tau[0] == 0.0 && hw_sec_root(&d, &st, &th) == 1.0);
}

static void test_sec_engage_rules(void **state)
{
    (void)state;
    hw_sec_def d = mono(1.0, 50.0);
    hw_sec_state st;
    hw_sec_state_init(&st);
    assert_true(hw_sec_root(&d, &st, (double[]){0.0}) == 1.0); /* disengaged: never crosses */
    hw_sec_engage(&d, &st, (double[]){0.0}, 0.0);
    /* re-engaging while stretched keeps the stored energy (equilibrium unchanged) */
    hw_sec_engage(&d, &st, (double[]){0.2}, 0.1);
    assert_true(st.lambda0 == 0.0 && st.n_engage == 1);
    /* the root equals the stretch while engaged */
    assert_true(fabs(hw_sec_root(&d, &st, (double[]){0.2}) - 0.2) < 1e-15);
    /* re-engaging while slack resets the equilibrium */
    hw_sec_engage(&d, &st, (double[]){-0.1}, 0.2);
    assert_true(st.lambda0 == -0.1 && st.n_engage == 2);
    /* forced release books the discarded energy */
    hw_sec_release(&d, &st, (double[]){0.1}, 0.3);
    assert_int_equal(st.engaged, 0);
    assert_true(fabs(st.lost - 0.5 * 50.0 * 0.2 * 0.2) < 1e-12);
    hw_sec_engage(&d, &st, (double[]){0.0}, 0.4);
    hw_sec_on_root(&st, 0.5);
    assert_int_equal(st.engaged, 0);
    assert_true(st.t_release == 0.5);
}

/* Biarticular: τ_j = −R_j F, and p = −Σ τ_j θ̇_j = dE/dt along a smooth path (central difference,
 * step 1e-5 s: truncation error ~h²·E''' ≈ 1e-8 of p, so 1e-6 relative is a real test; dropping a
 * factor R_j or the sign of τ fails by O(1)). */
static void test_sec_biarticular_torques_and_power(void **state)
{
    (void)state;
    hw_sec_def d = biart(0.05, -0.04, 2.0e4);
    hw_sec_state st;
    hw_sec_state_init(&st);
    hw_sec_engage(&d, &st, (double[]){0.1, 0.5}, 0.0);
    for (int i = 1; i <= 20; i++) {
        double t = 0.02 * i, h = 1e-5;
        double th[2], thd[2], thp[2], thm[2];
#define PATH(tt, out)                                                                              \
    do {                                                                                           \
        (out)[0] = 0.1 + 0.4 * sin(3.0 * (tt));                                                    \
        (out)[1] = 0.5 - 0.3 * sin(2.0 * (tt));                                                    \
    } while (0)
        PATH(t, th);
        PATH(t + h, thp);
        PATH(t - h, thm);
        thd[0] = 1.2 * cos(3.0 * t);
        thd[1] = -0.6 * cos(2.0 * t);
        hw_sec_out o, op, om;
        hw_sec_eval(&d, &st, th, thd, &o);
        hw_sec_eval(&d, &st, thp, NULL, &op);
        hw_sec_eval(&d, &st, thm, NULL, &om);
        double s = 0.05 * (th[0] - 0.1) - 0.04 * (th[1] - 0.5); /* Eq. 2.1 by hand */
        double F = s > 0 ? 2.0e4 * s : 0.0;
        assert_true(fabs(o.F - F) <= 1e-9 * (1.0 + F));
        assert_true(fabs(o.tau[0] + 0.05 * F) <= 1e-9 * (1.0 + F));  /* Eq. 2.2 */
        assert_true(fabs(o.tau[1] - 0.04 * F) <= 1e-9 * (1.0 + F));  /* Eq. 2.3 */
        double p = -(o.tau[0] * thd[0] + o.tau[1] * thd[1]);
        assert_true(fabs(p - o.power) <= 1e-12 * (1.0 + fabs(p)));
        double dE = (op.energy - om.energy) / (2.0 * h);
        if (s > 1e-4) /* away from the kink at s = 0 */
            assert_true(fabs(dE - p) <= 1e-6 * (1.0 + fabs(p)));
#undef PATH
    }
}

/* ---- SEC cycles integrated by hw_sim ------------------------------------------------------------ */

typedef struct rotor {
    int nj;
    double I[2];
    hw_sec_def d;
    hw_sec_state st;
    double t_release;
    double s_release;
} rotor;

/* y = (θ_1..θ_nj, ω_1..ω_nj, W_in, W_out): W_in = ∫ max(p, 0), W_out = ∫ max(−p, 0), p = absorbed. */
static int rotor_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    rotor *r = u;
    hw_sec_out o;
    if (hw_sec_eval(&r->d, &r->st, y, y + r->nj, &o))
        return 1;
    for (int j = 0; j < r->nj; j++) {
        yd[j] = y[r->nj + j];
        yd[r->nj + j] = o.tau[j] / r->I[j];
    }
    yd[2 * r->nj] = o.power > 0 ? o.power : 0.0;
    yd[2 * r->nj + 1] = o.power < 0 ? -o.power : 0.0;
    return 0;
}

static int rotor_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    rotor *r = u;
    g[0] = hw_sec_root(&r->d, &r->st, y);
    return 0;
}

static int rotor_handler(double t, double *y, const int *fired, void *u)
{
    rotor *r = u;
    if (fired[0] < 0 && r->st.engaged) {
        r->s_release = hw_sec_root(&r->d, &r->st, y);
        r->t_release = t;
        hw_sec_on_root(&r->st, t);
    }
    return HW_SIM_CONTINUE;
}

static hw_sim *rotor_sim(rotor *r, const double *y0)
{
    hw_sim_config c = hw_sim_default_config();
    c.rtol = 1e-10;
    c.atol = 1e-12;
    char err[256] = "";
    hw_sim *sim = hw_sim_create(&c, rotor_rhs, r, err, sizeof err);
    if (!sim)
        fail_msg("hw_sim_create: %s", err);
    assert_true(hw_sim_add_part(sim, "rotor", 2 * r->nj + 2) >= 0);
    int dir = -1;
    assert_true(hw_sim_add_events(sim, 1, &dir, rotor_roots, rotor_handler, r) >= 0);
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    return sim;
}

/* A rotor of inertia I hits an engaged rotary SEC with speed ω0: the clutch must release exactly at
 * zero stretch after half a period π·sqrt(I/k), the rotor leaves with −ω0, and the work returned
 * equals the work stored, ½·I·ω0².  Tolerances: rtol 1e-10 → times and energies to ~1e-8 relative;
 * the event leaves |s| at the root-location tolerance (~1e-14 rad).  Missing the event (clutch stays
 * engaged) would reverse the rotor again; a wrong torque sign never returns. */
static void test_sec_cycle_returns_stored_work(void **state)
{
    (void)state;
    rotor r;
    memset(&r, 0, sizeof r);
    r.nj = 1;
    r.I[0] = 0.5;
    r.d = mono(1.0, 40.0);
    hw_sec_state_init(&r.st);
    double w0 = 2.0, th0 = 0.1;
    hw_sec_engage(&r.d, &r.st, &th0, 0.0);
    double y0[4] = {th0, w0, 0.0, 0.0};
    hw_sim *sim = rotor_sim(&r, y0);
    assert_int_equal(hw_sim_run(sim, 1.0), HW_SIM_REACHED_END);
    const double *y = hw_sim_state(sim);
    double T_half = HW_PI * sqrt(0.5 / 40.0);
    assert_int_equal(r.st.n_release, 1);
    assert_int_equal(r.st.engaged, 0);
    assert_true(fabs(r.t_release - T_half) < 1e-8);
    assert_true(fabs(r.s_release) < 1e-10);
    double E0 = 0.5 * 0.5 * w0 * w0;
    assert_true(fabs(y[2] - E0) < 1e-8 * E0);      /* stored */
    assert_true(fabs(y[3] - E0) < 1e-8 * E0);      /* returned */
    assert_true(fabs(y[1] + w0) < 1e-8 * w0);      /* leaves with −ω0 */
    /* after release it coasts: θ(1) = θ0 − ω0 (1 − T_half) */
    assert_true(fabs(y[0] - (th0 - w0 * (1.0 - T_half))) < 1e-7);
    hw_sim_destroy(&sim);
}

/* Two rotors coupled by a biarticular SEC (R = 0.05, −0.04 m, k = 2e4 N/m): kinetic + spring energy
 * is conserved while engaged, the clutch releases at s = 0 and the kinetic energy returns to its
 * initial value; W_in = W_out. */
static void test_sec_biarticular_cycle(void **state)
{
    (void)state;
    rotor r;
    memset(&r, 0, sizeof r);
    r.nj = 2;
    r.I[0] = 0.05;
    r.I[1] = 0.08;
    r.d = biart(0.05, -0.04, 2.0e4);
    hw_sec_state_init(&r.st);
    double th0[2] = {0.2, -0.1};
    hw_sec_engage(&r.d, &r.st, th0, 0.0);
    double y0[6] = {th0[0], th0[1], 3.0, 1.0, 0.0, 0.0}; /* ṡ = 0.15 − 0.04 = 0.11 m/s: stretching */
    hw_sim *sim = rotor_sim(&r, y0);
    double KE0 = 0.5 * (0.05 * 9.0 + 0.08 * 1.0);
    assert_int_equal(hw_sim_run(sim, 0.05), HW_SIM_REACHED_END);
    assert_int_equal(r.st.engaged, 1);
    const double *y = hw_sim_state(sim);
    hw_sec_out o;
    hw_sec_eval(&r.d, &r.st, y, y + 2, &o);
    double KE = 0.5 * (0.05 * y[2] * y[2] + 0.08 * y[3] * y[3]);
    assert_true(o.energy > 0.1 * KE0); /* really stretched mid-cycle */
    assert_true(fabs(KE + o.energy - KE0) < 1e-8 * KE0);
    assert_true(fabs(y[4] - y[5] - o.energy) < 1e-8 * KE0); /* ∫ absorbed power = stored energy */
    assert_int_equal(hw_sim_run(sim, 1.0), HW_SIM_REACHED_END);
    y = hw_sim_state(sim);
    assert_int_equal(r.st.n_release, 1);
    assert_true(fabs(r.s_release) < 1e-10);
    KE = 0.5 * (0.05 * y[2] * y[2] + 0.08 * y[3] * y[3]);
    assert_true(fabs(KE - KE0) < 1e-8 * KE0);
    assert_true(fabs(y[4] - y[5]) < 1e-8 * KE0);
    assert_true(y[4] > 0.1 * KE0);
    hw_sim_destroy(&sim);
}

/* ---- Achilles junction ------------------------------------------------------------------------- */

static hw_junction_def junction(hw_junction_muscle_kind kind)
{
    hw_junction_def j;
    memset(&j, 0, sizeof j);
    snprintf(j.name, sizeof j.name, "achilles");
    j.ankle_body = 1;
    j.r_ankle = 0.05;
    j.k_achilles = 2.8e5;
    j.l_achilles = 0.2;
    j.muscle_kind = kind;
    j.muscle = -1;
    j.k_se = 1.2e5;
    j.l_slack = 0.1;
    j.path_ref = 0.2 + 0.05 + 0.1; /* l_A + l_opt + l_slack */
    j.theta_ref = 0.0;
    j.sec = 0;
    return j;
}

/* Independent solution of the balance by bisection on the residual F_A − F_m − F_G (monotone). */
static double bisect_x(const hw_junction_def *j, const hw_sec_def *sd, const hw_sec_state *ss,
                       const hw_junction_in *in)
{
    double LM = j->path_ref + j->r_ankle * (in->theta_ankle - j->theta_ref);
    double aM = LM - in->l_ce - j->l_slack;
    double aG = ss && ss->engaged ? hw_sec_lambda(sd, in->theta_sec) - ss->lambda0 : -1e9;
    double lo = j->l_achilles, hi = j->l_achilles + 10.0;
    for (int it = 0; it < 200; it++) {
        double x = 0.5 * (lo + hi);
        double FA = x > j->l_achilles ? j->k_achilles * (x - j->l_achilles) : 0.0;
        double Fm = j->muscle_kind == HW_JUNCTION_MUSCLE_CE ? (aM > x ? j->k_se * (aM - x) : 0.0)
                    : j->muscle_kind == HW_JUNCTION_MUSCLE_FORCE ? fmax(in->F_muscle, 0.0)
                                                                 : 0.0;
        double FG = aG > x ? sd->k * (aG - x) : 0.0;
        if (FA - Fm - FG > 0)
            hi = x;
        else
            lo = x;
    }
    return lo;
}

static void set_in(hw_junction_in *in, double ta, double tk, double lce, double Fm)
{
    memset(in, 0, sizeof *in);
    in->theta_ankle = ta;
    in->theta_sec[0] = ta;
    in->theta_sec[1] = tk;
    in->l_ce = lce;
    in->F_muscle = Fm;
}

/* Balance F_A = F_m + F_G to rounding (1e-9 relative), x equal to an independent bisection (1e-12 m),
 * all forces ≥ 0, over a grid that visits every slack/taut combination. */
static void test_junction_force_balance(void **state)
{
    (void)state;
    hw_junction_def j = junction(HW_JUNCTION_MUSCLE_CE);
    hw_sec_def g = biart(0.05, -0.04, 3.0e4);
    g.body[0] = 1;
    g.body[1] = 2;
    hw_sec_state ss;
    hw_sec_state_init(&ss);
    hw_junction_in in;
    set_in(&in, 0.0, 0.3, 0.05, 0.0);
    hw_junction_engage_sec(&j, &g, &ss, &in, 0.0);
    int seen[8] = {0};
    for (int ia = -20; ia <= 20; ia++)
        for (int ik = -10; ik <= 10; ik++)
            for (int il = -5; il <= 5; il++) {
                set_in(&in, 0.02 * ia, 0.3 + 0.05 * ik, 0.05 + 0.004 * il, 0.0);
                hw_junction_out o;
                assert_int_equal(hw_junction_solve(&j, &g, &ss, &in, &o), 0);
                assert_true(o.F_achilles >= 0 && o.F_muscle >= 0 && o.F_sec >= 0);
                assert_true(o.x >= j.l_achilles);
                double Fs = o.F_muscle + o.F_sec;
                assert_true(fabs(o.F_achilles - Fs) <= 1e-9 * (1.0 + Fs));
                assert_true(fabs(o.x - bisect_x(&j, &g, &ss, &in)) < 1e-12);
                /* torques: τ_ankle = −r_a F_A, τ_knee = −R_k F_G */
                assert_true(fabs(o.tau_ankle + 0.05 * o.F_achilles) <= 1e-9 * (1.0 + o.F_achilles));
                assert_true(fabs(o.tau_sec[1] - 0.04 * o.F_sec) <= 1e-12 * (1.0 + o.F_sec));
                /* the AP MTU length is consistent with the muscle's own linear SE law */
                double fse = o.l_mtu - in.l_ce - j.l_slack;
                assert_true(fabs((fse > 0 ? j.k_se * fse : 0.0) - o.F_muscle) <=
                            1e-6 * (1.0 + o.F_muscle));
                seen[o.taut]++;
            }
    /* slack everything, Achilles+AP, Achilles+SEC, all three */
    assert_true(seen[0] > 0 && seen[3] > 0 && seen[5] > 0 && seen[7] > 0);
}

/* Virtual work: with the junction in equilibrium, τ = −∂V/∂θ where V is the springs' energy at the
 * solved x (envelope theorem; the CE end is held fixed).  Central differences with h = 1e-7 rad:
 * error ~ h²·V''' plus rounding 1e-16·V/h, far below the 1e-5 relative bound; using the AP arm for
 * the SEC or dropping the knee term fails by O(1). */
static void test_junction_virtual_work(void **state)
{
    (void)state;
    hw_junction_def j = junction(HW_JUNCTION_MUSCLE_CE);
    hw_sec_def g = biart(0.05, -0.04, 3.0e4);
    hw_sec_state ss;
    hw_sec_state_init(&ss);
    hw_junction_in in;
    set_in(&in, -0.1, 0.5, 0.05, 0.0);
    hw_junction_engage_sec(&j, &g, &ss, &in, 0.0);
    const double pts[][3] = {{0.1, 0.4, 0.045}, {0.2, 0.2, 0.05}, {0.05, 0.3, 0.03}, {0.15, 0.45, 0.06}};
    for (size_t p = 0; p < sizeof pts / sizeof pts[0]; p++) {
        double ta = pts[p][0], tk = pts[p][1], lce = pts[p][2], h = 1e-7;
        hw_junction_out o, a, b;
        set_in(&in, ta, tk, lce, 0);
        hw_junction_solve(&j, &g, &ss, &in, &o);
        assert_true(o.F_achilles > 10.0);
        set_in(&in, ta + h, tk, lce, 0);
        hw_junction_solve(&j, &g, &ss, &in, &a);
        set_in(&in, ta - h, tk, lce, 0);
        hw_junction_solve(&j, &g, &ss, &in, &b);
        double dVa = (a.energy - b.energy) / (2 * h);
        assert_true(fabs(o.tau_ankle + dVa) <= 1e-5 * (1.0 + fabs(dVa)));
        set_in(&in, ta, tk + h, lce, 0);
        hw_junction_solve(&j, &g, &ss, &in, &a);
        set_in(&in, ta, tk - h, lce, 0);
        hw_junction_solve(&j, &g, &ss, &in, &b);
        double dVk = (a.energy - b.energy) / (2 * h);
        assert_true(fabs(o.tau_sec[1] + dVk) <= 1e-5 * (1.0 + fabs(dVk)));
    }
}

/* Continuity: sweep each input finely (step δ) through the slack/taut switches of both branches; no
 * output may jump by more than its Lipschitz bound: |Δx| ≤ (|r_a| + |R_k|)·δ (x is a weighted mean of
 * the branch anchors) and |ΔF| ≤ k_max·2·(|r_a| + |R_k|)·δ for angles.  A jump of one branch force
 * at engagement/disengagement (e.g. a wrong tie-break or a stale active set) is ≥ 100× that. */
static void test_junction_continuity_sweeps(void **state)
{
    (void)state;
    for (int mode = 0; mode < 2; mode++) {
        hw_junction_def j = junction(mode == 0 ? HW_JUNCTION_MUSCLE_CE : HW_JUNCTION_MUSCLE_FORCE);
        hw_sec_def g = biart(0.05, -0.04, 3.0e4);
        hw_sec_state ss;
        hw_sec_state_init(&ss);
        hw_junction_in in;
        set_in(&in, 0.0, 0.3, 0.05, 0.0);
        hw_junction_engage_sec(&j, &g, &ss, &in, 0.0);
        const double kmax = 2.8e5, arm = 0.09;
        for (int var = 0; var < 3; var++) {
            hw_junction_out prev;
            int first = 1, switches = 0;
            const int N = 20000;
            for (int i = 0; i <= N; i++) {
                double u = (double)i / N;
                double ta = 0.0, tk = 0.3, lce = 0.05, Fm = 0.0, delta;
                if (var == 0) { /* ankle: plantarflexed (all slack) → dorsiflexed (all taut) */
                    ta = -0.4 + 0.8 * u;
                    delta = 0.8 / N * arm;
                } else if (var == 1) { /* knee: SEC slack ↔ taut */
                    ta = 0.05;
                    tk = -0.5 + 1.5 * u;
                    delta = 1.5 / N * arm;
                } else { /* muscle side: CE length or source force */
                    ta = 0.05;
                    lce = 0.02 + 0.06 * u;
                    Fm = 3000.0 * u;
                    delta = mode == 0 ? 0.06 / N : 3000.0 / N / j.k_achilles;
                }
                set_in(&in, ta, tk, lce, Fm);
                hw_junction_out o;
                hw_junction_solve(&j, &g, &ss, &in, &o);
                if (!first) {
                    assert_true(fabs(o.x - prev.x) <= delta * 1.000001 + 1e-15);
                    double dF = kmax * 2.0 * delta + 1e-9;
                    assert_true(fabs(o.F_achilles - prev.F_achilles) <= dF);
                    assert_true(fabs(o.F_muscle - prev.F_muscle) <= dF);
                    assert_true(fabs(o.F_sec - prev.F_sec) <= dF);
                    switches += o.taut != prev.taut;
                }
                prev = o;
                first = 0;
            }
            if (!(mode == 1 && var == 2)) /* (force mode, F sweep: SEC may stay taut) */
                assert_true(switches >= 1);
        }
    }
}

/* Engaging the junction SEC leaves the junction where it was (force-continuous, F_G = 0 at t0);
 * at its release root (s = 0) the solution with and without the SEC coincide. */
static void test_junction_engage_release_continuity(void **state)
{
    (void)state;
    hw_junction_def j = junction(HW_JUNCTION_MUSCLE_CE);
    hw_sec_def g = biart(0.05, -0.04, 3.0e4);
    hw_sec_state ss;
    hw_sec_state_init(&ss);
    hw_junction_in in;
    set_in(&in, 0.1, 0.2, 0.045, 0.0);
    hw_junction_out before, after;
    hw_junction_solve(&j, &g, &ss, &in, &before);
    assert_true(before.F_achilles > 100.0); /* loaded by the AP alone */
    assert_true(hw_junction_sec_root(&j, &g, &ss, &in) == 1.0);
    hw_junction_engage_sec(&j, &g, &ss, &in, 0.3);
    hw_junction_solve(&j, &g, &ss, &in, &after);
    assert_true(fabs(after.x - before.x) < 1e-15 && fabs(after.F_sec) < 1e-9);
    assert_true(fabs(after.F_achilles - before.F_achilles) < 1e-9);
    assert_true(fabs(hw_junction_sec_root(&j, &g, &ss, &in)) < 1e-15);
    /* knee extension stretches the gastrocnemius SEC (R_k < 0): it takes load, AP unloads */
    set_in(&in, 0.1, 0.1, 0.045, 0.0);
    hw_junction_solve(&j, &g, &ss, &in, &after);
    assert_true(after.F_sec > 10.0 && after.F_muscle < before.F_muscle);
    assert_true(hw_junction_sec_root(&j, &g, &ss, &in) > 0.0);
    /* find the knee angle where s = 0 again by bisection on the root, compare with/without SEC */
    double lo = 0.1, hi = 0.4;
    for (int i = 0; i < 100; i++) {
        double m = 0.5 * (lo + hi);
        set_in(&in, 0.1, m, 0.045, 0.0);
        if (hw_junction_sec_root(&j, &g, &ss, &in) > 0)
            lo = m;
        else
            hi = m;
    }
    set_in(&in, 0.1, lo, 0.045, 0.0);
    hw_junction_out with, without;
    hw_junction_solve(&j, &g, &ss, &in, &with);
    hw_junction_solve(&j, &g, NULL, &in, &without);
    assert_true(fabs(with.F_achilles - without.F_achilles) < 1e-6);
    assert_true(with.F_sec < 1e-6);
}

/* Chapter 2 inverse: FORCE mode forward solve with F_m, then the inverse from F_A returns F_m. */
static void test_junction_clamped_inverse_round_trip(void **state)
{
    (void)state;
    hw_junction_def j = junction(HW_JUNCTION_MUSCLE_FORCE);
    hw_sec_def g = biart(0.05, -0.04, 3.0e4);
    hw_sec_state ss;
    hw_sec_state_init(&ss);
    hw_junction_in in;
    set_in(&in, 0.0, 0.4, 0.0, 500.0);
    hw_junction_engage_sec(&j, &g, &ss, &in, 0.0);
    for (int i = 0; i < 10; i++) {
        set_in(&in, 0.02 * i, 0.4 - 0.03 * i, 0.0, 500.0 + 200.0 * i);
        hw_junction_out f, b;
        hw_junction_solve(&j, &g, &ss, &in, &f);
        hw_junction_from_achilles(&j, &g, &ss, &in, f.F_achilles, &b);
        assert_true(fabs(b.F_muscle - in.F_muscle) < 1e-8 * in.F_muscle);
        assert_true(fabs(b.x - f.x) < 1e-14 && fabs(b.F_sec - f.F_sec) < 1e-8 * (1 + f.F_sec));
    }
    /* non-finite inputs: recoverable status, zero forces */
    hw_junction_out o;
    set_in(&in, NAN, 0.0, 0.0, 0.0);
    assert_int_equal(hw_junction_solve(&j, &g, &ss, &in, &o), 1);
    assert_true(o.F_achilles == 0.0 && o.x == j.l_achilles);
}

/* Eq. 2.4 and the documented literature scaling: 1.2 GPa·46 mm²/0.2 m = 276 000 N/m at the reference
 * participant (71.3 kg, 1.67 m); CSA ∝ mass, l ∝ height. */
static void test_achilles_stiffness_numbers(void **state)
{
    (void)state;
    assert_true(fabs(hw_achilles_stiffness(1.2e9, 46e-6, 0.2) - 276000.0) < 1e-6);
    double k, l;
    hw_achilles_scaled(71.3, 1.67, &k, &l);
    assert_true(fabs(k - 276000.0) < 1e-6 && fabs(l - 0.2) < 1e-15);
    hw_achilles_scaled(2 * 71.3, 1.67, &k, &l);
    assert_true(fabs(k - 552000.0) < 1e-6);
    hw_achilles_scaled(71.3, 2 * 1.67, &k, &l);
    assert_true(fabs(k - 138000.0) < 1e-6 && fabs(l - 0.4) < 1e-15);
    assert_true(hw_achilles_stiffness(1e9, 1e-5, 0.0) == 0.0); /* guarded division */
}

/* ---- ligament and soft limits ------------------------------------------------------------------- */

static void test_ligament_and_soft_limits(void **state)
{
    (void)state;
    hw_spring_def lig;
    memset(&lig, 0, sizeof lig);
    lig.kind = HW_SPRING_LIGAMENT;
    lig.bound = -10.0 * HW_DEG;
    lig.side = -1;
    lig.k = 50.0;
    hw_spring_out o;
    /* hip extended 10° beyond the engagement angle → flexing torque 50·(10°) N·m; rate irrelevant */
    hw_spring_eval(&lig, -20.0 * HW_DEG, -3.0, &o);
    assert_true(fabs(o.tau - 50.0 * 10.0 * HW_DEG) < 1e-12);
    hw_spring_eval(&lig, -20.0 * HW_DEG, 3.0, &o);
    assert_true(fabs(o.tau - 50.0 * 10.0 * HW_DEG) < 1e-12);
    hw_spring_eval(&lig, -5.0 * HW_DEG, 0.0, &o);
    assert_true(o.tau == 0.0 && o.delta == 0.0);

    /* GH2010 limits: bounds from φ12 ∈ [70°, 130°], φ23 < 175°, φ34 < 230° */
    hw_spring_def lim[4];
    assert_int_equal(hw_spring_gh2010_limits(lim, 3, 2, 1, "_l"), 4);
    assert_true(fabs(lim[0].bound - (90.0 - 70.0) * HW_DEG) < 1e-15 && lim[0].side == 1);
    assert_true(fabs(lim[1].bound - (90.0 - 130.0) * HW_DEG) < 1e-15 && lim[1].side == -1);
    assert_true(fabs(lim[2].bound - (180.0 - 175.0) * HW_DEG) < 1e-15 && lim[2].side == -1);
    assert_true(fabs(lim[3].bound - (180.0 - 230.0) * HW_DEG) < 1e-15 && lim[3].side == -1);
    assert_string_equal(lim[2].name, "knee_limit_l");
    const double kdeg = 0.3; /* N·m/deg */
    /* ankle 5° beyond the dorsiflexion limit, at rest: −1.5 N·m (plantarflexing) */
    hw_spring_eval(&lim[0], 25.0 * HW_DEG, 0.0, &o);
    assert_true(fabs(o.tau + kdeg * 5.0) < 1e-12);
    /* compressing at 1°/s doubles it; relaxing at 0.5°/s halves it; relaxing faster than 1°/s: 0 */
    hw_spring_eval(&lim[0], 25.0 * HW_DEG, 1.0 * HW_DEG, &o);
    assert_true(fabs(o.tau + 2.0 * kdeg * 5.0) < 1e-12);
    hw_spring_eval(&lim[0], 25.0 * HW_DEG, -0.5 * HW_DEG, &o);
    assert_true(fabs(o.tau + 0.5 * kdeg * 5.0) < 1e-12);
    hw_spring_eval(&lim[0], 25.0 * HW_DEG, -2.0 * HW_DEG, &o);
    assert_true(o.tau == 0.0);
    /* knee at 3° flexion (2° into hyperextension): +0.6 N·m (flexing); hip at −55°: +1.5 N·m */
    hw_spring_eval(&lim[2], 3.0 * HW_DEG, 0.0, &o);
    assert_true(fabs(o.tau - kdeg * 2.0) < 1e-12);
    hw_spring_eval(&lim[3], -55.0 * HW_DEG, 0.0, &o);
    assert_true(fabs(o.tau - kdeg * 5.0) < 1e-12);
    /* ankle plantarflexed to −45°: +1.5 N·m (dorsiflexing); inside the range: 0 */
    hw_spring_eval(&lim[1], -45.0 * HW_DEG, 0.0, &o);
    assert_true(fabs(o.tau - kdeg * 5.0) < 1e-12);
    hw_spring_eval(&lim[1], 0.0, -100.0, &o);
    assert_true(o.tau == 0.0);
    assert_int_equal(hw_spring_eval(&lim[1], INFINITY, 0.0, &o), 1);
}

/* ---- on the skeleton --------------------------------------------------------------------------- */

static hw_skeleton skel;

static int load_skel(void **state)
{
    (void)state;
    return hwt_load_skeleton7(&skel);
}

/* sec.h and muscle.h describe the same physical element in two conventions: signed arms R_j on
 * clinical angles (τ conjugate to θ, hw_*_add_torques multiplies by joint_sign) against the MTU
 * geometry (φ frames, ∂l/∂q, τ_q = −F ∂l/∂q).  They must agree: for every GH2010 muscle, an SEC
 * with R_j = ∂l/∂θ_clin,j pulling with the same force F gives the same generalised forces Q as
 * hw_geom_add_torques (consistent torque arm), and a plantar flexor has R_ankle > 0 as the header
 * says.  The same for the junction's AP branch with r_a = SOL's ∂l/∂θ_ankle.  Exact but for
 * rounding: F = k·(λ − (λ − s0)) loses about log10(λ/s0) ≈ 2 of 16 digits; tolerance 1e-9 relative
 * (a wrong sign or a missing joint_sign factor is off by 200 %). */
static void test_conventions_agree_with_muscle_h(void **state)
{
    (void)state;
    char err[512] = "";
    hw_doc *doc = hw_doc_load("data/models/gh2010_muscles.yaml", err, sizeof err);
    if (!doc)
        fail_msg("%s", err);
    static hw_muscle_set ms;
    int st = hw_muscles_from_doc(&ms, doc, &skel, err, sizeof err);
    hw_doc_destroy(&doc);
    if (st)
        fail_msg("%s", err);
    assert_int_equal(ms.n, 14);
    const double F = 1000.0, s0 = 1e-3; /* N, m: k = F/s0 */
    double q[HW_MAX_Q];
    memcpy(q, skel.q0, sizeof(double) * (size_t)skel.nq);
    q[5] += 0.1; /* a posture where no angle is at a reference value */
    int plantar = 0;
    for (int i = 0; i < ms.n; i++) {
        hw_mtu_geom g = ms.m[i].g;
        g.torque_arm = HW_TORQUE_CONSISTENT;
        hw_geom_finalize(&g);
        double dl_dq[HW_MTU_MAX_JOINTS], Qm[HW_MAX_Q] = {0}, Qs[HW_MAX_Q] = {0};
        hw_geom_length(&g, q, NULL, dl_dq);
        hw_geom_add_torques(&g, q, F, Qm);
        hw_sec_def d = {.nj = g.nj, .k = F / s0, .junction = -1};
        for (int j = 0; j < g.nj; j++) {
            d.body[j] = g.j[j].q - 2;
            d.R[j] = dl_dq[j] * skel.body[d.body[j]].joint_sign; /* ∂l/∂θ_clin */
        }
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_angles(&d, &skel, q, NULL, th, NULL);
        hw_sec_state ss;
        hw_sec_state_init(&ss);
        ss.engaged = 1;
        ss.lambda0 = hw_sec_lambda(&d, th) - s0;
        hw_sec_out so;
        assert_int_equal(hw_sec_eval(&d, &ss, th, NULL, &so), 0);
        assert_true(fabs(so.F - F) < 1e-9 * F);
        hw_sec_add_torques(&d, &skel, &so, Qs);
        for (int c = 0; c < skel.nq; c++)
            if (fabs(Qs[c] - Qm[c]) > 1e-9 * (1.0 + fabs(Qm[c])))
                fail_msg("%s: Q[%d] SEC %g vs MTU %g", ms.m[i].name, c, Qs[c], Qm[c]);
        if (strncmp(ms.m[i].name, "SOL", 3) != 0)
            continue;
        /* a plantar flexor: dorsiflexion stretches it, R_ankle > 0 (header note) */
        assert_true(d.R[0] > 0);
        plantar++;
        hw_junction_def jd = {.ankle_body = d.body[0], .r_ankle = d.R[0], .k_achilles = 3e5,
                              .l_achilles = 0.2, .muscle_kind = HW_JUNCTION_MUSCLE_FORCE,
                              .muscle = i, .sec = -1};
        hw_junction_in in = {.F_muscle = F};
        hw_junction_angles(&jd, NULL, &skel, q, &in);
        hw_junction_out jo;
        assert_int_equal(hw_junction_solve(&jd, NULL, NULL, &in, &jo), 0);
        double Qj[HW_MAX_Q] = {0};
        hw_junction_add_torques(&jd, NULL, &skel, &jo, Qj);
        for (int c = 0; c < skel.nq; c++)
            assert_true(fabs(Qj[c] - Qm[c]) <= 1e-9 * (1.0 + fabs(Qm[c])));
    }
    assert_int_equal(plantar, 2);
}

/* Energy of the GH2010 limit springs (pure-spring part) of one leg and of a CE-mode junction with an
 * engaged gastrocnemius SEC, at generalised coordinates q (skeleton7: knee joint_sign −1). */
typedef struct q_springs {
    hw_spring_def lim[4];
    hw_junction_def j;
    hw_sec_def g;
    hw_sec_state gs;
    double l_ce;
} q_springs;

static double q_springs_energy(const q_springs *c, const double *q, double *Q)
{
    double E = 0.0;
    for (int i = 0; i < 4; i++) {
        const hw_body_def *b = &skel.body[c->lim[i].body];
        hw_spring_out so;
        assert_int_equal(hw_spring_eval(&c->lim[i], b->joint_sign * q[c->lim[i].body + 2] +
                                                        b->joint_offset, 0.0, &so), 0);
        E += so.energy;
        if (Q)
            hw_spring_add_torque(&c->lim[i], &skel, so.tau, Q);
    }
    hw_junction_in in = {.l_ce = c->l_ce};
    hw_junction_angles(&c->j, &c->g, &skel, q, &in);
    hw_junction_out jo;
    assert_int_equal(hw_junction_solve(&c->j, &c->g, &c->gs, &in, &jo), 0);
    if (Q)
        hw_junction_add_torques(&c->j, &c->g, &skel, &jo, Q);
    return E + jo.energy;
}

/* The *_add_torques helpers turn clinical-angle torques into generalised forces: Q = −∂E/∂q on the
 * skeleton's own coordinates (central differences, h = 1e-6 rad: truncation ~h²·E''' ≪ 1e-6 of the
 * force; tolerance 1e-5 relative + 1e-6 N·m).  Every spring is loaded at the posture; the knee's
 * joint_sign is −1, so a missing or doubled sign conversion fails.  (Before this test, dropping
 * joint_sign in hw_spring_add_torque passed every suite.) */
static void test_add_torques_are_minus_dE_dq(void **state)
{
    (void)state;
    int ankle = -1, knee = -1, hip = -1;
    for (int b = 1; b < skel.nb; b++) {
        if (strcmp(skel.body[b].joint_name, "ankle_l") == 0) ankle = b;
        if (strcmp(skel.body[b].joint_name, "knee_l") == 0) knee = b;
        if (strcmp(skel.body[b].joint_name, "hip_l") == 0) hip = b;
    }
    assert_true(ankle > 0 && knee > 0 && hip > 0);
    assert_true(skel.body[knee].joint_sign == -1.0);
    static q_springs c;
    memset(&c, 0, sizeof c);
    hw_spring_gh2010_limits(c.lim, ankle, knee, hip, "_l");
    for (int i = 0; i < 4; i++)
        c.lim[i].v_relax = 0.0; /* pure springs: conservative */
    c.j = junction(HW_JUNCTION_MUSCLE_CE);
    c.j.ankle_body = ankle;
    c.g = biart(0.05, -0.04, 3.0e4);
    c.g.body[0] = ankle;
    c.g.body[1] = knee;
    c.g.junction = 0;
    c.l_ce = 0.045;
    double q[HW_MAX_Q];
    memcpy(q, skel.q0, sizeof(double) * (size_t)skel.nq);
    hw_sec_state_init(&c.gs);
    hw_junction_in in = {.l_ce = c.l_ce};
    hw_junction_angles(&c.j, &c.g, &skel, q, &in);
    hw_junction_engage_sec(&c.j, &c.g, &c.gs, &in, 0.0);
    /* move into the ankle dorsiflexion limit (> 20°), knee hyperextension (< 5°) and hip
       hyperextension (< −50°); the moves also stretch the engaged SEC and the AP branch */
    q[ankle + 2] = 25.0 * HW_DEG;
    q[knee + 2] = 2.0 * HW_DEG;   /* clinical flexion −2° */
    q[hip + 2] = -55.0 * HW_DEG;
    double Q[HW_MAX_Q] = {0};
    q_springs_energy(&c, q, Q);
    int loaded = 0;
    for (int b = 1; b < skel.nb; b++) {
        int k = b + 2;
        double qp[HW_MAX_Q], qm[HW_MAX_Q], h = 1e-6;
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[k] += h;
        qm[k] -= h;
        double dE = (q_springs_energy(&c, qp, NULL) - q_springs_energy(&c, qm, NULL)) / (2 * h);
        if (fabs(Q[k] + dE) > 1e-5 * fabs(dE) + 1e-6)
            fail_msg("coordinate %d (%s): Q %g, -dE/dq %g", k, skel.body[b].joint_name, Q[k], -dE);
        loaded += fabs(Q[k]) > 1.0;
    }
    assert_int_equal(loaded, 3); /* ankle, knee and hip all carry a load */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sec_mono_sign_and_magnitude),
        cmocka_unit_test(test_sec_engage_rules),
        cmocka_unit_test(test_sec_biarticular_torques_and_power),
        cmocka_unit_test(test_sec_cycle_returns_stored_work),
        cmocka_unit_test(test_sec_biarticular_cycle),
        cmocka_unit_test(test_junction_force_balance),
        cmocka_unit_test(test_junction_virtual_work),
        cmocka_unit_test(test_junction_continuity_sweeps),
        cmocka_unit_test(test_junction_engage_release_continuity),
        cmocka_unit_test(test_junction_clamped_inverse_round_trip),
        cmocka_unit_test(test_achilles_stiffness_numbers),
        cmocka_unit_test(test_ligament_and_soft_limits),
        cmocka_unit_test(test_conventions_agree_with_muscle_h),
        cmocka_unit_test(test_add_torques_are_minus_dE_dq),
    };
    return cmocka_run_group_tests_name("sec", tests, load_skel, NULL);
}
