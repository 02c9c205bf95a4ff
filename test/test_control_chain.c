/* control/: the primitives the Endo 2012 walker needs — the gated reflex form of Eq. 3.5
 * (G·x·u(x − x0)) with a negated sensor, ideal joint-torque targets, machines chained by state entry
 * ("entered"), guarded transitions on the current coordinate, named transition references set as
 * parameters (their roots follow), and the entry actions of the initial states. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control/control.h"

static const char *const MUS[] = {"AP_l", "HF_l", "AP_r", "HF_r"};

/* A knee machine as Endo's (Fig. 3-4), with the sub-state that arms the θ_k crossing after the
 * maximum swing flexion, and a hip machine whose swing reference switches when the knee machine
 * reaches maximum swing extension.  Knee flexion = −q_knee in skeleton7.yaml. */
static const char YAML[] =
    "legs:\n"
    "  - {name: l, contra: r, heel: heel_l, ball: ball_l}\n"
    "  - {name: r, contra: l, heel: heel_r, ball: ball_r}\n"
    "state_machines:\n"
    "  - name: knee\n"
    "    states: [ext, stance_ext, stance_flex, swing_flex, swing_armed, swing_ret]\n"
    "    initial: {l: stance_flex, r: swing_ret}\n"
    "    transitions:\n"
    "      - {from: swing_ret, to: ext, on: q_max, coord: knee_$leg}\n"
    "      - {from: ext, to: stance_ext, on: touchdown}\n"
    "      - {from: stance_ext, to: stance_flex, on: q_min, coord: knee_$leg}\n"
    "      - {from: stance_flex, to: swing_flex, on: liftoff}\n"
    "      - {from: swing_flex, to: swing_armed, on: q_min, coord: knee_$leg}\n"
    "      - {name: theta_k, from: swing_armed, to: swing_ret, on: entered, state: swing_armed,\n"
    "         coord: knee_$leg, ref_deg: -35, guard: above}\n"
    "      - {name: theta_k, from: swing_armed, to: swing_ret, on: q_up, coord: knee_$leg,\n"
    "         ref_deg: -35}\n"
    "    entry:\n"
    "      - {state: stance_flex, engage: akp_$leg}\n"
    "      - {state: swing_ret, engage: khp_$leg}\n"
    "      - {state: swing_ret, engage: kf_$leg}\n"
    "  - name: hip\n"
    "    states: [stance, swing1, swing2]\n"
    "    initial: {l: stance, r: swing1}\n"
    "    transitions:\n"
    "      - {from: any, to: stance, on: flat_foot}\n"
    "      - {from: stance, to: swing1, on: liftoff}\n"
    "      - {from: swing1, to: swing2, on: entered, machine: knee, state: ext}\n"
    "controllers:\n"
    "  terms:\n"
    "    - {name: ap_f, muscle: AP_$leg, form: gated, force: AP_$leg, kp: 1.5, x0: 0.1}\n"
    "    - {name: ap_v, muscle: AP_$leg, form: gated, velocity: AP_$leg, negate: 1, kp: 0.5}\n"
    "    - {name: hf_ref1, muscle: HF_$leg, machine: hip, states: [swing1], body: thigh_$leg,\n"
    "       kp: -2, x0_deg: 25, gate: pos}\n"
    "    - {name: hf_ref2, muscle: HF_$leg, machine: hip, states: [swing2], body: thigh_$leg,\n"
    "       kp: -2, x0_deg: 15, gate: pos}\n"
    "    - {name: ankle_pd, torque: ankle_$leg, coord: ankle_$leg, kp: -5, kd: -0.3, x0: 0.0}\n";

typedef struct fixture {
    hw_skeleton s;
    hw_ctrl c;
    hw_ctrl_data d;
    double q[HW_MAX_Q], qd[HW_MAX_Q], ang[HW_MAX_BODIES], om[HW_MAX_BODIES], py[HW_MAX_POINTS];
    double f[4], l[4], v[4], load[2];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    hw_ctrl_record log[64];
} fixture;

static fixture F;

static int load_yaml(const char *yaml, char *err, size_t n)
{
    memset(&F, 0, sizeof F);
    assert_int_equal(hw_skeleton_load(&F.s, "data/models/skeleton7.yaml", err, n), 0);
    hw_doc *doc = hw_doc_parse(yaml, strlen(yaml), "chain.yaml", err, n);
    assert_non_null(doc);
    int st = hw_ctrl_from_doc(&F.c, doc, &F.s, 4, MUS, err, n);
    hw_doc_destroy(&doc);
    for (int i = 0; i < HW_CTRL_MAX_DELAYS; i++)
        F.io[i] = (hw_ctrl_io){F.q, F.qd, F.ang, F.om, F.py, F.f, F.l, F.v, F.load};
    for (int i = 0; i < F.s.np; i++)
        F.py[i] = 0.1;
    return st;
}

