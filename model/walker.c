/* hillwalk — the assembled walker: set-up (record, sensors, integrator parts, pattern,
 * tolerances, events, history), the initial state and the run.  The right-hand side is in
 * walker_rhs.c, the events in walker_events.c, the record in walker_record.c (model/walker.h). */
#include "model/walker_internal.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* First record chunk, samples (~40 MB; 32.8 s at the default 1 ms): longer runs double it. */
#define HW_WALKER_REC_CHUNK 32768

const char *hw_walker_outcome_name(hw_walker_outcome o)
{
    switch (o) {
    case HW_WALKER_COMPLETED:
        return "completed";
    case HW_WALKER_FELL:
        return "fell";
    case HW_WALKER_NONFINITE:
        return "non-finite state";
    case HW_WALKER_SOLVER:
        return "integrator failure";
    }
    return "?";
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Stance foot at rest: solve the stance leg's ẏ, hip and ankle rates (knee rate 0) so that its heel
 * and ball have zero velocity, given the base's forward speed and the other rates (least squares on
 * the 4 point-velocity equations, rank 3). */
static void stance_foot_at_rest(const hw_walker_model *m, int leg, double *q, double *qd)
{
    char name[HW_NAME_MAX + 8];
    snprintf(name, sizeof name, "hip_%s", m->ctrl.leg[leg].name);
    int ih = hw_skeleton_q_index(&m->skel, name);
    snprintf(name, sizeof name, "ankle_%s", m->ctrl.leg[leg].name);
    int ia = hw_skeleton_q_index(&m->skel, name);
    if (ih < 0 || ia < 0)
        return;
    int unk[3] = {1, ih, ia};
    int nq = m->skel.nq;
    double A[4][3], b[4];
    int pts[2] = {m->ctrl.leg[leg].heel, m->ctrl.leg[leg].ball};
    hw_kin k;
    double J[2 * HW_MAX_Q];
    for (int u = 0; u < 3; u++)
        qd[unk[u]] = 0.0;
    hw_kin_update(&m->skel, q, qd, &k);
    for (int p = 0; p < 2; p++) {
        const hw_point_def *pd = &m->skel.point[pts[p]];
        hw_kin_point_jacobian(&m->skel, &k, pd->body, pd->r, J);
        for (int r = 0; r < 2; r++) {
            double v = 0.0;
            for (int i = 0; i < nq; i++)
                v += J[r * nq + i] * qd[i];
            b[2 * p + r] = -v;
            for (int u = 0; u < 3; u++)
                A[2 * p + r][u] = J[r * nq + unk[u]];
        }
    }
    /* normal equations (3×3), Gaussian elimination with partial pivoting */
    double N[3][4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            N[i][j] = 0.0;
            for (int r = 0; r < 4; r++)
                N[i][j] += A[r][i] * A[r][j];
        }
        N[i][3] = 0.0;
        for (int r = 0; r < 4; r++)
            N[i][3] += A[r][i] * b[r];
    }
    for (int c = 0; c < 3; c++) {
        int piv = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(N[r][c]) > fabs(N[piv][c]))
                piv = r;
        for (int j = 0; j < 4; j++) {
            double tmp = N[c][j];
            N[c][j] = N[piv][j];
            N[piv][j] = tmp;
        }
        if (fabs(N[c][c]) < 1e-14)
            return;
        for (int r = 0; r < 3; r++) {
            if (r == c)
                continue;
            double f = N[r][c] / N[c][c];
            for (int j = c; j < 4; j++)
                N[r][j] -= f * N[c][j];
        }
    }
    for (int u = 0; u < 3; u++)
        qd[unk[u]] = N[u][3] / N[u][u];
}

