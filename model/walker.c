/* hillwalk — the assembled walker: one CVODE system, contact and gait events, fall detection,
 * recording.  See model/walker.h. */
#define _DEFAULT_SOURCE /* madvise(MADV_HUGEPAGE) where available (record buffer, below) */
#include "model/walker.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#define MAX_Y (2 * HW_MAX_Q + 2 * HW_MAX_MUSCLES + 2)
/* First record chunk, samples (~40 MB; 32.8 s at the default 1 ms): longer runs double it. */
#define HW_WALK_REC_CHUNK 32768

/* Muscle sensors of a snapshot (walker_ws.mus_at bits): normalised force, CE length, CE velocity. */
enum { MUS_F = 1, MUS_L = 2, MUS_V = 4 };

/* One sensor snapshot (current or delayed). */
typedef struct snap {
    double t;
    int valid;
    hw_kin kin;
    double f[HW_MAX_MUSCLES], l[HW_MAX_MUSCLES], v[HW_MAX_MUSCLES];
    double load[HW_CTRL_MAX_LEGS];
    double py[HW_MAX_POINTS];
} snap;

typedef struct walker_ws {
    hw_kin kin;
    double Q[HW_MAX_Q], qdd[HW_MAX_Q], Qm[HW_MAX_Q];
    double work[HW_MAX_Q * HW_MAX_Q + 2 * HW_MAX_Q];
    double ybuf[MAX_Y];
    snap sn[HW_CTRL_MAX_DELAYS];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    double S[HW_MAX_MUSCLES];
    double ones[HW_MAX_POINTS];
    double py[HW_MAX_POINTS];      /* point heights above the ground (controller roots) */
    int need_mus[HW_CTRL_MAX_DELAYS], need_load[HW_CTRL_MAX_DELAYS];
    int sensed[HW_CTRL_MAX_DELAYS]; /* a term other than a constant reads delay k's snapshot */
    unsigned char mus_at[HW_CTRL_MAX_DELAYS][HW_MAX_MUSCLES]; /* what of muscle i is sensed at
                                                                 delay k: MUS_F | MUS_L | MUS_V */
    int need_kin[HW_CTRL_MAX_DELAYS]; /* body angles or loads sensed: full kinematics needed */
    /* coordinates whose cos/sin the geometry of the force/velocity-sensed muscles at delay k reads */
    unsigned char cs_at[HW_CTRL_MAX_DELAYS][HW_MAX_Q];
    int point_leg[HW_CONTACT_MAX]; /* leg of each contact point, -1 */
    int ctrl_root0;                /* first root of the controller group */
    int fired[HW_CTRL_MAX_ROOTS];
    hw_hill_out hout[HW_MAX_MUSCLES];
    hw_contact_out cout;
    double timer0;
    /* Caches keyed bit for bit on the coordinates (exact: the same expressions are evaluated, only
     * not again).  FD Jacobian columns of q̇, a and l_CE leave q unchanged, and CVODE evaluates the
     * RHS, the contact roots and the controller roots at the same y. */
    int kin_valid;                 /* ws->kin holds hw_kin_update(y) for kin.q, kin.qd */
    int fact_valid, bias_valid;    /* dH (factor of M, status fact_st) / dh (bias) are at ws->kin */
    int fact_st;
    double dH[HW_MAX_Q * HW_MAX_Q], dh[HW_MAX_Q];
    int geo_valid;                 /* lm/arm below hold the muscle geometry at geo_q */
    double geo_q[HW_MAX_Q];
    double lm[HW_MAX_MUSCLES];                      /* MTU lengths, m */
    double arm[HW_MAX_MUSCLES][HW_MTU_MAX_JOINTS];  /* hw_geom_moment_arm per spanned joint */
    hw_mtu_geom_pre gpre[HW_MAX_MUSCLES];           /* hw_geom_prepare of each muscle's geometry */
    hw_hill_pre hpre[HW_MAX_MUSCLES];               /* hw_hill_prepare of each muscle's laws */
    int rec_q[2][3];               /* q index of hip/knee/ankle per leg for the record, -1 */
    /* Stimulation cache: with every delay > 0 the stimulations depend on t (delayed snapshots) and
     * the controller's discrete state only, so the RHS calls at one t (Newton iterations, FD
     * columns) share them.  Invalidated with the snapshots. */
    int stim_cacheable, stim_valid;
    hw_ctrl_plan plan;             /* compact controller terms (hw_ctrl_plan_init per run) */
    int plan_ok;
    double stim_t;
    /* Muscle cache: hout[i] (and its metabolic rate) are reused while the inputs (l_MTU, S, a, l_CE)
     * are bitwise those of the call that produced them — in an FD column only the muscles whose
     * inputs the column perturbs are evaluated again. */
    double mus_key[HW_MAX_MUSCLES][4];
    unsigned char mus_valid[HW_MAX_MUSCLES], mus_bad[HW_MAX_MUSCLES], met_valid[HW_MAX_MUSCLES];
    double met[HW_MAX_MUSCLES];
} walker_ws;

