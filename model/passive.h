/* hillwalk — the passive-dynamics demo model: a skeleton (core/body.h) with passive joint springs and
 * dampers on a simple penalty ground, integrated by core/sim.h.  Used by `hillwalk passive` and by
 * bench/bench_sim.c.  The ground here is a stand-in written for this demo only (the real contact model
 * is contact/); its laws, per contact point with penetration d = max(0, −y):
 *   vertical    F_y = max(0, k·d·(1 − ẏ / v_d))       (spring with depth-proportional damping: force is
 *                                                       continuous at touch-down, and never pulls)
 *   horizontal  F_x = −μ·F_y·tanh(ẋ / v_s)             (viscous for |ẋ| ≪ v_s, bounded by Coulomb μ·F_y)
 * Joint torques τ = −k_j (q − q_ref) − c_j q̇ with q_ref the initial posture.  Every non-conservative
 * force dissipates, so the mechanical energy KE + PE + ½k·d² (ground) + ½k_j(q − q_ref)² (joints)
 * never increases: hw_passive_energy reports it for checks. */
#ifndef HW_MODEL_PASSIVE_H
#define HW_MODEL_PASSIVE_H

#include <stddef.h>

#include "core/body.h"
#include "core/sim.h"

#define HW_PASSIVE_MAX_POINTS 16

typedef struct hw_passive_params {
    double k_ground; /* N/m per contact point; 0 = total mass · g / 0.01 m (GH2010's k_y) */
    double v_ground; /* m/s, relaxation speed of the vertical damping (default 0.3) */
    double mu;       /* friction bound (default 0.8) */
    double v_slip;   /* m/s, slip speed of the tanh friction law (default 0.05) */
    double k_joint;  /* N·m/rad, every joint, toward the initial posture (default 1000) */
    double c_joint;  /* N·m·s/rad, every joint (default 30) */
    double drop;     /* m, initial clearance of the lowest contact point above the ground (default 0.02) */
    int keep_velocity; /* nonzero: start with the model's initial q̇; 0 (default): at rest */
} hw_passive_params;

/* Model and RHS workspace (caller storage; no allocation inside). */
typedef struct hw_passive {
    hw_skeleton s;
    hw_passive_params p;
    int npts;
    int pt[HW_PASSIVE_MAX_POINTS]; /* contact point indices into s.point */
    double qref[HW_MAX_Q];
    double y0[2 * HW_MAX_Q];       /* initial state (q, q̇) */
    hw_kin k;                      /* workspace of the RHS */
    double work[HW_MAX_Q * HW_MAX_Q + 2 * HW_MAX_Q];
    long rhs_calls;
} hw_passive;

void hw_passive_default_params(hw_passive_params *p);
/* Read the skeleton of a model file for the passive model: the file and its includes
 * (hw_model_docs_load: cycles and duplicate sections refused, every top-level section known, so a
 * misspelt `bodis:` is an error, not dropped), then the skeleton sections of the first file that has
 * `bodies:` (its own gravity, points and initial posture).  Errors "file:line: ..." in err. */
int hw_passive_load_skeleton(hw_skeleton *s, const char *path, char *err, size_t n);
/* Set up from a loaded skeleton: contact points are heel_*, ball_* (feet) and, so that a fall lands on
 * something, knee_*, hip_l and hat_top when the model names them.  Initial posture: the model's q
 * (q̇ if keep_velocity), lifted so that the lowest contact point is `drop` above the ground. */
int hw_passive_init(hw_passive *pm, const hw_skeleton *s, const hw_passive_params *p, char *err, size_t n);
/* ẏ = f(t, y), y = (q, q̇); user = hw_passive *.  Returns 0, or 1 (recoverable) if M is not positive
 * definite. */
int hw_passive_rhs(double t, const double *y, double *yd, void *user);
/* Mechanical energy (J) at y; parts optional (NULL): kinetic, gravity, ground springs, joint springs. */
double hw_passive_energy(hw_passive *pm, const double *y, double *ke, double *pe, double *eg, double *ej);
/* A driver for the model: parts "q" and "qd" with their Jacobian pattern (q̇ rows: their own q̇
 * column; q̈ rows: all of q and q̇), started at pm->y0.  NULL with err filled on failure. */
hw_sim *hw_passive_sim(hw_passive *pm, const hw_sim_config *cfg, char *err, size_t n);

#endif
