/* hillwalk — optimisation studies: NSGA-II over the parameters of any walker model file
 * (Endo 2012 §3.2: the objectives of Eq. 3.13–3.14, the fall treatment of Eq. 3.12).
 *
 * A study file (YAML, read with core/doc.h; every error "file:line: what is wrong, what was
 * expected") names a walker model, optional base parameters, the free parameters (params keys of
 * hw_walker_set_param with bounds), the objectives, the speed window, the treatment of falls, the
 * NSGA-II settings and the human COT band used to pick the "optimal" individual.  The format is
 * documented in study/study_load.c and by example in data/studies/gh2010_reflex.yaml.
 *
 * An evaluation is a pure function of the model and the parameter vector: the model is loaded once
 * (hw_study_eval_init), each evaluation copies it, applies the vector, runs the walker and summarises
 * the gait (hw_study_evaluate).  hw_study_optimize runs the study over the nsga2 process pool with a
 * checkpoint every generation and writes its result files (study/optimize.c).
 *
 * Constraints and falls (CH3-SPEC §4.2, §4.5), as NSGA-II constrained domination:
 *   a run that ends before the duration (fall, non-finite state, integrator failure) is infeasible
 *   with violation base + scale / max(D + N, min_progress) (defaults 10, 10, 0.1), D = forward hip
 *   travel / leg length, N = steps (touch-downs alternating between the legs, each after at least
 *   0.2 leg lengths of hip travel: contact chatter and stepping in place are no steps); its objectives are the thesis's literal
 *   cost₁ = 10 / (D + N) for the COT objectives and 1 for the 1 − R objectives;
 *   a run that reaches the duration with fewer than min_strides strides (counted with the expected
 *   swing-stance-ds event sequence) or less than min_strides leg lengths of travel (it stepped, then
 *   stood, or stepped in place) does not walk: violation base·(1 − P), P = min(strides, D) /
 *   min_strides (at least 0.001 base), so it ranks above every fall and below every walker and each
 *   stride and each leg length forward is less infeasible (standing still scores `base`); default
 *   min_strides one per 2 s of the duration, at least 1 (10 at 20 s, the strides the gait averages);
 *   a steady walker (at least min_strides strides) is infeasible by the distance of its mean speed
 *   to the speed window. */
#ifndef HW_STUDY_STUDY_H
#define HW_STUDY_STUDY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "gait/gait.h"
#include "gait/refdata.h"
#include "model/walker.h"
#include "nsga2/nsga2.h"

#define HW_STUDY_MAX_VARS 64
#define HW_STUDY_MAX_OBJ 4
#define HW_STUDY_PATH 1024
#define HW_STUDY_KEY 96
#define HW_STUDY_MAX_RSCALES 4
#define HW_STUDY_MAX_FILES 8     /* a study file and its chain of bases (study/study_derive.c) */

/* Objectives (all minimised).  Names as written in study files. */
typedef enum hw_study_obj {
    HW_STUDY_COT_METAB = 0,     /* "cot_metab": net metabolic COT over the analysed strides, Eq. 3.13 */
    HW_STUDY_ONE_MINUS_R,       /* "one_minus_mean_R": 1 − mean R of hip, knee, ankle angles, Eq. 3.14 */
    HW_STUDY_COT_MECH,          /* "cot_mech": positive CE work / (m g d) over the analysed strides */
    HW_STUDY_ONE_MINUS_R_MOMENT,/* "one_minus_mean_R_moment": 1 − mean R of the joint moments */
    HW_STUDY_ONE_MINUS_R_HIP,   /* "one_minus_R_hip": 1 − R of the hip angle alone */
    HW_STUDY_ONE_MINUS_R_KNEE,  /* "one_minus_R_knee": 1 − R of the knee angle alone */
    HW_STUDY_ONE_MINUS_R_ANKLE, /* "one_minus_R_ankle": 1 − R of the ankle angle alone */
    HW_STUDY_ONE_MINUS_MIN_R,   /* "one_minus_min_R": 1 − the least of the three angle R (a joint
                                   cannot be traded for another, as it can in the mean) */
    HW_STUDY_NOBJ_KINDS
} hw_study_obj;