/* ws->kin at the state y: hw_kin_update, skipped when q and q̇ are bitwise those of the last
 * update; when only q̇ differs, only the velocities are recomputed (hw_kin_update_velocities, the
 * part of hw_kin_update that reads q̇, so the result is bit-identical). */
static void kin_at(const hw_walker *w, walker_ws *ws, const double *y)
{
    const hw_skeleton *s = &w->m->skel;
    const double *q = y + w->off_q, *qd = y + w->off_qd;
    const size_t nb = sizeof(double) * (size_t)w->nq;
    hw_kin *k = &ws->kin;
    if (!ws->kin_valid || memcmp(k->q, q, nb) != 0) {
        hw_kin_update(s, q, qd, k);
        ws->kin_valid = 1;
        ws->fact_valid = ws->bias_valid = 0;
        return;
    }
    if (memcmp(k->qd, qd, nb) == 0)
        return;
    hw_kin_update_velocities(s, qd, k);
    ws->bias_valid = 0;
}

/* q̈ = M⁻¹ (Q − h) at ws->kin (hw_dyn_forward bit for bit): the mass-matrix factor is kept while q
 * is unchanged and the bias while q and q̇ are (kin_at invalidates them), so FD Jacobian columns of
 * q̇ skip the CRBA and the factorisation, and those of a and l_CE the RNEA too. */
static int dyn_forward_at(const hw_walker *w, walker_ws *ws, const double *Q)
{
    const hw_skeleton *s = &w->m->skel;
    if (!ws->fact_valid) {
        ws->fact_st = hw_dyn_factor(s, &ws->kin, ws->dH, ws->dh);
        ws->fact_valid = 1;
        ws->bias_valid = 1;
    } else if (!ws->bias_valid) {
        hw_dyn_bias(s, &ws->kin, ws->dh);
        ws->bias_valid = 1;
    }
    if (ws->fact_st != 0)
        return ws->fact_st;
    return hw_dyn_solve(s, ws->dH, ws->dh, Q, ws->qdd, ws->work);
}

/* csq[k] = (cos q_k, sin q_k) of every rotational coordinate k (θ and the joints) from the segment
 * angles of k (hw_kin_update at q): q_b = angle_b − angle_parent(b) by angle subtraction. */
static void joint_cs(const hw_skeleton *s, const hw_kin *k, double (*csq)[2])
{
    csq[2][0] = k->cs[0][0];
    csq[2][1] = k->cs[0][1];
    for (int b = 1; b < s->nb; b++) {
        const int p = s->body[b].parent;
        const double cb = k->cs[b][0], sb = k->cs[b][1], cp = k->cs[p][0], sp = k->cs[p][1];
        csq[b + 2][0] = cb * cp + sb * sp;
        csq[b + 2][1] = sb * cp - cb * sp;
    }
}

/* Muscle lengths and moment arms at q = ws->kin.q (cached on q bit for bit). */
static void geometry_at(const hw_walker *w, walker_ws *ws, const double *q)
{
    const size_t nb = sizeof(double) * (size_t)w->nq;
    if (ws->geo_valid && memcmp(ws->geo_q, q, nb) == 0)
        return;
    /* cos, sin of every joint coordinate from the segment angles (q_b = angle_b − angle_parent):
     * no trigonometric call beyond the kinematics' */
    double csq[HW_MAX_Q][2];
    joint_cs(&w->m->skel, &ws->kin, csq);
    for (int i = 0; i < w->nm; i++) {
        const hw_mtu_geom *g = &w->m->mus.m[i].g;
        double dl[HW_MTU_MAX_JOINTS];
        ws->lm[i] = hw_geom_length_cs(g, &ws->gpre[i], q, (const double (*)[2])csq, dl);
        hw_geom_arms_from_dl_pre(g, &ws->gpre[i], dl, ws->arm[i]);
    }
    memcpy(ws->geo_q, q, nb);
    ws->geo_valid = 1;
}

/* Storage for the record (n samples, contents undefined: record() clears a sample before writing it).  The 1 ms record of a 20 s run is ~25 MB, written
 * once; with 4 KiB pages its first touch costs ~6600 page faults (~5 % of a run on this machine).
 * Where the system offers transparent huge pages on request, the buffer is 2 MiB aligned and
 * advised, so it faults in ~13 huge pages instead.  Freed with free(). */
static hw_walk_sample *record_alloc(size_t n)
{
#if defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    size_t bytes = n * sizeof(hw_walk_sample);
    if (bytes >= huge && n <= ((size_t)-1 - huge) / sizeof(hw_walk_sample)) {
        bytes = (bytes + huge - 1) / huge * huge;
        void *p = aligned_alloc(huge, bytes);
        if (p) {
            (void)madvise(p, bytes, MADV_HUGEPAGE); /* a hint: failure only costs page faults */
            return p; /* not zeroed: record() clears each sample it writes */
        }
    }
#endif
    return malloc(n * sizeof(hw_walk_sample));
}

