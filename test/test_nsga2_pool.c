/* nsga2 evaluation backends: the forked worker pool gives bit-identical runs with 1, 2, 3 or one per
 * core workers (and the serial backend), also when another process SIGKILLs workers in the middle of
 * evaluations or an evaluation crashes once (the evaluation is re-run on a fresh worker); failure
 * injection — an evaluation that segfaults (on every attempt), one that hangs past the timeout, one
 * that returns NaN, one that returns an error — fails that individual only (status and reason
 * recorded, counted, worker respawned) and the run finishes; a fatal backend error stops it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "nsga2/nsga2.h"

/* The pool resets crash signals to their default action in its workers, so a segfault kills the
 * worker by SIGSEGV (also under the sanitizers, whose handlers are replaced; cmocka's too). */
#define CRASH_KIND HW_NSGA2_EVAL_SIGNAL

static hw_nsga2_pop run_with(const hw_nsga2_bench *b, int workers, int N, int gens)
{
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    c.seed = 2024;
    char err[256];
    hw_nsga2_pop pop;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, (void *)b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pool *pool = NULL;
    if (workers >= 0) {
        hw_nsga2_pool_def d = hw_nsga2_default_pool_def();
        d.workers = workers;
        assert_int_equal(hw_nsga2_pool_create(&pool, &d, &b->prob, hw_nsga2_bench_eval, (void *)b, err, sizeof err), 0);
        if (workers > 0)
            assert_int_equal(hw_nsga2_pool_workers(pool), workers);
        ev = hw_nsga2_pool_evaluator(pool);
    }
    assert_int_equal(hw_nsga2_run(&c, &b->prob, &ev, &pop, err, sizeof err), 0);
    if (pool != NULL)
        assert_int_equal(hw_nsga2_pool_get_stats(pool).evals, (long)N * (gens + 1));
    hw_nsga2_pool_destroy(&pool);
    assert_null(pool);
    return pop;
}

static void assert_pop_equal(const hw_nsga2_pop *a, const hw_nsga2_pop *b)
{
    assert_int_equal(a->n, b->n);
    assert_memory_equal(a->x, b->x, sizeof(double) * (size_t)(a->n * a->nvar));
    assert_memory_equal(a->f, b->f, sizeof(double) * (size_t)(a->n * a->nobj));
    if (a->ncon > 0)
        assert_memory_equal(a->g, b->g, sizeof(double) * (size_t)(a->n * a->ncon));
    assert_memory_equal(a->cv, b->cv, sizeof(double) * (size_t)a->n);
    assert_memory_equal(a->crowd, b->crowd, sizeof(double) * (size_t)a->n);
    assert_memory_equal(a->rank, b->rank, sizeof(int) * (size_t)a->n);
}

/* Same seed: bit-identical final populations, serial vs 1, 2, 3 and one-per-core workers. */
static void test_determinism_across_workers(void **state)
{
    (void)state;
    const char *names[2] = {"ZDT1", "TNK"};
    for (int p = 0; p < 2; p++) {
        hw_nsga2_bench b;
        assert_int_equal(hw_nsga2_bench_init(&b, names[p], 0, 0, NULL, 0), 0);
        hw_nsga2_pop ref = run_with(&b, -1, 24, 15);
        const int w[4] = {1, 2, 3, 0};
        for (int k = 0; k < 4; k++) {
            hw_nsga2_pop q = run_with(&b, w[k], 24, 15);
            assert_pop_equal(&ref, &q);
            hw_nsga2_pop_deinit(&q);
        }
        hw_nsga2_pop_deinit(&ref);
    }
}

/* Failure injection by the first variable: < 0.1 segfaults, [0.1, 0.12) hangs, [0.12, 0.2) NaN,
 * [0.2, 0.25) returns error 7; otherwise a ZDT1-like pair. */
