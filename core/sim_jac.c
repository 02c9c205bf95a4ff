/* hillwalk — the integrator's Jacobian for the KLU path: pattern, colouring, finite differences.
 *
 * - Pattern = union of the declared hw_sim_depends blocks + the diagonal (CSC), fixed for the run.
 *   Columns are coloured once at build (greedy, in column order, on the column-intersection graph:
 *   two columns conflict if they share a row).  One RHS call per colour.  The increment of column j
 *   is CVODE's own dense difference-quotient increment (cvLsDenseDQJac):
 *       inc_j = max(sqrt(uround)·|y_j|, minInc / ewt_j),
 *       minInc = 1000·|h|·uround·N·‖f(t, y)‖_wrms  (1 if ‖f‖ = 0),
 *   with ewt the error weights 1/(rtol·|y_j| + atol_j) and h the current step; the increment is
 *   recomputed as (y_j + inc_j) − y_j so that it is exactly representable.
 * - The dense solver does not come here: it keeps CVODE's internal DQ Jacobian, so comparing KLU and
 *   dense also checks this coloured Jacobian against an independent implementation.
 * - Columns a module fills itself (hw_sim_set_jacobian, hw_sim_jac_columns) get no colour: the
 *   callback writes them first, the coloured differences then fill the rest.
 * - hw_sim_check_pattern (public) tests a declared pattern against a full finite-difference
 *   Jacobian: it reads the same blocks, so it lives with the code that builds the pattern. */
#include "core/sim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* Pattern (CSC, diagonal included) and its greedy column colouring. */
int hw_sim_jac_build(hw_sim *sim)
{
    const int n = sim->n;
    unsigned char *P = calloc((size_t)n * (size_t)n, 1); /* P[j*n + i]: entry (i, j) */
    if (P == NULL)
        return HW_ERR_NOMEM;
    int dense = sim->dense_pattern || sim->nblocks == 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            P[(size_t)j * n + i] = (unsigned char)(dense || i == j);
    for (int b = 0; b < sim->nblocks && !dense; b++) {
        const hw_sim_block *B = &sim->blocks[b];
        for (int j = B->c0; j < B->c0 + B->nc; j++)
            for (int i = B->r0; i < B->r0 + B->nr; i++)
                P[(size_t)j * n + i] = 1;
    }
    long nnz = 0;
    for (size_t k = 0; k < (size_t)n * n; k++)
        nnz += P[k];
    sim->nnz = nnz;
    sim->colptr = malloc((size_t)(n + 1) * sizeof *sim->colptr);
    sim->rowval = malloc((size_t)nnz * sizeof *sim->rowval);
    int *rowptr = calloc((size_t)n + 1, sizeof *rowptr), *rowcol = malloc((size_t)nnz * sizeof *rowcol);
    int *color = malloc((size_t)n * sizeof *color), *stamp = malloc((size_t)n * sizeof *stamp);
    sim->color_ptr = calloc((size_t)n + 1, sizeof *sim->color_ptr);
    sim->color_cols = malloc((size_t)n * sizeof *sim->color_cols);
    sim->inc = calloc((size_t)n, sizeof *sim->inc);
    sim->jval = calloc((size_t)nnz, sizeof *sim->jval);
    sim->diagpos = malloc((size_t)n * sizeof *sim->diagpos);
    sim->ucol = calloc((size_t)n, 1);
    int st = 0;
    if (!sim->colptr || !sim->rowval || !rowptr || !rowcol || !color || !stamp || !sim->color_ptr ||
        !sim->color_cols || !sim->inc || !sim->jval || !sim->diagpos || !sim->ucol) {
        st = HW_ERR_NOMEM;
        goto out;
    }
    sim->nucols = 0;
    for (int b = 0; b < sim->njcols && sim->jac_fn != NULL; b++)
        for (int j = sim->jcols[b].i0; j < sim->jcols[b].i0 + sim->jcols[b].n; j++)
            if (!sim->ucol[j]) {
                sim->ucol[j] = 1;
                sim->nucols++;
            }
    long p = 0;
    for (int j = 0; j < n; j++) {
        sim->colptr[j] = p;
        for (int i = 0; i < n; i++)
            if (P[(size_t)j * n + i]) {
                if (i == j)
                    sim->diagpos[j] = p;
                sim->rowval[p++] = i;
                rowptr[i + 1]++;
            }
    }
    sim->colptr[n] = p;
    for (int i = 0; i < n; i++)
        rowptr[i + 1] += rowptr[i];
    {
        int *fill = stamp; /* reuse as a fill counter */
        for (int i = 0; i < n; i++)
            fill[i] = rowptr[i];
        for (int j = 0; j < n; j++)
            for (sunindextype q = sim->colptr[j]; q < sim->colptr[j + 1]; q++)
                rowcol[fill[sim->rowval[q]]++] = j;
    }
    /* Greedy colouring: column j takes the smallest colour not used by a column sharing a row. */
    for (int j = 0; j < n; j++) {
        color[j] = -1;
        stamp[j] = -1;
    }
    int ncol = 0;
    for (int j = 0; j < n; j++) {
        if (sim->ucol[j])
            continue; /* filled by the user's callback: no colour */
        for (sunindextype q = sim->colptr[j]; q < sim->colptr[j + 1]; q++) {
            int i = (int)sim->rowval[q];
            for (int r = rowptr[i]; r < rowptr[i + 1]; r++)
                if (color[rowcol[r]] >= 0)
                    stamp[color[rowcol[r]]] = j;
        }
        int c = 0;
        while (stamp[c] == j)
            c++;
        color[j] = c;
        if (c + 1 > ncol)
            ncol = c + 1;
    }
    sim->ncolors = ncol;
    for (int j = 0; j < n; j++)
        if (color[j] >= 0)
            sim->color_ptr[color[j] + 1]++;
    for (int c = 0; c < ncol; c++)
        sim->color_ptr[c + 1] += sim->color_ptr[c];
    for (int c = 0; c < ncol; c++)
        stamp[c] = sim->color_ptr[c];
    for (int j = 0; j < n; j++)
        if (color[j] >= 0)
            sim->color_cols[stamp[color[j]]++] = j;
out:
    free(P);
    free(rowptr);
    free(rowcol);
    free(color);
    free(stamp);
    return st;
}

