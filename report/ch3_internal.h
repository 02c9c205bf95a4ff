/* hillwalk — private to the report/ch3_*.c files (and test/). */
#ifndef HW_REPORT_CH3_INTERNAL_H
#define HW_REPORT_CH3_INTERNAL_H

#include "report/ch3_out.h"

/* The recorded sample nearest to t. */
const hw_walker_sample *hw_ch3_sample_at(const hw_walker *w, double t);
/* SD of the per-stride speed (m/s), step length (m, half the stride's hip travel) and stride time
 * (s) over the strides the summary analysed; NaN with fewer than two.  0 or HW_ERR_NOMEM. */
int hw_ch3_stride_sd(const hw_walker *w, const hw_gait_summary *g, double sd[3]);
/* The analysed strides' heel-strike times t0[i] → t1[i] (right leg; at most max): the count or
 * HW_ERR_NOMEM. */
int hw_ch3_strides(const hw_walker *w, const hw_gait_summary *g, double *t0, double *t1, int max);
/* Value at time t of a per-sample series x[nrec] on the record's times (linear interpolation, the
 * end values outside). */
double hw_ch3_at_time(const hw_walker *w, const double *x, double t);
/* Table 3.10 (report/ch3_table10.c): each clutch re-modelled as a Hill CE with a series spring by
 * the Appendix B procedure over the mean gait cycle: table3_10.csv/.md and its section of
 * comparison.md (cmp).  "Not computed: why" without a trace, strides, clutches or CE parameters. */
int hw_ch3_table10(const char *dir, const hw_ch3_input *in, FILE *cmp, char *err, size_t n);
/* From the walker's unit trace (report/ch3_units.c): Table 3.6, ch3_cycles.csv, Figs
 * 3-11, 3-12, 3-13, their sections of comparison.md (cmp); t36 gets Table 3.6's seven values
 * (ET_k-h, ET_a-k, %REC, ActNet, ActPos, ActNeg, ElaPos; NaN without strides or trace). */
int hw_ch3_units(const char *dir, const hw_ch3_input *in, FILE *cmp, double t36[7], char *err, size_t n);
/* Figs 3-7, 3-8, 3-9, 3-10 (report/ch3_figures.c). */
int hw_ch3_figures(const char *dir, const hw_ch3_input *in, char *err, size_t n);

#endif
