/* hillwalk — the files of a work-precision study (study/precision.h):
 *   precision_runs.csv  one row per run: setting, rtol, start, outcome, work (RHS calls, the finite-
 *                       difference share, steps, Jacobians, wall s), measures, errors against the
 *                       start's reference (the reference runs are the rows of setting "reference")
 *   precision.csv       one row per setting and rung over the starts: rms and max relative error of
 *                       speed, step length and COT, largest event-time and trajectory error, mean work
 *   precision.svg       the diagrams: log10 of the rms speed error against log10 RHS calls and
 *                       against log10 wall time, log10 of the event-time and trajectory errors
 *                       against log10 RHS calls; one curve per setting, one point per rung */
#ifndef HW_REPORT_PRECISION_OUT_H
#define HW_REPORT_PRECISION_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "study/precision.h"

/* Per setting and rung, over the starts. */
typedef struct hw_prec_agg {
    int completed;
    double rms_speed, rms_step, rms_cot, max_speed, max_step, max_cot, max_events, max_traj;
    double rhs, rhs_jac, steps, wall; /* means */
} hw_prec_agg;

void hw_precision_aggregate(const hw_precision *p, int s, int r, hw_prec_agg *a);
int hw_precision_write_runs_csv(FILE *out, const hw_precision *p);
int hw_precision_write_csv(FILE *out, const hw_precision *p);
int hw_precision_write_svg(FILE *out, const hw_precision *p, char *err, size_t n);
/* The three files into dir (an existing folder); 0 or a negative status with a message naming the
 * file. */
int hw_precision_write_files(const char *dir, const hw_precision *p, char *err, size_t n);

#endif
