/* hillwalk — robustness maps: a walker model evaluated over a grid of one to four varied quantities,
 * or over K random samples of them, each point one walk (`hillwalk sweep`; figures in
 * report/sweep_out.h).
 *
 * A varied quantity ("axis") is named by
 *   a parameter path (model/walker_params.c: controllers.terms.sol_kf.kp, initial.qd.x, paths
 *     joined by '+' ...): the grid value is the parameter's value;
 *   gain:TERM  the grid value multiplies kp and kd of every leg copy of the controller term TERM
 *     (1 = the model as loaded);
 *   gains      the grid value multiplies kp and kd of every controller term that reads a sensor
 *     (every term but the constant ones).
 * Any parameter path works: gains, the initial state (initial.qd.x), the terrain
 * (ground.terrain.step.height) and the push (push.force, push.phase).  A path ending in .seed or
 * .count takes integers: its values are rounded to the nearest integer.
 * Grid values: v_k = from + (to − from)·k/(steps − 1), k = 0..steps−1 (steps = 1: from).  Points are
 * ordered with the first axis fastest.  Random samples (samples = K > 0): point i has on axis k the
 * value from + (to − from)·u, u uniform in [0, 1) a pure function of (seed, i, k) (splitmix64), so
 * a sample set is the same for a seed whatever the workers.
 *
 * Determinism: each point is a pure function of (model, grid values): a fresh copy of the model is
 * changed and walked, and results are placed by index, so the map is bit-identical whatever the
 * number of worker processes (nsga2's pool, forked) or the evaluator the caller gives (the DDS
 * farm: apps/sweep_dds.c). */
#ifndef HW_STUDY_SWEEP_H
#define HW_STUDY_SWEEP_H

#include <stddef.h>

#include "model/walker.h"
#include "nsga2/nsga2.h"

#define HW_SWEEP_MAX_AXES 4
#define HW_SWEEP_MAX_STEPS 1000
#define HW_SWEEP_MAX_POINTS 100000
#define HW_SWEEP_NAME_MAX 512

typedef enum hw_sweep_kind { HW_SWEEP_PARAM = 0, HW_SWEEP_TERM_SCALE, HW_SWEEP_GAINS_SCALE } hw_sweep_kind;

typedef struct hw_sweep_axis {
    char name[HW_SWEEP_NAME_MAX]; /* as given: a path, gain:TERM or gains */
    hw_sweep_kind kind;
    char term[HW_NAME_MAX];       /* HW_SWEEP_TERM_SCALE: the term's name */
    double from, to;
    int steps;                    /* 1..HW_SWEEP_MAX_STEPS (unused with random samples) */
    int integer;                  /* the values are rounded (a path ending in .seed or .count) */
} hw_sweep_axis;

/* One walk of the map. */
typedef struct hw_sweep_point {
    double v[HW_SWEEP_MAX_AXES];  /* grid values (axis 1 unused in a 1-D map) */
    int status;                   /* 0 walked (see outcome); nonzero: the point could not be set up
                                     or run (a value the model refuses, an evaluation failure) */
    hw_walker_outcome outcome;
    double time;                  /* s walked */
    double distance;              /* m */
    double speed;                 /* m/s (gait/gait.h: mean over the analysed strides, or
                                     distance/time) */
    int steps, strides;
    double cot;                   /* net metabolic COT */
    double r_angles, r_moments;   /* mean R of the joint angles and moments against the reference
                                     (NaN without a reference or strides) */
} hw_sweep_point;

/* How the points are chosen and evaluated. */
typedef struct hw_sweep_opts {
    int workers;                  /* 1 = in this process, > 1 forked workers, 0 = one per core
                                     (unused with an evaluator) */
    int samples;                  /* 0: the grid; K > 0: K random samples */
    double seed;                  /* of the samples, an integer 0..2^32 − 1 */
    const struct hw_refdata *ref; /* reference gait cycle for R (NULL: R is NaN) */
    /* NULL: the points are evaluated as workers says.  Else this evaluator (borrowed) evaluates
     * them: it must compute hw_sweep_eval_fn over the same model, axes and reference (the DDS farm,
     * apps/farm_sweep.c), on the problem hw_sweep_problem gives. */
    const hw_nsga2_evaluator *evaluator;
} hw_sweep_opts;

