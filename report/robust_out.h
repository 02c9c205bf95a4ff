/* hillwalk — the files of a robustness check (study/robust.h): robust_runs.csv (one row per walk)
 * and robust.md (per scale: walks that reached the duration, inside the speed window, the spread of
 * speed, R and COT, the fall times; the walk as loaded and the tight walk).  Deterministic: the same
 * check gives byte-identical files. */
#ifndef HW_REPORT_ROBUST_OUT_H
#define HW_REPORT_ROBUST_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "study/robust.h"

/* Header and rows: walk (base, tight or trial), scale, trial, outcome, status, time_s, speed_m_s,
 * R_mean, R_hip, R_knee, R_ankle, cot, strides ("nan" where undefined). */
int hw_robust_write_csv(FILE *out, const hw_robust *r);
/* The table as Markdown; window [lo, hi] m/s (lo > hi: none); title names the walker. */
int hw_robust_write_md(FILE *out, const hw_robust *r, const char *title, double lo, double hi);
/* dir/robust_runs.csv and dir/robust.md; 0 or a negative status with a message naming the file. */
int hw_robust_write_files(const char *dir, const hw_robust *r, const char *title, double lo,
                          double hi, char *err, size_t n);

#endif
