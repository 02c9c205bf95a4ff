/* hillwalk CLI — what a farm worker can evaluate: each kind of study content a master sends (its
 * format, how it is built by the master and loaded by the worker) and the program string both sides
 * compare (a worker of another version refuses). */
#ifndef HW_APPS_FARM_KINDS_H
#define HW_APPS_FARM_KINDS_H

#include <stddef.h>

#include "dds/farm.h"
#include "nsga2/nsga2.h"
#include "study/study.h"
#include "study/sweep.h"

/* Changes whenever an evaluation of any kind could give another result. */
#define HW_FARM_PROGRAM "hillwalk farm 2, nsga2 " HW_NSGA2_VERSION ", study 1, sweep 1"

/* The program string master and worker compare: HW_FARM_PROGRAM and the build's version and git
 * revision (core/build.h), so that a worker built from other sources (whose physics may differ)
 * refuses.  Into buf[n] (128 is enough); returns buf. */
const char *hw_farm_program(char *buf, size_t n);

/* Kind "nsga2": a benchmark problem of `hillwalk nsga2`, evaluated with an optional sleep. */
typedef struct hw_nsga2_cli_eval {
    hw_nsga2_bench b;
    int delay_ms;
} hw_nsga2_cli_eval;

/* The evaluation (an hw_nsga2_eval_fn over a hw_nsga2_cli_eval): sleep delay_ms, then the problem. */
int hw_nsga2_cli_eval_fn(void *ctx, const double *x, double *f, double *g);
/* The content of kind "nsga2" for e into buf (a few lines of "key value"); its length, or -1 if it
 * does not fit. */
int hw_farm_nsga2_content(const hw_nsga2_cli_eval *e, char *buf, size_t n);
/* Kind "study": an optimisation study's files (apps/farm_study.c).  The content of s (loaded, with
 * the master's overrides of duration and reference applied) into *out (malloc'd) and *len; 0 or a
 * negative status with the reason. */
int hw_farm_study_content(const hw_study *s, char **out, size_t *len, char *err, size_t n);
/* Unpack and load such content: the evaluation is hw_study_eval_fn. */
int hw_farm_load_study(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n);
/* Kind "sweep": a robustness map's model, params, reference, push and axes (apps/farm_sweep.c),
 * as `hillwalk sweep` loaded them (the model's duration after --duration). */
typedef struct hw_farm_sweep_def {
    const char *model, *params, *ref; /* params NULL: none */
    double duration;
    const char *push;                 /* NULL: none */
    const hw_sweep_axis *axes;
    int naxes;
} hw_farm_sweep_def;
/* The content of kind "sweep" into *out (malloc'd) and *len; 0 or a negative status. */
int hw_farm_sweep_content(const hw_farm_sweep_def *d, char **out, size_t *len, char *err, size_t n);
/* Unpack and load such content: the evaluation is hw_sweep_eval_fn over the points' grid values. */
int hw_farm_load_sweep(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n);
/* The worker's loader (hw_farm_load_fn) for every kind this build knows; ctx unused. */
int hw_farm_load(void *ctx, const char *kind, const void *content, size_t len, hw_farm_loaded *out,
                 char *err, size_t n);

#endif