int hw_walker_init(hw_walker *w, const hw_walker_model *m, char *err, size_t n)
{
    memset(w, 0, sizeof *w);
    w->m = m;
    w->nq = m->skel.nq;
    w->nm = m->mus.n;
    w->ws = calloc(1, sizeof(walker_ws));
    w->caplog = 8192;
    w->log = calloc((size_t)w->caplog, sizeof *w->log);
    /* validated before any conversion: a huge or non-finite duration must not reach a cast */
    if (!hw_walker_duration_ok(m->duration) ||
        !(isfinite(m->output_dt) && m->output_dt > 0.0 && m->output_dt <= 0.1) ||
        !(m->duration / m->output_dt < (double)(INT_MAX / 4))) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "walker: run duration %g s with output_dt %g s (expected 0 < duration <= "
                         "%g s, 0 < output_dt <= 0.1 s, duration/output_dt < %d samples)",
                         m->duration, m->output_dt, HW_WALKER_MAX_DURATION, INT_MAX / 4);
    }
    /* the record grows in hw_walker_record (doubling); the first chunk holds the whole run up to
     * HW_WALKER_REC_CHUNK samples, so a default 20 s run allocates once */
    {
        double need = ceil(m->duration / m->output_dt) + 16.0;
        w->caprec = need < (double)HW_WALKER_REC_CHUNK ? (int)need : HW_WALKER_REC_CHUNK;
    }
    w->rec = hw_walker_record_alloc((size_t)w->caprec);
    if (!w->ws || !w->log || !w->rec) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_NOMEM, "walker: out of memory");
    }
    walker_ws *ws = w->ws;
    for (int i = 0; i < HW_MAX_POINTS; i++)
        ws->ones[i] = 1.0;
    const hw_ctrl *c = &m->ctrl;
    for (int l = 0; l < 2; l++)
        for (int j = 0; j < 3; j++) {
            static const char *const jn[3] = {"hip_", "knee_", "ankle_"};
            char name[HW_NAME_MAX + 8];
            ws->rec_q[l][j] = -1;
            if (l < c->nlegs) {
                snprintf(name, sizeof name, "%s%s", jn[j], c->leg[l].name);
                ws->rec_q[l][j] = hw_skeleton_q_index(&m->skel, name);
            }
        }
    for (int i = 0; i < m->contact.n; i++) {
        ws->point_leg[i] = -1;
        for (int l = 0; l < c->nlegs; l++)
            if (m->contact.pt[i].point == c->leg[l].heel || m->contact.pt[i].point == c->leg[l].ball)
                ws->point_leg[i] = l;
    }
    hw_walker_rhs_sensors(w);

    char msg[256] = "";
    w->sim = hw_sim_create(&m->cfg, hw_walker_rhs, w, msg, sizeof msg);
    if (!w->sim) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_SOLVER, "walker: %s", msg);
    }
    w->off_q = hw_sim_add_part(w->sim, "q", w->nq);
    w->off_qd = hw_sim_add_part(w->sim, "qd", w->nq);
    w->off_a = w->nm ? hw_sim_add_part(w->sim, "activation", w->nm) : w->off_qd + w->nq;
    w->off_l = w->nm ? hw_sim_add_part(w->sim, "lce", w->nm) : w->off_a;
    w->off_e = hw_sim_add_part(w->sim, "energy", 2);
    w->ny = hw_sim_size(w->sim);
    if (w->off_q < 0 || w->off_qd < 0 || w->off_a < 0 || w->off_l < 0 || w->off_e < 0 ||
        w->ny > HW_WALKER_MAX_Y) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_LIMIT, "walker: cannot lay out the state vector");
    }
    hw_walker_junctions_start(w); /* the pattern reads which muscle feeds which junction */
    int st;
    if ((st = hw_walker_rhs_pattern(w, err, n)) ||
        (m->jacobian == HW_WALKER_JAC_ANALYTIC && (st = hw_walker_jac_declare(w, err, n)))) {
        hw_walker_deinit(w);
        return st;
    }
    /* per-part absolute tolerances (0: the integrator's atol) */
    {
        const int off[5] = {w->off_q, w->off_qd, w->off_a, w->off_l, w->off_e};
        const int len[5] = {w->nq, w->nq, w->nm, w->nm, 2};
        const double atol[5] = {m->atol_q, m->atol_qd, m->atol_a, m->atol_lce, m->atol_energy};
        static const char *const part[5] = {"atol_q", "atol_qd", "atol_a", "atol_lce",
                                            "atol_energy"};
        for (int k = 0; k < 5; k++)
            if (atol[k] > 0.0 && len[k] > 0 &&
                (st = hw_sim_set_atol(w->sim, off[k], len[k], atol[k])) < 0) {
                hw_walker_deinit(w);
                return hw_errorf(err, n, st, "walker: integrator.%s %g: %s", part[k], atol[k],
                                 hw_status_string(st));
            }
        /* atol_lce_lopt: each CE length's own, registered after the part's so that it wins */
        for (int i = 0; m->atol_lce_lopt > 0.0 && i < w->nm; i++)
            if ((st = hw_sim_set_atol(w->sim, w->off_l + i, 1,
                                      m->atol_lce_lopt * m->mus.m[i].p.l_opt)) < 0) {
                hw_walker_deinit(w);
                return hw_errorf(err, n, st, "walker: integrator.atol_lce_lopt %g: %s",
                                 m->atol_lce_lopt, hw_status_string(st));
            }
    }
    if ((st = hw_walker_events_add(w, err, n))) {
        hw_walker_deinit(w);
        return st;
    }
    if ((st = hw_walker_prosthesis_add(w, err, n))) {
        hw_walker_deinit(w);
        return st;
    }
    if ((st = hw_sim_set_output(w->sim, m->output_dt, hw_walker_record, w)) < 0) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, st, "walker: cannot set the output every %g s: %s", m->output_dt,
                         hw_status_string(st));
    }
    double dmax = 0.0, dmin = 0.0;
    for (int k = 0; k < c->ndelays; k++) {
        if (c->delay[k] > dmax)
            dmax = c->delay[k];
        if (c->delay[k] > 0.0 && (dmin == 0.0 || c->delay[k] < dmin))
            dmin = c->delay[k];
    }
    if (dmax > 0.0 && (st = hw_sim_enable_history(w->sim, dmax + 0.01, dmin)) < 0) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, st, "walker: cannot keep a %g s history for the delays: %s",
                         dmax + 0.01, hw_status_string(st));
    }
    return 0;
}

