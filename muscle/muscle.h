/* hillwalk — Hill-type muscle-tendon units (MTU), MTU geometry and muscle metabolics.
 *
 * Everything here is a pure function of (constant parameters, state, joint angles/velocities): no
 * allocation, no global state, safe to call from a CVODE right-hand side.  The model assembly owns
 * the state vector; this module only evaluates laws.  (SECs, passive springs, the Achilles junction
 * are declared in muscle/sec.h.)
 *
 * Sign conventions (ARCHITECTURE.md, thesis §3.1.2):
 *   - lengths in m, forces in N, time in s;
 *   - v_CE > 0 is lengthening (eccentric), v_CE < 0 shortening (concentric), as in the thesis;
 *   - hw_hill_params.v_max is the POSITIVE magnitude of the maximum shortening speed, m/s (the thesis
 *     writes v_max < 0; every formula below is the thesis's with v_max(thesis) = −v_max(here)).
 *
 * Laws (thesis Eq. 3.1–3.4, Geyer & Herr 2010):
 *   f_l(l)  = exp(c·|(l − l_opt)/(l_opt·w)|³)                                        (Eq. 3.2)
 *   f_v(v)  = (V + v)/(V − K·v)                                    v < 0  (Hill)      (Eq. 3.3)
 *           = N + (N − 1)(v − V)/(7.56·K·v + V)                    0 ≤ v ≤ V
 *           = regularised smooth limit for v > V (see hw_hill_fv)   (V = v_max > 0)
 *   F_PE    = Fmax·((l_CE − l_opt)/(l_opt·w))²                    l_CE > l_opt
 *   F_BE    = Fmax·((l_CE − l_opt(1 − w))/(l_opt·w/2))²          l_CE < l_opt(1 − w)
 *   F_SE    = Fmax·(ε/ε_ref)², ε = (l_SE − l_slack)/l_slack        (GH2010 quadratic) or
 *           = k_SE·(l_SE − l_slack)                                 (linear, Endo), both only pull
 *   force balance (GH2010): F_SE + F_BE = (a·f_l·Fmax + F_PE)·f_v, solved for f_v, inverted for v_CE
 *   activation: τ·ȧ = S − a, S clamped to [0.01, 1]                                  (Eq. 3.4)
 *   F_CE = a·Fmax·f_l·f_v                                                             (Eq. 3.1)
 */
#ifndef HW_MUSCLE_H
#define HW_MUSCLE_H

#include <stddef.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/hw.h"

/* ==== Hill MTU ================================================================================ */

typedef enum hw_se_kind {
    HW_SE_QUADRATIC = 0, /* GH2010: F = Fmax·(ε/ε_ref)² for ε > 0 */
    HW_SE_LINEAR = 1     /* Endo 2012: F = k_SE·(l_SE − l_slack) for l_SE > l_slack */
} hw_se_kind;

