/* hillwalk — an external push on the HAT (hw_push, model/walker.h): the model file's `push:`
 * section, its parameters push.*, its event group and its force in the right-hand side.
 *
 *   push: {force: 200, angle_deg: 0, duration: 0.1, t: 5.0}             at a time
 *   push: {force: -150, duration: 0.1, event: touchdown, leg: l, count: 4, phase: 0.3}
 *                                        at 30 % of the gait cycle after the 4th left touchdown
 *
 * The start and the end are root-found times (one root, rising: t − push_on while scheduled,
 * t − push_off while acting, −1 otherwise, so rescheduling never makes a sign change), and the force
 * is constant in between: the integrator restarts at both ends and never steps across them.  The
 * force acts at the HAT's centre of mass (body 0), so it changes the body's linear momentum by
 * force·duration and adds no moment about the HAT's centre of mass. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/walker_internal.h"

enum { PUSH_WAIT = 0, PUSH_SCHEDULED = 1, PUSH_ON = 2, PUSH_DONE = 3 };

const char *const hw_push_keys[] = {"force", "angle_deg", "duration", "t", "count", "phase", "delay",
                                    NULL};

void hw_push_init(hw_push *p)
{
    memset(p, 0, sizeof *p);
    p->duration = 0.1;
    p->t = 5.0;
    p->event = -1;
    p->count = 1;
}

int hw_push_set(hw_push *p, const char *key, double v, const char *path, char *err, size_t n)
{
    const char *what;
    int ok = isfinite(v);
    double *dst = NULL;
    if (strcmp(key, "force") == 0) {
        dst = &p->force;
        ok = ok && fabs(v) <= 1e5;
        what = "|force| <= 1e5 N";
    } else if (strcmp(key, "angle_deg") == 0) {
        dst = &p->angle_deg;
        ok = ok && fabs(v) <= 360.0;
        what = "|angle_deg| <= 360";
    } else if (strcmp(key, "duration") == 0) {
        dst = &p->duration;
        ok = ok && v > 0.0 && v <= 10.0;
        what = "0 < duration <= 10 s";
    } else if (strcmp(key, "t") == 0) {
        dst = &p->t;
        ok = ok && v >= 0.0 && v <= 3600.0;
        what = "0 <= t <= 3600 s";
    } else if (strcmp(key, "count") == 0) {
        ok = ok && v >= 1.0 && v <= 100000.0 && v == floor(v);
        if (!ok)
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected an integer 1..100000, got %g", path,
                             v);
        p->count = (int)v;
        return 0;
    } else if (strcmp(key, "phase") == 0) {
        dst = &p->phase;
        ok = ok && v >= 0.0 && v < 1.0;
        what = "0 <= phase < 1 (fraction of the gait cycle)";
    } else if (strcmp(key, "delay") == 0) {
        dst = &p->delay;
        ok = ok && v >= 0.0 && v <= 10.0;
        what = "0 <= delay <= 10 s";
    } else {
        return HW_ERR_NOTFOUND;
    }
    if (!ok)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected %s, got %g", path, what, v);
    *dst = v;
    return 0;
}

int hw_push_check(const hw_push *p, char *err, size_t n)
{
    if (p->phase > 0.0 && (p->event < 0 || p->count < 2))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "push: a phase needs an event and count >= 2 (the period is the time "
                         "since the previous such event), got %s and count %d",
                         p->event < 0 ? "no event" : hw_gait_event_name((hw_gait_event)p->event),
                         p->count);
    return 0;
}

int hw_push_event_parse(const char *name, int *event)
{
    for (int e = 0; e < HW_EV_COUNT; e++)
        if (strcmp(hw_gait_event_name((hw_gait_event)e), name) == 0) {
            *event = e;
            return 0;
        }
    return HW_ERR_NOTFOUND;
}

int hw_push_leg_parse(const hw_ctrl *c, const char *name, int *leg)
{
    for (int l = 0; l < c->nlegs; l++)
        if (strcmp(c->leg[l].name, name) == 0) {
            *leg = l;
            return 0;
        }
    return HW_ERR_NOTFOUND;
}

int hw_push_from_node(hw_push *p, const hw_node *node, const hw_ctrl *c, char *err, size_t n)
{
    static const char *const keys[] = {"force", "angle_deg", "duration", "t",     "event",
                                       "leg",   "count",     "phase",    "delay", NULL};
    hw_push_init(p);
    int st;
    if ((st = hw_node_expect(node, HW_NODE_MAP, "'push'", err, n)) ||
        (st = hw_node_check_keys(node, keys, "'push'", err, n)))
        return st;
    for (int k = 0; hw_push_keys[k]; k++) {
        const hw_node *x = hw_node_get(node, hw_push_keys[k]);
        if (!x)
            continue;
        double v;
        char msg[256];
        if ((st = hw_node_double(node, hw_push_keys[k], &v, err, n)))
            return st;
        if ((st = hw_push_set(p, hw_push_keys[k], v, hw_push_keys[k], msg, sizeof msg)))
            return hw_node_errorf(x, err, n, st, "push.%s", msg);
    }
    const char *ev = NULL, *leg = NULL;
    if ((st = hw_node_string_opt(node, "event", &ev, err, n)) ||
        (st = hw_node_string_opt(node, "leg", &leg, err, n)))
        return st;
    if (ev && hw_push_event_parse(ev, &p->event) != 0)
        return hw_node_errorf(hw_node_get(node, "event"), err, n, HW_ERR_INVALID,
                              "push.event: unknown gait event '%s' (expected e.g. touchdown, "
                              "liftoff, heel_strike)", ev);
    if (leg && hw_push_leg_parse(c, leg, &p->leg) != 0)
        return hw_node_errorf(hw_node_get(node, "leg"), err, n, HW_ERR_INVALID,
                              "push.leg: no leg named '%s' in legs:", leg);
    char msg[512];
    if ((st = hw_push_check(p, msg, sizeof msg)))
        return hw_node_errorf(node, err, n, st, "%s", msg);
    return 0;
}

/* ---- the run ------------------------------------------------------------------------------------- */

