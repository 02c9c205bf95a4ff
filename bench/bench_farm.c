/* bench_farm — the evaluation farm's overhead and parallel efficiency, on loopback.
 *   build/bench/bench_farm [delay_ms] [max_workers]      (defaults 50, 16)
 * For W = 1, 2, 4, ... max_workers: W worker processes (forked from this one before it joins the
 * domain, each hw_farm_worker_run with one job) evaluate an evaluation that sleeps delay_ms; the
 * master (this process, hw_farm) waits until all W have joined, then times batches of 16 W tasks.
 * Efficiency = (tasks x delay / W) / wall; overhead per task = (wall x W - tasks x delay) / tasks,
 * the worker time each task costs beyond its evaluation.  Then the round trip of an evaluation that
 * does nothing, with one worker: the farm's fixed cost per task.  The workers sleep, so 16 of them
 * fit on a 2-core machine.  CYCLONEDDS_URI is set to test/data/cyclonedds-loopback.xml (run from
 * the repository root). */
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "core/hw.h"
#include "dds/farm.h"

#define PROGRAM "bench_farm 1"
#define NVAR 4

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int sleep_eval(void *ctx, const double *x, double *f, double *g)
{
    (void)g;
    int ms = *(const int *)ctx;
    if (ms > 0) {
        struct timespec t = {ms / 1000, (long)(ms % 1000) * 1000000L};
        while (nanosleep(&t, &t) != 0)
            ;
    }
    f[0] = x[0];
    f[1] = x[1] + x[2] + x[3];
    return 0;
}

/* Kind "sleep": the content is the delay in ms as text. */
static int load(void *ctx, const char *kind, const void *content, size_t len, hw_farm_loaded *out,
                char *err, size_t n)
{
    (void)ctx;
    char buf[32];
    if (strcmp(kind, "sleep") != 0 || len == 0 || len >= sizeof buf)
        return hw_errorf(err, n, HW_ERR_INVALID, "bench_farm: unknown content");
    memcpy(buf, content, len);
    buf[len] = '\0';
    int *ms = malloc(sizeof *ms);
    if (!ms)
        return HW_ERR_NOMEM;
    *ms = atoi(buf);
    out->fn = sleep_eval;
    out->ctx = ms;
    out->release = free;
    out->nvar = NVAR;
    out->nobj = 2;
    out->ncon = 0;
    return 0;
}

static pid_t start_worker(int domain, int k)
{
    pid_t p = fork();
    if (p != 0)
        return p;
    char name[32], err[256];
    snprintf(name, sizeof name, "bench-%d-%d", (int)getppid(), k);
    FILE *devnull = fopen("/dev/null", "w");
    hw_farm_worker_def d = {.domain = domain, .jobs = 1, .duration_limit = 600, .name = name,
                            .program = PROGRAM, .load = load, .log = devnull};
    int st = hw_farm_worker_run(&d, err, sizeof err);
    if (st != 0)
        fprintf(stderr, "bench_farm worker: %s\n", err);
    _exit(st != 0);
}

/* One farm with W workers: returns the wall time of `batches` batches of n tasks (after a warm-up
 * that waits for every worker), or -1. */
