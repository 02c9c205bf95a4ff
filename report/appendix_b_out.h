/* hillwalk — the outputs of the Appendix B study (`hillwalk energetics`) written for people:
 * energetics.csv (the three cost curves and required activations over k/k'), energetics_minima.csv,
 * energetics.svg (the curves and their local minima, as thesis Fig. B-3) and a printed summary beside
 * the thesis's numbers. */
#ifndef HW_REPORT_APPENDIX_B_OUT_H
#define HW_REPORT_APPENDIX_B_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "study/appendix_b.h"

/* Write the three files into the existing folder dir.  0, or HW_ERR_IO / the chart's status with
 * "which file: why" in err[n]. */
int hw_appendix_b_write_outputs(const char *dir, const hw_appendix_b_config *c,
                                const hw_appendix_b_sweep *s, char *err, size_t n);
/* The summary: the cost at k = k' (and Minetti's closed form), each input's minima, the largest
 * reduction, the scale against the thesis's 1.25e-4 s, a warning if the sweep is infeasible, and
 * the files written into dir. */
void hw_appendix_b_print_summary(FILE *f, const hw_appendix_b_config *c,
                                 const hw_appendix_b_sweep *s, const char *dir);

#endif
