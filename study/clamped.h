/* hillwalk — the kinematically clamped leg model of thesis Chapter 2 (§2.1.2–2.1.4).
 *
 * Joint angles follow a reference gait cycle (gait/refdata.h).  Units (arrangement from a model file,
 * data/models/endo2012_clamped.yaml):
 *   - SEC  series-elastic clutch: spring + clutch, engaged once per cycle at time t0 (percent of the
 *          cycle), equilibrium = the unit's length at t0, pulls only, disengages when its stretch
 *          returns to zero (it can re-engage only at the next t0).  Stretch s = Σ_j R_j (θ_j − θ_j(t0))
 *          (Eq. 2.1), force F = k·s₊, joint moments (Winter's sign: extensor/plantarflexor +)
 *          M_j = R_j·F (Eq. 2.2–2.3; sec.h's τ_j = −R_j F is the same law in clinical-angle sign).
 *          A unit flagged `junction` (ankle–knee posterior, gastrocnemius) ends on the Achilles
 *          junction instead of the foot: its ankle part of the length is R_a θ_a − x_A.
 *   - SEA  series-elastic actuator (force source + linear spring), tension only; the hip pair supplies
 *          the hip moment left over by the knee–hip SECs and the ligament (extensor: R_hip = +1,
 *          flexor: −1); the ankle SEA (soleus, `junction`) supplies F_A − F_gas.  Motor power
 *          P_m = −F·(l̇_out − Ḟ/k) (+ = concentric).
 *   - LIGAMENT hip ligament, a one-sided rotary spring engaging at a hip angle.
 *   - the Achilles spring, heel to junction, k_A = Y·CSA/l (Eq. 2.4), carries F_A = M_ankle₊ / r_A.
 * Angles are clinical (hip/knee flexion +, ankle dorsiflexion +, rad); moments Winter's convention.
 *
 * Discretisation: the 101-point cycle (100 unique samples, period T).  Engagement and release are
 * located inside intervals (linear interpolation of the angles), and the work of every interval is the
 * exact change of the linear spring's energy, so each unit's energy bookkeeping closes to rounding.
 *
 * Fitting (§2.1.3, steps 1–5): Achilles force/length from the plantarflexor moment; ankle-only SECs by
 * least squares to the dorsiflexor part of the ankle moment; the knee-spanning SECs by least squares to
 * the knee moment (GA = nsga2 with one objective, then NLopt bounded local search); the hip SEA
 * springs + ligament minimise the hip motors' positive work; the ankle SEA spring minimises its motor's
 * positive work.  Deterministic for a given seed.  No global state; nothing prints. */
#ifndef HW_STUDY_CLAMPED_H
#define HW_STUDY_CLAMPED_H

#include <stddef.h>
#include <stdint.h>

#include "core/hw.h"
#include "gait/refdata.h"
#include "model/anthro.h"

#define HW_CLAMPED_MAX_UNITS 16
#define HW_CLAMPED_NJ 3 /* joints: 0 hip, 1 knee, 2 ankle */
#define HW_CLAMPED_MAX_PARAMS 40
#define HW_CLAMPED_M (HW_REF_N - 1) /* unique samples per cycle */

enum { HW_CLAMPED_HIP = 0, HW_CLAMPED_KNEE = 1, HW_CLAMPED_ANKLE = 2 };

typedef enum hw_clamped_kind {
    HW_CLAMPED_SEC = 0,
    HW_CLAMPED_SEA = 1,
    HW_CLAMPED_LIGAMENT = 2
} hw_clamped_kind;

/* One unit of the arrangement (constant after loading). */
typedef struct hw_clamped_unit {
    char name[HW_NAME_MAX];
    hw_clamped_kind kind;
    int enabled;               /* 0: removed (variant file or --remove) */
    int rotary;                /* 1: arms are ±1 and k is N·m/rad; 0: arms in m and k is N/m */
    int junction;              /* 1: the ankle part of the path ends on the Achilles junction */
    double arm[HW_CLAMPED_NJ]; /* signed arms (see sec.h): m at the reference leg length, or ±1 */
    double k_lo, k_hi;         /* stiffness search bounds per kg of body mass (N·m/rad/kg or N/m/kg) */
    double t_lo, t_hi;         /* SEC engagement bounds, % of the cycle (may extend below 0 / above 100) */
    double a_lo, a_hi;         /* LIGAMENT engagement angle bounds, rad (clinical hip angle) */
    char emg[16];              /* muscle whose EMG the unit corresponds to (plots), "" if none */
    int nemg;
    double emg_on[2][2];  /* EMG-on intervals, % (Perry 1992 as in thesis Fig. 2-9) */
} hw_clamped_unit;