typedef struct hw_hill_params {
    double Fmax;        /* maximum isometric force, N (> 0) */
    double l_opt;       /* CE optimal length, m (> 0) */
    double v_max;       /* maximum shortening speed, m/s, POSITIVE (GH2010: 6..12 l_opt/s) */
    double l_slack;     /* SE slack length, m (> 0) */
    double w;           /* f_l width, fraction of l_opt (0.56) */
    double c;           /* f_l shape, ln 0.05 */
    double N;           /* eccentric force enhancement, f_v(+v_max) (1.8 thesis, 1.5 GH2010) */
    double K;           /* Hill curvature constant (5) */
    hw_se_kind se_kind; /* series elasticity law */
    double k_se;        /* N/m, linear SE stiffness (HW_SE_LINEAR only) */
    double eps_ref;     /* SE reference strain (HW_SE_QUADRATIC only; 0.04) */
    int use_pe;         /* nonzero: parallel elasticity on (default 1) */
    int use_be;         /* nonzero: buffer elasticity on (default 1) */
    double tau;         /* excitation-contraction time constant, s (0.01) */
    double s_min;       /* stimulation clamp, lower (0.01) */
    double s_max;       /* stimulation clamp, upper (1) */
    double a_pre;       /* pre-stimulation / initial activation (0.01); added to S by callers that
                           model Eq. 3.4's prestim (hw_hill_derivs does NOT add it) */
    double slow_twitch; /* slow-twitch fibre fraction 0..1 (metabolics; GH2010 README) */
    double mass;        /* muscle mass, kg (metabolics; 0 = derive from Fmax, l_opt, see
                           hw_metab_muscle_mass) */
    /* Derived from the fields above by hw_hill_finalize, never set directly: the laws multiply
     * where the straightforward formulas divide.  After any change above, hw_hill_finalize. */
    double inv_lw;      /* 1/(l_opt·w), 1/m */
    double inv_lw_half; /* 1/(l_opt·w·0.5), 1/m (buffer element) */
    double l_min;       /* l_opt·(1 − w), m (buffer element engages below it) */
    double inv_se;      /* 1/(l_slack·eps_ref), 1/m (HW_SE_QUADRATIC; 0 otherwise) */
    double inv_tau;     /* 1/tau, 1/s */
    double den_min;     /* HW_HILL_DEN_MIN·Fmax, N */
    double inv_n1;      /* 1/(N − 1) */
    double k756;        /* 7.56·K */
    double inv_sd;      /* 1/(s·Δ) of the continuation above v_max (see hw_hill_fv) */
    double fmax_vmax;   /* Fmax·v_max, W (Minetti metabolic scale) */
} hw_hill_params;

/* Everything hw_hill_derivs computes at one instant. */
typedef struct hw_hill_out {
    double da;          /* ȧ, 1/s */
    double dl_ce;       /* l̇_CE = v_CE, m/s */
    double l_se;        /* l_MTU − l_CE, m */
    double F_se;        /* series-element force = MTU force, N (≥ 0) */
    double F_ce;        /* contractile force a·Fmax·f_l·f_v, N */
    double F_pe;        /* parallel-element force (before the f_v factor), N */
    double F_be;        /* buffer-element force, N */
    double v_ce;        /* CE velocity, m/s (+ lengthening) */
    double f_l, f_v;    /* force-length and force-velocity factors (f_v after regularisation) */
    double stim;        /* clamped stimulation used, 0..1 */
    int regularised;    /* bit 0: force-balance denominator floored; bit 1: f_v beyond N (v > v_max)
                           bit 2: f_v below 0 clipped (slack tendon); 0 = exact thesis law */
    double v_n;         /* v_CE/v_max as the inversion formed it (v_ce = v_max·v_n), dimensionless */
} hw_hill_out;

/* Defaults: GH2010 shared constants (w 0.56, c ln 0.05, N 1.5, K 5, quadratic SE ε_ref 0.04, PE/BE on,
 * τ 0.01 s, S ∈ [0.01, 1], a_pre 0.01); Fmax, l_opt, v_max, l_slack are zero and must be set, then
 * hw_hill_finalize. */
hw_hill_params hw_hill_default_params(void);
/* 0 if every parameter is finite and in range, else HW_ERR_INVALID with a message in err. */
int hw_hill_check(const hw_hill_params *p, char *err, size_t n);
/* Check p (hw_hill_check) and compute its derived constants (as MuJoCo's mj_setConst).  Every law
 * below reads them: call it once the parameters are set and again after any change.  Returns 0, or
 * hw_hill_check's status (the derived constants are then left as they were). */
int hw_hill_finalize(hw_hill_params *p, char *err, size_t n);

