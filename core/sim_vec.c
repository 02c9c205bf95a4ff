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
 * Each kernel is written once, as an always-inline body on arrays, and instantiated as a set of
 * ops twice on x86-64 with GCC: for the baseline instruction set (SSE2: two lanes) and for AVX2
 * (four lanes), the set installed chosen by the processor (hw_sim_vec_install).  AVX2 does the same
 * IEEE operations on more lanes; it has no fused multiply-add (target "avx2" does not enable FMA,
 * and -ffp-contract=off forbids contracting), so both sets give the same bits.
 *
 * A file of its own: the kernels are reached only through the ops table (never inlined into a
 * caller), and they need their own optimisation pragma. */
#include "core/sim_internal.h"

#include <math.h>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define HW_VEC_AVX2 1
#else
#define HW_VEC_AVX2 0
#endif

/* GCC's -O2 cost model ("very cheap") vectorises no loop that needs an alias check or an epilogue,
 * so these element-wise loops would stay scalar there; vectorising them is exact (every element is
 * the same expression; no sum is reassociated), so allow it whatever the level (the same pragma
 * covers the history's Hermite loop and the dense LU). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
#if defined(__GNUC__)
#define HW_VEC_BODY static inline __attribute__((always_inline))
#else
#define HW_VEC_BODY static inline
#endif

HW_VEC_BODY void k_linearsum(double a, const double *xd, double b, const double *yd, double *zd,
                             sunindextype n)
{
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

HW_VEC_BODY void k_const(double c, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c;
}

HW_VEC_BODY void k_prod(const double *xd, const double *yd, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] * yd[i];
}

HW_VEC_BODY void k_div(const double *xd, const double *yd, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] / yd[i];
}

/* z = c·x; c = ±1 are a copy and a negation (as in the library; c·x would give the same numbers). */
HW_VEC_BODY void k_scale(double c, const double *xd, double *zd, sunindextype n)
{
    if (zd != xd && c == 1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i];
    } else if (zd != xd && c == -1.0) {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = -xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++)
            zd[i] = c * xd[i];
    }
}

HW_VEC_BODY void k_abs(const double *xd, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = fabs(xd[i]);
}

HW_VEC_BODY void k_inv(const double *xd, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = 1.0 / xd[i];
}

HW_VEC_BODY void k_addconst(const double *xd, double b, double *zd, sunindextype n)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = xd[i] + b;
}

HW_VEC_BODY double k_dotprod(const double *xd, const double *yd, sunindextype n)
{
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++)
        s += xd[i] * yd[i];
    return s;
}

HW_VEC_BODY double k_maxnorm(const double *xd, sunindextype n)
{
    double m = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (fabs(xd[i]) > m)
            m = fabs(xd[i]);
    return m;
}

HW_VEC_BODY double k_min(const double *xd, sunindextype n)
{
    double m = xd[0];
    for (sunindextype i = 1; i < n; i++)
        if (xd[i] < m)
            m = xd[i];
    return m;
}