/* Fit settings (model file `fit:`). */
typedef struct hw_clamped_fit_def {
    int ga_pop;          /* GA population (even, >= 4) */
    int ga_gens;         /* GA generations */
    int local_evals;     /* NLopt evaluations per local search */
    int local_starts;    /* local searches from the best distinct GA individuals */
    double w_push;       /* penalty weight: soleus SEA asked to push (ankle N·m)² vs knee (N·m)² */
} hw_clamped_fit_def;

/* The clamped model (arrangement + literature constants). */
typedef struct hw_clamped_model {
    char name[HW_NAME_MAX];
    int nu;
    hw_clamped_unit u[HW_CLAMPED_MAX_UNITS];
    double arm_ref_leg; /* m: arms scale ∝ L_leg / arm_ref_leg */
    /* Achilles (Eq. 2.4): Y Pa, CSA m² at csa_ref_mass kg (∝ mass), length m at len_ref_height m
       (∝ height), heel moment arm m at arm_ref_leg (∝ leg length) */
    double ach_Y, ach_csa, ach_csa_ref_mass, ach_len, ach_len_ref_height, ach_arm;
    int achilles; /* 0 (`achilles: none`): no biological ankle (Appendix C's prosthesis): no
                     Achilles force, no ankle moment from the model */
    hw_clamped_fit_def fit;
} hw_clamped_model;

/* Read a clamped-model file (schema in data/models/endo2012_clamped.yaml).  Errors "file:line: ...". */
int hw_clamped_load(hw_clamped_model *m, const char *path, char *err, size_t n);
/* Index of unit `name`, -1 if absent. */
int hw_clamped_unit_index(const hw_clamped_model *m, const char *name);
/* Disable unit `name` (a Table 2.2 variant).  HW_ERR_NOTFOUND with "unknown unit 'x' (expected one
 * of: ...)" in err. */
int hw_clamped_remove(hw_clamped_model *m, const char *name, char *err, size_t n);
/* The units thesis Table 2.2 removes one at a time (re-fitting each variant), in the table's row
 * order: k = 0, 1, ..; NULL past the last. */
const char *hw_clamped_table22_unit(int k);

/* Participant-scaled inputs: angles rad, moments N·m, GRF N (the cycle's leg), body data. */
typedef struct hw_clamped_input {
    double theta[HW_CLAMPED_NJ][HW_REF_N];  /* clinical angles, rad */
    double moment[HW_CLAMPED_NJ][HW_REF_N]; /* reference moments, N·m (Winter sign) */
    double grf[2][HW_REF_N];                /* one leg's GRF forward/up, N */
    int has_grf;
    double mass, leg_length, cm_height; /* kg, m, m */
    double speed, stride_time;          /* m/s, s */
    hw_anthro_leg anthro;
} hw_clamped_input;

/* Scale a reference (per kg) to a participant.  Stride time and speed come from the reference file
 * (its kinematics define the motion); if absent, speed = the participant's and stride time =
 * 1.1396 s (Winter).  HW_ERR_INVALID if the participant is not plausible or the speed / stride time
 * are outside 0.1..5 m/s / 0.3..5 s. */
int hw_clamped_input_from_ref(hw_clamped_input *in, const hw_refdata *ref, const hw_participant *p,
                              char *err, size_t n);

/* Parameters of every unit (SI, absolute: N·m/rad or N/m). */
typedef struct hw_clamped_params {
    double k[HW_CLAMPED_MAX_UNITS];
    double t0[HW_CLAMPED_MAX_UNITS];    /* SEC engagement, % in [0, 100) */
    double angle[HW_CLAMPED_MAX_UNITS]; /* LIGAMENT engagement angle, rad */
    double k_achilles, l_achilles;      /* N/m, m */
    double r_achilles;                  /* m */
    double arm[HW_CLAMPED_MAX_UNITS][HW_CLAMPED_NJ]; /* scaled arms */
} hw_clamped_params;