/* Force-length factor f_l(l_CE) (Eq. 3.2), in (0, 1]. */
double hw_hill_fl(const hw_hill_params *p, double l_ce);
/* Force-velocity factor f_v(v_CE) (Eq. 3.3) with v_CE in m/s (+ lengthening).  Exact thesis law for
 * v ≤ v_max.  For v > v_max (lengthening faster than v_max, where the thesis law tends to its pole-free
 * asymptote N + (N−1)/(7.56K)) the regularised law
 *   f_v = N + (s·Δ)·atanh((v − v_max)/Δ),  s = (N − 1)/(v_max·(1 + 7.56K)),  Δ = HW_HILL_VSAT·v_max,
 * is used: C¹ at v = v_max, unbounded as v → v_max + Δ, so that its inverse (hw_hill_fv_inverse) is a
 * smooth saturation of v_CE at v_max + Δ.  Returns f_v ≥ 0. */
double hw_hill_fv(const hw_hill_params *p, double v_ce);
/* Inverse of hw_hill_fv: v_CE (m/s) for a force-velocity factor f ≥ 0 (f < 0 is treated as 0, giving
 * −v_max), formed as v_max·v_n with v_n in units of v_max (as hw_hill_derivs forms it).  Continuous
 * and finite for every finite f; v ∈ [−v_max, v_max·(1 + HW_HILL_VSAT)] (the upper end reached when
 * tanh rounds to 1). */
double hw_hill_fv_inverse(const hw_hill_params *p, double f);
#define HW_HILL_VSAT 9.0 /* saturation of v_CE beyond v_max, in units of v_max (v_CE < 10·v_max) */
/* Floor on the force-balance denominator a·f_l·Fmax + F_PE, as a fraction of Fmax. */
#define HW_HILL_DEN_MIN 1e-6

/* Passive element forces, N (the laws hw_hill_derivs evaluates). */
double hw_hill_se_force(const hw_hill_params *p, double l_se);
double hw_hill_pe_force(const hw_hill_params *p, double l_ce);
double hw_hill_be_force(const hw_hill_params *p, double l_ce);
/* Inverse of the SE law: l_SE (m) carrying force F ≥ 0 (F ≤ 0 gives l_slack). */
double hw_hill_se_length(const hw_hill_params *p, double F);

/* The MTU state derivatives and outputs at MTU length l_mtu (m), raw stimulation stim (clamped here
 * to [s_min, s_max]), activation a and CE length l_ce (m), from the laws above (p finalized).
 * Regularisation (documented in hill.c): denominator floored at HW_HILL_DEN_MIN·Fmax, f_v clipped at
 * 0 below and smoothly saturated above.  out may not be NULL.  Returns 0, or 1 (recoverable: CVODE
 * should retry with a smaller step) if an input is non-finite or l_ce ≤ 0 — out is then still filled
 * with finite values (zero forces). */
int hw_hill_derivs(const hw_hill_params *p, double l_mtu, double stim, double a, double l_ce,
                   hw_hill_out *out);
/* The MTU force F_SE (N) that hw_hill_derivs(p, l_mtu, stim, a, l_ce, out) puts in out->F_se for any
 * finite stim, bit for bit, without the rest of the state derivatives: F_SE(l_mtu − l_ce), or 0
 * where hw_hill_derivs rejects its inputs (non-finite l_mtu, a or l_ce; l_ce <= 0).  For callers that
 * need the force only (sensors, records). */
double hw_hill_mtu_force(const hw_hill_params *p, double l_mtu, double a, double l_ce);

/* CE length (m) in static equilibrium (v_CE = 0) at activation a and MTU length l_mtu: solves
 * F_SE(l_mtu − l) + F_BE(l) = a·Fmax·f_l(l) + F_PE(l) by bisection on l ∈ (0, l_mtu).  Useful for
 * initial states.  Returns 0 or HW_ERR_NUMERIC if no bracket exists. */
int hw_hill_equilibrium(const hw_hill_params *p, double l_mtu, double a, double *l_ce);

