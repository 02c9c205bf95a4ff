/* hillwalk — the per-unit trace of a run (model/walker.h, hw_walker_trace): at every output time,
 * each muscle's, clutch's, ligament's and Achilles spring's stored energy, the power it delivers at
 * each joint it spans, and its lengths and forces, evaluated as the record evaluates the joint
 * moments (the same geometry, junction solution and laws), so the unit powers at a joint add up to
 * the power of the recorded moments there.  Only the Chapter 3 outputs ask for it.  The soft joint
 * limits' power at a recorded sample (hw_walker_limit_power) is computed here too, from the sample
 * alone, so that any run's record gives it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/walker_internal.h"

static void trace_layout(hw_walker *w)
{
    const hw_walker_model *m = w->m;
    hw_walker_trace *t = &w->trace;
    const walker_ws *ws = w->ws;
    t->nu = 0;
    for (int i = 0; i < m->mus.n; i++) {
        const int u = t->nu++;
        t->kind[u] = 0, t->index[u] = i;
        for (int k = 0; k < 3; k++)
            t->q[u][k] = k < m->mus.m[i].g.nj ? m->mus.m[i].g.j[k].q : -1;
        if (ws->mus_junction[i] >= 0) /* its torque is the junction's, on the ankle */
            t->q[u][0] = ws->jdef[ws->mus_junction[i]].ankle_body + 2, t->q[u][1] = t->q[u][2] = -1;
    }
    for (int i = 0; i < m->secs.n; i++) {
        const int u = t->nu++;
        t->kind[u] = 1, t->index[u] = i;
        t->q[u][0] = t->q[u][1] = t->q[u][2] = -1;
        for (int k = 0; k < m->secs.sec[i].nj && k < HW_SEC_MAX_JOINTS; k++)
            t->q[u][k] = m->secs.sec[i].body[k] + 2;
    }
    for (int i = 0; i < m->secs.ns; i++)
        if (m->secs.spring[i].kind == HW_SPRING_LIGAMENT) {
            const int u = t->nu++;
            t->kind[u] = 2, t->index[u] = i;
            t->q[u][0] = m->secs.spring[i].body + 2, t->q[u][1] = t->q[u][2] = -1;
        }
    for (int j = 0; j < m->secs.nj; j++) {
        const int u = t->nu++;
        t->kind[u] = 3, t->index[u] = j;
        t->q[u][0] = t->q[u][1] = t->q[u][2] = -1;
    }
    for (int i = 0; i < m->secs.ns; i++)
        if (m->secs.spring[i].kind == HW_SPRING_LIMIT) {
            const int u = t->nu++;
            t->kind[u] = 4, t->index[u] = i;
            t->q[u][0] = m->secs.spring[i].body + 2, t->q[u][1] = t->q[u][2] = -1;
        }
}

/* Soft limit d at the joint state (q, q̇) of a sample: the law and the angles the right-hand side
 * uses (hw_walker_passive_torques). */
static int limit_eval(const hw_skeleton *sk, const hw_spring_def *d, const double *q,
                      const double *qd, hw_spring_out *o)
{
    const int b = d->body;
    const double th = sk->body[b].joint_sign * q[b + 2] + sk->body[b].joint_offset;
    return hw_spring_eval(d, th, sk->body[b].joint_sign * qd[b + 2], o);
}

void hw_walker_limit_power(const hw_walker *w, const hw_walker_sample *s, double plim[2][3],
                           double pnet[2][3])
{
    const hw_walker_model *m = w->m;
    const walker_ws *ws = w->ws;
    for (int l = 0; l < 2; l++)
        for (int j = 0; j < 3; j++) {
            plim[l][j] = 0.0;
            if (pnet)
                pnet[l][j] = 0.0;
        }
    for (int l = 0; l < m->ctrl.nlegs && l < 2; l++)
        for (int j = 0; j < 3; j++) {
            const int qi = ws->rec_q[l][j];
            if (qi < 3)
                continue;
            const int b = qi - 2;
            if (pnet) /* the record's moment is −joint_sign·Q, the clinical rate joint_sign·q̇ */
                pnet[l][j] = -s->moment[l][j] * m->skel.body[b].joint_sign * s->qd[qi];
            for (int i = 0; i < m->secs.ns; i++) {
                const hw_spring_def *d = &m->secs.spring[i];
                hw_spring_out o;
                if (d->kind == HW_SPRING_LIMIT && d->body == b &&
                    limit_eval(&m->skel, d, s->q, s->qd, &o) == 0)
                    plim[l][j] += o.power;
            }
        }
}

/* Elastic energy of a muscle's series element carrying F (J). */
static double se_energy(const hw_hill_params *p, double F)
{
    if (!(F > 0.0))
        return 0.0;
    if (p->se_kind == HW_SE_LINEAR)
        return 0.5 * F * F / p->k_se;
    /* quadratic: F = Fmax (ε/ε_ref)², E = ∫F dl = Fmax l_slack ε³ / (3 ε_ref²) */
    return p->Fmax * p->l_slack * p->eps_ref * pow(F / p->Fmax, 1.5) / 3.0;
}

