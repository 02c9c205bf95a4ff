/* hillwalk — the figures of an NSGA-II run folder (report/plot.h):
 *   front.svg       the final first front (f1 against f2; for three or more objectives every pair
 *                   of f1, f2, f3 in its own panel) beside the reference front when there is one
 *   hypervolume.svg hypervolume and IGD by generation, from the folder's log.csv (columns
 *                   generation, ..., hv, igd): a panel for each with at least two finite values
 *                   (an empty field is a generation it was not computed at); with neither, no
 *                   figure (an earlier one in the folder is removed)
 * Errors as report/plot.h; a missing or unreadable log.csv is an error naming it. */
#ifndef HW_REPORT_NSGA2_OUT_H
#define HW_REPORT_NSGA2_OUT_H

#include <stddef.h>

#include "core/hw.h"

/* front: k points of m objectives (row-major); ref: nref points (NULL/0: none). */
int hw_nsga2_front_figure(const char *path, const char *problem, int m, int k, const double *front, int nref,
                          const double *ref, char *err, size_t n);
/* Reads dir/log.csv and writes dir/hypervolume.svg. */
int hw_nsga2_hv_figure(const char *dir, const char *problem, char *err, size_t n);

#endif
