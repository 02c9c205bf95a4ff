/* hillwalk — the `simulate` code path (load a walker model and params, run it, summarise the gait,
 * write the run folder: summary.json, CSVs, figures, report.html), shared by `hillwalk simulate`
 * and `hillwalk optimize` (which simulates its optimum with it). */
#ifndef HW_APPS_SIMULATE_H
#define HW_APPS_SIMULATE_H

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
    int quiet;           /* no progress messages on stderr */
    FILE *summary;       /* the text summary goes here (NULL: none) */
    const char *cmd;     /* messages are "hillwalk <cmd>: ..." */
} hw_simulate_req;

/* Checks every input before the run (model, params, reference, --out writable), runs, writes.
 * Returns 0 when the run was simulated and its outputs written, whatever its outcome; 1 for a
 * runtime failure (message on stderr).  g (may be NULL) receives the gait summary. */
int hw_simulate_run(const hw_simulate_req *rq, hw_gait_summary *g);

#endif