static void load(void)
{
    char err[512] = "";
    int st = load_yaml(YAML, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
}

static int q_of(const char *name)
{
    int i = hw_skeleton_q_index(&F.s, name);
    assert_true(i >= 0);
    return i;
}

static int state_of(const char *machine, int leg)
{
    int m = hw_ctrl_machine_index(&F.c, machine);
    assert_true(m >= 0);
    return F.d.state[m][leg];
}

static int state_index(const char *machine, const char *state)
{
    int m = hw_ctrl_machine_index(&F.c, machine);
    int s = hw_ctrl_state_index(&F.c, m, state);
    assert_true(s >= 0);
    return s;
}

/* Eq. 3.5's gated form: the raw signal times its gain above the threshold, nothing below; the
 * negated velocity sensor switches on while the CE shortens (v < 0); the torque target is the PD
 * value unclamped and is not a stimulation. */
static void test_gated_form_and_torque(void **state)
{
    (void)state;
    load();
    assert_int_equal(F.c.ntorques, 2);
    assert_int_equal(F.c.torque_q[0], q_of("ankle_l"));
    hw_ctrl_data_init(&F.c, &F.d, &F.io[0], F.io, F.log, 64);
    double S[8];
    F.f[0] = 0.3;   /* above F0 = 0.1: 1.5 × 0.3, not 1.5 × (0.3 − 0.1) */
    F.v[0] = -0.2;  /* shortening: the negated sensor reads +0.2 > 0 */
    F.q[q_of("ankle_l")] = 0.1;
    F.qd[q_of("ankle_l")] = 2.0;
    hw_ctrl_stimulation(&F.c, &F.d, F.io, S);
    assert_true(fabs(S[0] - (1.5 * 0.3 + 0.5 * 0.2)) < 1e-15);
    /* ideal torque −5·0.1 − 0.3·2 = −1.1 N·m, far below s_min: not clamped */
    assert_true(fabs(S[4 + 0] - (-1.1)) < 1e-15);
    F.f[0] = 0.1;   /* at the threshold: off (u(0) = 0) */
    F.v[0] = 0.2;   /* lengthening: off */
    hw_ctrl_stimulation(&F.c, &F.d, F.io, S);
    assert_true(S[0] == F.c.s_min);
    /* a gain changed through the term is seen after hw_ctrl_finalize (the evaluation form) */
    for (int i = 0; i < F.c.nterms; i++)
        if (strcmp(F.c.term[i].name, "ap_f") == 0)
            F.c.term[i].kp = 3.0;
    char err[256] = "";
    assert_int_equal(hw_ctrl_finalize(&F.c, err, sizeof err), 0);
    F.f[0] = 0.3;
    hw_ctrl_stimulation(&F.c, &F.d, F.io, S);
    assert_true(fabs(S[0] - 3.0 * 0.3) < 1e-15);
}

/* The initial states' entry actions are queued at t = 0: left knee stance_flex engages akp_l,
 * right knee swing_ret engages khp_r and kf_r. */
static void test_initial_entry_actions(void **state)
{
    (void)state;
    load();
    hw_ctrl_data_init(&F.c, &F.d, &F.io[0], F.io, F.log, 64);
    assert_int_equal(F.d.npending, 3);
    assert_string_equal(F.d.pending[0].name, "akp_$leg");
    assert_int_equal(F.d.pending_leg[0], 0);
    assert_string_equal(F.d.pending[1].name, "khp_$leg");
    assert_int_equal(F.d.pending_leg[1], 1);
    assert_string_equal(F.d.pending[2].name, "kf_$leg");
    assert_true(F.d.pending[2].engage);
}

/* A scripted swing of the right leg: max swing extension (knee q max) takes the knee machine to
 * ext and, chained, the hip machine from swing1 to swing2 in the same handler call; the swing
 * reference of the hip flexor changes with it. */
static void test_entered_chains_machines(void **state)
{
    (void)state;
    load();
    hw_ctrl_data_init(&F.c, &F.d, &F.io[0], F.io, F.log, 64);
    const int kr = q_of("knee_r");
    const int thigh_r = hw_skeleton_body_index(&F.s, "thigh_r");
    F.ang[thigh_r] = 20.0 * HW_DEG;
    double S[8];
    hw_ctrl_stimulation(&F.c, &F.d, F.io, S);
    const double s_ref1 = S[3]; /* −2·(20° − 25°) > 0 */
    assert_true(fabs(s_ref1 - (-2.0 * (20.0 - 25.0) * HW_DEG)) < 1e-12);
    F.d.npending = 0;
    int made = hw_ctrl_fire(&F.c, &F.d, 1.0, 1, HW_EV_Q_MAX, kr, F.io);
    assert_int_equal(made, 2);
    assert_int_equal(state_of("knee", 1), state_index("knee", "ext"));
    assert_int_equal(state_of("hip", 1), state_index("hip", "swing2"));
    /* logged in order: knee first, then the hip by the entered event */
    assert_int_equal(F.d.nlog, 2);
    assert_int_equal(F.d.log[1].event, HW_EV_ENTERED);
    assert_int_equal(F.d.log[1].machine, hw_ctrl_machine_index(&F.c, "hip"));
    hw_ctrl_stimulation(&F.c, &F.d, F.io, S);
    assert_true(S[3] == F.c.s_min); /* 20° is above the second reference 15°: gate pos gives 0 */
    /* the left leg's machines did not move */
    assert_int_equal(state_of("knee", 0), state_index("knee", "stance_flex"));
    assert_int_equal(state_of("hip", 0), state_index("hip", "stance"));
}

/* The θ_k transition: armed at the maximum swing flexion; if the knee is already below θ_k
 * (flexion < 35°, q > −35°) the guarded entered-transition fires at once, otherwise the q_up
 * crossing fires it later.  Then the named reference is a parameter: its root moves with it. */
static void test_guard_and_named_ref(void **state)
{
    (void)state;
    load();
    const int kl = q_of("knee_l");
    for (int pass = 0; pass < 2; pass++) {
        hw_ctrl_data_init(&F.c, &F.d, &F.io[0], F.io, F.log, 64);
        /* left leg: stance_flex → swing_flex at lift-off */
        F.py[F.c.leg[0].heel] = F.py[F.c.leg[0].ball] = 0.1;
        F.d.down[0][0] = F.d.down[0][1] = 1;
        int fired[HW_CTRL_MAX_ROOTS] = {0};
        for (int r = 0; r < F.c.nroots; r++)
            if (F.c.root[r].kind == 0 && F.c.root[r].leg == 0)
                fired[r] = 1;
        hw_ctrl_handle(&F.c, &F.d, 0.5, fired, F.io);
        assert_int_equal(state_of("knee", 0), state_index("knee", "swing_flex"));
        /* max swing flexion at 60° (pass 0: not yet below θ_k) or 30° (pass 1: already below) */
        F.q[kl] = (pass == 0 ? -60.0 : -30.0) * HW_DEG;
        hw_ctrl_fire(&F.c, &F.d, 0.7, 0, HW_EV_Q_MIN, kl, F.io);
        if (pass == 0) {
            assert_int_equal(state_of("knee", 0), state_index("knee", "swing_armed"));
            F.q[kl] = -34.0 * HW_DEG;
            int made = hw_ctrl_fire_ref(&F.c, &F.d, 0.8, 0, HW_EV_Q_UP, kl, -35.0 * HW_DEG, F.io);
            assert_int_equal(made, 1);
        }
        assert_int_equal(state_of("knee", 0), state_index("knee", "swing_ret"));
    }
    /* the named reference as a parameter: both transitions and the q_up roots follow */
    assert_int_equal(hw_ctrl_set_trans_ref(&F.c, "theta_k", -40.0 * HW_DEG), 2 * 1);
    int nroot = 0;
    for (int r = 0; r < F.c.nroots; r++)
        if (F.c.root[r].kind == 2) {
            assert_true(F.c.root[r].ref == -40.0 * HW_DEG);
            nroot++;
        }
    assert_int_equal(nroot, 2); /* one per leg */
    assert_int_equal(hw_ctrl_set_trans_ref(&F.c, "no_such", 0.0), 0);
}

/* A guard on an extremum transition (q_min with guard: below): an extremum on the wrong side of
 * the reference is ignored and the machine waits for the next one.  The Endo walker's heel-strike
 * transient makes a real knee-flexion maximum of a few hundredths of a degree 1-3 ms after
 * touchdown; such a guard keeps it from standing for the loading-response peak. */
static const char YAML_QMIN_GUARD[] =
    "legs:\n"
    "  - {name: l, contra: r, heel: heel_l, ball: ball_l}\n"
    "  - {name: r, contra: l, heel: heel_r, ball: ball_r}\n"
    "state_machines:\n"
    "  - name: knee\n"
    "    states: [k1, k2]\n"
    "    initial: {l: k1, r: k1}\n"
    "    transitions:\n"
    "      - {from: k1, to: k2, on: q_min, coord: knee_$leg, ref_deg: -20, guard: below}\n"
    "      - {from: k2, to: k1, on: touchdown}\n";

static void test_guard_on_extremum(void **state)
{
    (void)state;
    char err[512] = "";
    int st = load_yaml(YAML_QMIN_GUARD, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    hw_ctrl_data_init(&F.c, &F.d, &F.io[0], F.io, F.log, 64);
    const int kl = q_of("knee_l"), k1 = state_index("knee", "k1"), k2 = state_index("knee", "k2");
    /* the impact's flexion maximum at 16° (q = −16°): above the reference, not taken */
    F.q[kl] = -16.0 * HW_DEG;
    assert_int_equal(hw_ctrl_fire(&F.c, &F.d, 0.002, 0, HW_EV_Q_MIN, kl, F.io), 0);
    assert_int_equal(state_of("knee", 0), k1);
    /* the loading-response peak at 38°: taken, at its time */
    F.q[kl] = -38.0 * HW_DEG;
    assert_int_equal(hw_ctrl_fire(&F.c, &F.d, 0.180, 0, HW_EV_Q_MIN, kl, F.io), 1);
    assert_int_equal(state_of("knee", 0), k2);
    assert_int_equal(F.d.nlog, 1);
    assert_true(F.log[0].t == 0.180);
    /* the other leg's machine is untouched */
    assert_int_equal(state_of("knee", 1), k1);
}

static void expect_error(const char *yaml, const char *needle)
{
    char err[512] = "";
    int st = load_yaml(yaml, err, sizeof err);
    if (st == 0 || !strstr(err, needle) || !strstr(err, "chain.yaml:"))
        fail_msg("expected an error with '%s' and file:line, got %d '%s'", needle, st, err);
}

static void test_loader_errors(void **state)
{
    (void)state;
    static const char head[] =
        "legs:\n"
        "  - {name: l, contra: r, heel: heel_l, ball: ball_l}\n"
        "  - {name: r, contra: l, heel: heel_r, ball: ball_r}\n";
    char y[2048];
    snprintf(y, sizeof y, "%scontrollers:\n  terms:\n    - {const: 1}\n", head);
    expect_error(y, "exactly one target");
    snprintf(y, sizeof y, "%scontrollers:\n  terms:\n    - {muscle: AP_$leg, torque: ankle_$leg, "
             "const: 1}\n", head);
    expect_error(y, "exactly one target");
    snprintf(y, sizeof y, "%scontrollers:\n  terms:\n    - {torque: elbow_$leg, const: 1}\n", head);
    expect_error(y, "unknown joint 'elbow_l'");
    snprintf(y, sizeof y, "%scontrollers:\n  terms:\n    - {muscle: AP_$leg, form: gated, "
             "force: AP_$leg, kd: 1}\n", head);
    expect_error(y, "gated term has no 'kd'");
    snprintf(y, sizeof y, "%scontrollers:\n  terms:\n    - {muscle: AP_$leg, form: hill, "
             "force: AP_$leg}\n", head);
    expect_error(y, "form 'hill'");
    snprintf(y, sizeof y, "%sstate_machines:\n  - name: a\n    states: [x, y]\n    transitions:\n"
             "      - {from: x, to: y, on: entered, machine: b, state: y}\n", head);
    expect_error(y, "unknown state machine 'b'");
    snprintf(y, sizeof y, "%sstate_machines:\n  - name: a\n    states: [x, y]\n    transitions:\n"
             "      - {from: x, to: y, on: entered}\n", head);
    expect_error(y, "needs 'state'");
    snprintf(y, sizeof y, "%sstate_machines:\n  - name: a\n    states: [x, y]\n    transitions:\n"
             "      - {from: x, to: y, on: touchdown, guard: above}\n", head);
    expect_error(y, "needs 'coord'");
    snprintf(y, sizeof y, "%sstate_machines:\n  - name: a\n    states: [x, y]\n    transitions:\n"
             "      - {from: x, to: y, on: touchdown, coord: knee_$leg, guard: sideways}\n", head);
    expect_error(y, "guard 'sideways'");
    snprintf(y, sizeof y, "%sstate_machines:\n  - name: a\n    states: [x, y]\n    transitions:\n"
             "      - {from: x, to: y, on: touchdown, state: x}\n", head);
    expect_error(y, "belong to transitions on 'entered'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gated_form_and_torque),
        cmocka_unit_test(test_initial_entry_actions),
        cmocka_unit_test(test_entered_chains_machines),
        cmocka_unit_test(test_guard_and_named_ref),
        cmocka_unit_test(test_guard_on_extremum),
        cmocka_unit_test(test_loader_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
