/* hillwalk — the outputs of a clamped-model fit (`hillwalk fit`, thesis Chapter 2) written for people:
 * summary.json (every Table 2.1 number and more), curves.csv, units.csv (per-unit curves), the figures
 * fig2_6a_knee_moment.svg, fig2_7_energies.svg, fig2_8_sequence.svg and fig2_9_unit_power.svg,
 * comparison.csv/.md (the run beside the thesis's Table 2.1) and table2_2.csv/.md (Table 2.2, one
 * row per re-fit with a unit removed).  Every function writes into an existing folder and returns 0
 * or a negative status with "what, which file" in err[n]; nothing is printed. */
#ifndef HW_REPORT_CLAMPED_OUT_H
#define HW_REPORT_CLAMPED_OUT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "gait/refdata.h"
#include "study/clamped.h"

/* What the outputs say about a fit besides the model and its results (caller-owned strings). */
typedef struct hw_clamped_run {
    const char *model_file; /* the clamped model file */
    const char *data_file;  /* the reference gait data file */
    const char *data_source; /* its "#! meta source=" (or NULL): names the data set in comparison.md */
    const char *thesis_dir; /* the thesis tables: table2_1_clamped_model.csv,
                               table2_2_component_removal.csv */
    int participant;        /* id of the participant the reference was scaled to */
    uint64_t seed;          /* the fit's seed */
    double seconds;         /* wall time of the fit, s */
} hw_clamped_run;

/* summary.json, curves.csv, units.csv and the four figures of one fit.  Every file is attempted;
 * the first failure's status and message are returned. */
int hw_clamped_write_outputs(const char *dir, const hw_clamped_run *run, const hw_clamped_model *m,
                             const hw_participant *pp, const hw_clamped_input *in,
                             const hw_refdata *ref, const hw_clamped_result *r,
                             const hw_clamped_fit_info *info, char *err, size_t n);

/* comparison.csv and comparison.md: the nine Table 2.1 measures of r beside the thesis's
 * participant 1 and mean ± SD, whether each is in range, and why it may differ.  HW_ERR_NOTFOUND
 * (nothing written) when run->thesis_dir has no Table 2.1. */
int hw_clamped_write_comparison(const char *dir, const hw_clamped_run *run,
                                const hw_clamped_result *r, char *err, size_t n);

/* Table 2.2 (table2_2.csv and table2_2.md), written row by row while the caller re-fits: begin
 * opens both files and writes the headers, row adds the variant with unit `removed` removed ("none"
 * for the full model; m is the variant's model, r its fit) beside the thesis's row, end closes them.
 * run must outlive the table. */
typedef struct hw_clamped_table22 {
    FILE *csv, *md;
    const hw_clamped_run *run;
} hw_clamped_table22;

int hw_clamped_table22_begin(hw_clamped_table22 *t, const char *dir, const hw_clamped_run *run,
                             char *err, size_t n);
void hw_clamped_table22_row(hw_clamped_table22 *t, const char *removed, const hw_clamped_model *m,
                            const hw_clamped_result *r);
int hw_clamped_table22_end(hw_clamped_table22 *t, char *err, size_t n);

/* One row of a thesis CSV in dir/file (the row whose first column is key): the numbers after the
 * key into vals[max] (NaN for an empty field); returns their count, or -1 if the file or the row is
 * missing. */
int hw_clamped_thesis_row(const char *dir, const char *file, const char *key, double *vals, int max);

#endif
