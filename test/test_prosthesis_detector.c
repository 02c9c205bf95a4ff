/* The prosthesis controller's maximum stance knee flexion detector (prosthesis/prosthesis.h: flex_arm,
 * flex_hyst, flex_t_min), driven at 1 kHz by a scripted stance: the knee flexes from 15° at heel
 * strike to 24° (40 ms), pauses and dips by `dip` degrees (a loading-response wobble, 40–48 ms),
 * flexes on to its true maximum of 26° (80 ms), extends to −3° (200 ms), holds, and flexes to 40°
 * before toe off (450–600 ms).  Each piece is a half-cosine ramp, so the angle and its rate are
 * known in closed form; the instants the detector and the release must find (the knee crossing a
 * given angle) are solved from that form, not from the controller's samples. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/doc.h"
#include "model/prosthesis_load.h"
#include "prosthesis/prosthesis.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define K_HS 10     /* heel strike at sample 10 */
#define N_SAMPLES 700
#define T_FF 0.045  /* s from HS: the toe switch closes */
#define T_HO 0.500  /* heel off */
#define T_TO 0.600  /* toe off */

/* The script's pieces: from t0 to t1 (s from HS) the knee goes from a to b (degrees). */
typedef struct piece {
    double t0, t1, a, b;
} piece;

typedef struct script {
    piece p[6];
} script;

static script make_script(double dip)
{
    return (script){{{0.000, 0.040, 15.0, 24.0},
                     {0.040, 0.048, 24.0, 24.0 - dip},
                     {0.048, 0.080, 24.0 - dip, 26.0},
                     {0.080, 0.200, 26.0, -3.0},
                     {0.200, 0.450, -3.0, -3.0},
                     {0.450, 0.600, -3.0, 40.0}}};
}

/* Knee angle (rad) and rate (rad/s) at t s from heel strike. */
static double knee_at(const script *S, double t, double *rate)
{
    *rate = 0.0;
    if (t <= S->p[0].t0)
        return S->p[0].a * DEG;
    for (int i = 0; i < 6; i++) {
        const piece *q = &S->p[i];
        if (t <= q->t1) {
            const double T = q->t1 - q->t0, s = (t - q->t0) / T;
            *rate = (q->b - q->a) * DEG * PI * sin(PI * s) / (2.0 * T);
            return (q->a + (q->b - q->a) * 0.5 * (1.0 - cos(PI * s))) * DEG;
        }
    }
    return S->p[5].b * DEG;
}

/* The instant (s from HS) at which piece i passes angle th (degrees), from its closed form. */
static double crossing(const script *S, int i, double th)
{
    const piece *q = &S->p[i];
    const double c = 1.0 - 2.0 * (th - q->a) / (q->b - q->a);
    assert_true(c >= -1.0 && c <= 1.0);
    return q->t0 + (q->t1 - q->t0) * acos(c) / PI;
}

static double t_of(int k) { return (k - K_HS) * 0.001; }

static hw_pros_in in_at(const script *S, int k)
{
    const double t = t_of(k);
    hw_pros_in in = {0};
    in.knee = knee_at(S, t, &in.knee_vel);
    in.heel = t >= 0.0 && t < T_HO;
    in.toe = t >= T_FF && t < T_TO;
    return in;
}

typedef struct run {
    hw_pros_out out[N_SAMPLES];
    hw_pros_in in[N_SAMPLES];
    double theta0;             /* the AG's engagement angle, rad (NAN: never engaged) */
    double peak;               /* the detector's recorded maximum at engagement */
    int k_fire, k_off, nfire;  /* samples of MAXFLEX and AG_OFF (−1: none) */
} run;

static run g_run;

static run *run_script(const script *S, const hw_pros_params *p)
{
    run *r = &g_run;
    memset(r, 0, sizeof *r);
    r->k_fire = r->k_off = -1;
    r->theta0 = r->peak = NAN;
    for (int k = 0; k < N_SAMPLES; k++)
        r->in[k] = in_at(S, k);
    hw_pros_state st;
    assert_int_equal(hw_pros_init(&st, p, &r->in[0]), 0);
    assert_int_equal(st.ag_state, HW_PROS_K3); /* starts in swing */
    for (int k = 0; k < N_SAMPLES; k++) {
        hw_pros_step(&st, p, &r->in[k], &r->out[k]);
        const int ev = r->out[k].events;
        if (ev & HW_PROS_EV_MAXFLEX) {
            r->nfire++;
            r->k_fire = k;
            r->theta0 = st.ag_theta0;
            r->peak = st.ag_peak;
        }
        if ((ev & HW_PROS_EV_AG_OFF) && r->k_off < 0)
            r->k_off = k;
    }
    /* the contacts: HS at K_HS, TO at T_TO */
    assert_true(r->out[K_HS].events & HW_PROS_EV_HS);
    assert_true(r->out[K_HS + (int)lround(T_TO / 0.001)].events & HW_PROS_EV_TO);
    return r;
}

