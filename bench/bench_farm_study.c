/* bench_farm_study — a real study evaluation (a short GH2010 walk) through the farm, the local pool
 * and the mixed mode, against the serial evaluation in the same process, on loopback.
 *   build/bench/bench_farm_study [duration_s] [max_workers] [tasks_per_worker]   (defaults 1, 4, 4)
 * The study is data/studies/gh2010_reflex.yaml with walks of duration_s; every task evaluates the
 * same genes (the study's starts, a walk that lasts its duration), so every evaluation costs the
 * same.  First the serial baseline:
 * hw_study_eval_fn in this process, T per evaluation (the median of 5 after one warm-up; measured
 * again at the end to show the machine's drift).  Then, for
 * W = 1, 2, 4, ... max_workers, a batch of n = tasks_per_worker x W tasks on
 *   pool:  the local process pool of W children (nsga2/pool.c, what `optimize --workers W` uses);
 *   farm:  W `hillwalk worker`-equivalent processes of one job each (forked from this one before it
 *          joins the domain, hw_farm_worker_run with the CLI's loader: the study's files travel as
 *          content kind "study", unpacked and loaded by the worker), this process the master;
 *   mixed: W / 2 local pool children beside W - W / 2 farm workers (`--farm --workers W/2`; W >= 2).
 * Joining, loading and forking are before the timed batch (a warm-up batch waits for every worker).
 * Printed per mode: wall, per task, speed-up n T / wall, efficiency = speed-up / W, and the
 * overhead per task (wall W - n T) / n: the evaluator time each task costs beyond its evaluation;
 * and the master's CPU per task during the batch (this process, every thread: the pool's poll loop,
 * DDS's threads, the farm's local thread; not the evaluations, which run in other processes), a
 * figure the machine's load barely changes, unlike the wall-clock ones (the serial row: the CPU of
 * one evaluation).
 * Every result is compared with the serial one bit for bit.  The figures mean little above the
 * machine's free cores (W evaluations compete for them).  CYCLONEDDS_URI is set to
 * test/data/cyclonedds-loopback.xml (run from the repository root). */
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "apps/farm_kinds.h"
#include "core/hw.h"
#include "dds/farm.h"
#include "study/study.h"

#define STUDY "data/studies/gh2010_reflex.yaml"
#define REF "data/reference/winter1991_normal.csv"
#define NRES (HW_STUDY_MAX_OBJ + HW_STUDY_NCON_EVAL)

typedef struct bench {
    hw_study s;
    hw_study_eval ev;
    hw_nsga2_problem prob;
    double lo[HW_STUDY_MAX_VARS], hi[HW_STUDY_MAX_VARS];
    double f0[HW_STUDY_MAX_OBJ], g0[HW_STUDY_NCON_EVAL]; /* the serial result */
    char *content;
    size_t content_len;
    char program[160];
    int domain;
} bench;

