/* hillwalk — the thesis's Chapter 3 outputs of a walker run folder (Endo 2012, §3.2): Tables 3.2
 * (speed, step length, stride time), 3.3 (R of joint angles), 3.4 (R of joint torques), 3.5
 * (metabolic and mechanical COT), 3.6 (energy transfer and recovery), 3.7 (per-unit energetics of
 * the left leg), 3.10 (each clutch re-modelled as a Hill CE + series spring) as CSV and markdown,
 * comparison.md beside the thesis's participant-1 values, and Figs 3-7 (angles), 3-8 (state
 * timeline with the seven events), 3-9 (torques), 3-10 (stance GRF); for a study folder Fig. 3-5
 * (every walker of archive.csv on the R–COT plane).  Written for any walker model: a measure the
 * model lacks (a machine, a clutch) is left out or marked, never invented. */
#ifndef HW_REPORT_CH3_OUT_H
#define HW_REPORT_CH3_OUT_H

#include <stddef.h>

#include "gait/gait.h"
#include "gait/refdata.h"
#include "model/walker.h"

typedef struct hw_ch3_input {
    const hw_walker *w;         /* the finished run */
    const hw_gait_summary *g;   /* its summary (hw_gait_summarise_ref) */
    const hw_refdata *ref;      /* the reference it was compared with, or NULL */
    const char *ref_path;       /* its file (named in comparison.md), or NULL */
    const char *thesis_dir;     /* folder of the thesis tables (data/endo2012): table3_*.csv */
} hw_ch3_input;

/* table3_2.csv/.md, table3_3, table3_4, table3_5, table3_6, table3_7, table3_10, comparison.md,
 * ch3_cycles.csv, ch3_measures.csv, fig3_7_angles.svg,
 * fig3_8_states.svg, fig3_9_torques.svg, fig3_10_grf.svg into the existing folder dir.  A run
 * without a complete stride gets its tables with "no complete stride" for the stride measures and
 * no gait-cycle figures.  Returns 0 or a negative status with the message in err. */
int hw_ch3_write(const char *dir, const hw_ch3_input *in, char *err, size_t n);

/* One walker on the R–COT plane (a point of Fig. 3-5). */
typedef struct hw_ch3_point {
    double R, cot;
} hw_ch3_point;

/* fig3_5_walkers.svg (and fig3_5_walkers.csv: the points plotted) in dir: every row of archive_csv
 * (columns R_mean and cot_metab, by header) with both finite, the human COT band [cot_lo, cot_hi],
 * the optimum and the GH2010 walker (either point NaN: left out).  Returns 0 or a negative status
 * ("archive.csv:LINE: ..." for a malformed file). */
int hw_ch3_fig3_5(const char *dir, const char *archive_csv, double cot_lo, double cot_hi,
                  hw_ch3_point optimum, hw_ch3_point gh2010, char *err, size_t n);

/* Thesis Fig. 3-14's three individuals of a study in out: run folders out/optimal,
 * out/individual2, out/individual3 (a missing one is reported as such).  Writes
 * fig3_14_front.svg (front.csv's feasible members on the R–COT plane, the three marked),
 * table3_7_individuals.csv/.md (each one's per-unit contribution, its table3_7.csv), table3_8
 * (angle R, ch3_measures.csv), table3_9 (k_SE of AP_l and the AKP_l clutch: model + its params
 * file loaded as the study's participant), fig3_15_ap_lce.svg and fig3_16_hat.svg (ch3_cycles.csv)
 * and individuals.md beside the thesis, also appended to out/optimal/comparison.md (when the
 * optimum's folder exists).  0 or a negative status. */
int hw_ch3_front_write(const char *out, const char *model, double mass, double leg,
                       const char *thesis_dir, char *err, size_t n);

/* The Chapter 3 measures of a run folder, ch3_measures.csv (key,value; written by hw_ch3_write): the
 * keys in the order of the thesis's table3_forward_model.csv columns after Table 3.2's three. */
#define HW_CH3_NMEAS 19
extern const char *const hw_ch3_meas_key[HW_CH3_NMEAS];
/* Read dir/ch3_measures.csv into v[HW_CH3_NMEAS] (NaN for a missing key).  0, or -1 if the file
 * cannot be read. */
int hw_ch3_measures_read(const char *dir, double *v);

/* `optimize --participant all`: Tables 3.2–3.6 over the participants' studies in dirs[np] (each
 * with optimal/ch3_measures.csv; a study without an optimum is listed as such and left out of the
 * mean) as table3_N.csv/.md and comparison.md in out: each participant's value beside the
 * thesis's, the mean ± SD beside the thesis's printed mean ± SD and the mean ± SD recomputed from
 * its nine values (its arithmetic slips noted).  0 or a negative status with the message. */
int hw_ch3_participants_write(const char *out, const char *const *dirs, const int *ids, int np,
                              const char *thesis_dir, char *err, size_t n);

#endif
