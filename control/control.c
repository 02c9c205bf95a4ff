/* hillwalk — controller evaluation: reflex / PD / constant terms, gait events, state machines. */
#include "control/control.h"

#include <math.h>
#include <string.h>

static const char *const event_names[HW_EV_COUNT] = {
    "heel_strike", "heel_off", "ball_strike", "ball_off", "touchdown", "flat_foot", "liftoff",
    "contra_touchdown", "contra_liftoff", "contra_heel_strike", "q_max", "q_min", "q_up", "q_down",
    "entered",
};

const char *hw_gait_event_name(hw_gait_event e)
{
    return (e >= 0 && e < HW_EV_COUNT) ? event_names[e] : "?";
}

int hw_ctrl_add_delay(hw_ctrl *c, double d)
{
    for (int i = 0; i < c->ndelays; i++)
        if (fabs(c->delay[i] - d) < 1e-12)
            return i;
    if (c->ndelays >= HW_CTRL_MAX_DELAYS)
        return HW_ERR_LIMIT;
    c->delay[c->ndelays] = d;
    return c->ndelays++;
}

int hw_ctrl_machine_index(const hw_ctrl *c, const char *name)
{
    for (int i = 0; i < c->nmachines; i++)
        if (strcmp(c->machine[i].name, name) == 0)
            return i;
    return -1;
}

int hw_ctrl_state_index(const hw_ctrl *c, int m, const char *name)
{
    if (m < 0 || m >= c->nmachines)
        return -1;
    for (int i = 0; i < c->machine[m].nstates; i++)
        if (strcmp(c->machine[m].state[i], name) == 0)
            return i;
    return -1;
}

/* Leg copy of machine m that gates term / receives events of leg. */
static int copy_of(const hw_ctrl *c, int m, int leg)
{
    return (c->machine[m].per_leg && leg >= 0) ? leg : 0;
}

static int in_range(int v, int lo, int hi) { return v >= lo && v <= hi; }

int hw_ctrl_finalize(hw_ctrl *c, char *err, size_t n)
{
    if (!in_range(c->nterms, 0, HW_CTRL_MAX_TERMS) || !in_range(c->nmuscles, 0, HW_CTRL_MAX_MUSCLES) ||
        !in_range(c->ntorques, 0, HW_CTRL_MAX_TORQUES) ||
        c->nmuscles + c->ntorques > HW_CTRL_MAX_MUSCLES ||
        !in_range(c->ndelays, 0, HW_CTRL_MAX_DELAYS) ||
        !in_range(c->nmachines, 0, HW_CTRL_MAX_MACHINES) || !in_range(c->nlegs, 0, HW_CTRL_MAX_LEGS))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "controller: %d terms, %d muscles, %d delays, %d machines, %d legs (expected "
                         "at most %d, %d, %d, %d, %d)",
                         c->nterms, c->nmuscles, c->ndelays, c->nmachines, c->nlegs,
                         HW_CTRL_MAX_TERMS, HW_CTRL_MAX_MUSCLES, HW_CTRL_MAX_DELAYS,
                         HW_CTRL_MAX_MACHINES, HW_CTRL_MAX_LEGS);
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_term *t = &c->term[i];
        const int reads = t->sensor != HW_SENS_CONST && t->sensor != HW_SENS_LOAD;
        if (!in_range(t->muscle, 0, c->nmuscles + c->ntorques - 1) ||
            !in_range((int)t->form, HW_FORM_PD, HW_FORM_GATED) || !in_range(t->negate, 0, 1) || !in_range(t->delay, 0, c->ndelays - 1) ||
            !in_range(t->machine, -1, c->nmachines - 1) || !in_range(t->leg, -1, c->nlegs - 1) ||
            !in_range((int)t->sensor, HW_SENS_CONST, HW_SENS_LOAD) ||
            !in_range((int)t->gate, HW_GATE_NEG, HW_GATE_POS) || !in_range(t->vgate, -1, 1) ||
            !in_range(t->source, reads ? 0 : -32768, 32767) ||
            ((t->sensor == HW_SENS_LOAD || t->scale_load) && t->leg < 0))
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "controller term %d ('%s'): muscle %d, delay %d, machine %d, leg %d, "
                             "sensor %d, source %d, gate %d, vgate %d (expected indices into the "
                             "controller's %d muscles, %d delays, %d machines, %d legs; a load term "
                             "on a leg)",
                             i, t->name, t->muscle, t->delay, t->machine, t->leg, (int)t->sensor,
                             t->source, (int)t->gate, t->vgate, c->nmuscles, c->ndelays,
                             c->nmachines, c->nlegs);
    }
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_term *t = &c->term[i];
        c->plan[i] = (hw_ctrl_plan_term){
            .kp = t->kp,
            .x0 = t->x0,
            .kd = t->kd,
            .gain = t->gain,
            .states = t->states,
            .muscle = (short)t->muscle,
            .source = (short)t->source,
            .machine = (signed char)t->machine,
            .copy = (signed char)(t->machine >= 0 ? copy_of(c, t->machine, t->leg) : 0),
            .sensor = (signed char)t->sensor,
            .delay = (signed char)t->delay,
            .gate = (signed char)t->gate,
            .vgate = (signed char)t->vgate,
            .leg = (signed char)t->leg,
            .scale_load = (signed char)(t->scale_load != 0),
            .latch = (signed char)(t->latch != 0),
            .form = (signed char)t->form,
            .negate = (signed char)(t->negate != 0),
        };
    }
    return HW_OK;
}

