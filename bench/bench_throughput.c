/* bench_throughput — optimisation throughput: walker evaluations per second per core (figures, not a
 * test).
 *   build/bench/bench_throughput [K] [study ...]
 *   (default K = 8 evaluations per study; studies data/studies/gh2010_reflex.yaml and
 *   data/studies/endo2012_ch3.yaml)
 * Each study's evaluation (hw_study_evaluate: the walk with the parameters, its gait measures and
 * objectives) is run serially in this process, first at the study's starts, then at K points drawn
 * uniformly in its parameter box (a fixed generator: the same points every time), as NSGA-II's
 * first generation would.  Per study: CPU seconds per evaluation and evaluations per CPU second
 * (= per core), the share that fell and how long they walked, simulated seconds per CPU second.
 * A pool of W workers scales this by up to W (bench_optimize measures the pool). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "nsga2/nsga2.h"
#include "study/study.h"

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static hw_study S;

static int one(const char *path, int K)
{
    char err[2048];
    if (hw_study_load(&S, path, err, sizeof err) != 0) {
        fprintf(stderr, "bench_throughput: %s\n", err);
        return 1;
    }
    hw_study_eval e;
    if (hw_study_eval_init(&e, &S, err, sizeof err) != 0) {
        fprintf(stderr, "bench_throughput: %s\n", err);
        return 1;
    }
    double x[HW_STUDY_MAX_VARS], u[HW_STUDY_MAX_VARS];
    for (int i = 0; i < S.nvar; i++)
        x[i] = S.var[i].has_start ? S.var[i].x0 : 0.5 * (S.var[i].lo + S.var[i].hi);
    hw_study_result r;
    double c0 = cpu_now();
    if (hw_study_evaluate(&e, x, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_throughput: %s\n", err);
        return 1;
    }
    double cs = cpu_now() - c0;
    printf("%s (%d parameters, model %s, walks of %.4g s)\n", S.name, S.nvar, S.model, e.model->duration);
    printf("  at the starts: %s after %.2f s, %.3f CPU s: %.2f evaluations per CPU s, %.1f simulated s "
           "per CPU s\n", hw_walker_outcome_name((hw_walker_outcome)r.outcome), r.time, cs, 1.0 / cs,
           r.time / cs);
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 2026);
    double cpu = 0.0, sim = 0.0;
    int fell = 0, failed = 0;
    for (int k = 0; k < K; k++) {
        for (int i = 0; i < S.nvar; i++)
            u[i] = hw_nsga2_rng_uniform(&g);
        hw_study_denormalise(&S, u, x);
        c0 = cpu_now();
        int st = hw_study_evaluate(&e, x, &r, err, sizeof err);
        cpu += cpu_now() - c0;
        if (st != 0) {
            failed++;
            continue;
        }
        sim += r.time;
        fell += r.outcome != HW_WALKER_COMPLETED;
    }
    if (K > 0)
        printf("  %d points in the box: %.3f CPU s per evaluation = %.2f evaluations per CPU s (per core); "
               "%d fell, %d could not run; %.2f s walked on average, %.1f simulated s per CPU s\n", K,
               cpu / K, K / cpu, fell, failed, sim / (K - failed > 0 ? K - failed : 1), sim / cpu);
    hw_study_eval_deinit(&e);
    return 0;
}

int main(int argc, char **argv)
{
    int K = argc > 1 ? atoi(argv[1]) : 8;
    if (K < 0)
        K = 0;
    static const char *const def[] = {"data/studies/gh2010_reflex.yaml", "data/studies/endo2012_ch3.yaml"};
    int rc = 0;
    if (argc > 2)
        for (int i = 2; i < argc; i++)
            rc |= one(argv[i], K);
    else
        for (int i = 0; i < 2; i++)
            rc |= one(def[i], K);
    return rc;
}
