/* nsga2 — a general real-coded NSGA-II library (Deb, Pratap, Agarwal & Meyarivan 2002, IEEE TEC 6(2)),
 * following the behaviour of Deb's original C implementation (nsga2-v1.1.6): bounded SBX, bounded
 * polynomial mutation, binary tournament by constrained domination with crowding tie-break, per-front
 * crowding distance, elitist (mu + lambda) survival.  Minimisation throughout.
 *
 * The library knows nothing about physics or DDS.  Problems reach it through an evaluator (a batch
 * callback + void *ctx); backends shipped here: serial in-process and a local pool of forked worker
 * processes (pool.c).  A remote backend plugs in as one more hw_nsga2_evaluator.
 *
 * Constraints use Deb's convention: the evaluator returns g_j(x) with g_j >= 0 meaning "satisfied";
 * the total violation is cv = sum_j max(0, -g_j) >= 0 and cv == 0 means feasible.
 *
 * Determinism: every random draw comes from the run's xoshiro256** generator (seeded by splitmix64);
 * offspring are all generated before any is evaluated, so the same seed gives bit-identical
 * populations whatever the evaluator backend or the number of workers.
 *
 * Status codes are those of core/hw.h (the only project header used; no physics). */
#ifndef HW_NSGA2_NSGA2_H
#define HW_NSGA2_NSGA2_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "core/hw.h"

/* ---- random numbers ------------------------------------------------------------------------ */

/* xoshiro256** (Blackman & Vigna 2018) state; seed with hw_nsga2_rng_seed (splitmix64 expansion). */
typedef struct hw_nsga2_rng {
    uint64_t s[4];
} hw_nsga2_rng;

/* Seed the generator: s[0..3] are four successive splitmix64 outputs starting from `seed`. */
void hw_nsga2_rng_seed(hw_nsga2_rng *r, uint64_t seed);
/* Next 64 random bits. */
uint64_t hw_nsga2_rng_next(hw_nsga2_rng *r);
/* Uniform double in [0, 1) with 53 random bits: (next >> 11) * 2^-53. */
double hw_nsga2_rng_uniform(hw_nsga2_rng *r);

/* The random source operators draw from: uniform(ctx) returns a double in [0, 1).  The run wraps its
 * own generator; tests may script the values. */
typedef struct hw_nsga2_rand {
    double (*uniform)(void *ctx);
    void *ctx;
} hw_nsga2_rand;

/* A hw_nsga2_rand drawing from r (r is borrowed and must outlive the result). */
hw_nsga2_rand hw_nsga2_rand_from_rng(hw_nsga2_rng *r);
/* Uniform integer in [0, n), n >= 1: floor(u * n) clipped to n - 1 (one uniform draw). */
int hw_nsga2_rand_below(const hw_nsga2_rand *r, int n);

/* ---- problems and populations -------------------------------------------------------------- */

/* Shape of a problem: nvar real variables in [lower_i, upper_i], nobj >= 1 objectives to minimise,
 * ncon >= 0 constraints g_j >= 0.  lower/upper (nvar) are borrowed. */
typedef struct hw_nsga2_problem {
    int nvar;
    int nobj;
    int ncon;
    const double *lower; /* (nvar) */
    const double *upper; /* (nvar) */
} hw_nsga2_problem;

/* Outcome of one evaluation: a kind in the low 8 bits and a detail (signal number, error code) above.
 * Any kind other than OK makes the individual infeasible with cv = HW_NSGA2_FAIL_CV and every objective
 * = HW_NSGA2_FAIL_F (worse than any real result; the run goes on and counts it). */