const char *hw_walk_outcome_name(hw_walk_outcome o)
{
    switch (o) {
    case HW_WALK_COMPLETED:
        return "completed";
    case HW_WALK_FELL:
        return "fell";
    case HW_WALK_NONFINITE:
        return "non-finite state";
    case HW_WALK_SOLVER:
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

/* Vertical GH2010 ground force of a contact point from its position and velocity, mode-free: the
 * load sensor (the vertical law does not depend on the stick/slip state). */
static double vertical_force(const hw_contact_point *p, double ground_y, double y, double vy)
{
    double d = ground_y - y;
    if (!(d > 0.0))
        return 0.0;
    if (p->law == HW_CONTACT_GH2010) {
        double r = 1.0 - vy / p->gh.v_y;
        return r > 0.0 ? p->gh.k_y * d * r : 0.0;
    }
    double f = p->hc.k * pow(d, p->hc.n) * (1.0 + 1.5 * p->hc.c * (-vy));
    return f > 0.0 ? f : 0.0;
}

/* Fill a snapshot from a state vector y.  need_mus: 0 no muscle, else 1 + the delay index whose
 * sensed muscles are evaluated (the others keep stale values no term reads). */
static void fill_snap(const hw_walker *w, const double *y, snap *s, int need_mus, int need_load,
                      int need_kin)
{
    const hw_walker_model *m = w->m;
    if (need_kin || need_load) {
        hw_kin_update(&m->skel, y + w->off_q, y + w->off_qd, &s->kin);
    } else {
        /* coordinates only (muscle lengths and coordinate sensors read q, q̇ directly) */
        memcpy(s->kin.q, y + w->off_q, sizeof(double) * (size_t)w->nq);
        memcpy(s->kin.qd, y + w->off_qd, sizeof(double) * (size_t)w->nq);
    }
    if (need_mus) {
        /* only what the terms at this delay read (MUS_F, MUS_L, MUS_V bits): the length needs no
         * geometry, the force only F_SE(l_MTU − l_CE), the velocity the whole force balance */
        const walker_ws *wsc = w->ws;
        const unsigned char *use = wsc->mus_at[need_mus - 1];
        double csq[HW_MAX_Q][2];
        if (need_kin || need_load) {
            joint_cs(&m->skel, &s->kin, csq);
        } else {
            const unsigned char *cq = wsc->cs_at[need_mus - 1];
            for (int k = 0; k < w->nq; k++)
                if (cq[k]) {
                    csq[k][0] = cos(s->kin.q[k]);
                    csq[k][1] = sin(s->kin.q[k]);
                }
        }
        for (int i = 0; i < w->nm; i++) {
            if (!use[i])
                continue;
            const hw_muscle_def *md = &m->mus.m[i];
            double a = y[w->off_a + i], lce = y[w->off_l + i];
            if (use[i] & MUS_L)
                s->l[i] = lce / md->p.l_opt;
            if (!(use[i] & (MUS_F | MUS_V)))
                continue;
            double lm = hw_geom_length_cs(&md->g, &wsc->gpre[i], s->kin.q, (const double (*)[2])csq,
                                          NULL);
            if (use[i] & MUS_V) {
                hw_hill_out o;
                hw_hill_derivs(&md->p, lm, a, a, lce, &o);
                s->f[i] = o.F_se / md->p.Fmax;
                s->v[i] = o.v_ce / md->p.v_max;
            } else {
                s->f[i] = hw_hill_mtu_force(&md->p, lm, a, lce) / md->p.Fmax;
            }
        }
    }
    if (need_load) {
        walker_ws *ws = w->ws;
        double wt = m->mass * m->skel.gravity;
        for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
            s->load[l] = 0.0;
        for (int i = 0; i < m->contact.n; i++) {
            const hw_contact_point *p = &m->contact.pt[i];
            double pos[2], vel[2];
            hw_kin_point(&m->skel, &s->kin, p->body, p->r, pos, vel);
            int leg = ws->point_leg[i];
            if (leg >= 0)
                s->load[leg] += vertical_force(p, m->contact.ground_y, pos[1], vel[1]) / wt;
        }
    }
}

static void io_of(const hw_walker *w, snap *s, hw_ctrl_io *io)
{
    walker_ws *ws = w->ws;
    io->q = s->kin.q;
    io->qd = s->kin.qd;
    io->angle = s->kin.angle;
    io->omega = s->kin.omega;
    io->point_y = ws->ones;
    io->mus_f = s->f;
    io->mus_l = s->l;
    io->mus_v = s->v;
    io->load = s->load;
}

/* Snapshots for every delay at time t (current state y for delay 0); sensed_only: only those of
 * the delays a non-constant term reads (ws->sensed: the stimulation's inputs; a constant term's
 * delay is never read), the others keep stale contents. */
static void snapshots(hw_walker *w, double t, const double *y, int sensed_only)
{
    walker_ws *ws = w->ws;
    const hw_ctrl *c = &w->m->ctrl;
    for (int k = 0; k < c->ndelays; k++) {
        if (sensed_only && !ws->sensed[k])
            continue;
        snap *s = &ws->sn[k];
        int nm = ws->need_mus[k] ? k + 1 : 0; /* 1 + delay index, 0 = no muscle sensed */
        if (c->delay[k] == 0.0) {
            fill_snap(w, y, s, nm, ws->need_load[k], ws->need_kin[k]);
        } else if (!s->valid || s->t != t) {
            hw_sim_history_eval(w->sim, t - c->delay[k], ws->ybuf);
            fill_snap(w, ws->ybuf, s, nm, ws->need_load[k], ws->need_kin[k]);
            s->t = t;
            s->valid = 1;
            w->snapshot_evals++;
        }
        io_of(w, s, &ws->io[k]);
    }
}

/* Generalised forces of the joint limits / ligaments and the engaged clutches added to Q (after
 * the muscles', in this order: the RHS and the record sum them alike). */
static int passive_torques(const hw_walker *w, const hw_kin *k, double *Q)
{
    const hw_walker_model *m = w->m;
    int bad = 0;
    for (int i = 0; i < m->secs.ns; i++) {
        const hw_spring_def *sd = &m->secs.spring[i];
        int b = sd->body;
        double th = hw_kin_clinical_angle(&m->skel, k, b);
        double thd = m->skel.body[b].joint_sign * k->qd[b + 2];
        hw_spring_out so;
        bad |= hw_spring_eval(sd, th, thd, &so);
        hw_spring_add_torque(sd, &m->skel, so.tau, Q);
    }
    /* engaged clutches (Eq. 2.1-2.3: pull-only spring from the angles at engagement) */
    for (int i = 0; i < m->secs.n; i++) {
        if (!w->sec[i].engaged)
            continue;
        const hw_sec_def *d = &m->secs.sec[i];
        double th[HW_SEC_MAX_JOINTS], thd[HW_SEC_MAX_JOINTS];
        hw_sec_out so;
        hw_sec_angles(d, &m->skel, k->q, k->qd, th, thd);
        bad |= hw_sec_eval(d, &w->sec[i], th, thd, &so);
        hw_sec_add_torques(d, &m->skel, &so, Q);
    }
    return bad;
}

/* The RHS's muscle part: Hill derivatives (cached per muscle on its inputs), their torques, then
 * passive_torques, all into Q; ȧ, l̇_CE and the two energy rates into ydot. */
static int passive_and_muscle(hw_walker *w, const double *y, double *Q, double *ydot)
{
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    const hw_kin *k = &ws->kin;
    int bad = 0;
    double pmet = 0.0, pwork = 0.0;
    geometry_at(w, ws, k->q);
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        hw_hill_out *o = &ws->hout[i];
        const double key[4] = {ws->lm[i], ws->S[i], y[w->off_a + i], y[w->off_l + i]};
        if (!ws->mus_valid[i] || memcmp(ws->mus_key[i], key, sizeof key) != 0) {
            ws->mus_bad[i] = (unsigned char)(hw_hill_derivs_pre(&md->p, &ws->hpre[i], key[0], key[1],
                                                                key[2], key[3], o) != 0);
            memcpy(ws->mus_key[i], key, sizeof key);
            ws->mus_valid[i] = 1;
            ws->met_valid[i] = 0;
        }
        bad |= ws->mus_bad[i];
        hw_geom_add_torques_arms(&md->g, ws->arm[i], o->F_se, Q); /* with the cached arms */
        if (ydot) {
            ydot[w->off_a + i] = o->da;
            ydot[w->off_l + i] = o->dl_ce;
            if (!ws->met_valid[i]) {
                hw_metab_in in = hw_metab_in_from(o, key[2], key[3]);
                ws->met[i] = hw_metab_rate_pre(m->mus.metab, &md->p, &ws->hpre[i], &in, o->v_n);
                ws->met_valid[i] = 1;
            }
            pmet += ws->met[i];
            double p = -o->F_ce * o->v_ce;
            pwork += p > 0.0 ? p : 0.0;
        }
    }
    bad |= passive_torques(w, k, Q);
    if (ydot) {
        ydot[w->off_e] = pmet;
        ydot[w->off_e + 1] = pwork;
    }
    return bad;
}

static int walker_rhs(double t, const double *y, double *ydot, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    w->rhs_calls++;
    kin_at(w, ws, y);
    if (!ws->stim_cacheable || !ws->stim_valid || ws->stim_t != t) {
        snapshots(w, t, y, 1);
        if (ws->plan_ok)
            hw_ctrl_stimulation_plan(&ws->plan, &w->cd, ws->io, ws->S);
        else
            hw_ctrl_stimulation(&m->ctrl, &w->cd, ws->io, ws->S);
        ws->stim_t = t;
        ws->stim_valid = 1;
    }
    double *Q = ws->Q;
    for (int i = 0; i < w->nq; i++)
        Q[i] = 0.0;
    int bad = passive_and_muscle(w, y, Q, ydot);
    bad |= hw_contact_eval(&m->contact, &w->cst, &m->skel, &ws->kin, NULL, Q);
    int st = dyn_forward_at(w, ws, Q);
    for (int i = 0; i < w->nq; i++) {
        ydot[w->off_q + i] = y[w->off_qd + i];
        ydot[w->off_qd + i] = ws->qdd[i];
    }
    if (st != 0 || bad || !hw_all_finite(ydot, w->ny)) {
        w->numeric_issues++;
        if (w->t_nonfinite < 0.0)
            w->t_nonfinite = t;
        return 1;
    }
    return 0;
}

/* ---- events --------------------------------------------------------------------------------- */

static int contact_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    kin_at(w, ws, y);
    hw_contact_roots(&w->m->contact, &w->cst, &w->m->skel, &ws->kin, g);
    return 0;
}

