/* hillwalk — private to report/ch3_out.c and report/ch3_figures.c (and test/). */
#ifndef HW_REPORT_CH3_INTERNAL_H
#define HW_REPORT_CH3_INTERNAL_H

#include "report/ch3_out.h"

/* The recorded sample nearest to t. */
const hw_walker_sample *hw_ch3_sample_at(const hw_walker *w, double t);
/* SD of the per-stride speed (m/s), step length (m, half the stride's hip travel) and stride time
 * (s) over the strides the summary analysed; NaN with fewer than two.  0 or HW_ERR_NOMEM. */
int hw_ch3_stride_sd(const hw_walker *w, const hw_gait_summary *g, double sd[3]);
/* Figs 3-7, 3-8, 3-9, 3-10 (report/ch3_figures.c). */
int hw_ch3_figures(const char *dir, const hw_ch3_input *in, char *err, size_t n);

#endif