/* The file name of an objective ("cot_metab", ...); NULL if out of range. */
const char *hw_study_obj_name(int obj);

/* One free parameter. */
typedef struct hw_study_var {
    char key[HW_STUDY_KEY];  /* params path (hw_walker_set_param), e.g. "controllers.terms.sol_kf.kp" */
    double lower, upper;     /* bounds as written */
    double start;            /* as written (valid if has_start) */
    int has_start;
    int per_kg;              /* bounds and start are per kg of body mass */
    double lo, hi, x0;       /* effective bounds and start (× body mass if per_kg) */
    int line;                /* line of the entry in the study file */
    int file;                /* that file: hw_study.file[file] (a derived study's entry may be
                                its base's) */
} hw_study_var;

typedef struct hw_study {
    char path[HW_STUDY_PATH];    /* the study file */
    /* every file the study is read from: file[0] the study file, then its base (`base:`), the
     * base's base, ... (study/study_derive.c); the run's identity hashes each */
    int nfile;
    char file[HW_STUDY_MAX_FILES][HW_STUDY_PATH];
    char name[HW_NAME_MAX];      /* `name:` (default: the file name without folder and .yaml) */
    char model[HW_STUDY_PATH];   /* model file, resolved relative to the study file */
    char params[HW_STUDY_PATH];  /* base params file, resolved; "" = none */
    char ref[HW_STUDY_PATH];     /* reference curves (default data/reference/winter1991_normal.csv,
                                    relative to the working directory; a `reference:` entry is
                                    resolved relative to the study file) */
    int ref_given;               /* the study file names its reference curves */
    double duration;             /* s per evaluation; 0 = the model's run.duration */
    double leg_length;           /* m, for D; 0 = hip height above the feet with every joint at 0 */
    double mass;                 /* kg, the model's body mass (hw_study_load) */
    int nvar;
    hw_study_var var[HW_STUDY_MAX_VARS];
    int nobj;
    int obj[HW_STUDY_MAX_OBJ];       /* hw_study_obj */
    double hv_ref[HW_STUDY_MAX_OBJ]; /* hypervolume reference point (default 1 each) */
    int speed_on;                /* 0: `speed_window: none` */
    double speed_lo, speed_hi;   /* m/s (default 1.2, 1.35) */
    double fall_base, fall_scale, fall_min_progress; /* violation of a fall (10, 10, 0.1) */
    int min_strides;             /* complete strides a completed run needs to count as walking
                                    (0 = one per 2 s of the duration, at least 1) */
    int pop;                     /* even, >= 4 (default 100) */
    int generations;             /* >= 1 (default 200) */
    uint64_t seed;               /* default 1 */
    double pc, eta_c;            /* SBX (0.9, 15) */
    double pm, eta_m;            /* polynomial mutation (pm < 0: 1/nvar; eta 20) */
    double seed_fraction;        /* share of the initial population seeded at/near the starts (0.1) */
    double seed_spread;          /* half-width of the seeds' uniform scatter, share of each range
                                    (0.05; the first seed is the starts exactly) */
    double cot_lo, cot_hi;       /* human net metabolic COT band for the optimum (0.19, 0.28) */
    /* `constraints: {limit_work_max: J | {hip: J, knee: J, ankle: J}}`: bounds on the work the
     * soft joint limits absorb per stride (gait/ hw_gait_limit_work over the analysed strides):
     * lim_max[0] all limits of both legs, lim_max[1..3] the hip, knee, ankle of the leg whose
     * limit there absorbs more; < 0 = no bound.  lim_on: any bound. */
    int lim_on;
    double lim_max[4];
    /* `constraints: {angle_min: {joint: knee, from: 15, to: 50, deg: 0}}`: a lower bound on a joint
     * angle of the right leg's mean gait cycle (the clinical angle of gait_cycle.csv: hip and knee
     * flexion, ankle dorsiflexion, deg) over the cycle points from..to (%, inclusive); a walker whose
     * least angle there lies below the bound is infeasible by (bound − least angle) / 10 deg,
     * added to v_limit (one gait-bounds constraint).  ang_joint: 0 hip, 1 knee, 2 ankle; < 0 none.
     * Setting it sets lim_on. */
    int ang_joint, ang_from, ang_to;
    double ang_min_deg;
    /* `constraints: {angle_max: {joint: ankle, from: 30, to: 55, deg: 12}}`: the upper bound of the
     * same kind: a walker whose largest angle over from..to lies above it is infeasible by
     * (largest angle − bound) / 10 deg, added to v_limit.  angx_joint < 0: none.  Sets lim_on. */
    int angx_joint, angx_from, angx_to;
    double ang_max_deg;
    /* The participant the model is scaled to (hw_walker_model_load_as; hw_study_load_as), or 0 and
     * 0 kg, 0 m: the model as written. */
    int participant;
    double p_mass, p_leg;
    /* hw_study_set_starts: the params file the starts were last read from (the study file's
     * `seeding: {starts:}`, then `optimize --starts`; "" = the study file's `start:` values); the
     * starts' values are then part of the run's identity */
    char starts[HW_STUDY_PATH];
    char seed_starts[HW_STUDY_PATH]; /* the study file's `seeding: {starts:}` path, or "" */
    /* `robust: {trials: N, scale: S or [S1, ...], candidates: M}` (or `optimize --robust`): the
     * optimum must be robust.  After the run the feasible walkers are taken in their order of
     * preference (the choice of the optimum below) and the first whose N perturbed copies at
     * every scale (study/robust.h: every free parameter × (1 ± S), sign a function of its name and
     * the trial) all reach the duration
     * with a steady gait inside the speed window becomes the optimum; at most M candidates are
     * tried (if none passes, the first choice stays, marked not robust).  It changes the choice,
     * not the search: it is not part of the run's identity (the study file's hash skips the
     * entry), so a finished run can be re-chosen with `--resume`.  robust_trials 0: off. */
    int robust_trials;
    int robust_nscales;                          /* 1..HW_STUDY_MAX_RSCALES when on */
    double robust_scale[HW_STUDY_MAX_RSCALES];
    int robust_candidates;
} hw_study;