/* Heights above the ground of the controller's heel and ball points (others 1). */
static void point_heights(const hw_walker *w, const hw_kin *k, double *py)
{
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
    for (int l = 0; l < c->nlegs; l++) {
        int pts[2] = {c->leg[l].heel, c->leg[l].ball};
        for (int j = 0; j < 2; j++) {
            const hw_point_def *pd = &m->skel.point[pts[j]];
            double pos[2], vel[2];
            hw_kin_point(&m->skel, k, pd->body, pd->r, pos, vel);
            py[pts[j]] = pos[1] - m->contact.ground_y;
        }
    }
}

static int ctrl_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    kin_at(w, ws, y);
    hw_ctrl_io io = {0};
    io.q = ws->kin.q;
    io.qd = ws->kin.qd;
    point_heights(w, &ws->kin, ws->py);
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
    kin_at(w, ws, y);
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
    kin_at(w, ws, y);
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sn[k].valid = 0;
    ws->stim_valid = 0;
    snapshots(w, t, y, 0); /* every delay: latches and the gait logic read io */
    int made = hw_ctrl_handle(c, &w->cd, t, ws->fired, ws->io);
    /* No transition made (a gait event that is only counted and logged): states, latches (set on
     * entry only) and queued actions, everything the RHS reads, are unchanged. */
    if (made == 0)
        return HW_SIM_UNCHANGED;
    /* entry actions of the states entered: engage (equilibrium = current angles) or release a
     * clutch; names were resolved against secs: when the model was loaded */
    for (int a = 0; a < w->cd.npending; a++) {
        int i = hw_walker_action_sec(w->m, &w->cd.pending[a], w->cd.pending_leg[a], NULL, 0);
        if (i < 0)
            continue;
        const hw_sec_def *d = &w->m->secs.sec[i];
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_angles(d, &w->m->skel, ws->kin.q, NULL, th, NULL);
        if (w->cd.pending[a].engage)
            hw_sec_engage(d, &w->sec[i], th, t);
        else
            hw_sec_release(d, &w->sec[i], th, t);
    }
    return HW_SIM_CONTINUE;
}

