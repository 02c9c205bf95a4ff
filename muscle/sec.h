/* hillwalk — series-elastic clutches (SEC), the Achilles junction, passive rotary springs
 * (hip ligament) and GH2010 joint soft limits.  Part of the muscle module (muscle/muscle.h holds the
 * Hill MTU, MTU geometry and metabolics).
 *
 * Everything here is a pure function of (constant definition, discrete state, joint angles and
 * rates): no allocation, no global state, safe to call from CVODE right-hand-side, root and event
 * callbacks.  The caller (model assembly) owns the discrete state structs and the state vector.
 *
 * Angles.  Every element works on the CLINICAL joint angles of ARCHITECTURE.md (rad; hip flexion +,
 * knee flexion +, ankle dorsiflexion +): θ = joint_sign·q + joint_offset of the skeleton joint.
 * The torques returned (τ, N·m) are generalised forces conjugate to those clinical angles
 * (τ = −∂V/∂θ for a spring of potential V): a positive τ drives the clinical angle up.  The
 * generalised force on the coordinate q of the joint is joint_sign·τ; the *_add_torques helpers do
 * that conversion and add into Q (as hw_dyn_add_joint_torque would).  Note that these are torques
 * ON the joint coordinate, i.e. the opposite sign of Winter's internal moment for flexion angles
 * (an extensor moment drives the knee-flexion angle down: τ < 0).
 *
 * Signed moment arms.  An element spanning joints j has signed arms R_j (m for linear elements,
 * dimensionless ±1 for rotary ones): its stretch grows by R_j·dθ_j, so R_j > 0 means increasing the
 * clinical angle stretches it.  Examples (clinical angles): knee extensor (quadriceps) R_knee > 0
 * (flexion stretches it); ankle dorsiflexor R_ankle = −1 (plantarflexion stretches it); ankle–knee
 * posterior (gastrocnemius) R_ankle > 0, R_knee < 0; knee–hip anterior (rectus femoris) R_knee > 0,
 * R_hip < 0; knee–hip posterior (hamstrings) R_knee < 0, R_hip > 0.
 *
 * SEC law (thesis §2.1.2, Eq. 2.1–2.3): while the clutch is engaged,
 *     s = Σ_j R_j (θ_j − θ_j(t0))        stretch (m or rad)
 *     F = k·max(s, 0)                    force (N) or torque magnitude (N·m), pull only  (Eq. 2.1)
 *     τ_j = −R_j·F                                                                        (Eq. 2.2–2.3)
 *     E = ½·k·max(s, 0)²                 stored elastic energy (J)
 * The power absorbed by the spring is p = −Σ τ_j θ̇_j = F·ṡ = dE/dt (W): positive while storing,
 * negative while returning energy.  The clutch engages on command (equilibrium = current angles) and
 * disengages by a root-found event when s returns to zero (root function g = s, falling).  Since
 * F(s = 0) = 0, the disengagement is force-continuous and returns exactly the stored energy. */
#ifndef HW_SEC_H
#define HW_SEC_H

#include <stddef.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/hw.h"

#define HW_SEC_MAX_JOINTS 2
#define HW_MAX_SECS 16
#define HW_MAX_SPRINGS 24
#define HW_MAX_JUNCTIONS 4

/* ==== the linear pull-only spring law ========================================================= */
/* Every spring here (SEC, Achilles, AP series element, hip ligament, the elastic part of a soft
 * limit) and the Chapter-2 clamped model (study/clamped.c) use these two forms of one law, so that
 * the law is written once.  Inline: they sit in RHS loops and in the clamped fit's objective. */

/* Force (N or N·m) of a pull-only linear spring of stiffness k at stretch s (m or rad):
 * F = k·max(s, 0) (Eq. 2.1).  Writes the stored energy ½·k·max(s, 0)² (J) to *energy unless NULL. */
static inline double hw_sec_force(double k, double s, double *energy)
{
    double sp = s > 0.0 ? s : 0.0;
    if (energy)
        *energy = 0.5 * k * sp * sp;
    return k * sp;
}

/* The inverse form for a spring whose force F (N or N·m, any sign) is known, e.g. the series spring
 * of a series-elastic actuator or the Achilles spring of the clamped model: returns the deflection
 * F/k and writes the stored energy ½·F²/k (J) to *energy unless NULL.  k > 0. */
static inline double hw_sec_stretch(double k, double F, double *energy)
{
    if (energy)
        *energy = 0.5 * F * F / k;
    return F / k;
}

