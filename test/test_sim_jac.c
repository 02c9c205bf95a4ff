/* The integrator's Newton matrices on the KLU path: the declared pattern and its column colouring
 * (core/sim_jac.c) against the dense solver with CVODE's own Jacobian, a wrong pattern, and the
 * static elimination (core/sim_elim.c) on random patterns (white box: through core/sim_internal.h)
 * and on the chain of test/util_sim.c; user Jacobian columns (a callback filling some columns, finite
 * differences the rest). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/sim_internal.h"
#include "test/util_sim.h"

static hw_sim *chain_sim_plain(hw_solver solver, int correct, int plain)
{
    hw_sim *sim = hwt_chain_sim(solver, correct, plain);
    assert_non_null(sim);
    return sim;
}

static hw_sim *chain_sim(hw_solver solver, int correct)
{
    return chain_sim_plain(solver, correct, 0);
}

/* ---- static elimination on random patterns --------------------------------------------------------- */

/* On 24 random n×n patterns (2..128) from `seed` with a dense core and sparse couplings, and random
 * values without diagonal dominance, every factorisation the elimination accepts must solve with a
 * normwise backward error below 1e-8, a tiny static pivot with unit entries through it must be
 * refused, and at least one trial must use it.  Returns 0, HW_ERR_NUMERIC with the first failure in
 * err, or another negative status. */
static int check_elimination(int n, unsigned seed, char *err, size_t nerr)
{
    if (n < 2 || n > HW_ELIM_MAX_N)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "check_elimination: n = %d, expected 2..%d", n,
                         HW_ELIM_MAX_N);
    const size_t nn = (size_t)n * (size_t)n;
    unsigned char *P = malloc(nn);
    sunindextype *cp = malloc((size_t)(n + 1) * sizeof *cp), *rv = malloc(nn * sizeof *rv);
    double *a = malloc(nn * sizeof *a), *x = malloc((size_t)n * sizeof *x), *b = malloc((size_t)n * sizeof *b),
           *r = malloc((size_t)n * sizeof *r);
    int st = 0, used = 0, refused = 0;
    hw_sim_elim e;
    memset(&e, 0, sizeof e);
    if (!P || !cp || !rv || !a || !x || !b || !r) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_elimination: out of memory");
        goto out;
    }
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 24 && st == 0; trial++) {
        /* a pattern like a model's: a dense core of c variables (c = 1..8), every entry else with
         * probability 1/4 (n < 8) or 2/n (about two couplings per row), plus the diagonal */
        int c = 1 + (int)(hwt_lcg(&s) % 8u);
        if (c > n)
            c = n;
        unsigned odds = n < 8 ? 4u : (unsigned)n / 2u;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                P[(size_t)j * n + i] = (unsigned char)(i == j || (i < c && j < c) || hwt_lcg(&s) % odds == 0);
        long nnz = 0;
        for (int j = 0; j < n; j++) {
            cp[j] = nnz;
            for (int i = 0; i < n; i++)
                if (P[(size_t)j * n + i]) {
                    rv[nnz] = i;
                    /* values in [-1, 1], no diagonal dominance (the core needs its pivoting), the
                     * diagonal kept away from 0 so that most static pivots pass */
                    double v = (double)hwt_lcg(&s) / 8388608.0 - 1.0;
                    a[nnz++] = i == j ? (v < 0 ? v - 0.5 : v + 0.5) : v;
                }
        }
        cp[n] = nnz;
        int bl = hw_sim_elim_build(&e, n, cp, rv);
        if (bl < 0) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_elimination: out of memory");
            break;
        }
        if (bl == 0)
            continue;
        if (hw_sim_elim_factor(&e, a) != 0) {
            refused++;
        } else {
            used++;
            for (int i = 0; i < n; i++)
                b[i] = x[i] = (double)hwt_lcg(&s) / 8388608.0 - 1.0;
            hw_sim_elim_solve(&e, x);
            /* normwise backward error |b − A·x| / (|A|·|x| + |b|) (max norms); LU with growth
             * bounded by HW_ELIM_GROWTH keeps it near n·uround·growth; 1e-8 is ~4·that bound at
             * n = 128 and growth 1e6, and 10^7 times what a wrong factor gives (order 1) */
            double an = 0.0, xn = 0.0, bn = 0.0, rn = 0.0;
            for (int i = 0; i < n; i++)
                r[i] = b[i];
            for (int j = 0; j < n; j++) {
                double cs = 0.0;
                for (sunindextype p = cp[j]; p < cp[j + 1]; p++) {
                    r[rv[p]] -= a[p] * x[j];
                    cs += fabs(a[p]);
                }
                an = fmax(an, cs); /* the 1-norm bounds the max norm within a factor n: fine here */
                xn = fmax(xn, fabs(x[j]));
                bn = fmax(bn, fabs(b[j]));
            }
            for (int i = 0; i < n; i++)
                rn = fmax(rn, fabs(r[i]));
            if (!(rn <= 1e-8 * (an * xn + bn)))
                st = hw_errorf(err, nerr, HW_ERR_NUMERIC,
                               "check_elimination: trial %d (n %d, %d eliminated, core %d): backward "
                               "error %.3g", trial, n, e.m, e.k, rn / (an * xn + bn));
        }
        /* a tiny static pivot with updates through it must be refused (KLU takes that set-up) */
        for (int jj = 0; jj < e.m && st == 0; jj++)
            if (e.lptr[jj + 1] > e.lptr[jj] && e.uptr[jj + 1] > e.uptr[jj]) {
                double keep = a[e.dpos[jj]];
                a[e.dpos[jj]] = 1e-13;
                a[e.lpos[e.lptr[jj]]] = 1.0;
                a[e.upos[e.uptr[jj]]] = 1.0;
                if (hw_sim_elim_factor(&e, a) == 0)
                    st = hw_errorf(err, nerr, HW_ERR_NUMERIC,
                                   "check_elimination: trial %d: a pivot of 1e-13 with unit entries "
                                   "through it was accepted", trial);
                a[e.dpos[jj]] = keep;
                break;
            }
        hw_sim_elim_free(&e);
    }
    if (st == 0 && used == 0)
        st = hw_errorf(err, nerr, HW_ERR_NUMERIC,
                       "check_elimination: no trial used the static elimination (%d refused)", refused);