/* Clutch release roots: the stretch of every engaged SEC (falling through 0), 1 when disengaged. */
static int sec_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    kin_at(w, ws, y);
    for (int i = 0; i < m->secs.n; i++) {
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_angles(&m->secs.sec[i], &m->skel, ws->kin.q, NULL, th, NULL);
        g[i] = hw_sec_root(&m->secs.sec[i], &w->sec[i], th);
    }
    return 0;
}

static int sec_handler(double t, double *y, const int *fired, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    int changed = 0;
    kin_at(w, ws, y);
    for (int i = 0; i < m->secs.n; i++) {
        if (!fired[i] || !w->sec[i].engaged)
            continue;
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_angles(&m->secs.sec[i], &m->skel, ws->kin.q, NULL, th, NULL);
        w->sec_s_release[i] = hw_sec_root(&m->secs.sec[i], &w->sec[i], th);
        hw_sec_on_root(&w->sec[i], t);
        changed = 1;
    }
    return changed ? HW_SIM_CONTINUE : HW_SIM_UNCHANGED;
}

/* Step diagnosis (hw_walker.diag_steps, walker.h). */
static void diag_step(hw_walker *w, double t, double h)
{
    walker_ws *ws = w->ws;
    double e[HW_WALK_DIAG_MAX];
    if (w->ny > HW_WALK_DIAG_MAX || hw_sim_weighted_errors(w->sim, e) != 0)
        return;
    int imax = -1;
    double emax = 0.0;
    for (int i = 0; i < w->ny; i++)
        if (e[i] > emax) {
            emax = e[i];
            imax = i;
        }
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
    if (!hw_all_finite(y, w->ny)) {
        w->outcome = HW_WALK_NONFINITE;
        w->t_end = t;
        snprintf(w->message, sizeof w->message, "non-finite state at t = %.4f s", t);
        return HW_SIM_STOP;
    }
    double hip = y[w->off_q + 1];
    double th = y[w->off_q + 2];
    if (hip < w->m->fall_height || fabs(th) > 1.2) {
        w->outcome = HW_WALK_FELL;
        w->t_end = t;
        snprintf(w->message, sizeof w->message,
                 "fell at t = %.3f s: hip height %.3f m (threshold %.3f m), trunk angle %.1f deg", t,
                 hip, w->m->fall_height, th / HW_DEG);
        return HW_SIM_STOP;
    }
    return HW_SIM_CONTINUE;
}

