/* The clamped Chapter-2 model (study/clamped.c, clamped_fit.c) and `hillwalk fit`:
 * SEC law against a closed form, energy bookkeeping of every unit, SEA motor work closed form,
 * fit-back of a synthetic reference generated from known SEC parameters, optimality of steps 4/5,
 * determinism, measures (R², %REC, COM reconstruction), model-file and CLI error paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gait/refdata.h"
#include "model/anthro.h"
#include "muscle/sec.h"
#include "report/report.h"
#include "study/clamped.h"
#include "study/clamped_internal.h"
#include "test/util.h"

static hw_refdata REF;
static hw_clamped_model MODEL;
static hw_participant P1;
static hw_clamped_input IN;
static hw_clamped_result RES, RES2;

static int setup(void **state)
{
    (void)state;
    char err[512];
    hw_participant p[HW_MAX_PARTICIPANTS];
    int n = 0;
    if (hw_refdata_load(&REF, "data/reference/winter1991_normal.csv", err, sizeof err) ||
        hw_clamped_load(&MODEL, "data/models/endo2012_clamped.yaml", err, sizeof err) ||
        hw_refdata_participants_load("data/participants.csv", p, HW_MAX_PARTICIPANTS, &n, err, sizeof err)) {
        print_error("%s\n", err);
        return -1;
    }
    P1 = p[0];
    return hw_clamped_input_from_ref(&IN, &REF, &P1, err, sizeof err);
}

/* Small budgets for tests: the GA finds the region, the local search refines. */
static hw_clamped_model small_budget(void)
{
    hw_clamped_model m = MODEL;
    m.fit.ga_pop = 40;
    m.fit.ga_gens = 40;
    m.fit.local_starts = 2;
    m.fit.local_evals = 3000;
    return m;
}

static void test_model_file_has_19_parameters(void **state)
{
    (void)state;
    assert_int_equal(MODEL.nu, 10);
    int np = 2; /* Achilles k and rest length (Eq. 2.4, literature) */
    int nsec = 0, nsea = 0, nlig = 0;
    for (int u = 0; u < MODEL.nu; u++) {
        np += MODEL.u[u].kind == HW_CLAMPED_SEA ? 1 : 2;
        nsec += MODEL.u[u].kind == HW_CLAMPED_SEC;
        nsea += MODEL.u[u].kind == HW_CLAMPED_SEA;
        nlig += MODEL.u[u].kind == HW_CLAMPED_LIGAMENT;
    }
    /* thesis §2.1.3: six SECs, three SEAs, one ligament, the Achilles: 19 parameters */
    assert_int_equal(nsec, 6);
    assert_int_equal(nsea, 3);
    assert_int_equal(nlig, 1);
    assert_int_equal(np, 19);
    /* Achilles (Eq. 2.4) for participant 1: Y·CSA/l = 1.2e9 · 46e-6·81.9/71.3 / (0.20·H/1.67) */
    hw_clamped_params p;
    hw_clamped_params_default(&MODEL, &IN, &p);
    double H = 0.99 / 0.53;
    double k = 1.2e9 * 46e-6 * 81.9 / 71.3 / (0.20 * H / 1.67);
    assert_true(fabs(p.k_achilles - k) < 1e-6 * k);
}