void hw_walker_deinit(hw_walker *w)
{
    if (w->sim)
        hw_sim_destroy(&w->sim);
    free(w->ws);
    free(w->log);
    free(w->rec);
    free(w->trace.v);
    w->trace.v = NULL;
    w->ws = NULL;
    w->log = NULL;
    w->rec = NULL;
}

const double *hw_walker_state(const hw_walker *w) { return w->sim ? hw_sim_state(w->sim) : NULL; }

int hw_walker_rec_index(const hw_walker *w, double t)
{
    int lo = 0, hi = w->nrec - 1;
    if (hi < 0)
        return -1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (w->rec[mid].t <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* Initial CE length of an Achilles junction's AP muscle at activation a: the Hill static
 * equilibrium at the MTU length the junction gives, which itself depends on l_CE (the branch
 * springs are in series).  Bisection on l_CE of the residual l_CE − l_eq(l_MTU(l_CE)), which is
 * increasing: a longer CE shortens the loaded springs' share, so the fixed point is unique. */
static double junction_equilibrium(hw_walker *w, int j, const double *q, double *y, double a)
{
    const walker_ws *ws = w->ws;
    const int i = ws->jdef[j].muscle;
    const hw_hill_params *p = &w->m->mus.m[i].p;
    double lo = 0.2 * p->l_opt, hi = 3.0 * p->l_opt;
    for (int it = 0; it < 200 && hi - lo > 1e-13 * p->l_opt; it++) {
        double mid = 0.5 * (lo + hi), leq = mid;
        hw_junction_out jo;
        y[w->off_l + i] = mid;
        walker_junction_eval(w, j, q, y, &jo);
        if (hw_hill_equilibrium(p, jo.l_mtu, a, &leq) != 0)
            leq = p->l_opt;
        if (mid - leq > 0.0)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

int hw_walker_run(hw_walker *w)
{
    const hw_walker_model *m = w->m;
    walker_ws *ws = w->ws;
    /* per-run state: a previous run's out-of-memory flag and counters, and the RHS caches */
    w->rec_oom = 0;
    w->message[0] = '\0';
    w->rhs_calls = w->snapshot_evals = w->numeric_issues = 0;
    w->t_prev_step = 0.0;
    memset(w->step_hist, 0, sizeof w->step_hist);
    memset(w->err_dom, 0, sizeof w->err_dom); /* step diagnosis: counts of this run (diag_steps kept) */
    memset(w->phase_steps, 0, sizeof w->phase_steps);
    memset(w->phase_time, 0, sizeof w->phase_time);
    w->restart_steps = 0;
    w->restart_time = w->t_restart = 0.0;
    hw_walker_rhs_start(w);
    double y0[HW_WALKER_MAX_Y];
    memset(y0, 0, sizeof y0);
    double q[HW_MAX_Q], qd[HW_MAX_Q];
    memcpy(q, m->skel.q0, sizeof q);
    memcpy(qd, m->skel.qd0, sizeof qd);
    /* stance legs (initial state of the first machine named "stance") at rest on the ground */
    const hw_ctrl *c = &m->ctrl;
    int mach = c->nmachines > 0 ? 0 : -1;
    int st_stance = mach >= 0 ? hw_ctrl_state_index(c, mach, "stance") : -1;
    for (int l = 0; l < c->nlegs; l++)
        if (m->stance_foot_at_rest && st_stance >= 0 && c->machine[mach].initial[l] == st_stance)
            stance_foot_at_rest(m, l, q, qd);
    memcpy(y0 + w->off_q, q, sizeof(double) * (size_t)w->nq);
    memcpy(y0 + w->off_qd, qd, sizeof(double) * (size_t)w->nq);
    for (int i = 0; i < m->secs.n; i++) {
        hw_sec_state_init(&w->sec[i]);
        w->sec_e_max[i] = 0.0;
        w->sec_w_pos[i] = 0.0;
        w->sec_e_prev[i] = 0.0;
        w->sec_s_release[i] = NAN;
    }
    for (int i = 0; i < w->nm; i++) {
        w->mus_metab[i] = 0.0;
        w->mus_met_prev[i] = 0.0;
    }
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        double a = m->a0[i] > 0.0 ? m->a0[i] : md->p.s_min;
        double lce = m->lce0[i];
        if (!(lce > 0.0) && ws->mus_junction[i] >= 0) {
            lce = junction_equilibrium(w, ws->mus_junction[i], q, y0, a);
        } else if (!(lce > 0.0)) {
            double lm = hw_geom_length(&md->g, q, NULL, NULL);
            if (hw_hill_equilibrium(&md->p, lm, a, &lce) != 0)
                lce = md->p.l_opt;
        }
        y0[w->off_a + i] = a;
        y0[w->off_l + i] = lce;
    }
    hw_kin_update(&m->skel, q, qd, &ws->kin);
    hw_contact_state_init(&m->contact, &w->cst, &m->skel, &ws->kin);
    /* controller: contact flags from the contact modes */
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sn[k].valid = 0;
    ws->stim_valid = 0;
    double *py = ws->py;
    for (int i = 0; i < HW_MAX_POINTS; i++)
        py[i] = 1.0;
    walker_point_heights(w, &ws->kin, py);
    if (hw_walker_prosthesis_start(w, y0) != 0) {
        snprintf(w->message, sizeof w->message, "cannot start the prosthesis controller");
        w->outcome = HW_WALKER_SOLVER;
        return HW_ERR_INVALID;
    }
    int st = hw_sim_start(w->sim, 0.0, y0);
    if (st != 0) {
        snprintf(w->message, sizeof w->message, "cannot start the integrator: %s",
                 hw_sim_message(w->sim));
        w->outcome = HW_WALKER_SOLVER;
        return st;
    }
    hw_walker_snapshots(w, 0.0, y0, 0);
    hw_ctrl_io now = ws->io[0];
    now.point_y = py;
    hw_ctrl_data_init(c, &w->cd, &now, ws->io, w->log, w->caplog);
    /* the initial states' entry actions (clutches engaged at t = 0 with zero stretch: the state
     * vector and so the integrator's start are unchanged) */
    hw_walker_do_actions(w, 0.0, y0);
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sn[k].valid = 0;
    ws->stim_valid = 0;
    w->outcome = HW_WALKER_COMPLETED;
    w->t_end = m->duration;
    w->nrec = 0;
    w->t_nonfinite = -1.0;
    walker_push_start(w);
    double t0 = now_s();
    int r = hw_sim_run(w->sim, m->duration);
    w->wall = now_s() - t0;
    hw_sim_get_stats(w->sim, &w->stats);
    if (w->rec_oom)
        return HW_ERR_NOMEM;
    if (r == HW_SIM_FAILED && w->t_nonfinite >= 0.0 && hw_sim_failure_kind(w->sim) == HW_SIM_FAIL_RHS) {
        /* CVODE gave up on repeated right-hand-side failures, and the RHS failed because the
         * derivatives were non-finite: the state left the model's domain */
        w->outcome = HW_WALKER_NONFINITE;
        w->t_end = hw_sim_time(w->sim);
        snprintf(w->message, sizeof w->message,
                 "non-finite state: non-finite derivatives from t = %.4f s on; %s", w->t_nonfinite,
                 hw_sim_message(w->sim));
    } else if (r == HW_SIM_FAILED) {
        w->outcome = HW_WALKER_SOLVER;
        w->t_end = hw_sim_time(w->sim);
        snprintf(w->message, sizeof w->message, "integrator failure at t = %.4f s: %s", w->t_end,
                 hw_sim_message(w->sim));
    } else if (r == HW_SIM_REACHED_END) {
        w->t_end = hw_sim_time(w->sim);
    }
    return 0;
}

