/* nsga2 library unit tests: operators against hand-computed values (scripted random draws), the
 * mutation distribution against its analytic CDF, constrained domination and tournament, the 2-D fast
 * sort against Deb's O(MN^2) sort (itself checked against the definition), crowding, hypervolume
 * (exact values, inclusion-exclusion, the analytic ZDT1 and DTLZ2 fronts), IGD, bad inputs,
 * single-objective runs, the constrained problems and a determinism hash (checkpoints:
 * test_nsga2_ckpt.c). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/hw.h"
#include "nsga2/nsga2.h"

/* ---- scripted random source ---------------------------------------------------------------- */
typedef struct script {
    const double *u;
    int n, i;
} script;

static double script_next(void *ctx)
{
    script *s = ctx;
    if (s->i >= s->n)
        fail_msg("scripted random source exhausted after %d draws", s->n);
    return s->u[s->i++];
}

static hw_nsga2_rand scripted(script *s)
{
    hw_nsga2_rand r = {script_next, s};
    return r;
}

/* ---- SBX ----------------------------------------------------------------------------------- */

/* eta_c = 2, parents 0.3/0.7 in [0,1]: both sides have beta = 1 + 2*0.3/0.4 = 2.5,
 * alpha = 2 - 2.5^-3 = 1.936.  u = 0.25 <= 1/alpha: betaq = (0.25*1.936)^(1/3) = cbrt(0.484);
 * u = 0.9 > 1/alpha: betaq = (1/(2 - 0.9*1.936))^(1/3) = cbrt(1/0.2576).  Children 0.5 -+ 0.2 betaq. */
static void test_sbx_hand_values(void **state)
{
    (void)state;
    double lo, hi;
    hw_nsga2_sbx_var(2.0, 0.0, 1.0, 0.3, 0.7, 0.25, &lo, &hi);
    /* 1e-15: a few ulps of rounding in pow vs cbrt */
    assert_true(fabs(lo - (0.5 - 0.2 * cbrt(0.484))) < 1e-15);
    assert_true(fabs(hi - (0.5 + 0.2 * cbrt(0.484))) < 1e-15);
    hw_nsga2_sbx_var(2.0, 0.0, 1.0, 0.7, 0.3, 0.9, &lo, &hi); /* parent order does not matter */
    assert_true(fabs(lo - (0.5 - 0.2 * cbrt(1.0 / 0.2576))) < 1e-15);
    assert_true(fabs(hi - (0.5 + 0.2 * cbrt(1.0 / 0.2576))) < 1e-15);
    /* Asymmetric: parents 0.1/0.5.  Lower side beta = 1.5, alpha = 2 - 1/3.375; upper side
     * beta = 3.5, alpha = 2 - 1/42.875; u = 0.9 exceeds both 1/alpha. */
    hw_nsga2_sbx_var(2.0, 0.0, 1.0, 0.1, 0.5, 0.9, &lo, &hi);
    double a1 = 2.0 - 1.0 / 3.375, a2 = 2.0 - 1.0 / 42.875;
    assert_true(fabs(lo - (0.3 - 0.2 * cbrt(1.0 / (2.0 - 0.9 * a1)))) < 1e-15);
    assert_true(fabs(hi - (0.3 + 0.2 * cbrt(1.0 / (2.0 - 0.9 * a2)))) < 1e-15);
    /* the same numbers evaluated independently (Python, double precision) */
    assert_true(fabs(lo - 0.0421536021) < 1e-9);
    assert_true(fabs(hi - 0.6308046714) < 1e-9);
    /* identical parents: copied */
    hw_nsga2_sbx_var(20.0, 0.0, 1.0, 0.4, 0.4, 0.9, &lo, &hi);
    assert_true(lo == 0.4 && hi == 0.4);
}

/* Children symmetric about the parents' mean when the parents sit symmetrically in the box (both
 * spread factors equal), for any draw and eta; always within the bounds. */
static void test_sbx_symmetry_and_bounds(void **state)
{
    (void)state;
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 42);
    for (int t = 0; t < 20000; t++) {
        double lo = -3.0, hi = 5.0, c = 1.0, h = 4.0 * hw_nsga2_rng_uniform(&g);
        double eta = 0.5 + 30.0 * hw_nsga2_rng_uniform(&g), u = hw_nsga2_rng_uniform(&g), a, b;
        hw_nsga2_sbx_var(eta, lo, hi, c - h, c + h, u, &a, &b);
        if (h > 1e-12)
            assert_true(fabs((a + b) - 2.0 * c) < 1e-12); /* rounding of 0.5*(y1+y2 -+ ..) */
        assert_true(a >= lo && a <= hi && b >= lo && b <= hi && a <= b);
        /* arbitrary parents near the bounds: still inside */
        double p1 = lo + (hi - lo) * hw_nsga2_rng_uniform(&g), p2 = hi - 1e-9 * hw_nsga2_rng_uniform(&g);
        hw_nsga2_sbx_var(eta, lo, hi, p1, p2, u, &a, &b);
        assert_true(a >= lo && a <= hi && b >= lo && b <= hi);
    }
}

/* The operator's draws, in Deb's order: pair (<= pc), then per variable (<= 0.5 crosses), the spread
 * draw, the swap draw (<= 0.5 swaps). */