static int faulty(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)g;
    if (x[0] < 0.1) {
        /* a genuine SIGSEGV: a store into an inaccessible page (not a NULL store, which UBSan would
         * report and exit on instead of crashing) */
        int fd = open("/dev/zero", O_RDONLY);
        volatile int *p = mmap(NULL, 4096, PROT_NONE, MAP_PRIVATE, fd, 0);
        *p = 1;
    }
    if (x[0] < 0.12)
        for (;;)
            pause();
    f[0] = x[0];
    f[1] = 1.0 - sqrt(x[0]) + x[1];
    if (x[0] < 0.2)
        f[1] = NAN;
    if (x[0] < 0.25 && x[0] >= 0.2)
        return 7;
    return 0;
}

static void test_pool_failures_batch(void **state)
{
    (void)state;
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    hw_nsga2_problem prob = {2, 2, 0, lo, hi};
    hw_nsga2_pool_def d = {2, 0.2, NULL, NULL};
    hw_nsga2_pool *pool;
    char err[256];
    assert_int_equal(hw_nsga2_pool_create(&pool, &d, &prob, faulty, NULL, err, sizeof err), 0);
    hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(pool);
    double x[16] = {0.5, 0.1, 0.05, 0.0, 0.6, 0.2, 0.11, 0.0, 0.15, 0.0, 0.22, 0.0, 0.09, 0.3, 0.9, 0.4};
    double f[16];
    int st[8];
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 8, x, f, NULL, st), 0);
    const int want[8] = {HW_NSGA2_EVAL_OK, CRASH_KIND, HW_NSGA2_EVAL_OK, HW_NSGA2_EVAL_TIMEOUT,
                         HW_NSGA2_EVAL_OK /* NaN is caught by the run, not the pool */,
                         HW_NSGA2_EVAL_ERROR, CRASH_KIND, HW_NSGA2_EVAL_OK};
    for (int i = 0; i < 8; i++)
        assert_int_equal(HW_NSGA2_EVAL_KIND(st[i]), want[i]);
    assert_int_equal(HW_NSGA2_EVAL_DETAIL(st[1]), SIGSEGV);
    char why[128];
    hw_nsga2_eval_describe(st[1], why, sizeof why);
    assert_non_null(strstr(why, "signal 11"));
    assert_int_equal(HW_NSGA2_EVAL_DETAIL(st[5]), 7);
    assert_true(f[0] == 0.5 && fabs(f[1] - (1.0 - sqrt(0.5) + 0.1)) < 1e-15);
    assert_true(f[14] == 0.9);
    assert_true(isnan(f[9]));
    /* each segfaulting evaluation crashed twice (the first death is re-run on a fresh worker) */
    hw_nsga2_pool_stats s = hw_nsga2_pool_get_stats(pool);
    assert_int_equal(s.evals, 10);
    assert_int_equal(s.crashes, 4);
    assert_int_equal(s.retries, 2);
    assert_int_equal(s.timeouts, 1);
    assert_int_equal(s.respawns, 5);
    assert_int_equal(hw_nsga2_pool_workers(pool), 2);
    /* respawned workers serve the next batch */
    double y[4] = {0.7, 0.0, 0.8, 0.0};
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 2, y, f, NULL, st), 0);
    assert_true(st[0] == 0 && st[1] == 0 && f[0] == 0.7 && f[2] == 0.8);
    hw_nsga2_pool_destroy(&pool);
}

/* ---- workers that die: killed from outside, or crashing once ---------------------------------- */

/* Shared by the test, its killer process and the pool workers (an anonymous shared mapping made
 * before they are forked). */
typedef struct shared {
    int started;        /* evaluations started, over all workers (atomic) */
    int victim;         /* pid of a worker waiting to be killed, 0 = none (atomic) */
    int kills;          /* SIGKILLs the killer sent */
    int stop;           /* the killer exits when set */
    int crash_once_at;  /* the evaluation with this start number segfaults (-1 = none) */
} shared;

#define NTARGET 3
static const int TARGET[NTARGET] = {17, 150, 301}; /* start numbers whose worker gets killed */

typedef struct killctx {
    const hw_nsga2_bench *b;
    shared *sh;
} killctx;