/* While engaged, the expected AG torque is k_ag times the stretch; the release comes at the first
 * sample with zero stretch (the knee back at the engagement angle), before toe off, within one
 * sample of the instant the script crosses that angle; nothing fires again in the stance. */
static void check_engaged_phase(const script *S, const hw_pros_params *p, const run *r)
{
    assert_true(r->k_fire > 0 && r->k_off > r->k_fire);
    assert_int_equal(r->nfire, 1);
    for (int k = r->k_fire; k < r->k_off; k++) {
        const double s = r->theta0 - r->in[k].knee;
        assert_int_equal(r->out[k].clutch, 1);
        assert_true(fabs(r->out[k].tau_ag - (s > 0 ? p->k_ag * s : 0.0)) < 1e-12);
    }
    assert_int_equal(r->out[r->k_off].clutch, 0);
    assert_true(r->out[r->k_off].tau_ag == 0.0);
    assert_true(r->in[r->k_off].knee >= r->theta0 && r->in[r->k_off - 1].knee < r->theta0);
    const double t_back = crossing(S, 5, r->theta0 / DEG);
    assert_true(t_back < T_TO);
    assert_true(fabs(t_of(r->k_off) - t_back) <= 0.001 + 1e-9);
    for (int k = r->k_off; k < N_SAMPLES; k++)
        assert_int_equal(r->out[k].clutch, 0);
}

/* flex_hyst = flex_t_min = 0: the detector fires at the wobble's pause (the first sample with the
 * knee rate <= 0, at 40 ms), and the knee flexing on to 26° releases the AG within the wobble —
 * the failure the hysteresis exists for. */
static void test_pause_fires_at_the_wobble(void **state)
{
    (void)state;
    const script S = make_script(0.5);
    hw_pros_params p = hw_pros_default_params();
    const run *r = run_script(&S, &p);
    assert_int_equal(r->nfire, 1);
    assert_true(fabs(t_of(r->k_fire) - 0.040) <= 0.001 + 1e-9);
    assert_true(fabs(r->theta0 / DEG - 24.0) < 0.05);
    /* released where the knee flexes back through 24° after the dip */
    assert_true(r->k_off > r->k_fire);
    assert_true(fabs(t_of(r->k_off) - crossing(&S, 2, r->theta0 / DEG)) <= 0.001 + 1e-9);
    assert_true(t_of(r->k_off) < 0.080);
}

/* flex_hyst 2°: the 0.5° wobble does not fire it; the true maximum does, at the first sample at
 * least 2° below it (its recorded peak the sampled maximum, 26° within a sample's motion), and
 * the AG then holds until the knee returns to that angle before toe off. */
static void test_hysteresis_finds_the_peak(void **state)
{
    (void)state;
    const script S = make_script(0.5);
    hw_pros_params p = hw_pros_default_params();
    p.flex_hyst = 2.0 * DEG;
    const run *r = run_script(&S, &p);
    assert_int_equal(r->nfire, 1);
    assert_true(fabs(r->peak / DEG - 26.0) < 1e-3);
    const double t_fire = crossing(&S, 3, r->peak / DEG - 2.0);
    assert_true(t_of(r->k_fire) >= t_fire && t_of(r->k_fire) - t_fire <= 0.001 + 1e-9);
    assert_true(r->theta0 <= r->peak - p.flex_hyst && r->theta0 > r->peak - p.flex_hyst - 0.2 * DEG);
    assert_true(r->theta0 == r->in[r->k_fire].knee); /* the clutch locks where the knee is */
    for (int k = 0; k < r->k_fire; k++)
        assert_int_equal(r->out[k].clutch, 0);
    check_engaged_phase(&S, &p, r);
    /* a stretch of 26 − 2 + 3 = 27° at most: the spring's largest expected torque */
    double tmax = 0;
    for (int k = 0; k < N_SAMPLES; k++)
        tmax = fmax(tmax, r->out[k].tau_ag);
    assert_true(fabs(tmax - p.k_ag * (r->theta0 + 3.0 * DEG)) < 1e-9);
}

/* The hysteresis is an amplitude threshold: a dip deeper than flex_hyst fires at the wobble, a
 * shallower one does not. */
