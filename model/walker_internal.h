/* hillwalk — private to model/walker*.c: the run's work space (caches of the right-hand side,
 * sensor snapshots) and the helpers the RHS, the events and the record share.
 *
 *   walker.c         init, run, deinit
 *   walker_rhs.c     right-hand side, sensor snapshots, Jacobian pattern
 *   walker_jac.c     the analytic Jacobian columns (integrator.jacobian: analytic)
 *   walker_events.c  contact / controller / clutch roots and handlers, per-step checks
 *   walker_record.c  the output callback (one hw_walker_sample per output time)
 *   walker_load.c    the model file;  walker_params.c  parameters by path, derived constants
 *
 * The helpers called on every RHS or root evaluation are static inline here, so that each file
 * inlines them as the single walker.c did. */
#ifndef HW_WALKER_INTERNAL_H
#define HW_WALKER_INTERNAL_H

#include <stddef.h>
#include <string.h>

#include "core/doc.h"
#include "model/walker.h"

/* Largest state vector: q, q̇, a, l_CE and the two energy quadratures. */
#define HW_WALKER_MAX_Y (2 * HW_MAX_Q + 2 * HW_MAX_MUSCLES + 2)

/* Muscle sensors of a snapshot (walker_ws.mus_at bits): normalised force, CE length, CE velocity. */
enum { HW_WALKER_MUS_F = 1, HW_WALKER_MUS_L = 2, HW_WALKER_MUS_V = 4 };

/* One sensor snapshot (current or delayed). */
typedef struct walker_snap {
    double t;
    int valid;
    hw_kin kin;
    double f[HW_MAX_MUSCLES], l[HW_MAX_MUSCLES], v[HW_MAX_MUSCLES];
    double load[HW_CTRL_MAX_LEGS];
    double py[HW_MAX_POINTS];
} walker_snap;

typedef struct walker_ws {
    hw_kin kin;
    double Q[HW_MAX_Q], qdd[HW_MAX_Q], Qm[HW_MAX_Q];
    double work[HW_MAX_Q * HW_MAX_Q + 2 * HW_MAX_Q];
    double ybuf[HW_WALKER_MAX_Y];
    walker_snap sn[HW_CTRL_MAX_DELAYS];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    double S[HW_MAX_MUSCLES];      /* stimulations, then the ideal joint torques (control.h) */
    double ones[HW_MAX_POINTS];
    double py[HW_MAX_POINTS];      /* point heights above the ground (controller roots) */
    int need_mus[HW_CTRL_MAX_DELAYS], need_load[HW_CTRL_MAX_DELAYS];
    int sensed[HW_CTRL_MAX_DELAYS]; /* a term other than a constant reads delay k's snapshot */
    unsigned char mus_at[HW_CTRL_MAX_DELAYS][HW_MAX_MUSCLES]; /* what of muscle i is sensed at
                                                                 delay k: HW_WALKER_MUS_* bits */
    int need_kin[HW_CTRL_MAX_DELAYS]; /* body angles or loads sensed: full kinematics needed */
    /* coordinates whose cos/sin the geometry of the force/velocity-sensed muscles at delay k reads */
    unsigned char cs_at[HW_CTRL_MAX_DELAYS][HW_MAX_Q];
    int point_leg[HW_CONTACT_MAX]; /* leg of each contact point, -1 */
    int fired[HW_CTRL_MAX_ROOTS];
    hw_hill_out hout[HW_MAX_MUSCLES];
    hw_contact_out cout;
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
    int rec_q[2][3];               /* q index of hip/knee/ankle per leg for the record, -1 */
    /* Stimulation cache: with every delay > 0 the stimulations depend on t (delayed snapshots) and
     * the controller's discrete state only, so the RHS calls at one t (Newton iterations, FD
     * columns) share them.  Invalidated with the snapshots. */
    int stim_cacheable, stim_valid;
    double stim_t;
    /* Muscle cache: hout[i] (and its metabolic rate) are reused while the inputs (l_MTU, S, a, l_CE)
     * are bitwise those of the call that produced them — in an FD column only the muscles whose
     * inputs the column perturbs are evaluated again. */
    double mus_key[HW_MAX_MUSCLES][4];
    unsigned char mus_valid[HW_MAX_MUSCLES], mus_bad[HW_MAX_MUSCLES], met_valid[HW_MAX_MUSCLES];
    double met[HW_MAX_MUSCLES];
    /* Achilles junctions (m->secs.junction): this run's definitions, the AP series element taken
     * from the muscle's current parameters (hw_walker_rhs_start), and which junction each muscle
     * feeds (its MTU length is the junction's, its torque the junction's), -1 for none */
    hw_junction_def jdef[HW_MAX_JUNCTIONS];
    signed char mus_junction[HW_MAX_MUSCLES];
    signed char sec_junction[HW_MAX_SECS]; /* junction whose SEC branch clutch i is, -1 */
    /* analytic Jacobian (walker_jac.c): muscles whose a and l_CE columns it fills, f(t, y) scratch,
     * a zero bias (q̈ columns are M⁻¹ times a generalised-force column) */
    unsigned char jac_mus[HW_MAX_MUSCLES];
    unsigned char jac_q[HW_MAX_Q]; /* coordinates some such muscle spans: M⁻¹ e_k is needed */
    int jac_ready;                 /* the positions below are this run's (hw_sim_jac_index) */
    long jac_pos[HW_MAX_MUSCLES][3 + HW_MAX_Q]; /* (a,a), (l,a), (l,l), (q̈_k, l), −1 = none */
    double jac_f[HW_WALKER_MAX_Y], jac_zero[HW_MAX_Q], jac_Q[HW_MAX_Q];
    double jac_minv[HW_MAX_Q][HW_MAX_Q];        /* row k: M⁻¹ e_k for jac_q[k] */
} walker_ws;

