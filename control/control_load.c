/* hillwalk — reading `legs:`, `state_machines:` and `controllers:` of a model document.
 *
 *   legs:
 *     - {name: l, contra: r, heel: heel_l, ball: ball_l}
 *   state_machines:
 *     - name: leg
 *       per_leg: 1
 *       states: [swing, stance, ds]
 *       initial: {l: stance, r: swing}      # or one state name for every copy
 *       transitions:
 *         - {from: swing, to: stance, on: touchdown}          # from: any = every state
 *         - {from: a, to: b, on: q_max, coord: knee_$leg}    # q_max/q_min/q_up/q_down need coord
 *         - {from: a, to: b, on: q_up, coord: knee_$leg, ref: -0.3}   # ref in rad (or ref_deg)
 *         - {from: a, to: b, on: entered, machine: knee, state: s1}   # another machine (listed
 *                                   # earlier, same leg copy) or this one entered state s1
 *         - {from: a, to: b, on: entered, state: a, coord: knee_$leg, ref: -0.6, guard: above}
 *                                   # guard: fires only if q(coord) > ref (below: < ref) now
 *         - {name: theta_k, ...}    # a named transition: parameter files set its ref
 *                                   # (state_machines.<machine>.transitions.theta_k.ref)
 *       entry:
 *         - {state: stance, engage: clutch_$leg}              # or disengage: name
 *   controllers:
 *     s_min: 0.01
 *     s_max: 1
 *     terms:
 *       - {muscle: SOL_$leg, machine: leg, states: [stance, ds], force: SOL_$leg, kp: 1.2,
 *          delay: 0.020}
 *
 * A term may have a `name` (parameter files set its fields on every leg copy).  Its target is
 * `muscle: NAME` (a stimulation, clamped to [s_min, s_max]) or `torque: JOINT` (an ideal joint
 * torque in N·m on the joint's generalised coordinate, unclamped, metabolically free).
 * `form: gated` makes the term gain·kp·x·u(x − x0) (Endo Eq. 3.5) instead of the PD form;
 * `negate: 1` reads the sensor as −x (e.g. a shortening-positive CE velocity).
 * A term's sensor is one of const: value | force: muscle | length: muscle | velocity: muscle |
 * coord: joint name (or x, y, theta) | body: name | load: 1.  Term keys: gain (1), kp (1), kd (0),
 * x0 (0; or x0_deg), gate: none|pos|neg, vgate: pos|neg, scale: load, latch: 1, delay (s, 0).
 * A term, transition or leg-copied machine whose names contain "$leg" is instantiated for every
 * leg with $leg replaced by the leg's name; `leg: NAME` on such a term or on an entry action of a
 * per-leg machine keeps that leg's copy only (an amputee's intact leg, whose other leg's units a
 * prosthesis replaces). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control/control.h"

/* Replace "$leg" in src by leg into dst. */
static void subst(char *dst, size_t n, const char *src, const char *leg)
{
    size_t o = 0;
    for (const char *p = src; *p && o + 1 < n;) {
        if (strncmp(p, "$leg", 4) == 0) {
            for (const char *q = leg; *q && o + 1 < n; q++)
                dst[o++] = *q;
            p += 4;
        } else {
            dst[o++] = *p++;
        }
    }
    dst[o] = '\0';
}

static int has_leg(const char *s) { return s && strstr(s, "$leg") != NULL; }

/* The optional `leg: NAME` of an entry action or a term: 0 if absent, else 1 + the leg's index. */
static int leg_only(const hw_ctrl *c, const hw_node *N, int *leg1, char *err, size_t n)
{
    const char *nm = NULL;
    int st = hw_node_string_opt(N, "leg", &nm, err, n);
    *leg1 = 0;
    if (st || !nm)
        return st;
    for (int l = 0; l < c->nlegs; l++)
        if (strcmp(c->leg[l].name, nm) == 0) {
            *leg1 = l + 1;
            return 0;
        }
    return hw_node_errorf(hw_node_get(N, "leg"), err, n, HW_ERR_NOTFOUND,
                          "leg: unknown leg '%s' (expected a name from 'legs:')", nm);
}

static int find_leg(const hw_ctrl *c, const char *name)
{
    for (int i = 0; i < c->nlegs; i++)
        if (strcmp(c->leg[i].name, name) == 0)
            return i;
    return -1;
}

