/* hillwalk — the integrator's dense path: LU and matrix operations built with the project's flags.
 *
 * The dense solver stays SUNDIALS' algorithm on CVODE's own DQ Jacobian (the independent check of
 * the coloured Jacobian and the KLU path), but the packaged denseGETRF/GETRS and the dense
 * SUNMatrix operations are -O0 code (a 48×48 LU: ~64 µs there, ~13 µs at -O2).  The set-up and
 * solve of the SUNLinSol_Dense object and the zero / copy / scale-add-identity / clone operations
 * of the matrix are replaced by the same algorithms in the same operation order (column-oriented
 * LU with partial pivoting: first largest |a_ik| as pivot, row interchange over all columns,
 * multipliers by one reciprocal, column updates skipped where a_kj = 0; the solve permutes b
 * first), so the results are bit-identical (test/test_sim_kernels.c compares them with the
 * library's).  Reached only through the ops tables that hw_sim_dense_install fills. */
#include "core/sim_internal.h"

#include <math.h>

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
static sunindextype dn_getrf(double **a, sunindextype m, sunindextype n, sunindextype *p)
{
    for (sunindextype k = 0; k < n; k++) {
        double *ck = a[k];
        sunindextype l = k;
        for (sunindextype i = k + 1; i < m; i++)
            if (fabs(ck[i]) > fabs(ck[l]))
                l = i;
        p[k] = l;
        if (ck[l] == 0.0)
            return k + 1;
        if (l != k)
            for (sunindextype j = 0; j < n; j++) {
                double tmp = a[j][l];
                a[j][l] = a[j][k];
                a[j][k] = tmp;
            }
        double mult = 1.0 / ck[k];
        for (sunindextype i = k + 1; i < m; i++)
            ck[i] *= mult;
        for (sunindextype j = k + 1; j < n; j++) {
            double *cj = a[j], akj = cj[k];
            if (akj != 0.0)
                for (sunindextype i = k + 1; i < m; i++)
                    cj[i] -= akj * ck[i];
        }
    }
    return 0;
}

static void dn_getrs(double **a, sunindextype n, const sunindextype *p, double *b)
{
    for (sunindextype k = 0; k < n; k++)
        if (p[k] != k) {
            double tmp = b[k];
            b[k] = b[p[k]];
            b[p[k]] = tmp;
        }
    for (sunindextype k = 0; k < n - 1; k++) {
        const double *ck = a[k];
        for (sunindextype i = k + 1; i < n; i++)
            b[i] -= ck[i] * b[k];
    }
    for (sunindextype k = n - 1; k > 0; k--) {
        const double *ck = a[k];
        b[k] /= ck[k];
        for (sunindextype i = 0; i < k; i++)
            b[i] -= ck[i] * b[k];
    }
    b[0] /= a[0][0];
}

static int dm_zero(SUNMatrix A)
{
    double *d = SM_DATA_D(A);
    const sunindextype nd = SM_LDATA_D(A);
    for (sunindextype i = 0; i < nd; i++)
        d[i] = 0.0;
    return SUNMAT_SUCCESS;
}

static int dm_copy(SUNMatrix A, SUNMatrix B)
{
    if (SUNMatGetID(B) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B))
        return SUNMAT_ILL_INPUT;
    const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
    for (sunindextype j = 0; j < n; j++) {
        const double *s = SM_COLUMN_D(A, j);
        double *d = SM_COLUMN_D(B, j);
        for (sunindextype i = 0; i < m; i++)
            d[i] = s[i];
    }
    return SUNMAT_SUCCESS;
}

static int dm_scaleaddi(realtype c, SUNMatrix A)
{
    const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
    for (sunindextype j = 0; j < n; j++) {
        double *cj = SM_COLUMN_D(A, j);
        for (sunindextype i = 0; i < m; i++)
            cj[i] *= c;
        if (j < m)
            cj[j] += 1.0;
    }
    return SUNMAT_SUCCESS;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

static void dm_install(SUNMatrix A);

static SUNMatrix dm_clone(SUNMatrix A)
{
    SUNMatrix B = SUNMatClone_Dense(A);
    if (B)
        dm_install(B);
    return B;
}

static void dm_install(SUNMatrix A)
{
    A->ops->zero = dm_zero;
    A->ops->copy = dm_copy;
    A->ops->scaleaddi = dm_scaleaddi;
    A->ops->clone = dm_clone;
}

static int dn_setup(SUNLinearSolver S, SUNMatrix A)
{
    SUNLinearSolverContent_Dense c = S->content;
    if (A == NULL || c == NULL || c->pivots == NULL)
        return SUNLS_MEM_NULL;
    c->last_flag = dn_getrf(SM_COLS_D(A), SM_ROWS_D(A), SM_COLUMNS_D(A), c->pivots);
    return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int dn_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    (void)tol;
    SUNLinearSolverContent_Dense c = S->content;
    if (A == NULL || c == NULL || x == NULL || b == NULL)
        return SUNLS_MEM_NULL;
    N_VScale(1.0, b, x);
    dn_getrs(SM_COLS_D(A), SM_ROWS_D(A), c->pivots, NV_DATA_S(x));
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

void hw_sim_dense_install(SUNLinearSolver LS, SUNMatrix A)
{
    dm_install(A);
    LS->ops->setup = dn_setup;
    LS->ops->solve = dn_solve;
}
