/* NSGA-II quality on the ZDT and DTLZ2 benchmarks: N = 100, 25 000 evaluations,
 * eta_c = eta_m = 20, pc = 0.9, pm = 1/n; median hypervolume at reference (1, 1) over the seeds must
 * reach ZDT1 0.658, ZDT2 0.325, ZDT3 1.038, ZDT4 0.650, ZDT6 0.311, DTLZ2 (M = 2) 0.208.
 * HILLWALK_QUALITY=full (make check-quality): 31 seeds (as the reference results in
 * data/pareto-fronts/SOURCE.txt).  Otherwise (make test): 5 seeds, same budget and thresholds — the
 * median of 5 is noisier but every median of 5 measured so far clears the thresholds with margin (see
 * notes/issue4.md).  Medians of HV and of IGD (against data/pareto-fronts/) are printed.  DTLZ1, which
 * has no threshold, is a benchmark: bench/bench_nsga2_dtlz1.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nsga2/nsga2.h"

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

typedef struct target {
    const char *name;
    const char *front;
    double min_hv;
} target;

static void quality(const target *t, int nseeds)
{
    hw_nsga2_bench b;
    char err[256];
    assert_int_equal(hw_nsga2_bench_init(&b, t->name, 2, 0, err, sizeof err), 0);
    double *ref = NULL;
    int nref = 0;
    assert_int_equal(hw_nsga2_front_load(t->front, 2, &ref, &nref, err, sizeof err), 0);
    double hv[64], igd[64], r1[2] = {1.0, 1.0};
    for (int s = 0; s < nseeds; s++) {
        hw_nsga2_config c = hw_nsga2_default_config(); /* N 100, 25 000 evals, 20/20, 0.9, 1/n */
        c.seed = (uint64_t)(s + 1);
        hw_nsga2_serial ser = {hw_nsga2_bench_eval, &b};
        hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
        hw_nsga2_pop pop;
        assert_int_equal(hw_nsga2_run(&c, &b.prob, &ev, &pop, err, sizeof err), 0);
        int *idx = NULL, k = hw_nsga2_front_indices(&pop, &idx);
        assert_true(k > 0);
        double *f = malloc(sizeof *f * 2 * (size_t)k);
        assert_non_null(f);
        for (int j = 0; j < k; j++) {
            f[2 * j] = pop.f[2 * idx[j]];
            f[2 * j + 1] = pop.f[2 * idx[j] + 1];
        }
        assert_int_equal(hw_nsga2_hypervolume(k, 2, f, r1, &hv[s]), 0);
        igd[s] = hw_nsga2_igd(k, 2, f, nref, ref);
        free(f);
        free(idx);
        hw_nsga2_pop_deinit(&pop);
    }
    double lo = hv[0], hi = hv[0];
    for (int s = 1; s < nseeds; s++) {
        lo = fmin(lo, hv[s]);
        hi = fmax(hi, hv[s]);
    }
    double mhv = median(hv, nseeds), migd = median(igd, nseeds);
    printf("# %-6s %2d seeds: median HV %.5f (min %.5f, max %.5f; threshold %.3f), median IGD %.5f\n", t->name,
           nseeds, mhv, lo, hi, t->min_hv, migd);
    free(ref);
    if (!(mhv >= t->min_hv))
        fail_msg("%s: median hypervolume %.5f below %.3f", t->name, mhv, t->min_hv);
}

static int full(void)
{
    const char *q = getenv("HILLWALK_QUALITY");
    return q != NULL && strcmp(q, "full") == 0;
}

static const target targets[] = {
    {"ZDT1", "data/pareto-fronts/ZDT1.pf", 0.658},   {"ZDT2", "data/pareto-fronts/ZDT2.pf", 0.325},
    {"ZDT3", "data/pareto-fronts/ZDT3.pf", 1.038},   {"ZDT4", "data/pareto-fronts/ZDT4.pf", 0.650},
    {"ZDT6", "data/pareto-fronts/ZDT6.pf", 0.311},   {"DTLZ2", "data/pareto-fronts/DTLZ2.2D.pf", 0.208},
};

#define QTEST(i)                                                                                    \
    static void test_quality_##i(void **state)                                                     \
    {                                                                                               \
        (void)state;                                                                                \
        quality(&targets[i], full() ? 31 : 5);                                                      \
    }
QTEST(0)
QTEST(1)
QTEST(2)
QTEST(3)
QTEST(4)
QTEST(5)

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quality_0), cmocka_unit_test(test_quality_1), cmocka_unit_test(test_quality_2),
        cmocka_unit_test(test_quality_3), cmocka_unit_test(test_quality_4), cmocka_unit_test(test_quality_5),
    };
    return cmocka_run_group_tests_name(full() ? "nsga2_quality (full)" : "nsga2_quality (reduced)", tests, NULL,
                                       NULL);
}
