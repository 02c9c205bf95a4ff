/* hillwalk dds/ — the evaluation farm: a master's nsga2 evaluator whose evaluations run on
 * `hillwalk worker` processes on the same DDS domain (hillwalk.idl: FarmProblem, FarmJoin, FarmTask,
 * FarmResult).  nsga2/ sees the farm only as one more hw_nsga2_evaluator.
 *
 * No shared filesystem: the master publishes the study's content (kind + bytes) with its hash; a
 * worker checks it runs the same program, recomputes the hash, loads the content through its loader
 * and caches it by hash, then answers with a FarmJoin (ok with its slots, or refused with the reason,
 * which the master logs).  A worker's FarmJoin lives as long as the worker (automatic liveliness,
 * lease HWDDS_LEASE_MS): when it is lost (kill -9, a cable pulled) the master reassigns the worker's
 * tasks; a worker that joins during a batch gets work at once.  Results are placed by task index, so
 * the batch's outcome does not depend on which worker evaluated what or in which order; a result for
 * a task already complete (a reassigned task whose first worker answered after all) is dropped.
 * Each worker evaluates in a local process pool (nsga2/pool.c), so an evaluation that crashes or
 * hangs fails that individual with its reason exactly as in the local pool.  The master may
 * evaluate some tasks itself as well (hw_farm_def.local: the mixed mode, `--farm --workers W`). */
#ifndef HW_DDS_FARM_H
#define HW_DDS_FARM_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "nsga2/nsga2.h"

/* Hash of a study's content as master and worker compute it: FNV-1a over kind, a 0 byte, content. */
uint64_t hw_farm_hash(const char *kind, const void *content, size_t len);

/* ---- master --------------------------------------------------------------------------------- */

typedef struct hw_farm_def {
    int domain;           /* DDS domain id, < 0: the configuration's default */
    const char *study_id; /* 1..63 characters, unique on the domain while the study runs */
    const char *program;  /* the evaluating code's name and version (1..127); workers refuse another */
    const char *kind;     /* how workers read the content (1..31), e.g. "nsga2" */
    const void *content;  /* the study's content (copied) */
    size_t content_len;
    double timeout;       /* s per evaluation on the workers' pools, <= 0: none */
    double wait_s;        /* a batch fails when no worker has been live for this long (<= 0: 60) */
    double deadline;      /* s a task may stay on a worker without a result (<= 0: none): past it
                           * the worker is stalled and the task retried alone; a retried task past
                           * it again fails as TIMEOUT (dds/farm_master.c) */
    FILE *log;            /* joins, refusals, losses, hand-backs (NULL: stderr) */
    /* Evaluations in this process besides the workers (NULL: none): the master hands this
     * evaluator (e.g. a local pool of local_slots children) up to local_slots tasks at a time,
     * evaluated by a thread of the farm while the workers evaluate the others; borrowed, used only
     * by that thread between hw_farm_open and hw_farm_close.  It must evaluate what the workers
     * evaluate (the same function of x), so the batch's outcome does not depend on the mix. */
    const hw_nsga2_evaluator *local;
    int local_slots;      /* >= 1 with local */
} hw_farm_def;

typedef struct hw_farm_stats {
    long sent;        /* tasks written (a reassignment counts again) */
    long results;     /* results placed */
    long duplicates;  /* results dropped: task already complete or of an earlier batch */
    long reassigned;  /* tasks of lost workers given to others */
    long handed_back; /* tasks handed back by stopping workers */
    long joins, refusals, losses, leaves;
    long deadline_retried; /* tasks retried alone after their worker passed the deadline */
    long deadline_failed;  /* tasks failed as TIMEOUT: past the deadline twice */
    long local;            /* tasks evaluated by the local evaluator */
} hw_farm_stats;

typedef struct hw_farm hw_farm;

/* Join the domain and publish the problem (sizes of prob; content as def says).  0, or
 * HW_ERR_INVALID / HW_ERR_IO / HW_ERR_NOMEM with the reason. */
int hw_farm_open(hw_farm **out, const hw_farm_def *def, const hw_nsga2_problem *prob, char *err,
                 size_t n);
/* An evaluator over the farm (borrowed; valid until close).  A batch returns HW_ERR_TIMEOUT (the
 * reason in the log) when no worker has been live for wait_s. */
hw_nsga2_evaluator hw_farm_evaluator(hw_farm *f);
/* Evaluation slots of the live workers (sum of their jobs) and the local ones. */
int hw_farm_slots(const hw_farm *f);
hw_farm_stats hw_farm_get_stats(const hw_farm *f);
/* One line of the farm's counters on log, "<who>: farm: N tasks sent, ... N evaluated locally"
 * (NULL-safe in f and log). */
void hw_farm_log_stats(const hw_farm *f, FILE *log, const char *who);
/* Withdraw the problem, leave the domain, free, *f = NULL (NULL-safe). */
void hw_farm_close(hw_farm **f);

/* ---- worker --------------------------------------------------------------------------------- */

/* A loaded study: fn(ctx, ...) evaluates one individual (a pure function of x, run in the worker's
 * forked pool children); release(ctx) frees it. */
typedef struct hw_farm_loaded {
    hw_nsga2_eval_fn fn;
    void *ctx;
    void (*release)(void *ctx);
    int nvar, nobj, ncon;
} hw_farm_loaded;

/* Load content of `kind`: 0 and *out, or nonzero with the reason in err (the worker refuses). */
typedef int (*hw_farm_load_fn)(void *ctx, const char *kind, const void *content, size_t len,
                               hw_farm_loaded *out, char *err, size_t n);

typedef struct hw_farm_worker_def {
    int domain;            /* < 0: the configuration's default */
    int jobs;              /* evaluations at once (pool children), >= 1 */
    double duration_limit; /* > 0: stop after this many s, as on SIGTERM */
    const char *name;      /* NULL: host:pid */
    const char *program;   /* must equal the master's */
    hw_farm_load_fn load;
    void *load_ctx;
    uint64_t hash_salt;    /* testing only: nonzero is folded into the hash, as a build whose reading
                            * of the content differed; such a worker refuses every study */
    FILE *log;             /* NULL: stderr */
} hw_farm_worker_def;

/* Serve tasks until SIGTERM or SIGINT (blocked in the calling thread and polled) or the duration
 * limit: then the evaluations in progress are stopped, their tasks and every queued one handed back
 * to their masters, and the worker leaves.  0, or HW_ERR_* with the reason. */
int hw_farm_worker_run(const hw_farm_worker_def *def, char *err, size_t n);

#endif
