/* hillwalk — static elimination with a dense core: the KLU path's linear solver.
 *
 * The Newton matrix M = I − γJ of a state assembled from parts typically has many variables whose
 * elimination creates no fill: a variable whose row (or column) holds only its diagonal, a muscle
 * CE length coupled to a few joint coordinates, a coordinate q with q' = q̇.  Eliminating those
 * with their diagonal pivots in a fixed order leaves a small dense core (the walker: its joint
 * velocities), which is factored densely with partial pivoting.  Everything is found at build
 * time from the declared pattern: the order (greedy, cheapest no-fill candidate first, the way a
 * minimum-degree ordering picks), the positions each update writes, the core.  Static pivots are
 * safe when the elimination does not grow the entries (LU's backward error is bounded by
 * uround·|L|·|U|): a set-up is accepted if every pivot is finite and nonzero and every update
 * |l_ij·u_jk| stays below HW_ELIM_GROWTH·max|m| (backward error ≲ 1e-10 relative, far below
 * the Newton iteration's own tolerance); otherwise that set-up and its solves go to KLU on the
 * whole matrix.  (KLU's diagonal-preference test |m_jj| >= 0.001·max_i |m_ij| rejects a third of
 * the walker's set-ups: eliminating q with q' = q̇ has pivot 1 and multipliers −γ·∂q̈/∂q up to
 * ~1e4, but their updates γ²·∂q̈/∂q are small.)  This computes the same solution as KLU up to
 * rounding (a different pivot order), not bit for bit.
 *
 * A file of its own: the build-time ordering and the factor / solve are a self-contained sparse
 * direct method with its own test (test/test_sim_jac.c: random patterns against their residuals);
 * the driver sees one SUNLinearSolver (hw_sim_elim_solver) and three statistics. */
#include "core/sim_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

void hw_sim_elim_free(hw_sim_elim *e)
{
    if (e == NULL)
        return;
    free(e->peel);
    free(e->dpos);
    free(e->lptr);
    free(e->lpos);
    free(e->lrow);
    free(e->uptr);
    free(e->upos);
    free(e->ucol);
    free(e->uzptr);
    free(e->uzcol);
    free(e->lval);
    free(e->uzval);
    free(e->pval);
    free(e->tptr);
    free(e->tgt);
    free(e->core);
    free(e->cpos);
    free(e->F);
    free(e->C);
    free(e->perm);
    free(e->cgat);
    free(e->bord);
    free(e->z);
    memset(e, 0, sizeof *e);
}