/* Σ (x_i·w_i)², summed in index order from 0. */
HW_VEC_BODY double k_wsqrsum(const double *xd, const double *wd, sunindextype n)
{
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        double p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

HW_VEC_BODY double k_wsqrsummask(const double *xd, const double *wd, const double *md, sunindextype n)
{
    double s = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (md[i] > 0.0) {
            double p = xd[i] * wd[i];
            s += p * p;
        }
    return s;
}

/* sqrt(Σ/N), 0 for Σ/N <= 0 (SUNRsqrt). */
HW_VEC_BODY double k_rms(double sum, sunindextype n)
{
    double m = sum / (double)n;
    return m <= 0.0 ? 0.0 : sqrt(m);
}

#define D_(v) NV_DATA_S(v)
#define N_(v) NV_LENGTH_S(v)
/* One set of ops (the kernels above, each on the vectors' arrays), its functions named with SFX and
 * compiled for the target ATTR, and the function that installs it in an ops table. */
#define HW_VEC_SET(SFX, ATTR)                                                                            \
    ATTR static void nv_linearsum##SFX(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)       \
    {                                                                                                    \
        k_linearsum(a, D_(x), b, D_(y), D_(z), N_(x));                                                   \
    }                                                                                                    \
    ATTR static void nv_const##SFX(realtype c, N_Vector z) { k_const(c, D_(z), N_(z)); }                 \
    ATTR static void nv_prod##SFX(N_Vector x, N_Vector y, N_Vector z) { k_prod(D_(x), D_(y), D_(z), N_(x)); } \
    ATTR static void nv_div##SFX(N_Vector x, N_Vector y, N_Vector z) { k_div(D_(x), D_(y), D_(z), N_(x)); } \
    ATTR static void nv_scale##SFX(realtype c, N_Vector x, N_Vector z) { k_scale(c, D_(x), D_(z), N_(x)); } \
    ATTR static void nv_abs##SFX(N_Vector x, N_Vector z) { k_abs(D_(x), D_(z), N_(x)); }                 \
    ATTR static void nv_inv##SFX(N_Vector x, N_Vector z) { k_inv(D_(x), D_(z), N_(x)); }                 \
    ATTR static void nv_addconst##SFX(N_Vector x, realtype b, N_Vector z) { k_addconst(D_(x), b, D_(z), N_(x)); } \
    ATTR static realtype nv_dotprod##SFX(N_Vector x, N_Vector y) { return k_dotprod(D_(x), D_(y), N_(x)); } \
    ATTR static realtype nv_maxnorm##SFX(N_Vector x) { return k_maxnorm(D_(x), N_(x)); }                \
    ATTR static realtype nv_min##SFX(N_Vector x) { return k_min(D_(x), N_(x)); }                        \
    ATTR static realtype nv_wsqrsum##SFX(N_Vector x, N_Vector w) { return k_wsqrsum(D_(x), D_(w), N_(x)); } \
    ATTR static realtype nv_wsqrsummask##SFX(N_Vector x, N_Vector w, N_Vector id)                        \
    {                                                                                                    \
        return k_wsqrsummask(D_(x), D_(w), D_(id), N_(x));                                               \
    }                                                                                                    \
    ATTR static realtype nv_wrmsnorm##SFX(N_Vector x, N_Vector w)                                        \
    {                                                                                                    \
        return k_rms(k_wsqrsum(D_(x), D_(w), N_(x)), N_(x));                                             \
    }                                                                                                    \
    ATTR static realtype nv_wrmsnormmask##SFX(N_Vector x, N_Vector w, N_Vector id)                       \
    {                                                                                                    \
        return k_rms(k_wsqrsummask(D_(x), D_(w), D_(id), N_(x)), N_(x));                                 \
    }                                                                                                    \
    static void install##SFX(N_Vector_Ops o)                                                             \
    {                                                                                                    \
        o->nvlinearsum = nv_linearsum##SFX;                                                              \
        o->nvconst = nv_const##SFX;                                                                      \
        o->nvprod = nv_prod##SFX;                                                                        \
        o->nvdiv = nv_div##SFX;                                                                          \
        o->nvscale = nv_scale##SFX;                                                                      \
        o->nvabs = nv_abs##SFX;                                                                          \
        o->nvinv = nv_inv##SFX;                                                                          \
        o->nvaddconst = nv_addconst##SFX;                                                                \
        o->nvdotprod = nv_dotprod##SFX;                                                                  \
        o->nvmaxnorm = nv_maxnorm##SFX;                                                                  \
        o->nvwrmsnorm = nv_wrmsnorm##SFX;                                                                \
        o->nvwrmsnormmask = nv_wrmsnormmask##SFX;                                                        \
        o->nvmin = nv_min##SFX;                                                                          \
        o->nvwsqrsumlocal = nv_wsqrsum##SFX;                                                             \
        o->nvwsqrsummasklocal = nv_wsqrsummask##SFX;                                                     \
        o->nvdotprodlocal = nv_dotprod##SFX;                                                             \
        o->nvmaxnormlocal = nv_maxnorm##SFX;                                                             \
        o->nvminlocal = nv_min##SFX;                                                                     \
    }

HW_VEC_SET(_base, )
#if HW_VEC_AVX2
HW_VEC_SET(_avx2, __attribute__((target("avx2"))))
#endif

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

int hw_sim_vec_install_set(N_Vector v, int set)
{
    if (set == HW_SIM_VEC_BASE) {
        install_base(v->ops);
        return 0;
    }
#if HW_VEC_AVX2
    if (set == HW_SIM_VEC_AVX2 && __builtin_cpu_supports("avx2")) {
        install_avx2(v->ops);
        return 0;
    }
#endif
    return HW_ERR_INVALID;
}

void hw_sim_vec_install(N_Vector v)
{
    if (hw_sim_vec_install_set(v, HW_SIM_VEC_AVX2) != 0)
        install_base(v->ops);
}
