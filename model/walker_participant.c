/* hillwalk — a walker model file scaled to another participant (model/walker.h,
 * hw_walker_model_load_as): the lengths and stiffnesses the body does not carry.  The body itself
 * (segment masses ∝ M, lengths ∝ H = L_leg / 0.530, inertias ∝ M·H²) is built by the loader's
 * `anthropometry:` section for the participant, as the Chapter 2 clamped model scales a leg
 * (study/clamped.c: arms ∝ L_leg, stiffness bounds per kg, Achilles CSA ∝ M and length ∝ H). */
#include <math.h>

#include "contact/contact.h"
#include "model/walker_internal.h"

/* The Froude-similar extras (anthropometry.similarity: froude; model/walker.h): with g fixed, a
 * body λ times as long and μ times as heavy moves the same way in time units √λ as long when every
 * force is μ times, every length λ times and every time √λ times the original's. */
static void scale_froude(hw_walker_model *m, double lam, double mu)
{
    const double rt = sqrt(lam);
    for (int i = 0; i < m->mus.n; i++) {
        hw_muscle_def *md = &m->mus.m[i];
        md->p.Fmax *= mu;
        if (md->p.se_kind == HW_SE_LINEAR)
            md->p.k_se /= lam; /* μ/λ with the μ of hw_walker_model_scale */
        md->p.tau *= rt;
        md->v_max_lopt /= rt;
    }
    for (int i = 0; i < m->secs.n; i++) {
        hw_sec_def *d = &m->secs.sec[i];
        if (m->pros.on && i == m->pros.clutch)
            continue;
        const int rotary = d->nj == 1 && fabs(d->R[0]) == 1.0;
        d->k *= rotary ? lam : 1.0 / lam;
    }
    for (int i = 0; i < m->secs.ns; i++) {
        hw_spring_def *sp = &m->secs.spring[i];
        if (sp->kind == HW_SPRING_LIGAMENT)
            sp->k *= lam; /* μ·λ with the μ of hw_walker_model_scale */
        else if (sp->kind == HW_SPRING_LIMIT) {
            sp->k *= mu * lam;
            sp->v_relax /= rt;
        }
    }
    for (int i = 0; i < m->contact.n; i++) {
        hw_contact_point *p = &m->contact.pt[i];
        p->gh.k_y /= lam; /* built from the participant's weight: μ already */
        p->gh.k_x /= lam;
        p->gh.v_y *= rt;
        p->gh.v_x *= rt;
        p->gh.v_stick *= rt;
    }
    hw_ctrl *c = &m->ctrl;
    for (int i = 0; i < c->ndelays; i++)
        c->delay[i] *= rt;
    for (int i = 0; i < c->nterms; i++) {
        hw_ctrl_term *t = &c->term[i];
        if (t->muscle >= c->nmuscles) { /* an ideal joint torque, N·m */
            t->kp *= mu * lam;
            t->kd *= mu * lam * rt;
        } else {
            t->kd *= rt;
        }
    }
    if (m->pros.on) { /* the virtual AP as the intact AP, the dorsiflexor spring as AD's clutch;
                         the device's own gains, sample period and AG spring stay */
        hw_pros_params *p = &m->pros.p;
        p->fmax *= mu;
        p->k_se /= lam;
        p->tau *= rt;
        p->v_max /= rt;
        p->delay *= rt;
        p->k_ad *= lam;
    }
    m->ground_sink *= lam;
    for (int q = 0; q < m->skel.nq; q++)
        m->skel.qd0[q] *= q < 2 ? rt : 1.0 / rt;
}

void hw_walker_model_scale(hw_walker_model *m, double lam, double mu)
{
    for (int i = 0; i < m->mus.n; i++) {
        hw_muscle_def *md = &m->mus.m[i];
        md->p.l_opt *= lam;
        md->p.l_slack *= lam;
        if (md->p.se_kind == HW_SE_LINEAR)
            md->p.k_se *= mu;
        if (md->p.mass > 0.0) /* an explicit muscle mass (metabolics) follows its fibre length */
            md->p.mass *= lam;
        for (int j = 0; j < md->g.nj; j++)
            md->g.j[j].r *= lam;
    }
    for (int i = 0; i < m->secs.n; i++) {
        hw_sec_def *d = &m->secs.sec[i];
        if (m->pros.on && i == m->pros.clutch)
            continue; /* the prosthesis's clutch is hardware (the AG's 120 N·m/rad coil) */
        const int rotary = d->nj == 1 && fabs(d->R[0]) == 1.0; /* `joint:` + `sign:` */
        for (int j = 0; j < d->nj && !rotary; j++)
            d->R[j] *= lam;
        d->k *= mu;
    }
    for (int i = 0; i < m->secs.ns; i++)
        if (m->secs.spring[i].kind == HW_SPRING_LIGAMENT)
            m->secs.spring[i].k *= mu;
    for (int i = 0; i < m->secs.nj; i++) {
        hw_junction_def *j = &m->secs.junction[i];
        j->r_ankle *= lam;
        j->l_achilles *= lam;
        j->k_achilles *= mu / lam;
        if (!j->path_ref_auto)
            j->path_ref *= lam;
    }
    if (m->pros.on) {
        /* the prosthesis's virtual AP follows the intact AP and its Achilles, its dorsiflexor spring
         * the clutches; the swing PD's gains, like the ideal torques', and the AG spring do not */
        hw_pros_params *p = &m->pros.p;
        p->l_opt *= lam;
        p->l_slack *= lam;
        p->l_tendon *= lam;
        p->arm *= lam;
        p->k_se *= mu;
        p->k_tendon *= mu / lam;
        p->k_ad *= mu;
    }
    m->fall_height *= lam;
    if (m->similarity)
        scale_froude(m, lam, mu);
}