/* The order: see the file comment. */
int hw_sim_elim_build(hw_sim_elim *e, int n, const sunindextype *colptr, const sunindextype *rowval)
{
    memset(e, 0, sizeof *e);
    if (n < 2 || n > HW_ELIM_MAX_N)
        return 0;
    const long nnz = (long)colptr[n];
    long *pos = malloc((size_t)n * (size_t)n * sizeof *pos); /* pos[i*n + j]: CSC position of (i, j), −1 */
    unsigned char *in = calloc((size_t)n, 1);                 /* 1: still in the remaining set */
    int *order = malloc((size_t)n * sizeof *order);
    if (!pos || !in || !order) {
        free(pos);
        free(in);
        free(order);
        return HW_ERR_NOMEM;
    }
    for (size_t q = 0; q < (size_t)n * (size_t)n; q++)
        pos[q] = -1;
    for (int j = 0; j < n; j++)
        for (sunindextype p = colptr[j]; p < colptr[j + 1]; p++)
            pos[(size_t)rowval[p] * n + j] = (long)p;
    for (int i = 0; i < n; i++)
        in[i] = 1;
    /* greedy: the remaining variable with the fewest updates |L|·|U| whose elimination fills
     * nothing (ties: the lowest index); stop when the remaining submatrix is dense or no
     * candidate is left.  Rows of column j from the CSC arrays, columns of row i from a CSR copy;
     * the count of remaining entries is kept up to date, so a step costs O(Σ_j |L_j|·|U_j|). */
    int *rp = calloc((size_t)n + 1, sizeof *rp), *ci = malloc((size_t)(nnz + 1) * sizeof *ci);
    if (!rp || !ci) {
        free(rp);
        free(ci);
        free(pos);
        free(in);
        free(order);
        return HW_ERR_NOMEM;
    }
    for (long p = 0; p < nnz; p++)
        rp[rowval[p] + 1]++;
    for (int i = 0; i < n; i++)
        rp[i + 1] += rp[i];
    for (int j = 0; j < n; j++) /* columns ascending within each row */
        for (sunindextype p = colptr[j]; p < colptr[j + 1]; p++)
            ci[rp[rowval[p]]++] = j;
    for (int i = n; i > 0; i--)
        rp[i] = rp[i - 1];
    rp[0] = 0;
    int m = 0, left = n;
    long ntgt = 0, nl = 0, nu = 0, rem = nnz; /* entries of the remaining submatrix */
    for (;;) {
        if (rem == (long)left * left)
            break;
        int best = -1;
        long best_cost = 0, best_l = 0, best_u = 0;
        for (int j = 0; j < n; j++) {
            if (!in[j])
                continue;
            long cl = 0, cu = 0;
            int fill = 0;
            for (sunindextype p = colptr[j]; p < colptr[j + 1]; p++)
                cl += in[rowval[p]] && rowval[p] != j;
            for (int p = rp[j]; p < rp[j + 1]; p++)
                cu += in[ci[p]] && ci[p] != j;
            if (best >= 0 && cl * cu >= best_cost)
                continue; /* cannot win: skip the fill test */
            for (sunindextype p = colptr[j]; p < colptr[j + 1] && !fill; p++) {
                int i = (int)rowval[p];
                if (!in[i] || i == j)
                    continue;
                for (int q = rp[j]; q < rp[j + 1] && !fill; q++)
                    if (in[ci[q]] && ci[q] != j && pos[(size_t)i * n + ci[q]] < 0)
                        fill = 1;
            }
            if (fill)
                continue;
            best = j;
            best_cost = cl * cu;
            best_l = cl;
            best_u = cu;
        }
        if (best < 0)
            break;
        order[m++] = best;
        in[best] = 0;
        left--;
        rem -= best_l + best_u + 1;
        ntgt += best_cost;
        nl += best_l;
        nu += best_u;
    }
    free(rp);
    free(ci);
    int ok = m >= 1 && left <= HW_ELIM_MAX_CORE;
    if (!ok) {
        free(pos);
        free(in);
        free(order);
        return 0;
    }
    e->n = n;
    e->m = m;
    e->k = left;
    e->nnz = nnz;
    e->peel = malloc((size_t)m * sizeof *e->peel);
    e->dpos = malloc((size_t)m * sizeof *e->dpos);
    e->lptr = malloc((size_t)(m + 1) * sizeof *e->lptr);
    e->uptr = malloc((size_t)(m + 1) * sizeof *e->uptr);
    e->tptr = malloc((size_t)(m + 1) * sizeof *e->tptr);
    e->lpos = malloc((size_t)(nl + 1) * sizeof *e->lpos);
    e->lrow = malloc((size_t)(nl + 1) * sizeof *e->lrow);
    e->upos = malloc((size_t)(nu + 1) * sizeof *e->upos);
    e->ucol = malloc((size_t)(nu + 1) * sizeof *e->ucol);
    e->uzptr = malloc((size_t)(m + 1) * sizeof *e->uzptr);
    e->uzcol = malloc((size_t)(nu + 1) * sizeof *e->uzcol);
    e->lval = malloc((size_t)(nl + 1) * sizeof *e->lval);
    e->uzval = malloc((size_t)(nu + 1) * sizeof *e->uzval);
    e->pval = malloc((size_t)m * sizeof *e->pval);
    e->tgt = malloc((size_t)(ntgt + 1) * sizeof *e->tgt);
    e->core = malloc((size_t)(left + 1) * sizeof *e->core);
    e->cpos = malloc((size_t)left * (size_t)left * sizeof *e->cpos + sizeof *e->cpos);
    e->F = malloc((size_t)nnz * sizeof *e->F);
    e->C = malloc((size_t)left * (size_t)left * sizeof *e->C + sizeof *e->C);
    e->perm = malloc((size_t)(left + 1) * sizeof *e->perm);
    e->cgat = malloc((size_t)(left + 1) * sizeof *e->cgat);
    e->bord = malloc((size_t)m * sizeof *e->bord);
    e->z = malloc((size_t)(left + 1) * sizeof *e->z);
    if (!e->peel || !e->dpos || !e->lptr || !e->uptr || !e->tptr || !e->lpos || !e->lrow || !e->upos ||
        !e->ucol || !e->uzptr || !e->uzcol || !e->tgt || !e->core || !e->cpos || !e->F || !e->C || !e->perm || !e->z ||
        !e->lval || !e->uzval || !e->pval || !e->cgat || !e->bord) {
        free(pos);
        free(in);
        free(order);
        hw_sim_elim_free(e);
        return HW_ERR_NOMEM;
    }
    /* replay the order to record the program */
    for (int i = 0; i < n; i++)
        in[i] = 1;
    int il = 0, iu = 0;
    long it = 0;
    for (int jj = 0; jj < m; jj++) {
        int j = order[jj];
        e->peel[jj] = j;
        e->dpos[jj] = pos[(size_t)j * n + j];
        e->lptr[jj] = il;
        e->uptr[jj] = iu;
        e->tptr[jj] = it;
        int l0 = il, u0 = iu;
        for (int i = 0; i < n; i++)
            if (in[i] && i != j && pos[(size_t)i * n + j] >= 0) {
                e->lpos[il] = pos[(size_t)i * n + j];
                e->lrow[il++] = i;
            }
        for (int c = 0; c < n; c++)
            if (in[c] && c != j && pos[(size_t)j * n + c] >= 0) {
                e->upos[iu] = pos[(size_t)j * n + c];
                e->ucol[iu++] = c;
            }
        for (int a = l0; a < il; a++)
            for (int b = u0; b < iu; b++)
                e->tgt[it++] = pos[(size_t)e->lrow[a] * n + e->ucol[b]];
        in[j] = 0;
    }
    e->lptr[m] = il;
    e->uptr[m] = iu;
    e->tptr[m] = it;
    int kk = 0;
    for (int i = 0; i < n; i++)
        if (in[i])
            e->core[kk++] = i;
    for (int s = 0; s < kk; s++)
        for (int r = 0; r < kk; r++)
            e->cpos[(size_t)s * kk + r] = pos[(size_t)e->core[r] * n + e->core[s]];
    free(pos);
    free(in);
    free(order);
    return 1;
}