/* Recording at output times. */
static int record(double t, const double *y, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    if (w->nrec >= w->caprec) {
        /* grow the record (outside the RHS: output callback); failure stops the run cleanly */
        size_t cap = (size_t)w->caprec * 2;
        hw_walk_sample *p = cap <= (size_t)INT_MAX && cap <= SIZE_MAX / sizeof *p
                                ? realloc(w->rec, cap * sizeof *p)
                                : NULL;
        if (!p) {
            w->rec_oom = 1;
            snprintf(w->message, sizeof w->message,
                     "out of memory: cannot grow the %g ms record beyond %d samples at t = %.3f s",
                     1e3 * m->output_dt, w->caprec, t);
            return HW_SIM_STOP;
        }
        w->rec = p;
        w->caprec = (int)cap;
    }
    hw_walk_sample *s = &w->rec[w->nrec++];
    memset(s, 0, sizeof *s); /* the buffer is not zeroed (record_alloc); grf/cop accumulate */
    s->t = t;
    kin_at(w, ws, y);
    memcpy(s->q, ws->kin.q, sizeof s->q);
    memcpy(s->qd, ws->kin.qd, sizeof s->qd);
    /* Joint moments: muscles (MTU force F_SE from l_MTU and l_CE alone: the stimulation, the
     * delayed snapshots and the force-velocity balance do not enter it), then limits and clutches,
     * summed in the RHS's order.  The snapshot and stimulation caches are left as the RHS left
     * them. */
    for (int i = 0; i < w->nq; i++)
        ws->Qm[i] = 0.0;
    geometry_at(w, ws, ws->kin.q);
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        s->force[i] = hw_hill_mtu_force(&md->p, ws->lm[i], y[w->off_a + i], y[w->off_l + i]);
        hw_geom_add_torques_arms(&md->g, ws->arm[i], s->force[i], ws->Qm);
    }
    passive_torques(w, &ws->kin, ws->Qm);
    for (int i = 0; i < m->secs.n; i++) {
        if (!w->sec[i].engaged)
            continue;
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_out so;
        hw_sec_angles(&m->secs.sec[i], &m->skel, ws->kin.q, NULL, th, NULL);
        if (hw_sec_eval(&m->secs.sec[i], &w->sec[i], th, NULL, &so) == 0 &&
            so.energy > w->sec_e_max[i])
            w->sec_e_max[i] = so.energy;
    }
    for (int i = 0; i < w->nm; i++)
        s->act[i] = y[w->off_a + i];
    hw_contact_eval(&m->contact, &w->cst, &m->skel, &ws->kin, &ws->cout, NULL);
    double copn[2] = {0, 0};
    for (int i = 0; i < m->contact.n; i++) {
        int leg = ws->point_leg[i];
        if (leg < 0 || leg > 1)
            continue;
        s->grf[leg][0] += ws->cout.f[i][0];
        s->grf[leg][1] += ws->cout.f[i][1];
        s->cop[leg] += ws->cout.pos[i][0] * ws->cout.f[i][1];
        copn[leg] += ws->cout.f[i][1];
    }
    for (int l = 0; l < 2; l++)
        s->cop[l] = copn[l] > 1e-6 ? s->cop[l] / copn[l] : (double)NAN;
    /* moments and clinical angles per leg: bodies thigh, shank, foot of the leg (by joint names,
     * looked up once in hw_walker_init) */
    for (int l = 0; l < m->ctrl.nlegs && l < 2; l++)
        for (int j = 0; j < 3; j++) {
            int qi = ws->rec_q[l][j];
            if (qi < 3)
                continue;
            int b = qi - 2;
            double sg = m->skel.body[b].joint_sign;
            s->moment[l][j] = -sg * ws->Qm[qi];
            s->angle[l][j] = hw_kin_clinical_angle(&m->skel, &ws->kin, b);
        }
    s->metab = y[w->off_e];
    s->work_pos = y[w->off_e + 1];
    s->energy_mech = hw_kin_kinetic_energy(&m->skel, &ws->kin) +
                     hw_kin_potential_energy(&m->skel, &ws->kin);
    for (int l = 0; l < 2; l++)
        s->state[l] = m->ctrl.nmachines > 0 ? w->cd.state[0][l] : 0;
    return HW_SIM_CONTINUE;
}

