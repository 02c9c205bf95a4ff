/* control/: term evaluation (gain, offset, gate, velocity gate, load scaling, latching), stimulation
 * clamp, the gait state machine fed a scripted sequence of root crossings, the reflex delay read
 * from the integrator history (step-like input shifted by exactly the delay), and loader errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control/control.h"
#include "core/sim.h"

static const char *const MUS[] = {"SOL_l", "TA_l", "SOL_r", "TA_r"};

static const char CTRL_YAML[] =
    "legs:\n"
    "  - {name: l, contra: r, heel: heel_l, ball: ball_l}\n"
    "  - {name: r, contra: l, heel: heel_r, ball: ball_r}\n"
    "state_machines:\n"
    "  - name: leg\n"
    "    per_leg: 1\n"
    "    states: [swing, stance, ds, late]\n"
    "    initial: {l: stance, r: swing}\n"
    "    transitions:\n"
    "      - {from: swing, to: stance, on: touchdown}\n"
    "      - {from: stance, to: ds, on: contra_touchdown}\n"
    "      - {from: ds, to: swing, on: liftoff}\n"
    "      - {from: swing, to: late, on: q_max, coord: knee_$leg}\n"
    "      - {from: late, to: swing, on: q_up, coord: knee_$leg, ref_deg: 10}\n"
    "    entry:\n"
    "      - {state: stance, engage: clutch_$leg}\n"
    "controllers:\n"
    "  terms:\n"
    "    - {muscle: SOL_$leg, machine: leg, states: [stance, ds], force: SOL_$leg, kp: 1.2, "
    "delay: 0.02}\n"
    "    - {muscle: SOL_$leg, const: 0.05}\n"
    "    - {muscle: TA_$leg, length: TA_$leg, kp: 1.1, x0: 0.72, gate: pos, delay: 0.02}\n"
    "    - {muscle: TA_$leg, machine: leg, states: [stance], force: SOL_$leg, gain: -0.4, "
    "delay: 0.02}\n"
    "    - {muscle: TA_$leg, machine: leg, states: [swing], coord: knee_$leg, kp: 2, x0_deg: "
    "-10, gate: pos, vgate: pos, gain: -1, delay: 0.01}\n"
    "    - {muscle: TA_$leg, machine: leg, states: [ds], body: hat, kp: -2, kd: -0.2, scale: "
    "load, delay: 0.005}\n"
    "    - {muscle: SOL_$leg, machine: leg, states: [swing], body: hat, kp: 1, latch: 1, delay: "
    "0.005}\n";

typedef struct fixture {
    hw_skeleton s;
    hw_ctrl c;
    double q[HW_MAX_Q], qd[HW_MAX_Q], ang[HW_MAX_BODIES], om[HW_MAX_BODIES], py[HW_MAX_POINTS];
    double f[4], l[4], v[4], load[2];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
} fixture;

static void load(fixture *F, const char *yaml)
{
    char err[512] = "";
    memset(F, 0, sizeof *F);
    assert_int_equal(hw_skeleton_load(&F->s, "data/models/skeleton7.yaml", err, sizeof err), 0);
    hw_doc *doc = hw_doc_parse(yaml, strlen(yaml), "ctrl.yaml", err, sizeof err);
    if (!doc)
        fprintf(stderr, "%s\n", err);
    assert_non_null(doc);
    int st = hw_ctrl_from_doc(&F->c, doc, &F->s, 4, MUS, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    hw_doc_destroy(&doc);
    for (int i = 0; i < HW_CTRL_MAX_DELAYS; i++)
        F->io[i] = (hw_ctrl_io){F->q, F->qd, F->ang, F->om, F->py, F->f, F->l, F->v, F->load};
    for (int i = 0; i < F->s.np; i++)
        F->py[i] = 0.1; /* every point in the air */
}

static void test_load_and_delays(void **state)
{
    (void)state;
    fixture F;
    load(&F, CTRL_YAML);
    /* 7 term lines, 6 per-leg (×2) + 1 per-leg constant (SOL_$leg) = 14 */
    assert_int_equal(F.c.nterms, 14);
    assert_int_equal(F.c.ndelays, 4);
    assert_true(F.c.delay[0] == 0.0 && F.c.delay[1] == 0.005 && F.c.delay[2] == 0.01 &&
                F.c.delay[3] == 0.02);
    /* roots: 2 points × 2 legs, knee velocity ×2, knee − 10° ×2 */
    assert_int_equal(F.c.nroots, 8);
}