static void test_hysteresis_threshold(void **state)
{
    (void)state;
    hw_pros_params p = hw_pros_default_params();
    p.flex_hyst = 1.0 * DEG;
    script S = make_script(1.2);
    const run *r = run_script(&S, &p);
    assert_int_equal(r->nfire, 1);
    assert_true(t_of(r->k_fire) > 0.040 && t_of(r->k_fire) <= 0.048);
    assert_true(fabs(t_of(r->k_fire) - crossing(&S, 1, 23.0)) <= 0.001 + 1e-9);
    S = make_script(0.8);
    r = run_script(&S, &p);
    assert_int_equal(r->nfire, 1);
    assert_true(t_of(r->k_fire) > 0.080);
    assert_true(fabs(t_of(r->k_fire) - crossing(&S, 3, r->peak / DEG - 1.0)) <= 0.001 + 1e-9);
    check_engaged_phase(&S, &p, r);
}

/* flex_t_min: 60 ms (past the wobble, before the peak) makes the pause rule fire at the true
 * maximum — the first sample with the rate <= 0 after 80 ms; 30 ms does not skip the wobble. */
static void test_time_gate(void **state)
{
    (void)state;
    const script S = make_script(0.5);
    hw_pros_params p = hw_pros_default_params();
    p.flex_t_min = 0.060;
    const run *r = run_script(&S, &p);
    assert_int_equal(r->nfire, 1);
    assert_true(t_of(r->k_fire) >= 0.080 - 1e-9 && t_of(r->k_fire) <= 0.081 + 1e-9);
    assert_true(fabs(r->theta0 / DEG - 26.0) < 0.01);
    check_engaged_phase(&S, &p, r);
    p.flex_t_min = 0.030;
    r = run_script(&S, &p);
    assert_true(fabs(t_of(r->k_fire) - 0.040) <= 0.001 + 1e-9);
}

/* A hysteresis larger than the stance's extension never fires: the clutch stays free, no AG_OFF. */
static void test_no_peak_no_engagement(void **state)
{
    (void)state;
    const script S = make_script(0.5);
    hw_pros_params p = hw_pros_default_params();
    p.flex_hyst = 30.0 * DEG;
    const run *r = run_script(&S, &p);
    assert_int_equal(r->nfire, 0);
    assert_int_equal(r->k_off, -1);
    for (int k = 0; k < N_SAMPLES; k++)
        assert_true(r->out[k].clutch == 0 && r->out[k].tau_ag == 0.0);
}

/* NaN and negative values are refused, naming the field; the reader gives file:line. */
static void test_bad_values(void **state)
{
    (void)state;
    static const char *const names[] = {"flex_hyst", "flex_t_min"};
    for (int j = 0; j < 2; j++) {
        int i = 0;
        while (i < hw_pros_param_count() && strcmp(hw_pros_param_info_at(i)->name, names[j]) != 0)
            i++;
        assert_true(i < hw_pros_param_count());
        assert_true(hw_pros_param_info_at(i)->def == 0.0);
        hw_pros_params p = hw_pros_default_params();
        *hw_pros_param_field(&p, i) = NAN;
        assert_int_equal(hw_pros_check(&p), i + 1);
        *hw_pros_param_field(&p, i) = -0.01;
        assert_int_equal(hw_pros_check(&p), i + 1);
        *hw_pros_param_field(&p, i) = 0.05;
        assert_int_equal(hw_pros_check(&p), 0);
    }
    char err[1024];
    const char *txt[2] = {"params:\n  g_f: 1.5\n  flex_hyst: -0.1\n", "params:\n  flex_t_min: .nan\n"};
    const char *msg[2] = {"pros.yaml:3: params.flex_hyst = -0.10000000000000001: expected a finite value in [0, 1.5] rad", "params.flex_t_min: pros.yaml:2: non-finite number"};
    for (int j = 0; j < 2; j++) {
        hw_doc *doc = hw_doc_parse(txt[j], strlen(txt[j]), "pros.yaml", err, sizeof err);
        assert_non_null(doc);
        hw_pros_params p = hw_pros_default_params();
        const int r = hw_pros_params_read(hw_node_get(hw_doc_root(doc), "params"), "params", &p, err,
                                          sizeof err);
        assert_true(r < 0);
        if (!strstr(err, msg[j]))
            print_error("message: %s\n", err);
        assert_non_null(strstr(err, msg[j]));
        hw_doc_destroy(&doc);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pause_fires_at_the_wobble),
        cmocka_unit_test(test_hysteresis_finds_the_peak),
        cmocka_unit_test(test_hysteresis_threshold),
        cmocka_unit_test(test_time_gate),
        cmocka_unit_test(test_no_peak_no_engagement),
        cmocka_unit_test(test_bad_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