void walker_push_start(hw_walker *w)
{
    const hw_push *p = &w->m->push;
    w->push_prev = NAN;
    w->push_on = w->push_off = NAN;
    if (p->force == 0.0) {
        w->push_mode = PUSH_DONE;
    } else if (p->event >= 0) {
        w->push_mode = PUSH_WAIT;
    } else if (p->t <= 0.0) {
        w->push_mode = PUSH_ON;
        w->push_on = 0.0;
        w->push_off = p->duration;
    } else {
        w->push_mode = PUSH_SCHEDULED;
        w->push_on = p->t;
    }
}

long walker_push_seen(const hw_walker *w)
{
    const hw_push *p = &w->m->push;
    return p->event >= 0 ? w->cd.events[p->leg][p->event] : 0;
}

int walker_push_gait(hw_walker *w, double t, long before)
{
    const hw_push *p = &w->m->push;
    if (w->push_mode != PUSH_WAIT || p->event < 0)
        return 0;
    long now = w->cd.events[p->leg][p->event];
    if (now == before)
        return 0;
    if (now == p->count - 1)
        w->push_prev = t;
    if (now != p->count)
        return 0;
    w->push_on = t + (p->phase > 0.0 ? p->phase * (t - w->push_prev) : 0.0) + p->delay;
    if (w->push_on > t) {
        w->push_mode = PUSH_SCHEDULED;
        return 0;
    }
    w->push_on = t;
    w->push_off = t + p->duration;
    w->push_mode = PUSH_ON;
    return 1;
}

static int push_roots(double t, const double *y, double *g, void *user)
{
    (void)y;
    const hw_walker *w = user;
    g[0] = w->push_mode == PUSH_SCHEDULED ? t - w->push_on
           : w->push_mode == PUSH_ON      ? t - w->push_off
                                          : -1.0;
    return 0;
}

static int push_handler(double t, double *y, const int *fired, void *user)
{
    (void)t;
    (void)y;
    hw_walker *w = user;
    if (!fired[0])
        return HW_SIM_UNCHANGED;
    if (w->push_mode == PUSH_SCHEDULED) {
        w->push_mode = PUSH_ON;
        w->push_off = w->push_on + w->m->push.duration;
    } else if (w->push_mode == PUSH_ON) {
        w->push_mode = PUSH_DONE;
    } else {
        return HW_SIM_UNCHANGED;
    }
    return HW_SIM_CONTINUE;
}

int walker_push_events_add(hw_walker *w, char *err, size_t n)
{
    if (w->m->push.force == 0.0)
        return 0;
    int dir[1] = {1};
    int st = hw_sim_add_events(w->sim, 1, dir, push_roots, push_handler, w);
    if (st < 0)
        return hw_errorf(err, n, st, "walker: cannot add the push event: %s", hw_status_string(st));
    return 0;
}

void walker_push_force(const hw_walker *w, const hw_kin *k, double *Q)
{
    if (w->push_mode != PUSH_ON)
        return;
    const hw_push *p = &w->m->push;
    const double a = p->angle_deg * (3.14159265358979323846 / 180.0);
    const double f[2] = {p->force * cos(a), p->force * sin(a)};
    hw_dyn_add_point_force(&w->m->skel, k, 0, w->m->skel.body[0].com, f, Q);
}

/* ---- the command line's form ---------------------------------------------------------------------- */

int hw_walker_set_push(hw_walker_model *m, const char *spec, char *err, size_t n)
{
    hw_push p = m->push;
    char buf[512];
    if (!spec || strlen(spec) >= sizeof buf)
        return hw_errorf(err, n, HW_ERR_INVALID, "push: expected KEY=VALUE[,KEY=VALUE...] of at "
                         "most %zu characters", sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", spec);
    for (char *save = NULL, *item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(item, '=');
        if (!eq || eq == item || eq[1] == '\0')
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "push '%s': expected KEY=VALUE, got '%s' (keys: force, angle_deg, "
                             "duration, t, event, leg, count, phase, delay)", spec, item);
        *eq = '\0';
        const char *key = item, *val = eq + 1;
        if (strcmp(key, "event") == 0) {
            if (hw_push_event_parse(val, &p.event) != 0)
                return hw_errorf(err, n, HW_ERR_INVALID, "push event '%s': expected a gait event "
                                 "(touchdown, liftoff, heel_strike, ...)", val);
            continue;
        }
        if (strcmp(key, "leg") == 0) {
            if (hw_push_leg_parse(&m->ctrl, val, &p.leg) != 0)
                return hw_errorf(err, n, HW_ERR_INVALID, "push leg '%s': no such leg in the model",
                                 val);
            continue;
        }
        char *end = NULL;
        double v = strtod(val, &end);
        if (end == val || *end != '\0')
            return hw_errorf(err, n, HW_ERR_INVALID, "push %s=%s: expected a number", key, val);
        char path[64];
        snprintf(path, sizeof path, "push.%s", key);
        int st = hw_push_set(&p, key, v, path, err, n);
        if (st == HW_ERR_NOTFOUND)
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "push: unknown key '%s' (expected force, angle_deg, duration, t, event, "
                             "leg, count, phase, delay)", key);
        if (st)
            return st;
    }
    int st = hw_push_check(&p, err, n);
    if (st)
        return st;
    m->push = p;
    return 0;
}