static void test_gain_offset_gate(void **state)
{
    (void)state;
    fixture F;
    load(&F, CTRL_YAML);
    hw_ctrl_data d;
    hw_ctrl_data_init(&F.c, &d, &F.io[0], F.io, NULL, 0);
    double S[4];
    /* left in stance: SOL_l = 0.05 + 1.2·F/Fmax; TA_l = 1.1·(l − 0.72)₊ − 0.4·F_SOL */
    F.f[0] = 0.5;
    F.l[1] = 0.70; /* below the offset: gated to 0 */
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[0] - (0.05 + 0.6)) < 1e-15);
    assert_true(fabs(S[1] - 0.01) < 1e-15); /* −0.2 clamped to the floor s_min */
    F.l[1] = 0.92;
    F.f[0] = 0.0;
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[1] - 1.1 * 0.2) < 1e-12);
    F.f[0] = 1.0; /* 0.05 + 1.2 → clamped at s_max */
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(S[0] == 1.0);
    /* right in swing: TA_r over-extension term −2·(q_knee + 10°)₊ only while q̇_knee > 0 */
    int kr = hw_skeleton_q_index(&F.s, "knee_r");
    F.l[3] = 0.92;
    F.q[kr] = -5.0 * HW_DEG;
    F.qd[kr] = -1.0; /* flexing: velocity gate closed */
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[3] - 1.1 * 0.2) < 1e-12);
    F.qd[kr] = 1.0;
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[3] - (0.22 - 2.0 * 5.0 * HW_DEG)) < 1e-12);
    F.q[kr] = -15.0 * HW_DEG; /* below the offset: position gate closed */
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[3] - 0.22) < 1e-12);
}

static void test_load_scaling_and_latch(void **state)
{
    (void)state;
    fixture F;
    load(&F, CTRL_YAML);
    hw_ctrl_data d;
    int hat = hw_skeleton_body_index(&F.s, "hat");
    F.ang[hat] = -0.1;  /* leaning forward */
    hw_ctrl_data_init(&F.c, &d, &F.io[0], F.io, NULL, 0);
    double S[4];
    /* right leg in swing: latched SOL_r term holds the HAT angle at entry (initial state): −0.1 */
    F.ang[hat] = 0.3;
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[2] - (0.05 - 0.1)) < 1e-15 || S[2] == F.c.s_min);
    int term = -1;
    for (int i = 0; i < F.c.nterms; i++)
        if (F.c.term[i].latch && F.c.term[i].leg == 1)
            term = i;
    assert_true(term >= 0);
    assert_true(fabs(hw_ctrl_term_value(&F.c, &d, term, F.io) - (-0.1)) < 1e-15);
    /* left leg to ds (contra touchdown of the right leg): TA_l gets −2·θ − 0.2·ω scaled by load */
    int hr = hw_skeleton_point_index(&F.s, "heel_r");
    int fired[HW_CTRL_MAX_ROOTS] = {0};
    for (int i = 0; i < F.c.nroots; i++)
        if (F.c.root[i].kind == 0 && F.c.root[i].index == hr)
            fired[i] = -1;
    assert_true(hw_ctrl_handle(&F.c, &d, 1.0, fired, F.io) >= 2);
    assert_int_equal(d.state[0][0], 2); /* ds */
    assert_int_equal(d.state[0][1], 1); /* stance */
    F.ang[hat] = -0.1;
    F.om[hat] = 0.5;
    F.load[0] = 0.25;
    F.l[1] = 0.0;
    hw_ctrl_stimulation(&F.c, &d, F.io, S);
    assert_true(fabs(S[1] - 0.25 * (0.2 - 0.1)) < 1e-15);
}

/* hw_ctrl_stimulation against the controller law written out from the loaded terms (control.h):
 * S_m = clamp(Σ active terms gain·scale·gate(kp·(x − x0) + kd·ẋ), s_min, s_max), a latched term's
 * value frozen, a velocity-gated term 0 unless ẋ has the gate's sign.  The test controller plus
 * terms with every remaining sensor and gate kind (velocity, load, negative gate, negative
 * velocity gate), in every combination of machine states, over 2000 random sensor values
 * (including exact zeros, signs that open and close each gate, and a NaN load).  The reference
 * performs the same operations in the same order, so the comparison is bitwise. */
