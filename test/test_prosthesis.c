/* The prosthesis controller (prosthesis/prosthesis.h), open loop: driven at 1 kHz by Winter's (1991)
 * normal-cadence knee and ankle curves, with the foot contact taken from Winter's vertical GRF (on
 * the ground while it exceeds 5 % of body weight) and the toe switch closing at foot flat (the
 * ankle's first plantarflexion minimum, the instant the forefoot lands).  The events it finds are
 * held against the same events located independently on the continuous curves, its command
 * against Winter's ankle moment; its virtual AP
 * against the walker's Hill laws (muscle/hill.c); the command's continuity at the transitions; its
 * independence of how the samples are grouped into calls and of where the 1 kHz grid falls in the
 * cycle; and the parameter checks and the YAML reader's messages. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/doc.h"
#include "gait/refdata.h"
#include "model/prosthesis_load.h"
#include "muscle/muscle.h"
#include "prosthesis/prosthesis.h"

#define DEG (3.14159265358979323846 / 180.0)
#define CYCLES 4
#define MAXS 6000
#define GRF_ON (0.05 * 9.81) /* N/kg: stance while the vertical GRF is above 5 % of body weight */

typedef struct winter {
    hw_refdata R;
    double T;      /* stride time, s */
    double ff_pct; /* foot flat: the ankle's first minimum, % */
} winter;

/* Periodic Catmull–Rom interpolation of a 101-point cycle (point 100 = point 0) at percent x, and its
 * derivative per percent. */
static double cr(const double *v, double x, double *dv)
{
    double u = fmod(x, 100.0);
    if (u < 0)
        u += 100.0;
    int i = (int)floor(u);
    double s = u - i;
    double p0 = v[(i + 99) % 100], p1 = v[i % 100], p2 = v[(i + 1) % 100], p3 = v[(i + 2) % 100];
    double a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3, b = p0 - 2.5 * p1 + 2 * p2 - 0.5 * p3,
           c = -0.5 * p0 + 0.5 * p2, d = p1;
    if (dv)
        *dv = (3 * a * s + 2 * b) * s + c;
    return ((a * s + b) * s + c) * s + d;
}

static void winter_load(winter *W)
{
    char err[512];
    assert_int_equal(hw_refdata_load(&W->R, "data/reference/winter1991_normal.csv", err, sizeof err), 0);
    assert_true(W->R.has & (1u << HW_REF_GRF_Y));
    W->T = W->R.stride_time;
    assert_true(W->T > 1.0 && W->T < 1.3);
    /* foot flat: the first minimum of the ankle angle after heel strike, by a fine scan */
    double best = 1e9;
    for (double x = 0; x < 20; x += 1e-4) {
        double a = cr(W->R.v[HW_REF_ANKLE_ANGLE], x, NULL);
        if (a < best) {
            best = a;
            W->ff_pct = x;
        }
    }
}

static double grf(const winter *W, double pct) { return cr(W->R.v[HW_REF_GRF_Y], pct, NULL); }

/* Measurements at time t (s) from heel strike. */
static hw_pros_in winter_in(const winter *W, double t)
{
    const double pct = fmod(t / W->T, 1.0) * 100.0, rate = 100.0 / W->T;
    hw_pros_in in;
    double dk, da;
    in.knee = cr(W->R.v[HW_REF_KNEE_ANGLE], pct, &dk);
    in.ankle = cr(W->R.v[HW_REF_ANKLE_ANGLE], pct, &da);
    in.knee_vel = dk * rate;
    in.ankle_vel = da * rate;
    const int stance = grf(W, pct) > GRF_ON;
    in.heel = stance && pct < 40.0;
    in.toe = stance && pct >= W->ff_pct;
    return in;
}

