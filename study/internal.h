/* study internal: the evaluation record files shared by optimize.c, study_csv.c and study_out.c,
 * and the study file's part of a run's identity. */
#ifndef HW_STUDY_INTERNAL_H
#define HW_STUDY_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "core/doc.h"
#include "nsga2/nsga2.h"
#include "study/study.h"

/* evaluations.csv / archive.csv / front.csv rows: generation, index, status (nsga2 kind string),
 * outcome (walker outcome name, "-" for a failed evaluation), then the numeric columns:
 * the nvar physical parameters, the nobj objectives, cv, v_fall, v_speed, v_limit and aux[1 ..
 * HW_STUDY_NAUX) (study.h order: steady, time, distance, D, N, strides, speed, cot_metab, cot_mech,
 * R_hip, R_knee, R_ankle, R_mean, R_moment_mean, cost1, limit_work).  Numbers "%.17g" (exact round trip). */
#define HW_STUDY_NFIXED 4                 /* cv, v_fall, v_speed, v_limit */
#define HW_STUDY_NUMCOLS(s) ((s)->nvar + (s)->nobj + HW_STUDY_NFIXED + HW_STUDY_NAUX - 1)

typedef struct hw_study_row {
    int gen, idx;
    int ok;          /* status "ok" */
    int outcome;     /* hw_walker_outcome, -1 for a failed evaluation */
    double *v;       /* (HW_STUDY_NUMCOLS) into hw_study_rows.data */
} hw_study_row;

typedef struct hw_study_rows {
    int n, cap, ncols;
    hw_study_row *row;
    double *data;
} hw_study_rows;

void hw_study_csv_header(FILE *fp, const hw_study *s);
/* One row: x (nvar physical), f (nobj), cvs (cv, v_fall, v_speed, v_limit), aux (HW_STUDY_NAUX); status is
 * the nsga2 evaluation status; for a failed one the numbers after x are written as nan. */
void hw_study_csv_row(FILE *fp, const hw_study *s, int gen, int idx, int status, const double *x,
                      const double *f, const double *cvs, const double *aux);
/* Keep the header and the complete rows of generations <= maxgen (a run killed while writing
 * leaves a partial last line; a resumed run re-evaluates the later generations).  A missing file
 * with maxgen < 0 is fine.  0 or HW_ERR_IO / HW_ERR_PARSE (a header other than this study's). */
int hw_study_csv_truncate(const char *path, const hw_study *s, int maxgen, char *err, size_t n);
/* Read every row of a record file.  0 or HW_ERR_IO / HW_ERR_PARSE ("file:line: ...") /
 * HW_ERR_NOMEM.  Free with hw_study_rows_free. */
int hw_study_csv_load(const char *path, const hw_study *s, hw_study_rows *rows, char *err, size_t n);
void hw_study_rows_free(hw_study_rows *rows);

/* Numeric column offsets within hw_study_row.v. */
static inline int hw_study_col_f(const hw_study *s) { return s->nvar; }
static inline int hw_study_col_cv(const hw_study *s) { return s->nvar + s->nobj; }
/* aux[k] (k >= 1) of study.h's packing */
static inline int hw_study_col_aux(const hw_study *s, int k)
{
    return s->nvar + s->nobj + HW_STUDY_NFIXED + k - 1;
}

/* The feasible walkers of rows (completed, steady, every constraint met, finite R and COT) in the
 * order of preference for the optimum: COT in the band first, then the better mean angle R, the
 * lower COT, the earlier evaluation.  *order (free) gets their row indices; the count, or -1 (out
 * of memory). */
int hw_study_candidates(const hw_study *s, const hw_study_rows *rows, int **order);
/* The robust choice (study.h, robust_*; study_robust.c): candidates order[0..nc) tried in turn,
 * each one's perturbed copies a batch of ev on prob (the run's problem: nvar genes, nobj,
 * HW_STUDY_NCON_EVAL); *pick gets the row of the first robust one (order[0] if none is); res its
 * robust_* counts; dir/robust.csv every tried candidate.  0 or a negative status. */
int hw_study_robust_choose(const char *dir, const hw_study *s, const hw_study_rows *rows,
                           const int *order, int nc, const hw_nsga2_evaluator *ev,
                           const hw_nsga2_problem *prob, hw_study_run_result *res, int *pick,
                           char *err, size_t n);

/* The study file's part of a run's identity (study_identity.c): its bytes but the lines of its
 * top-level robust: entry, and with skip_budget those of its generations: entry too, folded into
 * *h (hw_nsga2_hash_bytes); a file without them folds as hw_nsga2_hash_file.  0 or a negative
 * status (unreadable file, YAML error) with the message in err.  hw_study_text_hash does the same
 * for a text in memory (name for messages). */
int hw_study_file_hash(const char *path, int skip_budget, uint64_t *h, char *err, size_t n);
int hw_study_text_hash(const char *text, size_t len, const char *name, int skip_budget,
                       uint64_t *h, char *err, size_t n);

/* The document of the study file at path as the loader reads it (study_derive.c): the file
 * itself, or for a file with `base:` its base's document (derived first, to any depth) with this
 * file's remove_parameters:, parameters: and other top-level entries applied, every node keeping
 * the file and line it was written at.  file[0 .. *nfile) gets the files read, the study file
 * first, then its bases.  0 and *doc (free with hw_doc_destroy), or a negative status with
 * "file:line: ..." in err. */
int hw_study_doc_load(const char *path, hw_doc **doc, char (*file)[HW_STUDY_PATH],
                      int *nfile, char *err, size_t n);
/* The index in file[0 .. nfile) of the file a node was read from (hw_node_file), the last one if
 * none matches: which file of a derived study's chain wrote an entry. */
int hw_study_file_index(char (*file)[HW_STUDY_PATH], int nfile, const char *path);
/* path relative to the folder of the file `from` (an absolute path unchanged) into out[n]; 0, or
 * -1 if it does not fit. */
int hw_study_resolve(char *out, size_t n, const char *from, const char *path);

/* Outputs of a finished run (study_out.c): front.csv from the final population, the optimum
 * from every walker in rows (robust if the study asks, its copies evaluated by ev on prob),
 * optimal.yaml (with run.duration = duration, s).  res gets front_size, hv and the optimum. */
int hw_study_write_results(const char *dir, const hw_study *s, double duration,
                           const hw_nsga2_pop *pop, const hw_study_rows *rows,
                           const hw_nsga2_evaluator *ev, const hw_nsga2_problem *prob,
                           hw_study_run_result *res, char *err, size_t n);

#endif
