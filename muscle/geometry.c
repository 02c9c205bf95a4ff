/* MTU length and moment arms from joint angles (GH2010 muscle-skeleton links; thesis: constant arms).
 *
 * Per spanned joint, φ = phi_q0 + dphi_dq·q (the frame the parameters are given in) and
 *   constant arm:  Δl = −d·ρ·r·(φ − φ_ref)
 *   GH2010:        Δl = −d·ρ·r·[sin(φ − φ_max) − sin(φ_ref − φ_max)]   (moment arm r·cos(φ − φ_max))
 * with d = +1 when the muscle drives φ up (so it lengthens when φ goes down: "each muscle lengthens
 * when the joint moves against its action").  l_MTU = l_ref + Σ Δl, l_ref = l_opt + l_slack.
 * Generalised force on q: τ = −F·∂l/∂q (virtual work), or GH2010's r·cos(φ − φ_max)·F without ρ. */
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

/* ∂Δl/∂φ of joint i at φ. */
static double dl_dphi(const hw_mtu_joint *j, double phi)
{
    if (j->kind == HW_ARM_COS) return -j->d * j->rho * j->r * cos(phi - j->phi_max);
    return -j->d * j->rho * j->r;
}

double hw_geom_length(const hw_mtu_geom *g, const double *q, const double *qd, double *v_mtu,
                      double *dl_dq)
{
    double l = g->l_ref, v = 0.0;
    for (int i = 0; i < g->nj; i++) {
        const hw_mtu_joint *j = &g->j[i];
        double phi = hw_geom_phi(g, i, q);
        double dl;
        if (j->kind == HW_ARM_COS)
            dl = -j->d * j->rho * j->r * (sin(phi - j->phi_max) - sin(j->phi_ref - j->phi_max));
        else
            dl = -j->d * j->rho * j->r * (phi - j->phi_ref);
        l += dl;
        if (!dl_dq && !qd) continue; /* length only: no ∂l/∂φ (saves a cos per joint) */
        double dq = dl_dphi(j, phi) * j->dphi_dq;
        if (dl_dq) dl_dq[i] = dq;
        if (qd) v += dq * qd[j->q];
    }
    if (v_mtu) *v_mtu = v;
    return l;
}

void hw_geom_prepare(const hw_mtu_geom *g, hw_mtu_geom_pre *pre)
{
    for (int i = 0; i < HW_MTU_MAX_JOINTS; i++)
        pre->c[i] = pre->s_ref[i] = pre->c0[i] = pre->s0[i] = pre->arm_k[i] = 0.0;
    for (int i = 0; i < g->nj; i++) {
        const hw_mtu_joint *j = &g->j[i];
        pre->c[i] = -j->d * j->rho * j->r; /* ((−d)·ρ)·r: the left-to-right product of hw_geom_length */
        pre->arm_k[i] = g->torque_arm == HW_TORQUE_GH2010 ? -1.0 / j->rho : -1.0;
        if (j->kind == HW_ARM_COS) {
            pre->s_ref[i] = sin(j->phi_ref - j->phi_max);
            pre->c0[i] = cos(j->phi_q0 - j->phi_max);
            pre->s0[i] = sin(j->phi_q0 - j->phi_max);
        }
    }
}

double hw_geom_length_pre(const hw_mtu_geom *g, const hw_mtu_geom_pre *pre, const double *q,
                          double *dl_dq)
{
    double l = g->l_ref;
    for (int i = 0; i < g->nj; i++) {
        const hw_mtu_joint *j = &g->j[i];
        double phi = hw_geom_phi(g, i, q);
        if (j->kind == HW_ARM_COS) {
            double a = phi - j->phi_max;
            l += pre->c[i] * (sin(a) - pre->s_ref[i]);
            if (dl_dq) dl_dq[i] = pre->c[i] * cos(a) * j->dphi_dq;
        } else {
            l += pre->c[i] * (phi - j->phi_ref);
            if (dl_dq) dl_dq[i] = pre->c[i] * j->dphi_dq;
        }
    }
    return l;
}

double hw_geom_length_cs(const hw_mtu_geom *g, const hw_mtu_geom_pre *pre, const double *q,
                         const double (*csq)[2], double *dl_dq)
{
    double l = g->l_ref;
    for (int i = 0; i < g->nj; i++) {
        const hw_mtu_joint *j = &g->j[i];
        if (j->kind == HW_ARM_COS) {
            /* a = φ − φ_max = u + (φ_q0 − φ_max), u = dphi_dq·q (dphi_dq = ±1: sin u = ±sin q) */
            double sa, ca;
            if (j->dphi_dq == 1.0 || j->dphi_dq == -1.0) {
                const double cu = csq[j->q][0], su = j->dphi_dq * csq[j->q][1];
                sa = su * pre->c0[i] + cu * pre->s0[i];
                ca = cu * pre->c0[i] - su * pre->s0[i];
            } else { /* not a ±1 frame (never from the loader): no identity */
                const double a = hw_geom_phi(g, i, q) - j->phi_max;
                sa = sin(a);
                ca = cos(a);
            }
            l += pre->c[i] * (sa - pre->s_ref[i]);
            if (dl_dq) dl_dq[i] = pre->c[i] * ca * j->dphi_dq;
        } else {
            l += pre->c[i] * (hw_geom_phi(g, i, q) - j->phi_ref);
            if (dl_dq) dl_dq[i] = pre->c[i] * j->dphi_dq;
        }
    }
    return l;
}

/* Moment arm of joint i from its ∂l/∂q (the one place of the torque-arm rule): −∂l/∂q, or for
 * GH2010 without ρ (τ = r·cos(φ − φ_max)·F). */
static double arm_of(const hw_mtu_geom *g, int i, double dl_dq)
{
    double arm = -dl_dq;
    if (g->torque_arm == HW_TORQUE_GH2010) arm /= g->j[i].rho;
    return arm;
}

double hw_geom_moment_arm(const hw_mtu_geom *g, int i, const double *q)
{
    const hw_mtu_joint *j = &g->j[i];
    return arm_of(g, i, dl_dphi(j, hw_geom_phi(g, i, q)) * j->dphi_dq);
}

void hw_geom_arms_from_dl(const hw_mtu_geom *g, const double *dl_dq, double *arm)
{
    for (int i = 0; i < g->nj; i++) arm[i] = arm_of(g, i, dl_dq[i]);
}

void hw_geom_arms_from_dl_pre(const hw_mtu_geom *g, const hw_mtu_geom_pre *pre, const double *dl_dq,
                              double *arm)
{
    for (int i = 0; i < g->nj; i++) arm[i] = dl_dq[i] * pre->arm_k[i];
}

void hw_geom_add_torques_arms(const hw_mtu_geom *g, const double *arm, double F, double *Q)
{
    for (int i = 0; i < g->nj; i++) Q[g->j[i].q] += arm[i] * F;
}

void hw_geom_add_torques(const hw_mtu_geom *g, const double *q, double F, double *Q)
{
    double arm[HW_MTU_MAX_JOINTS];
    for (int i = 0; i < g->nj; i++) arm[i] = hw_geom_moment_arm(g, i, q);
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
