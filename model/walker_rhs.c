/* hillwalk — the walker's right-hand side: sensor snapshots (current and delayed), stimulations,
 * muscle, limit, clutch and ground forces, forward dynamics; and the Jacobian pattern it declares.
 * See model/walker.h (the ODE) and model/walker_internal.h (the work space and its caches). */
#include "model/walker_internal.h"

#include <math.h>
#include <string.h>

/* q̈ = M⁻¹ (Q − h) at ws->kin (hw_dyn_forward bit for bit): the mass-matrix factor is kept while q
 * is unchanged and the bias while q and q̇ are (walker_kin_at invalidates them), so FD Jacobian
 * columns of q̇ skip the CRBA and the factorisation, and those of a and l_CE the RNEA too. */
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

/* Fill a snapshot from a state vector y.  need_mus: 0 no muscle, else 1 + the delay index whose
 * sensed muscles are evaluated (the others keep stale values no term reads). */
static void fill_snap(const hw_walker *w, const double *y, walker_snap *s, int need_mus,
                      int need_load, int need_kin)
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
        /* only what the terms at this delay read (HW_WALKER_MUS_F, _L, _V bits): the length needs
         * no geometry, the force only F_SE(l_MTU − l_CE), the velocity the whole force balance */
        const walker_ws *wsc = w->ws;
        const unsigned char *use = wsc->mus_at[need_mus - 1];
        double csq[HW_MAX_Q][2];
        if (need_kin || need_load) {
            walker_joint_cs(&m->skel, &s->kin, csq);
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
            if (use[i] & HW_WALKER_MUS_L)
                s->l[i] = lce / md->p.l_opt;
            if (!(use[i] & (HW_WALKER_MUS_F | HW_WALKER_MUS_V)))
                continue;
            double lm;
            if (wsc->mus_junction[i] >= 0) {
                /* the AP branch of an Achilles junction: its MTU length from the junction balance
                 * at the snapshot's state (the clutch of the SEC branch as it is now) */
                hw_junction_out jo;
                walker_junction_eval(w, wsc->mus_junction[i], s->kin.q, y, &jo);
                lm = jo.l_mtu;
            } else {
                lm = hw_geom_length(&md->g, s->kin.q, (const double (*)[2])csq, NULL);
            }
            if (use[i] & HW_WALKER_MUS_V) {
                hw_hill_out o;
                hw_hill_derivs(&md->p, lm, a, a, lce, &o);
                s->f[i] = o.F_se / md->p.Fmax;
                s->v[i] = o.v_n;
            } else {
                s->f[i] = hw_hill_mtu_force(&md->p, lm, a, lce) / md->p.Fmax;
            }
        }
    }
    if (need_load) {
        /* leg load: the contact laws' vertical force, which does not depend on the stick/slip
         * state, per body weight */
        walker_ws *ws = w->ws;
        double wt = m->mass * m->skel.gravity;
        for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
            s->load[l] = 0.0;
        for (int i = 0; i < m->contact.n; i++) {
            const hw_contact_point *p = &m->contact.pt[i];
            double pos[2], vel[2];
            hw_kin_point(&m->skel, &s->kin, p->body, p->r, pos, vel);
            int leg = ws->point_leg[i];
            if (leg >= 0) {
                hw_ground_at g = hw_contact_ground_at(&m->contact, pos[0]);
                s->load[leg] += hw_contact_point_normal_force_on(p, &g, pos, vel) / wt;
            }
        }
    }
}