static int parse_event(const char *s, hw_gait_event *e)
{
    for (int i = 0; i < HW_EV_COUNT; i++)
        if (strcmp(s, hw_gait_event_name((hw_gait_event)i)) == 0) {
            *e = (hw_gait_event)i;
            return 0;
        }
    return -1;
}

static int add_root_new(hw_ctrl *c, int kind, int index, int leg, double ref)
{
    if (c->nroots >= HW_CTRL_MAX_ROOTS)
        return HW_ERR_LIMIT;
    c->root[c->nroots] = (hw_ctrl_root){kind, index, leg, ref};
    return c->nroots++;
}

static int add_root(hw_ctrl *c, int kind, int index, int leg, double ref)
{
    for (int i = 0; i < c->nroots; i++) {
        const hw_ctrl_root *r = &c->root[i];
        if (r->kind == kind && r->index == index && r->leg == leg && (kind != 2 || r->ref == ref))
            return i;
    }
    if (c->nroots >= HW_CTRL_MAX_ROOTS)
        return HW_ERR_LIMIT;
    c->root[c->nroots] = (hw_ctrl_root){kind, index, leg, ref};
    return c->nroots++;
}

/* Coordinate index of a joint name or "x"/"y"/"theta". */
static int coord_index(const hw_skeleton *s, const char *name)
{
    return hw_skeleton_q_index(s, name);
}

static int read_legs(hw_ctrl *c, const hw_node *legs, const hw_skeleton *s, char *err, size_t n)
{
    int st = hw_node_expect(legs, HW_NODE_SEQ, "legs", err, n);
    if (st)
        return st;
    if (hw_node_size(legs) < 1 || hw_node_size(legs) > HW_CTRL_MAX_LEGS)
        return hw_node_errorf(legs, err, n, HW_ERR_INVALID, "legs: expected 1 or %d entries",
                              HW_CTRL_MAX_LEGS);
    static const char *const keys[] = {"name", "contra", "heel", "ball", NULL};
    c->nlegs = hw_node_size(legs);
    for (int i = 0; i < c->nlegs; i++) {
        const hw_node *L = hw_node_at(legs, i);
        if ((st = hw_node_expect(L, HW_NODE_MAP, "legs entry", err, n)) ||
            (st = hw_node_check_keys(L, keys, "legs entry", err, n)))
            return st;
        const char *name = NULL;
        if ((st = hw_node_string(L, "name", &name, err, n)))
            return st;
        snprintf(c->leg[i].name, sizeof c->leg[i].name, "%s", name);
        if ((st = hw_skeleton_point_ref(s, L, "heel", &c->leg[i].heel, err, n)) ||
            (st = hw_skeleton_point_ref(s, L, "ball", &c->leg[i].ball, err, n)))
            return st;
    }
    for (int i = 0; i < c->nlegs; i++) {
        const hw_node *L = hw_node_at(legs, i);
        const char *contra = NULL;
        c->leg[i].contra = -1;
        if ((st = hw_node_string_opt(L, "contra", &contra, err, n)))
            return st;
        if (contra && (c->leg[i].contra = find_leg(c, contra)) < 0)
            return hw_node_errorf(L, err, n, HW_ERR_NOTFOUND, "unknown contra leg '%s'", contra);
    }
    for (int i = 0; i < c->nlegs; i++) {
        int r;
        if ((r = add_root(c, 0, c->leg[i].heel, i, 0.0)) < 0 ||
            (r = add_root(c, 0, c->leg[i].ball, i, 0.0)) < 0)
            return hw_errorf(err, n, r, "too many event roots");
    }
    return 0;
}

static int state_of(const hw_ctrl_machine *M, const hw_node *at, const char *name, int any_ok,
                    int *out, char *err, size_t n)
{
    if (any_ok && strcmp(name, "any") == 0) {
        *out = -1;
        return 0;
    }
    for (int i = 0; i < M->nstates; i++)
        if (strcmp(M->state[i], name) == 0) {
            *out = i;
            return 0;
        }
    return hw_node_errorf(at, err, n, HW_ERR_NOTFOUND, "unknown state '%s' of machine '%s'", name,
                          M->name);
}