/* ---- shared helpers (hot: inline) ------------------------------------------------------------ */

/* ws->kin at the state y: hw_kin_update, skipped when q and q̇ are bitwise those of the last
 * update; when only q̇ differs, only the velocities are recomputed (hw_kin_update_velocities, the
 * part of hw_kin_update that reads q̇, so the result is bit-identical). */
static inline void walker_kin_at(const hw_walker *w, walker_ws *ws, const double *y)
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

/* csq[k] = (cos q_k, sin q_k) of every rotational coordinate k (θ and the joints) from the segment
 * angles of k (hw_kin_update at q): q_b = angle_b − angle_parent(b) by angle subtraction. */
static inline void walker_joint_cs(const hw_skeleton *s, const hw_kin *k, double (*csq)[2])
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
static inline void walker_geometry_at(const hw_walker *w, walker_ws *ws, const double *q)
{
    const size_t nb = sizeof(double) * (size_t)w->nq;
    if (ws->geo_valid && memcmp(ws->geo_q, q, nb) == 0)
        return;
    /* cos, sin of every joint coordinate from the segment angles (q_b = angle_b − angle_parent):
     * no trigonometric call beyond the kinematics' */
    double csq[HW_MAX_Q][2];
    walker_joint_cs(&w->m->skel, &ws->kin, csq);
    for (int i = 0; i < w->nm; i++) {
        const hw_mtu_geom *g = &w->m->mus.m[i].g;
        double dl[HW_MTU_MAX_JOINTS];
        ws->lm[i] = hw_geom_length(g, q, (const double (*)[2])csq, dl);
        hw_geom_arms_from_dl(g, dl, ws->arm[i]);
    }
    memcpy(ws->geo_q, q, nb);
    ws->geo_valid = 1;
}

/* Solve junction j at coordinates q with AP CE lengths from y (its clutch as currently engaged or
 * not).  Returns 0 or 1 (recoverable: non-finite input, out zeroed). */
static inline int walker_junction_eval(const hw_walker *w, int j, const double *q, const double *y,
                                       hw_junction_out *out)
{
    const walker_ws *ws = w->ws;
    const hw_junction_def *jd = &ws->jdef[j];
    const hw_sec_def *sd = jd->sec >= 0 ? &w->m->secs.sec[jd->sec] : NULL;
    const hw_sec_state *ss = jd->sec >= 0 ? &w->sec[jd->sec] : NULL;
    hw_junction_in in = {0};
    hw_junction_angles(jd, sd, &w->m->skel, q, &in);
    if (jd->muscle >= 0)
        in.l_ce = y[w->off_l + jd->muscle];
    return hw_junction_solve(jd, sd, ss, &in, out);
}

/* Heights above the ground surface (vertically) of the controller's heel and ball points (others
 * 1). */
static inline void walker_point_heights(const hw_walker *w, const hw_kin *k, double *py)
{
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
    for (int l = 0; l < c->nlegs; l++) {
        int pts[2] = {c->leg[l].heel, c->leg[l].ball};
        for (int j = 0; j < 2; j++) {
            const hw_point_def *pd = &m->skel.point[pts[j]];
            double pos[2], vel[2];
            hw_kin_point(&m->skel, k, pd->body, pd->r, pos, vel);
            py[pts[j]] = hw_contact_height_above(&m->contact, pos);
        }
    }
}

/* ---- across the files ------------------------------------------------------------------------ */

/* walker_push.c: the push's parameters (hw_push_set: 0, HW_ERR_NOTFOUND or HW_ERR_INVALID with
 * "path: expected ..."; hw_push_keys: its numeric keys), the combination check, the model-file
 * section, and the run: start state, the gait-event hook of the controller's handler (seen = the
 * event's count before the handler; returns 1 if the push started now), its event group and its
 * generalised force (Q += while acting). */