/* ---- set-up ----------------------------------------------------------------------------------- */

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
    if (!hw_walk_duration_ok(m->duration) ||
        !(isfinite(m->output_dt) && m->output_dt > 0.0 && m->output_dt <= 0.1) ||
        !(m->duration / m->output_dt < (double)(INT_MAX / 4))) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "walker: run duration %g s with output_dt %g s (expected 0 < duration <= "
                         "%g s, 0 < output_dt <= 0.1 s, duration/output_dt < %d samples)",
                         m->duration, m->output_dt, HW_WALK_MAX_DURATION, INT_MAX / 4);
    }
    /* the record grows in record() (doubling); the first chunk holds the whole run up to
     * HW_WALK_REC_CHUNK samples, so a default 20 s run allocates once */
    {
        double need = ceil(m->duration / m->output_dt) + 16.0;
        w->caprec = need < (double)HW_WALK_REC_CHUNK ? (int)need : HW_WALK_REC_CHUNK;
    }
    w->rec = record_alloc((size_t)w->caprec);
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
    /* The stimulations depend on the state at t only through snapshots of delay 0 that a
     * non-constant term reads (a constant term, such as GH2010's pre-stimulations, has delay 0 but
     * reads nothing): without such a term they are a function of t and the controller's discrete
     * state, and the RHS calls at one t share them. */
    ws->stim_cacheable = 1;
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sensed[k] = 0;
    for (int i = 0; i < c->nterms; i++)
        if (c->term[i].sensor != HW_SENS_CONST && c->term[i].delay >= 0 &&
            c->term[i].delay < HW_CTRL_MAX_DELAYS)
            ws->sensed[c->term[i].delay] = 1;
    for (int k = 0; k < c->ndelays; k++)
        if (c->delay[k] == 0.0 && ws->sensed[k])
            ws->stim_cacheable = 0;
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_term *t = &c->term[i];
        if (t->sensor == HW_SENS_FORCE || t->sensor == HW_SENS_LENGTH ||
            t->sensor == HW_SENS_VELOCITY) {
            ws->need_mus[t->delay] = 1;
            ws->mus_at[t->delay][t->source] |= (unsigned char)(t->sensor == HW_SENS_FORCE    ? MUS_F
                                                               : t->sensor == HW_SENS_LENGTH ? MUS_L
                                                                                             : MUS_V);
        }
        if (t->sensor == HW_SENS_FORCE || t->sensor == HW_SENS_VELOCITY) {
            const hw_mtu_geom *g = &m->mus.m[t->source].g;
            for (int j = 0; j < g->nj; j++)
                if (g->j[j].kind == HW_ARM_COS)
                    ws->cs_at[t->delay][g->j[j].q] = 1;
        }
        if (t->sensor == HW_SENS_LOAD || t->scale_load)
            ws->need_load[t->delay] = 1;
        if (t->sensor == HW_SENS_BODY)
            ws->need_kin[t->delay] = 1;
    }

    w->sim = hw_sim_create(&m->cfg, walker_rhs, w, err, n);
    if (!w->sim) {
        hw_walker_deinit(w);
        return HW_ERR_SOLVER;
    }
    w->off_q = hw_sim_add_part(w->sim, "q", w->nq);
    w->off_qd = hw_sim_add_part(w->sim, "qd", w->nq);
    w->off_a = w->nm ? hw_sim_add_part(w->sim, "activation", w->nm) : w->off_qd + w->nq;
    w->off_l = w->nm ? hw_sim_add_part(w->sim, "lce", w->nm) : w->off_a;
    w->off_e = hw_sim_add_part(w->sim, "energy", 2);
    w->ny = hw_sim_size(w->sim);
    if (w->off_q < 0 || w->off_qd < 0 || w->off_a < 0 || w->off_l < 0 || w->off_e < 0 ||
        w->ny > MAX_Y) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_LIMIT, "walker: cannot lay out the state vector");
    }
    /* Jacobian pattern: q̇ rows ← q̇; q̈ rows ← q, q̇, l_CE; ȧ ← a; l̇_CE ← a, l_CE, q.
     * The energy quadratures feed nothing back, so their rows' off-diagonal entries (Ė ← a, l_CE and
     * the spanned q, the columns of the l̇_CE rows) only move their own Newton corrections; they are
     * left out of the Newton matrix (declaring them makes those 34 columns pairwise conflict: 35
     * colours instead of 32, walker-speed-muscle.md).  Their diagonal, though, must not pick up
     * that dependence: each l̇_CE row is declared on the energy columns (true value 0), so an energy
     * column never shares a colour with a column the energy rows depend on, and its FD diagonal is
     * the true 0 (before, it shared colour 0 with every a column: |h·J_ee| up to 4.6e4). */
    hw_sim_depends(w->sim, w->off_q, w->nq, w->off_qd, w->nq);
    hw_sim_depends(w->sim, w->off_qd, w->nq, w->off_q, 2 * w->nq);
    if (w->nm) {
        hw_sim_depends(w->sim, w->off_qd, w->nq, w->off_l, w->nm);
        for (int i = 0; i < w->nm; i++) {
            int cols[16];
            int nc = hw_muscle_pattern(&m->mus.m[i].g, w->off_a + i, w->off_l + i, w->off_q, cols,
                                       16);
            for (int k = 0; k < nc; k++)
                hw_sim_depends(w->sim, w->off_l + i, 1, cols[k], 1);
            hw_sim_depends(w->sim, w->off_l + i, 1, w->off_e, 2); /* colouring only (see above) */
        }
    }
    /* per-part absolute tolerances */
    {
        int off[5] = {w->off_q, w->off_qd, w->off_a, w->off_l, w->off_e};
        int len[5] = {w->nq, w->nq, w->nm, w->nm, 2};
        for (int k = 0; k < 5; k++)
            if (m->atol_part[k] > 0.0 && len[k] > 0)
                hw_sim_set_atol(w->sim, off[k], len[k], m->atol_part[k]);
    }
    /* events */
    int ncr = hw_contact_num_roots(&m->contact);
    if (ncr > 0) {
        int dir[3 * HW_CONTACT_MAX];
        for (int i = 0; i < ncr; i++)
            dir[i] = 0;
        hw_sim_add_events(w->sim, ncr, dir, contact_roots, contact_handler, w);
    }
    if (c->nroots > 0) {
        int dir[HW_CTRL_MAX_ROOTS];
        hw_ctrl_root_dirs(c, dir);
        hw_sim_add_events(w->sim, c->nroots, dir, ctrl_roots, ctrl_handler, w);
    }
    if (m->secs.n > 0) { /* clutch release events (none for GH2010: its event groups unchanged) */
        int dir[HW_MAX_SECS];
        for (int i = 0; i < m->secs.n; i++)
            dir[i] = -1;
        hw_sim_add_events(w->sim, m->secs.n, dir, sec_roots, sec_handler, w);
    }
    hw_sim_set_step_callback(w->sim, step_check, w);
    hw_sim_set_output(w->sim, m->output_dt, record, w);
    double dmax = 0.0, dmin = 0.0;
    for (int k = 0; k < c->ndelays; k++) {
        if (c->delay[k] > dmax)
            dmax = c->delay[k];
        if (c->delay[k] > 0.0 && (dmin == 0.0 || c->delay[k] < dmin))
            dmin = c->delay[k];
    }
    if (dmax > 0.0 && hw_sim_enable_history(w->sim, dmax + 0.01, dmin) != 0) {
        hw_walker_deinit(w);
        return hw_errorf(err, n, HW_ERR_SOLVER, "walker: cannot enable the history");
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
    w->ws = NULL;
    w->log = NULL;
    w->rec = NULL;
}