int hw_sim_elim_factor(hw_sim_elim *e, const double *a)
{
    /* (comparisons, not fmax: GCC calls libm's fmax, 1.5 % of the walk) */
    double *F = e->F, *lv = e->lval, gmax = 0.0;
    /* amax = max |a_p| over the entries that are not NaN: the same in any order, so four partial
     * maxima (one chain of dependent comparisons was a sixth of this function) */
    double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
    long p4 = 0;
    for (; p4 + 4 <= e->nnz; p4 += 4) {
        const double v0 = fabs(a[p4]), v1 = fabs(a[p4 + 1]), v2 = fabs(a[p4 + 2]), v3 = fabs(a[p4 + 3]);
        F[p4] = a[p4];
        F[p4 + 1] = a[p4 + 1];
        F[p4 + 2] = a[p4 + 2];
        F[p4 + 3] = a[p4 + 3];
        m0 = v0 > m0 ? v0 : m0;
        m1 = v1 > m1 ? v1 : m1;
        m2 = v2 > m2 ? v2 : m2;
        m3 = v3 > m3 ? v3 : m3;
    }
    for (; p4 < e->nnz; p4++) {
        F[p4] = a[p4];
        m0 = fabs(a[p4]) > m0 ? fabs(a[p4]) : m0;
    }
    double amax = m0;
    amax = m1 > amax ? m1 : amax;
    amax = m2 > amax ? m2 : amax;
    amax = m3 > amax ? m3 : amax;
    for (int jj = 0; jj < e->m; jj++) {
        double piv = F[e->dpos[jj]];
        if (!(fabs(piv) > 0.0) || !isfinite(piv))
            return 1;
        e->pval[jj] = piv;
        const int l0 = e->lptr[jj], l1 = e->lptr[jj + 1], u0 = e->uptr[jj], nu = e->uptr[jj + 1] - u0;
        for (int p = l0; p < l1; p++) {
            double l = F[e->lpos[p]] / piv;
            if (!isfinite(l))
                return 1;
            lv[p] = l; /* (F at lpos is read no more: no later update targets a peeled column) */
        }
        /* each target (i, k) gets one update per pivot, so the order is free: by U entry, skipping
         * the entries that are 0 (a declared block of which only a diagonal is nonzero) */
        const long *tg = e->tgt + e->tptr[jj];
        for (int b = 0; b < nu; b++) {
            double u = F[e->upos[u0 + b]];
            if (u == 0.0)
                continue;
            for (int p = l0; p < l1; p++) {
                double lu = lv[p] * u;
                if (fabs(lu) > gmax)
                    gmax = fabs(lu); /* an inf sets it to inf; a NaN needs an inf before it */
                F[tg[(long)(p - l0) * nu + b]] -= lu;
            }
        }
    }
    if (!(gmax <= HW_ELIM_GROWTH * amax))
        return 1; /* too much growth (or a NaN): let KLU pivot */
    /* the solve's back substitution skips U entries that are exactly 0 (s − 0·x = s) */
    int nz = 0;
    for (int jj = 0; jj < e->m; jj++) {
        e->uzptr[jj] = nz;
        for (int b = e->uptr[jj]; b < e->uptr[jj + 1]; b++)
            if (F[e->upos[b]] != 0.0) {
                e->uzval[nz] = F[e->upos[b]]; /* final: no later update targets a peeled row */
                e->uzcol[nz++] = e->ucol[b];
            }
    }
    e->uzptr[e->m] = nz;
    /* a pivot with no nonzero U entry divides a value that is final after the forward sweep: the
     * solve does those divisions first, independent of (and overlapping) the core's chain */
    int np = 0;
    for (int jj = e->m - 1; jj >= 0; jj--)
        if (e->uzptr[jj + 1] == e->uzptr[jj])
            e->bord[np++] = jj;
    e->npure = np;
    for (int jj = e->m - 1; jj >= 0; jj--)
        if (e->uzptr[jj + 1] != e->uzptr[jj])
            e->bord[np++] = jj;
    /* dense core: gather, LU with partial pivoting (column-major, right-looking) */
    const int k = e->k;
    double *C = e->C;
    for (long q = 0; q < (long)k * k; q++)
        C[q] = e->cpos[q] >= 0 ? F[e->cpos[q]] : 0.0;
    for (int c = 0; c < k; c++) {
        int p = c;
        double best = fabs(C[(size_t)c * k + c]);
        for (int r = c + 1; r < k; r++)
            if (fabs(C[(size_t)c * k + r]) > best) {
                best = fabs(C[(size_t)c * k + r]);
                p = r;
            }
        if (!(best > 0.0) || !isfinite(best))
            return 1;
        e->perm[c] = p;
        if (p != c)
            for (int s = 0; s < k; s++) {
                double tmp = C[(size_t)s * k + c];
                C[(size_t)s * k + c] = C[(size_t)s * k + p];
                C[(size_t)s * k + p] = tmp;
            }
        double d = C[(size_t)c * k + c];
        for (int r = c + 1; r < k; r++)
            C[(size_t)c * k + r] /= d;
        for (int s = c + 1; s < k; s++) {
            double u = C[(size_t)s * k + c];
            if (u != 0.0)
                for (int r = c + 1; r < k; r++)
                    C[(size_t)s * k + r] -= C[(size_t)c * k + r] * u;
        }
    }
    /* the solve gathers z[r] = x[cgat[r]]: the core entries with all the interchanges applied */
    for (int r = 0; r < k; r++)
        e->cgat[r] = e->core[r];
    for (int c = 0; c < k; c++) {
        int p = e->perm[c], tmp = e->cgat[c];
        e->cgat[c] = e->cgat[p];
        e->cgat[p] = tmp;
    }
    return 0;
}