extern const char *const hw_push_keys[];
void hw_push_init(hw_push *p);
int hw_push_set(hw_push *p, const char *key, double v, const char *path, char *err, size_t n);
int hw_push_check(const hw_push *p, char *err, size_t n);
int hw_push_event_parse(const char *name, int *event);
int hw_push_leg_parse(const hw_ctrl *c, const char *name, int *leg);
int hw_push_from_node(hw_push *p, const hw_node *node, const hw_ctrl *c, char *err, size_t n);
void walker_push_start(hw_walker *w);
long walker_push_seen(const hw_walker *w);
int walker_push_gait(hw_walker *w, double t, long seen);
int walker_push_events_add(hw_walker *w, char *err, size_t n);
void walker_push_force(const hw_walker *w, const hw_kin *k, double *Q);

/* walker_rhs.c */
/* The ODE right-hand side (hw_rhs_fn; user = the hw_walker). */
int hw_walker_rhs(double t, const double *y, double *ydot, void *user);
/* Scale the loaded model's lengths by lam and stiffnesses by mu (the list of hw_walker_model_load_as;
 * model/walker_participant.c); the body is built by the loader.  Call before finalize. */
void hw_walker_model_scale(hw_walker_model *m, double lam, double mu);
/* What the controller's terms read at each delay (snapshots' muscles, coordinates, loads, full
 * kinematics) and whether the stimulations may be cached per t: once per hw_walker_init. */
void hw_walker_rhs_sensors(hw_walker *w);
/* Declare the Jacobian pattern to w->sim (after the parts are laid out): 0, or the first failing
 * status with a message in err. */
int hw_walker_rhs_pattern(hw_walker *w, char *err, size_t n);
/* Per-run state of the RHS caches: invalidate them (hw_walker_run, before the initial state; the
 * model's derived constants are its finalize steps', see hw_walker_model_finalize). */
void hw_walker_rhs_start(hw_walker *w);
/* walker_jac.c */
/* Register the analytic Jacobian columns (integrator.jacobian: analytic) with w->sim: each
 * muscle's activation and CE-length columns, unless a delay-0 sensor makes the stimulations depend
 * on the state or the muscle feeds an Achilles junction (those stay finite differences).  After
 * hw_walker_rhs_pattern; 0 or a negative status with a message in err. */
int hw_walker_jac_declare(hw_walker *w, char *err, size_t n);
/* walker_events.c: execute the controller's queued entry actions (w->cd.pending) at state y and
 * clear them. */
void hw_walker_do_actions(hw_walker *w, double t, const double *y);
/* This run's Achilles junction definitions and the muscle/clutch → junction maps (ws->jdef,
 * mus_junction, sec_junction); called by hw_walker_rhs_start and before the pattern. */
void hw_walker_junctions_start(hw_walker *w);
/* Snapshots for every delay at time t into ws->sn and ws->io (see walker_rhs.c). */
void hw_walker_snapshots(hw_walker *w, double t, const double *y, int sensed_only);
/* Joint limits, ligaments and engaged clutches added to Q (after the muscles': the RHS and the
 * record sum them in the same order); nonzero if a law reported a bad value. */
int hw_walker_passive_torques(const hw_walker *w, const hw_kin *k, double *Q);

/* walker_events.c */
/* Register the contact, controller and clutch event groups (in this order) and the per-step
 * check (fall, non-finite state, step statistics) with w->sim: 0, or the first failing status with
 * a message in err. */
int hw_walker_events_add(hw_walker *w, char *err, size_t n);

/* walker_params.c */
/* Check and store one number of the model file's run:, integrator: or muscle_initial: section
 * (sec) by its key: 0, HW_ERR_NOTFOUND for an unknown key, HW_ERR_INVALID with
 * "sec.key: expected ..., got v" in err.  The loader and hw_walker_set_param share it. */
int hw_walker_section_value(hw_walker_model *m, const char *sec, const char *key, double v,
                            char *err, size_t n);

/* walker_prosthesis.c */
/* Read the model file's `prosthesis:` section (NULL: none) into m->pros: 0 or a negative status
 * with "file:line: ..." in err.  After the skeleton, the legs and the clutches. */
int hw_walker_prosthesis_read(hw_walker_model *m, const hw_node *P, char *err, size_t n);
/* Register the prosthesis's sampler with w->sim (none without a prosthesis): 0 or a negative
 * status with a message in err. */
int hw_walker_prosthesis_add(hw_walker *w, char *err, size_t n);
/* The controller's start and its sample at t = 0 from the initial state y0 (before hw_sim_start:
 * the RHS reads the held torque from t = 0 on): 0 or HW_ERR_INVALID. */
int hw_walker_prosthesis_start(hw_walker *w, const double *y0);

/* walker_record.c */
/* Storage for n record samples (contents undefined); freed with free(). */
hw_walker_sample *hw_walker_record_alloc(size_t n);
/* The output callback (hw_output_fn; user = the hw_walker): appends one sample to w->rec. */
int hw_walker_record(double t, const double *y, void *user);
/* walker_trace.c: one trace row block at the state y (after hw_walker_record's evaluation of the
 * same sample: kinematics and geometry current). */
void hw_walker_trace_record(hw_walker *w, const double *y);

#endif