/* CPU time of this process (every thread), s. */
static double cpu_s(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec + (double)u.ru_stime.tv_sec +
           1e-6 * (double)u.ru_stime.tv_usec;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static pid_t start_worker(const bench *b, int k)
{
    fflush(NULL);
    pid_t p = fork();
    if (p != 0)
        return p;
    char name[48], err[512];
    snprintf(name, sizeof name, "bench-study-%d-%d", (int)getppid(), k);
    FILE *devnull = fopen("/dev/null", "w");
    hw_farm_worker_def d = {.domain = b->domain, .jobs = 1, .duration_limit = 600, .name = name,
                            .program = b->program, .load = hw_farm_load, .log = devnull};
    int st = hw_farm_worker_run(&d, err, sizeof err);
    if (st != 0)
        fprintf(stderr, "bench_farm_study worker: %s\n", err);
    _exit(st != 0);
}

/* Every task's result equals the serial one, bit for bit. */
static int check(const bench *b, int n, const double *f, const double *g, const int *st)
{
    const int nobj = b->s.nobj;
    for (int i = 0; i < n; i++)
        if (st[i] != 0 || memcmp(f + (size_t)i * nobj, b->f0, sizeof(double) * (size_t)nobj) != 0 ||
            memcmp(g + (size_t)i * HW_STUDY_NCON_EVAL, b->g0, sizeof b->g0) != 0) {
            fprintf(stderr, "bench_farm_study: task %d differs from the serial evaluation\n", i);
            return -1;
        }
    return 0;
}

/* The wall time of one batch of n tasks with `local` pool children and `remote` farm workers
 * (remote 0: the pool's own evaluator, no DDS), or -1. */
static double measure(bench *b, int local, int remote, int n, const double *x, double *f, double *g,
                      int *st, double *cpu)
{
    pid_t pid[64];
    hw_nsga2_pool *pool = NULL;
    hw_farm *farm = NULL;
    double wall = -1;
    char err[512];
    FILE *devnull = fopen("/dev/null", "w");
    hw_nsga2_evaluator lev = {0}, ev;
    /* the workers first: forked after the pool they would hold its sockets open, and its children
     * would never see the end of their input */
    for (int k = 0; k < remote; k++)
        pid[k] = start_worker(b, k);
    if (local > 0) {
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = local;
        fflush(NULL);
        if (hw_nsga2_pool_create(&pool, &pd, &b->prob, hw_study_eval_fn, &b->ev, err, sizeof err) != 0) {
            fprintf(stderr, "bench_farm_study: %s\n", err);
            goto out;
        }
        lev = hw_nsga2_pool_evaluator(pool);
    }
    ev = lev;
    if (remote > 0) {
        char id[64];
        snprintf(id, sizeof id, "bench-study-%d-%d-%d", (int)getpid(), local, remote);
        hw_farm_def fd = {.domain = b->domain, .study_id = id, .program = b->program, .kind = "study",
                          .content = b->content, .content_len = b->content_len, .wait_s = 60,
                          .log = devnull, .local = pool ? &lev : NULL, .local_slots = local};
        if (hw_farm_open(&farm, &fd, &b->prob, err, sizeof err) != 0) {
            fprintf(stderr, "bench_farm_study: %s\n", err);
            goto out;
        }
        ev = hw_farm_evaluator(farm);
        const double t_join = now_s();
        while (hw_farm_slots(farm) < local + remote) { /* warm-up until every worker has joined */
            if (ev.eval_batch(ev.ctx, &b->prob, local + remote, x, f, g, st) != 0 ||
                now_s() - t_join > 60) {
                fprintf(stderr, "bench_farm_study: only %d of %d slots\n", hw_farm_slots(farm),
                        local + remote);
                goto out;
            }
        }
    } else if (ev.eval_batch(ev.ctx, &b->prob, local, x, f, g, st) != 0) /* warm-up */
        goto out;
    const double t0 = now_s(), c0 = cpu_s();
    if (ev.eval_batch(ev.ctx, &b->prob, n, x, f, g, st) != 0) {
        fprintf(stderr, "bench_farm_study: batch failed\n");
        goto out;
    }
    wall = now_s() - t0;
    *cpu = cpu_s() - c0;
    if (check(b, n, f, g, st) != 0)
        wall = -1;
out:
    hw_farm_close(&farm); /* its local thread stops before the pool goes */
    for (int k = 0; k < remote; k++)
        kill(pid[k], SIGTERM);
    for (int k = 0; k < remote; k++)
        waitpid(pid[k], NULL, 0);
    hw_nsga2_pool_destroy(&pool);
    if (devnull)
        fclose(devnull);
    return wall;
}

#define REPS 5

static int cmp_double(const void *a, const void *b)
{
    const double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}

/* The serial evaluation's wall time in this process: the median of REPS (*cpu: its mean CPU). */
static double serial_time(bench *b, const double *x, double *f, double *g, double *cpu)
{
    double t[REPS];
    const double c0 = cpu_s();
    for (int r = 0; r < REPS; r++) {
        const double t0 = now_s();
        (void)hw_study_eval_fn(&b->ev, x, f, g);
        t[r] = now_s() - t0;
    }
    *cpu = (cpu_s() - c0) / REPS;
    qsort(t, REPS, sizeof t[0], cmp_double);
    return t[REPS / 2];
}

static void row(const char *mode, int W, int n, double wall, double T, double cpu)
{
    const double speedup = (double)n * T / wall;
    printf("%-6s %4d %6d %9.3f %12.2f %9.2f %10.1f%% %15.2f %12.3f\n", mode, W, n, wall, 1e3 * wall / n,
           speedup, 100.0 * speedup / W, 1e3 * (wall * W - (double)n * T) / n, 1e3 * cpu / n);
    fflush(stdout);
}

int main(int argc, char **argv)
{
    const double duration = argc > 1 ? atof(argv[1]) : 1.0;
    const int maxw = argc > 2 ? atoi(argv[2]) : 4, per = argc > 3 ? atoi(argv[3]) : 4;
    if (!(duration >= 0.1 && duration <= 30) || maxw < 1 || maxw > 64 || per < 1 || per > 100) {
        fprintf(stderr, "usage: bench_farm_study [duration_s 0.1..30] [max_workers 1..64] "
                "[tasks_per_worker 1..100]\n");
        return 2;
    }
    static const char cfg[] = "test/data/cyclonedds-loopback.xml";
    char cwd[PATH_MAX], uri[PATH_MAX + 64], err[2048];
    if (!getcwd(cwd, sizeof cwd) || access(cfg, R_OK) != 0 || access(STUDY, R_OK) != 0) {
        fprintf(stderr, "bench_farm_study: run from the repository root (%s, %s)\n", cfg, STUDY);
        return 1;
    }
    snprintf(uri, sizeof uri, "file://%s/%s", cwd, cfg);
    setenv("CYCLONEDDS_URI", uri, 1);
    bench *b = calloc(1, sizeof *b);
    if (!b || hw_study_load(&b->s, STUDY, err, sizeof err) != 0) {
        fprintf(stderr, "bench_farm_study: %s\n", b ? err : "out of memory");
        return 1;
    }
    b->s.duration = duration;
    if (!b->s.ref_given)
        snprintf(b->s.ref, sizeof b->s.ref, "%s", REF);
    if (hw_study_eval_init(&b->ev, &b->s, err, sizeof err) != 0 ||
        hw_farm_study_content(&b->s, &b->content, &b->content_len, err, sizeof err) != 0) {
        fprintf(stderr, "bench_farm_study: %s\n", err);
        return 1;
    }
    hw_farm_program(b->program, sizeof b->program);
    b->domain = 150 + (int)(getpid() % 60);
    for (int i = 0; i < b->s.nvar; i++)
        b->hi[i] = 1.0;
    b->prob = (hw_nsga2_problem){b->s.nvar, b->s.nobj, HW_STUDY_NCON_EVAL, b->lo, b->hi};

    const int nmax = per * maxw;
    double *x = malloc(sizeof *x * (size_t)nmax * (size_t)b->s.nvar);
    double *f = malloc(sizeof *f * (size_t)nmax * HW_STUDY_MAX_OBJ);
    double *g = malloc(sizeof *g * (size_t)nmax * HW_STUDY_NCON_EVAL);
    int *st = malloc(sizeof *st * (size_t)nmax);
    if (!x || !f || !g || !st)
        return 1;
    for (int i = 0; i < nmax; i++) /* the study's starts: the walk lasts its duration */
        for (int j = 0; j < b->s.nvar; j++) {
            const hw_study_var *v = &b->s.var[j];
            x[(size_t)i * b->s.nvar + j] =
                v->has_start && v->hi > v->lo ? (v->x0 - v->lo) / (v->hi - v->lo) : 0.5;
        }
    /* the serial baseline */
    if (hw_study_eval_fn(&b->ev, x, b->f0, b->g0) != 0) {
        fprintf(stderr, "bench_farm_study: the serial evaluation failed\n");
        return 1;
    }
    double Tcpu = 0;
    const double T = serial_time(b, x, f, g, &Tcpu);
    printf("bench_farm_study: %s, %g s walks from the study's starts, %d variables; %d tasks per "
           "worker\n",
           b->s.name, duration, b->s.nvar, per);
    printf("serial: %.2f ms per evaluation (median of %d, this process); ratios below against it\n",
           1e3 * T, REPS);
    printf("%-6s %4s %6s %9s %12s %9s %11s %15s %12s\n", "mode", "W", "tasks", "wall_s", "ms/task",
           "speed-up", "efficiency", "overhead_ms/task", "master_cpu_ms");
    row("serial", 1, 1, T, T, Tcpu);
    int rc = 0;
    for (int W = 1; W <= maxw && rc == 0; W *= 2) {
        const int n = per * W;
        double cp = 0, cf = 0, cm = 0;
        double wp = measure(b, W, 0, n, x, f, g, st, &cp);
        double wf = wp >= 0 ? measure(b, 0, W, n, x, f, g, st, &cf) : -1;
        double wm = wf >= 0 && W >= 2 ? measure(b, W / 2, W - W / 2, n, x, f, g, st, &cm) : 0;
        if (wp < 0 || wf < 0 || wm < 0) {
            rc = 1;
            break;
        }
        row("pool", W, n, wp, T, cp);
        row("farm", W, n, wf, T, cf);
        if (W >= 2)
            row("mixed", W, n, wm, T, cm);
    }
    if (rc == 0)
        printf("serial again after the runs: %.2f ms per evaluation (the machine's drift)\n",
               1e3 * serial_time(b, x, f, g, &Tcpu));
    free(x);
    free(f);
    free(g);
    free(st);
    free(b->content);
    hw_study_eval_deinit(&b->ev);
    free(b);
    return rc;
}