static void segfault_now(void)
{
    int fd = open("/dev/zero", O_RDONLY);
    volatile int *p = mmap(NULL, 4096, PROT_NONE, MAP_PRIVATE, fd, 0);
    *p = 1;
}

/* The benchmark, except that the evaluations numbered TARGET[] publish their worker's pid and wait
 * (up to 10 s) to be killed, and the one numbered crash_once_at segfaults.  A re-run gets a new
 * number, so it evaluates normally. */
static int killable_eval(void *ctx, const double *x, double *f, double *g)
{
    killctx *k = ctx;
    int seq = __atomic_fetch_add(&k->sh->started, 1, __ATOMIC_SEQ_CST);
    for (int t = 0; t < NTARGET; t++)
        if (seq == TARGET[t]) {
            __atomic_store_n(&k->sh->victim, (int)getpid(), __ATOMIC_SEQ_CST);
            for (int ms = 0; ms < 10000; ms++) {
                struct timespec nap = {0, 1000000};
                nanosleep(&nap, NULL);
            }
        }
    if (seq == k->sh->crash_once_at)
        segfault_now();
    return hw_nsga2_bench_eval((void *)k->b, x, f, g);
}

/* A process that SIGKILLs each pid published in sh->victim, until sh->stop. */
static pid_t start_killer(shared *sh)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        while (!__atomic_load_n(&sh->stop, __ATOMIC_SEQ_CST)) {
            int v = __atomic_exchange_n(&sh->victim, 0, __ATOMIC_SEQ_CST);
            if (v > 0 && kill(v, SIGKILL) == 0)
                __atomic_fetch_add(&sh->kills, 1, __ATOMIC_SEQ_CST);
            struct timespec nap = {0, 200000};
            nanosleep(&nap, NULL);
        }
        _exit(0);
    }
    return pid;
}

/* Workers SIGKILLed by another process in the middle of an evaluation (three times in a run), or an
 * evaluation that segfaults once: the run is bit-identical to the serial one with 1, 2 and 3
 * workers, nothing counts as failed, and the pool re-ran exactly the evaluations that died. */
static void test_killed_workers_rerun(void **state)
{
    (void)state;
    hw_nsga2_bench b;
    assert_int_equal(hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0), 0);
    const int N = 20, G = 15;
    hw_nsga2_pop ref = run_with(&b, -1, N, G);
    int zfd = open("/dev/zero", O_RDWR);
    assert_true(zfd >= 0);
    shared *sh = mmap(NULL, sizeof *sh, PROT_READ | PROT_WRITE, MAP_SHARED, zfd, 0);
    close(zfd);
    assert_true(sh != MAP_FAILED);
    for (int workers = 1; workers <= 3; workers++) {
        memset(sh, 0, sizeof *sh);
        sh->crash_once_at = 200;
        pid_t killer = start_killer(sh);
        killctx kc = {&b, sh};
        hw_nsga2_config c = hw_nsga2_default_config();
        c.pop_size = N;
        c.max_evals = 0;
        c.generations = G;
        c.seed = 2024;
        char err[256];
        hw_nsga2_pool *pool;
        hw_nsga2_pool_def d = {workers, 0.0, NULL, NULL};
        assert_int_equal(hw_nsga2_pool_create(&pool, &d, &b.prob, killable_eval, &kc, err, sizeof err), 0);
        hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(pool);
        hw_nsga2 *run;
        assert_int_equal(hw_nsga2_create(&run, &c, &b.prob, err, sizeof err), 0);
        assert_int_equal(hw_nsga2_solve(run, &ev, err, sizeof err), 0);
        __atomic_store_n(&sh->stop, 1, __ATOMIC_SEQ_CST);
        int ws;
        assert_int_equal(waitpid(killer, &ws, 0), killer);
        assert_int_equal(sh->kills, NTARGET);
        hw_nsga2_pool_stats st = hw_nsga2_pool_get_stats(pool);
        printf("# %d workers: %ld evaluations dispatched, %ld deaths, %ld re-run, %d killed from outside\n",
               workers, st.evals, st.crashes, st.retries, sh->kills);
        assert_int_equal(st.crashes, NTARGET + 1);
        assert_int_equal(st.retries, NTARGET + 1);
        assert_int_equal(st.evals, (long)N * (G + 1) + NTARGET + 1);
        assert_int_equal(hw_nsga2_failures(run), 0);
        assert_int_equal(hw_nsga2_evals(run), (long)N * (G + 1));
        assert_pop_equal(&ref, hw_nsga2_population(run));
        hw_nsga2_destroy(&run);
        hw_nsga2_pool_destroy(&pool);
    }
    munmap(sh, sizeof *sh);
    hw_nsga2_pop_deinit(&ref);
}