/* The operands are read from the contiguous copies (lval, uzval, pval) in the order they are used. */
void hw_sim_elim_solve(const hw_sim_elim *e, double *x)
{
    const int m = e->m, *peel = e->peel, *lptr = e->lptr, *lrow = e->lrow;
    const double *lv = e->lval;
    for (int jj = 0, p = 0; jj < m; jj++) {
        const int p1 = lptr[jj + 1];
        const double xj = x[peel[jj]];
        if (xj != 0.0) /* (not only a saving: x − l·0 would turn a −0 into +0) */
            for (int q = p; q < p1; q++)
                x[lrow[q]] -= lv[q] * xj;
        p = p1;
    }
    const double *pv = e->pval;
    const int *bord = e->bord;
    for (int b = 0; b < e->npure; b++) {
        const int jj = bord[b], j = peel[jj];
        x[j] = x[j] / pv[jj];
    }
    const int k = e->k, *cgat = e->cgat;
    const double *C = e->C;
    double *z = e->z;
    /* the interchanges swapped whole rows (L included): gather with all of them applied */
    for (int r = 0; r < k; r++)
        z[r] = x[cgat[r]];
    for (int c = 0; c < k; c++) {
        const double zc = z[c];
        const double *Cc = C + (size_t)c * k;
        for (int r = c + 1; r < k; r++)
            z[r] -= Cc[r] * zc;
    }
    for (int c = k - 1; c >= 0; c--) {
        const double *Cc = C + (size_t)c * k;
        const double zc = z[c] / Cc[c];
        z[c] = zc;
        for (int r = 0; r < c; r++)
            z[r] -= Cc[r] * zc;
    }
    const int *core = e->core;
    for (int r = 0; r < k; r++)
        x[core[r]] = z[r];
    const int *uzptr = e->uzptr, *uzcol = e->uzcol;
    const double *uv = e->uzval;
    for (int b = e->npure; b < m; b++) { /* descending: x of a later pivot is final when read */
        const int jj = bord[b], j = peel[jj];
        double s = x[j];
        for (int p = uzptr[jj]; p < uzptr[jj + 1]; p++)
            s -= uv[p] * x[uzcol[p]];
        x[j] = s / pv[jj];
    }
}

