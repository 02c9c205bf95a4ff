/* hillwalk — robustness of a walker to perturbations far below any physical meaning (`hillwalk
 * robust`; files in report/robust_out.h; a study's choice of a robust optimum uses the same trials,
 * study/study.h).
 *
 * "It walks 20 s" is a claim about a walker only if it survives changes of its parameters that no
 * measurement could resolve.  Trial k = 1..N at scale S multiplies every perturbed parameter p by
 * (1 + S·σ(p, k)), where σ = ±1 is the top bit of splitmix64(FNV-1a(p's name as written) ^
 * splitmix64(k)): every parameter moves by exactly the relative S, in a direction that is a pure
 * function of its name and the trial (the same whatever the parameters' order, the process or the
 * number of workers).  A parameter at 0 stays 0.  With a HAT offset H > 0 a trial also adds
 * σ("initial.q.theta", k)·H rad to the initial HAT angle (as `precision --starts` perturbs the
 * start).  Trial 0 is the walk as loaded; the tight walk is trial 0 with every tolerance of the
 * model (rtol, atol and the per-part atols) multiplied by a factor (default 0.1).
 *
 * The perturbed parameters are named by a params file (its `set:` keys but run.* and integrator.*:
 * those change how a walker is simulated, not the walker) or a study file (its parameters'
 * names); their values are the loaded model's (hw_walker_get_param). */
#ifndef HW_STUDY_ROBUST_H
#define HW_STUDY_ROBUST_H

#include <stddef.h>
#include <stdint.h>

#include "model/walker.h"

struct hw_refdata;

#define HW_ROBUST_MAX_KEYS 128
#define HW_ROBUST_MAX_FILES 8 /* HW_STUDY_MAX_FILES */
#define HW_ROBUST_KEY 256
#define HW_ROBUST_MAX_TRIALS 1000
#define HW_ROBUST_MAX_SCALES 8

/* σ(name, trial): +1 or −1 (trial >= 1). */
int hw_robust_sign(const char *name, int trial);
/* The relative perturbation factor of parameter `name` in trial k at scale S: 1 + S·σ(name, k)
 * (1 for k = 0). */
double hw_robust_factor(const char *name, int trial, double scale);

/* The parameters a robustness check perturbs. */
typedef struct hw_robust_keys {
    int n;
    char key[HW_ROBUST_MAX_KEYS][HW_ROBUST_KEY];
    double value[HW_ROBUST_MAX_KEYS]; /* the model's values (hw_robust_keys_values) */
    int line[HW_ROBUST_MAX_KEYS];     /* line of each in the file it was read from, */
    int file[HW_ROBUST_MAX_KEYS];     /* files[file[i]] (a derived study's names may be its base's) */
    char path[1024];                  /* the file named */
    int nfile;
    char files[HW_ROBUST_MAX_FILES][1024]; /* the files read: path, then a study file's bases */
} hw_robust_keys;

/* Read the names from a params file (`set:` keys but run.*, integrator.*) or a study file
 * (`parameters:` names; a derived study's as derived, study/study_derive.c).  0, or HW_ERR_IO /
 * HW_ERR_PARSE / HW_ERR_LIMIT with "file:line: ..." in err (a file with neither, a non-string
 * name, more than HW_ROBUST_MAX_KEYS). */
int hw_robust_keys_load(hw_robust_keys *k, const char *path, char *err, size_t n);
/* The values of the names in model m; 0 or HW_ERR_NOTFOUND / HW_ERR_INVALID with
 * "file:line: parameter ...: what is wrong" in err. */
int hw_robust_keys_values(hw_robust_keys *k, const hw_walker_model *m, char *err, size_t n);
/* Apply trial `trial` at relative scale `scale` and HAT offset `hat` (rad) to model m (a copy of
 * the model the values were taken from); 0 or a negative status with a message. */
int hw_robust_apply(hw_walker_model *m, const hw_robust_keys *k, int trial, double scale,
                    double hat, char *err, size_t n);
/* Multiply every tolerance of m (rtol, atol, the per-part atols) by factor. */
void hw_robust_scale_tolerances(hw_walker_model *m, double factor);

/* One walk's outcome and gait. */
typedef struct hw_robust_walk {
    int status;                 /* 0 walked (see outcome); nonzero: not set up or not run */
    hw_walker_outcome outcome;
    double time;                /* s walked */
    double speed;               /* m/s (gait/gait.h) */
    double R_mean, R[3];        /* joint-angle R against the reference (NaN without one) */
    double cot;                 /* net metabolic COT */
    int strides;                /* strides with the expected event sequence */
} hw_robust_walk;

typedef struct hw_robust_def {
    int trials;                 /* N per scale, 1..HW_ROBUST_MAX_TRIALS */
    int nscales;                /* 1..HW_ROBUST_MAX_SCALES */
    double scale[HW_ROBUST_MAX_SCALES]; /* each >= 0 */
    double hat;                 /* rad, >= 0 */
    double tight;               /* tolerance factor of the tight walk, 0 < tight < 1; 0 = none */
    int workers;                /* 1 = in this process, > 1 forked workers (nsga2 pool) */
    const struct hw_refdata *ref; /* reference curves for R (NULL: NaN) */
} hw_robust_def;

typedef struct hw_robust {
    hw_robust_def def;
    double duration;            /* s, the model's */
    hw_robust_walk base, tight; /* trial 0; the tight walk (status −1 if none) */
    hw_robust_walk *walk;       /* [s * trials + k − 1]: scale s, trial k; owned */
} hw_robust;

/* Every walk of the check over model base (unchanged), the values of keys taken from it.
 * 0, or a negative status with a message (a walk that falls or fails is a result). */
int hw_robust_run(hw_robust *r, const hw_walker_model *base, const hw_robust_keys *keys,
                  const hw_robust_def *d, char *err, size_t n);
void hw_robust_free(hw_robust *r);
static inline const hw_robust_walk *hw_robust_at(const hw_robust *r, int s, int k)
{
    return &r->walk[(size_t)s * (size_t)r->def.trials + (size_t)(k - 1)];
}

/* The spread of one scale's trials: walks that reached the duration, those among them inside
 * [lo, hi] m/s (lo > hi: no window, every completed walk), and min/max of speed, R and COT over
 * the completed walks (NaN if none), the earliest and latest fall time (NaN if none). */
typedef struct hw_robust_stats {
    int n, completed, in_window;
    double speed_min, speed_max, R_min, R_max, cot_min, cot_max, fall_min, fall_max;
} hw_robust_stats;
void hw_robust_stats_of(const hw_robust_walk *w, int n, double lo, double hi, hw_robust_stats *st);

#endif