/* ==== series-elastic clutch =================================================================== */

typedef struct hw_sec_def {
    char name[HW_NAME_MAX];
    int nj;                        /* spanned joints: 1 = monoarticular (rotary), 2 = biarticular */
    int body[HW_SEC_MAX_JOINTS];   /* skeleton body index of each spanned joint (child body) */
    double R[HW_SEC_MAX_JOINTS];   /* signed arm: ±1 (rotary) or m (linear); see the header note */
    double k;                      /* stiffness, N·m/rad (rotary) or N/m (linear), > 0 */
    int junction;                  /* index into hw_sec_set.junction of the Achilles junction this
                                      SEC's distal end attaches to, −1 if none.  A junction SEC is
                                      handled ONLY by the hw_junction_* functions (its stretch
                                      includes the junction's motion): hw_sec_eval gives it zero
                                      force and hw_sec_root the constant 1, so a loop over all SECs
                                      never counts it twice; engage it with hw_junction_engage_sec
                                      and release it with hw_junction_sec_root + hw_sec_on_root. */
} hw_sec_def;

/* Discrete state of one SEC (owned by the caller; changed only at engagement/disengagement). */
typedef struct hw_sec_state {
    int engaged;                   /* 1 while the clutch is engaged */
    double theta0[HW_SEC_MAX_JOINTS]; /* clinical angles at engagement t0, rad (reporting) */
    double lambda0;                /* equilibrium of the generalised length λ = Σ R_j θ_j (− x_J for a
                                      junction SEC) at t0: s = λ − lambda0 */
    double t_engage;               /* time of the last engagement, s */
    double t_release;              /* time of the last disengagement, s */
    int n_engage, n_release;       /* counters */
    double lost;                   /* energy discarded by forced releases (hw_sec_release), J */
} hw_sec_state;

/* Everything hw_sec_eval computes. */
typedef struct hw_sec_out {
    double s;                      /* stretch (m or rad), 0 when disengaged */
    double F;                      /* force (N) or torque magnitude (N·m), ≥ 0 */
    double tau[HW_SEC_MAX_JOINTS]; /* τ_j = −R_j·F, N·m, conjugate to the clinical angles */
    double energy;                 /* ½ k s₊², J */
    double power;                  /* absorbed power F·ṡ = −Σ τ_j θ̇_j, W (+ storing) */
} hw_sec_out;

/* A disengaged SEC (all zero). */
void hw_sec_state_init(hw_sec_state *st);
/* λ = Σ R_j θ_j at clinical angles theta[nj] (rad). */
double hw_sec_lambda(const hw_sec_def *d, const double *theta);
/* Engage at time t with the current clinical angles theta[nj] (rad): equilibrium = current length.
 * If the clutch is already engaged and stretched (s > 0) the command is ignored (the stored energy
 * is kept; the thesis engages each SEC once per cycle).  For a junction SEC use
 * hw_junction_engage_sec instead (its equilibrium includes the junction position). */
void hw_sec_engage(const hw_sec_def *d, hw_sec_state *st, const double *theta, double t);
/* Forced release (a controller command; not used by the thesis's model, where release is the
 * s = 0 event).  The energy still stored (½ k s₊²) is added to st->lost. */
void hw_sec_release(const hw_sec_def *d, hw_sec_state *st, const double *theta, double t);
/* Stretch, force, torques, energy and absorbed power at clinical angles theta[nj] (rad) and rates
 * theta_dot[nj] (rad/s; NULL: power = 0).  Disengaged: everything 0.  Returns 0, or 1
 * (recoverable, for CVODE) if an input is non-finite — out is then all zeros. */
int hw_sec_eval(const hw_sec_def *d, const hw_sec_state *st, const double *theta,
                const double *theta_dot, hw_sec_out *out);
/* Root function of the disengagement event: the stretch s while engaged (event direction −1:
 * falling through 0), the constant 1 while disengaged (never crosses). */
double hw_sec_root(const hw_sec_def *d, const hw_sec_state *st, const double *theta);
/* Handler action at a located root of hw_sec_root (falling): disengage, record t.  Call it only for
 * an engaged clutch whose root fired.  (While engaged, a stretch that goes negative right after
 * engagement — the joint moving the "shortening" way — gives zero force, like a slack cable; the
 * clutch then releases at the next falling crossing.) */
void hw_sec_on_root(hw_sec_state *st, double t);
/* Add the SEC torques τ_j to Q (nq) as generalised forces on the joint coordinates
 * (Q[q_j] += joint_sign_j·τ_j). */
