/* hillwalk — the walker's events: contact roots (touch-down, lift-off, stick/slip), the
 * controller's roots and transitions with their clutch actions, clutch release roots, and the check
 * after every accepted step (fall, non-finite state, step statistics).  A handler returns
 * HW_SIM_UNCHANGED when the RHS is the same function afterwards (CVODE need not restart) and
 * HW_SIM_CONTINUE when it changed (restart). */
#include "model/walker_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int contact_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    walker_kin_at(w, ws, y);
    hw_contact_roots(&w->m->contact, &w->cst, &w->m->skel, &ws->kin, g);
    return 0;
}

static int ctrl_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    walker_kin_at(w, ws, y);
    hw_ctrl_io io = {0};
    io.q = ws->kin.q;
    io.qd = ws->kin.qd;
    walker_point_heights(w, &ws->kin, ws->py);
    io.point_y = ws->py;
    hw_ctrl_roots(&w->m->ctrl, &io, g);
    return 0;
}

static int contact_handler(double t, double *y, const int *fired, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    walker_kin_at(w, ws, y);
    hw_contact_state before = w->cst;
    hw_contact_handle(&m->contact, &w->cst, &m->skel, &ws->kin, fired);
    /* no mode or anchor changed: the RHS is the same function, CVODE need not restart */
    return memcmp(&before, &w->cst, sizeof before) == 0 ? HW_SIM_UNCHANGED : HW_SIM_CONTINUE;
}

static int ctrl_handler(double t, double *y, const int *fired, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_ctrl *c = &w->m->ctrl;
    int any = 0;
    for (int r = 0; r < c->nroots; r++) {
        ws->fired[r] = fired[r];
        any |= ws->fired[r] != 0;
    }
    if (!any)
        return HW_SIM_UNCHANGED;
    walker_kin_at(w, ws, y);
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sn[k].valid = 0;
    ws->stim_valid = 0;
    hw_walker_snapshots(w, t, y, 0); /* every delay: latches and the gait logic read io */
    const long seen = walker_push_seen(w);
    int made = hw_ctrl_handle(c, &w->cd, t, ws->fired, ws->io);
    const int pushed = walker_push_gait(w, t, seen); /* 1: the push starts now */
    /* No transition made (a gait event that is only counted and logged): states, latches (set on
     * entry only) and queued actions, everything the RHS reads, are unchanged. */
    if (made == 0)
        return pushed ? HW_SIM_CONTINUE : HW_SIM_UNCHANGED;
    hw_walker_do_actions(w, t, y);
    return HW_SIM_CONTINUE;
}

/* The junction input of clutch i's junction at state y (angles from ws->kin.q). */
static void junction_in_at(const hw_walker *w, int j, const double *y, hw_junction_in *in)
{
    const walker_ws *ws = w->ws;
    const hw_junction_def *jd = &ws->jdef[j];
    memset(in, 0, sizeof *in);
    hw_junction_angles(jd, jd->sec >= 0 ? &w->m->secs.sec[jd->sec] : NULL, &w->m->skel, ws->kin.q,
                       in);
    if (jd->muscle >= 0)
        in->l_ce = y[w->off_l + jd->muscle];
}

/* Root of clutch i's release at state y: its stretch while engaged (through the junction for a
 * junction clutch), 1 while disengaged. */
static double sec_root_at(const hw_walker *w, int i, const double *y)
{
    const walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    const int j = ws->sec_junction[i];
    if (j >= 0) {
        hw_junction_in in;
        junction_in_at(w, j, y, &in);
        return hw_junction_sec_root(&ws->jdef[j], &m->secs.sec[i], &w->sec[i], &in);
    }
    double th[HW_SEC_MAX_JOINTS];
    hw_sec_angles(&m->secs.sec[i], &m->skel, ws->kin.q, NULL, th, NULL);
    return hw_sec_root(&m->secs.sec[i], &w->sec[i], th);
}

void hw_walker_do_actions(hw_walker *w, double t, const double *y)
{
    walker_ws *ws = w->ws;
    walker_kin_at(w, ws, y);
    /* entry actions of the states entered: engage (equilibrium = current angles, or the current
     * branch length through the junction) or release a clutch; names were resolved against secs:
     * when the model was loaded */
    for (int a = 0; a < w->cd.npending; a++) {
        int i = hw_walker_action_sec(w->m, &w->cd.pending[a], w->cd.pending_leg[a], NULL, 0);
        if (i < 0)
            continue;
        const hw_sec_def *d = &w->m->secs.sec[i];
        const int j = ws->sec_junction[i];
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_angles(d, &w->m->skel, ws->kin.q, NULL, th, NULL);
        if (w->cd.pending[a].engage && j >= 0) {
            hw_junction_in in;
            junction_in_at(w, j, y, &in);
            if (!(w->sec[i].engaged && sec_root_at(w, i, y) > 0.0)) /* as hw_sec_engage */
                hw_junction_engage_sec(&ws->jdef[j], d, &w->sec[i], &in, t);
        } else if (w->cd.pending[a].engage) {
            hw_sec_engage(d, &w->sec[i], th, t);
        } else {
            hw_sec_release(d, &w->sec[i], th, t);
        }
    }
    w->cd.npending = 0;
}

