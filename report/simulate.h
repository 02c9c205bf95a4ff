/* hillwalk — the `simulate` code path: load a walker model and params, run it, summarise the gait,
 * write the run folder (summary.json, CSVs, figures, report.html).  Shared by `hillwalk simulate`
 * and `hillwalk optimize` (which simulates its optimum with it). */
#ifndef HW_REPORT_SIMULATE_H
#define HW_REPORT_SIMULATE_H

#include <stddef.h>
#include <stdio.h>

#include "gait/gait.h"

typedef struct hw_simulate_req {
    const char *model;   /* walker model file */
    const char *params;  /* params file or NULL */
    const char *ref;     /* reference gait cycle or NULL (no R) */
    const char *out;     /* run folder (created) or NULL: summary only */
    const char *solver;  /* "klu", "dense" or NULL (the model's) */
    double duration;     /* s, 0 = the model's run.duration */
    double rtol, atol;   /* 0 = the model's */
    int profile;         /* time the integrator's parts */
    FILE *summary;       /* the text summary goes here (NULL: none) */
    FILE *log;           /* progress and warnings ("<log_prefix>: ..."; NULL: none) */
    const char *log_prefix;
    /* Optional hooks (NULL: none), given hook_ctx, e.g. a live publisher: `ready` once every input
     * is checked, before the walker is set up (a nonzero status stops: message in err); `attach`
     * between hw_walker_init and hw_walker_run (e.g. to set the walker's observer); `finished`
     * after the run and its summary, before the run folder is written (a nonzero status is
     * returned after the folder is written). */
    int (*ready)(void *ctx, char *err, size_t n);
    void (*attach)(void *ctx, hw_walker *w);
    int (*finished)(void *ctx, const hw_walker *w, const hw_gait_summary *g, char *err, size_t n);
    void *hook_ctx;
    /* Chapter 3 outputs (report/ch3_out.h) in the run folder: the folder of the thesis tables
     * (data/endo2012) or NULL (none written). */
    const char *ch3_thesis_dir;
    /* A participant (Table A.1) whose body the model is scaled to (hw_walker_model_load_as): mass kg,
     * leg length m; 0, 0: the model as written. */
    double mass, leg_length;
    /* push on the HAT, "KEY=VALUE,..." (hw_walker_set_push) or NULL: the model's */
    const char *push;
} hw_simulate_req;

/* Checks every input before the run (model, params, reference, out writable), runs, writes.
 * Returns 0 when the run was simulated and its outputs written, whatever its outcome, or a negative
 * status with the message in err.  g (may be NULL) receives the gait summary. */
int hw_simulate_run(const hw_simulate_req *rq, hw_gait_summary *g, char *err, size_t n);

#endif