/* Everything computed for one unit over the cycle. */
typedef struct hw_clamped_unit_out {
    double F[HW_REF_N];                    /* force N or torque N·m (≥ 0 for SEC/ligament/feasible SEA) */
    double s[HW_REF_N];                    /* stretch m or rad (spring deflection for SEAs) */
    double E[HW_REF_N];                    /* spring energy, J */
    double M[HW_CLAMPED_NJ][HW_REF_N];     /* Winter moments at each joint, N·m (junction units: knee only) */
    double P[HW_CLAMPED_NJ + 1][HW_REF_N]; /* power delivered at each joint [+ junction side, index 3], W */
    double Pm[HW_REF_N];                   /* SEA motor power, W (+ concentric) */
    int on[HW_REF_N];                      /* 1 engaged / force > 0 / motor active */
    double W[HW_CLAMPED_NJ + 1];           /* net work delivered per cycle at each joint [+ junction], J */
    double Wm_pos, Wm_neg;                 /* SEA motor positive / negative work, J */
    double E_release;                      /* energy released by the spring per cycle (ElaPos part), J */
    double t_engage;                       /* SEC: engagement percent (= t0) */
    double t_release;                      /* SEC: release percent, in (t0, t0 + 100] (periodic motion: the
                                              stretch is back to 0 one period after t0 at the latest) */
    double push;                           /* ankle SEA: max compression asked of it, N (0 = feasible) */
} hw_clamped_unit_out;

/* Whole-leg results and the thesis measures (Eq. 2.5–2.12). */
typedef struct hw_clamped_result {
    hw_clamped_params par;
    hw_clamped_unit_out u[HW_CLAMPED_MAX_UNITS];
    double M_model[HW_CLAMPED_NJ][HW_REF_N]; /* model joint moments, N·m */
    double F_ach[HW_REF_N], x_ach[HW_REF_N], E_ach[HW_REF_N]; /* Achilles force N, length m, energy J */
    double ach_release;                 /* Achilles energy released per cycle, J */
    double r2_knee, r2_ankle, r2_hip;   /* Eq. 2.5 */
    double W_ref[HW_CLAMPED_NJ];        /* net joint works of the reference moments, J */
    double W_model[HW_CLAMPED_NJ];      /* net joint works of the model moments, J */
    /* Eq. 2.7, ET_1→2 = (W_2 − W_1)/2 with W_j the unit's net work delivered at joint j: et_k_h over
       the knee–hip SECs (+ = knee to hip); et_a_k over the junction SEC (gastrocnemius), + = from the
       knee to the ankle side (ankle + Achilles junction), the direction of the thesis's Table 2.1
       "ET_a-k" / Table 2.2 "ET_k-a" numbers (§2.2.2: "2.5 J is transferred from knee to ankle"). */
    double et_k_h_J, et_a_k_J;          /* J */
    double et_k_h, et_a_k;              /* the same / (M g L_leg) (Eq. 2.7) */
    double act_pos_J, act_neg_J;        /* motor work of the force sources, one leg, J */
    double act_net, act_pos, act_neg, ela_pos; /* / (M g L_leg) */
    double cmt;                         /* Eq. 2.8: both legs' positive motor work / (M g D) */
    double cmt_one_leg;                 /* one leg's / (M g D) */
    double stride_length;               /* D = speed · stride time, m */
    /* whole-body energetics (Eq. 2.9–2.12), both legs */
    double com_h[HW_REF_N], com_vx[HW_REF_N], com_vy[HW_REF_N]; /* m, m/s */
    double E_pot[HW_REF_N], E_kin[HW_REF_N], E_rel[HW_REF_N];   /* J (E_rel: segments about the COM) */
    double E_pk[HW_REF_N], E_el[HW_REF_N], E_tot[HW_REF_N];     /* J */
    double W_pk, W_el, W_tot;           /* sums of positive increments, J */
    double rec_pct;                     /* Eq. 2.12 (NaN without GRF: no COM motion) */
    int has_com;                        /* 1 if the COM motion was reconstructed (GRF present) */
    double sea_push;                    /* max compression asked of any SEA, N or N·m (0 = feasible) */
    double hip_unmatched;               /* max |hip moment error|, N·m (0 unless a hip SEA is removed) */
} hw_clamped_result;

/* Default parameters: SEC t0 and k at the middle of their bounds, Achilles from the literature.
 * Fills the scaled arms. */
void hw_clamped_params_default(const hw_clamped_model *m, const hw_clamped_input *in,
                               hw_clamped_params *p);

/* Evaluate the model over the cycle for given parameters (no fitting).  Never allocates. */
void hw_clamped_evaluate(const hw_clamped_model *m, const hw_clamped_input *in,
                         const hw_clamped_params *p, hw_clamped_result *r);

/* How one step's search went: local searches run from the GA's best distinct individuals (cold)
 * and from the caller's warm starts. */
