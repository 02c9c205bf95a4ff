/* hillwalk — figures and OpenSim files of a walking run, written with the shared output layer
 * (report/plot.h).  Every function writes into an existing folder `dir` and returns 0 or a negative
 * status with a message in err (HW_ERR_IO for an unwritable folder). */
#ifndef HW_REPORT_WALKER_FIGURES_H
#define HW_REPORT_WALKER_FIGURES_H

#include <stddef.h>

#include "core/body.h"
#include "gait/gait.h"
#include "report/walker_opensim.h"

/* Everything of a finished run: angles.svg, moments.svg, grf.svg (gait-cycle mean ± SD of g beside
 * the reference, skipped when g has no complete stride), activations.svg and timeline.svg (last 4 s),
 * stick.svg (animated), kinematics.sto, grf.mot and external_loads.xml (report/walker_opensim.h).
 * ref_csv (may be NULL) is read again only for
 * the reference SD bands (angles, GRF). */
int hw_walker_figures_write(const char *dir, const hw_walker *w, const hw_gait_summary *g,
                            const char *ref_csv, char *err, size_t n);
/* The same with the reference already loaded (ref may be NULL: no reference bands); the path
 * version loads ref_csv (an unreadable file: no bands) and calls this. */
int hw_walker_figures_write_ref(const char *dir, const hw_walker *w, const hw_gait_summary *g,
                                const hw_refdata *ref, char *err, size_t n);
/* stick.svg only: the skeleton of w's model at 25 frames/s (at most 1000 frames) from its recorded q,
 * GRF arrows at each leg's centre of pressure (body weight drawn 0.5 m long). */
int hw_walker_stick_write(const char *dir, const hw_walker *w, char *err, size_t n);

/* Stick-figure segments of a skeleton: body origin to each child's joint, origin to each named point
 * of the body (not at a child's joint), and for a body without children its first to last point (a
 * foot's sole).  End j is (body, point): point −1 = the body's origin.  Returns the count (≤ max) or
 * HW_ERR_LIMIT. */
int hw_walker_stick_segments(const hw_skeleton *s, int max, int *from_body, int *from_point, int *to_body,
                      int *to_point);

#endif