void hw_walker_trace_record(hw_walker *w, const double *y)
{
    hw_walker_trace *t = &w->trace;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    if (t->oom)
        return;
    if (t->n == 0 && t->nu == 0)
        trace_layout(w);
    const size_t row = (size_t)t->nu * HW_WALKER_TRACE_W;
    if (t->n >= t->cap) {
        size_t cap = t->cap ? 2 * (size_t)t->cap : 4096;
        double *v = realloc(t->v, cap * row * sizeof *v);
        if (!v) {
            t->oom = 1;
            return;
        }
        t->v = v;
        t->cap = (int)cap;
    }
    double *r = t->v + (size_t)t->n++ * row;
    memset(r, 0, row * sizeof *r);
    const double *qd = y + w->off_qd;
    hw_junction_out jo[HW_MAX_JUNCTIONS];
    for (int j = 0; j < m->secs.nj; j++)
        walker_junction_eval(w, j, ws->kin.q, y, &jo[j]);
    int u = 0;
    for (int i = 0; i < m->mus.n; i++, u++) {
        double *v = r + (size_t)u * HW_WALKER_TRACE_W;
        const hw_muscle_def *md = &m->mus.m[i];
        hw_hill_out o;
        const double a = y[w->off_a + i], l = y[w->off_l + i];
        const int jn = ws->mus_junction[i];
        const double lm = jn >= 0 ? jo[jn].l_mtu : ws->lm[i];
        if (hw_hill_derivs(&md->p, lm, ws->S[i], a, l, &o) != 0)
            memset(&o, 0, sizeof o);
        const double F = hw_hill_mtu_force(&md->p, lm, a, l);
        v[0] = se_energy(&md->p, F);
        if (jn >= 0) {
            const int qa = t->q[u][0];
            v[1] = m->skel.body[qa - 2].joint_sign * jo[jn].tau_muscle * qd[qa];
        } else
            for (int k = 0; k < md->g.nj && k < 3; k++)
                v[1 + k] = ws->arm[i][k] * F * qd[md->g.j[k].q];
        v[4] = l, v[5] = o.v_ce, v[6] = o.F_ce, v[7] = F;
    }
    for (int i = 0; i < m->secs.n; i++, u++) {
        double *v = r + (size_t)u * HW_WALKER_TRACE_W;
        const hw_sec_def *d = &m->secs.sec[i];
        if (!w->sec[i].engaged)
            continue;
        double tau[HW_SEC_MAX_JOINTS] = {0}, s = 0, F = 0;
        if (d->junction >= 0) {
            const hw_junction_out *o = &jo[d->junction];
            s = o->s_sec, F = o->F_sec;
            for (int k = 0; k < d->nj; k++)
                tau[k] = o->tau_sec[k];
        } else {
            double th[HW_SEC_MAX_JOINTS];
            hw_sec_out so;
            hw_sec_angles(d, &m->skel, ws->kin.q, NULL, th, NULL);
            if (hw_sec_eval(d, &w->sec[i], th, NULL, &so) != 0)
                continue;
            s = so.s, F = so.F;
            for (int k = 0; k < d->nj; k++)
                tau[k] = so.tau[k];
        }
        v[0] = s > 0.0 ? 0.5 * d->k * s * s : 0.0;
        for (int k = 0; k < d->nj; k++)
            v[1 + k] = m->skel.body[d->body[k]].joint_sign * tau[k] * qd[d->body[k] + 2];
        v[4] = s, v[5] = F;
    }
    for (int i = 0; i < m->secs.ns; i++) {
        const hw_spring_def *sd = &m->secs.spring[i];
        if (sd->kind != HW_SPRING_LIGAMENT)
            continue;
        double *v = r + (size_t)u++ * HW_WALKER_TRACE_W;
        const int b = sd->body;
        hw_spring_out so;
        if (hw_spring_eval(sd, hw_kin_clinical_angle(&m->skel, &ws->kin, b),
                           m->skel.body[b].joint_sign * qd[b + 2], &so) == 0) {
            v[0] = so.energy;
            v[1] = m->skel.body[b].joint_sign * so.tau * qd[b + 2];
        }
    }
    for (int j = 0; j < m->secs.nj; j++, u++) {
        double *v = r + (size_t)u * HW_WALKER_TRACE_W;
        const double k = ws->jdef[j].k_achilles;
        v[0] = k > 0 ? 0.5 * jo[j].F_achilles * jo[j].F_achilles / k : 0.0;
        v[4] = jo[j].F_achilles;
    }
    for (int i = 0; i < m->secs.ns; i++) {
        const hw_spring_def *sd = &m->secs.spring[i];
        if (sd->kind != HW_SPRING_LIMIT)
            continue;
        double *v = r + (size_t)u++ * HW_WALKER_TRACE_W;
        hw_spring_out so;
        if (limit_eval(&m->skel, sd, ws->kin.q, qd, &so) == 0)
            v[0] = so.energy, v[1] = so.power, v[4] = so.delta, v[5] = so.tau;
    }
}