/* Seeded initial population (a pluggable init): individuals 0..3 hit the four failure kinds. */
static void init_faulty(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                        const hw_nsga2_rand *r, int n, double *x)
{
    (void)ctx;
    hw_nsga2_init_uniform(NULL, cfg, prob, r, n, x);
    const double x0[4] = {0.05, 0.11, 0.15, 0.22};
    for (int i = 0; i < n; i++)
        x[2 * i] = i < 4 ? x0[i] : 0.3 + 0.7 * x[2 * i];
}

typedef struct gen0 {
    int seen;
    int kinds[4];
    int status0;
    double cv[4];
} gen0;

static int watch(void *ctx, const hw_nsga2_progress *p)
{
    gen0 *g = ctx;
    if (p->generation == 0) {
        g->seen = 1;
        for (int i = 0; i < 4; i++) {
            g->kinds[i] = HW_NSGA2_EVAL_KIND(p->pop->status[i]);
            g->cv[i] = p->pop->cv[i];
        }
        g->status0 = p->pop->status[0];
    }
    return 0;
}

static void test_run_survives_failures(void **state)
{
    (void)state;
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    hw_nsga2_problem prob = {2, 2, 0, lo, hi};
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 20;
    c.max_evals = 0;
    c.generations = 6;
    c.ops.init = init_faulty;
    gen0 g0 = {0};
    c.on_generation = watch;
    c.on_generation_ctx = &g0;
    hw_nsga2 *run;
    char err[256];
    hw_nsga2_pool *pool = NULL;
    hw_nsga2_pool_def d = {2, 0.1, NULL, NULL};
    assert_int_equal(hw_nsga2_pool_create(&pool, &d, &prob, faulty, NULL, err, sizeof err), 0);
    hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(pool);
    assert_int_equal(hw_nsga2_create(&run, &c, &prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_solve(run, &ev, err, sizeof err), 0);
    assert_true(g0.seen);
    const int want[4] = {CRASH_KIND, HW_NSGA2_EVAL_TIMEOUT, HW_NSGA2_EVAL_NONFINITE, HW_NSGA2_EVAL_ERROR};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(g0.kinds[i], want[i]);
        assert_true(g0.cv[i] == HW_NSGA2_FAIL_CV);
    }
    /* the segfaulting individual crashed on its fresh worker too: it failed with its reason */
    char why[128];
    hw_nsga2_eval_describe(g0.status0, why, sizeof why);
    assert_non_null(strstr(why, "killed by signal 11"));
    hw_nsga2_pool_stats ps = hw_nsga2_pool_get_stats(pool);
    assert_int_equal(ps.crashes, 2 * hw_nsga2_failures_of_kind(run, CRASH_KIND));
    assert_int_equal(ps.retries, hw_nsga2_failures_of_kind(run, CRASH_KIND));
    assert_true(hw_nsga2_failures_of_kind(run, CRASH_KIND) >= 1);
    assert_true(hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_TIMEOUT) >= 1);
    assert_true(hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_NONFINITE) >= 1);
    assert_true(hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_ERROR) >= 1);
    long total = 0;
    for (int k = 1; k <= HW_NSGA2_EVAL_LOST; k++)
        total += hw_nsga2_failures_of_kind(run, k);
    assert_int_equal(total, hw_nsga2_failures(run));
    assert_int_equal(hw_nsga2_evals(run), 20 * 7);
    assert_int_equal(hw_nsga2_generation(run), 6);
    /* the failed ones are worse than any evaluated one: the final population is all evaluated */
    const hw_nsga2_pop *p = hw_nsga2_population(run);
    for (int i = 0; i < p->n; i++)
        assert_true(p->status[i] == HW_NSGA2_EVAL_OK && p->cv[i] == 0.0);
    printf("# failures: %ld (crash %ld, timeout %ld, nonfinite %ld, error %ld)\n", hw_nsga2_failures(run),
           hw_nsga2_failures_of_kind(run, CRASH_KIND), hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_TIMEOUT),
           hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_NONFINITE), hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_ERROR));
    hw_nsga2_destroy(&run);
    hw_nsga2_pool_destroy(&pool);
}

