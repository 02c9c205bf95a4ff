/* MTU length and moment arms from joint angles (GH2010 muscle-skeleton links; thesis: constant arms).
 *
 * Per spanned joint, φ = phi_q0 + dphi_dq·q (the frame the parameters are given in) and
 *   constant arm:  Δl = −d·ρ·r·(φ − φ_ref)
 *   GH2010:        Δl = −d·ρ·r·[sin(φ − φ_max) − sin(φ_ref − φ_max)]   (moment arm r·cos(φ − φ_max))
 * with d = +1 when the muscle drives φ up (so it lengthens when φ goes down: "each muscle lengthens
 * when the joint moves against its action").  l_MTU = l_ref + Σ Δl, l_ref = l_opt + l_slack.
 * Generalised force on q: τ = −F·∂l/∂q (virtual work), or GH2010's r·cos(φ − φ_max)·F without ρ.
 * The constants −d·ρ·r, sin(φ_ref − φ_max), cos and sin(φ_q0 − φ_max) and the arm factor are
 * computed once per joint (hw_geom_finalize). */
#include <math.h>

#include "muscle/muscle.h"

void hw_mtu_joint_frame(hw_mtu_joint *j, const hw_skeleton *s, int body, double phi_zero,
                        double phi_sign)
{
    HW_ASSERT(body >= 1 && body < s->nb);
    j->q = body + 2;
    j->dphi_dq = phi_sign * s->body[body].joint_sign;
    j->phi_q0 = phi_zero + phi_sign * s->body[body].joint_offset;
}

double hw_geom_phi(const hw_mtu_geom *g, int i, const double *q)
{
    const hw_mtu_joint *j = &g->j[i];
    return j->phi_q0 + j->dphi_dq * q[j->q];
}

void hw_geom_finalize(hw_mtu_geom *g)
{
    for (int i = 0; i < HW_MTU_MAX_JOINTS; i++) {
        hw_mtu_joint *j = &g->j[i];
        j->c = j->s_ref = j->c0 = j->s0 = j->arm_k = 0.0;
        if (i >= g->nj) continue;
        j->c = -j->d * j->rho * j->r;
        j->arm_k = g->torque_arm == HW_TORQUE_GH2010 ? -1.0 / j->rho : -1.0;
        if (j->kind == HW_ARM_COS) {
            j->s_ref = sin(j->phi_ref - j->phi_max);
            j->c0 = cos(j->phi_q0 - j->phi_max);
            j->s0 = sin(j->phi_q0 - j->phi_max);
        }
    }
}

/* Δl of spanned joint i at q, and ∂l/∂q in *dq; cs = (cos q, sin q) of its coordinate or NULL. */
static double joint_dl(const hw_mtu_geom *g, int i, const double *q, const double *cs, double *dq)
{
    const hw_mtu_joint *j = &g->j[i];
    if (j->kind != HW_ARM_COS) {
        *dq = j->c * j->dphi_dq;
        return j->c * (hw_geom_phi(g, i, q) - j->phi_ref);
    }
    double sa, ca; /* sin, cos(φ − φ_max) */
    if (j->dphi_dq == 1.0 || j->dphi_dq == -1.0) {
        /* φ − φ_max = u + (φ_q0 − φ_max), u = dphi_dq·q: sin u = dphi_dq·sin q */
        const double cq = cs ? cs[0] : cos(q[j->q]), sq = cs ? cs[1] : sin(q[j->q]);
        const double su = j->dphi_dq * sq;
        sa = su * j->c0 + cq * j->s0;
        ca = cq * j->c0 - su * j->s0;
    } else { /* not a ±1 frame (never from the loader): no identity */
        const double a = hw_geom_phi(g, i, q) - j->phi_max;
        sa = sin(a);
        ca = cos(a);
    }
    *dq = j->c * ca * j->dphi_dq;
    return j->c * (sa - j->s_ref);
}

double hw_geom_length(const hw_mtu_geom *g, const double *q, const double (*csq)[2],
                      double *dl_dq)
{
    double l = g->l_ref;
    for (int i = 0; i < g->nj; i++) {
        double dq;
        l += joint_dl(g, i, q, csq ? csq[g->j[i].q] : NULL, &dq);
        if (dl_dq) dl_dq[i] = dq;
    }
    return l;
}

void hw_geom_arms_from_dl(const hw_mtu_geom *g, const double *dl_dq, double *arm)
{
    for (int i = 0; i < g->nj; i++) arm[i] = dl_dq[i] * g->j[i].arm_k;
}

double hw_geom_moment_arm(const hw_mtu_geom *g, int i, const double *q)
{
    double dq;
    joint_dl(g, i, q, NULL, &dq);
    return dq * g->j[i].arm_k;
}

void hw_geom_add_torques_arms(const hw_mtu_geom *g, const double *arm, double F, double *Q)
{
    for (int i = 0; i < g->nj; i++) Q[g->j[i].q] += arm[i] * F;
}

void hw_geom_add_torques(const hw_mtu_geom *g, const double *q, double F, double *Q)
{
    double dl[HW_MTU_MAX_JOINTS], arm[HW_MTU_MAX_JOINTS];
    hw_geom_length(g, q, NULL, dl);
    hw_geom_arms_from_dl(g, dl, arm);
    hw_geom_add_torques_arms(g, arm, F, Q);
}

int hw_muscle_pattern(const hw_mtu_geom *g, int a_col, int lce_col, int q_off, int *cols, int max)
{
    int n = 0;
    if (n < max) cols[n++] = a_col;
    if (n < max) cols[n++] = lce_col;
    for (int i = 0; i < g->nj && n < max; i++) cols[n++] = q_off + g->j[i].q;
    return n;
}