static int read_machine(hw_ctrl *c, const hw_node *mn, const hw_skeleton *s, char *err, size_t n)
{
    static const char *const keys[] = {"name", "per_leg", "states", "initial", "transitions",
                                       "entry", NULL};
    static const char *const tkeys[] = {"name", "from", "to", "on", "coord", "ref", "ref_deg",
                                        "machine", "state", "guard", NULL};
    static const char *const ekeys[] = {"state", "engage", "disengage", "leg", NULL};
    int st;
    if ((st = hw_node_expect(mn, HW_NODE_MAP, "state machine", err, n)) ||
        (st = hw_node_check_keys(mn, keys, "state machine", err, n)))
        return st;
    if (c->nmachines >= HW_CTRL_MAX_MACHINES)
        return hw_node_errorf(mn, err, n, HW_ERR_LIMIT, "too many state machines (max %d)",
                              HW_CTRL_MAX_MACHINES);
    hw_ctrl_machine *M = &c->machine[c->nmachines];
    memset(M, 0, sizeof *M);
    const char *name = NULL;
    if ((st = hw_node_string(mn, "name", &name, err, n)))
        return st;
    snprintf(M->name, sizeof M->name, "%s", name);
    M->per_leg = 1;
    if ((st = hw_node_int_opt(mn, "per_leg", &M->per_leg, err, n)))
        return st;
    const hw_node *states = hw_node_get(mn, "states");
    if (!states)
        return hw_node_errorf(mn, err, n, HW_ERR_PARSE, "state machine '%s': missing 'states'", name);
    if ((st = hw_node_expect(states, HW_NODE_SEQ, "states", err, n)))
        return st;
    M->nstates = hw_node_size(states);
    if (M->nstates < 1 || M->nstates > HW_CTRL_MAX_STATES)
        return hw_node_errorf(states, err, n, HW_ERR_LIMIT, "states: expected 1..%d names",
                              HW_CTRL_MAX_STATES);
    for (int i = 0; i < M->nstates; i++) {
        const char *sn = hw_node_scalar(hw_node_at(states, i));
        if (!sn)
            return hw_node_errorf(states, err, n, HW_ERR_PARSE, "states: expected names");
        snprintf(M->state[i], sizeof M->state[i], "%s", sn);
    }
    /* initial */
    const hw_node *init = hw_node_get(mn, "initial");
    for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
        M->initial[l] = 0;
    if (init && hw_node_kind_of(init) == HW_NODE_SCALAR) {
        int k = 0;
        if ((st = state_of(M, init, hw_node_scalar(init), 0, &k, err, n)))
            return st;
        for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
            M->initial[l] = k;
    } else if (init) {
        if ((st = hw_node_expect(init, HW_NODE_MAP, "initial", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(init); i++) {
            int l = find_leg(c, hw_node_key_at(init, i));
            const char *sn = hw_node_scalar(hw_node_at(init, i));
            if (l < 0 || !sn)
                return hw_node_errorf(init, err, n, HW_ERR_NOTFOUND,
                                      "initial: expected leg: state entries");
            if ((st = state_of(M, init, sn, 0, &M->initial[l], err, n)))
                return st;
        }
    }
    /* transitions */
    const hw_node *tr = hw_node_get(mn, "transitions");
    if (tr) {
        if ((st = hw_node_expect(tr, HW_NODE_SEQ, "transitions", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(tr); i++) {
            const hw_node *T = hw_node_at(tr, i);
            if ((st = hw_node_expect(T, HW_NODE_MAP, "transition", err, n)) ||
                (st = hw_node_check_keys(T, tkeys, "transition", err, n)))
                return st;
            if (M->ntrans >= HW_CTRL_MAX_TRANS)
                return hw_node_errorf(T, err, n, HW_ERR_LIMIT, "too many transitions");
            hw_ctrl_trans *t = &M->trans[M->ntrans];
            memset(t, 0, sizeof *t);
            const char *from = NULL, *to = NULL, *on = NULL, *coord = NULL, *tname = NULL,
                       *srcm = NULL, *srcs = NULL, *guard = NULL;
            if ((st = hw_node_string_opt(T, "name", &tname, err, n)) ||
                (st = hw_node_string(T, "from", &from, err, n)) ||
                (st = hw_node_string(T, "to", &to, err, n)) ||
                (st = hw_node_string(T, "on", &on, err, n)) ||
                (st = hw_node_string_opt(T, "coord", &coord, err, n)) ||
                (st = hw_node_string_opt(T, "machine", &srcm, err, n)) ||
                (st = hw_node_string_opt(T, "state", &srcs, err, n)) ||
                (st = hw_node_string_opt(T, "guard", &guard, err, n)))
                return st;
            if (tname)
                snprintf(t->name, sizeof t->name, "%s", tname);
            if ((st = state_of(M, T, from, 1, &t->from, err, n)) ||
                (st = state_of(M, T, to, 0, &t->to, err, n)))
                return st;
            if (parse_event(on, &t->event))
                return hw_node_errorf(T, err, n, HW_ERR_INVALID,
                                      "unknown gait event '%s' (expected touchdown, liftoff, "
                                      "flat_foot, heel_strike, ball_off, contra_touchdown, q_max, "
                                      "q_min, q_up, q_down, entered, ...)",
                                      on);
            t->ref = 0.0;
            if ((st = hw_node_angle_opt(T, "ref", &t->ref, err, n)))
                return st;
            for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
                t->coord[l] = t->root[l] = -1;
            t->src_machine = t->src_state = -1;
            if (t->event == HW_EV_ENTERED) {
                /* the source machine is this one or an earlier one (a later one is not read yet) */
                if (!srcs)
                    return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                                          "transition on 'entered' needs 'state' (and 'machine' "
                                          "if it is another machine's)");
                const hw_ctrl_machine *S = M;
                t->src_machine = c->nmachines;
                if (srcm && strcmp(srcm, M->name) != 0) {
                    t->src_machine = hw_ctrl_machine_index(c, srcm);
                    if (t->src_machine < 0)
                        return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND,
                                              "unknown state machine '%s' (expected this machine "
                                              "or one listed before it)",
                                              srcm);
                    S = &c->machine[t->src_machine];
                    if (S->per_leg != M->per_leg)
                        return hw_node_errorf(T, err, n, HW_ERR_INVALID,
                                              "machine '%s' and '%s': an 'entered' transition "
                                              "links machines that are both per leg or both global",
                                              srcm, M->name);
                }
                if ((st = state_of(S, T, srcs, 0, &t->src_state, err, n)))
                    return st;
            } else if (srcm || srcs) {
                return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                                      "'machine' and 'state' belong to transitions on 'entered'");
            }
            if (guard) {
                if (strcmp(guard, "above") == 0)
                    t->guard = 1;
                else if (strcmp(guard, "below") == 0)
                    t->guard = -1;
                else
                    return hw_node_errorf(T, err, n, HW_ERR_INVALID,
                                          "guard '%s' (expected above or below: coord vs ref)",
                                          guard);
                if (hw_ctrl_add_delay(c, 0.0) < 0) /* the guard reads the current state */
                    return hw_node_errorf(T, err, n, HW_ERR_LIMIT,
                                          "too many distinct delays (max %d)", HW_CTRL_MAX_DELAYS);
            }
            const int crossing = t->event >= HW_EV_Q_MAX && t->event <= HW_EV_Q_DOWN;
            if ((crossing || t->guard) && !coord)
                return hw_node_errorf(T, err, n, HW_ERR_PARSE, "transition on '%s'%s needs 'coord'",
                                      on, t->guard ? " with a guard" : "");
            if (coord) {
                int ncopy = M->per_leg ? c->nlegs : 1;
                for (int l = 0; l < ncopy; l++) {
                    char nm[2 * HW_NAME_MAX];
                    subst(nm, sizeof nm, coord, c->leg[l].name);
                    int qi = coord_index(s, nm);
                    if (qi < 0)
                        return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND,
                                              "unknown coordinate '%s' (expected a joint name, x, "
                                              "y or theta)",
                                              nm);
                    t->coord[l] = qi;
                    if (!crossing)
                        continue;
                    int kind = (t->event == HW_EV_Q_MAX || t->event == HW_EV_Q_MIN) ? 1 : 2;
                    /* a named crossing's reference is a parameter (hw_ctrl_set_trans_ref moves
                     * its roots), so it gets roots of its own */
                    int r = kind == 2 && t->name[0] ? add_root_new(c, kind, qi, M->per_leg ? l : 0, t->ref)
                                                    : add_root(c, kind, qi, M->per_leg ? l : 0,
                                                               kind == 2 ? t->ref : 0.0);
                    if (r < 0)
                        return hw_node_errorf(T, err, n, r, "too many event roots");
                    if (kind == 2)
                        t->root[l] = r;
                }
            }
            M->ntrans++;
        }
    }
    /* entry actions */
    const hw_node *en = hw_node_get(mn, "entry");
    if (en) {
        if ((st = hw_node_expect(en, HW_NODE_SEQ, "entry", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(en); i++) {
            const hw_node *E = hw_node_at(en, i);
            if ((st = hw_node_expect(E, HW_NODE_MAP, "entry action", err, n)) ||
                (st = hw_node_check_keys(E, ekeys, "entry action", err, n)))
                return st;
            const char *sn = NULL, *eng = NULL, *dis = NULL;
            int k = 0;
            if ((st = hw_node_string(E, "state", &sn, err, n)) ||
                (st = hw_node_string_opt(E, "engage", &eng, err, n)) ||
                (st = hw_node_string_opt(E, "disengage", &dis, err, n)) ||
                (st = state_of(M, E, sn, 0, &k, err, n)))
                return st;
            if (!eng == !dis)
                return hw_node_errorf(E, err, n, HW_ERR_PARSE,
                                      "entry action: expected exactly one of engage, disengage");
            if (M->nact[k] >= HW_CTRL_MAX_ACTIONS)
                return hw_node_errorf(E, err, n, HW_ERR_LIMIT, "too many entry actions");
            int leg1 = 0;
            if ((st = leg_only(c, E, &leg1, err, n)))
                return st;
            if (leg1 && !M->per_leg)
                return hw_node_errorf(E, err, n, HW_ERR_PARSE,
                                      "entry action: 'leg' needs a per-leg machine");
            hw_ctrl_action *a = &M->act[k][M->nact[k]++];
            a->engage = eng != NULL;
            a->leg1 = leg1;
            snprintf(a->name, sizeof a->name, "%s", eng ? eng : dis);
        }
    }
    c->nmachines++;
    return 0;
}

static int find_name(const char *const *names, int count, const char *name)
{
    for (int i = 0; i < count; i++)
        if (names[i] && strcmp(names[i], name) == 0)
            return i;
    return -1;
}

/* Index (into the stimulation output) of the ideal joint torque on joint `joint`, added if new. */
static int torque_target(hw_ctrl *c, const hw_node *T, const hw_skeleton *s, const char *joint,
                         int *out, char *err, size_t n)
{
    int qi = coord_index(s, joint);
    if (qi < 3)
        return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND,
                              "torque: unknown joint '%s' (expected a joint name)", joint);
    for (int k = 0; k < c->ntorques; k++)
        if (c->torque_q[k] == qi) {
            *out = c->nmuscles + k;
            return 0;
        }
    if (c->ntorques >= HW_CTRL_MAX_TORQUES || c->nmuscles + c->ntorques >= HW_CTRL_MAX_MUSCLES)
        return hw_node_errorf(T, err, n, HW_ERR_LIMIT, "too many torque targets (max %d)",
                              HW_CTRL_MAX_TORQUES);
    c->torque_q[c->ntorques] = qi;
    snprintf(c->torque_name[c->ntorques], HW_NAME_MAX, "%.*s", HW_NAME_MAX - 1, joint);
    *out = c->nmuscles + c->ntorques++;
    return 0;
}

static int read_term(hw_ctrl *c, const hw_node *T, const hw_skeleton *s, int nm,
                     const char *const *mnames, char *err, size_t n)
{
    static const char *const keys[] = {"name", "muscle", "torque", "machine", "states", "const",
                                       "force", "length", "velocity", "coord", "body", "load",
                                       "gain", "kp", "kd", "x0", "x0_deg", "gate", "vgate",
                                       "scale", "latch", "delay", "form", "negate", "leg", NULL};
    static const char *const sens_keys[] = {"const", "force", "length", "velocity", "coord",
                                            "body", "load"};
    int st;
    if ((st = hw_node_expect(T, HW_NODE_MAP, "controller term", err, n)) ||
        (st = hw_node_check_keys(T, keys, "controller term", err, n)))
        return st;
    const char *muscle = NULL, *torque = NULL, *machine = NULL, *tname = NULL;
    if ((st = hw_node_string_opt(T, "name", &tname, err, n)) ||
        (st = hw_node_string_opt(T, "muscle", &muscle, err, n)) ||
        (st = hw_node_string_opt(T, "torque", &torque, err, n)) ||
        (st = hw_node_string_opt(T, "machine", &machine, err, n)))
        return st;
    if (!muscle == !torque)
        return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                              "term: expected exactly one target, 'muscle: NAME' (a stimulation) or "
                              "'torque: JOINT' (an ideal joint torque)");
    const char *target = muscle ? muscle : torque;
    int which = -1;
    for (int k = 0; k < 7; k++)
        if (hw_node_get(T, sens_keys[k])) {
            if (which >= 0)
                return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                                      "term: more than one sensor (%s and %s)", sens_keys[which],
                                      sens_keys[k]);
            which = k;
        }
    if (which < 0)
        return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                              "term: expected a sensor (const, force, length, velocity, coord, "
                              "body or load)");
    const char *src = NULL;
    double cval = 0.0;
    if (which == 0) {
        if ((st = hw_node_double(T, "const", &cval, err, n)))
            return st;
    } else if (which != 6) {
        if ((st = hw_node_string(T, sens_keys[which], &src, err, n)))
            return st;
    }
    int per_leg = has_leg(target) || has_leg(src);
    int mi = -1;
    if (machine && (mi = hw_ctrl_machine_index(c, machine)) < 0)
        return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND, "unknown state machine '%s'", machine);
    unsigned mask = 0;
    const hw_node *states = hw_node_get(T, "states");
    if (states) {
        if (mi < 0)
            return hw_node_errorf(T, err, n, HW_ERR_PARSE, "term: 'states' needs 'machine'");
        if ((st = hw_node_expect(states, HW_NODE_SEQ, "states", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(states); i++) {
            const char *sn = hw_node_scalar(hw_node_at(states, i));
            int k = sn ? hw_ctrl_state_index(c, mi, sn) : -1;
            if (k < 0)
                return hw_node_errorf(states, err, n, HW_ERR_NOTFOUND,
                                      "unknown state '%s' of machine '%s'", sn ? sn : "?", machine);
            mask |= 1u << k;
        }
    } else if (mi >= 0) {
        mask = ~0u;
    }
    hw_ctrl_term proto;
    memset(&proto, 0, sizeof proto);
    proto.machine = mi;
    proto.states = mask;
    if (tname)
        snprintf(proto.name, sizeof proto.name, "%s", tname);
    proto.gain = 1.0;
    proto.kp = 1.0;
    double delay = 0.0;
    if ((st = hw_node_double_opt(T, "gain", &proto.gain, err, n)) ||
        (st = hw_node_double_opt(T, "kp", &proto.kp, err, n)) ||
        (st = hw_node_double_opt(T, "kd", &proto.kd, err, n)) ||
        (st = hw_node_angle_opt(T, "x0", &proto.x0, err, n)) ||
        (st = hw_node_double_opt(T, "delay", &delay, err, n)))
        return st;
    if (delay < 0.0 || delay > 1.0)
        return hw_node_errorf(T, err, n, HW_ERR_INVALID, "term: delay %g s out of [0, 1]", delay);
    if (which == 0) {
        proto.sensor = HW_SENS_CONST;
        proto.c_gain = proto.gain;
        proto.c_value = cval;
        proto.gain *= cval;
    }
    const char *gate = NULL, *vgate = NULL, *scale = NULL, *form = NULL;
    int latch = 0, negate = 0;
    if ((st = hw_node_string_opt(T, "form", &form, err, n)) ||
        (st = hw_node_int_opt(T, "negate", &negate, err, n)) ||
        (st = hw_node_string_opt(T, "gate", &gate, err, n)) ||
        (st = hw_node_string_opt(T, "vgate", &vgate, err, n)) ||
        (st = hw_node_string_opt(T, "scale", &scale, err, n)) ||
        (st = hw_node_int_opt(T, "latch", &latch, err, n)))
        return st;
    if (form) {
        if (strcmp(form, "gated") == 0)
            proto.form = HW_FORM_GATED;
        else if (strcmp(form, "pd") != 0)
            return hw_node_errorf(T, err, n, HW_ERR_INVALID,
                                  "form '%s' (expected pd: gain·gate(kp·(x − x0) + kd·ẋ), or gated: "
                                  "gain·kp·x·u(x − x0))",
                                  form);
        if (proto.form == HW_FORM_GATED && (hw_node_get(T, "kd") || hw_node_get(T, "gate")))
            return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                                  "term: a gated term has no 'kd' or 'gate' (its threshold is x0)");
    }
    if (negate != 0 && negate != 1)
        return hw_node_errorf(T, err, n, HW_ERR_INVALID, "negate: expected 0 or 1");
    proto.negate = negate;
    if (gate) {
        if (strcmp(gate, "pos") == 0)
            proto.gate = HW_GATE_POS;
        else if (strcmp(gate, "neg") == 0)
            proto.gate = HW_GATE_NEG;
        else if (strcmp(gate, "none") != 0)
            return hw_node_errorf(T, err, n, HW_ERR_INVALID, "gate '%s' (expected none, pos, neg)",
                                  gate);
    }
    if (vgate) {
        if (strcmp(vgate, "pos") == 0)
            proto.vgate = 1;
        else if (strcmp(vgate, "neg") == 0)
            proto.vgate = -1;
        else
            return hw_node_errorf(T, err, n, HW_ERR_INVALID, "vgate '%s' (expected pos, neg)",
                                  vgate);
    }
    if (scale) {
        if (strcmp(scale, "load") != 0)
            return hw_node_errorf(T, err, n, HW_ERR_INVALID, "scale '%s' (expected load)", scale);
        proto.scale_load = 1;
    }
    proto.latch = latch != 0;
    if (proto.latch && mi < 0)
        return hw_node_errorf(T, err, n, HW_ERR_PARSE, "term: 'latch' needs 'machine'");
    int di = hw_ctrl_add_delay(c, delay);
    if (di < 0)
        return hw_node_errorf(T, err, n, HW_ERR_LIMIT, "too many distinct delays (max %d)",
                              HW_CTRL_MAX_DELAYS);
    proto.delay = di;
    int leg1 = 0;
    if ((st = leg_only(c, T, &leg1, err, n)))
        return st;
    if (leg1 && !per_leg)
        return hw_node_errorf(T, err, n, HW_ERR_PARSE, "term: 'leg' needs names with $leg");
    int ncopy = per_leg ? c->nlegs : 1;
    for (int l = 0; l < ncopy; l++) {
        if (leg1 && l + 1 != leg1)
            continue;
        hw_ctrl_term t = proto;
        const char *legname = per_leg ? c->leg[l].name : "";
        char nmb[2 * HW_NAME_MAX];
        t.leg = per_leg ? l : -1;
        if (proto.machine >= 0 && c->machine[proto.machine].per_leg && !per_leg)
            return hw_node_errorf(T, err, n, HW_ERR_PARSE,
                                  "term on a per-leg machine must name a muscle with $leg");
        subst(nmb, sizeof nmb, target, legname);
        if (muscle) {
            if ((t.muscle = find_name(mnames, nm, nmb)) < 0)
                return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND, "unknown muscle '%s'", nmb);
        } else if ((st = torque_target(c, T, s, nmb, &t.muscle, err, n))) {
            return st;
        }
        if (which >= 1 && which <= 5) {
            subst(nmb, sizeof nmb, src, legname);
            if (which <= 3) {
                t.sensor = which == 1 ? HW_SENS_FORCE : which == 2 ? HW_SENS_LENGTH
                                                                    : HW_SENS_VELOCITY;
                if ((t.source = find_name(mnames, nm, nmb)) < 0)
                    return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND, "unknown muscle '%s'", nmb);
            } else if (which == 4) {
                t.sensor = HW_SENS_COORD;
                if ((t.source = coord_index(s, nmb)) < 0)
                    return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND,
                                          "unknown coordinate '%s' (expected a joint name, x, y "
                                          "or theta)",
                                          nmb);
            } else {
                t.sensor = HW_SENS_BODY;
                if ((t.source = hw_skeleton_body_index(s, nmb)) < 0)
                    return hw_node_errorf(T, err, n, HW_ERR_NOTFOUND, "unknown body '%s'", nmb);
            }
        } else if (which == 6) {
            t.sensor = HW_SENS_LOAD;
        }
        if ((t.scale_load || t.sensor == HW_SENS_LOAD) && t.leg < 0)
            return hw_node_errorf(T, err, n, HW_ERR_PARSE, "a load term must belong to a leg");
        if (c->nterms >= HW_CTRL_MAX_TERMS)
            return hw_node_errorf(T, err, n, HW_ERR_LIMIT, "too many terms (max %d)",
                                  HW_CTRL_MAX_TERMS);
        c->term[c->nterms++] = t;
    }
    return 0;
}