typedef struct hw_sweep {
    int naxes;                    /* 1..HW_SWEEP_MAX_AXES */
    hw_sweep_axis axis[HW_SWEEP_MAX_AXES];
    int samples;                  /* 0: a grid; K: K random samples */
    double seed;
    int npoints;                  /* product of the steps, or the samples */
    hw_sweep_point *pt;           /* (npoints), owned (hw_sweep_free) */
    double duration;              /* s, the model's run duration */
    int map_cot;                  /* figure: completed walks coloured by COT (1) or speed (0) */
} hw_sweep;

/* Parse "NAME=LO:HI:N" (N grid values, 1..HW_SWEEP_MAX_STEPS) or, if steps_optional, also
 * "NAME=LO:HI" (*steps = 0) into name[nn], lo, hi, steps.  0 or HW_ERR_INVALID with a message
 * quoting spec and the expected form in err. */
int hw_sweep_parse_vary(const char *spec, int steps_optional, char *name, size_t nn, double *lo,
                        double *hi, int *steps, char *err, size_t n);
/* Value of axis k of random sample i for a seed (rounded if the axis is an integer one). */
double hw_sweep_sample_value(const hw_sweep_axis *a, double seed, int i, int k);

/* Parse an axis name into a (kind, term) and check it against model m (the term or the parameter
 * exists and takes the value `from` and `to`); 0 or a negative status with a message naming the
 * axis in err. */
int hw_sweep_axis_init(hw_sweep_axis *a, const hw_walker_model *m, const char *name, double from,
                       double to, int steps, char *err, size_t n);
/* Grid value k of axis a. */
double hw_sweep_axis_value(const hw_sweep_axis *a, int k);
/* Apply grid value v of axis a to model m (changed in place, derived constants updated); 0 or a
 * negative status with a message. */
int hw_sweep_apply(hw_walker_model *m, const hw_sweep_axis *a, double v, char *err, size_t n);

/* Walk every point (the grid of the naxes axes, or o->samples random samples) over model base
 * (unchanged) on o->workers (nsga2 pool).  s receives the points (free with hw_sweep_free).  0 or a
 * negative status with a message (a failed point is not an error: see hw_sweep_point.status). */
int hw_sweep_run(hw_sweep *s, const hw_walker_model *base, const hw_sweep_axis *axes, int naxes,
                 const hw_sweep_opts *o, char *err, size_t n);
void hw_sweep_free(hw_sweep *s);

/* ---- one point, for evaluators elsewhere (the farm) ---------------------------------------- */

/* A point's evaluation: x = the naxes grid values, f = HW_SWEEP_NRES results (an encoding private to
 * sweep.c), no constraints. */
#define HW_SWEEP_NRES 9
typedef struct hw_sweep_eval {
    const hw_walker_model *base;  /* borrowed */
    const struct hw_refdata *ref; /* borrowed, may be NULL */
    const hw_sweep_axis *axes;    /* borrowed */
    int naxes;
    hw_walker_model *scratch;     /* owned: a forked process uses its own copy */
} hw_sweep_eval;
int hw_sweep_eval_init(hw_sweep_eval *e, const hw_walker_model *base, const struct hw_refdata *ref,
                       const hw_sweep_axis *axes, int naxes, char *err, size_t n);
void hw_sweep_eval_deinit(hw_sweep_eval *e);
/* An hw_nsga2_eval_fn over a hw_sweep_eval: nonzero if the point could not be set up or run. */
int hw_sweep_eval_fn(void *ctx, const double *x, double *f, double *g);
/* The evaluator's problem over the axes: naxes variables within lo[naxes]..hi[naxes] (filled),
 * HW_SWEEP_NRES objectives, no constraints. */
hw_nsga2_problem hw_sweep_problem(const hw_sweep_axis *axes, int naxes, double *lo, double *hi);

#endif