static void test_remove_and_model_errors(void **state)
{
    (void)state;
    hw_clamped_model m = MODEL;
    char err[512];
    assert_int_equal(hw_clamped_remove(&m, "knee_extensor", err, sizeof err), 0);
    assert_false(m.u[hw_clamped_unit_index(&m, "knee_extensor")].enabled);
    assert_int_equal(hw_clamped_remove(&m, "vastus", err, sizeof err), HW_ERR_NOTFOUND);
    assert_non_null(strstr(err, "unknown unit 'vastus'"));
    assert_non_null(strstr(err, "knee_hip_posterior"));
    /* model-file errors carry file:line */
    char dir[64], path[128];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "clamped"), 0);
    snprintf(path, sizeof path, "%s/bad_clamped.yaml", dir);
    assert_int_equal(hwt_write_file(path, "model: x\nunits:\n  - name: a\n    kind: sec\n"
                                          "    arms: {knee: 2}\n    rotary: true\n"
                                          "    stiffness: [0, 1]\n    engage: [0, 10]\n"), 0);
    assert_int_not_equal(hw_clamped_load(&m, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "bad_clamped.yaml:5"));
    assert_non_null(strstr(err, "rotary arm"));
    assert_int_equal(hwt_write_file(path, "model: x\nunits:\n  - name: a\n    kind: spring\n"), 0);
    assert_int_not_equal(hw_clamped_load(&m, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "bad_clamped.yaml:4"));
    assert_non_null(strstr(err, "unknown unit kind"));
    /* an SEA's series spring must be stiff (k > 0): k = 0 divided by zero (s = F/k, E = F²/2k), and
       `hillwalk fit` wrote inf/nan into summary.json (invalid JSON) with exit status 0 */
    assert_int_equal(hwt_write_file(path, "model: x\nunits:\n  - name: a\n    kind: sea\n"
                                          "    rotary: true\n    arms: {hip: 1}\n"
                                          "    stiffness: [0, 60]\n"), 0);
    assert_int_not_equal(hw_clamped_load(&m, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "bad_clamped.yaml:7"));
    assert_non_null(strstr(err, "> 0"));
    /* linear arms are lengths: a plausible moment arm, not 1e300 m (which overflowed to inf) */
    assert_int_equal(hwt_write_file(path, "model: x\nunits:\n  - name: a\n    kind: sec\n"
                                          "    arms: {knee: 1e300}\n    stiffness: [0, 1]\n"
                                          "    engage: [0, 10]\n"), 0);
    assert_int_not_equal(hw_clamped_load(&m, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "bad_clamped.yaml:5"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* Speed and stride time decide D = speed·stride time (Eq. 2.8) and the COM kinetic energy; an
 * implausible value (the participant's speed is used when the data file has none) must be an error,
 * not a run whose cmt is 0 and whose energies overflow (speed 1e300 was accepted before). */
static void test_input_speed_checked(void **state)
{
    (void)state;
    static hw_refdata ref;
    static hw_clamped_input in;
    char err[512];
    ref = REF;
    ref.speed = 0; /* no speed in the file: the participant's is used */
    hw_participant p = P1;
    assert_int_equal(hw_clamped_input_from_ref(&in, &ref, &p, err, sizeof err), 0);
    assert_true(in.speed == P1.speed);
    p.speed = 1e300;
    assert_int_equal(hw_clamped_input_from_ref(&in, &ref, &p, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "speed"));
    ref = REF;
    ref.stride_time = 1e-3;
    assert_int_equal(hw_clamped_input_from_ref(&in, &ref, &P1, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "stride time"));
}

/* Input with a sinusoidal knee angle θ = A sin(2π t/100) and everything else zero. */
static void sine_input(hw_clamped_input *in, double A)
{
    memset(in, 0, sizeof *in);
    in->mass = 70;
    in->leg_length = 0.9;
    in->cm_height = 1.0;
    in->speed = 1.3;
    in->stride_time = 1.0;
    for (int i = 0; i < HW_REF_N; i++)
        in->theta[HW_CLAMPED_KNEE][i] = A * sin(2 * HW_PI * i / 100.0);
    hw_anthro_leg_scaled(70, 0.9, &in->anthro);
}

static void test_sec_law_closed_form(void **state)
{
    (void)state;
    static hw_clamped_input in;
    sine_input(&in, 0.5);
    hw_clamped_unit u = {.kind = HW_CLAMPED_SEC, .rotary = 1, .enabled = 1};
    double arm[3] = {0, 1, 0}; /* knee extensor: stretched by flexion */
    hw_clamped_geom g;
    hw_clamped_geom_build(&u, arm, &in, in.theta[0], &g); /* x_ach unused: no junction */
    static hw_clamped_unit_out o;
    const double k = 300.0, t0 = 10.0, dt = in.stride_time / 100;
    hw_clamped_sec_eval(&g, k, t0, dt, arm, 0, &o);
    /* engaged at 10 % with θ0 = A sin(0.2π): stretch A(sin(2πt/100) − sin(0.2π)) while positive,
       i.e. until t = 40 % by symmetry of the sine about 25 %.  Samples are exact; the release is
       located by linear interpolation between samples 39 and 40 -> at most the curvature error of
       one 1 % interval (~0.1 % of the cycle, the sine's slope there is not small); tolerance 0.05. */
    for (int i = 11; i < 40; i++) {
        double s = 0.5 * (sin(2 * HW_PI * i / 100.0) - sin(0.2 * HW_PI));
        assert_true(fabs(o.F[i] - k * s) < 1e-9);
        assert_true(fabs(o.M[HW_CLAMPED_KNEE][i] - k * s) < 1e-9);
        assert_int_equal(o.on[i], 1);
    }
    for (int i = 41; i < 100; i++)
        assert_true(o.F[i] == 0.0 && !o.on[i]);
    assert_true(fabs(o.t_release - 40.0) < 0.05);
    /* all stored energy is returned: net work at the knee is zero; released = peak energy
       ½ k A²(1 − sin 0.2π)² at the peak of the sine (25 %, a sample) */
    assert_true(fabs(o.W[HW_CLAMPED_KNEE]) < 1e-9);
    double smax = 0.5 * (1 - sin(0.2 * HW_PI));
    assert_true(fabs(o.E[25] - 0.5 * k * smax * smax) < 1e-9);
    /* one storing and one releasing phase: the energy given back is the peak energy */
    assert_true(fabs(o.E_release - 0.5 * k * smax * smax) < 1e-9);
    /* a unit engaged while the joint moves the shortening way never pulls */
    hw_clamped_sec_eval(&g, k, 30.0, dt, arm, 0, &o);
    double fsum = 0;
    for (int i = 0; i < 100; i++)
        fsum += o.F[i];
    assert_true(fsum == 0.0);
    assert_true(fabs(o.t_release - 30.0) < 1e-9);
}

/* The clamped model and muscle/sec.h must agree on signs: for every non-junction SEC and the ligament
 * of the shipped model, on the Winter cycle, the clamped unit's Winter moment at each joint is −τ_j of
 * hw_sec_eval / hw_spring_eval (clinical-angle torques) evaluated independently at the same angles
 * with the same equilibrium, and the unit is engaged exactly where sec.h says it pulls.  Engagement
 * at a sample (integer %) so that both equilibria are the same number; tolerance 1e-12 relative: the
 * two sums Σ R_j θ_j may round differently (zero arms are skipped by sec.h). */
static void test_signs_agree_with_sec_h(void **state)
{
    (void)state;
    hw_clamped_params p;
    hw_clamped_params_default(&MODEL, &IN, &p);
    const double dt = IN.stride_time / 100;
    int checked = 0, pulling = 0;
    for (int u = 0; u < MODEL.nu; u++) {
        const hw_clamped_unit *un = &MODEL.u[u];
        if (un->junction || un->kind == HW_CLAMPED_SEA)
            continue;
        hw_sec_def d = {.nj = 0, .k = p.k[u] > 0 ? p.k[u] : 1.0, .junction = -1};
        int jj[HW_CLAMPED_NJ];
        for (int j = 0; j < HW_CLAMPED_NJ; j++)
            if (p.arm[u][j] != 0.0) {
                jj[d.nj] = j;
                d.R[d.nj++] = p.arm[u][j];
            }
        hw_clamped_geom g;
        hw_clamped_geom_build(un, p.arm[u], &IN, RES.x_ach, &g);
        static hw_clamped_unit_out o;
        const int t0 = 20 + 7 * u % 60;
        hw_sec_state st;
        hw_sec_state_init(&st);
        if (un->kind == HW_CLAMPED_SEC) {
            hw_clamped_sec_eval(&g, d.k, t0, dt, p.arm[u], 0, &o);
            double th0[HW_SEC_MAX_JOINTS];
            for (int q = 0; q < d.nj; q++)
                th0[q] = IN.theta[jj[q]][t0];
            hw_sec_engage(&d, &st, th0, 0.0);
        } else {
            hw_clamped_ligament_eval(&g, d.k, p.angle[u], dt, p.arm[u], &o);
        }
        hw_spring_def lig = {.kind = HW_SPRING_LIGAMENT, .bound = p.angle[u],
                             .side = p.arm[u][HW_CLAMPED_HIP] > 0 ? 1 : -1, .k = d.k};
        /* the SEC is engaged from t0 until its release; compare on the samples after t0 up to the
           release (periodic), the ligament on all samples */
        for (int step = 1; step < 100; step++) {
            int i = un->kind == HW_CLAMPED_SEC ? (t0 + step) % 100 : step;
            if (un->kind == HW_CLAMPED_SEC && t0 + step >= o.t_release)
                break;
            double tau[HW_CLAMPED_NJ] = {0, 0, 0}, F;
            if (un->kind == HW_CLAMPED_SEC) {
                double th[HW_SEC_MAX_JOINTS];
                for (int q = 0; q < d.nj; q++)
                    th[q] = IN.theta[jj[q]][i];
                hw_sec_out so;
                assert_int_equal(hw_sec_eval(&d, &st, th, NULL, &so), 0);
                for (int q = 0; q < d.nj; q++)
                    tau[jj[q]] = so.tau[q];
                F = so.F;
            } else {
                hw_spring_out so;
                assert_int_equal(hw_spring_eval(&lig, IN.theta[HW_CLAMPED_HIP][i], 0.0, &so), 0);
                tau[HW_CLAMPED_HIP] = so.tau;
                F = so.tau != 0.0 ? fabs(so.tau) : 0.0;
            }
            assert_int_equal(o.on[i], F > 0.0);
            pulling += F > 0.0;
            for (int j = 0; j < HW_CLAMPED_NJ; j++) {
                double tol = 1e-12 * (1.0 + fabs(tau[j]));
                if (fabs(o.M[j][i] + tau[j]) > tol)
                    fail_msg("unit %s sample %d joint %d: clamped M %g, sec.h -tau %g", un->name, i,
                             j, o.M[j][i], -tau[j]);
            }
            checked++;
        }
    }
    assert_true(checked > 100 && pulling > 50); /* the comparison really covered pulling springs */
}

static void test_sea_motor_work_closed_form(void **state)
{
    (void)state;
    /* isometric joint (θ = 0): the motor only stretches the series spring, so its positive work is
       the peak spring energy F_max²/(2k) and its net work over the cycle is zero */
    static hw_clamped_input in;
    sine_input(&in, 0.0);
    hw_clamped_unit u = {.kind = HW_CLAMPED_SEA, .rotary = 1, .enabled = 1};
    double arm[3] = {1, 0, 0}, F[HW_REF_N];
    for (int i = 0; i < HW_REF_N; i++)
        F[i] = 50.0 * pow(sin(HW_PI * i / 100.0), 2);
    hw_clamped_geom g;
    hw_clamped_geom_build(&u, arm, &in, in.theta[0], &g);
    static hw_clamped_unit_out o;
    const double k = 400.0;
    hw_clamped_sea_eval(&g, F, k, 0.01, arm, 0, &o);
    assert_true(fabs(o.Wm_pos - 50.0 * 50.0 / (2 * k)) < 1e-9);
    assert_true(fabs(o.Wm_pos + o.Wm_neg) < 1e-9);
    assert_true(fabs(o.E_release - 50.0 * 50.0 / (2 * k)) < 1e-9);
}

/* Energy bookkeeping of every unit closes over the cycle (SECs and the ligament return what they
 * store; an SEA's motor work = work delivered to its joints, its spring's energy change summing to
 * zero), to rounding, at arbitrary parameters. */
static void test_energy_bookkeeping_closes(void **state)
{
    (void)state;
    hw_clamped_params p;
    hw_clamped_params_default(&MODEL, &IN, &p);
    /* non-trivial engagement times inside sampling intervals */
    const double t[6] = {97.3, 3.7, 88.2, 11.4, 52.9, 86.6};
    int s = 0;
    for (int u = 0; u < MODEL.nu; u++)
        if (MODEL.u[u].kind == HW_CLAMPED_SEC)
            p.t0[u] = t[s++];
    p.angle[hw_clamped_unit_index(&MODEL, "hip_ligament")] = -5 * HW_DEG;
    hw_clamped_evaluate(&MODEL, &IN, &p, &RES);
    int engaged = 0;
    for (int u = 0; u < MODEL.nu; u++) {
        const hw_clamped_unit_out *o = &RES.u[u];
        double sum = o->W[0] + o->W[1] + o->W[2] + o->W[3];
        double scale = 1.0 + o->E_release; /* J */
        if (MODEL.u[u].kind == HW_CLAMPED_SEA)
            assert_true(fabs(o->Wm_pos + o->Wm_neg - sum) < 1e-9 * scale);
        else
            assert_true(fabs(sum) < 1e-9 * scale);
        engaged += o->E_release > 0.1;
    }
    assert_true(engaged >= 6); /* the check is not vacuous: springs did store energy */
    /* leg level: the motors' net work equals the net work of the model's joint moments (the
       trapezoid on the samples differs from the exact interval sums only in the intervals where a
       clutch engages or releases: 2 % of |ActNet|) */
    double wj = RES.W_model[0] + RES.W_model[1] + RES.W_model[2];
    double act = RES.act_pos_J + RES.act_neg_J;
    assert_true(fabs(wj - act) < 0.02 * fabs(act));
    /* the hip moment is supplied exactly by the SEAs */
    assert_true(RES.hip_unmatched < 1e-9);
}

static void test_measures(void **state)
{
    (void)state;
    double a[HW_REF_N], b[HW_REF_N], c[HW_REF_N];
    for (int i = 0; i < HW_REF_N; i++) {
        a[i] = sin(2 * HW_PI * i / 100.0);
        b[i] = 0.0; /* the mean of a */
        c[i] = -a[i];
    }
    assert_true(fabs(hw_clamped_r2(a, a) - 1.0) < 1e-15);
    assert_true(fabs(hw_clamped_r2(a, b)) < 1e-12);
    /* Eq. 2.12: mirror-image energy curves recover 100 %; no elastic energy recovers 0 % */
    double wpk, wel, wtot;
    assert_true(fabs(hw_clamped_rec_pct(a, c, &wpk, &wel, &wtot) - 100.0) < 1e-9);
    assert_true(fabs(wpk - 2.0) < 1e-3); /* a sine of unit amplitude rises by 2 per cycle */
    assert_true(fabs(hw_clamped_rec_pct(a, b, NULL, NULL, NULL)) < 1e-12);
}

static void test_com_from_grf_closed_form(void **state)
{
    (void)state;
    /* vertical GRF per leg (M g/2)(1 + a cos(4π t/T)): both legs give M g (1 + a cos ωt), ω = 4π/T,
       so the COM height is h̄ − (g a/ω²) cos ωt.  Double trapezoid integration at 100 samples per
       cycle (25 per period of ω): relative error ~(ωΔt)²/12 = 0.5 % -> tolerance 2 %. */
    static hw_clamped_input in;
    sine_input(&in, 0.0);
    in.has_grf = 1;
    const double a = 0.2, T = in.stride_time, w = 4 * HW_PI / T, g = 9.81;
    for (int i = 0; i < HW_REF_N; i++)
        in.grf[1][i] = 0.5 * in.mass * g * (1 + a * cos(w * T * i / 100.0));
    hw_clamped_params p;
    hw_clamped_params_default(&MODEL, &in, &p);
    hw_clamped_evaluate(&MODEL, &in, &p, &RES2);
    double amp = g * a / (w * w);
    for (int i = 0; i < 100; i++) {
        double h = in.cm_height - amp * cos(w * T * i / 100.0);
        assert_true(fabs(RES2.com_h[i] - h) < 0.02 * amp);
    }
    /* Winter's GRF: peak-to-peak vertical COM excursion of walking is 3–6 cm */
    hw_clamped_evaluate(&MODEL, &IN, &p, &RES2);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 100; i++) {
        lo = RES2.com_h[i] < lo ? RES2.com_h[i] : lo;
        hi = RES2.com_h[i] > hi ? RES2.com_h[i] : hi;
    }
    assert_true(hi - lo > 0.03 && hi - lo < 0.06);
}

/* A synthetic reference generated from known SEC parameters is fitted back to them (steps 2–3). */
static void test_fit_back_synthetic(void **state)
{
    (void)state;
    hw_clamped_model m = small_budget();
    char err[512];
    /* three knee units with distinct roles (a unique solution), plus the dorsiflexor */
    assert_int_equal(hw_clamped_remove(&m, "knee_flexor", err, sizeof err), 0);
    assert_int_equal(hw_clamped_remove(&m, "knee_hip_anterior", err, sizeof err), 0);
    hw_clamped_params truth;
    hw_clamped_params_default(&m, &IN, &truth);
    int ta = hw_clamped_unit_index(&m, "ankle_dorsiflexor"),
        ke = hw_clamped_unit_index(&m, "knee_extensor"),
        gas = hw_clamped_unit_index(&m, "ankle_knee_posterior"),
        ham = hw_clamped_unit_index(&m, "knee_hip_posterior");
    truth.k[ta] = 1.0 * IN.mass;
    truth.t0[ta] = 1.5;
    truth.k[ke] = 3.0 * IN.mass;
    truth.t0[ke] = 3.2;
    truth.k[gas] = 300.0 * IN.mass;
    truth.t0[gas] = 12.5;
    truth.k[ham] = 250.0 * IN.mass;
    truth.t0[ham] = 87.0;
    hw_clamped_evaluate(&m, &IN, &truth, &RES);
    static hw_clamped_input syn;
    syn = IN;
    for (int i = 0; i < HW_REF_N; i++) {
        syn.moment[HW_CLAMPED_KNEE][i] = RES.M_model[HW_CLAMPED_KNEE][i];
        /* ankle: the dorsiflexor alone where it pulls, Winter's plantarflexor part elsewhere */
        double ta_m = RES.u[ta].M[HW_CLAMPED_ANKLE][i], pf = IN.moment[HW_CLAMPED_ANKLE][i];
        syn.moment[HW_CLAMPED_ANKLE][i] = ta_m < 0 ? ta_m : (pf > 0 ? pf : 0.0);
    }
    hw_clamped_fit_info info;
    assert_int_equal(hw_clamped_fit(&m, &syn, 7, &RES2, &info, err, sizeof err), 0);
    /* exact data: the fit must reproduce them (R² > 0.999) and find the generating parameters:
       stiffness within 2 %, engagement within 0.3 % of the cycle (the objective is flat along
       neither: each unit carries a distinct part of the moment) */
    assert_true(RES2.r2_knee > 0.999);
    const int idx[4] = {ta, ke, gas, ham};
    for (int a = 0; a < 4; a++) {
        int u = idx[a];
        if (fabs(RES2.par.k[u] - truth.k[u]) > 0.02 * truth.k[u] ||
            fabs(RES2.par.t0[u] - truth.t0[u]) > 0.3)
            print_error("%s: k %g (true %g), t0 %g (true %g)\n", m.u[u].name, RES2.par.k[u],
                        truth.k[u], RES2.par.t0[u], truth.t0[u]);
        assert_true(fabs(RES2.par.k[u] - truth.k[u]) < 0.02 * truth.k[u]);
        assert_true(fabs(RES2.par.t0[u] - truth.t0[u]) < 0.3);
    }
}

/* Winter data, participant 1: acceptance numbers with a small budget, optimality of steps 4–5,
 * determinism. */
static void test_fit_winter_participant1(void **state)
{
    (void)state;
    hw_clamped_model m = small_budget();
    char err[512];
    hw_clamped_fit_info info;
    assert_int_equal(hw_clamped_fit(&m, &IN, 1, &RES, &info, err, sizeof err), 0);
    assert_true(RES.r2_knee >= 0.90);                     /* acceptance: R² ≥ 0.90 */
    assert_true(RES.cmt >= 0.02 && RES.cmt <= 0.07);      /* acceptance: cmt in [0.02, 0.07] */
    assert_true(RES.rec_pct > 0 && RES.rec_pct < 100);
    assert_true(RES.sea_push < 1e-6);
    /* steps 4 and 5 minimise the motors' positive work: the fitted spring constants do at least as
       well as either bound */
    int he = hw_clamped_unit_index(&m, "hip_extensor"),
        sol = hw_clamped_unit_index(&m, "ankle_plantar_flexor");
    const int us[2] = {he, sol};
    for (int a = 0; a < 2; a++) {
        int u = us[a];
        double best = RES.u[u].Wm_pos;
        for (int b = 0; b < 2; b++) {
            hw_clamped_params p = RES.par;
            p.k[u] = (b ? m.u[u].k_hi : m.u[u].k_lo) * IN.mass;
            hw_clamped_evaluate(&m, &IN, &p, &RES2);
            assert_true(best <= RES2.u[u].Wm_pos + 1e-9);
        }
    }
    /* same seed, same answer, bit for bit */
    assert_int_equal(hw_clamped_fit(&m, &IN, 1, &RES2, NULL, err, sizeof err), 0);
    assert_memory_equal(&RES.par, &RES2.par, sizeof RES.par);
}

/* ---- CLI ---------------------------------------------------------------------------------------- */

/* Run `hillwalk fit <args> --out <dir>/out`; the output goes to out[n]. */
static int run_fit(const char *dir, const char *args, char *out, size_t n)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "fit %s --out %s/out", args, dir);
    return hwt_run(cmd, out, n);
}