static int term_active(const hw_ctrl_plan_term *t, const hw_ctrl_data *d)
{
    return t->machine < 0 || ((t->states >> d->state[t->machine][t->copy]) & 1u);
}

/* Unlatched value of a term from the delayed snapshots io: sensor, velocity gate, PD, sign gate,
 * gain, load scaling. */
static double raw_value(const hw_ctrl_plan_term *t, const hw_ctrl_io *io)
{
    const hw_ctrl_io *s = &io[t->delay];
    double x = 0.0, xd = 0.0;
    switch ((hw_ctrl_sensor)t->sensor) {
    case HW_SENS_CONST:
        x = 1.0;
        break;
    case HW_SENS_FORCE:
        x = s->mus_f[t->source];
        break;
    case HW_SENS_LENGTH:
        x = s->mus_l[t->source];
        break;
    case HW_SENS_VELOCITY:
        x = s->mus_v[t->source];
        break;
    case HW_SENS_COORD:
        x = s->q[t->source];
        xd = s->qd[t->source];
        break;
    case HW_SENS_BODY:
        x = s->angle[t->source];
        xd = s->omega[t->source];
        break;
    case HW_SENS_LOAD:
        x = s->load ? s->load[t->leg] : 0.0;
        break;
    }
    if (t->negate) {
        x = -x;
        xd = -xd;
    }
    if (t->vgate != 0 && !(t->vgate * xd > 0.0))
        return 0.0;
    double v;
    if (t->form == HW_FORM_GATED) {
        v = x - t->x0 > 0.0 ? t->kp * x : 0.0; /* Eq. 3.5: G·x·u(x − x0) */
    } else {
        v = t->kp * (x - t->x0) + t->kd * xd;
        if (t->gate == HW_GATE_POS && v < 0.0)
            v = 0.0;
        else if (t->gate == HW_GATE_NEG && v > 0.0)
            v = 0.0;
    }
    v *= t->gain;
    if (t->scale_load) {
        double load = s->load ? s->load[t->leg] : 0.0;
        v *= load > 0.0 ? load : 0.0;
    }
    return v;
}

double hw_ctrl_term_value(const hw_ctrl *c, const hw_ctrl_data *d, int i, const hw_ctrl_io *io)
{
    const hw_ctrl_plan_term *t = &c->plan[i];
    if (!term_active(t, d))
        return 0.0;
    return t->latch ? d->latched[i] : raw_value(t, io);
}