/* The SUNLinearSolver around hw_sim_elim, with KLU for the set-ups a static pivot refuses. */
typedef struct hw_sim_els {
    hw_sim_elim e;
    SUNLinearSolver klu;
    int use_klu;  /* the last set-up went to KLU */
    long fallbacks;
    sunindextype last_flag;
} hw_sim_els;

static SUNLinearSolver_Type els_gettype(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}
static SUNLinearSolver_ID els_getid(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}
static int els_initialize(SUNLinearSolver S)
{
    hw_sim_els *c = S->content;
    c->use_klu = 0;
    return SUNLinSolInitialize(c->klu);
}
static int els_setup(SUNLinearSolver S, SUNMatrix A)
{
    hw_sim_els *c = S->content;
    if (hw_sim_elim_factor(&c->e, SUNSparseMatrix_Data(A)) == 0) {
        c->use_klu = 0;
        c->last_flag = SUNLS_SUCCESS;
        return SUNLS_SUCCESS;
    }
    c->fallbacks++;
    c->use_klu = 1;
    int r = SUNLinSolSetup(c->klu, A);
    c->last_flag = SUNLinSolLastFlag(c->klu);
    return r;
}
static int els_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    hw_sim_els *c = S->content;
    if (c->use_klu)
        return SUNLinSolSolve(c->klu, A, x, b, tol);
    double *xd = NV_DATA_S(x);
    memcpy(xd, NV_DATA_S(b), (size_t)c->e.n * sizeof *xd);
    hw_sim_elim_solve(&c->e, xd);
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}
static sunindextype els_lastflag(SUNLinearSolver S)
{
    return ((hw_sim_els *)S->content)->last_flag;
}
static int els_free(SUNLinearSolver S)
{
    if (S == NULL)
        return 0;
    hw_sim_els *c = S->content;
    if (c) {
        hw_sim_elim_free(&c->e);
        if (c->klu)
            SUNLinSolFree(c->klu);
        free(c);
    }
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

SUNLinearSolver hw_sim_elim_solver(hw_sim *sim, SUNLinearSolver klu)
{
    hw_sim_els *c = calloc(1, sizeof *c);
    if (c == NULL) {
        SUNLinSolFree(klu);
        return NULL;
    }
    int r = hw_sim_elim_build(&c->e, sim->n, sim->colptr, sim->rowval);
    if (r <= 0) {
        free(c);
        if (r < 0) {
            SUNLinSolFree(klu);
            return NULL;
        }
        return klu;
    }
    SUNLinearSolver S = SUNLinSolNewEmpty(sim->ctx);
    if (S == NULL) {
        hw_sim_elim_free(&c->e);
        free(c);
        SUNLinSolFree(klu);
        return NULL;
    }
    c->klu = klu;
    S->content = c;
    S->ops->gettype = els_gettype;
    S->ops->getid = els_getid;
    S->ops->initialize = els_initialize;
    S->ops->setup = els_setup;
    S->ops->solve = els_solve;
    S->ops->lastflag = els_lastflag;
    S->ops->free = els_free;
    return S;
}

void hw_sim_elim_stats(const hw_sim *sim, hw_sim_stats *st)
{
    if (sim->els == NULL)
        return;
    st->lin_peeled = sim->els->e.m;
    st->lin_core = sim->els->e.k;
    st->lin_fallbacks = sim->els->fallbacks;
}
