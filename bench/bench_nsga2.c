/* NSGA-II benchmarks (figures, not tests):
 *  1. time per generation of the algorithm alone (selection, SBX, mutation, sorting, crowding,
 *     survival; no checkpoint) for N = 100, 1 000, 10 000, two objectives, a trivial objective
 *     (ZDT1, 30 variables: ~0.1 us per evaluation), and the 2-D fast sort vs Deb's sort on 2N points;
 *  2. pool overhead per evaluation (an empty evaluation) vs the serial backend;
 *  3. parallel efficiency on 2 workers with a 10 ms evaluation (sleeping, and spinning on CPU time);
 *  4. the checkpoint's cost: time per generation with the checkpoint written (to a folder under
 *     /tmp) against the same run without, for N = 100, 1 000, 10 000 (ZDT1, serial).
 * Usage: build/bench/bench_nsga2 [--quick] [--checkpoint]   (--checkpoint: part 4 only) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench/util.h"
#include "nsga2/nsga2.h"

static int empty_eval(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)g;
    f[0] = x[0];
    f[1] = x[1];
    return 0;
}

static int sleep_eval(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    struct timespec t = {0, 10000000L};
    nanosleep(&t, NULL);
    return empty_eval(NULL, x, f, g);
}

static int spin_eval(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    double t0 = cpu_now();
    while (cpu_now() - t0 < 0.010)
        ;
    return empty_eval(NULL, x, f, g);
}

static void per_generation(int N, int gens)
{
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2 *run;
    char err[256];
    if (hw_nsga2_create(&run, &c, &b.prob, err, sizeof err) != 0 || hw_nsga2_step(run, &ev, err, sizeof err) != 0) {
        fprintf(stderr, "bench_nsga2: %s\n", err);
        exit(1);
    }
    double t0 = wall_now();
    for (int g = 0; g < gens; g++)
        hw_nsga2_step(run, &ev, err, sizeof err);
    double dt = (wall_now() - t0) / gens;
    /* sorts of the 2N merged points of the final generation's shape: random ZDT1-like objectives */
    int n = 2 * N;
    double *f = malloc(sizeof *f * 2 * (size_t)n);
    int *rank = malloc(sizeof *rank * (size_t)n);
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 1);
    for (int i = 0; i < n; i++) {
        f[2 * i] = hw_nsga2_rng_uniform(&g);
        f[2 * i + 1] = 1.0 - sqrt(f[2 * i]) + hw_nsga2_rng_uniform(&g);
    }
    double t1 = wall_now();
    int reps = N >= 10000 ? 3 : 20;
    for (int r = 0; r < reps; r++)
        hw_nsga2_sort_fast2d(n, 2, f, NULL, rank);
    double tfast = (wall_now() - t1) / reps, tdeb = NAN;
    if (N <= 1000) {
        t1 = wall_now();
        hw_nsga2_sort_deb(n, 2, f, NULL, rank);
        tdeb = wall_now() - t1;
    }
    printf("  N = %5d: %9.3f ms per generation (%d generations); sort of 2N points: fast 2-D %.3f ms, Deb %s",
           N, 1e3 * dt, gens, 1e3 * tfast, isnan(tdeb) ? "(skipped, O(N^2))\n" : "");
    if (!isnan(tdeb))
        printf("%.3f ms\n", 1e3 * tdeb);
    free(f);
    free(rank);
    hw_nsga2_destroy(&run);
}

/* Wall and CPU seconds per generation of a ZDT1 run of N over gens generations (after generation 0),
 * the checkpoint written to ckpt every `every` generations (ckpt NULL = none). */
static void gen_time(int N, int gens, const char *ckpt, int every, double *wall, double *cpu)
{
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    c.checkpoint_path = ckpt;
    c.checkpoint_every = every;
    c.identity.name = "ZDT1";
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2 *run;
    char err[256];
    if (hw_nsga2_create(&run, &c, &b.prob, err, sizeof err) != 0 || hw_nsga2_step(run, &ev, err, sizeof err) != 0) {
        fprintf(stderr, "bench_nsga2: %s\n", err);
        exit(1);
    }
    double t0 = wall_now(), c0 = cpu_now();
    while (!hw_nsga2_done(run))
        if (hw_nsga2_step(run, &ev, err, sizeof err) != 0) {
            fprintf(stderr, "bench_nsga2: %s\n", err);
            exit(1);
        }
    *wall = (wall_now() - t0) / gens;
    *cpu = (cpu_now() - c0) / gens;
    hw_nsga2_destroy(&run);
}

/* Min over 3 alternating rounds of the time per generation without the checkpoint, with it every
 * generation and every 10: wall time (includes waiting for fsync, which varies with the disk's other
 * traffic) and CPU time (formatting and system calls). */