/* Partial derivatives of the Hill MTU's ȧ, l̇_CE and F_SE (hw_hill_derivs) with respect to a, l_CE
 * and l_MTU, at the inputs of a call that returned `o` (the stimulation is an input: ∂ȧ/∂a = −1/τ).
 * Exact derivatives of the piecewise laws (Eq. 3.2-3.4, the SE/PE/BE springs, the inverse force-velocity
 * relation with its continuation above v_max); at a breakpoint, the derivative of the branch the law
 * takes; on a floored force-balance denominator or a capped velocity, the floor's (constant) one.
 * Returns 0, or 1 (all zero) for an input hw_hill_derivs reports as out of its domain. */
typedef struct hw_hill_jac {
    double da_da;                 /* ∂ȧ/∂a, 1/s */
    double dv_da, dv_dl, dv_dlm;  /* ∂l̇_CE/∂a (m/s), ∂l̇_CE/∂l_CE (1/s), ∂l̇_CE/∂l_MTU (1/s) */
    double dF_dl, dF_dlm;         /* ∂F_SE/∂l_CE, ∂F_SE/∂l_MTU, N/m */
} hw_hill_jac;
int hw_hill_jacobian(const hw_hill_params *p, double l_mtu, double a, double l_ce, const hw_hill_out *o,
                     hw_hill_jac *d);

/* ==== MTU geometry ============================================================================ */

#define HW_MTU_MAX_JOINTS 3

typedef enum hw_arm_kind {
    HW_ARM_CONST = 0, /* Δl = −d·ρ·r·(φ − φ_ref), moment arm d·ρ·r */
    HW_ARM_COS = 1    /* GH2010: Δl = −d·ρ·r·[sin(φ − φ_max) − sin(φ_ref − φ_max)], arm ∝ r·cos(φ−φ_max) */
} hw_arm_kind;

typedef enum hw_torque_arm {
    HW_TORQUE_CONSISTENT = 0, /* τ = −F·∂l/∂φ (virtual work exact; includes ρ) */
    HW_TORQUE_GH2010 = 1      /* τ = d·r·cos(φ − φ_max)·F (GH2010 Simulink: no ρ; not energy
                                 consistent by the factor 1/ρ) */
} hw_torque_arm;

/* One spanned joint.  φ is the joint angle in the frame the parameters are given in:
 * φ = phi_zero + phi_sign·θ_clin, with θ_clin = joint_sign·q + joint_offset the skeleton's clinical
 * angle (rad).  GH2010 internal angles: ankle φ12 = 90° − dorsiflexion, knee φ23 = 180° − flexion,
 * hip φ34 = 180° − flexion, i.e. phi_zero = π/2 or π, phi_sign = −1.  d = +1 if the muscle's force
 * drives φ up (it lengthens when φ decreases), −1 if it drives φ down. */
typedef struct hw_mtu_joint {
    int q;              /* generalised-coordinate index of the joint */
    double dphi_dq;     /* = phi_sign·joint_sign (±1) */
    double phi_q0;      /* φ at q = 0, rad: phi_zero + phi_sign·joint_offset */
    hw_arm_kind kind;
    double r;           /* m, > 0 */
    double phi_max;     /* rad (HW_ARM_COS only) */
    double phi_ref;     /* rad: Δl = 0 here */
    double rho;         /* length factor (pennation/compliance, GH2010), > 0 */
    double d;           /* +1 or −1, see above */
    /* derived by hw_geom_finalize, never set directly */
    double c;           /* −d·ρ·r, m */
    double s_ref;       /* sin(φ_ref − φ_max) (HW_ARM_COS; else 0) */
    double c0, s0;      /* cos, sin(φ_q0 − φ_max) (HW_ARM_COS; else 0) */
    double arm_k;       /* moment arm per unit ∂l/∂q: −1/ρ (HW_TORQUE_GH2010) or −1 */
} hw_mtu_joint;

typedef struct hw_mtu_geom {
    int nj;                              /* spanned joints, 1..HW_MTU_MAX_JOINTS */
    hw_mtu_joint j[HW_MTU_MAX_JOINTS];
    double l_ref;                        /* MTU length with every φ = φ_ref: l_opt + l_slack, m */
    hw_torque_arm torque_arm;
} hw_mtu_geom;

