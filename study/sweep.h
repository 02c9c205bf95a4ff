/* hillwalk — robustness maps: a walker model evaluated over a 1-D or 2-D grid of one or two varied
 * quantities, each grid point one walk (`hillwalk sweep`; figures in report/sweep_out.h).
 *
 * A varied quantity ("axis") is named by
 *   a parameter path (model/walker_params.c: controllers.terms.sol_kf.kp, initial.qd.x, paths
 *     joined by '+' ...): the grid value is the parameter's value;
 *   gain:TERM  the grid value multiplies kp and kd of every leg copy of the controller term TERM
 *     (1 = the model as loaded);
 *   gains      the grid value multiplies kp and kd of every controller term that reads a sensor
 *     (every term but the constant ones).
 * Grid values: v_k = from + (to − from)·k/(steps − 1), k = 0..steps−1 (steps = 1: from).  Points are
 * ordered with the first axis fastest.
 *
 * Determinism: each point is a pure function of (model, grid values): a fresh copy of the model is
 * changed and walked, and results are placed by index, so the map is bit-identical whatever the
 * number of worker processes (nsga2's pool, forked). */
#ifndef HW_STUDY_SWEEP_H
#define HW_STUDY_SWEEP_H

#include <stddef.h>

#include "model/walker.h"

#define HW_SWEEP_MAX_AXES 2
#define HW_SWEEP_MAX_STEPS 1000
#define HW_SWEEP_NAME_MAX 512

typedef enum hw_sweep_kind { HW_SWEEP_PARAM = 0, HW_SWEEP_TERM_SCALE, HW_SWEEP_GAINS_SCALE } hw_sweep_kind;

typedef struct hw_sweep_axis {
    char name[HW_SWEEP_NAME_MAX]; /* as given: a path, gain:TERM or gains */
    hw_sweep_kind kind;
    char term[HW_NAME_MAX];       /* HW_SWEEP_TERM_SCALE: the term's name */
    double from, to;
    int steps;                    /* 1..HW_SWEEP_MAX_STEPS */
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
} hw_sweep_point;

typedef struct hw_sweep {
    int naxes;                    /* 1 or 2 */
    hw_sweep_axis axis[HW_SWEEP_MAX_AXES];
    int npoints;                  /* product of the steps */
    hw_sweep_point *pt;           /* (npoints), owned (hw_sweep_free) */
    double duration;              /* s, the model's run duration */
} hw_sweep;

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

/* Walk every point of the grid of the naxes axes over model base (unchanged): workers 1 = in this
 * process, > 1 = forked workers (nsga2 pool), 0 = one per core.  s receives the points (free with
 * hw_sweep_free).  progress (may be NULL) gets one line per finished batch.  0 or a negative status
 * with a message (a failed point is not an error: see hw_sweep_point.status). */
int hw_sweep_run(hw_sweep *s, const hw_walker_model *base, const hw_sweep_axis *axes, int naxes,
                 int workers, char *err, size_t n);
void hw_sweep_free(hw_sweep *s);

#endif
