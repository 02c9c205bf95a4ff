/* hillwalk — the integrator's serial vector kernels, built with the project's flags.
 *
 * The Debian build of SUNDIALS 6.4.1 is compiled without optimisation (objdump shows every local
 * spilled to the stack), and CVODE spends a third of its time in the serial vector kernels on
 * n = 50.  These replacements are installed in the ops table of the template vector (N_VClone copies
 * the table, so every vector CVODE creates uses them).  Each computes, element by element, the same
 * IEEE expression as nvector_serial.c in the same order (including N_VLinearSum's special cases:
 * a·(x + y) is not a·x + a·y), and the reductions accumulate in the same sequential order, so the
 * results are bit-identical (test/test_sim_kernels.c compares them with the library's).
 *
 * A file of its own: the kernels are reached only through the ops table (never inlined into a
 * caller), and they need their own optimisation pragma. */
#include "core/sim_internal.h"

#include <math.h>

/* GCC's -O2 cost model ("very cheap") vectorises no loop that needs an alias check or an epilogue,
 * so these element-wise loops would stay scalar there; vectorising them is exact (every element is
 * the same expression; no sum is reassociated), so allow it whatever the level (the same pragma
 * covers the history's Hermite loop and the dense LU). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
static void nv_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    double *zd = NV_DATA_S(z);
    if (a == 1.0 && b == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i] + yd[i];
    } else if (a == 1.0 && b == -1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i] - yd[i];
    } else if (a == -1.0 && b == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = yd[i] - xd[i];
    } else if (a == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = b * yd[i] + xd[i];
    } else if (b == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + yd[i];
    } else if (a == -1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = b * yd[i] - xd[i];
    } else if (b == -1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] - yd[i];
    } else if (a == b) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    } else if (a == -b) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    } else {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
    }
}

static void nv_const(realtype c, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(z);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c;
}

static void nv_prod(N_Vector x, N_Vector y, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] * yd[i];
}

static void nv_div(N_Vector x, N_Vector y, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] / yd[i];
}

/* z = c·x; c = ±1 are a copy and a negation (as in the library; c·x would give the same numbers). */
static void nv_scale(realtype c, N_Vector x, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double *zd = NV_DATA_S(z);
    if (z != x && c == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i];
    } else if (z != x && c == -1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = -xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = c * xd[i];
    }
}

static void nv_abs(N_Vector x, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = fabs(xd[i]);
}

static void nv_inv(N_Vector x, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = 1.0 / xd[i];
}

static void nv_addconst(N_Vector x, realtype b, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] + b;
}

static realtype nv_dotprod(N_Vector x, N_Vector y)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++)
        s += xd[i] * yd[i];
    return s;
}

static realtype nv_maxnorm(N_Vector x)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double m = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (fabs(xd[i]) > m)
            m = fabs(xd[i]);
    return m;
}

static realtype nv_min(N_Vector x)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x);
    double m = xd[0];
    for (sunindextype i = 1; i < n; i++)
        if (xd[i] < m)
            m = xd[i];
    return m;
}

/* Σ (x_i·w_i)², summed in index order from 0. */
static realtype nv_wsqrsum(N_Vector x, N_Vector w)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        double p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

static realtype nv_wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
    const sunindextype n = NV_LENGTH_S(x);
    const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w), *md = NV_DATA_S(id);
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (md[i] > 0.0) {
            double p = xd[i] * wd[i];
            s += p * p;
        }
    return s;
}

/* sqrt(Σ/N), 0 for Σ/N <= 0 (SUNRsqrt). */
static realtype nv_wrmsnorm(N_Vector x, N_Vector w)
{
    double m = nv_wsqrsum(x, w) / (double)NV_LENGTH_S(x);
    return m <= 0.0 ? 0.0 : sqrt(m);
}

static realtype nv_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
    double m = nv_wsqrsummask(x, w, id) / (double)NV_LENGTH_S(x);
    return m <= 0.0 ? 0.0 : sqrt(m);
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

void hw_sim_vec_install(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = nv_linearsum;
    o->nvconst = nv_const;
    o->nvprod = nv_prod;
    o->nvdiv = nv_div;
    o->nvscale = nv_scale;
    o->nvabs = nv_abs;
    o->nvinv = nv_inv;
    o->nvaddconst = nv_addconst;
    o->nvdotprod = nv_dotprod;
    o->nvmaxnorm = nv_maxnorm;
    o->nvwrmsnorm = nv_wrmsnorm;
    o->nvwrmsnormmask = nv_wrmsnormmask;
    o->nvmin = nv_min;
    o->nvwsqrsumlocal = nv_wsqrsum;
    o->nvwsqrsummasklocal = nv_wsqrsummask;
    o->nvdotprodlocal = nv_dotprod;
    o->nvmaxnormlocal = nv_maxnorm;
    o->nvminlocal = nv_min;
}