static void checkpoint_cost(int N, int gens)
{
    char dir[] = "/tmp/hw_bench_nsga2_XXXXXX", path[64], tmp[80];
    if (mkdtemp(dir) == NULL) {
        perror("bench_nsga2: mkdtemp");
        exit(1);
    }
    snprintf(path, sizeof path, "%s/checkpoint.txt", dir);
    double w[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, c[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    const int every[3] = {1, 1, 10};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) {
            double a, b;
            gen_time(N, gens, k == 0 ? NULL : path, every[k], &a, &b);
            w[k] = a < w[k] ? a : w[k];
            c[k] = b < c[k] ? b : c[k];
        }
    printf("  N = %5d, %d generations: algorithm %.3f ms wall %.3f ms CPU per generation; checkpoint every "
           "generation +%.3f ms wall (%.0f %%) +%.3f ms CPU (%.0f %%); every 10 +%.3f ms wall (%.0f %%) "
           "+%.3f ms CPU (%.0f %%)\n",
           N, gens, 1e3 * w[0], 1e3 * c[0], 1e3 * (w[1] - w[0]), 100.0 * (w[1] - w[0]) / w[0], 1e3 * (c[1] - c[0]),
           100.0 * (c[1] - c[0]) / c[0], 1e3 * (w[2] - w[0]), 100.0 * (w[2] - w[0]) / w[0], 1e3 * (c[2] - c[0]),
           100.0 * (c[2] - c[0]) / c[0]);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    unlink(path);
    unlink(tmp);
    rmdir(dir);
}

/* Seconds for `reps` batches of n evaluations with the given backend. */
static double batch_time(hw_nsga2_eval_fn fn, int workers, int n, int reps)
{
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    hw_nsga2_problem prob = {2, 2, 0, lo, hi};
    double *x = malloc(sizeof *x * 2 * (size_t)n), *f = malloc(sizeof *f * 2 * (size_t)n);
    int *st = malloc(sizeof *st * (size_t)n);
    for (int i = 0; i < 2 * n; i++)
        x[i] = (double)(i % 97) / 97.0;
    hw_nsga2_serial s = {fn, NULL};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pool *pool = NULL;
    char err[256];
    if (workers > 0) {
        hw_nsga2_pool_def d = {workers, 0.0, NULL, NULL};
        if (hw_nsga2_pool_create(&pool, &d, &prob, fn, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "bench_nsga2: %s\n", err);
            exit(1);
        }
        ev = hw_nsga2_pool_evaluator(pool);
    }
    ev.eval_batch(ev.ctx, &prob, n < 8 ? n : 8, x, f, NULL, st); /* warm-up */
    double t0 = wall_now();
    for (int r = 0; r < reps; r++)
        ev.eval_batch(ev.ctx, &prob, n, x, f, NULL, st);
    double dt = wall_now() - t0;
    hw_nsga2_pool_destroy(&pool);
    free(x);
    free(f);
    free(st);
    return dt;
}

int main(int argc, char **argv)
{
    int quick = 0, only_ckpt = 0;
    for (int i = 1; i < argc; i++) {
        quick |= strcmp(argv[i], "--quick") == 0;
        only_ckpt |= strcmp(argv[i], "--checkpoint") == 0;
    }
    if (only_ckpt)
        goto ckpt;
    printf("bench_nsga2: time per generation, algorithm alone (ZDT1, 2 objectives, serial, no checkpoint)\n");
    per_generation(100, quick ? 50 : 500);
    per_generation(1000, quick ? 10 : 50);
    per_generation(10000, quick ? 2 : 10);

    printf("bench_nsga2: evaluation overhead (empty evaluation, batches of 1000)\n");
    int reps = quick ? 5 : 50;
    double ts = batch_time(empty_eval, 0, 1000, reps) / (1000.0 * reps);
    double t1 = batch_time(empty_eval, 1, 1000, reps) / (1000.0 * reps);
    double t2 = batch_time(empty_eval, 2, 1000, reps) / (1000.0 * reps);
    printf("  serial %.3f us, pool 1 worker %.2f us, pool 2 workers %.2f us per evaluation\n", 1e6 * ts,
           1e6 * t1, 1e6 * t2);

    printf("bench_nsga2: parallel efficiency, 10 ms evaluations, batch of 40\n");
    const char *what[2] = {"sleep 10 ms", "spin 10 ms CPU"};
    hw_nsga2_eval_fn fns[2] = {sleep_eval, spin_eval};
    for (int k = 0; k < 2; k++) {
        double a = batch_time(fns[k], 0, 40, 1), p1 = batch_time(fns[k], 1, 40, 1), p2 = batch_time(fns[k], 2, 40, 1);
        printf("  %-15s serial %.3f s, pool 1 worker %.3f s, 2 workers %.3f s: speed-up %.2f, efficiency %.0f %%\n",
               what[k], a, p1, p2, a / p2, 100.0 * a / (2.0 * p2));
    }
ckpt:
    printf("bench_nsga2: checkpoint cost (ZDT1, serial, written every generation)\n");
    checkpoint_cost(100, quick ? 50 : 250);
    checkpoint_cost(1000, quick ? 10 : 25);
    checkpoint_cost(10000, quick ? 2 : 5);
    return 0;
}