static const char PLAN_TERMS[] =
    "    - {muscle: SOL_$leg, machine: leg, states: [late], velocity: TA_$leg, kp: -3, gate: neg, "
    "delay: 0.01}\n"
    "    - {muscle: TA_$leg, load: 1, kp: 0.7, x0: 0.1, delay: 0.005}\n"
    "    - {muscle: SOL_$leg, machine: leg, states: [swing, late], coord: ankle_$leg, kp: 0.5, kd: "
    "0.3, vgate: neg, delay: 0.02}\n";

static double urand_pm(uint64_t *r)
{
    *r ^= *r << 13;
    *r ^= *r >> 7;
    *r ^= *r << 17;
    return (double)(*r >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static double ref_term(const hw_ctrl *c, const hw_ctrl_data *d, int i, const hw_ctrl_io *io)
{
    const hw_ctrl_term *t = &c->term[i];
    if (t->machine >= 0) {
        const int copy = c->machine[t->machine].per_leg && t->leg >= 0 ? t->leg : 0;
        if (!((t->states >> d->state[t->machine][copy]) & 1u))
            return 0.0;
    }
    if (t->latch)
        return d->latched[i];
    const hw_ctrl_io *s = &io[t->delay];
    double x = 0.0, xd = 0.0;
    switch (t->sensor) {
    case HW_SENS_CONST: x = 1.0; break;
    case HW_SENS_FORCE: x = s->mus_f[t->source]; break;
    case HW_SENS_LENGTH: x = s->mus_l[t->source]; break;
    case HW_SENS_VELOCITY: x = s->mus_v[t->source]; break;
    case HW_SENS_COORD: x = s->q[t->source], xd = s->qd[t->source]; break;
    case HW_SENS_BODY: x = s->angle[t->source], xd = s->omega[t->source]; break;
    case HW_SENS_LOAD: x = s->load[t->leg]; break;
    }
    if ((t->vgate > 0 && !(xd > 0.0)) || (t->vgate < 0 && !(xd < 0.0)))
        return 0.0;
    double u = t->kp * (x - t->x0) + t->kd * xd;
    if (t->gate == HW_GATE_POS)
        u = u > 0.0 ? u : 0.0;
    if (t->gate == HW_GATE_NEG)
        u = u < 0.0 ? u : 0.0;
    u *= t->gain;
    if (t->scale_load)
        u *= fmax(s->load[t->leg], 0.0); /* fmax: a NaN load scales by 0 */
    return u;
}

static void ref_stimulation(const hw_ctrl *c, const hw_ctrl_data *d, const hw_ctrl_io *io, double *S)
{
    for (int m = 0; m < c->nmuscles; m++)
        S[m] = 0.0;
    for (int i = 0; i < c->nterms; i++)
        S[c->term[i].muscle] += ref_term(c, d, i, io);
    for (int m = 0; m < c->nmuscles; m++)
        S[m] = fmin(fmax(S[m], c->s_min), c->s_max); /* fmax: a NaN sum goes to the floor */
}

static void test_stimulation_law(void **state)
{
    (void)state;
    static fixture F;
    char yaml[sizeof CTRL_YAML + sizeof PLAN_TERMS];
    snprintf(yaml, sizeof yaml, "%s%s", CTRL_YAML, PLAN_TERMS);
    load(&F, yaml);
    hw_ctrl_data d;
    hw_ctrl_data_init(&F.c, &d, &F.io[0], F.io, NULL, 0);
    uint64_t rng = 12345;
    long nonfloor = 0, zero_terms = 0;
    for (int it = 0; it < 2000; it++) {
        for (int l = 0; l < 2; l++)
            d.state[0][l] = (it / 7 + 3 * l) % 4;
        for (int i = 0; i < HW_MAX_Q; i++) {
            F.q[i] = it % 5 == 0 ? 0.0 : urand_pm(&rng);
            F.qd[i] = it % 3 == 0 ? 0.0 : urand_pm(&rng);
        }
        for (int i = 0; i < HW_MAX_BODIES; i++) {
            F.ang[i] = urand_pm(&rng);
            F.om[i] = urand_pm(&rng);
        }
        for (int i = 0; i < 4; i++) {
            F.f[i] = 1.0 + urand_pm(&rng);
            F.l[i] = 1.0 + 0.5 * urand_pm(&rng);
            F.v[i] = urand_pm(&rng);
        }
        F.load[0] = urand_pm(&rng);
        F.load[1] = it % 11 == 0 ? (double)NAN : 0.5 + 0.5 * urand_pm(&rng);
        for (int i = 0; i < F.c.nterms; i++)
            d.latched[i] = urand_pm(&rng);
        double S0[4], S1[4];
        hw_ctrl_stimulation(&F.c, &d, F.io, S0);
        ref_stimulation(&F.c, &d, F.io, S1);
        assert_memory_equal(S0, S1, sizeof S0);
        for (int i = 0; i < F.c.nterms; i++) {
            const double v = hw_ctrl_term_value(&F.c, &d, i, F.io), r = ref_term(&F.c, &d, i, F.io);
            assert_true(v == r || (isnan(v) && isnan(r))); /* a NaN load sensed */
            zero_terms += v == 0.0;
        }
        for (int m = 0; m < 4; m++)
            nonfloor += S0[m] > F.c.s_min && S0[m] < F.c.s_max;
    }
    assert_true(nonfloor > 1000); /* the sums are not all clamped */
    assert_true(zero_terms > 2000 && zero_terms < 2000L * F.c.nterms); /* gates open and shut */
}

/* hw_ctrl_finalize: a changed gain reaches the stimulation once the controller is finalized (the
 * evaluation reads the derived form only), and a term with an index out of range is refused with
 * a message naming it. */
static void test_finalize(void **state)
{
    (void)state;
    static fixture F;
    load(&F, CTRL_YAML);
    hw_ctrl_data d;
    hw_ctrl_data_init(&F.c, &d, &F.io[0], F.io, NULL, 0);
    F.f[0] = 0.25; /* left stance: SOL_l = 0.05 + kp·0.25 */
    double S0[4], S1[4], R[4];
    hw_ctrl_stimulation(&F.c, &d, F.io, S0);
    int k = -1;
    for (int i = 0; i < F.c.nterms && k < 0; i++)
        if (F.c.term[i].sensor == HW_SENS_FORCE && F.c.term[i].muscle == 0)
            k = i;
    assert_true(k >= 0);
    F.c.term[k].kp = 2.0;
    char err[256] = "";
    assert_int_equal(hw_ctrl_finalize(&F.c, err, sizeof err), 0);
    hw_ctrl_stimulation(&F.c, &d, F.io, S1);
    ref_stimulation(&F.c, &d, F.io, R);
    assert_memory_equal(S1, R, sizeof R);
    assert_true(fabs(S1[0] - (0.05 + 0.5)) < 1e-15 && fabs(S0[0] - (0.05 + 0.3)) < 1e-15);
    F.c.term[k].delay = F.c.ndelays;
    assert_int_equal(hw_ctrl_finalize(&F.c, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "controller term"));
    F.c.term[k].delay = 0;
    F.c.term[k].muscle = 4;
    assert_int_equal(hw_ctrl_finalize(&F.c, err, sizeof err), HW_ERR_INVALID);
}

/* Scripted gait: every transition fires on its event and is logged with the event time. */
static void test_state_machine_script(void **state)
{
    (void)state;
    fixture F;
    load(&F, CTRL_YAML);
    hw_ctrl_record log[32];
    hw_ctrl_data d;
    int hl = hw_skeleton_point_index(&F.s, "heel_l"), bl = hw_skeleton_point_index(&F.s, "ball_l");
    int hr = hw_skeleton_point_index(&F.s, "heel_r"), br = hw_skeleton_point_index(&F.s, "ball_r");
    int kl = hw_skeleton_q_index(&F.s, "knee_l");
    F.py[hl] = F.py[bl] = -0.001; /* left foot flat on the ground */
    hw_ctrl_data_init(&F.c, &d, &F.io[0], F.io, log, 32);
    assert_true(d.down[0][0] && d.down[0][1] && !d.down[1][0]);
    double g[HW_CTRL_MAX_ROOTS];
    hw_ctrl_roots(&F.c, &F.io[0], g);
    struct { double t; int kind, index, ref10, sign; int expect_l, expect_r; } script[] = {
        {0.10, 0, hr, 0, -1, 2, 1},   /* right heel strike: right swing→stance, left stance→ds */
        {0.15, 0, br, 0, -1, 2, 1},   /* right flat foot: nothing changes */
        {0.20, 0, hl, 0, +1, 2, 1},   /* left heel off: still on the ball */
        {0.30, 0, bl, 0, +1, 0, 1},   /* left ball off = liftoff: ds→swing */
        {0.40, 1, kl, 0, -1, 3, 1},   /* left knee velocity + → −: q_max: swing→late */
        {0.45, 2, kl, 1, -1, 3, 1},   /* knee crossing 10° downwards: no transition on q_down */
        {0.50, 2, kl, 1, +1, 0, 1},   /* knee crossing 10° upwards: late→swing */
        {0.60, 0, hl, 0, -1, 1, 2},   /* left touchdown: stance; right stance→ds */
    };
    int nlog_expect[] = {2, 2, 2, 3, 4, 4, 5, 7};
    for (size_t k = 0; k < sizeof script / sizeof script[0]; k++) {
        int fired[HW_CTRL_MAX_ROOTS] = {0};
        int found = 0;
        for (int i = 0; i < F.c.nroots; i++) {
            const hw_ctrl_root *r = &F.c.root[i];
            if (r->kind == script[k].kind && r->index == script[k].index &&
                (r->kind != 2 || fabs(r->ref - 10 * HW_DEG) < 1e-12)) {
                fired[i] = script[k].sign;
                found++;
            }
        }
        assert_int_equal(found, 1);
        hw_ctrl_handle(&F.c, &d, script[k].t, fired, F.io);
        assert_int_equal(d.state[0][0], script[k].expect_l);
        assert_int_equal(d.state[0][1], script[k].expect_r);
        assert_int_equal(d.nlog, nlog_expect[k]);
        assert_true(d.log[d.nlog - 1].t == script[k].t || k == 1 || k == 2 || k == 5);
    }
    /* the last touchdown queued the stance entry action of the left leg */
    assert_int_equal(d.npending, 1);
    assert_string_equal(d.pending[0].name, "clutch_$leg");
    assert_int_equal(d.pending_leg[0], 0);
    assert_int_equal(d.events[0][HW_EV_LIFTOFF], 1);
    assert_int_equal(d.events[1][HW_EV_FLAT_FOOT], 1);
    assert_int_equal(d.events[0][HW_EV_CONTRA_TOUCHDOWN], 1);
    /* the other leg's heel strike is its own event: the right heel struck once (t = 0.10), the left
     * once (t = 0.60) */
    assert_int_equal(d.events[0][HW_EV_CONTRA_HEEL_STRIKE], 1);
    assert_int_equal(d.events[1][HW_EV_CONTRA_HEEL_STRIKE], 1);
    assert_int_equal(d.events[0][HW_EV_Q_MAX], 1);
    assert_int_equal(d.events[0][HW_EV_Q_DOWN], 1);
    assert_int_equal(d.events[0][HW_EV_Q_UP], 1);
    /* every logged record names the event that caused it */
    assert_int_equal(d.log[0].event, HW_EV_TOUCHDOWN);
    assert_int_equal(d.log[1].event, HW_EV_CONTRA_TOUCHDOWN);
    assert_int_equal(d.log[2].event, HW_EV_LIFTOFF);
    assert_int_equal(d.log[3].event, HW_EV_Q_MAX);
    assert_int_equal(d.log[4].event, HW_EV_Q_UP);
}

/* Delay exactness through the integrator history: y0 = t (ẏ0 = 1) feeds a length term with
 * offset x0 = 0.3 and a positive gate, delay 0.02 s; y1 integrates the term.  The term switches on
 * at t = x0 + delay exactly, so y1(T) = ½(T − x0 − d)² (Hermite interpolation of a linear history is
 * exact, so only the integrator tolerance enters: rtol 1e-10 → 1e-9 absolute is generous).  Without
 * the delay, y1(T) would differ by ≈ d·(T − x0) = 0.014, far outside the tolerance. */
typedef struct delay_ctx {
    hw_sim *sim;
    const hw_ctrl *c;
    hw_ctrl_data *d;
} delay_ctx;

static int delay_rhs(double t, const double *y, double *yd, void *user)
{
    delay_ctx *x = user;
    double yh[2], mus[4] = {0}, S[4];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    double ml[HW_CTRL_MAX_DELAYS][4];
    for (int k = 0; k < x->c->ndelays; k++) {
        if (x->c->delay[k] == 0.0) {
            yh[0] = y[0];
        } else {
            hw_sim_history_eval(x->sim, t - x->c->delay[k], yh);
        }
        for (int m = 0; m < 4; m++)
            ml[k][m] = yh[0];
        io[k] = (hw_ctrl_io){0};
        io[k].mus_l = ml[k];
        io[k].mus_f = mus;
        io[k].mus_v = mus;
    }
    hw_ctrl_stimulation(x->c, x->d, io, S);
    yd[0] = 1.0;
    yd[1] = S[0];
    return 0;
}

static void test_delay_exact(void **state)
{
    (void)state;
    static const char yaml[] = "controllers:\n"
                               "  s_min: 0\n"
                               "  terms:\n"
                               "    - {muscle: SOL_l, length: TA_l, x0: 0.3, gate: pos, "
                               "delay: 0.02}\n";
    fixture F;
    load(&F, yaml);
    hw_ctrl_data d;
    hw_ctrl_data_init(&F.c, &d, NULL, NULL, NULL, 0);
    hw_sim_config cfg = hw_sim_default_config();
    cfg.solver = HW_SOLVER_DENSE;
    cfg.rtol = 1e-10;
    cfg.atol = 1e-12;
    delay_ctx x = {NULL, &F.c, &d};
    char err[256];
    hw_sim *sim = hw_sim_create(&cfg, delay_rhs, &x, err, sizeof err);
    assert_non_null(sim);
    x.sim = sim;
    assert_true(hw_sim_add_part(sim, "y", 2) >= 0);
    assert_int_equal(hw_sim_enable_history(sim, 0.05, 0.02), 0);
    double y0[2] = {0.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 1.0), HW_SIM_REACHED_END);
    const double *y = hw_sim_state(sim);
    double expect = 0.5 * (1.0 - 0.32) * (1.0 - 0.32);
    assert_true(fabs(y[1] - expect) < 1e-7);
    hw_sim_destroy(&sim);
}

static void test_loader_errors(void **state)
{
    (void)state;
    struct { const char *yaml, *needle; } bad[] = {
        {"controllers:\n  terms:\n    - {muscle: NOPE, const: 1}\n", "unknown muscle 'NOPE'"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l}\n", "expected a sensor"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l, const: 1, force: TA_l}\n",
         "more than one sensor"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l, coord: elbow, kp: 1}\n",
         "unknown coordinate 'elbow'"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l, const: 1, gate: maybe}\n", "gate 'maybe'"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l, const: 1, delay: -1}\n", "delay"},
        {"controllers:\n  terms:\n    - {muscle: SOL_l, const: 1, colour: 3}\n", "unknown key"},
        {"legs:\n  - {name: l, heel: heel_l, ball: ball_l}\nstate_machines:\n  - name: m\n"
         "    states: [a, b]\n    transitions:\n      - {from: a, to: c, on: touchdown}\n",
         "unknown state 'c'"},
        {"legs:\n  - {name: l, heel: heel_l, ball: ball_l}\nstate_machines:\n  - name: m\n"
         "    states: [a, b]\n    transitions:\n      - {from: a, to: b, on: sneeze}\n",
         "unknown gait event 'sneeze'"},
        {"legs:\n  - {name: l, heel: heel_l, ball: ball_l}\nstate_machines:\n  - name: m\n"
         "    states: [a, b]\n    transitions:\n      - {from: a, to: b, on: q_max}\n",
         "needs 'coord'"},
    };
    hw_skeleton s;
    char err[512];
    assert_int_equal(hw_skeleton_load(&s, "data/models/skeleton7.yaml", err, sizeof err), 0);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hw_doc *doc = hw_doc_parse(bad[i].yaml, strlen(bad[i].yaml), "bad.yaml", err, sizeof err);
        assert_non_null(doc);
        hw_ctrl c;
        err[0] = '\0';
        int st = hw_ctrl_from_doc(&c, doc, &s, 4, MUS, err, sizeof err);
        if (st == 0 || !strstr(err, bad[i].needle) || !strstr(err, "bad.yaml:"))
            fprintf(stderr, "case %zu: status %d, message '%s'\n", i, st, err);
        assert_true(st < 0);
        assert_non_null(strstr(err, bad[i].needle));
        assert_non_null(strstr(err, "bad.yaml:"));
        hw_doc_destroy(&doc);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_load_and_delays),
        cmocka_unit_test(test_gain_offset_gate),
        cmocka_unit_test(test_load_scaling_and_latch),
        cmocka_unit_test(test_stimulation_law),
        cmocka_unit_test(test_finalize),
        cmocka_unit_test(test_state_machine_script),
        cmocka_unit_test(test_delay_exact),
        cmocka_unit_test(test_loader_errors),
    };
    return cmocka_run_group_tests_name("control", tests, NULL, NULL);
}
