/* hillwalk — a walking run's headline: headline.csv, the measures a gait researcher reads first,
 * each beside the human reference, which report.html shows at its top (report/report.h):
 *   # reference: <name, e.g. Winter 1991>
 *   measure,unit,model,reference,note
 * in the order speed, step length, cadence, stride time, R of the angles and moments, vertical GRF
 * peaks and valley, metabolic and mechanical cost of transport, and (lw not NULL) the work the soft
 * joint limits absorb per stride, all and the right knee's.  A reference value the data set
 * does not give is left empty; the COT's reference is a literature value, said in its note. */
#ifndef HW_REPORT_WALKER_HEADLINE_H
#define HW_REPORT_WALKER_HEADLINE_H

#include <stddef.h>

#include "gait/gait.h"

/* ref may be NULL (no reference column values); lw may be NULL (no limit rows). */
int hw_walker_headline_write(const char *dir, const hw_gait_summary *g, const hw_limit_work *lw,
                             const hw_refdata *ref, double gravity, char *err, size_t n);

#endif
