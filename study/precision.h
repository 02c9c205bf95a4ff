/* hillwalk — work-precision study of a walker model's integration (`hillwalk precision`; files in
 * report/precision_out.h).
 *
 * A solver setting is a linear solver with optional integrator keys, written NAME[+KEY=VALUE...]:
 * NAME is klu or dense, KEY an integrator key of the model file (integrator.KEY: max_order,
 * static_elim, jac_every, setup_every, jac_keep, init_step, max_step; jacobian=fd|analytic), checked
 * as a parameter file's value is.  E.g. klu, dense, klu+static_elim=0, klu+max_order=5,
 * klu+jacobian=analytic+jac_keep=1.
 *
 * Every setting is run at every rung of a tolerance ladder: rung r scales every tolerance of the
 * model (rtol, atol and the per-part atols) by r / (the model's rtol), so a rung is named by its
 * rtol.  Each run is compared with a reference run of the model's own setting at every tolerance
 * 100× tighter than the tightest rung.  With several starts (the HAT angle perturbed by k·3e-9 rad,
 * k = −(starts/2) .. : the ensemble of bench_walk), every start has its own reference.
 *
 * Errors of a run against its reference (model/walker.h, gait/gait.h):
 *   speed, step length, net metabolic COT   relative, |x − x_ref| / |x_ref|
 *   event times   the controller's transitions (machine, leg, target state), matched in order while
 *                 they agree: the largest |t − t_ref| over the matched ones (s); n_events_matched
 *                 of the reference's n_events_ref (a run that takes another path matches fewer)
 *   trajectory    the largest |q_i(t) − q_ref,i(t)| over the record's common output times and the
 *                 generalised coordinates (m or rad)
 * Work: RHS calls (integrator + finite-difference Jacobians), accepted steps, Jacobians, wall time
 * of the run (s).  Runs are in this process, one after the other: the figures other than wall
 * time are bit-identical from run to run. */
#ifndef HW_STUDY_PRECISION_H
#define HW_STUDY_PRECISION_H

#include <stddef.h>

#include "model/walker.h"

#define HW_PREC_MAX_SETTINGS 12
#define HW_PREC_MAX_RUNGS 12
#define HW_PREC_MAX_STARTS 101
#define HW_PREC_SPEC_MAX 160
#define HW_PREC_MAX_KEYS 8

/* One solver setting, parsed. */
typedef struct hw_prec_setting {
    char spec[HW_PREC_SPEC_MAX];   /* as given, the setting's label */
    hw_solver solver;
    int jacobian;                  /* -1 = the model's; else hw_walker_jacobian */
    int nkeys;
    char key[HW_PREC_MAX_KEYS][48]; /* integrator keys (without "integrator.") */
    double value[HW_PREC_MAX_KEYS];
} hw_prec_setting;

/* The measures and work of one run. */
typedef struct hw_prec_run {
    hw_walker_outcome outcome;
    double t_end;                  /* s simulated */
    double speed, step_length, cot;
    long rhs, rhs_jac, steps, jac_evals;
    double wall;                   /* s */
    /* against the start's reference run (NaN for the reference itself) */
    double e_speed, e_step, e_cot, e_events, e_traj;
    int events_matched, events_ref;
} hw_prec_run;

typedef struct hw_precision {
    int nsettings, nrungs, nstarts;
    hw_prec_setting setting[HW_PREC_MAX_SETTINGS];
    double rtol[HW_PREC_MAX_RUNGS];  /* the rungs, as given */
    double ref_rtol;                 /* the reference runs' rtol */
    double duration;                 /* s */
    hw_prec_run ref[HW_PREC_MAX_STARTS];
    /* run[(s * nrungs + r) * nstarts + k]: setting s, rung r, start k; owned (hw_precision_free) */
    hw_prec_run *run;
} hw_precision;

/* Parse one setting (NAME[+KEY=VALUE...]) and check its keys on a copy of model m: 0, or a
 * negative status with "setting 'spec': what is wrong (expected ...)" in err. */
int hw_prec_setting_parse(hw_prec_setting *s, const hw_walker_model *m, const char *spec, char *err,
                          size_t n);
/* The run of setting s, rung rtol, start k of nstarts (hw_precision_run's loop body). */
hw_prec_run *hw_precision_at(const hw_precision *p, int s, int r, int k);

/* Run the study over model base (unchanged): settings (nsettings), rungs rtol[nrungs] (each > 0,
 * finite), nstarts 1..HW_PREC_MAX_STARTS.  progress (may be NULL) is called after every run with
 * the number done and the total.  0, or a negative status with a message (a run that fails or falls
 * is not an error: see its outcome; a reference that does not complete is). */
int hw_precision_run(hw_precision *p, const hw_walker_model *base, const hw_prec_setting *settings,
                     int nsettings, const double *rtol, int nrungs, int nstarts,
                     void (*progress)(void *ctx, int done, int total), void *ctx, char *err, size_t n);
void hw_precision_free(hw_precision *p);

#endif