out:
    hw_sim_elim_free(&e);
    free(P);
    free(cp);
    free(rv);
    free(a);
    free(x);
    free(b);
    free(r);
    return st;
}

/* ---- the KLU path on the chain ------------------------------------------------------------------- */

static void test_klu_and_dense_agree(void **state)
{
    (void)state;
    hw_sim *sk = chain_sim(HW_SOLVER_KLU, 1), *sd = chain_sim(HW_SOLVER_DENSE, 1);
    assert_int_equal(hw_sim_run(sk, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sd, 5.0), HW_SIM_REACHED_END);
    const double *yk = hw_sim_state(sk), *yd = hw_sim_state(sd);
    double diff = 0.0;
    for (int i = 0; i < 2 * HWT_CHAIN; i++)
        diff = fmax(diff, fabs(yk[i] - yd[i]));
    hw_sim_stats a, b;
    hw_sim_get_stats(sk, &a);
    hw_sim_get_stats(sd, &b);
    print_message("chain: KLU steps %ld nli %ld jac %ld colours %d; dense steps %ld nli %ld jac %ld; "
                  "max |diff| %.3g\n", a.steps, a.lin_solves, a.jac_evals, a.jac_colors, b.steps, b.lin_solves,
                  b.jac_evals, diff);
    /* Both runs keep their local errors below rtol·|y| + atol ≈ 1e-9 per step; the Jacobian only
     * steers Newton, so the two solutions differ by at most the sum of their global errors.  1e-6
     * (1 % of the 0.1 m amplitude would be 1e-3) allows ~100 steps' accumulation. */
    assert_true(diff < 1e-6);
    /* the coloured Jacobian costs one RHS call per colour: a tridiagonal-block chain needs a handful
     * of colours, not 2·HWT_CHAIN */
    assert_true(a.jac_colors >= 3 && a.jac_colors <= 10);
    assert_int_equal(a.rhs_evals_jac, a.jac_evals * a.jac_colors);
    assert_true(b.rhs_evals_jac == b.jac_evals * 2 * HWT_CHAIN);
    /* An equally good Jacobian gives Newton the same work: iterations per step within 25 %. */
    double ik = (double)a.lin_solves / (double)a.steps, id = (double)b.lin_solves / (double)b.steps;
    assert_true(fabs(ik / id - 1.0) < 0.25);
    /* The declared pattern is complete: no entry outside it. */
    assert_int_equal(hw_sim_check_pattern(sk, 0.0, hw_sim_state(sk), 1e-6, NULL, NULL), 0);
    hw_sim_destroy(&sk);
    hw_sim_destroy(&sd);
}

