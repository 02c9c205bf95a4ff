/* hillwalk — the inner problem of the clamped fit's SEC steps: for fixed engagement times every SEC's
 * moment is its stiffness times a profile that does not depend on the stiffness (the stretch, and so
 * the release, is set by the angles alone), so the best stiffnesses solve the convex problem
 *
 *     min over lo ≤ x ≤ hi of  Σ_i (b_i − Σ_j A_ij x_j)²  +  w Σ_i ((Σ_j C_ij x_j − d_i)₊)²
 *
 * (a bounded linear least-squares fit with a one-sided quadratic penalty).  Solved by projected
 * Newton (Bertsekas 1982) with the generalised Hessian of the penalty and an Armijo search along the
 * projection arc; the objective is convex and C¹, so the method converges to its global minimum.
 * Never allocates. */
#include <math.h>
#include <string.h>

#include "study/clamped_internal.h"

/* Objective, gradient and generalised Hessian at x (grad/hess may be NULL). */
static double lsq_eval(const hw_clamped_lsq *p, const double *x, double *grad, double *hess)
{
    const int n = p->n, m = p->m;
    double e = 0;
    if (grad)
        memset(grad, 0, sizeof(double) * (size_t)n);
    if (hess)
        memset(hess, 0, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < m; i++) {
        double r = p->b[i];
        for (int j = 0; j < n; j++)
            r -= p->A[(size_t)j * (size_t)m + (size_t)i] * x[j];
        e += r * r;
        if (grad)
            for (int j = 0; j < n; j++)
                grad[j] -= 2.0 * r * p->A[(size_t)j * (size_t)m + (size_t)i];
        if (hess)
            for (int j = 0; j < n; j++)
                for (int k = 0; k <= j; k++)
                    hess[j * n + k] += 2.0 * p->A[(size_t)j * (size_t)m + (size_t)i] *
                                       p->A[(size_t)k * (size_t)m + (size_t)i];
        if (!p->C)
            continue;
        double s = -p->d[i];
        for (int j = 0; j < n; j++)
            s += p->C[(size_t)j * (size_t)m + (size_t)i] * x[j];
        if (s <= 0)
            continue;
        e += p->w * s * s;
        if (grad)
            for (int j = 0; j < n; j++)
                grad[j] += 2.0 * p->w * s * p->C[(size_t)j * (size_t)m + (size_t)i];
        if (hess)
            for (int j = 0; j < n; j++)
                for (int k = 0; k <= j; k++)
                    hess[j * n + k] += 2.0 * p->w * p->C[(size_t)j * (size_t)m + (size_t)i] *
                                       p->C[(size_t)k * (size_t)m + (size_t)i];
    }
    if (hess)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < j; k++)
                hess[k * n + j] = hess[j * n + k];
    return e;
}

static double clip(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* Solve H_FF d_F = −g_F on the free set by Cholesky with a relative ridge (a column of zeros, a
 * unit that never stretches, leaves its variable where it is). */
static void newton_dir(int n, const double *H, const double *g, const int *fr, double *d)
{
    double L[HW_CLAMPED_LSQ_MAX * HW_CLAMPED_LSQ_MAX], y[HW_CLAMPED_LSQ_MAX];
    int idx[HW_CLAMPED_LSQ_MAX], nf = 0;
    double dmax = 0;
    for (int j = 0; j < n; j++) {
        d[j] = 0;
        if (fr[j]) {
            idx[nf++] = j;
            if (H[j * n + j] > dmax)
                dmax = H[j * n + j];
        }
    }
    if (nf == 0 || dmax <= 0)
        return;
    const double ridge = 1e-12 * dmax;
    for (int a = 0; a < nf; a++)
        for (int b = 0; b <= a; b++) {
            double s = H[idx[a] * n + idx[b]] + (a == b ? ridge : 0.0);
            for (int k = 0; k < b; k++)
                s -= L[a * nf + k] * L[b * nf + k];
            if (a == b)
                L[a * nf + a] = sqrt(s > ridge ? s : ridge);
            else
                L[a * nf + b] = s / L[b * nf + b];
        }
    for (int a = 0; a < nf; a++) {
        double s = -g[idx[a]];
        for (int k = 0; k < a; k++)
            s -= L[a * nf + k] * y[k];
        y[a] = s / L[a * nf + a];
    }
    for (int a = nf - 1; a >= 0; a--) {
        double s = y[a];
        for (int k = a + 1; k < nf; k++)
            s -= L[k * nf + a] * y[k];
        y[a] = s / L[a * nf + a];
    }
    for (int a = 0; a < nf; a++)
        d[idx[a]] = y[a];
}

double hw_clamped_lsq_solve(const hw_clamped_lsq *p, double *x)
{
    const int n = p->n;
    HW_ASSERT(n >= 0 && n <= HW_CLAMPED_LSQ_MAX);
    double g[HW_CLAMPED_LSQ_MAX], H[HW_CLAMPED_LSQ_MAX * HW_CLAMPED_LSQ_MAX];
    double d[HW_CLAMPED_LSQ_MAX], xt[HW_CLAMPED_LSQ_MAX];
    int fr[HW_CLAMPED_LSQ_MAX];
    for (int j = 0; j < n; j++)
        x[j] = clip(x[j], p->lo[j], p->hi[j]);
    double f = lsq_eval(p, x, g, H);
    for (int it = 0; it < 200; it++) {
        /* ε-active set: at (or within ε of) a bound with the gradient pushing outwards */
        double wdist = 0;
        for (int j = 0; j < n; j++) {
            double pj = clip(x[j] - g[j], p->lo[j], p->hi[j]) - x[j];
            wdist += pj * pj;
        }
        wdist = sqrt(wdist);
        for (int j = 0; j < n; j++) {
            double eps = fmin(1e-6 * (p->hi[j] - p->lo[j]), wdist);
            fr[j] = !((x[j] <= p->lo[j] + eps && g[j] > 0) || (x[j] >= p->hi[j] - eps && g[j] < 0));
        }
        newton_dir(n, H, g, fr, d);
        /* the bound variables move along −g (scaled by their Hessian diagonal) */
        for (int j = 0; j < n; j++)
            if (!fr[j])
                d[j] = H[j * n + j] > 0 ? -g[j] / H[j * n + j] : 0.0;
        double t = 1.0, ft = f;
        int ok = 0;
        for (int ls = 0; ls < 50; ls++, t *= 0.5) {
            double dec = 0;
            for (int j = 0; j < n; j++) {
                xt[j] = clip(x[j] + t * d[j], p->lo[j], p->hi[j]);
                dec += g[j] * (xt[j] - x[j]);
            }
            ft = lsq_eval(p, xt, NULL, NULL);
            if (ft <= f + 1e-4 * dec && ft <= f) {
                ok = 1;
                break;
            }
        }
        if (!ok)
            break;
        double move = 0;
        for (int j = 0; j < n; j++) {
            double s = p->hi[j] > p->lo[j] ? fabs(xt[j] - x[j]) / (p->hi[j] - p->lo[j]) : 0.0;
            if (s > move)
                move = s;
        }
        double df = f - ft;
        memcpy(x, xt, sizeof(double) * (size_t)n);
        f = lsq_eval(p, x, g, H);
        if (move < 1e-14 || df <= 1e-15 * f)
            break;
    }
    return f;
}