static void test_sbx_operator_script(void **state)
{
    (void)state;
    double lo[2] = {0, 0}, hi[2] = {1, 1}, p1[2] = {0.3, 0.1}, p2[2] = {0.7, 0.9}, c1[2], c2[2];
    hw_nsga2_problem prob = {2, 1, 0, lo, hi};
    hw_nsga2_config cfg = hw_nsga2_default_config();
    cfg.eta_c = 2.0;
    double u1[] = {0.5, 0.3, 0.25, 0.7, 0.6};
    script s = {u1, 5, 0};
    hw_nsga2_rand r = scripted(&s);
    hw_nsga2_crossover_sbx(NULL, &cfg, &prob, &r, p1, p2, c1, c2);
    assert_int_equal(s.i, 5);
    assert_true(fabs(c1[0] - (0.5 - 0.2 * cbrt(0.484))) < 1e-15); /* no swap: c1 takes the lower child */
    assert_true(fabs(c2[0] - (0.5 + 0.2 * cbrt(0.484))) < 1e-15);
    assert_true(c1[1] == 0.1 && c2[1] == 0.9); /* variable 2 not crossed */
    double u2[] = {0.5, 0.3, 0.25, 0.4, 0.6};
    s = (script){u2, 5, 0};
    hw_nsga2_crossover_sbx(NULL, &cfg, &prob, &r, p1, p2, c1, c2);
    assert_true(fabs(c1[0] - (0.5 + 0.2 * cbrt(0.484))) < 1e-15); /* swapped */
    double u3[] = {0.95};
    s = (script){u3, 1, 0};
    hw_nsga2_crossover_sbx(NULL, &cfg, &prob, &r, p1, p2, c1, c2); /* 0.95 > pc: copies */
    assert_true(c1[0] == 0.3 && c1[1] == 0.1 && c2[0] == 0.7 && c2[1] == 0.9);
}

/* ---- polynomial mutation ------------------------------------------------------------------- */

/* eta_m = 2, y = 0.5 in [0,1]: u = 0.25: val = 0.5 + 0.5*0.5^3 = 0.5625, y' = 0.5 + cbrt(0.5625) - 1;
 * u = 0.75 mirrors it. */
static void test_pm_hand_values(void **state)
{
    (void)state;
    assert_true(fabs(hw_nsga2_pm_var(2.0, 0.0, 1.0, 0.5, 0.25) - (cbrt(0.5625) - 0.5)) < 1e-15);
    assert_true(fabs(hw_nsga2_pm_var(2.0, 0.0, 1.0, 0.5, 0.75) - (1.5 - cbrt(0.5625))) < 1e-15);
    assert_true(fabs(hw_nsga2_pm_var(2.0, 0.0, 1.0, 0.5, 0.25) - 0.3254818) < 1e-6); /* by hand */
    /* u = 0 reaches the lower bound exactly, u -> 1 the upper one, u = 0.5 leaves y unchanged */
    assert_true(fabs(hw_nsga2_pm_var(20.0, -2.0, 3.0, 0.7, 0.0) - (-2.0)) < 1e-12);
    assert_true(fabs(hw_nsga2_pm_var(20.0, -2.0, 3.0, 0.7, 1.0 - 1e-16) - 3.0) < 1e-9);
    assert_true(hw_nsga2_pm_var(20.0, -2.0, 3.0, 0.7, 0.5) == 0.7);
    /* the operator: per variable a draw <= pm mutates, then the shape draw */
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, x[3] = {0.5, 0.5, 0.5};
    hw_nsga2_problem prob = {3, 1, 0, lo, hi};
    hw_nsga2_config cfg = hw_nsga2_default_config(); /* pm = 1/3 */
    cfg.eta_m = 2.0;
    double u[] = {0.9, 0.2, 0.25, 0.34};
    script s = {u, 4, 0};
    hw_nsga2_rand r = scripted(&s);
    hw_nsga2_mutate_pm(NULL, &cfg, &prob, &r, x);
    assert_int_equal(s.i, 4);
    assert_true(x[0] == 0.5 && x[2] == 0.5);
    assert_true(fabs(x[1] - (cbrt(0.5625) - 0.5)) < 1e-15);
}

/* Analytic CDF of the perturbation d = (y' - y)/(hi - lo) for u uniform (derived from Deb's realmut):
 * d <= 0: F = ((1+d)^(e+1) - a) / (2(1-a)), a = (1-d1)^(e+1);  d > 0: F = 1 - ((1-d)^(e+1) - b)/(2(1-b)),
 * b = (1-d2)^(e+1); d1, d2 the normalised distances to the bounds. */
static double pm_cdf(double eta, double d1, double d2, double d)
{
    double e1 = eta + 1.0;
    if (d <= -d1)
        return 0.0;
    if (d >= d2)
        return 1.0;
    if (d <= 0.0) {
        double a = pow(1.0 - d1, e1);
        return (pow(1.0 + d, e1) - a) / (2.0 * (1.0 - a));
    }
    double b = pow(1.0 - d2, e1);
    return 1.0 - (pow(1.0 - d, e1) - b) / (2.0 * (1.0 - b));
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Kolmogorov-Smirnov distance of 100 000 mutations from the analytic CDF, for an interior and a
 * near-bound variable; plus the per-variable mutation rate 1/n. */
static void test_pm_distribution(void **state)
{
    (void)state;
    enum { NS = 100000 };
    double *d = malloc(sizeof *d * NS);
    assert_non_null(d);
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 7);
    const double ys[2] = {0.3, 0.97}, etas[2] = {20.0, 5.0};
    for (int c = 0; c < 2; c++) {
        double y = ys[c], eta = etas[c], lo = 0.0, hi = 2.0, yy = lo + y * (hi - lo);
        double mean = 0.0;
        for (int i = 0; i < NS; i++) {
            d[i] = (hw_nsga2_pm_var(eta, lo, hi, yy, hw_nsga2_rng_uniform(&g)) - yy) / (hi - lo);
            mean += d[i] / NS;
        }
        qsort(d, NS, sizeof *d, cmp_double);
        double ks = 0.0;
        for (int i = 0; i < NS; i++) {
            double F = pm_cdf(eta, y, 1.0 - y, d[i]);
            double e1 = fabs(F - (double)i / NS), e2 = fabs(F - (double)(i + 1) / NS);
            ks = fmax(ks, fmax(e1, e2));
        }
        /* KS critical value at alpha = 0.001: 1.95/sqrt(n) = 0.0062 (a wrong shape, e.g. eta off by
         * 2, gives a KS distance several times larger). */
        assert_true(ks < 1.95 / sqrt((double)NS));
        /* the median perturbation is 0: half of the draws go down */
        assert_true(fabs(pm_cdf(eta, y, 1.0 - y, 0.0) - 0.5) < 1e-15);
        (void)mean;
    }
    /* mutation rate: 30 variables, pm = 1/30, 20 000 vectors: 20 000 expected mutations, binomial
     * sd = sqrt(600000 * (1/30)(29/30)) = 139; accept 5 sd */
    double lo[30], hi[30], x[30];
    for (int j = 0; j < 30; j++) {
        lo[j] = 0.0;
        hi[j] = 1.0;
    }
    hw_nsga2_problem prob = {30, 2, 0, lo, hi};
    hw_nsga2_config cfg = hw_nsga2_default_config();
    hw_nsga2_rand r = hw_nsga2_rand_from_rng(&g);
    long changed = 0;
    for (int t = 0; t < 20000; t++) {
        for (int j = 0; j < 30; j++)
            x[j] = 0.5;
        hw_nsga2_mutate_pm(NULL, &cfg, &prob, &r, x);
        for (int j = 0; j < 30; j++)
            changed += x[j] != 0.5;
    }
    assert_true(labs(changed - 20000) < 5 * 139);
    free(d);
}