enum hw_nsga2_eval_kind {
    HW_NSGA2_EVAL_OK = 0,        /* evaluated */
    HW_NSGA2_EVAL_ERROR = 1,     /* the evaluation function returned nonzero; detail = |code| */
    HW_NSGA2_EVAL_NONFINITE = 2, /* an objective or constraint value was NaN or infinite */
    HW_NSGA2_EVAL_SIGNAL = 3,    /* the worker process died by a signal; detail = signal number */
    HW_NSGA2_EVAL_TIMEOUT = 4,   /* the evaluation exceeded the timeout; the worker was killed */
    HW_NSGA2_EVAL_LOST = 5       /* the worker exited or the pipe failed without a result */
};
#define HW_NSGA2_EVAL_MAKE(kind, detail) ((int)(kind) | (int)(((unsigned)(detail) & 0xffffu) << 8))
#define HW_NSGA2_EVAL_KIND(status) ((status) & 0xff)
#define HW_NSGA2_EVAL_DETAIL(status) (((unsigned)(status) >> 8) & 0xffffu)
#define HW_NSGA2_FAIL_CV 1e300
#define HW_NSGA2_FAIL_F 1e300

/* Static name of a status kind ("ok", "error", "nonfinite", "signal", "timeout", "lost"). */
const char *hw_nsga2_eval_kind_string(int status);
/* Human-readable reason into buf, e.g. "killed by signal 11 (Segmentation fault)". */
void hw_nsga2_eval_describe(int status, char *buf, size_t n);

/* A population in caller-visible storage: row i of x/f/g is individual i.  rank 1 = first front. */
typedef struct hw_nsga2_pop {
    int n;         /* individuals in use */
    int cap;       /* rows allocated */
    int nvar, nobj, ncon;
    double *x;     /* (cap * nvar) variables */
    double *f;     /* (cap * nobj) objectives */
    double *g;     /* (cap * ncon) constraint values, g >= 0 satisfied (NULL if ncon == 0) */
    double *cv;    /* (cap) total violation, 0 = feasible */
    int *status;   /* (cap) evaluation status (HW_NSGA2_EVAL_MAKE) */
    int *rank;     /* (cap) non-domination rank, 1 = best */
    double *crowd; /* (cap) crowding distance (HUGE_VAL at front extremes) */
} hw_nsga2_pop;

/* Allocate a population of `cap` rows (n = 0).  0, HW_ERR_NOMEM or HW_ERR_INVALID. */
int hw_nsga2_pop_init(hw_nsga2_pop *p, int cap, int nvar, int nobj, int ncon);
/* Free the arrays (safe on a zeroed or already deinitialised struct). */
void hw_nsga2_pop_deinit(hw_nsga2_pop *p);
/* Copy row i of src into row j of dst (same shape). */
void hw_nsga2_pop_copy_row(hw_nsga2_pop *dst, int j, const hw_nsga2_pop *src, int i);

/* ---- evaluators ---------------------------------------------------------------------------- */

/* One evaluation: f (nobj) objectives and g (ncon) constraint values of x (nvar).  Return 0, or
 * nonzero for a failed evaluation (the individual becomes infeasible).  Must be a pure function of x
 * (the pool calls it in forked children; results must not depend on which process evaluates). */
typedef int (*hw_nsga2_eval_fn)(void *ctx, const double *x, double *f, double *g);

/* Batch evaluator: evaluate the n individuals x (n * nvar), write f (n * nobj), g (n * ncon; may be
 * NULL if ncon == 0) and status (n, HW_NSGA2_EVAL_MAKE codes).  All n were generated before the call,
 * so the order of evaluation cannot change the run.  Return 0, or a negative hw status for a fatal
 * failure of the backend itself (the run stops); per-individual failures go into status. */
typedef struct hw_nsga2_evaluator {
    int (*eval_batch)(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *f,
                      double *g, int *status);
    void *ctx;
} hw_nsga2_evaluator;

/* Serial in-process backend: calls fn(ctx, ...) for each individual in order. */
typedef struct hw_nsga2_serial {
    hw_nsga2_eval_fn fn;
    void *ctx;
} hw_nsga2_serial;
/* An evaluator over s (borrowed). */
hw_nsga2_evaluator hw_nsga2_serial_evaluator(hw_nsga2_serial *s);

