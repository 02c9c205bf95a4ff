/* hillwalk — a finished study's summary.json (the study, its settings, the counts of the run, the
 * optimum and whether simulating it again from optimal.yaml gave the same gait). */
#ifndef HW_REPORT_STUDY_OUT_H
#define HW_REPORT_STUDY_OUT_H

#include <stddef.h>

#include "gait/gait.h"
#include "study/study.h"

/* Write path (summary.json) of a finished study; resim (may be NULL) is the optimum simulated
 * again from optimal.yaml, compared with its evaluation.  0 or a negative status with a message. */
int hw_study_write_summary(const char *path, const hw_study *s, const hw_study_run_def *def,
                           const hw_study_run_result *res, const hw_gait_summary *resim, char *err,
                           size_t n);

#endif