/* Read and check a study file: syntax, ranges, bounds and starts, objectives; then load its model
 * (and base params) and try every free parameter's bounds and start with hw_walker_set_param, so an
 * unknown name or an invalid value is reported at the parameter's line.  0, or HW_ERR_IO /
 * HW_ERR_PARSE / HW_ERR_INVALID / HW_ERR_NOTFOUND with "file:line: ..." in err. */
int hw_study_load(hw_study *s, const char *path, char *err, size_t n);
/* hw_study_load with the model scaled to participant `id` of body mass `mass` (kg) and leg length
 * `leg` (m): per_kg bounds follow the participant's mass, every evaluation loads the scaled model. */
int hw_study_load_as(hw_study *s, const char *path, int id, double mass, double leg, char *err,
                     size_t n);
/* Replace the starts (the initial population's seeds, `seeding:`) by the values of a parameter file
 * (`set: {name: value}`, as optimal.yaml): a name that is one of the study's parameters, as the
 * study file writes it, seeds it; any other name must be a model parameter holding, to the bit, the
 * value the study's model (with its base params) gives it, so that a whole walker's file (another
 * study's optimal.yaml) seeds the study and a file of another walker is refused (run.* keys, such
 * as optimal.yaml's run.duration, are skipped: the study sets how it simulates); parameters it
 * does not name keep the study file's start.  The values are
 * written for the model file's own body (its `anthropometry:`, e.g. participant 1's optimum): for
 * a participant they are scaled as the model scales its own values (hw_walker_model_load_as_base_
 * params), so a walker of one body seeds the study of another.  Every (scaled) value must lie in
 * its parameter's bounds.  Call after hw_study_load(_as).  0, or HW_ERR_IO / HW_ERR_PARSE /
 * HW_ERR_NOTFOUND / HW_ERR_INVALID with "file:line: ..." in err (the study unchanged). */