/* Fill one joint entry from a skeleton joint (its q index, sign and offset) and a frame
 * (phi_zero rad, phi_sign ±1). */
void hw_mtu_joint_frame(hw_mtu_joint *j, const hw_skeleton *s, int body, double phi_zero,
                        double phi_sign);
/* Compute the derived constants of every spanned joint (as MuJoCo's mj_setConst): call it once the
 * joints and the torque-arm mode are set and again after any change. */
void hw_geom_finalize(hw_mtu_geom *g);
/* φ of spanned joint i at q (rad). */
double hw_geom_phi(const hw_mtu_geom *g, int i, const double *q);
/* MTU length (m) at q and dl_dq[i] = ∂l/∂q_{j[i].q} (m/rad) per spanned joint (may be NULL; the
 * lengthening speed is Σ dl_dq[i]·q̇_{j[i].q}); g finalized.
 * A HW_ARM_COS joint's sin/cos(φ − φ_max) follow from the cosine and sine of its coordinate by angle
 * addition, φ − φ_max = dphi_dq·q + (φ_q0 − φ_max): csq[k][0] = cos q_k, csq[k][1] = sin q_k for
 * every coordinate k such a joint spans (others not read), so that a caller that has them (the
 * walker: from the segment angles of its kinematics) evaluates no trigonometric function; csq NULL:
 * computed here from q. */
double hw_geom_length(const hw_mtu_geom *g, const double *q, const double (*csq)[2],
                      double *dl_dq);
/* The moment arms (m) of every spanned joint, arm[g->nj] (caller storage), from the dl_dq that
 * hw_geom_length wrote at the same q: arm[i] = dl_dq[i]·arm_k (τ_i = arm[i]·F). */
void hw_geom_arms_from_dl(const hw_mtu_geom *g, const double *dl_dq, double *arm);
/* Moment arm of spanned joint i (m) at q: hw_geom_arms_from_dl's arm[i]. */
double hw_geom_moment_arm(const hw_mtu_geom *g, int i, const double *q);
/* Adds arm[i]·F to Q[j[i].q] (N·m) for every spanned joint, arms from hw_geom_arms_from_dl. */
void hw_geom_add_torques_arms(const hw_mtu_geom *g, const double *arm, double F, double *Q);
/* Generalised forces of MTU force F (N, ≥ 0 pulls) at q: hw_geom_length's dl_dq, its arms, added
 * to Q (N·m, acting on the coordinate q, i.e. as hw_dyn_add_joint_torque would).  With
 * HW_TORQUE_CONSISTENT, Σ τ_i·q̇_i = −F·(lengthening speed) exactly. */
void hw_geom_add_torques(const hw_mtu_geom *g, const double *q, double F, double *Q);

/* Jacobian pattern of one MTU's two state rows (a, l_CE): writes the state columns the l̇_CE row
 * depends on (a_col, lce_col, and q_off + j[i].q for each spanned joint) into cols (capacity max);
 * returns the count.  ȧ depends on a (and on whatever the stimulation depends on: the caller's
 * controller).  The caller passes these to hw_sim_depends. */
int hw_muscle_pattern(const hw_mtu_geom *g, int a_col, int lce_col, int q_off, int *cols, int max);

/* ==== metabolics (Eq. 3.13) =================================================================== */

typedef enum hw_metab_kind {
    HW_METAB_MINETTI = 0,   /* default: Ė = P(u)·a·Fmax·v_max, Minetti & Alexander 1997 */
    HW_METAB_UMBERGER = 1,  /* Umberger, Gerritsen & Martin 2003 */
    HW_METAB_BHARGAVA = 2   /* Bhargava, Pandy & Anderson 2004 */
} hw_metab_kind;