/* Serial backend: errors and NaN become failures too (crashes are the pool's job). */
static int nan_or_error(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)g;
    f[0] = x[0];
    f[1] = x[0] < 0.3 ? (double)INFINITY : 1.0 - x[0];
    return x[0] > 0.9 ? -3 : 0;
}

static void test_serial_failures(void **state)
{
    (void)state;
    double lo[1] = {0}, hi[1] = {1};
    hw_nsga2_problem prob = {1, 2, 0, lo, hi};
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 40;
    c.max_evals = 400;
    hw_nsga2 *run;
    char err[256];
    hw_nsga2_serial s = {nan_or_error, NULL};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    assert_int_equal(hw_nsga2_create(&run, &c, &prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_solve(run, &ev, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_evals(run), 400);
    assert_true(hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_NONFINITE) > 0);
    assert_true(hw_nsga2_failures_of_kind(run, HW_NSGA2_EVAL_ERROR) > 0);
    const hw_nsga2_pop *p = hw_nsga2_population(run);
    for (int i = 0; i < p->n; i++)
        assert_true(p->x[i] >= 0.3 && p->x[i] <= 0.9); /* survivors come from the valid region */
    hw_nsga2_destroy(&run);
}

/* A backend failure (not an individual's) stops the run with its status and a message. */
static int broken_batch(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *f, double *g,
                        int *status)
{
    (void)ctx, (void)prob, (void)n, (void)x, (void)f, (void)g, (void)status;
    return HW_ERR_IO;
}

static void test_fatal_backend_and_bad_pool(void **state)
{
    (void)state;
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT2", 0, 0, NULL, 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    hw_nsga2 *run;
    char err[256];
    assert_int_equal(hw_nsga2_create(&run, &c, &b.prob, err, sizeof err), 0);
    hw_nsga2_evaluator ev = {broken_batch, NULL};
    assert_int_equal(hw_nsga2_step(run, &ev, err, sizeof err), HW_ERR_IO);
    assert_non_null(strstr(err, "evaluator"));
    hw_nsga2_destroy(&run);
    hw_nsga2_pool *pool = NULL;
    hw_nsga2_pool_def d = {5000, 0, NULL, NULL};
    assert_int_equal(hw_nsga2_pool_create(&pool, &d, &b.prob, hw_nsga2_bench_eval, &b, err, sizeof err),
                     HW_ERR_INVALID);
    assert_null(pool);
    hw_nsga2_pool_destroy(&pool); /* NULL-safe */
}

/* An evaluation that sleeps 1 s unless x[0] < 0.5 (then it returns at once). */
static int slow_unless_small(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx, (void)g;
    if (x[0] >= 0.5) {
        struct timespec t = {1, 0};
        nanosleep(&t, NULL);
    }
    f[0] = x[0];
    f[1] = x[1];
    return 0;
}

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Cancels once 0.2 s have passed since *ctx (a start time). */
static int cancel_after(void *ctx)
{
    return mono_s() - *(const double *)ctx > 0.2;
}

/* A cancel hook stops a batch within its 50 ms polling: the quick individuals are complete, the slow
 * ones report status < 0, and the pool evaluates the next batch normally on fresh children. */
static void test_pool_cancel(void **state)
{
    (void)state;
    double lo[2] = {0, 0}, hi[2] = {1, 1}, t0 = 0.0;
    hw_nsga2_problem prob = {2, 2, 0, lo, hi};
    hw_nsga2_pool_def d = {2, 0.0, cancel_after, &t0};
    hw_nsga2_pool *pool;
    char err[256];
    assert_int_equal(hw_nsga2_pool_create(&pool, &d, &prob, slow_unless_small, NULL, err, sizeof err), 0);
    hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(pool);
    double x[8] = {0.1, 0.2, 0.9, 0.1, 0.2, 0.3, 0.8, 0.4}, f[8];
    int st[4];
    t0 = mono_s();
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 4, x, f, NULL, st), HW_ERR_CANCELLED);
    double took = mono_s() - t0;
    assert_true(took > 0.2 && took < 0.6);
    assert_int_equal(st[0], HW_NSGA2_EVAL_OK);
    assert_true(f[0] == 0.1 && f[1] == 0.2);
    assert_int_equal(st[2], HW_NSGA2_EVAL_OK);
    assert_true(st[1] < 0 && st[3] < 0);
    t0 = mono_s() + 100.0; /* no cancel during the next batch */
    double y[4] = {0.3, 0.7, 0.4, 0.6};
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 2, y, f, NULL, st), 0);
    assert_true(st[0] == HW_NSGA2_EVAL_OK && st[1] == HW_NSGA2_EVAL_OK);
    assert_true(f[0] == 0.3 && f[3] == 0.6);
    hw_nsga2_pool_destroy(&pool);
}

