/* NSGA-II on DTLZ1 (M = 2, n = 6), a figure beside the quality study of test_nsga2_quality, not a
 * threshold: N = 100, 25 000 evaluations, eta_c = eta_m = 20, pc = 0.9, pm = 1/n, seeds 1..S; prints
 * the median, min and max hypervolume at reference (1, 1) and the median IGD against
 * data/pareto-fronts/DTLZ1.2D.pf.  The reference median over 31 seeds is 0.87287
 * (data/pareto-fronts/SOURCE.txt).
 * Usage: build/bench/bench_nsga2_dtlz1 [--seeds S]   (default 31, at most 64; run from the repo root) */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nsga2/nsga2.h"

#define MAX_SEEDS 64

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv)
{
    int nseeds = 31;
    for (int i = 1; i < argc; i++) {
        char *e = NULL;
        if (strcmp(argv[i], "--seeds") == 0 && i + 1 < argc) {
            long v = strtol(argv[++i], &e, 10);
            if (*e || v < 1 || v > MAX_SEEDS) {
                fprintf(stderr, "bench_nsga2_dtlz1: --seeds '%s': expected 1..%d\n", argv[i],
                        MAX_SEEDS);
                return 2;
            }
            nseeds = (int)v;
        } else {
            fprintf(stderr, "usage: bench_nsga2_dtlz1 [--seeds S]\n");
            return 2;
        }
    }
    char err[256];
    hw_nsga2_bench b;
    double *ref = NULL;
    int nref = 0;
    if (hw_nsga2_bench_init(&b, "DTLZ1", 2, 0, err, sizeof err) ||
        hw_nsga2_front_load("data/pareto-fronts/DTLZ1.2D.pf", 2, &ref, &nref, err, sizeof err)) {
        fprintf(stderr, "bench_nsga2_dtlz1: %s\n", err);
        return 1;
    }
    double hv[MAX_SEEDS], igd[MAX_SEEDS], r1[2] = {1.0, 1.0};
    int rc = 0;
    for (int s = 0; s < nseeds && rc == 0; s++) {
        hw_nsga2_config c = hw_nsga2_default_config(); /* N 100, 25 000 evals, 20/20, 0.9, 1/n */
        c.seed = (uint64_t)(s + 1);
        hw_nsga2_serial ser = {hw_nsga2_bench_eval, &b};
        hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
        hw_nsga2_pop pop;
        if (hw_nsga2_run(&c, &b.prob, &ev, &pop, err, sizeof err)) {
            fprintf(stderr, "bench_nsga2_dtlz1: seed %d: %s\n", s + 1, err);
            rc = 1;
            break;
        }
        int *idx = NULL, k = hw_nsga2_front_indices(&pop, &idx);
        double *f = k > 0 ? malloc(sizeof *f * 2 * (size_t)k) : NULL;
        if (f == NULL) {
            fprintf(stderr, "bench_nsga2_dtlz1: seed %d: empty front or out of memory\n", s + 1);
            rc = 1;
        } else {
            for (int j = 0; j < k; j++) {
                f[2 * j] = pop.f[2 * idx[j]];
                f[2 * j + 1] = pop.f[2 * idx[j] + 1];
            }
            if (hw_nsga2_hypervolume(k, 2, f, r1, &hv[s]) != 0) {
                fprintf(stderr, "bench_nsga2_dtlz1: seed %d: hypervolume failed\n", s + 1);
                rc = 1;
            }
            igd[s] = hw_nsga2_igd(k, 2, f, nref, ref);
        }
        free(f);
        free(idx);
        hw_nsga2_pop_deinit(&pop);
    }
    free(ref);
    if (rc)
        return rc;
    double lo = hv[0], hi = hv[0];
    for (int s = 1; s < nseeds; s++) {
        lo = hv[s] < lo ? hv[s] : lo;
        hi = hv[s] > hi ? hv[s] : hi;
    }
    double mhv = median(hv, nseeds), migd = median(igd, nseeds);
    printf("DTLZ1 (M 2, n 6) %d seeds: median HV %.5f (min %.5f, max %.5f; reference median 0.87287), "
           "median IGD %.5f\n",
           nseeds, mhv, lo, hi, migd);
    return 0;
}