int hw_ctrl_from_doc(hw_ctrl *c, const hw_doc *doc, const hw_skeleton *s, int nmuscles,
                     const char *const *muscle_names, char *err, size_t n)
{
    memset(c, 0, sizeof *c);
    c->s_min = 0.01;
    c->s_max = 1.0;
    c->nmuscles = nmuscles;
    if (nmuscles < 0 || nmuscles > HW_CTRL_MAX_MUSCLES)
        return hw_errorf(err, n, HW_ERR_LIMIT, "controller: %d muscles (max %d)", nmuscles,
                         HW_CTRL_MAX_MUSCLES);
    const hw_node *root = hw_doc_root(doc);
    int st;
    const hw_node *legs = hw_node_get(root, "legs");
    if (legs && (st = read_legs(c, legs, s, err, n)))
        return st;
    const hw_node *sm = hw_node_get(root, "state_machines");
    if (sm) {
        if ((st = hw_node_expect(sm, HW_NODE_SEQ, "state_machines", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(sm); i++)
            if ((st = read_machine(c, hw_node_at(sm, i), s, err, n)))
                return st;
    }
    const hw_node *cn = hw_node_get(root, "controllers");
    if (cn) {
        static const char *const keys[] = {"s_min", "s_max", "terms", NULL};
        if ((st = hw_node_expect(cn, HW_NODE_MAP, "controllers", err, n)) ||
            (st = hw_node_check_keys(cn, keys, "controllers", err, n)) ||
            (st = hw_node_double_opt(cn, "s_min", &c->s_min, err, n)) ||
            (st = hw_node_double_opt(cn, "s_max", &c->s_max, err, n)))
            return st;
        if (!(c->s_min >= 0.0 && c->s_max <= 1.0 && c->s_min < c->s_max))
            return hw_node_errorf(cn, err, n, HW_ERR_INVALID,
                                  "controllers: expected 0 <= s_min < s_max <= 1");
        const hw_node *terms = hw_node_get(cn, "terms");
        if (terms) {
            if ((st = hw_node_expect(terms, HW_NODE_SEQ, "terms", err, n)))
                return st;
            for (int i = 0; i < hw_node_size(terms); i++)
                if ((st = read_term(c, hw_node_at(terms, i), s, nmuscles, muscle_names, err, n)))
                    return st;
        }
    }
    /* delays ascending (terms keep their indices: sort by remapping) */
    int order[HW_CTRL_MAX_DELAYS], inv[HW_CTRL_MAX_DELAYS];
    for (int i = 0; i < c->ndelays; i++)
        order[i] = i;
    for (int i = 1; i < c->ndelays; i++)
        for (int j = i; j > 0 && c->delay[order[j]] < c->delay[order[j - 1]]; j--) {
            int tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    double sorted[HW_CTRL_MAX_DELAYS];
    for (int i = 0; i < c->ndelays; i++) {
        sorted[i] = c->delay[order[i]];
        inv[order[i]] = i;
    }
    for (int i = 0; i < c->ndelays; i++)
        c->delay[i] = sorted[i];
    for (int i = 0; i < c->nterms; i++)
        c->term[i].delay = inv[c->term[i].delay];
    c->delay0 = -1;
    for (int i = 0; i < c->ndelays; i++)
        if (c->delay[i] == 0.0)
            c->delay0 = i;
    return hw_ctrl_finalize(c, err, n);
}