typedef struct hw_clamped_search_stats {
    int starts;          /* local searches run */
    int warm;            /* of which from warm starts */
    int won_by_warm;     /* 1 if the best came from a warm start */
    double warm_gain;    /* best cold objective − best objective (> 0: a warm start found better) */
    double restart_gain; /* objective gained by restarting Subplex from its own result */
} hw_clamped_search_stats;

/* At most this many warm starts per fit are used. */
#define HW_CLAMPED_MAX_WARM 12

/* Fit statistics per step. */
typedef struct hw_clamped_fit_info {
    long evals[6];       /* objective evaluations per step 1..5 (index 0 unused) */
    double objective[6]; /* final objective per step (step 2/3: SSE N²m²; 4/5: J) */
    double ga_best[6];   /* objective of the GA's best, before local search */
    hw_clamped_search_stats search[6];
} hw_clamped_fit_info;

/* Steps 1–5 with the model's fit settings and RNG seed.  info may be NULL.  0 or a negative status
 * (GA / NLopt failure) with a message in err. */
int hw_clamped_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                   hw_clamped_result *r, hw_clamped_fit_info *info, char *err, size_t n);
/* The same, with local searches also started from the parameters of nwarm earlier fits (of this
 * model or of one with units removed or added: the engagement times and spring constants of the
 * units this model has are used).  A removed unit's stiffness is 0 in r->par. */
int hw_clamped_fit_from(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                        const hw_clamped_params *warm, int nwarm, hw_clamped_result *r,
                        hw_clamped_fit_info *info, char *err, size_t n);
/* Thesis Table 2.2 for one participant: row 0 the full model ("none"), then one row per unit of
 * hw_clamped_table22_unit that the model has, re-fitted with that unit removed.  Cross-seeded
 * (study/clamped_family.c): each variant also starts from the full optimum, and the full model is
 * re-fitted from every variant that beats it at the unit's step (and the variants again from the
 * new full optimum), at most 3 rounds.  Objectives are compared step by step in the procedure's
 * order, equal within HW_CLAMPED_NEST_RTOL (relative): the SEC steps' stiffnesses are solved
 * exactly for given engagement times, so the full model evaluated at a variant's optimum equals the
 * variant's objective to rounding (~1e-14), and 1e-9 leaves room for the Subplex stopping tests. */
#define HW_CLAMPED_MAX_ROWS 10
#define HW_CLAMPED_NEST_RTOL 1e-9
typedef struct hw_clamped_family {
    int nrow;
    char removed[HW_CLAMPED_MAX_ROWS][HW_NAME_MAX];
    int step[HW_CLAMPED_MAX_ROWS]; /* the fit step the removed unit belongs to (2..5; row 0: 5) */
    hw_clamped_model model[HW_CLAMPED_MAX_ROWS];
    hw_clamped_result res[HW_CLAMPED_MAX_ROWS];
    hw_clamped_fit_info info[HW_CLAMPED_MAX_ROWS];
    int variants_changed; /* variant fits whose answer a warm start changed */
    int full_changed;     /* re-fits of the full model that changed its answer */
    int rounds;           /* re-fit rounds of the full model */
    int nest_violations;  /* variants still better than the full model (0 unless 3 rounds were not
                             enough) */
    hw_clamped_result scratch;
} hw_clamped_family;

/* Fit the family (with_variants 0: row 0 only).  f is large (heap-allocate it).  0 or a negative
 * status with the message in err. */
int hw_clamped_family_fit(hw_clamped_family *f, const hw_clamped_model *base,
                          const hw_clamped_input *in, uint64_t seed, int with_variants, char *err,
                          size_t n);

/* Whether the outputs of a fit are finite (every Table 2.1 measure and every enabled unit's works
 * and stiffness; NaN only allowed for the knee R² and %REC): 0, or HW_ERR_NUMERIC with "the fit
 * gave a non-finite ..." in err. */
int hw_clamped_result_check(const hw_clamped_model *m, const hw_clamped_result *r, char *err,
                            size_t n);

/* Eq. 2.5: 1 − Σ(x_ref − x_sim)² / Σ(x_ref − mean(x_ref))² over samples 0..99. */
double hw_clamped_r2(const double *ref, const double *sim);

/* Eq. 2.12 from two energy curves (101 points, periodic): writes the sums of positive increments. */
double hw_clamped_rec_pct(const double *E_pk, const double *E_el, double *W_pk, double *W_el,
                          double *W_tot);

#endif
