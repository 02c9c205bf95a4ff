/* hillwalk — the walker's outputs for people: a printed summary, summary.json, gait_cycle.csv (the
 * mean cycle beside the reference), timeseries.csv and events.csv.  The figures are in
 * report/walker_figures.h. */
#ifndef HW_REPORT_WALKER_OUT_H
#define HW_REPORT_WALKER_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "gait/gait.h"
#include "model/walker.h"

/* Short human-readable summary (outcome, distance, speed, R, COT, integrator, wall time). */
void hw_walker_print_summary(FILE *f, const hw_walker *w, const hw_gait_summary *g);
/* Write dir/summary.json, dir/gait_cycle.csv (mean ± SD beside the reference), dir/timeseries.csv
 * (every recorded sample: q, GRF, activations, states) and dir/events.csv (every transition). */
int hw_walker_write_outputs(const char *dir, const char *model_path, const char *params_path,
                            const hw_walker *w, const hw_gait_summary *g, char *err, size_t n);
/* Write summary.json only (to an open stream).  Returns 0, or hw_json_finish's status (HW_ERR_IO
 * for a write error on f, HW_ERR_INVALID for a misuse of the writer). */
int hw_walker_write_summary_json(FILE *f, const char *model_path, const char *params_path,
                                 const hw_walker *w, const hw_gait_summary *g);

#endif