/* Bisection for a sign change of f on [a, b] (percent). */
static double crossing(const winter *W, double (*f)(const winter *, double, double), double arg,
                       double a, double b)
{
    double fa = f(W, a, arg);
    assert_true(fa * f(W, b, arg) < 0);
    for (int i = 0; i < 100; i++) {
        double m = 0.5 * (a + b), fm = f(W, m, arg);
        if ((fm < 0) == (fa < 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}
static double grf_minus(const winter *W, double pct, double thr) { return grf(W, pct) - thr; }
static double knee_minus(const winter *W, double pct, double th)
{
    return cr(W->R.v[HW_REF_KNEE_ANGLE], pct, NULL) - th;
}
static double knee_rate(const winter *W, double pct, double unused)
{
    (void)unused;
    double d;
    cr(W->R.v[HW_REF_KNEE_ANGLE], pct, &d);
    return d;
}

/* Run the controller over CYCLES strides sampled at t_k = t0 + k·dt. */
static int run_winter(const winter *W, const hw_pros_params *p, double t0, hw_pros_in *in,
                      hw_pros_out *out)
{
    const int n = (int)(CYCLES * W->T / p->dt);
    assert_true(n <= MAXS);
    for (int k = 0; k < n; k++)
        in[k] = winter_in(W, t0 + k * p->dt);
    hw_pros_state st;
    assert_int_equal(hw_pros_init(&st, p, &in[0]), 0);
    hw_pros_run(&st, p, in, out, n);
    return n;
}

static hw_pros_in g_in[MAXS];
static hw_pros_out g_out[MAXS], g_out2[MAXS];

/* The event sequence and its timing against the events located on the continuous curves. */
static void test_winter_events(void **state)
{
    (void)state;
    winter W;
    winter_load(&W);
    hw_pros_params p = hw_pros_default_params();
    const int n = run_winter(&W, &p, 0.0, g_in, g_out);
    const double dpct = p.dt / W.T * 100.0; /* one sample in % of the cycle */
    /* independent truth: TO where the GRF falls through the threshold, the maximum stance knee
     * flexion where the knee rate crosses zero, the AG's release where the knee flexes back
     * through its angle at that maximum */
    const double to_pct = crossing(&W, grf_minus, GRF_ON, 50, 70);
    const double hs_pct = crossing(&W, grf_minus, GRF_ON, 95, 100);
    const double mx_pct = crossing(&W, knee_rate, 0, 8, 25);
    const double th_mx = cr(W.R.v[HW_REF_KNEE_ANGLE], mx_pct, NULL);
    const double rel_pct = crossing(&W, knee_minus, th_mx, 45, 60);
    int seen[6] = {0};
    /* each stride: HS, FF, MAXFLEX, AG_OFF, TO; the run starts at heel strike (in A1) */
    const int order[5] = {HW_PROS_EV_HS, HW_PROS_EV_FF, HW_PROS_EV_MAXFLEX, HW_PROS_EV_AG_OFF,
                          HW_PROS_EV_TO};
    int oi = 1, strides = 0, expect_next = order[oi];
    assert_int_equal(g_out[0].ankle_state, HW_PROS_A1);
    for (int k = 1; k < n; k++) {
        const int ev = g_out[k].events & ~HW_PROS_EV_AD_OFF;
        if (!ev)
            continue;
        assert_int_equal(ev, expect_next); /* one event per sample, in the thesis's order */
        const double pct = fmod(k * p.dt / W.T, 1.0) * 100.0;
        double want = 0;
        switch (ev) {
        case HW_PROS_EV_HS: want = hs_pct; strides++; seen[0]++; break;
        case HW_PROS_EV_FF: want = W.ff_pct; seen[1]++; break;
        case HW_PROS_EV_MAXFLEX: want = mx_pct; seen[2]++; break;
        case HW_PROS_EV_AG_OFF: want = rel_pct; seen[3]++; break;
        case HW_PROS_EV_TO: want = to_pct; seen[4]++; break;
        }
        double late = pct - want;
        if (!(late >= -1e-9 && late < dpct + 1e-9))
            printf("  event %d at %.3f %% (k %d), expected %.3f %%\n", ev, pct, k, want);
        /* the first sample at or after the event */
        assert_true(late >= -1e-9 && late < dpct + 1e-9);
        oi = (oi + 1) % 5;
        expect_next = order[oi];
    }
    assert_true(strides >= CYCLES - 1 && strides <= CYCLES);
    assert_true(seen[2] >= CYCLES - 1 && seen[4] >= CYCLES - 1);
    /* states between the events */
    for (int k = 0; k < n; k++) {
        const double pct = fmod(k * p.dt / W.T, 1.0) * 100.0;
        int a = pct < W.ff_pct ? HW_PROS_A1 : pct < to_pct ? HW_PROS_A2 : HW_PROS_A3;
        int c = pct < mx_pct ? 0 : pct < rel_pct ? 1 : 0;
        if (pct >= hs_pct) {
            a = HW_PROS_A1;
            c = 0;
        }
        if (k == 0 || fabs(pct - W.ff_pct) < dpct || fabs(pct - to_pct) < dpct ||
            fabs(pct - mx_pct) < dpct || fabs(pct - rel_pct) < dpct || fabs(pct - hs_pct) < dpct)
            continue; /* the sample of a transition itself */
        assert_int_equal(g_out[k].ankle_state, a);
        assert_int_equal(g_out[k].clutch, c);
    }
    /* the command beside Winter's ankle moment (participant 1's 81.9 kg): with the Chapter 3
     * walker's start gains, fitted to nothing here, the reflex on the virtual AP gives the human
     * ankle moment's shape and size (the thesis's premise, @143470) */
    {
        double peak = 0, wpeak = 0, sxy = 0, sxx = 0, syy = 0, sx = 0, sy = 0;
        int m = 0;
        for (int k = (int)(W.T / p.dt); k < n; k++) {
            const double pct = fmod(k * p.dt / W.T, 1.0) * 100.0;
            const double x = g_out[k].torque, y = 81.9 * cr(W.R.v[HW_REF_ANKLE_MOMENT], pct, NULL);
            peak = fmax(peak, x);
            wpeak = fmax(wpeak, y);
            sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
            m++;
        }
        const double r = (sxy - sx * sy / m) / sqrt((sxx - sx * sx / m) * (syy - sy * sy / m));
        printf("  command on Winter's kinematics: peak %.1f N*m (Winter's ankle moment x 81.9 kg: %.1f), "
               "correlation %.3f\n", peak, wpeak, r);
        assert_true(r > 0.9 && fabs(peak / wpeak - 1) < 0.15);
    }
    printf("  Winter 1991 at 1 kHz: HS %.2f %%, FF %.2f %%, max stance knee flexion %.2f %% (%.1f deg: AG on), "
           "knee back to it %.2f %% (AG off), TO %.2f %%\n",
           hs_pct, W.ff_pct, mx_pct, th_mx / DEG, rel_pct, to_pct);
}

/* The virtual AP's CE velocity is the walker's Hill law's (muscle/hill.c) with the two series
 * springs as one. */
static void test_muscle_matches_hill(void **state)
{
    (void)state;
    hw_pros_params p = hw_pros_default_params();
    hw_pros_state st;
    hw_pros_in in0 = {0};
    assert_int_equal(hw_pros_init(&st, &p, &in0), 0);
    hw_hill_params h = hw_hill_default_params();
    h.Fmax = p.fmax;
    h.l_opt = p.l_opt;
    h.v_max = p.v_max * p.l_opt;
    h.N = p.n_ecc;
    h.K = p.k_hill;
    h.se_kind = HW_SE_LINEAR;
    h.k_se = 1.0 / (1.0 / p.k_se + 1.0 / p.k_tendon);
    h.l_slack = p.l_slack + p.l_tendon;
    assert_int_equal(hw_hill_finalize(&h, NULL, 0), 0);
    int n = 0;
    for (double a = 0.01; a <= 1.0; a += 0.11)
        for (double lc = 0.3 * p.l_opt; lc < 1.8 * p.l_opt; lc += 0.07 * p.l_opt)
            for (double ds = -0.002; ds < 0.02; ds += 0.0007) {
                const double lm = lc + h.l_slack + ds;
                hw_hill_out o;
                hw_hill_derivs(&h, lm, a, a, lc, &o);
                double F;
                const double v = hw_pros_ce_velocity(&st, &p, lm, a, lc, &F);
                assert_true(fabs(F - o.F_se) <= 1e-9 * (1 + fabs(o.F_se)));
                assert_true(fabs(v - o.v_ce) <= 1e-9 * (1 + fabs(o.v_ce)));
                n++;
            }
    assert_true(n > 1000);
    /* the MTU length map: the CE at l_opt with the springs slack at theta_ref */
    assert_true(fabs(hw_pros_mtu_length(&st, &p, p.theta_ref) - (p.l_opt + h.l_slack)) < 1e-15);
    assert_true(hw_pros_mtu_length(&st, &p, 0.1) > hw_pros_mtu_length(&st, &p, 0.0));
}

/* Backward Euler at 1 kHz converges to the exact CE path: 1 kHz vs 4 kHz on the same ramp. */
static void test_muscle_step_converges(void **state)
{
    (void)state;
    hw_pros_params p = hw_pros_default_params(), q = p;
    q.dt = p.dt / 4;
    hw_pros_state s1, s8;
    hw_pros_in in = {0};
    in.heel = in.toe = 1;
    in.ankle = -0.1;
    assert_int_equal(hw_pros_init(&s1, &p, &in), 0);
    assert_int_equal(hw_pros_init(&s8, &q, &in), 0);
    hw_pros_out o1 = {0}, o8 = {0};
    double maxdiff = 0, fpeak = 0;
    for (int k = 0; k < 400; k++) {
        for (int j = 0; j < 4; j++) {
            in.ankle = -0.1 + 0.5 * ((k * 4 + j + 1) * q.dt); /* dorsiflexing 0.5 rad/s in A2 */
            hw_pros_step(&s8, &q, &in, &o8);
        }
        hw_pros_step(&s1, &p, &in, &o1);
        maxdiff = fmax(maxdiff, fabs(o1.f_ap - o8.f_ap));
        fpeak = fmax(fpeak, o8.f_ap);
    }
    assert_true(fpeak > 500); /* the reflex loaded the muscle */
    assert_true(maxdiff < 0.05 * fpeak);
    printf("  virtual AP under a 0.5 rad/s dorsiflexion ramp: peak force %.0f N, 1 kHz vs 4 kHz "
           "max |dF| %.1f N\n", fpeak, maxdiff);
}

/* The command is continuous where the spec says: switching the reflex on at FF changes the
 * stimulation, which reaches the force through the activation only, so the FF sample's command
 * is that of a controller with every gain 0; the dorsiflexor spring engages at zero stretch (HS
 * adds nothing but removes the swing PD) and releases at zero stretch. */
static void test_torque_continuity(void **state)
{
    (void)state;
    winter W;
    winter_load(&W);
    hw_pros_params p = hw_pros_default_params(), z = p;
    z.g_f = z.g_l = z.g_v = 0;
    const int n = run_winter(&W, &p, 0.0, g_in, g_out);
    hw_pros_state st, before;
    assert_int_equal(hw_pros_init(&st, &p, &g_in[0]), 0);
    int nff = 0, nhs = 0, nad = 0;
    double jump_hs = 0, jump_to = 0, step_max = 0;
    for (int k = 1; k < n; k++) {
        const hw_pros_out *o = &g_out[k], *prev = &g_out[k - 1];
        if (k == 1)
            hw_pros_step(&st, &p, &g_in[0], &g_out2[0]);
        before = st;
        hw_pros_step(&st, &p, &g_in[k], &g_out2[k]);
        if (o->events & HW_PROS_EV_FF) {
            /* the FF sample from the same state with every reflex gain 0 */
            hw_pros_out oz;
            hw_pros_step(&before, &z, &g_in[k], &oz);
            nff++;
            assert_true(o->torque == oz.torque);
            assert_true(o->act == oz.act);
            /* ... while the stimulation it holds for the next sample is the reflex's */
            assert_true(o->stim > oz.stim);
        }
        if (o->events & HW_PROS_EV_HS) {
            nhs++;
            assert_true(o->tau_ad == 0.0 && o->tau_pd == 0.0);
            assert_true(o->torque == o->tau_ap);
            jump_hs = fmax(jump_hs, fabs(prev->tau_pd));
        }
        if (o->events & HW_PROS_EV_TO)
            jump_to = fmax(jump_to, fabs(o->tau_pd));
        if (o->events & HW_PROS_EV_AD_OFF) {
            nad++;
            assert_true(o->tau_ad == 0.0);
            assert_true(fabs(prev->tau_ad) <= p.k_ad * fabs(g_in[k].ankle - g_in[k - 1].ankle) + 1e-12);
        }
        if (o->ankle_state != HW_PROS_A3 && prev->ankle_state != HW_PROS_A3)
            step_max = fmax(step_max, fabs(o->torque - prev->torque));
    }
    assert_true(nff >= CYCLES - 1 && nhs >= CYCLES - 1);
    assert_true(nad >= 1);
    /* in stance the command moves by less than 2 N·m per sample (1 ms) */
    assert_true(step_max < 2.0);
    /* the swing PD is the only discontinuity: small, as a low-gain PD is */
    assert_true(jump_hs < 1.0 && jump_to < 5.0);
    printf("  command in stance: max step %.3f N*m per sample; swing-PD jumps at HS %.3f, TO %.3f N*m\n",
           step_max, jump_hs, jump_to);
}

/* Results depend on the sample sequence only: one call for the whole run, calls of uneven
 * lengths and a forked copy of the state give the same bits; a 1 kHz grid shifted by half a sample
 * in the cycle moves every event by at most one sample. */
static void test_call_alignment(void **state)
{
    (void)state;
    winter W;
    winter_load(&W);
    hw_pros_params p = hw_pros_default_params();
    const int n = run_winter(&W, &p, 0.0, g_in, g_out);
    hw_pros_state st, fork;
    assert_int_equal(hw_pros_init(&st, &p, &g_in[0]), 0);
    int k = 0, len = 1;
    while (k < n) {
        int m = len < n - k ? len : n - k;
        hw_pros_run(&st, &p, g_in + k, g_out2 + k, m);
        k += m;
        len = len * 7 % 23 + 1;
        if (k > 1000 && k < 1030)
            fork = st;
    }
    assert_memory_equal(g_out, g_out2, sizeof(hw_pros_out) * (size_t)n);
    const int k0 = (int)fork.k;
    for (int i = k0; i < n; i++)
        hw_pros_step(&fork, &p, &g_in[i], &g_out2[i]);
    assert_memory_equal(g_out + k0, g_out2 + k0, sizeof(hw_pros_out) * (size_t)(n - k0));
    /* the grid shifted by half a sample */
    static hw_pros_in in2[MAXS];
    const int n2 = run_winter(&W, &p, 0.5 * p.dt, in2, g_out2);
    int e1[64], e2[64], c1 = 0, c2 = 0;
    long t1[64], t2[64];
    for (int i = 1; i < n && c1 < 64; i++)
        if (g_out[i].events) {
            e1[c1] = g_out[i].events;
            t1[c1++] = i;
        }
    for (int i = 1; i < n2 && c2 < 64; i++)
        if (g_out2[i].events) {
            e2[c2] = g_out2[i].events;
            t2[c2++] = i;
        }
    assert_int_equal(c1, c2);
    for (int i = 0; i < c1; i++) {
        assert_int_equal(e1[i], e2[i]);
        /* event time t0 + k·dt: shifted grid's sample k is 0.5 ms later */
        const double d = (t2[i] + 0.5) - t1[i];
        assert_true(d > -1.0 && d < 1.0);
    }
}

/* Every field rejects non-finite and out-of-range values (naming itself); cross-conditions; the
 * reader's file:line messages. */
static void test_bad_params(void **state)
{
    (void)state;
    const hw_pros_params d = hw_pros_default_params();
    assert_int_equal(hw_pros_check(&d), 0);
    for (int i = 0; i < hw_pros_param_count(); i++) {
        const hw_pros_param_info *t = hw_pros_param_info_at(i);
        hw_pros_params p = d;
        *hw_pros_param_field(&p, i) = NAN;
        assert_int_equal(hw_pros_check(&p), i + 1);
        *hw_pros_param_field(&p, i) = t->hi * 2 + 1;
        assert_int_equal(hw_pros_check(&p), i + 1);
        *hw_pros_param_field(&p, i) = t->lo - 1;
        assert_int_equal(hw_pros_check(&p), i + 1);
        if (t->lo_open) {
            *hw_pros_param_field(&p, i) = t->lo;
            assert_int_equal(hw_pros_check(&p), i + 1);
        }
        /* every default lies inside its own range */
        assert_true(t->def >= t->lo && t->def <= t->hi);
    }
    assert_null(hw_pros_param_info_at(hw_pros_param_count()));
    hw_pros_params p = d;
    p.s0 = 0.005; /* below s_min */
    assert_string_equal(hw_pros_param_info_at(hw_pros_check(&p) - 1)->name, "s0");
    p = d;
    p.delay = 0.2; /* 200 samples: longer than the delay line */
    assert_string_equal(hw_pros_param_info_at(hw_pros_check(&p) - 1)->name, "delay");
    p.dt = 0.002; /* 100 samples: fits */
    assert_int_equal(hw_pros_check(&p), 0);
    hw_pros_state st;
    hw_pros_in in0 = {0};
    p = d;
    p.tau = -1;
    assert_int_not_equal(hw_pros_init(&st, &p, &in0), 0);

    char err[1024];
    const char *txt = "params:\n  g_f: 1.5\n  delay: 0.5\n";
    hw_doc *doc = hw_doc_parse(txt, strlen(txt), "pros.yaml", err, sizeof err);
    assert_non_null(doc);
    p = d;
    int r = hw_pros_params_read(hw_node_get(hw_doc_root(doc), "params"), "params", &p, err, sizeof err);
    assert_true(r < 0);
    assert_non_null(strstr(err, "pros.yaml:3: params.delay = 0.5: expected"));
    hw_doc_destroy(&doc);
    txt = "params:\n  g_f: 1.5\n  gf: 2\n";
    doc = hw_doc_parse(txt, strlen(txt), "pros.yaml", err, sizeof err);
    p = d;
    r = hw_pros_params_read(hw_node_get(hw_doc_root(doc), "params"), "params", &p, err, sizeof err);
    assert_true(r < 0);
    assert_non_null(strstr(err, "pros.yaml:3: unknown key 'gf' in params (expected one of: dt,"));
    hw_doc_destroy(&doc);
    txt = "params:\n  g_f: 1.5\n  kp: 7\n";
    doc = hw_doc_parse(txt, strlen(txt), "pros.yaml", err, sizeof err);
    p = d;
    assert_int_equal(hw_pros_params_read(hw_node_get(hw_doc_root(doc), "params"), "params", &p, err,
                                         sizeof err), 0);
    assert_true(p.g_f == 1.5 && p.kp == 7 && p.kd == d.kd);
    hw_doc_destroy(&doc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_winter_events),
        cmocka_unit_test(test_muscle_matches_hill),
        cmocka_unit_test(test_muscle_step_converges),
        cmocka_unit_test(test_torque_continuity),
        cmocka_unit_test(test_call_alignment),
        cmocka_unit_test(test_bad_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