void hw_sec_add_torques(const hw_sec_def *d, const hw_skeleton *s, const hw_sec_out *out, double *Q);
/* Clinical angles (rad) and rates of the SEC's joints from q, q̇ (nq; qd may be NULL: zeros). */
void hw_sec_angles(const hw_sec_def *d, const hw_skeleton *s, const double *q, const double *qd,
                   double *theta, double *theta_dot);

/* ==== Achilles junction ======================================================================= */
/* A massless node J on the plantar-flexor line of action, shared by (thesis Fig. 2-5, 3-1, §2.1.2,
 * §3.1.2):
 *   - the Achilles spring from the heel (foot) to J:  F_A = k_A·(x − l_A)₊,
 *   - the ankle plantar flexor (AP): either a force source F_m ≥ 0 (the Chapter-2 SEA, or any force
 *     the caller computed) or a Hill MTU whose linear series element runs from its CE end to J:
 *     F_m = k_SE·(a_M − x)₊, a_M = L_M(θ_a) − l_CE − l_slack,
 *   - the ankle–knee posterior SEC (gastrocnemius), spring from J to its origin above the knee:
 *     F_G = k_G·(a_G − x)₊, a_G = λ_G(θ) − λ0 (while engaged),
 * where x is the length of the Achilles spring (J's distance from the heel attachment along the
 * line, m), L_M(θ_a) = path_ref + r_a·(θ_a − theta_ref) the heel-to-AP-origin path length, and
 * λ_G = Σ R_j θ_j of the SEC.  Force balance F_A(x) = F_m(x) + F_G(x) is solved EXACTLY: the left side
 * is non-decreasing and the right non-increasing and piecewise linear in x, so the active set is
 * enumerated (hw_junction_solve).  If every force can vanish (F_m = 0 and all branches slack at
 * x = l_A), the tie is broken at x = l_A (Achilles just taut), which keeps x continuous.
 * Joint torques by virtual work (conjugate to the clinical angles):
 *   τ_ankle = −r_a·(F_m + F_G) = −r_a·F_A,  τ_knee = −R_knee·F_G  (and any other SEC joint),
 * with r_a > 0 for a plantar flexor (dorsiflexion stretches the path). */

typedef enum hw_junction_muscle_kind {
    HW_JUNCTION_MUSCLE_NONE = 0,   /* no AP branch (e.g. a component-removal variant) */
    HW_JUNCTION_MUSCLE_FORCE = 1,  /* force source: input F_m ≥ 0 (SEA / external) */
    HW_JUNCTION_MUSCLE_CE = 2      /* linear SE spring to the CE end: input l_CE */
} hw_junction_muscle_kind;

typedef struct hw_junction_def {
    char name[HW_NAME_MAX];
    int ankle_body;                /* skeleton body of the ankle joint */
    double r_ankle;                /* signed ankle arm of the Achilles / heel attachment, m (> 0) */
    double k_achilles;             /* Achilles stiffness, N/m (> 0; Eq. 2.4: Y·CSA/l) */
    double l_achilles;             /* Achilles rest (slack) length, m (> 0) */
    hw_junction_muscle_kind muscle_kind;
    int muscle;                    /* index into hw_muscle_set of the AP muscle, −1 if none/unknown */
    double k_se;                   /* AP series-element stiffness, N/m (CE mode) */
    double l_slack;                /* AP series-element slack length, m (CE mode) */
    double path_ref;               /* heel-to-AP-origin path length at theta_ref, m (CE mode) */
    int path_ref_auto;             /* 1: path_ref = l_achilles + l_opt + l_slack of the muscle (the
                                      default: CE at l_opt, both springs slack at theta_ref), kept
                                      so by users that change the muscle's parameters */
    double theta_ref;              /* clinical ankle angle of path_ref, rad */
    int sec;                       /* index into hw_sec_set.sec of the ankle–knee posterior SEC, −1 */
} hw_junction_def;

/* Inputs of one junction evaluation. */
typedef struct hw_junction_in {
    double theta_ankle;            /* clinical ankle angle, rad */
    double theta_sec[HW_SEC_MAX_JOINTS]; /* clinical angles of the SEC's joints (its order), rad */
    double F_muscle;               /* FORCE mode: AP force, N (negative treated as 0) */
    double l_ce;                   /* CE mode: AP contractile-element length, m */
} hw_junction_in;