/* ---- domination and tournament ------------------------------------------------------------- */
static void test_cdominates(void **state)
{
    (void)state;
    double a[2] = {1, 2}, b[2] = {2, 3}, c[2] = {0, 5};
    assert_int_equal(hw_nsga2_cdominates(2, a, 0, b, 0), 1);
    assert_int_equal(hw_nsga2_cdominates(2, b, 0, a, 0), -1);
    assert_int_equal(hw_nsga2_cdominates(2, a, 0, c, 0), 0);
    assert_int_equal(hw_nsga2_cdominates(2, a, 0, a, 0), 0);   /* equal: neither */
    assert_int_equal(hw_nsga2_cdominates(2, b, 0, a, 0.1), 1); /* feasible beats infeasible */
    assert_int_equal(hw_nsga2_cdominates(2, a, 0.1, b, 0), -1);
    assert_int_equal(hw_nsga2_cdominates(2, b, 0.1, a, 0.2), 1); /* smaller violation wins */
    assert_int_equal(hw_nsga2_cdominates(2, b, 0.2, a, 0.2), 0);
}

/* Population of 4: 0 dominates 1; 2 and 3 mutually non-dominated with crowd 2 > 3; all draws 0 give
 * identity permutations, so tournaments (0,1), (2,3) twice. */
static void test_tournament_script(void **state)
{
    (void)state;
    hw_nsga2_pop p;
    assert_int_equal(hw_nsga2_pop_init(&p, 4, 1, 2, 0), 0);
    p.n = 4;
    double f[8] = {0, 0, 1, 1, 0, 2, 2, 0};
    memcpy(p.f, f, sizeof f);
    double cr[4] = {1, HUGE_VAL, 0.7, 0.3};
    memcpy(p.crowd, cr, sizeof cr);
    int par[4];
    double zeros[8] = {0};
    script s = {zeros, 8, 0};
    hw_nsga2_rand r = scripted(&s);
    assert_int_equal(hw_nsga2_select_tournament(NULL, NULL, &p, &r, 4, par), 0);
    assert_int_equal(par[0], 0); /* domination beats the larger crowding of 1 */
    assert_int_equal(par[1], 2);
    assert_int_equal(par[2], 0);
    assert_int_equal(par[3], 2);
    /* equal crowding: the coin decides (draw <= 0.5 takes the first) */
    p.crowd[3] = 0.7;
    double u[] = {0, 0, 0, 0.2, 0, 0, 0, 0.8};
    s = (script){u, 8, 0};
    assert_int_equal(hw_nsga2_select_tournament(NULL, NULL, &p, &r, 4, par), 0);
    assert_int_equal(par[1], 2);
    assert_int_equal(par[3], 3);
    /* constrained: 0 infeasible loses to 1 */
    p.cv[0] = 0.5;
    p.crowd[3] = 0.3;
    s = (script){zeros, 8, 0};
    assert_int_equal(hw_nsga2_select_tournament(NULL, NULL, &p, &r, 4, par), 0);
    assert_int_equal(par[0], 1);
    hw_nsga2_pop_deinit(&p);
}

/* ---- sorting ------------------------------------------------------------------------------- */

/* Ranks must satisfy the definition: nobody of rank >= r dominates a rank-r point, and each rank-r
 * point (r > 1) is dominated by some point of rank r - 1. */
static void check_ranks_by_definition(int n, int m, const double *f, const double *cv, const int *rank)
{
    for (int i = 0; i < n; i++) {
        int dominated_by_prev = rank[i] == 1;
        for (int j = 0; j < n; j++) {
            int d = hw_nsga2_cdominates(m, f + (size_t)j * m, cv ? cv[j] : 0, f + (size_t)i * m, cv ? cv[i] : 0);
            if (d == 1) {
                assert_true(rank[j] < rank[i]);
                if (rank[j] == rank[i] - 1)
                    dominated_by_prev = 1;
            }
        }
        assert_true(dominated_by_prev);
    }
}