static void test_cli_bad_inputs_exit_2(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], path[128], args[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "fit_bad"), 0);
    const char *hdr = "#! hillwalk-refdata 1\n#! units angle=deg moment=Nm/kg\n";
    char text[2048];
    snprintf(text, sizeof text, "%spercent,hip_angle,knee_angle,ankle_angle,hip_moment,ankle_moment\n"
                                "0,1,2,3,4,5\n", hdr);
    snprintf(path, sizeof path, "%s/ref_missing.csv", dir);
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "--data %s", path);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "ref_missing.csv:3:"));
    assert_non_null(strstr(out, "knee_moment"));
    snprintf(text, sizeof text, "%spercent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,"
                                "ankle_moment\n0,1,2,3,4,5,6\n10,1,2,NaN,4,5,6\n", hdr);
    snprintf(path, sizeof path, "%s/ref_nan.csv", dir);
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "--data %s", path);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "ref_nan.csv:5: column 4 (ankle_angle)"));
    snprintf(text, sizeof text, "%spercent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,"
                                "ankle_moment\n0,1,2,3,4,5,6\n10,1,2,3,4,5,6\n5,1,2,3,4,5,6\n", hdr);
    snprintf(path, sizeof path, "%s/ref_order.csv", dir);
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "--data %s", path);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "ref_order.csv:6: column 1 (percent)"));
    assert_int_equal(run_fit(dir, "--remove no_such_unit", out, sizeof out), 2);
    assert_non_null(strstr(out, "unknown unit 'no_such_unit'"));
    assert_int_equal(run_fit(dir, "--participant 42", out, sizeof out), 2);
    assert_non_null(strstr(out, "--participant '42'"));
    /* a number the option accepts but the participants file does not have (9 rows) */
    assert_int_equal(run_fit(dir, "--participant 10", out, sizeof out), 2);
    assert_non_null(strstr(out, "participant 10 not in"));
    /* missing files: each named in the message, usage status, nothing written */
    snprintf(args, sizeof args, "--data %s/none.csv", dir);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "none.csv: cannot read"));
    snprintf(args, sizeof args, "--participants %s/none.csv", dir);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "none.csv: cannot read participants"));
    snprintf(args, sizeof args, "--model %s/none.yaml", dir);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "none.yaml: cannot read"));
    /* a model file with a unit error: file:line in the message */
    snprintf(path, sizeof path, "%s/bad_model.yaml", dir);
    assert_int_equal(hwt_write_file(path, "model: x\nunits:\n  - name: a\n    kind: sea\n"
                                          "    rotary: true\n    arms: {hip: 1}\n"
                                          "    stiffness: [0, 60]\n"), 0);
    snprintf(args, sizeof args, "--model %s", path);
    assert_int_equal(run_fit(dir, args, out, sizeof out), 2);
    assert_non_null(strstr(out, "bad_model.yaml:7:"));
    /* valid numbers whose fit overflows (Achilles arm 1e-300 m: F_A = M/r_A = inf; Young's modulus
       1e-300 Pa: E = F²/2k = inf) are a runtime failure (1) with a message, never "inf" in
       summary.json (that was exit 0 with invalid JSON) */
    char *model = hwt_read_file("data/models/endo2012_clamped.yaml", NULL);
    assert_non_null(model);
    const char *subs[2][2] = {{"  arm: 0.05\n", "  arm: 1e-300\n"},
                              {"  youngs_modulus: 1.2e9\n", "  youngs_modulus: 1e-300\n"}};
    for (int v = 0; v < 2; v++) {
        char *at = strstr(model, subs[v][0]);
        assert_non_null(at);
        static char text2[16384];
        snprintf(text2, sizeof text2, "%.*s%s%s", (int)(at - model), model, subs[v][1],
                 at + strlen(subs[v][0]));
        snprintf(path, sizeof path, "%s/overflow%d.yaml", dir, v);
        assert_int_equal(hwt_write_file(path, text2), 0);
        snprintf(args, sizeof args, "--model %s --ga-pop 8 --ga-gens 2 --local-evals 50 --out %s/o%d",
                 path, dir, v);
        char cmd[768];
        snprintf(cmd, sizeof cmd, "fit %s", args);
        assert_int_equal(hwt_run(cmd, out, sizeof out), 1);
        assert_non_null(strstr(out, "non-finite"));
        snprintf(path, sizeof path, "%s/o%d/summary.json", dir, v);
        assert_null(hwt_read_file(path, NULL));
    }
    free(model);
    snprintf(path, sizeof path, "%s/out", dir);
    struct stat sb;
    assert_int_not_equal(stat(path, &sb), 0); /* no output folder was made for any of these */
    assert_int_equal(hwt_run("fit", out, sizeof out), 2); /* --out is required */
    assert_int_equal(hwt_run("fit --seed -3 --out x", out, sizeof out), 2);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_cli_writes_outputs(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], path[160];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "fit_ok"), 0);
    int st = run_fit(dir, "--ga-pop 40 --ga-gens 30 --local-evals 2000", out, sizeof out);
    if (st)
        print_error("%s\n", out);
    assert_int_equal(st, 0);
    const char *files[] = {"summary.json", "curves.csv", "units.csv", "fig2_6a_knee_moment.svg",
                           "fig2_7_energies.svg", "fig2_8_sequence.svg", "fig2_9_unit_power.svg",
                           "comparison.md", "comparison.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/out/%s", dir, files[i]);
        char *text = hwt_read_file(path, NULL);
        if (!text)
            print_error("missing %s\n", path);
        assert_non_null(text);
        if (strstr(files[i], ".svg")) /* one complete SVG document, titles escaped by report/plot.h */
            assert_true(strstr(text, "<svg ") && strstr(text, "</svg>") && !strstr(text, "nan"));
        free(text);
    }
    /* figure content: R² in the Fig. 2-6a title, engaged + EMG rows in Fig. 2-9, 9 frames in 2-8 */
    snprintf(path, sizeof path, "%s/out/fig2_6a_knee_moment.svg", dir);
    assert_int_equal(hwt_count_in_file(path, "R\xc2\xb2 = 0.9", NULL), 1);
    snprintf(path, sizeof path, "%s/out/fig2_9_unit_power.svg", dir);
    assert_true(hwt_count_in_file(path, " engaged</text>", NULL) >= 10);
    assert_true(hwt_count_in_file(path, " EMG on</text>", NULL) >= 8);
    snprintf(path, sizeof path, "%s/out/fig2_8_sequence.svg", dir);
    assert_int_equal(hwt_count_in_file(path, "%</text>", NULL), 9);
    /* summary.json passes the strict reader of report/report.c (no nan, balanced, well-formed) */
    char err[512] = "";
    snprintf(path, sizeof path, "%s/out", dir);
    assert_int_equal(hw_report_build(path, NULL, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/out/summary.json", dir);
    char *js = hwt_read_file(path, NULL);
    assert_non_null(js);
    const char *keys[] = {"\"rk\"", "\"cmt\"", "\"et_k_h\"", "\"et_a_k\"", "\"rec_pct\"",
                          "\"act_net\"", "\"act_pos\"", "\"act_neg\"", "\"ela_pos\"",
                          "\"n_parameters\": 19"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        assert_non_null(strstr(js, keys[i]));
    free(js);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_file_has_19_parameters),
        cmocka_unit_test(test_remove_and_model_errors),
        cmocka_unit_test(test_input_speed_checked),
        cmocka_unit_test(test_sec_law_closed_form),
        cmocka_unit_test(test_sea_motor_work_closed_form),
        cmocka_unit_test(test_signs_agree_with_sec_h),
        cmocka_unit_test(test_energy_bookkeeping_closes),
        cmocka_unit_test(test_measures),
        cmocka_unit_test(test_com_from_grf_closed_form),
        cmocka_unit_test(test_fit_back_synthetic),
        cmocka_unit_test(test_fit_winter_participant1),
        cmocka_unit_test(test_cli_bad_inputs_exit_2),
        cmocka_unit_test(test_cli_writes_outputs),
    };
    return cmocka_run_group_tests_name("clamped", tests, setup, NULL);
}
