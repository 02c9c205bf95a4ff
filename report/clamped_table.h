/* hillwalk — the clamped fit over the participants of Table A.1 (`hillwalk fit --participant all`):
 * Table 2.1 as mean ± SD beside the thesis's, a figure of every participant's knee-moment fit, Table
 * 2.2 as mean ± SD over the participants, and for a model without a biological ankle (Appendix C's
 * amputee model) Table C.1.  Each function writes into an existing folder and returns 0 or a negative
 * status with "what, which file" in err[n]; nothing is printed. */
#ifndef HW_REPORT_CLAMPED_TABLE_H
#define HW_REPORT_CLAMPED_TABLE_H

#include <stddef.h>

#include "report/clamped_out.h"
#include "study/clamped.h"

/* The fits of all participants (caller-owned). */
typedef struct hw_clamped_cohort {
    int np;
    int id[HW_MAX_PARTICIPANTS];
    const hw_clamped_input *in[HW_MAX_PARTICIPANTS];
    const hw_clamped_family *fam[HW_MAX_PARTICIPANTS]; /* row 0: the model as given */
} hw_clamped_cohort;

/* comparison.md/.csv (Table 2.1 per participant and mean ± SD beside the thesis's),
 * fig2_6a_knee_moment_all.svg, table2_2.csv/.md when the families have variant rows, and
 * tableC_1.csv/.md when the model has no Achilles (`achilles: none`). */
int hw_clamped_write_cohort(const char *dir, const hw_clamped_run *run, const hw_clamped_cohort *c,
                            char *err, size_t n);

#endif