/* Several pools alive at once (a farm worker keeps one per study it serves): a later pool's children
 * inherit the master's ends of the earlier pools' sockets, so destroying an earlier pool first must
 * still end its idle children (the socket shut down, not only this process's descriptor closed).
 * The pools live in a child process, so a destroy that waits for ever fails here after 10 s. */
static void test_pools_destroyed_oldest_first(void **state)
{
    (void)state;
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        double lo[2] = {0, 0}, hi[2] = {1, 1};
        hw_nsga2_problem prob = {2, 2, 0, lo, hi};
        hw_nsga2_pool_def d = hw_nsga2_default_pool_def();
        d.workers = 2;
        hw_nsga2_pool *a = NULL, *b = NULL;
        char err[256];
        if (hw_nsga2_pool_create(&a, &d, &prob, slow_unless_small, NULL, err, sizeof err) != 0 ||
            hw_nsga2_pool_create(&b, &d, &prob, slow_unless_small, NULL, err, sizeof err) != 0)
            _exit(2);
        hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(a);
        double x[4] = {0.1, 0.2, 0.3, 0.4}, f[4];
        int st[2];
        if (ev.eval_batch(ev.ctx, &prob, 2, x, f, NULL, st) != 0 || st[0] != HW_NSGA2_EVAL_OK)
            _exit(3);
        hw_nsga2_pool_destroy(&a);
        hw_nsga2_pool_destroy(&b);
        _exit(0);
    }
    int ws = 0;
    pid_t got = 0;
    for (double t0 = mono_s(); (got = waitpid(pid, &ws, WNOHANG)) == 0 && mono_s() - t0 < 10.0;) {
        struct timespec t = {0, 10000000};
        nanosleep(&t, NULL);
    }
    if (got == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, &ws, 0);
        fail_msg("destroying the older of two pools did not return within 10 s");
    }
    assert_true(WIFEXITED(ws));
    assert_int_equal(WEXITSTATUS(ws), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism_across_workers),
        cmocka_unit_test(test_pool_failures_batch),
        cmocka_unit_test(test_killed_workers_rerun),
        cmocka_unit_test(test_run_survives_failures),
        cmocka_unit_test(test_serial_failures),
        cmocka_unit_test(test_fatal_backend_and_bad_pool),
        cmocka_unit_test(test_pool_cancel),
        cmocka_unit_test(test_pools_destroyed_oldest_first),
    };
    return cmocka_run_group_tests_name("nsga2_pool", tests, NULL, NULL);
}