static void test_sort_fast_equals_deb(void **state)
{
    (void)state;
    enum { N = 300 };
    double f[2 * N], cv[N];
    int r1[N], r2[N];
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 3);
    for (int trial = 0; trial < 60; trial++) {
        int n = 1 + (int)(hw_nsga2_rng_next(&g) % N), m = 1 + trial % 2, kind = trial % 5;
        for (int i = 0; i < n * m; i++) {
            double u = hw_nsga2_rng_uniform(&g);
            /* kinds: continuous; small integer grid (many ties and duplicates); one axis constant;
             * a strict chain; all identical */
            f[i] = kind == 0 ? u : kind == 1 ? floor(u * 4) : kind == 2 ? (i % m == 0 ? 1.0 : u)
                 : kind == 3 ? (double)(i / m) : 0.5;
        }
        for (int i = 0; i < n; i++)
            cv[i] = trial % 3 == 0 && hw_nsga2_rng_uniform(&g) < 0.3 ? floor(hw_nsga2_rng_uniform(&g) * 3) + 1 : 0;
        const double *cvp = trial % 3 == 0 ? cv : NULL;
        int k1 = hw_nsga2_sort_fast2d(n, m, f, cvp, r1);
        int k2 = hw_nsga2_sort_deb(n, m, f, cvp, r2);
        if (k1 != k2)
            fail_msg("trial %d (kind %d, m %d, n %d): %d fronts by the fast sort, %d by Deb's", trial, kind, m,
                     n, k1, k2);
        for (int i = 0; i < n; i++)
            if (r1[i] != r2[i])
                fail_msg("trial %d (kind %d, m %d): point %d (%g, %g, cv %g): rank %d fast, %d Deb", trial, kind,
                         m, i, f[i * m], m > 1 ? f[i * m + 1] : 0.0, cvp ? cvp[i] : 0.0, r1[i], r2[i]);
        check_ranks_by_definition(n, m, f, cvp, r2);
        if (kind == 3 && m == 2 && cvp == NULL)
            assert_int_equal(k1, n); /* a chain: n fronts */
        if (kind == 4 && cvp == NULL)
            assert_int_equal(k1, 1); /* duplicates share the first front */
    }
    /* 3 objectives: Deb's sort against the definition */
    for (int i = 0; i < 3 * 100; i++)
        f[i] = floor(hw_nsga2_rng_uniform(&g) * 5);
    assert_true(hw_nsga2_sort(100, 3, f, NULL, r2) > 1);
    check_ranks_by_definition(100, 3, f, NULL, r2);
}

/* ---- crowding ------------------------------------------------------------------------------ */
static void test_crowding(void **state)
{
    (void)state;
    /* (0,4) (1,2) (2,1) (4,0): ranges 4 and 4; (1,2): (2-0)/4 + (4-1)/4 = 1.25, / 2 objectives */
    double f[8] = {0, 4, 1, 2, 2, 1, 4, 0}, c[4];
    int idx[4] = {0, 1, 2, 3};
    assert_int_equal(hw_nsga2_crowding(2, f, idx, 4, c), 0);
    assert_true(c[0] == HUGE_VAL && c[3] == HUGE_VAL);
    assert_true(fabs(c[1] - 0.625) < 1e-15 && fabs(c[2] - 0.625) < 1e-15);
    /* a flat objective contributes nothing (no 0/0): (0,1) (1,1) (2,1) -> middle (2-0)/2 / 2 = 0.5 */
    double g[6] = {0, 1, 1, 1, 2, 1};
    assert_int_equal(hw_nsga2_crowding(2, g, idx, 3, c), 0);
    assert_true(fabs(c[1] - 0.5) < 1e-15);
    /* identical points: finite, no NaN, two extremes */
    double h[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    assert_int_equal(hw_nsga2_crowding(2, h, idx, 4, c), 0);
    int ninf = 0;
    for (int i = 0; i < 4; i++) {
        assert_false(isnan(c[i]));
        ninf += c[i] == HUGE_VAL;
    }
    assert_true(ninf >= 2);
    /* one or two members: infinite; subset by index */
    int one[1] = {2};
    assert_int_equal(hw_nsga2_crowding(2, f, one, 1, c), 0);
    assert_true(c[2] == HUGE_VAL);
}

/* ---- hypervolume and IGD ------------------------------------------------------------------- */

/* Inclusion-exclusion over all subsets: the volume of a union of boxes [p, ref]. */
static double hv_inclusion_exclusion(int n, int m, const double *f, const double *ref)
{
    double total = 0.0;
    for (unsigned s = 1; s < (1u << n); s++) {
        double v = 1.0;
        int bits = 0;
        for (int j = 0; j < m; j++) {
            double mx = -HUGE_VAL;
            for (int i = 0; i < n; i++)
                if (s & (1u << i))
                    mx = fmax(mx, f[i * m + j]);
            v *= fmax(0.0, ref[j] - mx);
        }
        for (int i = 0; i < n; i++)
            bits += (s >> i) & 1u;
        total += (bits % 2 ? 1.0 : -1.0) * v;
    }
    return total;
}

static void test_hypervolume_exact(void **state)
{
    (void)state;
    double ref[4] = {1, 1, 1, 1}, hv;
    double a[2] = {0.5, 0.5};
    assert_int_equal(hw_nsga2_hypervolume(1, 2, a, ref, &hv), 0);
    assert_true(fabs(hv - 0.25) < 1e-15);
    /* two boxes 0.75 x 0.25 overlapping in 0.25 x 0.25; a dominated point, a duplicate and a point
     * beyond the reference change nothing */
    double b[10] = {0.25, 0.75, 0.75, 0.25, 0.8, 0.8, 0.25, 0.75, 1.5, 0.0};
    assert_int_equal(hw_nsga2_hypervolume(5, 2, b, ref, &hv), 0);
    assert_true(fabs(hv - 0.3125) < 1e-15);
    double c[3] = {0.5, 0.5, 0.5};
    assert_int_equal(hw_nsga2_hypervolume(1, 3, c, ref, &hv), 0);
    assert_true(fabs(hv - 0.125) < 1e-15);
    assert_int_equal(hw_nsga2_hypervolume(0, 3, c, ref, &hv), 0);
    assert_true(hv == 0.0);
    /* random sets in 2, 3, 4 objectives against inclusion-exclusion (independent formula); grid
     * values make ties and shared coordinates likely */
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 11);
    double p[40];
    for (int t = 0; t < 300; t++) {
        int m = 2 + t % 3, n = 1 + (int)(hw_nsga2_rng_next(&g) % 10);
        for (int i = 0; i < n * m; i++)
            p[i] = t % 2 ? floor(hw_nsga2_rng_uniform(&g) * 5) / 5 : hw_nsga2_rng_uniform(&g) * 1.1;
        assert_int_equal(hw_nsga2_hypervolume(n, m, p, ref, &hv), 0);
        /* 1e-12: sums of ~1000 signed products of order 1 */
        assert_true(fabs(hv - hv_inclusion_exclusion(n, m, p, ref)) < 1e-12);
    }
}

