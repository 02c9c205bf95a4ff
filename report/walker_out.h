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
 * (every recorded sample: q, GRF, activations, states), dir/events.csv (every transition) and
 * dir/limit_work.csv/.md (hw_limit_work_write over the analysed strides). */
int hw_walker_write_outputs(const char *dir, const char *model_path, const char *params_path,
                            const hw_walker *w, const hw_gait_summary *g, char *err, size_t n);
/* limit_work.csv and limit_work.md of lw (gait/gait.h hw_gait_limit_work): per leg and joint the
 * soft limits' positive, negative and net work, the joint's net work and the limit's share of it. */
int hw_limit_work_write(const char *dir, const hw_walker *w, const hw_limit_work *lw, char *err,
                        size_t n);
/* The same table as markdown to f under a heading of the given level ("#", "##"). */
void hw_limit_work_md(FILE *f, const hw_walker *w, const hw_limit_work *lw, const char *heading);
/* Write summary.json only (to an open stream).  Returns 0, or hw_json_finish's status (HW_ERR_IO
 * for a write error on f, HW_ERR_INVALID for a misuse of the writer). */
int hw_walker_write_summary_json(FILE *f, const char *model_path, const char *params_path,
                                 const hw_walker *w, const hw_gait_summary *g);

#endif