void hw_ctrl_stimulation(const hw_ctrl *c, const hw_ctrl_data *d, const hw_ctrl_io *io, double *S)
{
    for (int m = 0; m < c->nmuscles + c->ntorques; m++)
        S[m] = 0.0;
    /* an inactive term's +0.0 is not added: a sum that starts at +0.0 never becomes −0.0 (x + y is
     * −0.0 only if both are), and adding +0.0 to any other value (NaN included) leaves it as it is */
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_plan_term *t = &c->plan[i];
        if (term_active(t, d))
            S[t->muscle] += t->latch ? d->latched[i] : raw_value(t, io);
    }
    for (int m = 0; m < c->nmuscles; m++) {
        double s = S[m];
        if (!(s >= c->s_min)) /* also maps NaN to the floor */
            s = c->s_min;
        if (s > c->s_max)
            s = c->s_max;
        S[m] = s;
    }
}

void hw_ctrl_roots(const hw_ctrl *c, const hw_ctrl_io *io, double *g)
{
    for (int i = 0; i < c->nroots; i++) {
        const hw_ctrl_root *r = &c->root[i];
        switch (r->kind) {
        case 0:
            g[i] = io->point_y[r->index];
            break;
        case 1:
            g[i] = io->qd[r->index];
            break;
        default:
            g[i] = io->q[r->index] - r->ref;
            break;
        }
    }
}

void hw_ctrl_root_dirs(const hw_ctrl *c, int *dir)
{
    for (int i = 0; i < c->nroots; i++)
        dir[i] = 0;
}

static void latch_entered(const hw_ctrl *c, hw_ctrl_data *d, int m, int copy, const hw_ctrl_io *io)
{
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_plan_term *t = &c->plan[i];
        if (!t->latch || t->machine != m || t->copy != copy)
            continue;
        if ((t->states >> d->state[m][copy]) & 1u)
            d->latched[i] = io ? raw_value(t, io) : 0.0;
    }
}

/* Guard of a transition on the current value of its coordinate (the delay-0 snapshot). */
static int guard_ok(const hw_ctrl *c, const hw_ctrl_trans *tr, int copy, const hw_ctrl_io *io)
{
    if (tr->guard == 0)
        return 1;
    if (!io || c->delay0 < 0 || tr->coord[copy] < 0 || !io[c->delay0].q)
        return 0;
    double q = io[c->delay0].q[tr->coord[copy]];
    return tr->guard > 0 ? q > tr->ref : q < tr->ref;
}

/* Chained machines (HW_EV_ENTERED) may enter states in turn; a cycle of such transitions is cut
 * after this many links. */
#define HW_CTRL_MAX_CHAIN 8

static int enter(const hw_ctrl *c, hw_ctrl_data *d, double t, int m, int copy, int to,
                 hw_gait_event e, const hw_ctrl_io *io, int depth);

/* Transitions fired by machine m (leg copy `copy`) entering state `st`. */
static int entered(const hw_ctrl *c, hw_ctrl_data *d, double t, int m, int copy, int st,
                   const hw_ctrl_io *io, int depth)
{
    if (depth >= HW_CTRL_MAX_CHAIN)
        return 0;
    const int leg = c->machine[m].per_leg ? copy : 0;
    int made = 0;
    for (int m2 = 0; m2 < c->nmachines; m2++) {
        const hw_ctrl_machine *M = &c->machine[m2];
        if (M->per_leg != c->machine[m].per_leg)
            continue;
        const int copy2 = copy_of(c, m2, leg);
        const int cur = d->state[m2][copy2];
        for (int k = 0; k < M->ntrans; k++) {
            const hw_ctrl_trans *tr = &M->trans[k];
            if (tr->event != HW_EV_ENTERED || tr->src_machine != m || tr->src_state != st ||
                (tr->from >= 0 && tr->from != cur) || !guard_ok(c, tr, copy2, io))
                continue;
            if (leg >= 0 && leg < HW_CTRL_MAX_LEGS)
                d->events[leg][HW_EV_ENTERED]++;
            made += enter(c, d, t, m2, copy2, tr->to, HW_EV_ENTERED, io, depth + 1);
            break; /* one transition per event and machine */
        }
    }
    return made;
}