/* ZDT1's true front f2 = 1 - sqrt(f1): HV at (1,1) = 1 - int_0^1 (1 - sqrt(t)) dt = 2/3.  Sampled at
 * 100 001 equally spaced f1 the staircase misses at most sum(df1 * df2) <= 1e-5 * 1.  Likewise the
 * DTLZ2 quarter circle: 1 - pi/4. */
static void test_hypervolume_true_fronts(void **state)
{
    (void)state;
    enum { K = 100001 };
    double *f = malloc(sizeof *f * 2 * K), ref[2] = {1, 1}, hv;
    assert_non_null(f);
    for (int i = 0; i < K; i++) {
        f[2 * i] = (double)i / (K - 1);
        f[2 * i + 1] = 1.0 - sqrt(f[2 * i]);
    }
    assert_int_equal(hw_nsga2_hypervolume(K, 2, f, ref, &hv), 0);
    assert_true(hv <= 2.0 / 3.0 && 2.0 / 3.0 - hv < 1e-5);
    for (int i = 0; i < K; i++) {
        double t = (double)i / (K - 1) * HW_PI / 2;
        f[2 * i] = cos(t);
        f[2 * i + 1] = sin(t);
    }
    assert_int_equal(hw_nsga2_hypervolume(K, 2, f, ref, &hv), 0);
    assert_true(fabs(hv - (1.0 - HW_PI / 4)) < 2e-5); /* df <= pi/2 * 1e-5 per step */
    free(f);
    /* the shipped ZDT1 reference front (1001 points) */
    double *zf;
    int n;
    char err[256];
    assert_int_equal(hw_nsga2_front_load("data/pareto-fronts/ZDT1.pf", 2, &zf, &n, err, sizeof err), 0);
    assert_int_equal(n, 1001);
    assert_int_equal(hw_nsga2_hypervolume(n, 2, zf, ref, &hv), 0);
    assert_true(2.0 / 3.0 - hv > 0 && 2.0 / 3.0 - hv < 1e-3); /* 1e-3 spacing: error <= 1e-3 */
    assert_true(hw_nsga2_igd(n, 2, zf, n, zf) == 0.0);
    free(zf);
    /* 3 objectives: the shipped DTLZ2 front (10 000 points on the unit-sphere octant) at (1,1,1);
     * the exact volume outside the sphere is 1 - pi/6 = 0.4764; the sampled staircase lies below it,
     * by about the point spacing (~1-2 %) */
    double ref3[3] = {1, 1, 1};
    assert_int_equal(hw_nsga2_front_load("data/pareto-fronts/DTLZ2.3D.pf", 3, &zf, &n, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_hypervolume(n, 3, zf, ref3, &hv), 0);
    assert_true(hv < 1.0 - HW_PI / 6 && hv > 0.46);
    free(zf);
}

static void test_igd(void **state)
{
    (void)state;
    double ref[4] = {0, 0, 1, 0}, f[2] = {0, 1};
    /* distances 1 and sqrt(2) */
    assert_true(fabs(hw_nsga2_igd(1, 2, f, 2, ref) - (1.0 + sqrt(2.0)) / 2.0) < 1e-15);
    assert_true(hw_nsga2_igd(0, 2, f, 2, ref) == HUGE_VAL);
}

/* All-pairs IGD in the order hw_nsga2_igd sums (the reference the pruned searches must equal). */
static double igd_brute(int n, int m, const double *f, int nref, const double *ref)
{
    double sum = 0.0;
    for (int r = 0; r < nref; r++) {
        double best = HUGE_VAL;
        for (int i = 0; i < n; i++) {
            double d2 = 0.0;
            for (int j = 0; j < m; j++) {
                double d = f[i * m + j] - ref[r * m + j];
                d2 += d * d;
            }
            best = d2 < best ? d2 : best;
        }
        sum += sqrt(best);
    }
    return sum / nref;
}

/* The pruned nearest-point search gives the all-pairs IGD bit for bit: random fronts with ties in
 * f1 and duplicated points, two and three objectives, reference points inside and outside the
 * front's f1 range; a non-finite f1 takes the all-pairs path (NaN points are never nearest). */
static void test_igd_pruned(void **state)
{
    (void)state;
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 7);
    static double f[3 * 300], ref[3 * 500];
    for (int m = 2; m <= 3; m++)
        for (int trial = 0; trial < 20; trial++) {
            int n = 1 + (int)(hw_nsga2_rng_uniform(&g) * 299), nref = 1 + (int)(hw_nsga2_rng_uniform(&g) * 499);
            for (int i = 0; i < n * m; i++)
                f[i] = trial % 3 == 0 ? floor(hw_nsga2_rng_uniform(&g) * 8.0) / 8.0 : hw_nsga2_rng_uniform(&g);
            for (int i = 0; i < nref * m; i++)
                ref[i] = 1.4 * hw_nsga2_rng_uniform(&g) - 0.2;
            if (n > 2)
                memcpy(f + m, f, sizeof(double) * (size_t)m); /* a duplicate point */
            double brute = igd_brute(n, m, f, nref, ref), got = hw_nsga2_igd(n, m, f, nref, ref);
            assert_memory_equal(&brute, &got, sizeof got);
        }
    double fn[4] = {NAN, 0.0, 0.5, 0.5}, r1[2] = {0.5, 0.4};
    assert_true(fabs(hw_nsga2_igd(2, 2, fn, 1, r1) - 0.1) < 1e-15);
}

/* Two-objective non-dominated fronts (f2 falling along f1: the staircase search) give the all-pairs
 * IGD bit for bit: ZDT1-like curves far above the reference front (an early generation), near it,
 * crossing it and below it, convex and concave, in shuffled order, with duplicated points, points
 * sharing f1 or f2, and reference points outside the front's range. */