/* Local process pool: `workers` forked children (0 = one per online core), each evaluating fn(ctx, ..)
 * on requests sent over a socketpair.  A child that dies during an evaluation (killed by a signal,
 * from outside or by its own crash, or exiting) is replaced and the evaluation re-run once on the
 * fresh child; only a second death fails it (status SIGNAL or LOST of that death), so a worker killed
 * from outside changes nothing in the run.  A child that exceeds `timeout` seconds on one evaluation
 * is killed with SIGKILL and replaced, and that evaluation fails at once (TIMEOUT).
 * cancel (optional) is asked at least every 50 ms during a batch; when it returns nonzero the busy
 * children are killed and replaced, and the batch returns HW_ERR_CANCELLED with status[j] < 0 for
 * every individual not evaluated (the others are complete). */
typedef struct hw_nsga2_pool_def {
    int workers;    /* 0 = sysconf(_SC_NPROCESSORS_ONLN) */
    double timeout; /* seconds per evaluation; <= 0 = no limit */
    int (*cancel)(void *ctx); /* NULL = never cancelled */
    void *cancel_ctx;
} hw_nsga2_pool_def;

/* Counters of a pool since creation. */
typedef struct hw_nsga2_pool_stats {
    long evals;    /* evaluations dispatched (a re-run counts again) */
    long crashes;  /* children that died by a signal or exited during an evaluation */
    long retries;  /* evaluations re-run after the first death of their child */
    long timeouts; /* evaluations killed by the timeout */
    long respawns; /* children forked to replace dead ones */
} hw_nsga2_pool_stats;

typedef struct hw_nsga2_pool hw_nsga2_pool;

/* Defaults: workers 0 (one per core), no timeout, no cancel. */
hw_nsga2_pool_def hw_nsga2_default_pool_def(void);
/* Fork the workers.  fn and ctx are used in the children (inherited by fork, never sent): each child
 * sees *ctx as it was when it was forked (at creation, or later when it replaces a dead worker), so
 * ctx must stay constant while the pool lives.  prob gives the sizes (copied).  0 or a negative status
 * with a message in err. */
int hw_nsga2_pool_create(hw_nsga2_pool **out, const hw_nsga2_pool_def *def, const hw_nsga2_problem *prob,
                         hw_nsga2_eval_fn fn, void *ctx, char *err, size_t errn);
/* Stop and reap the workers, free the pool, set *p = NULL (NULL-safe). */
void hw_nsga2_pool_destroy(hw_nsga2_pool **p);
/* An evaluator backed by the pool (borrowed; valid until destroy). */
hw_nsga2_evaluator hw_nsga2_pool_evaluator(hw_nsga2_pool *p);
/* Number of worker processes. */
int hw_nsga2_pool_workers(const hw_nsga2_pool *p);
/* Counters so far. */
hw_nsga2_pool_stats hw_nsga2_pool_get_stats(const hw_nsga2_pool *p);

/* ---- configuration and pluggable operators ------------------------------------------------- */

typedef struct hw_nsga2_config hw_nsga2_config;

/* Replaceable parts of the algorithm; a NULL member means the default (Deb's).  All receive ops.ctx.
 *  init      fill x (n * nvar) with the initial population (default: uniform within the bounds)
 *  select    choose n parent indices into pop; parents[2k] and parents[2k+1] mate (default: Deb's
 *            two-permutation binary tournament, constrained domination then crowding then coin);
 *            returns 0 or a negative status (HW_ERR_NOMEM)
 *  crossover two children from two parents (default: bounded SBX with cfg->pc, cfg->eta_c)
 *  mutate    mutate one child in place (default: bounded polynomial mutation cfg->pm, cfg->eta_m) */
typedef struct hw_nsga2_ops {
    void (*init)(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                 const hw_nsga2_rand *r, int n, double *x);
    int (*select)(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_pop *pop,
                  const hw_nsga2_rand *r, int n, int *parents);
    void (*crossover)(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                      const hw_nsga2_rand *r, const double *p1, const double *p2, double *c1, double *c2);
    void (*mutate)(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                   const hw_nsga2_rand *r, double *x);
    void *ctx;
} hw_nsga2_ops;