typedef struct hw_junction_out {
    double x;                      /* Achilles length = junction position from the heel, m */
    double F_achilles;             /* N, ≥ 0 */
    double F_muscle;               /* AP branch force, N, ≥ 0 */
    double F_sec;                  /* SEC branch force, N, ≥ 0 */
    double s_sec;                  /* SEC stretch a_G − x, m (0 if disengaged or absent) */
    double l_mtu;                  /* AP MTU length (AP origin to J) L_M − x, m: pass to hw_hill_derivs */
    double tau_ankle;              /* total junction torque on the ankle, N·m (conjugate to the
                                      clinical ankle angle): −r_a·F_m − R_ankle,SEC·F_G, which is
                                      −r_a·F_A since the loader requires equal ankle arms */
    double tau_muscle;             /* the AP part of it, −r_a·F_m, N·m */
    double tau_sec[HW_SEC_MAX_JOINTS]; /* SEC-branch torques −R_j·F_G on the SEC's joints (its
                                      order, the ankle entry included), N·m */
    double energy;                 /* elastic energy of the three springs, J */
    int taut;                      /* bit 0 Achilles, bit 1 AP branch, bit 2 SEC branch taut */
} hw_junction_out;

/* Solve the junction (exact force balance, see above).  sec_def/sec_st may be NULL (no SEC branch
 * or not engaged).  Returns 0, or 1 (recoverable) if an input is non-finite (out zeroed, x = l_A). */
int hw_junction_solve(const hw_junction_def *j, const hw_sec_def *sec_def,
                      const hw_sec_state *sec_st, const hw_junction_in *in, hw_junction_out *out);
/* Chapter 2 (clamped) inverse: the Achilles force F_A ≥ 0 is given (e.g. measured plantar-flexor
 * torque / r_a); x = l_A + F_A/k_A, the SEC force follows, and the AP force is F_A − F_G (which may
 * be negative: the SEA cannot push; reported as is in out->F_muscle).  In CE mode F_muscle is the
 * AP spring force at that x (the balance is then not enforced). */
int hw_junction_from_achilles(const hw_junction_def *j, const hw_sec_def *sec_def,
                              const hw_sec_state *sec_st, const hw_junction_in *in, double F_achilles,
                              hw_junction_out *out);
/* Engage the junction's SEC at time t: equilibrium = current branch length, i.e. the junction is
 * solved with the SEC slack and λ0 = λ_G(θ) − x, so the SEC force is continuous (zero) at t0. */
void hw_junction_engage_sec(const hw_junction_def *j, const hw_sec_def *sec_def, hw_sec_state *sec_st,
                            const hw_junction_in *in, double t);
/* Root function of the junction SEC's disengagement: its stretch a_G − x(θ) while engaged (falling),
 * 1 while disengaged.  On the root call hw_sec_on_root. */
double hw_junction_sec_root(const hw_junction_def *j, const hw_sec_def *sec_def,
                            const hw_sec_state *sec_st, const hw_junction_in *in);
/* Add the junction torques to Q (joint_sign·τ on each coordinate): tau_muscle on the ankle and
 * tau_sec[j] on each SEC joint. */
void hw_junction_add_torques(const hw_junction_def *j, const hw_sec_def *sec_def, const hw_skeleton *s,
                             const hw_junction_out *out, double *Q);

/* Fill the angle fields of `in` (theta_ankle, theta_sec) from q (nq); F_muscle / l_ce untouched. */
void hw_junction_angles(const hw_junction_def *j, const hw_sec_def *sec_def, const hw_skeleton *s,
                        const double *q, hw_junction_in *in);

/* Eq. 2.4: k = Y·CSA/l (N/m) for Young's modulus Y (Pa), cross-section CSA (m²), length l (m). */
double hw_achilles_stiffness(double youngs_modulus, double csa, double length);
/* Literature Achilles values scaled to a participant (documented in junction.c): Y = 1.2 GPa,
 * CSA = 46 mm² at 71.3 kg scaled ∝ body mass (Magnusson et al. 2003, the thesis's ref. [36]),
 * l = 0.20 m at 1.67 m scaled ∝ height.  Writes k (N/m) and l (m). */
void hw_achilles_scaled(double mass, double height, double *k, double *l);
#define HW_ACHILLES_YOUNG 1.2e9      /* Pa */
#define HW_ACHILLES_CSA_REF 46.0e-6  /* m² at HW_ACHILLES_MASS_REF */
#define HW_ACHILLES_MASS_REF 71.3    /* kg */
#define HW_ACHILLES_LEN_REF 0.20     /* m at HW_ACHILLES_HEIGHT_REF */
#define HW_ACHILLES_HEIGHT_REF 1.67  /* m */