int hw_study_set_starts(hw_study *s, const char *params_path, char *err, size_t n);
/* The study's model (with its base params) as every evaluation loads it: the participant's
 * scaling applied, to the base params too (their values are written for the model file's own
 * body, hw_walker_model_load_as_base_params; optimal.yaml writes them as this model holds them).  0 or a negative status with the loader's message. */
int hw_study_model_load(const hw_study *s, hw_walker_model *m, char *err, size_t n);

/* Physical parameter values x (nvar) of the normalised genes u (nvar, each in [0, 1]):
 * x_i = lo_i + u_i (hi_i − lo_i).  NSGA-II works on u (CH3-SPEC §4.1). */
void hw_study_denormalise(const hw_study *s, const double *u, double *x);

/* ---- one evaluation ---------------------------------------------------------------------------- */

typedef struct hw_study_result {
    int outcome;           /* hw_walker_outcome */
    int steady;            /* reached the duration with at least min_strides strides and leg
                              lengths of travel */
    double time;           /* s walked */
    double distance;       /* m, forward hip travel */
    double D;              /* distance / leg length */
    int N;                 /* steps: touch-downs alternating between the legs, each after at
                              least 0.2 leg lengths of hip travel */
    int strides_used;      /* strides in the gait averages */
    int strides;           /* right-leg strides with the expected event sequence (not packed:
                              the violation carries it) */
    double speed;          /* m/s, mean over the analysed strides (else distance / time) */
    double cot_metab, cot_mech;     /* NaN without a forward distance */
    double R[3];           /* angle R: hip, knee, ankle (NaN without analysed strides) */
    double R_mean, R_moment_mean;
    double cost1;          /* the thesis's literal cost₁: 10 / (D + N) for a fall, else cot_metab */
    double v_fall;         /* violation from falling / no steady gait (>= 0) */
    double v_speed;        /* violation of the speed window (>= 0; 0 unless steady) */
    double v_limit;        /* violation of the gait bounds (>= 0; 0 unless steady): Σ over the
                              soft-limit work bounds of (W − bound)₊ / bound, plus the angle
                              bounds' (bound − least angle)₊ / 10 deg and (largest angle −
                              bound)₊ / 10 deg */
    double limit_work;     /* J per stride absorbed by every soft limit of both legs (NaN unless
                              steady) */
    double limit_joint[3]; /* the same at the hip, knee, ankle of the leg absorbing more (not
                              packed: the violation carries it) */
    double angle_least;    /* deg: the least mean-cycle angle over the angle_min window (NaN
                              unless steady and bounded; not packed: the violation carries it) */
    double angle_most;     /* deg: the largest mean-cycle angle over the angle_max window (the
                              same terms) */
    double f[HW_STUDY_MAX_OBJ]; /* objectives (study order) */
} hw_study_result;

/* Evaluation context: the study, its model loaded once (with the base params) and the reference
 * curves.  Constant after init, so it can be shared by forked pool workers. */
typedef struct hw_study_eval {
    const hw_study *s;
    hw_walker_model *model; /* owned */
    hw_refdata *ref;        /* owned */
    double leg_length;      /* m, effective */
    int min_strides;        /* effective (the study's, or its default from the duration) */
} hw_study_eval;

int hw_study_eval_init(hw_study_eval *e, const hw_study *s, char *err, size_t n);
void hw_study_eval_deinit(hw_study_eval *e);
/* Run the walker with physical parameters x (nvar) and fill *r.  0, or a negative status when the
 * run could not be set up (a parameter the walker rejects, an impossible initial state, out of
 * memory), with the message in err. */
int hw_study_evaluate(const hw_study_eval *e, const double *x, hw_study_result *r, char *err,
                      size_t n);

/* The evaluation outputs beyond objectives and constraints, as doubles (NaN allowed), so that they
 * travel with them through the process pool. */
#define HW_STUDY_NAUX 17
void hw_study_result_pack(const hw_study_result *r, double *aux);
void hw_study_result_unpack(const double *aux, int nobj, const double *f, hw_study_result *r);