/* What the per-generation callback sees (valid during the call only). */
typedef struct hw_nsga2_progress {
    int generation;          /* 0 = initial population evaluated */
    long evals;              /* evaluations so far (including failed ones) */
    long failures;           /* failed evaluations so far */
    int nfeasible;           /* feasible individuals in the population */
    int nfront;              /* feasible individuals of rank 1 */
    const double *best;      /* (nobj) best value of each objective over feasible ones (HUGE_VAL if none) */
    double hv;               /* hypervolume of the feasible first front at cfg->hv_ref (NAN if no ref,
                              * or a generation cfg->hv_every skips) */
    const hw_nsga2_pop *pop; /* the current (survived) population */
    const int *front;        /* when hv was computed: the feasible first front it was computed on,
                              * as hw_nsga2_front_indices gives it (nfront_distinct indices into pop,
                              * distinct points by increasing f[0]); else NULL */
    int nfront_distinct;     /* its length (-1 when front is NULL) */
    int checkpoint;          /* 1: the checkpoint is written right after this call (what the caller
                              * logged of this generation must be in its files by then); it is
                              * also written when the call stops the run */
} hw_nsga2_progress;

/* ---- checkpoint identity ------------------------------------------------------------------ */

/* Version of the library's algorithm and checkpoint contents; a checkpoint of another version is
 * refused (a resumed run must continue exactly as the interrupted one would have). */
#define HW_NSGA2_VERSION "2"

/* One caller-defined identity setting: key is 1..47 characters of [A-Za-z0-9_.-], value any text
 * without control characters (both borrowed; copied by hw_nsga2_create). */
typedef struct hw_nsga2_id_field {
    const char *key;
    const char *value;
} hw_nsga2_id_field;

/* What a checkpoint belongs to, as the caller knows it.  The run adds what it knows itself (library
 * version, population size, nvar, nobj, ncon, seed, pc, eta_c, pm, eta_m, bounds, whether each
 * operator is the default, and the budget: generations and max_evals, compared by their own rule,
 * see hw_nsga2_checkpoint_begin); the caller names the problem or study, hashes its definition (the
 * problem/study/model files, hw_nsga2_hash_file), names the program and its version, and adds as
 * fields every other setting its evaluations or outputs depend on (custom operators, model options,
 * reference data).  A checkpoint whose identity differs in any entry is refused with the entry, the
 * checkpoint's value and the run's.  All strings are borrowed; NULL means empty. */
typedef struct hw_nsga2_identity {
    const char *name;                /* problem or study name, e.g. "ZDT1", "endo2012-ch3" */
    uint64_t hash;                   /* content hash of the definition; 0 = none (built-in problem) */
    const char *program;             /* program and version, e.g. "hillwalk nsga2 1" */
    const hw_nsga2_id_field *fields; /* (nfields) further settings, in a fixed order */
    int nfields;
    uint64_t hash_alt;               /* a checkpoint with this hash matches too (the definition
                                      * hashed as an earlier version of the caller did); 0 = none */
} hw_nsga2_identity;

/* 64-bit FNV-1a: fold n bytes into h (start from HW_NSGA2_HASH_INIT): core/hw.h's hw_fnv1a. */
#define HW_NSGA2_HASH_INIT HW_FNV1A_INIT
uint64_t hw_nsga2_hash_bytes(uint64_t h, const void *data, size_t n);
/* Fold the contents of file path into *h (files up to 1 GiB).  0 or HW_ERR_IO / HW_ERR_LIMIT with a
 * message naming the file. */
int hw_nsga2_hash_file(const char *path, uint64_t *h, char *err, size_t errn);