/* Enter state `to` of machine m (copy): log, latches, queued entry actions, then the transitions
 * this entry fires.  Returns the number of transitions made (this one included). */
static int enter(const hw_ctrl *c, hw_ctrl_data *d, double t, int m, int copy, int to,
                 hw_gait_event e, const hw_ctrl_io *io, int depth)
{
    int from = d->state[m][copy];
    d->state[m][copy] = to;
    d->entered[m][copy] = t;
    if (d->log && d->nlog < d->caplog)
        d->log[d->nlog++] = (hw_ctrl_record){t, m, copy, from, to, e};
    else
        d->dropped++;
    latch_entered(c, d, m, copy, io);
    const hw_ctrl_machine *M = &c->machine[m];
    for (int a = 0; a < M->nact[to]; a++) {
        int k = d->npending;
        if (M->act[to][a].leg1 && M->act[to][a].leg1 != copy + 1)
            continue;
        if (k < (int)(sizeof d->pending / sizeof d->pending[0])) {
            d->pending[k] = M->act[to][a];
            d->pending_leg[k] = copy;
            d->npending++;
        }
    }
    return 1 + entered(c, d, t, m, copy, to, io, depth);
}

int hw_ctrl_fire(const hw_ctrl *c, hw_ctrl_data *d, double t, int leg, hw_gait_event e, int coord,
                 const hw_ctrl_io *io)
{
    return hw_ctrl_fire_ref(c, d, t, leg, e, coord, NAN, io);
}

int hw_ctrl_fire_ref(const hw_ctrl *c, hw_ctrl_data *d, double t, int leg, hw_gait_event e,
                     int coord, double ref, const hw_ctrl_io *io)
{
    int made = 0;
    if (leg >= 0 && leg < HW_CTRL_MAX_LEGS)
        d->events[leg][e]++;
    for (int m = 0; m < c->nmachines; m++) {
        const hw_ctrl_machine *M = &c->machine[m];
        if (!M->per_leg && leg != 0)
            continue;
        int copy = copy_of(c, m, leg);
        int cur = d->state[m][copy];
        for (int k = 0; k < M->ntrans; k++) {
            const hw_ctrl_trans *tr = &M->trans[k];
            if (tr->event != e || (tr->from >= 0 && tr->from != cur))
                continue;
            if (e >= HW_EV_Q_MAX && e <= HW_EV_Q_DOWN) {
                if (tr->coord[copy] != coord)
                    continue;
                if ((e == HW_EV_Q_UP || e == HW_EV_Q_DOWN) && !isnan(ref) &&
                    fabs(tr->ref - ref) > 1e-12)
                    continue;
            }
            if (!guard_ok(c, tr, copy, io))
                continue;
            made += enter(c, d, t, m, copy, tr->to, e, io, 0);
            break; /* one transition per event and machine */
        }
    }
    return made;
}

int hw_ctrl_set_trans_ref(hw_ctrl *c, const char *name, double ref)
{
    int changed = 0;
    if (!name || !name[0])
        return 0;
    for (int m = 0; m < c->nmachines; m++)
        for (int k = 0; k < c->machine[m].ntrans; k++) {
            hw_ctrl_trans *tr = &c->machine[m].trans[k];
            if (strcmp(tr->name, name) != 0)
                continue;
            tr->ref = ref;
            for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
                if (tr->root[l] >= 0 && tr->root[l] < c->nroots)
                    c->root[tr->root[l]].ref = ref;
            changed++;
        }
    return changed;
}

