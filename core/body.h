/* hillwalk — planar rigid-body tree.
 *
 * Body 0 is the floating base (generalised coordinates x, y, θ: position of the base frame's origin in
 * the world, and its angle); every other body hangs on a revolute joint from a parent with a lower
 * index, adding one coordinate.  q = (x, y, θ_0, q_1 .. q_{nb-1}), nq = nb + 2 (nq = 9 for the 7-segment
 * body: x, y, θ_HAT, hip_L, knee_L, ankle_L, hip_R, knee_R, ankle_R).
 *
 * Frames: world x forward, y up, angles counter-clockwise positive.  Each body's frame has its origin
 * at the body's joint (the base: at its reference point, the hip for the HAT); all geometry (joint
 * position in the parent, centre of mass, named points) is given in the body's frame, and at q = 0 all
 * frames are aligned with the world.  A joint coordinate is the child's rotation relative to its parent.
 * Reported (clinical) joint angles are sign·q + offset (ARCHITECTURE.md), stored per joint.
 *
 * hw_skeleton is constant after loading (the "model"); hw_kin is caller-owned workspace/state derived
 * from (q, q̇) (the "data").  Nothing here allocates after hw_skeleton_create / load. */
#ifndef HW_BODY_H
#define HW_BODY_H

#include <stddef.h>

#include "core/doc.h"
#include "core/hw.h"

#define HW_MAX_BODIES 16
#define HW_MAX_Q (HW_MAX_BODIES + 2)
#define HW_MAX_POINTS 96
/* A body's mass in a model file: 1 g .. 10 t (core/body_load.c). */
#define HW_BODY_MIN_MASS 1e-3
#define HW_BODY_MAX_MASS 1e4

typedef struct hw_body_def {
    char name[HW_NAME_MAX];
    int parent;          /* index of the parent body, -1 for the floating base (body 0 only) */
    double joint[2];     /* joint position in the parent's frame, m (unused for the base) */
    double mass;         /* kg, > 0 */
    double com[2];       /* centre of mass in the body frame, m */
    double inertia;      /* rotational inertia about the centre of mass, kg·m², > 0 */
    /* joint (not base): clinical angle = sign·q + offset, in rad; name of the clinical angle */
    char joint_name[HW_NAME_MAX]; /* e.g. "hip_l" */
    double joint_sign;   /* +1 or -1 */
    double joint_offset; /* rad */
} hw_body_def;

typedef struct hw_point_def {
    char name[HW_NAME_MAX];
    int body;            /* body index */
    double r[2];         /* position in the body frame, m */
} hw_point_def;

typedef struct hw_skeleton {
    int nb;                        /* bodies */
    int nq;                        /* generalised coordinates = nb + 2 */
    int np;                        /* named points */
    hw_body_def body[HW_MAX_BODIES];
    hw_point_def point[HW_MAX_POINTS];
    double gravity;                /* m/s², acts along −y (9.81 by default) */
    double q0[HW_MAX_Q], qd0[HW_MAX_Q]; /* initial state from the model file (zeros if absent) */
} hw_skeleton;

/* Kinematic quantities at (q, q̇), filled by hw_kin_update. */
typedef struct hw_kin {
    double q[HW_MAX_Q], qd[HW_MAX_Q];
    double angle[HW_MAX_BODIES];        /* absolute (world) angle of each body frame, rad */
    double omega[HW_MAX_BODIES];        /* absolute angular velocity, rad/s */
    double origin[HW_MAX_BODIES][2];    /* world position of each body frame origin, m */
    double vorigin[HW_MAX_BODIES][2];   /* its velocity, m/s */
    /* (added) cos and sin of angle[], cached for points and dynamics */
    double cs[HW_MAX_BODIES][2];
} hw_kin;

/* ---- building and loading --------------------------------------------------------------------- */
void hw_skeleton_init(hw_skeleton *s);  /* empty skeleton, gravity 9.81 */
/* Add the base / a jointed body; returns its index or a negative status. */
int hw_skeleton_add_body(hw_skeleton *s, const hw_body_def *def);
int hw_skeleton_add_point(hw_skeleton *s, const char *name, int body, double rx, double ry);
int hw_skeleton_body_index(const hw_skeleton *s, const char *name);   /* -1 if absent */
int hw_skeleton_point_index(const hw_skeleton *s, const char *name);  /* -1 if absent */
/* Coordinate index of the joint called `joint_name` (e.g. "knee_l"), or of "x", "y", "theta"; -1. */
int hw_skeleton_q_index(const hw_skeleton *s, const char *joint_name);
/* A coordinate as the keys of `initial:` name it: hw_skeleton_q_index of key, or with the suffix
 * _deg (*deg = 1) of key without it (into name[HW_NAME_MAX + 8] if not NULL; a longer key is cut
 * there and names no coordinate).  Whether x_deg / y_deg (a position in degrees) is an error is the
 * caller's: their index is returned with *deg = 1. */
int hw_skeleton_coord_index(const hw_skeleton *s, const char *key, char *name, int *deg);
/* Checks masses, inertias > 0, parents precede children, finite geometry. */
int hw_skeleton_validate(const hw_skeleton *s, char *err, size_t n);

/* Read the sections `bodies`, `points`, `initial` (and `gravity`) of a model document.
 * Other top-level sections are left to their modules.  Errors: "file:line: ...". */