/* Instantaneous muscle state the metabolic models may need. */
typedef struct hw_metab_in {
    double stim;  /* excitation u (clamped stimulation), 0..1 */
    double a;     /* activation */
    double l_ce;  /* m */
    double v_n;   /* CE velocity in units of v_max (v_CE = v_max·v_n, + lengthening): hw_hill_out.v_n */
    double F_ce;  /* active CE force a·Fmax·f_l·f_v, N */
    double f_l;   /* force-length factor */
} hw_metab_in;

/* Minetti & Alexander (1997) normalised power P(u), u = v_CE/(−v_max) (shortening positive), clamped
 * to [−1, 1]; lengthening branch documented in metabolic.c. */
double hw_metab_minetti_P(double u);
/* Muscle mass (kg) from Fmax, l_opt: ρ·(Fmax/σ)·l_opt, σ = 0.25 MPa, ρ = 1059.7 kg/m³. */
double hw_metab_muscle_mass(const hw_hill_params *p);
#define HW_METAB_SIGMA 0.25e6   /* specific tension, Pa (Umberger 2003) */
#define HW_METAB_DENSITY 1059.7 /* muscle density, kg/m³ (Umberger 2003, after Mendez & Keys 1960) */
/* Metabolic power (W, ≥ 0 for Minetti) of one muscle (p finalized).  Minetti: P(−v_n)·a·(Fmax·v_max).
 * Pure; integrate it as a quadrature state. */
double hw_metab_rate(hw_metab_kind kind, const hw_hill_params *p, const hw_metab_in *in);
/* Convenience: build hw_metab_in from a hw_hill_derivs output. */
hw_metab_in hw_metab_in_from(const hw_hill_out *o, double a, double l_ce);
/* "minetti", "umberger", "bhargava" → kind; returns 0 or HW_ERR_NOTFOUND. */
int hw_metab_kind_parse(const char *name, hw_metab_kind *kind);
/* kind → its name (a static string; "?" for a value out of range). */
const char *hw_metab_kind_name(hw_metab_kind kind);

/* ==== model-file section `muscles:` =========================================================== */

#define HW_MAX_MUSCLES 32

typedef struct hw_muscle_def {
    char name[HW_NAME_MAX];
    double v_max_lopt;    /* maximum shortening speed as the model file gives it, l_opt/s (> 0) */
    hw_hill_params p;     /* p.v_max = v_max_lopt·p.l_opt (hw_muscle_finalize) */
    hw_mtu_geom g;        /* g.l_ref = p.l_opt + p.l_slack (hw_muscle_finalize) */
} hw_muscle_def;

typedef struct hw_muscle_set {
    int n;
    hw_muscle_def m[HW_MAX_MUSCLES];
    hw_metab_kind metab;  /* `metabolics:` key of the section (default minetti) */
} hw_muscle_set;

/* Read the `muscles:` section of a model document (schema: data/models/gh2010_muscles.yaml).  Joint
 * names are checked against the skeleton.  Absent section: set->n = 0, returns 0.  Errors:
 * "file:line: ..." in err, negative status. */
int hw_muscles_from_doc(hw_muscle_set *set, const hw_doc *doc, const hw_skeleton *s, char *err,
                        size_t n);
/* Same, from the `muscles:` node itself (a map with `defaults`, `list`, ...). */
int hw_muscles_from_node(hw_muscle_set *set, const hw_node *node, const hw_skeleton *s, char *err,
                         size_t n);
/* Index of a muscle by name, −1 if absent. */
int hw_muscle_index(const hw_muscle_set *set, const char *name);
/* Everything of md that follows from its other fields: p.v_max = v_max_lopt·p.l_opt, g.l_ref =
 * p.l_opt + p.l_slack, then hw_hill_finalize(&md->p) and hw_geom_finalize(&md->g).  The loader calls
 * it for every muscle; call it after any change to md (a parameter file's muscle.<name>.<field>).
 * Returns 0 or hw_hill_finalize's status (message in err). */
int hw_muscle_finalize(hw_muscle_def *md, char *err, size_t n);

#endif