static void io_of(const hw_walker *w, walker_snap *s, hw_ctrl_io *io)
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
void hw_walker_snapshots(hw_walker *w, double t, const double *y, int sensed_only)
{
    walker_ws *ws = w->ws;
    const hw_ctrl *c = &w->m->ctrl;
    for (int k = 0; k < c->ndelays; k++) {
        if (sensed_only && !ws->sensed[k])
            continue;
        walker_snap *s = &ws->sn[k];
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

/* Generalised forces of the joint limits / ligaments, the engaged clutches and the controller's
 * ideal joint torques (ws->S after the stimulations) added to Q (after the muscles', in this
 * order: the RHS and the record sum them alike). */
int hw_walker_passive_torques(const hw_walker *w, const hw_kin *k, double *Q)
{
    const hw_walker_model *m = w->m;
    const walker_ws *ws = w->ws;
    int bad = 0;
    for (int i = 0; i < m->ctrl.ntorques; i++)
        Q[m->ctrl.torque_q[i]] += ws->S[m->ctrl.nmuscles + i];
    if (m->pros.on)
        Q[m->pros.ankle_q] += w->pros_Q; /* the prosthesis's held command (walker_prosthesis.c) */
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
 * hw_walker_passive_torques, all into Q; ȧ, l̇_CE and the two energy rates into ydot. */
static int passive_and_muscle(hw_walker *w, const double *y, double *Q, double *ydot)
{
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    const hw_kin *k = &ws->kin;
    int bad = 0;
    double pmet = 0.0, pwork = 0.0;
    walker_geometry_at(w, ws, k->q);
    /* Achilles junctions: the AP branch's MTU length replaces the geometric one, and the junction's
     * torques (AP and SEC branch) replace the AP's geometric torque */
    for (int j = 0; j < m->secs.nj; j++) {
        hw_junction_out jo;
        bad |= walker_junction_eval(w, j, k->q, y, &jo);
        if (ws->jdef[j].muscle >= 0)
            ws->lm[ws->jdef[j].muscle] = jo.l_mtu;
        const int si = ws->jdef[j].sec;
        hw_junction_add_torques(&ws->jdef[j], si >= 0 ? &m->secs.sec[si] : NULL, &m->skel, &jo, Q);
    }
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        hw_hill_out *o = &ws->hout[i];
        const double key[4] = {ws->lm[i], ws->S[i], y[w->off_a + i], y[w->off_l + i]};
        if (!ws->mus_valid[i] || memcmp(ws->mus_key[i], key, sizeof key) != 0) {
            ws->mus_bad[i] =
                (unsigned char)(hw_hill_derivs(&md->p, key[0], key[1], key[2], key[3], o) != 0);
            memcpy(ws->mus_key[i], key, sizeof key);
            ws->mus_valid[i] = 1;
            ws->met_valid[i] = 0;
        }
        bad |= ws->mus_bad[i];
        if (ws->mus_junction[i] < 0)
            hw_geom_add_torques_arms(&md->g, ws->arm[i], o->F_se, Q); /* with the cached arms */
        if (ydot) {
            ydot[w->off_a + i] = o->da;
            ydot[w->off_l + i] = o->dl_ce;
            if (!ws->met_valid[i]) {
                hw_metab_in in = hw_metab_in_from(o, key[2], key[3]);
                ws->met[i] = hw_metab_rate(m->mus.metab, &md->p, &in);
                ws->met_valid[i] = 1;
            }
            pmet += ws->met[i];
            double p = -o->F_ce * o->v_ce;
            pwork += p > 0.0 ? p : 0.0;
        }
    }
    bad |= hw_walker_passive_torques(w, k, Q);
    if (ydot) {
        ydot[w->off_e] = pmet;
        ydot[w->off_e + 1] = pwork;
    }
    return bad;
}

int hw_walker_rhs(double t, const double *y, double *ydot, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    w->rhs_calls++;
    walker_kin_at(w, ws, y);
    if (!ws->stim_cacheable || !ws->stim_valid || ws->stim_t != t) {
        hw_walker_snapshots(w, t, y, 1);
        hw_ctrl_stimulation(&m->ctrl, &w->cd, ws->io, ws->S);
        ws->stim_t = t;
        ws->stim_valid = 1;
    }
    double *Q = ws->Q;
    for (int i = 0; i < w->nq; i++)
        Q[i] = 0.0;
    int bad = passive_and_muscle(w, y, Q, ydot);
    bad |= hw_contact_eval(&m->contact, &w->cst, &m->skel, &ws->kin, NULL, Q);
    walker_push_force(w, &ws->kin, Q);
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

/* ---- set-up ---------------------------------------------------------------------------------- */

void hw_walker_rhs_sensors(hw_walker *w)
{
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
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
            ws->mus_at[t->delay][t->source] |=
                (unsigned char)(t->sensor == HW_SENS_FORCE    ? HW_WALKER_MUS_F
                                : t->sensor == HW_SENS_LENGTH ? HW_WALKER_MUS_L
                                                              : HW_WALKER_MUS_V);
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
}

/* Each hw_sim_depends call of the pattern, its status checked. */
static int depends(hw_walker *w, int r0, int nr, int c0, int nc, char *err, size_t n)
{
    int st = hw_sim_depends(w->sim, r0, nr, c0, nc);
    if (st < 0)
        return hw_errorf(err, n, st, "walker: Jacobian pattern: rows %d+%d on columns %d+%d: %s",
                         r0, nr, c0, nc, hw_status_string(st));
    return 0;
}

int hw_walker_rhs_pattern(hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    /* Jacobian pattern: q̇ rows ← q̇; q̈ rows ← q, q̇, l_CE; ȧ ← a; l̇_CE ← a, l_CE, q.
     * The energy quadratures feed nothing back, so their rows' off-diagonal entries (Ė ← a, l_CE and
     * the spanned q, the columns of the l̇_CE rows) only move their own Newton corrections; they are
     * left out of the Newton matrix (declaring them makes those 34 columns pairwise conflict: 35
     * colours instead of 32).  Their diagonal, though, must not pick up that dependence: each l̇_CE
     * row is declared on the energy columns (true value 0), so an energy column never shares a
     * colour with a column the energy rows depend on, and its FD diagonal is the true 0 (otherwise
     * it would share colour 0 with every a column: |h·J_ee| up to 4.6e4). */
    int st;
    if ((st = depends(w, w->off_q, w->nq, w->off_qd, w->nq, err, n)) ||
        (st = depends(w, w->off_qd, w->nq, w->off_q, 2 * w->nq, err, n)))
        return st;
    if (w->nm && (st = depends(w, w->off_qd, w->nq, w->off_l, w->nm, err, n)))
        return st;
    for (int i = 0; i < w->nm; i++) {
        int cols[16];
        int nc = hw_muscle_pattern(&m->mus.m[i].g, w->off_a + i, w->off_l + i, w->off_q, cols, 16);
        if (nc < 0)
            return hw_errorf(err, n, nc, "walker: Jacobian pattern of muscle '%s': %s",
                             m->mus.m[i].name, hw_status_string(nc));
        for (int k = 0; k < nc; k++)
            if ((st = depends(w, w->off_l + i, 1, cols[k], 1, err, n)))
                return st;
        if ((st = depends(w, w->off_l + i, 1, w->off_e, 2, err, n))) /* colouring only (above) */
            return st;
    }
    /* an Achilles junction's AP branch: its l̇_CE also depends on the SEC branch's joints */
    const walker_ws *ws = w->ws;
    for (int j = 0; j < m->secs.nj; j++) {
        const hw_junction_def *jd = &ws->jdef[j];
        if (jd->muscle < 0 || jd->sec < 0)
            continue;
        const hw_sec_def *sd = &m->secs.sec[jd->sec];
        for (int k = 0; k < sd->nj; k++)
            if ((st = depends(w, w->off_l + jd->muscle, 1, w->off_q + sd->body[k] + 2, 1, err, n)))
                return st;
    }
    /* stimulations read at delay 0 from a non-constant sensor: ȧ then depends on the state now */
    const hw_ctrl *c = &m->ctrl;
    for (int i = 0; i < c->nterms; i++) {
        const hw_ctrl_term *t = &c->term[i];
        if (t->muscle >= c->nmuscles || t->sensor == HW_SENS_CONST || c->delay[t->delay] != 0.0)
            continue;
        if ((st = depends(w, w->off_a + t->muscle, 1, w->off_q, 2 * w->nq, err, n)) ||
            (w->nm && (st = depends(w, w->off_a + t->muscle, 1, w->off_a, 2 * w->nm, err, n))))
            return st;
    }
    return 0;
}

void hw_walker_rhs_start(hw_walker *w)
{
    walker_ws *ws = w->ws;
    /* the caches are keyed on their inputs, not on the model's parameters, which a caller may
     * change between runs (and finalize): nothing is kept from a previous run */
    ws->kin_valid = 0;
    ws->geo_valid = 0;
    ws->stim_valid = 0;
    ws->jac_ready = 0;
    memset(ws->mus_valid, 0, sizeof ws->mus_valid);
    memset(ws->met_valid, 0, sizeof ws->met_valid);
    hw_walker_junctions_start(w);
}

void hw_walker_junctions_start(hw_walker *w)
{
    const hw_walker_model *m = w->m;
    walker_ws *ws = w->ws;
    memset(ws->mus_junction, -1, sizeof ws->mus_junction);
    memset(ws->sec_junction, -1, sizeof ws->sec_junction);
    for (int j = 0; j < m->secs.nj; j++) {
        hw_junction_def *jd = &ws->jdef[j];
        *jd = m->secs.junction[j];
        if (jd->muscle >= 0 && jd->muscle_kind == HW_JUNCTION_MUSCLE_CE) {
            /* the AP series element as the muscle has it now (a parameter may have changed) */
            const hw_hill_params *p = &m->mus.m[jd->muscle].p;
            jd->k_se = p->k_se;
            jd->l_slack = p->l_slack;
            if (jd->path_ref_auto)
                jd->path_ref = jd->l_achilles + p->l_opt + p->l_slack;
            ws->mus_junction[jd->muscle] = (signed char)j;
        }
        if (jd->sec >= 0)
            ws->sec_junction[jd->sec] = (signed char)j;
    }
}
