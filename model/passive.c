/* hillwalk — passive-dynamics demo model (see model/passive.h). */
#include "model/passive.h"

#include <math.h>
#include <string.h>

#include "core/doc.h"
#include "model/sections.h"

void hw_passive_default_params(hw_passive_params *p)
{
    memset(p, 0, sizeof *p);
    p->k_ground = 0.0;
    p->v_ground = 0.3;
    p->mu = 0.8;
    p->v_slip = 0.05;
    p->k_joint = 1000.0;
    p->c_joint = 30.0;
    p->drop = 0.02;
    p->keep_velocity = 0;
}

int hw_passive_load_skeleton(hw_skeleton *s, const char *path, char *err, size_t n)
{
    static const hw_model_docs zero;
    hw_model_docs d = zero;
    int st = hw_model_docs_load(&d, path, err, n);
    if (st)
        return st;
    const hw_doc *from = NULL;
    for (int i = 0; i < d.n && !from; i++)
        if (hw_node_get(hw_doc_root(d.doc[i]), "bodies"))
            from = d.doc[i];
    if (from)
        st = hw_skeleton_from_doc(s, from, err, n);
    else
        st = hw_errorf(err, n, HW_ERR_PARSE,
                       "%s: no 'bodies' section in the file or its includes; expected a skeleton "
                       "(e.g. data/models/skeleton7.yaml)", path);
    hw_model_docs_free(&d);
    return st;
}

int hw_passive_init(hw_passive *pm, const hw_skeleton *s, const hw_passive_params *p, char *err, size_t n)
{
    memset(pm, 0, sizeof *pm);
    pm->s = *s;
    pm->p = *p;
    int st = hw_skeleton_validate(&pm->s, err, n);
    if (st)
        return st;
    if (!(p->v_ground > 0) || !(p->mu >= 0) || !(p->v_slip > 0) || !(p->k_joint >= 0) || !(p->c_joint >= 0) ||
        !(p->k_ground >= 0) || !isfinite(p->drop) || !isfinite(p->k_ground) || !isfinite(p->k_joint) ||
        !isfinite(p->c_joint))
        return hw_errorf(err, n, HW_ERR_INVALID, "passive: invalid ground or joint parameters");
    double mass = 0.0;
    for (int i = 0; i < s->nb; i++)
        mass += s->body[i].mass;
    if (pm->p.k_ground == 0.0)
        pm->p.k_ground = mass * s->gravity / 0.01;
    static const char *names[] = {"heel_l", "ball_l", "heel_r", "ball_r", "knee_l", "knee_r", "hip_l", "hat_top"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        int k = hw_skeleton_point_index(s, names[i]);
        if (k >= 0 && pm->npts < HW_PASSIVE_MAX_POINTS)
            pm->pt[pm->npts++] = k;
    }
    if (pm->npts == 0)
        return hw_errorf(err, n, HW_ERR_NOTFOUND,
                         "passive: the model names none of the contact points heel_l, ball_l, heel_r, ball_r");
    const int nq = s->nq;
    for (int i = 0; i < nq; i++) {
        pm->qref[i] = s->q0[i];
        pm->y0[i] = s->q0[i];
        pm->y0[nq + i] = p->keep_velocity ? s->qd0[i] : 0.0;
    }
    /* lift so that the lowest contact point is `drop` above the ground */
    hw_kin_update(&pm->s, pm->y0, pm->y0 + nq, &pm->k);
    double ymin = INFINITY;
    for (int c = 0; c < pm->npts; c++) {
        const hw_point_def *pd = &pm->s.point[pm->pt[c]];
        double pos[2], vel[2];
        hw_kin_point(&pm->s, &pm->k, pd->body, pd->r, pos, vel);
        ymin = fmin(ymin, pos[1]);
    }
    pm->y0[1] += p->drop - ymin;
    return 0;
}

int hw_passive_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    hw_passive *pm = user;
    const hw_skeleton *s = &pm->s;
    const int nq = s->nq;
    const double *q = y, *qd = y + nq;
    double Q[HW_MAX_Q] = {0};
    pm->rhs_calls++;
    hw_kin_update(s, q, qd, &pm->k);
    for (int c = 0; c < pm->npts; c++) {
        const hw_point_def *pd = &s->point[pm->pt[c]];
        double pos[2], vel[2];
        hw_kin_point(s, &pm->k, pd->body, pd->r, pos, vel);
        if (pos[1] >= 0.0)
            continue;
        double d = -pos[1];
        double fy = pm->p.k_ground * d * (1.0 - vel[1] / pm->p.v_ground);
        if (fy <= 0.0)
            continue;
        double f[2] = {-pm->p.mu * fy * tanh(vel[0] / pm->p.v_slip), fy};
        hw_dyn_add_point_force(s, &pm->k, pd->body, pd->r, f, Q);
    }
    for (int b = 1; b < s->nb; b++) {
        int i = b + 2;
        hw_dyn_add_joint_torque(s, b, -pm->p.k_joint * (q[i] - pm->qref[i]) - pm->p.c_joint * qd[i], Q);
    }
    for (int i = 0; i < nq; i++)
        yd[i] = qd[i];
    return hw_dyn_forward(s, &pm->k, Q, yd + nq, pm->work) == 0 ? 0 : 1;
}

double hw_passive_energy(hw_passive *pm, const double *y, double *ke, double *pe, double *eg, double *ej)
{
    const hw_skeleton *s = &pm->s;
    const int nq = s->nq;
    hw_kin k;
    hw_kin_update(s, y, y + nq, &k);
    double K = hw_kin_kinetic_energy(s, &k), V = hw_kin_potential_energy(s, &k), G = 0.0, J = 0.0;
    for (int c = 0; c < pm->npts; c++) {
        const hw_point_def *pd = &s->point[pm->pt[c]];
        double pos[2], vel[2];
        hw_kin_point(s, &k, pd->body, pd->r, pos, vel);
        if (pos[1] < 0.0)
            G += 0.5 * pm->p.k_ground * pos[1] * pos[1];
    }
    for (int b = 1; b < s->nb; b++) {
        double e = y[b + 2] - pm->qref[b + 2];
        J += 0.5 * pm->p.k_joint * e * e;
    }
    if (ke)
        *ke = K;
    if (pe)
        *pe = V;
    if (eg)
        *eg = G;
    if (ej)
        *ej = J;
    return K + V + G + J;
}

hw_sim *hw_passive_sim(hw_passive *pm, const hw_sim_config *cfg, char *err, size_t n)
{
    hw_sim *sim = hw_sim_create(cfg, hw_passive_rhs, pm, err, n);
    if (sim == NULL)
        return NULL;
    const int nq = pm->s.nq;
    int qo = hw_sim_add_part(sim, "q", nq), vo = hw_sim_add_part(sim, "qd", nq);
    int st = qo < 0 || vo < 0 ? HW_ERR_INVALID : 0;
    /* q̇ = qd: each q row depends on its own q̇ column only; q̈ (mechanics) is dense in q and q̇. */
    for (int i = 0; i < nq && st == 0; i++)
        st = hw_sim_depends(sim, qo + i, 1, vo + i, 1);
    if (st == 0)
        st = hw_sim_depends(sim, vo, nq, 0, 2 * nq);
    if (st == 0)
        st = hw_sim_start(sim, 0.0, pm->y0);
    if (st != 0) {
        hw_errorf(err, n, st, "passive: cannot set up the integrator: %s", hw_sim_message(sim));
        hw_sim_destroy(&sim);
        return NULL;
    }
    return sim;
}