int hw_skeleton_from_doc(hw_skeleton *s, const hw_doc *doc, char *err, size_t n);
int hw_skeleton_load(hw_skeleton *s, const char *path, char *err, size_t n);

/* Helpers for modules that read their own sections (muscles, contact, control): resolve the name
 * stored under map[key] to a body index / point index / joint (body index b > 0, coordinate b + 2).
 * Errors: "file:line: unknown body 'x' (expected one of: ...)" or a missing-key message. */
int hw_skeleton_body_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *body,
                         char *err, size_t n);
int hw_skeleton_point_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *point,
                          char *err, size_t n);
int hw_skeleton_joint_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *body,
                          char *err, size_t n);
/* The same lookup for a joint name found elsewhere (e.g. a map key): name → *body (> 0), or
 * "file:line: unknown joint 'x' (expected one of: ...)" at node `at`, HW_ERR_NOTFOUND. */
int hw_skeleton_joint_named(const hw_skeleton *s, const hw_node *at, const char *name, int *body,
                            char *err, size_t n);

/* ---- kinematics ------------------------------------------------------------------------------- */
void hw_kin_update(const hw_skeleton *s, const double *q, const double *qd, hw_kin *k);
/* The velocity part of hw_kin_update (k->qd, omega, vorigin) at new rates qd[nq], for a k whose
 * positions (q, angle, origin, cs) are already those of hw_kin_update; bit-identical to a full
 * hw_kin_update at (k->q, qd) (hw_kin_update calls it). */
void hw_kin_update_velocities(const hw_skeleton *s, const double *qd, hw_kin *k);
/* World position / velocity of a point given in body frame (body b, local r). */
void hw_kin_point(const hw_skeleton *s, const hw_kin *k, int b, const double r[2], double pos[2],
                  double vel[2]);
/* Point Jacobian J (2 × nq, row-major: J[0..nq) = ∂x/∂q, J[nq..2nq) = ∂y/∂q). */
void hw_kin_point_jacobian(const hw_skeleton *s, const hw_kin *k, int b, const double r[2], double *J);
/* Whole-body centre of mass and its velocity; total mass returned. */
double hw_kin_com(const hw_skeleton *s, const hw_kin *k, double com[2], double vcom[2]);
double hw_kin_kinetic_energy(const hw_skeleton *s, const hw_kin *k);   /* J */
double hw_kin_potential_energy(const hw_skeleton *s, const hw_kin *k); /* J, zero at y = 0 */
/* Linear momentum (kg·m/s) and angular momentum about the whole-body COM (kg·m²/s, + ccw). */
void hw_kin_momentum(const hw_skeleton *s, const hw_kin *k, double p[2], double *L_com);
/* Clinical joint angle of body b (sign·q_b + offset) in rad. */
double hw_kin_clinical_angle(const hw_skeleton *s, const hw_kin *k, int b);

/* ---- dynamics (M(q) q̈ + h(q, q̇) = Q) ------------------------------------------------------------ */
/* Mass matrix by the composite-rigid-body algorithm, nq × nq row-major. */
void hw_dyn_mass_matrix(const hw_skeleton *s, const hw_kin *k, double *M);
/* Bias forces h = C(q, q̇) q̇ + g(q) by recursive Newton–Euler with q̈ = 0 (nq). */
void hw_dyn_bias(const hw_skeleton *s, const hw_kin *k, double *h);
/* Inverse dynamics: Q = M q̈ + h (nq) by RNEA. */
void hw_dyn_inverse(const hw_skeleton *s, const hw_kin *k, const double *qdd, double *Q);
/* Forward dynamics: q̈ = M⁻¹ (Q − h) by Cholesky (the root-free, tree-sparse LᵀDL form of Featherstone
 * RBDA §6.5).  work: ≥ nq·nq + 2·nq doubles of scratch.
 * Returns HW_ERR_NUMERIC if M is not positive definite. */
int hw_dyn_forward(const hw_skeleton *s, const hw_kin *k, const double *Q, double *qdd, double *work);
/* hw_dyn_forward in two parts, bit for bit the same q̈ (hw_dyn_forward calls them), for callers that
 * solve again at the same q (the factor) or the same (q, q̇) (factor and bias):
 * hw_dyn_factor writes the LᵀDL factor of M(q) into H (nq × nq, layout private to hw_dyn_solve) and,
 * if h != NULL, the bias h(q, q̇) (nq; the same as hw_dyn_bias); returns HW_ERR_NUMERIC if M is not
 * positive definite.  hw_dyn_solve: q̈ = M⁻¹ (Q − h) from that factor; x: nq doubles of scratch;
 * returns HW_ERR_NUMERIC if q̈ is not finite. */
int hw_dyn_factor(const hw_skeleton *s, const hw_kin *k, double *H, double *h);
int hw_dyn_solve(const hw_skeleton *s, const double *H, const double *h, const double *Q, double *qdd,
                 double *x);
/* Add to Q the generalised force of a world-frame force f (N) applied at a point (body b, local r),
 * i.e. Q += Jᵀ f. */
void hw_dyn_add_point_force(const hw_skeleton *s, const hw_kin *k, int b, const double r[2],
                            const double f[2], double *Q);
/* Add a joint torque (N·m, acting on the child, reaction on the parent) to Q. */
void hw_dyn_add_joint_torque(const hw_skeleton *s, int b, double tau, double *Q);

#endif