/* The evaluation hw_study_optimize runs in its pool (an hw_nsga2_eval_fn; ctx: an initialised
 * hw_study_eval): normalised genes u (nvar) -> f (nobj), g (HW_STUDY_NCON_EVAL: the fall, speed
 * and soft-limit constraints, then the packed measures).  Another evaluator (hw_study_run_def.evaluator, e.g. a
 * farm of remote workers) runs this same function on the problem of HW_STUDY_NCON_EVAL constraints. */
#define HW_STUDY_NCON_EVAL (3 + HW_STUDY_NAUX)
int hw_study_eval_fn(void *ctx, const double *u, double *f, double *g);

/* ---- the optimisation -------------------------------------------------------------------------- */

typedef struct hw_study_run_def {
    const char *out;     /* existing folder for the result files */
    int workers;         /* worker processes; 0 = serial in-process; < 0 = one per core */
    double timeout;      /* s per evaluation in the pool; <= 0 = none */
    int resume;          /* continue from out/checkpoint.txt */
    int extend;          /* with resume: to the study's generations when they exceed the
                          * checkpoint's budget (hw_nsga2_checkpoint_begin, EXTEND) */
    int force;           /* start afresh even if out/ holds another run's checkpoint */
    FILE *progress;      /* progress line per generation (NULL = quiet) */
    int progress_tty;    /* 1: one updating line (\r), 0: a plain line per generation */
    const char *program; /* program name and version recorded in the identity */
    /* Evaluations elsewhere (NULL: the pool or serial, as `workers` says): batches of the problem
     * with nvar genes in [0, 1], nobj objectives and HW_STUDY_NCON_EVAL constraints, each
     * evaluated by hw_study_eval_fn on this study; borrowed. */
    const hw_nsga2_evaluator *evaluator;
    /* Called after each generation's own log and progress line (NULL: none); nonzero stops. */
    int (*on_generation)(void *ctx, const hw_nsga2_progress *p);
    void *on_generation_ctx;
} hw_study_run_def;

hw_study_run_def hw_study_default_run_def(void);

typedef struct hw_study_run_result {
    int generations;       /* generation of the final population */
    long evals, failures;  /* evaluations and failed evaluations (crash, timeout, set-up error) */
    long evals_run;        /* evaluations done by this process (a resumed run: since the resume) */
    double sim_time_run;   /* s simulated by those evaluations (successful ones) */
    long walkers;          /* evaluations that reached the duration */
    long steady;           /* ... with an analysable gait */
    long feasible;         /* ... inside the speed window */
    long fallers;          /* evaluations that ended before the duration */
    int front_size;
    double hv;             /* hypervolume of the final feasible front at the study's hv_ref */
    int have_optimal;      /* an optimum was chosen (some feasible walker exists) */
    int optimal_in_band;   /* its COT lies in the band (else: the best R of all feasible walkers) */
    int optimal_generation, optimal_index;
    double optimal_x[HW_STUDY_MAX_VARS];
    hw_study_result optimal;
    /* the robust choice (hw_study.robust_trials > 0): candidates tried (robust.csv), those
     * rejected because a copy fell or stopped walking steadily, or only because a copy left the
     * speed window, and how many of the rejected repeat an earlier candidate's parameters (a
     * clone evaluated again: its verdict without walking); robust_found: the optimum passed; the
     * first choice's evaluation */
    int robust_tried, robust_rej_fell, robust_rej_window, robust_repeats, robust_found;
    int first_generation, first_index;
    int have_ind2, have_ind3; /* individual2.yaml / individual3.yaml written (thesis Fig. 3-14) */
    double wall;           /* s of this process's optimisation */
} hw_study_run_result;

/* Run (or resume) the study; writes into def->out: checkpoint.txt (with its identity), log.csv,
 * evaluations.csv (every evaluation), archive.csv (every walker), front.csv and optimal.yaml (a
 * params file for `simulate --params`, absent without a feasible walker).  0 or a negative status
 * with a message.  summary.json: report/study_out.h. */
int hw_study_optimize(const hw_study *s, const hw_study_run_def *def, hw_study_run_result *res,
                      char *err, size_t n);

#endif