static void test_igd_staircase(void **state)
{
    (void)state;
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 11);
    static double f[2 * 400], ref[2 * 1001];
    for (int r = 0; r < 1001; r++) {
        ref[2 * r] = r / 1000.0;
        ref[2 * r + 1] = 1.0 - sqrt(ref[2 * r]);
    }
    for (int trial = 0; trial < 60; trial++) {
        int n = 1 + (int)(hw_nsga2_rng_uniform(&g) * 399);
        double lift = trial % 4 == 0 ? 3.0 : trial % 4 == 1 ? 0.01 : trial % 4 == 2 ? 0.0 : -0.2;
        double p = trial % 3 == 0 ? 2.0 : 0.5, span = 0.2 + 1.2 * hw_nsga2_rng_uniform(&g);
        for (int i = 0; i < n; i++) {
            double x = span * hw_nsga2_rng_uniform(&g) - 0.1;
            if (trial % 5 == 0)
                x = floor(x * 16.0) / 16.0; /* shared f1 (and so f2) values */
            f[2 * i] = x;
            f[2 * i + 1] = 1.0 + lift - pow(fabs(x), p) + (trial % 7 == 0 ? 0.1 * sin(40.0 * x) : 0.0);
        }
        if (trial % 7 == 0) /* the wiggle can make f2 rise: keep the running minimum (non-dominated) */
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    if (f[2 * j] < f[2 * i] && f[2 * j + 1] < f[2 * i + 1])
                        f[2 * i + 1] = f[2 * j + 1];
        if (n > 3)
            memcpy(f + 2, f + 4, 2 * sizeof(double)); /* a duplicate point */
        int nref = trial % 2 ? 1001 : 1 + (int)(hw_nsga2_rng_uniform(&g) * 1000);
        double brute = igd_brute(n, 2, f, nref, ref), got = hw_nsga2_igd(n, 2, f, nref, ref);
        assert_memory_equal(&brute, &got, sizeof got);
    }
}

static void test_front_load_errors(void **state)
{
    (void)state;
    char path[] = "/tmp/hw_nsga2_frontXXXXXX", err[256];
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "# comment\n0 1\n0.5 zz\n");
    fclose(fp);
    double *f;
    int n;
    assert_int_equal(hw_nsga2_front_load(path, 2, &f, &n, err, sizeof err), HW_ERR_PARSE);
    char want[300];
    snprintf(want, sizeof want, "%s:3:", path);
    assert_true(strncmp(err, want, strlen(want)) == 0);
    assert_null(f);
    fp = fopen(path, "w");
    fprintf(fp, "0 1 2\n");
    fclose(fp);
    assert_int_equal(hw_nsga2_front_load(path, 2, &f, &n, err, sizeof err), HW_ERR_PARSE);
    unlink(path);
    assert_int_equal(hw_nsga2_front_load(path, 2, &f, &n, err, sizeof err), HW_ERR_IO);
}