/* The KLU path's static elimination (core/sim_elim.c) against dense LU residuals on random
 * patterns (check_elimination: backward error < 1e-8, a tiny pivot refused), and on the
 * chain against plain KLU and the dense solver: the same Newton systems solved in another pivot
 * order, so the runs agree to their integration error, not bit for bit. */
static void test_static_elimination(void **state)
{
    (void)state;
    char err[256] = "";
    const int sizes[] = {2, 3, 9, 48, 128};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int st = check_elimination(sizes[k], 777u + (unsigned)k, err, sizeof err);
        if (st != 0)
            fail_msg("n = %d: %s", sizes[k], err);
    }
    err[0] = '\0';
    assert_int_equal(check_elimination(1, 1u, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 1"));

    hw_sim *se = chain_sim_plain(HW_SOLVER_KLU, 1, 0), *sp = chain_sim_plain(HW_SOLVER_KLU, 1, 1),
           *sd = chain_sim_plain(HW_SOLVER_DENSE, 1, 0);
    assert_int_equal(hw_sim_run(se, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sp, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sd, 5.0), HW_SIM_REACHED_END);
    hw_sim_stats a, b;
    hw_sim_get_stats(se, &a);
    hw_sim_get_stats(sp, &b);
    print_message("chain: static elimination %d + core %d, %ld fallbacks, %ld steps, %ld Newton; plain KLU "
                  "%ld steps, %ld Newton\n", a.lin_peeled, a.lin_core, a.lin_fallbacks, a.steps, a.lin_solves,
                  b.steps, b.lin_solves);
    /* x_i' = v_i and a tridiagonal v block: everything but a 1-variable core eliminates without
     * fill, and with pivots 1 + O(γ) no set-up needs KLU */
    assert_int_equal(a.lin_peeled + a.lin_core, 2 * HWT_CHAIN);
    assert_true(a.lin_core >= 1 && a.lin_core <= 2);
    assert_int_equal(a.lin_fallbacks, 0);
    assert_int_equal(b.lin_peeled, 0);
    assert_int_equal(b.lin_core, 0);
    /* same accuracy: as in test_klu_and_dense_agree, both keep local errors ~1e-9 */
    const double *ye = hw_sim_state(se), *yp = hw_sim_state(sp), *yd = hw_sim_state(sd);
    double dp = 0.0, dd = 0.0;
    for (int i = 0; i < 2 * HWT_CHAIN; i++) {
        dp = fmax(dp, fabs(ye[i] - yp[i]));
        dd = fmax(dd, fabs(ye[i] - yd[i]));
    }
    assert_true(dp < 1e-6 && dd < 1e-6);
    /* the same Newton matrices: the same Newton work within rounding-level path differences */
    assert_true(labs(a.steps - b.steps) <= b.steps / 20);
    assert_true(labs(a.lin_solves - b.lin_solves) <= b.lin_solves / 10);
    hw_sim_destroy(&se);
    hw_sim_destroy(&sp);
    hw_sim_destroy(&sd);
}

static void test_wrong_pattern_is_detectable(void **state)
{
    (void)state;
    hw_sim *sw = chain_sim(HW_SOLVER_KLU, 0), *sk = chain_sim(HW_SOLVER_KLU, 1);
    int row = -1, col = -1;
    /* 2 couplings (x and v) to each neighbour missing: 4·(HWT_CHAIN − 1) entries */
    assert_int_equal(hw_sim_check_pattern(sw, 0.0, hw_sim_state(sw), 1e-6, &row, &col), 4 * (HWT_CHAIN - 1));
    assert_true(row >= HWT_CHAIN && col >= 0);
    /* Running with it still converges (Newton with a poor Jacobian), but needs visibly more Newton
     * iterations per step than with the true pattern. */
    assert_int_equal(hw_sim_run(sw, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sk, 5.0), HW_SIM_REACHED_END);
    hw_sim_stats w, k;
    hw_sim_get_stats(sw, &w);
    hw_sim_get_stats(sk, &k);
    print_message("wrong pattern: steps %ld nli %ld ncf %ld jac %ld; right: steps %ld nli %ld ncf %ld jac %ld\n",
                  w.steps, w.lin_solves, w.conv_fails, w.jac_evals, k.steps, k.lin_solves, k.conv_fails,
                  k.jac_evals);
    assert_true(w.lin_solves + w.conv_fails + w.jac_evals > k.lin_solves + k.conv_fails + k.jac_evals);
    /* ... and since the Jacobian only steers Newton, the answer is still right (same bound as the
     * KLU/dense comparison) */
    double diff = 0.0;
    for (int i = 0; i < 2 * HWT_CHAIN; i++)
        diff = fmax(diff, fabs(hw_sim_state(sw)[i] - hw_sim_state(sk)[i]));
    assert_true(diff < 1e-6);
    hw_sim_destroy(&sw);
    hw_sim_destroy(&sk);
}

/* ---- user Jacobian columns ------------------------------------------------------------------------ */

/* ẏ = A y + sin(t)·(y_0² on row 1): a 6-variable system whose columns 2..4 a callback fills exactly
 * (A's entries), the others staying finite differences. */
#define UJ_N 6
static const double UJ_A[UJ_N][UJ_N] = {
    {-2.0, 1.0, 0.0, 0.0, 0.0, 0.0},  {0.5, -3.0, 0.2, 0.0, 0.0, 0.0}, {0.0, 0.0, -40.0, 3.0, 0.0, 0.0},
    {0.0, 0.0, 1.0, -50.0, 2.0, 0.0}, {0.0, 0.0, 0.0, 4.0, -60.0, 0.0}, {1.0, 0.0, 0.0, 0.0, 0.5, -1.0}};

static int uj_rhs(double t, const double *y, double *f, void *user)
{
    (void)user;
    for (int i = 0; i < UJ_N; i++) {
        f[i] = 0.0;
        for (int j = 0; j < UJ_N; j++)
            f[i] += UJ_A[i][j] * y[j];
    }
    f[1] += sin(t) * y[0] * y[0];
    return 0;
}

static int uj_jac(double t, const double *y, const double *f, hw_sim_jac *J, void *user)
{
    (void)t, (void)y, (void)f;
    int *calls = user;
    (*calls)++;
    for (int j = 2; j <= 4; j++)
        for (int i = 0; i < UJ_N; i++)
            if (UJ_A[i][j] != 0.0) {
                double *e = hw_sim_jac_entry(J, i, j);
                if (e == NULL)
                    return -1;
                *e = UJ_A[i][j];
            }
    /* outside the pattern, or a finite-difference column: no storage */
    if (hw_sim_jac_entry(J, 0, 4) != NULL || hw_sim_jac_entry(J, 1, 0) != NULL ||
        hw_sim_jac_entry(J, 7, 2) != NULL)
        return -1;
    return 0;
}

static hw_sim *uj_sim(int user, int *calls)
{
    hw_sim_config cfg = hw_sim_default_config();
    cfg.rtol = 1e-8;
    cfg.atol = 1e-10;
    char err[256];
    hw_sim *sim = hw_sim_create(&cfg, uj_rhs, NULL, err, sizeof err);
    assert_non_null(sim);
    assert_int_equal(hw_sim_add_part(sim, "y", UJ_N), 0);
    for (int i = 0; i < UJ_N; i++)
        for (int j = 0; j < UJ_N; j++)
            if (UJ_A[i][j] != 0.0 || (i == 1 && j == 0))
                assert_int_equal(hw_sim_depends(sim, i, 1, j, 1), 0);
    if (user) {
        assert_int_equal(hw_sim_set_jacobian(sim, uj_jac, calls), 0);
        assert_int_equal(hw_sim_jac_columns(sim, 2, 2), 0);
        assert_int_equal(hw_sim_jac_columns(sim, 4, 1), 0);
        assert_true(hw_sim_jac_columns(sim, 5, 2) < 0); /* past the end */
    }
    const double y0[UJ_N] = {1.0, 0.5, -1.0, 2.0, 0.3, -0.2};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    return sim;
}

/* The callback's columns replace those finite differences (fewer colours), the diagnostic Jacobian
 * holds its exact values, and the solution equals the finite-difference run's to the tolerance. */
static void test_user_jacobian_columns(void **state)
{
    (void)state;
    int calls = 0;
    hw_sim *fd = uj_sim(0, NULL), *us = uj_sim(1, &calls);
    double Jf[UJ_N * UJ_N], Ju[UJ_N * UJ_N];
    const double *y = hw_sim_state(us);
    assert_int_equal(hw_sim_jacobian(us, 0.3, y, 0, Jf), 0);
    assert_int_equal(hw_sim_jacobian(us, 0.3, y, 1, Ju), 0);
    for (int i = 0; i < UJ_N; i++)
        for (int j = 0; j < UJ_N; j++) {
            double e = Ju[i * UJ_N + j];
            if (j >= 2 && j <= 4)
                assert_true(e == UJ_A[i][j]);
            else
                assert_true(e == Jf[i * UJ_N + j]);
            /* Richardson-extrapolated central differences of a polynomial of degree ≤ 2: exact to
             * rounding */
            double exact = UJ_A[i][j] + (i == 1 && j == 0 ? 2.0 * sin(0.3) * y[0] : 0.0);
            assert_true(fabs(Jf[i * UJ_N + j] - exact) <= 1e-8);
        }
    assert_int_equal(calls, 1); /* the diagnostic's */
    calls = 0;
    assert_int_equal(hw_sim_run(fd, 2.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(us, 2.0), HW_SIM_REACHED_END);
    hw_sim_stats sf, su;
    hw_sim_get_stats(fd, &sf);
    hw_sim_get_stats(us, &su);
    assert_true(su.jac_colors < sf.jac_colors);
    assert_true(calls == su.jac_evals && calls > 0);
    for (int i = 0; i < UJ_N; i++)
        assert_true(fabs(hw_sim_state(us)[i] - hw_sim_state(fd)[i]) <= 1e-6 * (fabs(hw_sim_state(fd)[i]) + 1e-3));
    hw_sim_destroy(&fd);
    hw_sim_destroy(&us);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_klu_and_dense_agree),
        cmocka_unit_test(test_static_elimination),
        cmocka_unit_test(test_wrong_pattern_is_detectable),
        cmocka_unit_test(test_user_jacobian_columns),
    };
    return cmocka_run_group_tests_name("sim_jac", tests, NULL, NULL);
}