/* Point-height root of leg/point changed: derive the contact events. */
static int contact_change(const hw_ctrl *c, hw_ctrl_data *d, double t, int leg, int pt, int down,
                          const hw_ctrl_io *io)
{
    int made = 0;
    int other = d->down[leg][1 - pt];
    int was_any = d->down[leg][0] || d->down[leg][1];
    if (d->down[leg][pt] == down)
        return 0;
    d->down[leg][pt] = down;
    int contra = c->leg[leg].contra;
    if (down) {
        made += hw_ctrl_fire(c, d, t, leg, pt == 0 ? HW_EV_HEEL_STRIKE : HW_EV_BALL_STRIKE, -1, io);
        if (!was_any) {
            made += hw_ctrl_fire(c, d, t, leg, HW_EV_TOUCHDOWN, -1, io);
            if (contra >= 0)
                made += hw_ctrl_fire(c, d, t, contra, HW_EV_CONTRA_TOUCHDOWN, -1, io);
        }
        if (other)
            made += hw_ctrl_fire(c, d, t, leg, HW_EV_FLAT_FOOT, -1, io);
        if (pt == 0 && contra >= 0)
            made += hw_ctrl_fire(c, d, t, contra, HW_EV_CONTRA_HEEL_STRIKE, -1, io);
    } else {
        made += hw_ctrl_fire(c, d, t, leg, pt == 0 ? HW_EV_HEEL_OFF : HW_EV_BALL_OFF, -1, io);
        if (!other) {
            made += hw_ctrl_fire(c, d, t, leg, HW_EV_LIFTOFF, -1, io);
            if (contra >= 0)
                made += hw_ctrl_fire(c, d, t, contra, HW_EV_CONTRA_LIFTOFF, -1, io);
        }
    }
    return made;
}

int hw_ctrl_handle(const hw_ctrl *c, hw_ctrl_data *d, double t, const int *fired,
                   const hw_ctrl_io *io)
{
    int made = 0;
    d->npending = 0;
    for (int i = 0; i < c->nroots; i++) {
        if (fired[i] == 0)
            continue;
        const hw_ctrl_root *r = &c->root[i];
        if (r->kind == 0) {
            int pt = (r->index == c->leg[r->leg].heel) ? 0 : 1;
            made += contact_change(c, d, t, r->leg, pt, fired[i] < 0, io);
        } else if (r->kind == 1) {
            made += hw_ctrl_fire(c, d, t, r->leg, fired[i] < 0 ? HW_EV_Q_MAX : HW_EV_Q_MIN, r->index,
                                 io);
        } else {
            made += hw_ctrl_fire_ref(c, d, t, r->leg, fired[i] > 0 ? HW_EV_Q_UP : HW_EV_Q_DOWN,
                                     r->index, r->ref, io);
        }
    }
    return made;
}

void hw_ctrl_data_init(const hw_ctrl *c, hw_ctrl_data *d, const hw_ctrl_io *io_now,
                       const hw_ctrl_io *io, hw_ctrl_record *log, int cap)
{
    memset(d, 0, sizeof *d);
    d->log = log;
    d->caplog = log ? cap : 0;
    for (int m = 0; m < c->nmachines; m++)
        for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
            d->state[m][l] = c->machine[m].initial[l];
    for (int l = 0; l < c->nlegs; l++) {
        if (io_now && io_now->point_y) {
            d->down[l][0] = io_now->point_y[c->leg[l].heel] < 0.0;
            d->down[l][1] = io_now->point_y[c->leg[l].ball] < 0.0;
        }
    }
    for (int m = 0; m < c->nmachines; m++)
        for (int l = 0; l < (c->machine[m].per_leg ? c->nlegs : 1); l++) {
            latch_entered(c, d, m, l, io);
            const hw_ctrl_machine *M = &c->machine[m];
            const int s0 = d->state[m][l];
            for (int a = 0; a < M->nact[s0]; a++)
                if ((!M->act[s0][a].leg1 || M->act[s0][a].leg1 == l + 1) &&
                    d->npending < (int)(sizeof d->pending / sizeof d->pending[0])) {
                    d->pending[d->npending] = M->act[s0][a];
                    d->pending_leg[d->npending++] = l;
                }
        }
}