/* ==== passive rotary springs: hip ligament and joint soft limits ============================== */
/* One-sided rotary spring on a joint (clinical angle θ, rad).  side = +1: active above the bound
 * (Δ = θ − bound > 0), side = −1: active below it (Δ = bound − θ > 0).  Torque magnitude
 *     M = k·Δ·max(0, 1 + Δ̇/v_relax)   (v_relax > 0: GH2010 soft limit, the ground law's
 *                                       spring × (1 − rate/relaxation speed) form: grows while the
 *                                       limit is compressed, fades while it relaxes; Δ̇ = side·θ̇)
 *     M = k·Δ                         (v_relax = 0: pure spring, e.g. the hip ligament)
 * and τ = −side·M (it only resists: never pulls the joint into the limit).  GH2010 limits
 * (stiffness 0.3 N·m/deg, v_relax 1 deg/s) converted to clinical angles: ankle φ12 ∈ [70°, 130°] →
 * dorsiflexion ∈ [−40°, 20°]; knee φ23 < 175° → flexion > 5°; hip φ34 < 230° → flexion > −50°. */

typedef enum hw_spring_kind { HW_SPRING_LIGAMENT = 0, HW_SPRING_LIMIT = 1 } hw_spring_kind;

typedef struct hw_spring_def {
    char name[HW_NAME_MAX];
    hw_spring_kind kind;
    int body;                      /* skeleton body of the joint */
    double bound;                  /* engagement / limit angle (clinical), rad */
    int side;                      /* +1 active above bound, −1 below */
    double k;                      /* N·m/rad, > 0 */
    double v_relax;                /* rad/s, > 0 damped (limit), 0 pure spring (ligament) */
} hw_spring_def;

typedef struct hw_spring_out {
    double delta;                  /* penetration beyond the bound, rad (≥ 0) */
    double tau;                    /* N·m, conjugate to the clinical angle */
    double energy;                 /* ½ k Δ², J (the elastic part) */
    double power;                  /* τ·θ̇, W delivered to the joint */
} hw_spring_out;

/* Evaluate at clinical angle theta (rad) and rate theta_dot (rad/s).  Returns 0, or 1 if an input
 * is non-finite (out zeroed). */
int hw_spring_eval(const hw_spring_def *d, double theta, double theta_dot, hw_spring_out *out);
/* Add τ to Q[q] as joint_sign·τ. */
void hw_spring_add_torque(const hw_spring_def *d, const hw_skeleton *s, double tau, double *Q);
/* GH2010 soft limits for one leg (ankle, knee, hip joints by body index): fills out[4] (ankle
 * upper/lower, knee, hip) and returns 4.  k = 0.3 N·m/deg, v_relax = 1 deg/s. */
int hw_spring_gh2010_limits(hw_spring_def *out, int ankle_body, int knee_body, int hip_body,
                            const char *suffix);
#define HW_GH2010_LIMIT_K (0.3 / HW_DEG)     /* N·m/rad (0.3 N·m/deg) */
#define HW_GH2010_LIMIT_VRELAX (1.0 * HW_DEG) /* rad/s (1 deg/s) */

/* ==== model-file sections ===================================================================== */

typedef struct hw_sec_set {
    int n;
    hw_sec_def sec[HW_MAX_SECS];
    int nj;
    hw_junction_def junction[HW_MAX_JUNCTIONS];
    int ns;
    hw_spring_def spring[HW_MAX_SPRINGS];   /* ligaments and joint limits */
} hw_sec_set;

/* Read the sections `secs:`, `achilles:`, `ligaments:` (alias `springs:`) and `joint_limits:` of a
 * model document (schema in muscle/sec_load.c and data/models).  Joint names are checked against the
 * skeleton; the AP muscle of an `achilles:` entry is looked up by name in `muscles` (may be NULL: the
 * index stays −1 and the name is not checked).  Absent sections: zero entries.  Errors:
 * "file:line: what is wrong, what was expected" in err, negative status. */
struct hw_muscle_set;
int hw_secs_from_doc(hw_sec_set *set, const hw_doc *doc, const hw_skeleton *s,
                     const struct hw_muscle_set *muscles, char *err, size_t n);
int hw_sec_index(const hw_sec_set *set, const char *name);      /* −1 if absent */
int hw_junction_index(const hw_sec_set *set, const char *name); /* −1 if absent */
int hw_spring_index(const hw_sec_set *set, const char *name);   /* −1 if absent */

#endif