/* Run settings; get them from hw_nsga2_default_config() and change what you need. */
struct hw_nsga2_config {
    int pop_size;        /* N, even, >= 4 (default 100) */
    int generations;     /* generations after the initial population; 0 = limited by max_evals only */
    long max_evals;      /* never start a generation that would exceed this many evaluations; 0 = none */
    uint64_t seed;       /* run's RNG seed (default 1) */
    double pc;           /* crossover probability per pair (default 0.9) */
    double eta_c;        /* SBX distribution index (default 20) */
    double pm;           /* mutation probability per variable; < 0 means 1/nvar (default -1) */
    double eta_m;        /* polynomial-mutation distribution index (default 20) */
    hw_nsga2_ops ops;    /* replaceable operators (default all NULL) */
    const double *hv_ref;       /* (nobj) reference point for the progress hypervolume, NULL = none */
    int hv_every;               /* the progress hypervolume at generation 0, every this many
                                 * generations and the last; NAN at the others (default 1: every
                                 * generation; 0 means 1; < 0: at the last generation only) */
    FILE *progress;             /* one status line per generation, NULL = quiet */
    int (*on_generation)(void *ctx, const hw_nsga2_progress *p); /* nonzero return stops the run */
    void *on_generation_ctx;
    const char *checkpoint_path; /* written atomically (hw_nsga2_save_checkpoint), NULL = none: as
                                  * checkpoint_every / checkpoint_seconds say, and after the last
                                  * generation */
    int checkpoint_every;        /* after generation 0 and every this many generations (default 1;
                                  * <= 0 means 1) */
    double checkpoint_seconds;   /* > 0: instead after the first generation (0 included) that ends
                                  * at least this many seconds (monotonic clock) after the last write
                                  * or, before the first write, after the run's start (default 0) */
    hw_nsga2_identity identity;  /* recorded in the checkpoint and checked on load (default empty) */
};

/* Defaults: N 100, generations 0, max_evals 25000, seed 1, pc 0.9, eta_c 20, pm 1/n, eta_m 20,
 * checkpoint every generation. */
hw_nsga2_config hw_nsga2_default_config(void);

/* ---- the run ------------------------------------------------------------------------------- */

typedef struct hw_nsga2 hw_nsga2;

/* Create a run (copies cfg and prob, including bounds).  0 or a negative status with message. */
int hw_nsga2_create(hw_nsga2 **out, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob, char *err,
                    size_t errn);
/* Free a run, set *run = NULL (NULL-safe). */
void hw_nsga2_destroy(hw_nsga2 **run);
/* Replace the run's state with a checkpoint written by a run of the same identity (cfg.identity and
 * the settings the run adds, see hw_nsga2_identity).  HW_ERR_IO, HW_ERR_PARSE ("file:line: ..."), or
 * HW_ERR_INVALID: the checkpoint belongs to another run (the message lists every entry that differs:
 * "name: checkpoint 'ZDT1', this run 'ZDT2'"), or it is of an older format that records no identity;
 * the budget must be the run's (hw_nsga2_checkpoint_begin with HW_NSGA2_BEGIN_RESUME).
 * On any error the run is left untouched. */
int hw_nsga2_load_checkpoint(hw_nsga2 *run, const char *path, char *err, size_t errn);
/* The modes of hw_nsga2_checkpoint_begin. */
#define HW_NSGA2_BEGIN_NEW 0    /* a new run */
#define HW_NSGA2_BEGIN_RESUME 1 /* continue the checkpoint's run to its budget */
#define HW_NSGA2_BEGIN_EXTEND 2 /* ... or to the run's larger budget */
/* Begin a run whose checkpoint lives at path (normally cfg.checkpoint_path).  RESUME, EXTEND: load
 * it (as hw_nsga2_load_checkpoint; a missing file is HW_ERR_IO).  The budget (cfg.generations and
 * max_evals, recorded in the identity) is compared by the last generation it allows: the run's
 * must equal the checkpoint's, or with EXTEND be larger (a run's generations do not depend on its
 * budget, so an extended run reaches the state of a fresh run of the larger budget); a larger one
 * without EXTEND is HW_ERR_LIMIT, a smaller one, or one ending before the generation the checkpoint
 * has reached, HW_ERR_INVALID (each message names both budgets or the generation).  A checkpoint
 * recording no budget (of a program that did not) takes any budget that covers its generation.
 * NEW: a file already at path is refused with HW_ERR_INVALID and a message naming its run and
 * generation, so a new run never overwrites another's state, unless force, which removes it first.
 * 0 or a negative status. */
int hw_nsga2_checkpoint_begin(hw_nsga2 *run, const char *path, int mode, int force, char *err,
                              size_t errn);
/* After an EXTEND that raised the budget: 1 with the checkpoint's budget and the generation it had
 * reached; else 0. */