/* Clutch release roots: the stretch of every engaged SEC (falling through 0), 1 when disengaged. */
static int sec_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    walker_kin_at(w, ws, y);
    for (int i = 0; i < m->secs.n; i++)
        g[i] = sec_root_at(w, i, y);
    return 0;
}

static int sec_handler(double t, double *y, const int *fired, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    int changed = 0;
    walker_kin_at(w, ws, y);
    for (int i = 0; i < m->secs.n; i++) {
        if (!fired[i] || !w->sec[i].engaged)
            continue;
        w->sec_s_release[i] = sec_root_at(w, i, y);
        hw_sec_on_root(&w->sec[i], t);
        changed = 1;
    }
    return changed ? HW_SIM_CONTINUE : HW_SIM_UNCHANGED;
}

/* Step diagnosis (hw_walker.diag_steps, walker.h). */
static void diag_step(hw_walker *w, double t, double h)
{
    walker_ws *ws = w->ws;
    int imax;
    if (w->ny > HW_WALKER_DIAG_MAX || hw_sim_largest_error(w->sim, &imax) != 0)
        return;
    if (imax < 0) { /* no estimate: a re-initialisation (event) just happened */
        w->t_restart = t;
        return;
    }
    if (h <= 0.0)
        return;
    w->err_dom[imax]++;
    int on[2] = {0, 0};
    for (int i = 0; i < w->m->contact.n; i++) {
        int leg = ws->point_leg[i];
        if (leg >= 0 && leg < 2 && w->cst.pt[i].mode != HW_CONTACT_AIR)
            on[leg] = 1;
    }
    w->phase_steps[on[0] + on[1]]++;
    w->phase_time[on[0] + on[1]] += h;
    if (t - w->t_restart <= 0.002) {
        w->restart_steps++;
        w->restart_time += h;
    }
}

/* Fall / non-finite check after each accepted step. */
static int step_check(double t, const double *y, void *user)
{
    hw_walker *w = user;
    double h = t - w->t_prev_step;
    w->t_prev_step = t;
    if (h > 0) {
        int b = (int)floor(log2(h / 1e-6));
        w->step_hist[b < 0 ? 0 : b > 15 ? 15 : b]++;
    }
    if (w->diag_steps)
        diag_step(w, t, h);
    if (w->step_hook)
        w->step_hook(w->step_hook_ctx, w, t, y);
    if (!hw_all_finite(y, w->ny)) {
        w->outcome = HW_WALKER_NONFINITE;
        w->t_end = t;
        snprintf(w->message, sizeof w->message, "non-finite state at t = %.4f s", t);
        return HW_SIM_STOP;
    }
    /* the hip's height above the terrain's profile (level ground: the base's y) */
    double hip = y[w->off_q + 1] - hw_terrain_height(&w->m->contact.terrain, y[w->off_q], NULL);
    double th = y[w->off_q + 2];
    if (hip < w->m->fall_height || fabs(th) > 1.2) {
        w->outcome = HW_WALKER_FELL;
        w->t_end = t;
        snprintf(w->message, sizeof w->message,
                 "fell at t = %.3f s: hip height %.3f m (threshold %.3f m), trunk angle %.1f deg", t,
                 hip, w->m->fall_height, th / HW_DEG);
        return HW_SIM_STOP;
    }
    return HW_SIM_CONTINUE;
}

/* hw_sim_add_events with its status checked (a group index >= 0 on success). */
static int add_events(hw_walker *w, const char *what, int ng, const int *dir, hw_roots_fn roots,
                      hw_handler_fn handler, char *err, size_t n)
{
    int st = hw_sim_add_events(w->sim, ng, dir, roots, handler, w);
    if (st < 0)
        return hw_errorf(err, n, st, "walker: cannot add the %d %s events: %s", ng, what,
                         hw_status_string(st));
    return 0;
}

int hw_walker_events_add(hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
    int st;
    int ncr = hw_contact_num_roots(&m->contact);
    if (ncr > 3 * HW_CONTACT_MAX)
        return hw_errorf(err, n, HW_ERR_LIMIT, "walker: %d contact roots (at most %d)", ncr,
                         3 * HW_CONTACT_MAX);
    if (ncr > 0) {
        int dir[3 * HW_CONTACT_MAX];
        for (int i = 0; i < ncr; i++)
            dir[i] = 0;
        if ((st = add_events(w, "contact", ncr, dir, contact_roots, contact_handler, err, n)))
            return st;
    }
    if (c->nroots > 0) {
        int dir[HW_CTRL_MAX_ROOTS];
        hw_ctrl_root_dirs(c, dir);
        if ((st = add_events(w, "controller", c->nroots, dir, ctrl_roots, ctrl_handler, err, n)))
            return st;
    }
    if (m->secs.n > 0) { /* clutch release events (none for GH2010: its event groups unchanged) */
        int dir[HW_MAX_SECS];
        for (int i = 0; i < m->secs.n; i++)
            dir[i] = -1;
        if ((st = add_events(w, "clutch", m->secs.n, dir, sec_roots, sec_handler, err, n)))
            return st;
    }
    if ((st = walker_push_events_add(w, err, n)))
        return st;
    if ((st = hw_sim_set_step_callback(w->sim, step_check, w)) < 0)
        return hw_errorf(err, n, st, "walker: cannot set the step check: %s", hw_status_string(st));
    return 0;
}
