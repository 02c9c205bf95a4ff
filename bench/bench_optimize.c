/* bench_optimize — study throughput (study/study.h) on a small study.
 *   build/bench/bench_optimize [study] [pop] [generations] [workers] [duration]
 *   (defaults: data/studies/gh2010_reflex.yaml, 8, 2, 2 workers, the study's duration)
 * Prints: the walker's real-time factor (one serial evaluation at the starts: simulated s per wall
 * s), then the study run in a temporary folder (removed afterwards): evaluations per second, the
 * share of evaluations that fell, walkers and walkers in the speed window, simulated seconds per
 * wall second over all workers, and the wall time that rate predicts for the study file's own
 * budget (population × (generations + 1) evaluations).  Prints figures; no pass/fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "study/study.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static hw_study S;

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "data/studies/gh2010_reflex.yaml";
    char err[2048];
    if (hw_study_load(&S, path, err, sizeof err) != 0) {
        fprintf(stderr, "bench_optimize: %s\n", err);
        return 1;
    }
    int full_pop = S.pop, full_gens = S.generations;
    S.pop = argc > 2 ? atoi(argv[2]) : 8;
    S.generations = argc > 3 ? atoi(argv[3]) : 2;
    int workers = argc > 4 ? atoi(argv[4]) : 2;
    if (argc > 5)
        S.duration = atof(argv[5]);

    /* the walker alone: one evaluation at the starts (mid-range where no start is given) */
    hw_study_eval e;
    if (hw_study_eval_init(&e, &S, err, sizeof err) != 0) {
        fprintf(stderr, "bench_optimize: %s\n", err);
        return 1;
    }
    double x[HW_STUDY_MAX_VARS];
    for (int i = 0; i < S.nvar; i++)
        x[i] = S.var[i].has_start ? S.var[i].x0 : 0.5 * (S.var[i].lo + S.var[i].hi);
    hw_study_result r;
    double t0 = now_s();
    if (hw_study_evaluate(&e, x, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_optimize: %s\n", err);
        return 1;
    }
    double wall1 = now_s() - t0;
    printf("study %s (%d parameters, model %s)\n", S.name, S.nvar, S.model);
    printf("walker at the starts: %s after %.2f s simulated, %.3f s wall: real-time factor %.1f\n",
           hw_walker_outcome_name((hw_walker_outcome)r.outcome), r.time, wall1, r.time / wall1);
    hw_study_eval_deinit(&e);

    char dir[] = "/tmp/hw_bench_optimize_XXXXXX";
    if (!mkdtemp(dir)) {
        perror("bench_optimize: mkdtemp");
        return 1;
    }
    hw_study_run_def def = hw_study_default_run_def();
    def.out = dir;
    def.workers = workers;
    def.program = "bench_optimize";
    static hw_study_run_result res;
    int st = hw_study_optimize(&S, &def, &res, err, sizeof err);
    if (st != 0)
        fprintf(stderr, "bench_optimize: %s\n", err);
    double sim_s = res.sim_time_run;
    const char *files[] = {"checkpoint.txt", "evaluations.csv", "archive.csv",
                           "log.csv", "front.csv", "optimal.yaml"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        remove(p);
    }
    rmdir(dir);
    if (st != 0)
        return 1;
    double eps = (double)res.evals / res.wall;
    printf("study: population %d, %d generations, %d workers: %ld evaluations in %.2f s = %.2f "
           "evaluations/s\n", S.pop, S.generations, workers, res.evals, res.wall, eps);
    printf("  fallers %ld (%.1f %%), walkers %ld, in the speed window %ld, failed %ld\n",
           res.fallers, 100.0 * (double)res.fallers / (double)res.evals, res.walkers,
           res.feasible, res.failures);
    printf("  simulated %.1f s in %.2f s wall: %.1f simulated s per wall s (all workers)\n", sim_s,
           res.wall, sim_s / res.wall);
    double full = (double)full_pop * (full_gens + 1);
    printf("  the study file's budget (population %d, %d generations: %.0f evaluations) at this "
           "rate: %.1f min\n", full_pop, full_gens, full, full / eps / 60.0);
    return 0;
}