int hw_nsga2_extended_from(const hw_nsga2 *run, int *generations, long *max_evals, int *generation);
/* After such an extension, append the change to the budget history at path, a CSV file
 * "from_generation,generations,max_evals" (created with the first budget's row, from generation 0;
 * an extension begun again adds no second row); nothing otherwise.  0 or HW_ERR_IO. */
int hw_nsga2_budget_note(const hw_nsga2 *run, const char *path, char *err, size_t errn);
/* Write the state atomically (path.tmp, fsync, rename) in the text format of checkpoint.c. */
int hw_nsga2_save_checkpoint(const hw_nsga2 *run, const char *path, char *err, size_t errn);
/* One step: the first call creates and evaluates the initial population (generation 0); each later
 * call does one generation (selection, variation, evaluation of N offspring, survival).  Then writes
 * the progress line, calls on_generation and writes the checkpoint when it is due (see
 * checkpoint_path). */
int hw_nsga2_step(hw_nsga2 *run, const hw_nsga2_evaluator *ev, char *err, size_t errn);
/* 1 when the generation or evaluation budget is used up or on_generation asked to stop. */
int hw_nsga2_done(const hw_nsga2 *run);
/* Step until done.  0 or the first failing status. */
int hw_nsga2_solve(hw_nsga2 *run, const hw_nsga2_evaluator *ev, char *err, size_t errn);
/* The current population (borrowed; changes at the next step). */
const hw_nsga2_pop *hw_nsga2_population(const hw_nsga2 *run);
/* Generation number of the current population (-1 before the first step). */
int hw_nsga2_generation(const hw_nsga2 *run);
/* Evaluations and failed evaluations so far. */
long hw_nsga2_evals(const hw_nsga2 *run);
long hw_nsga2_failures(const hw_nsga2 *run);
/* Failures so far by kind (index HW_NSGA2_EVAL_*). */
long hw_nsga2_failures_of_kind(const hw_nsga2 *run, int kind);

/* Convenience: create, solve, copy the final population into *result (initialised here; free with
 * hw_nsga2_pop_deinit), destroy.  For a serial callback: ev = hw_nsga2_serial_evaluator(&s). */
int hw_nsga2_run(const hw_nsga2_config *cfg, const hw_nsga2_problem *prob, const hw_nsga2_evaluator *ev,
                 hw_nsga2_pop *result, char *err, size_t errn);

/* ---- building blocks (public for tests and variants) --------------------------------------- */

/* Bounded SBX on one variable pair (Deb's realcross): y1 = min(p1, p2), y2 = max; u is the uniform
 * draw.  Writes the lower-side child c_lo and upper-side child c_hi, clamped to [lo, hi]. */
void hw_nsga2_sbx_var(double eta_c, double lo, double hi, double p1, double p2, double u, double *c_lo,
                      double *c_hi);
/* Bounded polynomial mutation of one variable with uniform draw u (Deb's realmut). */
double hw_nsga2_pm_var(double eta_m, double lo, double hi, double y, double u);
/* The default operators (usable inside custom ones). */
void hw_nsga2_init_uniform(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                           const hw_nsga2_rand *r, int n, double *x);
int hw_nsga2_select_tournament(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_pop *pop,
                               const hw_nsga2_rand *r, int n, int *parents);
/* Variant: binary tournament by rank then crowding (instead of constrained domination). */
int hw_nsga2_select_rank_tournament(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_pop *pop,
                                    const hw_nsga2_rand *r, int n, int *parents);
void hw_nsga2_crossover_sbx(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                            const hw_nsga2_rand *r, const double *p1, const double *p2, double *c1,
                            double *c2);
void hw_nsga2_mutate_pm(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                        const hw_nsga2_rand *r, double *x);

/* Constrained domination of a over b (Deb 2002): 1 a dominates, -1 b dominates, 0 neither.
 * fa, fb (m); cva, cvb total violations. */
int hw_nsga2_cdominates(int m, const double *fa, double cva, const double *fb, double cvb);

/* Non-dominated sort under constrained domination of n points f (n * m), cv (n; NULL = all feasible):
 * writes rank (n), 1 = first front; returns the number of fronts or HW_ERR_NOMEM.
 *  _fast2d: O(n log n), m = 1 or 2 only;  _deb: Deb's fast-non-dominated-sort, O(m n^2), any m;
 *  hw_nsga2_sort picks _fast2d for m <= 2. */