static double measure(int domain, int W, int delay_ms, int n, int batches)
{
    pid_t pid[64];
    for (int k = 0; k < W; k++)
        pid[k] = start_worker(domain, k);
    char content[16], id[64], err[512];
    snprintf(content, sizeof content, "%d", delay_ms);
    snprintf(id, sizeof id, "bench-%d-%d-%d", (int)getpid(), W, delay_ms);
    double lo[NVAR] = {0}, hi[NVAR] = {1, 1, 1, 1};
    hw_nsga2_problem prob = {NVAR, 2, 0, lo, hi};
    FILE *devnull = fopen("/dev/null", "w");
    hw_farm_def fd = {.domain = domain, .study_id = id, .program = PROGRAM, .kind = "sleep",
                      .content = content, .content_len = strlen(content), .wait_s = 30, .log = devnull};
    hw_farm *farm = NULL;
    double wall = -1;
    double *x = malloc(sizeof *x * (size_t)n * NVAR), *f = malloc(sizeof *f * (size_t)n * 2);
    int *st = malloc(sizeof *st * (size_t)n);
    if (!x || !f || !st || hw_farm_open(&farm, &fd, &prob, err, sizeof err) != 0) {
        fprintf(stderr, "bench_farm: %s\n", err);
        goto out;
    }
    for (int i = 0; i < n * NVAR; i++)
        x[i] = (double)(i % 97) / 97.0;
    hw_nsga2_evaluator ev = hw_farm_evaluator(farm);
    const double t_join = now_s();
    while (hw_farm_slots(farm) < W) { /* warm-up batches until every worker has joined */
        if (ev.eval_batch(ev.ctx, &prob, W, x, f, NULL, st) != 0 || now_s() - t_join > 30) {
            fprintf(stderr, "bench_farm: only %d of %d workers joined\n", hw_farm_slots(farm), W);
            goto out;
        }
    }
    double t0 = now_s();
    for (int b = 0; b < batches; b++)
        if (ev.eval_batch(ev.ctx, &prob, n, x, f, NULL, st) != 0) {
            fprintf(stderr, "bench_farm: batch failed\n");
            goto out;
        }
    wall = now_s() - t0;
    for (int i = 0; i < n; i++)
        if (st[i] != 0 || f[2 * i] != x[NVAR * i]) {
            fprintf(stderr, "bench_farm: wrong result for task %d\n", i);
            wall = -1;
            break;
        }
out:
    hw_farm_close(&farm);
    for (int k = 0; k < W; k++)
        kill(pid[k], SIGTERM);
    for (int k = 0; k < W; k++)
        waitpid(pid[k], NULL, 0);
    if (devnull)
        fclose(devnull);
    free(x);
    free(f);
    free(st);
    return wall;
}

int main(int argc, char **argv)
{
    int delay = argc > 1 ? atoi(argv[1]) : 50, maxw = argc > 2 ? atoi(argv[2]) : 16;
    if (delay < 1 || delay > 10000 || maxw < 1 || maxw > 64) {
        fprintf(stderr, "usage: bench_farm [delay_ms 1..10000] [max_workers 1..64]\n");
        return 2;
    }
    static const char cfg[] = "test/data/cyclonedds-loopback.xml";
    char cwd[PATH_MAX], uri[PATH_MAX + 64];
    if (!getcwd(cwd, sizeof cwd) || access(cfg, R_OK) != 0) {
        fprintf(stderr, "bench_farm: run from the repository root (%s)\n", cfg);
        return 1;
    }
    snprintf(uri, sizeof uri, "file://%s/%s", cwd, cfg);
    setenv("CYCLONEDDS_URI", uri, 1);
    const int domain = 150 + (int)(getpid() % 60);
    printf("bench_farm: %d ms sleeping evaluation, batches of 16 x W tasks, one job per worker\n", delay);
    printf("%8s %8s %10s %10s %12s %18s\n", "workers", "tasks", "wall_s", "ideal_s", "efficiency",
           "overhead_ms/task");
    for (int W = 1; W <= maxw; W *= 2) {
        const int n = 16 * W, batches = 2;
        double wall = measure(domain, W, delay, n, batches);
        if (wall < 0)
            return 1;
        double tasks = (double)n * batches, ideal = tasks * delay * 1e-3 / W;
        printf("%8d %8.0f %10.3f %10.3f %11.1f%% %18.2f\n", W, tasks, wall, ideal, 100.0 * ideal / wall,
               1e3 * (wall * W - tasks * delay * 1e-3) / tasks);
        fflush(stdout);
    }
    /* fixed cost: an evaluation that returns at once, one worker */
    const int n0 = 200;
    double w0 = measure(domain, 1, 0, n0, 1);
    if (w0 < 0)
        return 1;
    printf("round trip of an empty evaluation, 1 worker: %.3f ms per task (%d tasks in %.3f s)\n",
           1e3 * w0 / n0, n0, w0);
    return 0;
}