long hw_sim_jac_index(const hw_sim *sim, int row, int col)
{
    if (sim == NULL || sim->ucol == NULL || col < 0 || col >= sim->n || row < 0 || row >= sim->n ||
        !sim->ucol[col])
        return -1;
    sunindextype lo = sim->colptr[col], hi = sim->colptr[col + 1]; /* rows ascending */
    while (lo < hi) {
        sunindextype mid = lo + (hi - lo) / 2;
        if (sim->rowval[mid] < row)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < sim->colptr[col + 1] && sim->rowval[lo] == row ? (long)lo : -1;
}

double *hw_sim_jac_values(hw_sim_jac *J)
{
    return J ? J->val : NULL;
}

double *hw_sim_jac_entry(hw_sim_jac *J, int row, int col)
{
    long p = J ? hw_sim_jac_index(J->sim, row, col) : -1;
    return p >= 0 ? &J->val[p] : NULL;
}

/* The callback's columns of a[nnz] at (t, y), f0 = f(t, y): zeroed, then filled. */
static int user_columns(hw_sim *sim, double t, const double *y, const double *f0, double *a)
{
    for (int j = 0; j < sim->n; j++)
        if (sim->ucol[j])
            for (sunindextype p = sim->colptr[j]; p < sim->colptr[j + 1]; p++)
                a[p] = 0.0;
    hw_sim_jac J = {sim, a};
    int r = sim->jac_fn(t, y, f0, &J, sim->jac_user);
    if (r != 0)
        snprintf(sim->cbmsg, sizeof sim->cbmsg, "Jacobian callback returned %d (%s) at t = %.17g", r,
                 r > 0 ? "recoverable" : "fatal", t);
    return r == 0 ? 0 : r > 0 ? 1 : -1;
}

/* Coloured finite-difference Jacobian: the values of the declared pattern (CSC order of
 * sim->colptr / sim->rowval) into a[nnz] (file comment). */
static int fd_jac(hw_sim *sim, realtype t, N_Vector yv, N_Vector fy, double *a, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
    const int n = sim->n;
    hw_ticks tj = sim->cfg.profile ? hw_sim_ticks() : 0;
    double h = 0.0;
    if (CVodeGetErrWeights(sim->mem, t1) != CV_SUCCESS || CVodeGetCurrentStep(sim->mem, &h) != CV_SUCCESS)
        return -1;
    const double *ewt = NV_DATA_S(t1);
    const double *y = NV_DATA_S(yv), *f0 = NV_DATA_S(fy);
    double *yp = NV_DATA_S(t2), *fp = NV_DATA_S(t3);
    const double uround = SUN_UNIT_ROUNDOFF, srur = sqrt(uround);
    double fnorm = N_VWrmsNorm(fy, t1);
    double min_inc = fnorm != 0.0 ? 1000.0 * fabs(h) * uround * (double)n * fnorm : 1.0;
    const sunindextype *cp = sim->colptr, *rv = sim->rowval;
    memcpy(yp, y, (size_t)n * sizeof *yp);
    int ret = 0;
    if (sim->nucols > 0)
        ret = user_columns(sim, t, y, f0, a);
    for (int c = 0; c < sim->ncolors && ret == 0; c++) {
        for (int q = sim->color_ptr[c]; q < sim->color_ptr[c + 1]; q++) {
            int j = sim->color_cols[q];
            double inc = fmax(srur * fabs(y[j]), min_inc / ewt[j]);
            if (!(inc > 0.0) || !isfinite(inc))
                inc = srur; /* h = 0 and y_j = 0: fall back to an absolute increment */
            yp[j] = y[j] + inc;
            sim->inc[j] = yp[j] - y[j];
        }
        ret = hw_sim_cv_rhs(t, t2, t3, sim);
        sim->fd_rhs++;
        for (int q = sim->color_ptr[c]; q < sim->color_ptr[c + 1]; q++) {
            int j = sim->color_cols[q];
            for (sunindextype p = cp[j]; p < cp[j + 1]; p++)
                a[p] = (fp[rv[p]] - f0[rv[p]]) / sim->inc[j];
            yp[j] = y[j];
        }
    }
    if (sim->cfg.profile)
        sim->tk_jac += hw_sim_ticks() - tj;
    return ret;
}

/* The Newton matrix A = I − γJ for KLU (CVodeSetLinSysFn).  It replaces CVODE's own cvLsLinSys,
 * which keeps J in a second SUNMatrix and, per set-up, zeroes A, copies J into it (or A into the
 * saved J after a new evaluation) and scales it with SUNMatScaleAddI: four passes through the
 * unoptimised library.  Here J's values live in sim->jval (the pattern is fixed; A's structure is
 * written once at build) and A is written in one pass.  Same decisions (jok comes from CVODE's
 * heuristics; *jcur is set before the evaluation, as cvLsLinSys does, so a recoverable failure
 * counts the same) and the same numbers: SUNMatScaleAddI_Sparse on a pattern that holds the
 * diagonal computes c·a_ij off the diagonal and 1 + c·a_jj on it, with c = −γ. */
int hw_sim_jac_linsys(realtype t, N_Vector y, N_Vector fy, SUNMatrix A, booleantype jok, booleantype *jcur,
                      realtype gamma, void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
    hw_sim *sim = ud;
    if (!jok && sim->jac_kept && sim->jac_have) {
        jok = SUNTRUE; /* cfg.jac_keep: the first set-up after a re-initialisation (sim.h) */
    }
    sim->jac_kept = 0;
    if (!jok) {
        *jcur = SUNTRUE;
        sim->jac_have = 1;
        int r = fd_jac(sim, t, y, fy, sim->jval, t1, t2, t3);
        if (r != 0)
            return r;
    } else {
        *jcur = SUNFALSE;
    }
    double *a = SUNSparseMatrix_Data(A);
    const double *J = sim->jval, c = -gamma;
    const long nnz = sim->nnz;
    for (long p = 0; p < nnz; p++)
        a[p] = c * J[p];
    for (int j = 0; j < sim->n; j++)
        a[sim->diagpos[j]] = 1.0 + c * J[sim->diagpos[j]];
    return 0;
}

int hw_sim_check_pattern(hw_sim *sim, double t, const double *y, double thresh, int *row, int *col)
{
    if (sim == NULL || y == NULL || !sim->built || !(thresh >= 0.0))
        return HW_ERR_INVALID;
    const int n = sim->n;
    double *yp = malloc((size_t)n * sizeof *yp), *f0 = malloc((size_t)n * sizeof *f0),
           *f1 = malloc((size_t)n * sizeof *f1);
    unsigned char *in = calloc((size_t)n * (size_t)n, 1);
    int count = 0;
    if (!yp || !f0 || !f1 || !in) {
        count = HW_ERR_NOMEM;
        goto out;
    }
    int dense = sim->dense_pattern || sim->nblocks == 0;
    for (int i = 0; i < n; i++)
        in[(size_t)i * n + i] = 1;
    for (int b = 0; b < sim->nblocks; b++)
        for (int i = sim->blocks[b].r0; i < sim->blocks[b].r0 + sim->blocks[b].nr; i++)
            for (int j = sim->blocks[b].c0; j < sim->blocks[b].c0 + sim->blocks[b].nc; j++)
                in[(size_t)i * n + j] = 1;
    memcpy(yp, y, (size_t)n * sizeof *yp);
    if (sim->rhs(t, yp, f0, sim->user) != 0 || !hw_all_finite(f0, n)) {
        count = HW_ERR_SOLVER;
        goto out;
    }
    const double srur = sqrt(SUN_UNIT_ROUNDOFF);
    for (int j = 0; j < n && !dense; j++) {
        double inc = srur * fmax(fabs(y[j]), 1.0);
        yp[j] = y[j] + inc;
        inc = yp[j] - y[j];
        if (sim->rhs(t, yp, f1, sim->user) != 0 || !hw_all_finite(f1, n)) {
            count = HW_ERR_SOLVER;
            goto out;
        }
        yp[j] = y[j];
        for (int i = 0; i < n; i++) {
            double Jij = (f1[i] - f0[i]) / inc;
            if (!in[(size_t)i * n + j] && fabs(Jij) > thresh) {
                if (count == 0) {
                    if (row)
                        *row = i;
                    if (col)
                        *col = j;
                }
                count++;
            }
        }
    }
out:
    free(yp);
    free(f0);
    free(f1);
    free(in);
    return count;
}

int hw_sim_jacobian(hw_sim *sim, double t, const double *y, int user, double *Jd)
{
    if (sim == NULL || y == NULL || Jd == NULL || !sim->built || sim->colptr == NULL)
        return HW_ERR_INVALID;
    const int n = sim->n;
    double *yp = malloc((size_t)n * sizeof *yp), *f0 = malloc((size_t)n * sizeof *f0),
           *f1 = malloc((size_t)n * sizeof *f1), *f2 = malloc((size_t)n * sizeof *f2),
           *a = calloc((size_t)sim->nnz, sizeof *a);
    int st = 0;
    if (!yp || !f0 || !f1 || !f2 || !a) {
        st = HW_ERR_NOMEM;
        goto out;
    }
    memcpy(yp, y, (size_t)n * sizeof *yp);
    if (sim->rhs(t, yp, f0, sim->user) != 0) {
        st = HW_ERR_SOLVER;
        goto out;
    }
    if (user && sim->nucols > 0 && user_columns(sim, t, y, f0, a) != 0) {
        st = HW_ERR_SOLVER;
        goto out;
    }
    const double step = cbrt(SUN_UNIT_ROUNDOFF);
    for (int j = 0; j < n; j++) {
        if (user && sim->ucol[j])
            continue;
        for (int half = 0; half < 2; half++) {
            double inc = (half ? 0.5 : 1.0) * step * fmax(fabs(y[j]), 1.0);
            yp[j] = y[j] + inc;
            double up = yp[j] - y[j];
            int r1 = sim->rhs(t, yp, f1, sim->user);
            yp[j] = y[j] - inc;
            double dn = y[j] - yp[j];
            int r2 = sim->rhs(t, yp, f2, sim->user);
            yp[j] = y[j];
            if (r1 != 0 || r2 != 0) {
                st = HW_ERR_SOLVER;
                goto out;
            }
            /* Richardson: (4·D(h/2) − D(h))/3 cancels the h² term of the central difference D */
            for (sunindextype p = sim->colptr[j]; p < sim->colptr[j + 1]; p++) {
                double d = (f1[sim->rowval[p]] - f2[sim->rowval[p]]) / (up + dn);
                a[p] = half ? (4.0 * d - a[p]) / 3.0 : d;
            }
        }
    }
    for (size_t k = 0; k < (size_t)n * (size_t)n; k++)
        Jd[k] = 0.0;
    for (int j = 0; j < n; j++)
        for (sunindextype p = sim->colptr[j]; p < sim->colptr[j + 1]; p++)
            Jd[(size_t)sim->rowval[p] * n + j] = a[p];
out:
    free(yp);
    free(f0);
    free(f1);
    free(f2);
    free(a);
    return st;
}