int hw_nsga2_sort_fast2d(int n, int m, const double *f, const double *cv, int *rank);
int hw_nsga2_sort_deb(int n, int m, const double *f, const double *cv, int *rank);
int hw_nsga2_sort(int n, int m, const double *f, const double *cv, int *rank);

/* Crowding distance of the k members idx (k) of one front (f rows of m objectives): writes crowd[idx[i]].
 * Per objective, members sorted by value (ties by index): extremes HUGE_VAL, inner ones add
 * (f_next - f_prev) / (f_max - f_min), nothing when f_max == f_min; the sum is divided by m (Deb's code).
 * 0 or HW_ERR_NOMEM. */
int hw_nsga2_crowding(int m, const double *f, const int *idx, int k, double *crowd);

/* ---- quality indicators -------------------------------------------------------------------- */

/* Exact hypervolume dominated by the n points f (n * m) and bounded by ref (m), minimisation; points
 * not strictly better than ref in every objective contribute nothing.  m = 1, 2 (sweep, O(n log n)),
 * or m >= 3 (HSO slicing, exact, O(n^(m-1)) — fine for m = 3).  0 or HW_ERR_NOMEM. */
int hw_nsga2_hypervolume(int n, int m, const double *f, const double *ref, double *hv);
/* Inverted generational distance: mean over the nref reference points (nref * m) of the Euclidean
 * distance to the nearest of the n points f.  HUGE_VAL if n == 0. */
double hw_nsga2_igd(int n, int m, const double *f, int nref, const double *ref_front);
/* Read a whitespace-separated front file (one point of m numbers per line, '#' comments) into a
 * malloc'd array *f (caller frees) of *n points.  HW_ERR_IO / HW_ERR_PARSE ("file:line: ..."). */
int hw_nsga2_front_load(const char *path, int m, double **f, int *n, char *err, size_t errn);
/* Index of the feasible individual with the smallest objective `obj` (ties: lowest index), or -1 if
 * none is feasible.  For single-objective runs this is the answer. */
int hw_nsga2_best(const hw_nsga2_pop *pop, int obj);
/* Indices (into pop) of the feasible rank-1 individuals with duplicates (equal objective vectors)
 * removed, in increasing order of f[0]; returns their number or HW_ERR_NOMEM.  *idx malloc'd. */
int hw_nsga2_front_indices(const hw_nsga2_pop *pop, int **idx);

/* ---- benchmark problems -------------------------------------------------------------------- */

#define HW_NSGA2_BENCH_MAXVAR 256

/* A benchmark problem instance: ZDT1-4, ZDT6, DTLZ1-7 (any M >= 2), BNH, SRN, TNK, OSY, CONSTR.
 * prob points into this struct's own bounds (do not copy the struct without hw_nsga2_bench_init). */
typedef struct hw_nsga2_bench {
    char name[16];
    int id;
    hw_nsga2_problem prob;
    double lower[HW_NSGA2_BENCH_MAXVAR];
    double upper[HW_NSGA2_BENCH_MAXVAR];
} hw_nsga2_bench;

/* Set up problem `name` (case-insensitive).  nobj: DTLZ only (0 = 2; others fixed); nvar: 0 = the
 * standard size (ZDT1-3 30, ZDT4/6 10, DTLZ n = M + k - 1 with k = 5 (DTLZ1), 10 (DTLZ2-6), 20 (DTLZ7)).
 * HW_ERR_NOTFOUND / HW_ERR_INVALID with a message. */
int hw_nsga2_bench_init(hw_nsga2_bench *b, const char *name, int nobj, int nvar, char *err, size_t errn);
/* Evaluate benchmark ctx (a const hw_nsga2_bench *) at x; an hw_nsga2_eval_fn. */
int hw_nsga2_bench_eval(void *ctx, const double *x, double *f, double *g);
/* Space-separated list of the names, for usage text. */
const char *hw_nsga2_bench_names(void);

#endif