const double *hw_walker_state(const hw_walker *w) { return w->sim ? hw_sim_state(w->sim) : NULL; }

int hw_walker_run(hw_walker *w)
{
    const hw_walker_model *m = w->m;
    walker_ws *ws = w->ws;
    /* per-run state: a previous run's out-of-memory flag and the caches (the muscle cache is keyed
     * on its inputs, not on the muscle parameters, which a caller may change between runs) */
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
    ws->kin_valid = 0;
    ws->geo_valid = 0;
    for (int i = 0; i < w->nm; i++) { /* geometry and Hill constants of this run's parameters */
        hw_geom_prepare(&m->mus.m[i].g, &ws->gpre[i]);
        hw_hill_prepare(&m->mus.m[i].p, &ws->hpre[i]);
    }
    ws->plan_ok = hw_ctrl_plan_init(&m->ctrl, &ws->plan) == 0; /* this run's gains */
    ws->stim_valid = 0;
    memset(ws->mus_valid, 0, sizeof ws->mus_valid);
    memset(ws->met_valid, 0, sizeof ws->met_valid);
    double y0[MAX_Y];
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
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        double a = m->a0[i] > 0.0 ? m->a0[i] : md->p.s_min;
        double lce = m->lce0[i];
        if (!(lce > 0.0)) {
            double lm = hw_geom_length(&md->g, q, NULL, NULL, NULL);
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
    point_heights(w, &ws->kin, py);
    int st = hw_sim_start(w->sim, 0.0, y0);
    if (st != 0) {
        snprintf(w->message, sizeof w->message, "cannot start the integrator: %s",
                 hw_sim_message(w->sim));
        w->outcome = HW_WALK_SOLVER;
        return st;
    }
    snapshots(w, 0.0, y0, 0);
    hw_ctrl_io now = ws->io[0];
    now.point_y = py;
    hw_ctrl_data_init(c, &w->cd, &now, ws->io, w->log, w->caplog);
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        ws->sn[k].valid = 0;
    ws->stim_valid = 0;
    w->outcome = HW_WALK_COMPLETED;
    w->t_end = m->duration;
    w->nrec = 0;
    w->t_nonfinite = -1.0;
    for (int i = 0; i < m->secs.n; i++) {
        hw_sec_state_init(&w->sec[i]);
        w->sec_e_max[i] = 0.0;
        w->sec_s_release[i] = NAN;
    }
    double t0 = now_s();
    int r = hw_sim_run(w->sim, m->duration);
    w->wall = now_s() - t0;
    hw_sim_get_stats(w->sim, &w->stats);
    if (w->rec_oom)
        return HW_ERR_NOMEM;
    if (r == HW_SIM_FAILED && w->t_nonfinite >= 0.0 && hw_sim_failure_kind(w->sim) == HW_SIM_FAIL_RHS) {
        /* CVODE gave up on repeated right-hand-side failures, and the RHS failed because the
         * derivatives were non-finite: the state left the model's domain */
        w->outcome = HW_WALK_NONFINITE;
        w->t_end = hw_sim_time(w->sim);
        snprintf(w->message, sizeof w->message,
                 "non-finite state: non-finite derivatives from t = %.4f s on; %s", w->t_nonfinite,
                 hw_sim_message(w->sim));
    } else if (r == HW_SIM_FAILED) {
        w->outcome = HW_WALK_SOLVER;
        w->t_end = hw_sim_time(w->sim);
        snprintf(w->message, sizeof w->message, "integrator failure at t = %.4f s: %s", w->t_end,
                 hw_sim_message(w->sim));
    } else if (r == HW_SIM_REACHED_END) {
        w->t_end = hw_sim_time(w->sim);
    }
    return 0;
}