/* ---- runs ---------------------------------------------------------------------------------- */
static void test_bad_config(void **state)
{
    (void)state;
    hw_nsga2_bench b;
    char err[256];
    assert_int_equal(hw_nsga2_bench_init(&b, "zdt1", 0, 0, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_bench_init(&b, "nope", 0, 0, err, sizeof err), HW_ERR_NOTFOUND);
    assert_non_null(strstr(err, "ZDT1"));
    assert_int_equal(hw_nsga2_bench_init(&b, "BNH", 3, 0, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hw_nsga2_bench_init(&b, "DTLZ2", 1, 0, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hw_nsga2_bench_init(&b, "DTLZ2", 3, 2, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hw_nsga2_bench_init(&b, "ZDT1", 0, 0, err, sizeof err), 0);
    hw_nsga2 *run = NULL;
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 7;
    assert_int_equal(hw_nsga2_create(&run, &c, &b.prob, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "even"));
    assert_null(run);
    c = hw_nsga2_default_config();
    c.max_evals = 0;
    c.generations = 0;
    assert_int_equal(hw_nsga2_create(&run, &c, &b.prob, err, sizeof err), HW_ERR_INVALID);
    c = hw_nsga2_default_config();
    double lo[1] = {1.0}, hi[1] = {0.0};
    hw_nsga2_problem bad = {1, 1, 0, lo, hi};
    assert_int_equal(hw_nsga2_create(&run, &c, &bad, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "bounds"));
}

static int sphere(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)g;
    f[0] = 0.0;
    for (int j = 0; j < 5; j++)
        f[0] += (x[j] - 0.3) * (x[j] - 0.3);
    return 0;
}

/* One objective (the Chapter 2 fits): the sphere in 5 variables converges to its minimum. */
static void test_single_objective(void **state)
{
    (void)state;
    double lo[5] = {-1, -1, -1, -1, -1}, hi[5] = {1, 1, 1, 1, 1};
    hw_nsga2_problem prob = {5, 1, 0, lo, hi};
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 40;
    c.max_evals = 0;
    c.generations = 150;
    hw_nsga2_serial s = {sphere, NULL};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pop pop;
    char err[256];
    assert_int_equal(hw_nsga2_run(&c, &prob, &ev, &pop, err, sizeof err), 0);
    double best = HUGE_VAL;
    for (int i = 0; i < pop.n; i++)
        best = fmin(best, pop.f[i]);
    int ib = hw_nsga2_best(&pop, 0);
    assert_true(ib >= 0 && pop.f[ib] == best);
    /* random search with 6000 samples reaches ~1e-2; the GA gets far below 1e-5 */
    assert_true(best < 1e-5);
    hw_nsga2_pop_deinit(&pop);
}

static hw_nsga2_pop run_bench(const char *name, int N, int gens, uint64_t seed)
{
    hw_nsga2_bench b;
    char err[256];
    assert_int_equal(hw_nsga2_bench_init(&b, name, 0, 0, err, sizeof err), 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    c.seed = seed;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pop pop;
    assert_int_equal(hw_nsga2_run(&c, &b.prob, &ev, &pop, err, sizeof err), 0);
    return pop;
}

/* Known Pareto fronts of Deb 2002's constrained problems, sampled densely (k points into f, 2 per
 * point), from their Pareto sets:
 *  BNH    x1 = x2 = t in [0, 3], then x2 = 3, x1 in [3, 5];
 *  SRN    x1 = -2.5, x2 in [2.5, 14.79] (f1 + f2 = -0.25; Deb's set), plus the boundary of
 *         x1 - 3x2 + 10 <= 0 for x1 in [-2.5, 1.1] (x1 = 1.1 minimises f1 there), where f1 < 24.5,
 *         and the arc x1^2 + x2^2 = 225 beyond x1 = -2.5 (f2 still falls there);
 *  CONSTR f2 = (7 - 9 f1)/f1 on x2 = 6 - 9x1, x1 in [7/18, 2/3], then f2 = 1/f1, x1 in [2/3, 1];
 *  TNK    the boundary g1 = 0, r^2 = 1 + 0.1 cos(16 theta) (minimising x1 and x2 pushes every Pareto
 *         point onto it) where (x1-0.5)^2 + (x2-0.5)^2 <= 0.5;
 *  OSY    five regions with x4 = x6 = 0 (Deb 2001, Sec. 8.x; pymoo's OSY page): (x1, x2, x3, x5) =
 *         (5, 1, 1..5, 5), (5, 1, 1..5, 1), (4.056..5, (x1-2)/3, 1, 1), (0, 2, 1..2+sqrt(3), 1),
 *         (0..1, 2-x1, 1, 1). */
static int known_front(int p, double *f, int k)
{
    hw_nsga2_bench b;
    const char *names[5] = {"BNH", "SRN", "CONSTR", "TNK", "OSY"};
    hw_nsga2_bench_init(&b, names[p], 0, 0, NULL, 0);
    double g[6];
    for (int i = 0; i < k; i++) {
        double t = (double)i / (k - 1), x[6] = {0, 0, 0, 0, 0, 0};
        if (p == 0) {
            x[0] = 5.0 * t;
            x[1] = fmin(x[0], 3.0);
        } else if (p == 1) {
            double x2max = sqrt(225.0 - 6.25), phi0 = acos(-2.5 / 15.0);
            if (t < 0.4) {
                x[0] = -2.5;
                x[1] = 2.5 + (x2max - 2.5) * t / 0.4;
            } else if (t < 0.7) {
                x[0] = -2.5 + 3.6 * (t - 0.4) / 0.3;
                x[1] = (x[0] + 10.0) / 3.0;
            } else {
                double phi = phi0 + (HW_PI - phi0) * (t - 0.7) / 0.3;
                x[0] = 15.0 * cos(phi);
                x[1] = 15.0 * sin(phi);
            }
        } else if (p == 2) {
            x[0] = 7.0 / 18.0 + (1.0 - 7.0 / 18.0) * t;
            x[1] = fmax(0.0, 6.0 - 9.0 * x[0]);
        } else if (p == 3) {
            double th = t * HW_PI / 2, r = sqrt(1.0 + 0.1 * cos(16.0 * th));
            x[0] = r * sin(th);
            x[1] = r * cos(th);
        } else {
            int seg = (int)(t * 5.0 - 1e-12);
            double u = t * 5.0 - seg;
            const double x1[5][2] = {{5, 5}, {5, 5}, {4.056, 5}, {0, 0}, {0, 1}};
            x[0] = x1[seg][0] + (x1[seg][1] - x1[seg][0]) * u;
            x[2] = seg <= 1 ? 1.0 + 4.0 * u : (seg == 3 ? 1.0 + (1.0 + sqrt(3.0)) * u : 1.0);
            x[4] = seg == 0 ? 5.0 : 1.0;
            x[1] = seg <= 1 ? 1.0 : seg == 2 ? (x[0] - 2.0) / 3.0 : seg == 3 ? 2.0 : 2.0 - x[0];
        }
        hw_nsga2_bench_eval(&b, x, f + 2 * i, g);
        int bad = 0;
        for (int j = 0; j < b.prob.ncon; j++)
            bad |= g[j] < -1e-9;
        if (bad) { /* TNK: outside the second constraint; never elsewhere */
            f[2 * i] = HUGE_VAL;
            f[2 * i + 1] = HUGE_VAL;
        }
    }
    /* keep the non-dominated samples (the SRN arc is Pareto only until f2 stops falling) */
    int *rank = malloc(sizeof *rank * (size_t)k), n = 0;
    assert_non_null(rank);
    hw_nsga2_sort(k, 2, f, NULL, rank);
    for (int i = 0; i < k; i++)
        if (rank[i] == 1) {
            f[2 * n] = f[2 * i];
            f[2 * n + 1] = f[2 * i + 1];
            n++;
        }
    free(rank);
    return n;
}

/* Largest distance of the rank-1 points of pop to the sampled front, each objective divided by the
 * front's extent in it. */
static double worst_distance(const hw_nsga2_pop *pop, const double *tf, int k)
{
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL}, worst = 0.0;
    for (int i = 0; i < k; i++)
        for (int j = 0; j < 2; j++) {
            lo[j] = fmin(lo[j], tf[2 * i + j]);
            hi[j] = fmax(hi[j], tf[2 * i + j]);
        }
    for (int i = 0; i < pop->n; i++) {
        if (pop->rank[i] != 1)
            continue;
        double best = HUGE_VAL;
        for (int q = 0; q < k; q++) {
            double a = (pop->f[2 * i] - tf[2 * q]) / (hi[0] - lo[0]);
            double c = (pop->f[2 * i + 1] - tf[2 * q + 1]) / (hi[1] - lo[1]);
            best = fmin(best, a * a + c * c);
        }
        worst = fmax(worst, sqrt(best));
    }
    return worst;
}

/* Deb 2002's constrained problems (N = 100, 250 generations): every final individual feasible and the
 * first front on the known one.  OSY: NSGA-II reaches its f2 extreme (4) but mostly stops at
 * f1 = -258 (the x3 = 1 end of the first region; f1 = -274 needs x3 = 5, found by 1 seed in 5 at this
 * budget), so its coverage is checked to those points. */
static void test_constrained_problems(void **state)
{
    (void)state;
    enum { K = 4000 };
    double *tf = malloc(sizeof *tf * 2 * K);
    assert_non_null(tf);
    const char *names[5] = {"BNH", "SRN", "CONSTR", "TNK", "OSY"};
    for (int p = 0; p < 5; p++) {
        hw_nsga2_pop pop = run_bench(names[p], 100, 250, 1);
        double fmin0 = HUGE_VAL, fmin1 = HUGE_VAL, dev = 0.0;
        for (int i = 0; i < pop.n; i++) {
            assert_true(pop.cv[i] == 0.0);
            fmin0 = fmin(fmin0, pop.f[2 * i]);
            fmin1 = fmin(fmin1, pop.f[2 * i + 1]);
        }
        dev = worst_distance(&pop, tf, known_front(p, tf, K));
        printf("# %s: worst deviation from the known front %.3g, min f1 %.4g, min f2 %.4g\n", names[p], dev,
               fmin0, fmin1);
        /* 2 % of the front's extent: neighbours of 100 points are ~1 % apart, and a point off the
         * front by less than that spacing is not yet dominated by them */
        assert_true(dev < 0.02);
        if (p == 4) {
            assert_true(fmin0 < -255.0); /* -257.6 = -274 + 16.4 at x3 = 1 */
            assert_true(fmin1 < 4.5);    /* near 4 */
        }
        hw_nsga2_pop_deinit(&pop);
    }
    free(tf);
}

/* FNV-1a over the raw bytes of x, f, cv, crowd of the final population, from 1469598103934665603
 * (not FNV's offset basis: the golden hash was taken with it). */
static uint64_t pop_hash(const hw_nsga2_pop *p)
{
    uint64_t h = UINT64_C(1469598103934665603);
    h = hw_fnv1a(h, p->x, sizeof(double) * (size_t)(p->n * p->nvar));
    h = hw_fnv1a(h, p->f, sizeof(double) * (size_t)(p->n * p->nobj));
    h = hw_fnv1a(h, p->cv, sizeof(double) * (size_t)p->n);
    return hw_fnv1a(h, p->crowd, sizeof(double) * (size_t)p->n);
}

/* Golden hash of a short ZDT1 run: any change to the algorithm's arithmetic or draw order shows. */
static void test_golden_hash(void **state)
{
    (void)state;
    hw_nsga2_pop pop = run_bench("ZDT1", 20, 30, 12345);
    uint64_t h = pop_hash(&pop);
    printf("# ZDT1 N=20 G=30 seed 12345 population hash %016llx\n", (unsigned long long)h);
    assert_true(h == UINT64_C(0xcbbf6989dee9c36d));
    hw_nsga2_pop_deinit(&pop);
}

/* Bench problems against values at known points: ZDT1 at x = 0 except x1 = 0.25: (0.25, 0.5);
 * DTLZ2 M=3 with x_M = 0.5: on the unit sphere; DTLZ1 M=3 g=0: sum f = 0.5; ZDT4 g=1 at x_i = 0. */
static void test_bench_values(void **state)
{
    (void)state;
    hw_nsga2_bench b;
    double x[64] = {0}, f[8], g[8];
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    x[0] = 0.25;
    hw_nsga2_bench_eval(&b, x, f, g);
    assert_true(f[0] == 0.25 && fabs(f[1] - 0.5) < 1e-15);
    hw_nsga2_bench_init(&b, "ZDT4", 0, 0, NULL, 0);
    hw_nsga2_bench_eval(&b, x, f, g);
    assert_true(fabs(f[1] - 0.5) < 1e-12);
    hw_nsga2_bench_init(&b, "DTLZ2", 3, 0, NULL, 0);
    assert_int_equal(b.prob.nvar, 12);
    for (int j = 0; j < 12; j++)
        x[j] = j < 2 ? 0.3 + 0.2 * j : 0.5;
    hw_nsga2_bench_eval(&b, x, f, g);
    assert_true(fabs(f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - 1.0) < 1e-14);
    hw_nsga2_bench_init(&b, "DTLZ1", 3, 0, NULL, 0);
    assert_int_equal(b.prob.nvar, 7);
    hw_nsga2_bench_eval(&b, x, f, g);
    assert_true(fabs(f[0] + f[1] + f[2] - 0.5) < 1e-14);
    hw_nsga2_bench_init(&b, "DTLZ7", 2, 0, NULL, 0);
    for (int j = 0; j < 21; j++)
        x[j] = 0.0;
    hw_nsga2_bench_eval(&b, x, f, g);
    assert_true(f[0] == 0.0 && fabs(f[1] - 4.0) < 1e-14); /* g = 1, h = 2 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sbx_hand_values),
        cmocka_unit_test(test_sbx_symmetry_and_bounds),
        cmocka_unit_test(test_sbx_operator_script),
        cmocka_unit_test(test_pm_hand_values),
        cmocka_unit_test(test_pm_distribution),
        cmocka_unit_test(test_cdominates),
        cmocka_unit_test(test_tournament_script),
        cmocka_unit_test(test_sort_fast_equals_deb),
        cmocka_unit_test(test_crowding),
        cmocka_unit_test(test_hypervolume_exact),
        cmocka_unit_test(test_hypervolume_true_fronts),
        cmocka_unit_test(test_igd),
        cmocka_unit_test(test_igd_pruned),
        cmocka_unit_test(test_igd_staircase),
        cmocka_unit_test(test_front_load_errors),
        cmocka_unit_test(test_bad_config),
        cmocka_unit_test(test_single_objective),
        cmocka_unit_test(test_constrained_problems),
        cmocka_unit_test(test_golden_hash),
        cmocka_unit_test(test_bench_values),
    };
    return cmocka_run_group_tests_name("nsga2", tests, NULL, NULL);
}
