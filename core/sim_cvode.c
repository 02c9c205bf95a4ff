/* hillwalk — the integrator driver: CVODE BDF + Newton with a KLU (sparse, coloured finite-difference
 * Jacobian) or dense linear solver, root-found events with re-initialisation, output sampling by
 * interpolation, and a history of accepted steps for delayed feedback (DESIGN.md §4.4, §4.5).
 * This is the only file of hillwalk that includes SUNDIALS headers.
 *
 * Choices made here (see also notes/issue2-sim.md):
 * - CVODE runs in CV_ONE_STEP mode with CVodeSetStopTime(t_end).  Outputs at t0 + k·dt come from
 *   CVodeGetDky on the last step's interpolating polynomial, so sampling never changes step selection.
 * - Sparse Jacobian: pattern = union of the declared hw_sim_depends blocks + the diagonal (CSC).
 *   Columns are coloured once at start (greedy, in column order, on the column-intersection graph:
 *   two columns conflict if they share a row).  One RHS call per colour.  The increment of column j
 *   is CVODE's own dense difference-quotient increment (cvLsDenseDQJac):
 *       inc_j = max(sqrt(uround)·|y_j|, minInc / ewt_j),
 *       minInc = 1000·|h|·uround·N·‖f(t, y)‖_wrms  (1 if ‖f‖ = 0),
 *   with ewt the error weights 1/(rtol·|y_j| + atol_j) and h the current step; the increment is
 *   recomputed as (y_j + inc_j) − y_j so that it is exactly representable.
 * - Dense solver: SUNDenseMatrix + SUNLinSol_Dense with CVODE's internal DQ Jacobian, so comparing
 *   KLU and dense also checks our coloured Jacobian against an independent implementation.
 * - Events: one CVodeRootInit over all groups.  At a root, handlers of the groups with a fired
 *   component are called in registration order (all of them, then the run stops if one asked to;
 *   a negative status fails the run at once), then CVodeReInit(t_root, y).  Re-fire guard: CVODE
 *   ignores a root function that is exactly zero at the initial time, but the located root lies just
 *   past the crossing, so after a handler g may sit at ±1e-16 and cross again immediately.  A root
 *   of a component that fired at the last event and is reported again within
 *   1000·uround·(|t_e| + |h_last|) (ten times CVODE's own root tolerance) of that event is ignored
 *   (counted in roots_ignored).  Zeno-like chattering beyond that window is the model's business
 *   (max_steps bounds it).
 * - History: ring of (t, y, ẏ) at every accepted step (ẏ from the interpolant, CVodeGetDky(·, 1)),
 *   plus a pre- and a post-event point at each event (the post-event ẏ is one extra RHS call), so
 *   cubic Hermite interpolation never straddles a discontinuity.  Points older than t − keep are
 *   dropped.  The ring is sized at start from keep / max step and grows geometrically in the driver
 *   loop (never inside a callback) up to a hard cap of 64 MiB; past the cap the oldest point is
 *   dropped even if still inside `keep` (counted in history_dropped; hw_sim_history_eval then reports
 *   HW_ERR_INVALID for times older than the window).
 * - Statistics accumulate from hw_sim_start across re-initialisations (CVodeReInit zeroes CVODE's
 *   counters, so they are banked before each).  lin_solves counts Newton iterations (one linear
 *   solve each).
 * - Non-finite y or ẏ makes the RHS return +1 (recoverable: CVODE shrinks the step); if CVODE then
 *   fails, the message names the component and time. */
#include "core/sim.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* Every vector here is serial (N_VNew_Serial and CVODE's clones of it), so the data pointer is read
 * with NV_DATA_S instead of N_VGetArrayPointer, whose generic and serial layers are two unoptimised
 * calls (~0.5 % of the walk: cv_rhs alone makes two per call). */
#define HW_SIM_HISTORY_MAX_BYTES (64L * 1024L * 1024L)
#define HW_SIM_MSG 1536

typedef unsigned long long hw_ticks; /* profiling clock ticks (prof_ticks) */

typedef struct hw_sim_part {
    char name[HW_NAME_MAX];
    int off, n;
} hw_sim_part;

typedef struct hw_sim_block {
    int r0, nr, c0, nc;
} hw_sim_block;

typedef struct hw_sim_atol {
    int i0, n;
    double atol;
} hw_sim_atol;

typedef struct hw_sim_group {
    int ng, g0; /* roots g0 .. g0+ng of the global root vector */
    int *dir;
    hw_roots_fn roots;
    hw_handler_fn handler;
    void *user;
} hw_sim_group;

/* Counters banked before each CVodeReInit (CVODE zeroes its own). */
typedef struct hw_sim_bank {
    long steps, rhs, rhs_ls, jac, setups, iters, etf, ncf;
} hw_sim_bank;

/* Profiling wrapper around a linear solver (only when cfg.profile). */
typedef struct hw_sim_lswrap {
    SUNLinearSolver inner;
    struct hw_sim *sim;
} hw_sim_lswrap;

struct hw_sim {
    hw_sim_config cfg;
    hw_rhs_fn rhs;
    void *user;

    hw_sim_part *parts;
    int nparts, cap_parts, n;
    hw_sim_block *blocks;
    int nblocks, cap_blocks, dense_pattern;
    hw_sim_atol *atols;
    int natols, cap_atols;
    hw_sim_group *groups;
    int ngroups, cap_groups, nroots;

    hw_step_fn step_fn;
    void *step_user;
    double out_dt;
    hw_output_fn out_fn;
    void *out_user;
    int hist_on;
    double hist_keep, hist_min_delay;

    /* built at the first hw_sim_start */
    int built;
    SUNContext ctx;
    void *mem;
    N_Vector y, atolv, tmp, tmp2;
    SUNMatrix A;
    SUNLinearSolver LS, LSwrap;
    struct hw_sim_els *els; /* KLU with static elimination (content of LS), NULL for plain KLU and dense */
    sunindextype *colptr, *rowval; /* pattern (CSC) */
    long nnz;
    int ncolors, *color_ptr, *color_cols; /* columns of colour c: color_cols[color_ptr[c]..[c+1]) */
    double *inc;
    double *jval; /* KLU: J's values in the pattern's CSC order (cv_linsys) */
    long *diagpos; /* position of (j, j) in the CSC arrays */
    int *rootdir, *rootsfound, *mask;
    double mask_t, mask_win;

    /* history ring: logical index i lives at (h_head + i) % h_cap */
    double *h_t, *h_y, *h_f;
    long h_cap, h_max, h_head, h_count, h_dropped;
    double *y0, t_start;

    /* run state */
    int started, failed;
    double t;
    long out_k;
    hw_sim_bank bank;
    long fd_rhs, extra_rhs, events, reinits, outputs, roots_ignored, warnings;
    double time_rhs, time_jac, time_lin, time_events, time_total;
    hw_ticks tk_rhs, tk_jac, tk_lin, tk_events; /* not yet converted (prof_ticks) */
    char msg[HW_SIM_MSG], cvmsg[384], cbmsg[384];
    long fail_flag; /* CVODE flag of the recorded failure (0: none, or not a CVODE flag) */
};

/* ---- small helpers ----------------------------------------------------------------------------- */

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Profiling clock for the per-call timers (RHS, Jacobian, linear solver, roots, events): the
 * x86 time-stamp counter where the compiler offers it (~11 ns per read here against ~30 ns for
 * clock_gettime, and a profiled walk reads it ~400 k times), converted to seconds at the end of
 * each hw_sim_run by the ratio of wall clock to ticks over that run (modern x86 TSCs run at a
 * constant rate); elsewhere nanoseconds of CLOCK_MONOTONIC. */
static hw_ticks prof_ticks(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return (hw_ticks)__builtin_ia32_rdtsc();
#else
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (hw_ticks)ts.tv_sec * 1000000000ull + (hw_ticks)ts.tv_nsec;
#endif
}

static void set_msg(char *buf, size_t n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void set_msg(char *buf, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, n, fmt, ap);
    va_end(ap);
}

static const char *part_of(const hw_sim *sim, int i)
{
    for (int p = 0; p < sim->nparts; p++)
        if (i >= sim->parts[p].off && i < sim->parts[p].off + sim->parts[p].n)
            return sim->parts[p].name;
    return "?";
}

/* Grow a dynamic array of `size`-byte items so that it holds at least `need`. */
static int grow(void **arr, int *cap, int need, size_t size)
{
    if (need <= *cap)
        return 0;
    int nc = *cap ? *cap : 8;
    while (nc < need)
        nc *= 2;
    void *p = realloc(*arr, (size_t)nc * size);
    if (p == NULL)
        return HW_ERR_NOMEM;
    *arr = p;
    *cap = nc;
    return 0;
}

/* Record a run failure: CVODE flag (flag < 0, its name from CVodeGetReturnFlagName) or, with
 * flag == 0, just the text. */
static int fail(hw_sim *sim, long flag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int fail(hw_sim *sim, long flag, const char *fmt, ...)
{
    char what[384];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (flag != 0) {
        char *name = CVodeGetReturnFlagName(flag);
        snprintf(sim->msg, sizeof sim->msg, "CVODE %s %s%s%s%s%s", name ? name : "(unknown flag)", what,
                 sim->cvmsg[0] ? ": " : "", sim->cvmsg, sim->cbmsg[0] ? "; last callback problem: " : "",
                 sim->cbmsg);
        free(name);
    } else {
        snprintf(sim->msg, sizeof sim->msg, "%s%s%s", what, sim->cbmsg[0] ? "; last callback problem: " : "",
                 sim->cbmsg);
    }
    sim->failed = 1;
    sim->fail_flag = flag;
    return HW_SIM_FAILED;
}

/* ---- N_Vector operations built with the project's flags ----------------------------------------- */
/* The Debian build of SUNDIALS 6.4.1 is compiled without optimisation (objdump shows every local
 * spilled to the stack), and CVODE spends a third of its time in the serial vector kernels on
 * n = 50.  These replacements are installed in the ops table of the template vector (N_VClone copies
 * the table, so every vector CVODE creates uses them).  Each computes, element by element, the same
 * IEEE expression as nvector_serial.c in the same order (including N_VLinearSum's special cases:
 * a·(x + y) is not a·x + a·y), and the reductions accumulate in the same sequential order, so the
 * results are bit-identical (hw_sim_check_vector_ops compares them with the library's). */

/* GCC's -O2 cost model ("very cheap") vectorises no loop that needs an alias check or an
 * epilogue, so these element-wise loops stay scalar; vectorising them is exact (every element is
 * the same expression; no sum is reassociated), so allow it here and in the history Hermite loop. */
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

/* Install the kernels above in v's ops table (before any clone is made). */
static void nv_install(N_Vector v)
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

/* ---- CVODE callbacks ----------------------------------------------------------------------------- */

static void cv_err(int code, const char *module, const char *function, char *msg, void *ud)
{
    hw_sim *sim = ud;
    if (code == CV_WARNING) {
        sim->warnings++;
        return;
    }
    set_msg(sim->cvmsg, sizeof sim->cvmsg, "%s (%s, %s)", msg, function, module);
}

static int cv_rhs(realtype t, N_Vector yv, N_Vector ydv, void *ud)
{
    hw_sim *sim = ud;
    const double *y = NV_DATA_S(yv);
    double *yd = NV_DATA_S(ydv);
    const int n = sim->n;
    if (!hw_all_finite(y, n)) /* the vectorised test first; the scan only names the component */
        for (int i = 0; i < n; i++)
            if (!isfinite(y[i])) {
                set_msg(sim->cbmsg, sizeof sim->cbmsg, "non-finite state y[%d] (part %s) = %g at t = %.17g",
                        i, part_of(sim, i), y[i], t);
                return 1;
            }
    hw_ticks t0 = sim->cfg.profile ? prof_ticks() : 0;
    int r = sim->rhs(t, y, yd, sim->user);
    if (sim->cfg.profile)
        sim->tk_rhs += prof_ticks() - t0;
    if (r != 0) {
        set_msg(sim->cbmsg, sizeof sim->cbmsg, "right-hand side returned %d (%s) at t = %.17g", r,
                r > 0 ? "recoverable" : "fatal", t);
        return r > 0 ? 1 : -1;
    }
    if (!hw_all_finite(yd, n))
        for (int i = 0; i < n; i++)
            if (!isfinite(yd[i])) {
                set_msg(sim->cbmsg, sizeof sim->cbmsg,
                        "non-finite derivative ydot[%d] (part %s) = %g at t = %.17g", i, part_of(sim, i), yd[i], t);
                return 1;
            }
    return 0;
}

static int cv_roots(realtype t, N_Vector yv, realtype *g, void *ud)
{
    hw_sim *sim = ud;
    const double *y = NV_DATA_S(yv);
    hw_ticks t0 = sim->cfg.profile ? prof_ticks() : 0;
    int ret = 0;
    for (int k = 0; k < sim->ngroups && ret == 0; k++) {
        const hw_sim_group *gr = &sim->groups[k];
        int r = gr->roots(t, y, g + gr->g0, gr->user);
        if (r != 0) {
            set_msg(sim->cbmsg, sizeof sim->cbmsg, "event group %d root function returned %d at t = %.17g", k, r, t);
            ret = -1;
        }
        for (int i = 0; i < gr->ng && ret == 0; i++)
            if (!isfinite(g[gr->g0 + i])) {
                set_msg(sim->cbmsg, sizeof sim->cbmsg, "event group %d root %d is non-finite at t = %.17g", k, i,
                        t);
                ret = -1;
            }
    }
    if (sim->cfg.profile)
        sim->tk_events += prof_ticks() - t0;
    return ret;
}

/* Coloured finite-difference Jacobian: the values of the declared pattern (CSC order of
 * sim->colptr / sim->rowval) into a[nnz] (see the file comment). */
static int fd_jac(hw_sim *sim, realtype t, N_Vector yv, N_Vector fy, double *a, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
    const int n = sim->n;
    hw_ticks tj = sim->cfg.profile ? prof_ticks() : 0;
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
    for (int c = 0; c < sim->ncolors && ret == 0; c++) {
        for (int q = sim->color_ptr[c]; q < sim->color_ptr[c + 1]; q++) {
            int j = sim->color_cols[q];
            double inc = fmax(srur * fabs(y[j]), min_inc / ewt[j]);
            if (!(inc > 0.0) || !isfinite(inc))
                inc = srur; /* h = 0 and y_j = 0: fall back to an absolute increment */
            yp[j] = y[j] + inc;
            sim->inc[j] = yp[j] - y[j];
        }
        ret = cv_rhs(t, t2, t3, sim);
        sim->fd_rhs++;
        for (int q = sim->color_ptr[c]; q < sim->color_ptr[c + 1]; q++) {
            int j = sim->color_cols[q];
            for (sunindextype p = cp[j]; p < cp[j + 1]; p++)
                a[p] = (fp[rv[p]] - f0[rv[p]]) / sim->inc[j];
            yp[j] = y[j];
        }
    }
    if (sim->cfg.profile)
        sim->tk_jac += prof_ticks() - tj;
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
static int cv_linsys(realtype t, N_Vector y, N_Vector fy, SUNMatrix A, booleantype jok, booleantype *jcur,
                     realtype gamma, void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
    hw_sim *sim = ud;
    if (!jok) {
        *jcur = SUNTRUE;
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

/* ---- static-pivot elimination with a dense core (KLU path) -------------------------------------- */
/* The Newton matrix M = I − γJ of a state assembled from parts typically has many variables whose
 * elimination creates no fill: a variable whose row (or column) holds only its diagonal, a muscle
 * CE length coupled to a few joint coordinates, a coordinate q with q' = q̇.  Eliminating those
 * with their diagonal pivots in a fixed order leaves a small dense core (the walker: the 9 joint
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
 * rounding (a different pivot order), not bit for bit. */
#define HW_ELIM_GROWTH 1e6
#define HW_ELIM_MAX_N 128 /* larger systems: plain KLU (the build-time greedy search is O(n^4) at worst) */
#define HW_ELIM_MAX_CORE 64

typedef struct hw_elim {
    int n, m, k;        /* size, peeled variables, core size */
    long nnz;
    int *peel;          /* [m] peeled variables in elimination order */
    long *dpos;         /* [m] position of (j, j) */
    int *lptr;          /* [m+1] L entries of peeled jj: lpos/lrow[lptr[jj]..lptr[jj+1]) */
    long *lpos;
    int *lrow;
    int *uptr;          /* [m+1] U entries: upos/ucol */
    long *upos;
    int *ucol;
    int *uzptr;         /* [m+1] the U entries that are nonzero at the last factorisation (solve): */
    int *uzcol;
    double *uzval;      /*   their values, in solve order */
    double *lval;       /* [nl] multipliers, in lpos order (the solve streams them and uzval, pval) */
    double *pval;       /* [m] pivots */
    long *tptr;         /* [m+1] update targets, for a in L, for b in U (row-major) */
    long *tgt;
    int *core;          /* [k] core variables */
    long *cpos;         /* [k*k] position of (core[r], core[s]) at cpos[s*k + r], −1 = structural 0 */
    double *F;          /* [nnz] working values (U rows, pivots; the multipliers are in lval) */
    double *C;          /* [k*k] dense core LU, column-major */
    int *perm;          /* [k] row interchanges of the core LU */
    int *cgat;          /* [k] x index of z[r] after all interchanges: core[perm composed] */
    int npure;          /* back substitution order (set by elim_factor): bord[0..npure) are the */
    int *bord;          /* [m] pivots with no nonzero U entry, then the others, descending */
    double *z;          /* [k] scratch */
} hw_elim;

static void elim_free(hw_elim *e)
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

/* Build the elimination program for the CSC pattern (colptr, rowval) of an n×n matrix whose
 * diagonal is in the pattern.  Returns 1 if it applies (m >= 1 and a core of at most
 * HW_ELIM_MAX_CORE), 0 if not (plain KLU), HW_ERR_NOMEM. */
static int elim_build(hw_elim *e, int n, const sunindextype *colptr, const sunindextype *rowval)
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
        elim_free(e);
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

/* Factor the matrix with CSC values a[nnz] (same pattern as at build).  Returns 0, or 1 if a
 * static pivot fails the tolerance test or the core is singular (then use KLU). */
static int elim_factor(hw_elim *e, const double *a)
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

/* Solve in place: x = M⁻¹ x with the factors of the last elim_factor that returned 0.  The
 * operands are read from the contiguous copies (lval, uzval, pval) in the order they are used. */
static void elim_solve(const hw_elim *e, double *x)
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

/* The SUNLinearSolver around hw_elim, with KLU for the set-ups a static pivot refuses. */
typedef struct hw_sim_els {
    hw_elim e;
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
    if (elim_factor(&c->e, SUNSparseMatrix_Data(A)) == 0) {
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
    elim_solve(&c->e, xd);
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
        elim_free(&c->e);
        if (c->klu)
            SUNLinSolFree(c->klu);
        free(c);
    }
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

/* Wrap klu (owned from here on) if the pattern allows static elimination; returns klu itself if it
 * does not, NULL on out-of-memory (klu freed). */
static SUNLinearSolver els_create(hw_sim *sim, SUNLinearSolver klu)
{
    hw_sim_els *c = calloc(1, sizeof *c);
    if (c == NULL) {
        SUNLinSolFree(klu);
        return NULL;
    }
    int r = elim_build(&c->e, sim->n, sim->colptr, sim->rowval);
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
        elim_free(&c->e);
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

/* ---- the dense path's LU and matrix operations, built with the project's flags ---------------------- */
/* The dense solver stays SUNDIALS' algorithm on CVODE's own DQ Jacobian (the independent check of
 * the coloured Jacobian and the KLU path), but the packaged denseGETRF/GETRS and the dense
 * SUNMatrix operations are -O0 code (a 48×48 LU: ~64 µs there, ~13 µs at -O2).  The set-up and
 * solve of the SUNLinSol_Dense object and the zero / copy / scale-add-identity / clone operations
 * of the matrix are replaced by the same algorithms in the same operation order (column-oriented
 * LU with partial pivoting: first largest |a_ik| as pivot, row interchange over all columns,
 * multipliers by one reciprocal, column updates skipped where a_kj = 0; the solve permutes b
 * first), so the results are bit-identical (hw_sim_check_dense_ops compares them with the
 * library's). */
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

/* ---- profiling linear-solver wrapper ------------------------------------------------------------- */

static SUNLinearSolver_Type lsw_gettype(SUNLinearSolver S)
{
    return SUNLinSolGetType(((hw_sim_lswrap *)S->content)->inner);
}
static SUNLinearSolver_ID lsw_getid(SUNLinearSolver S)
{
    return SUNLinSolGetID(((hw_sim_lswrap *)S->content)->inner);
}
static int lsw_initialize(SUNLinearSolver S)
{
    return SUNLinSolInitialize(((hw_sim_lswrap *)S->content)->inner);
}
static int lsw_setup(SUNLinearSolver S, SUNMatrix A)
{
    hw_sim_lswrap *w = S->content;
    hw_ticks t0 = prof_ticks();
    int r = SUNLinSolSetup(w->inner, A);
    w->sim->tk_lin += prof_ticks() - t0;
    return r;
}
static int lsw_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    hw_sim_lswrap *w = S->content;
    hw_ticks t0 = prof_ticks();
    int r = SUNLinSolSolve(w->inner, A, x, b, tol);
    w->sim->tk_lin += prof_ticks() - t0;
    return r;
}
static sunindextype lsw_lastflag(SUNLinearSolver S)
{
    return SUNLinSolLastFlag(((hw_sim_lswrap *)S->content)->inner);
}
static int lsw_free(SUNLinearSolver S)
{
    if (S == NULL)
        return 0;
    free(S->content);
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

static SUNLinearSolver lsw_create(hw_sim *sim, SUNLinearSolver inner)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(sim->ctx);
    if (S == NULL)
        return NULL;
    hw_sim_lswrap *w = malloc(sizeof *w);
    if (w == NULL) {
        SUNLinSolFreeEmpty(S);
        return NULL;
    }
    w->inner = inner;
    w->sim = sim;
    S->content = w;
    S->ops->gettype = lsw_gettype;
    S->ops->getid = lsw_getid;
    S->ops->initialize = lsw_initialize;
    S->ops->setup = lsw_setup;
    S->ops->solve = lsw_solve;
    S->ops->lastflag = lsw_lastflag;
    S->ops->free = lsw_free;
    return S;
}

/* ---- set-up ---------------------------------------------------------------------------------------- */

hw_sim_config hw_sim_default_config(void)
{
    hw_sim_config c;
    memset(&c, 0, sizeof c);
    c.solver = HW_SOLVER_KLU;
    c.rtol = 1e-6;
    c.atol = 1e-8;
    c.max_step = 0.0;
    c.init_step = 0.0;
    c.max_order = 5;
    c.max_steps = 0;
    c.profile = 0;
    c.static_elim = 1; /* the walk's convergence check: docs/dev-notes/walker-speed-driver.md */
    return c;
}

hw_sim *hw_sim_create(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, char *err, size_t n)
{
    hw_sim_config c = cfg ? *cfg : hw_sim_default_config();
    if (rhs == NULL) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: no right-hand side given");
        return NULL;
    }
    if (c.solver != HW_SOLVER_KLU && c.solver != HW_SOLVER_DENSE) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: solver %d unknown, expected KLU (0) or dense (1)",
                  (int)c.solver);
        return NULL;
    }
    if (!(c.rtol >= 0.0) || !(c.atol >= 0.0) || !isfinite(c.rtol) || !isfinite(c.atol) ||
        (c.rtol == 0.0 && c.atol == 0.0)) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: tolerances rtol = %g, atol = %g, expected finite, >= 0, "
                  "not both zero", c.rtol, c.atol);
        return NULL;
    }
    if (!(c.max_step >= 0.0) || !(c.init_step >= 0.0) || !isfinite(c.max_step) || !isfinite(c.init_step)) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: max_step = %g, init_step = %g, expected finite >= 0",
                  c.max_step, c.init_step);
        return NULL;
    }
    if (c.max_order < 1 || c.max_order > 5) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: max_order = %d, expected 1..5", c.max_order);
        return NULL;
    }
    if (c.max_steps < 0) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: max_steps = %ld, expected >= 0", c.max_steps);
        return NULL;
    }
    hw_sim *sim = calloc(1, sizeof *sim);
    if (sim == NULL) {
        hw_errorf(err, n, HW_ERR_NOMEM, "hw_sim_create: out of memory");
        return NULL;
    }
    sim->cfg = c;
    sim->rhs = rhs;
    sim->user = user;
    return sim;
}

static void unbuild(hw_sim *sim)
{
    if (sim->mem)
        CVodeFree(&sim->mem);
    if (sim->LSwrap)
        SUNLinSolFree(sim->LSwrap);
    if (sim->LS)
        SUNLinSolFree(sim->LS);
    if (sim->A)
        SUNMatDestroy(sim->A);
    if (sim->y)
        N_VDestroy(sim->y);
    if (sim->atolv)
        N_VDestroy(sim->atolv);
    if (sim->tmp)
        N_VDestroy(sim->tmp);
    if (sim->tmp2)
        N_VDestroy(sim->tmp2);
    if (sim->ctx)
        SUNContext_Free(&sim->ctx);
    sim->mem = NULL;
    sim->LSwrap = sim->LS = NULL;
    sim->els = NULL;
    sim->A = NULL;
    sim->y = sim->atolv = sim->tmp = sim->tmp2 = NULL;
    sim->ctx = NULL;
    free(sim->colptr);
    free(sim->rowval);
    free(sim->color_ptr);
    free(sim->color_cols);
    free(sim->inc);
    free(sim->jval);
    free(sim->diagpos);
    free(sim->rootdir);
    free(sim->rootsfound);
    free(sim->mask);
    free(sim->h_t);
    free(sim->h_y);
    free(sim->h_f);
    free(sim->y0);
    sim->colptr = sim->rowval = NULL;
    sim->color_ptr = sim->color_cols = NULL;
    sim->inc = NULL;
    sim->jval = NULL;
    sim->diagpos = NULL;
    sim->rootdir = sim->rootsfound = sim->mask = NULL;
    sim->h_t = sim->h_y = sim->h_f = sim->y0 = NULL;
    sim->built = 0;
}

void hw_sim_destroy(hw_sim **psim)
{
    if (psim == NULL || *psim == NULL)
        return;
    hw_sim *sim = *psim;
    unbuild(sim);
    for (int k = 0; k < sim->ngroups; k++)
        free(sim->groups[k].dir);
    free(sim->groups);
    free(sim->parts);
    free(sim->blocks);
    free(sim->atols);
    free(sim);
    *psim = NULL;
}

int hw_sim_add_part(hw_sim *sim, const char *name, int n)
{
    if (sim == NULL || name == NULL || n <= 0 || sim->built || strlen(name) >= HW_NAME_MAX)
        return HW_ERR_INVALID;
    if (hw_sim_part_offset(sim, name) >= 0)
        return HW_ERR_INVALID;
    if (grow((void **)&sim->parts, &sim->cap_parts, sim->nparts + 1, sizeof *sim->parts))
        return HW_ERR_NOMEM;
    hw_sim_part *p = &sim->parts[sim->nparts++];
    memset(p, 0, sizeof *p);
    memcpy(p->name, name, strlen(name) + 1);
    p->off = sim->n;
    p->n = n;
    sim->n += n;
    return p->off;
}

int hw_sim_part_offset(const hw_sim *sim, const char *name)
{
    if (sim == NULL || name == NULL)
        return -1;
    for (int p = 0; p < sim->nparts; p++)
        if (strcmp(sim->parts[p].name, name) == 0)
            return sim->parts[p].off;
    return -1;
}

int hw_sim_size(const hw_sim *sim)
{
    return sim ? sim->n : 0;
}

int hw_sim_depends(hw_sim *sim, int r0, int nr, int c0, int nc)
{
    if (sim == NULL || sim->built || nr <= 0 || nc <= 0 || r0 < 0 || c0 < 0 || r0 > sim->n - nr ||
        c0 > sim->n - nc)
        return HW_ERR_INVALID;
    if (grow((void **)&sim->blocks, &sim->cap_blocks, sim->nblocks + 1, sizeof *sim->blocks))
        return HW_ERR_NOMEM;
    sim->blocks[sim->nblocks++] = (hw_sim_block){r0, nr, c0, nc};
    return 0;
}

int hw_sim_depends_all(hw_sim *sim)
{
    if (sim == NULL || sim->built)
        return HW_ERR_INVALID;
    sim->dense_pattern = 1;
    return 0;
}

int hw_sim_set_atol(hw_sim *sim, int i0, int nc, double atol)
{
    if (sim == NULL || sim->built || nc <= 0 || i0 < 0 || i0 > sim->n - nc || !(atol >= 0.0) || !isfinite(atol))
        return HW_ERR_INVALID;
    if (grow((void **)&sim->atols, &sim->cap_atols, sim->natols + 1, sizeof *sim->atols))
        return HW_ERR_NOMEM;
    sim->atols[sim->natols++] = (hw_sim_atol){i0, nc, atol};
    return 0;
}

int hw_sim_add_events(hw_sim *sim, int ng, const int *dir, hw_roots_fn roots, hw_handler_fn handler, void *user)
{
    if (sim == NULL || sim->built || ng <= 0 || roots == NULL || handler == NULL)
        return HW_ERR_INVALID;
    for (int i = 0; dir && i < ng; i++)
        if (dir[i] < -1 || dir[i] > 1)
            return HW_ERR_INVALID;
    if (grow((void **)&sim->groups, &sim->cap_groups, sim->ngroups + 1, sizeof *sim->groups))
        return HW_ERR_NOMEM;
    int *d = calloc((size_t)ng, sizeof *d);
    if (d == NULL)
        return HW_ERR_NOMEM;
    for (int i = 0; dir && i < ng; i++)
        d[i] = dir[i];
    sim->groups[sim->ngroups++] = (hw_sim_group){ng, sim->nroots, d, roots, handler, user};
    sim->nroots += ng;
    return sim->ngroups - 1;
}

int hw_sim_set_step_callback(hw_sim *sim, hw_step_fn fn, void *user)
{
    if (sim == NULL)
        return HW_ERR_INVALID;
    sim->step_fn = fn;
    sim->step_user = user;
    return 0;
}

int hw_sim_set_output(hw_sim *sim, double dt, hw_output_fn fn, void *user)
{
    if (sim == NULL || (fn != NULL && !(dt > 0.0 && isfinite(dt))))
        return HW_ERR_INVALID;
    sim->out_dt = fn ? dt : 0.0;
    sim->out_fn = fn;
    sim->out_user = user;
    return 0;
}

int hw_sim_enable_history(hw_sim *sim, double keep, double min_delay)
{
    if (sim == NULL || sim->built || !(keep > 0.0) || !isfinite(keep) || !(min_delay >= 0.0) ||
        min_delay > keep)
        return HW_ERR_INVALID;
    sim->hist_on = 1;
    sim->hist_keep = keep;
    sim->hist_min_delay = min_delay;
    return 0;
}

/* Effective maximum step: the user's, capped by the history's minimum delay. */
static double max_step_eff(const hw_sim *sim)
{
    double h = sim->cfg.max_step;
    if (sim->hist_on && sim->hist_min_delay > 0.0)
        h = h > 0.0 ? fmin(h, sim->hist_min_delay) : sim->hist_min_delay;
    return h;
}

/* Pattern (CSC, diagonal included) and its greedy column colouring. */
static int build_pattern(hw_sim *sim)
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
    int st = 0;
    if (!sim->colptr || !sim->rowval || !rowptr || !rowcol || !color || !stamp || !sim->color_ptr ||
        !sim->color_cols || !sim->inc || !sim->jval || !sim->diagpos) {
        st = HW_ERR_NOMEM;
        goto out;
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
        sim->color_ptr[color[j] + 1]++;
    for (int c = 0; c < ncol; c++)
        sim->color_ptr[c + 1] += sim->color_ptr[c];
    for (int c = 0; c < ncol; c++)
        stamp[c] = sim->color_ptr[c];
    for (int j = 0; j < n; j++)
        sim->color_cols[stamp[color[j]]++] = j;
out:
    free(P);
    free(rowptr);
    free(rowcol);
    free(color);
    free(stamp);
    return st;
}

static int build(hw_sim *sim, double t0, const double *y0, char *why, size_t nwhy)
{
    const int n = sim->n;
    int fl;
#define BUILD_CHECK(cond, ...)                                   \
    do {                                                         \
        if (!(cond)) {                                           \
            hw_errorf(why, nwhy, HW_ERR_SOLVER, __VA_ARGS__);    \
            unbuild(sim);                                        \
            return HW_ERR_SOLVER;                                \
        }                                                        \
    } while (0)
    BUILD_CHECK(SUNContext_Create(NULL, &sim->ctx) == 0, "SUNContext_Create failed");
    sim->y = N_VNew_Serial(n, sim->ctx);
    sim->tmp = N_VNew_Serial(n, sim->ctx);
    sim->tmp2 = N_VNew_Serial(n, sim->ctx);
    BUILD_CHECK(sim->y && sim->tmp && sim->tmp2, "cannot allocate vectors of length %d", n);
    memcpy(NV_DATA_S(sim->y), y0, (size_t)n * sizeof(double));
    nv_install(sim->y);
    nv_install(sim->tmp);
    nv_install(sim->tmp2);
    sim->mem = CVodeCreate(CV_BDF, sim->ctx);
    BUILD_CHECK(sim->mem != NULL, "CVodeCreate failed");
    CVodeSetErrHandlerFn(sim->mem, cv_err, sim);
    fl = CVodeInit(sim->mem, cv_rhs, t0, sim->y);
    BUILD_CHECK(fl == CV_SUCCESS, "CVodeInit failed (%d): %s", fl, sim->cvmsg);
    CVodeSetUserData(sim->mem, sim);
    if (sim->natols > 0) {
        sim->atolv = N_VNew_Serial(n, sim->ctx);
        BUILD_CHECK(sim->atolv != NULL, "cannot allocate the tolerance vector");
        nv_install(sim->atolv);
        double *a = NV_DATA_S(sim->atolv);
        for (int i = 0; i < n; i++)
            a[i] = sim->cfg.atol;
        for (int k = 0; k < sim->natols; k++)
            for (int i = sim->atols[k].i0; i < sim->atols[k].i0 + sim->atols[k].n; i++)
                a[i] = sim->atols[k].atol;
        fl = CVodeSVtolerances(sim->mem, sim->cfg.rtol, sim->atolv);
    } else {
        fl = CVodeSStolerances(sim->mem, sim->cfg.rtol, sim->cfg.atol);
    }
    BUILD_CHECK(fl == CV_SUCCESS, "tolerances rejected: %s", sim->cvmsg);
    BUILD_CHECK(CVodeSetMaxOrd(sim->mem, sim->cfg.max_order) == CV_SUCCESS, "max_order rejected");
    double hmax = max_step_eff(sim);
    if (hmax > 0.0)
        BUILD_CHECK(CVodeSetMaxStep(sim->mem, hmax) == CV_SUCCESS, "max_step rejected: %s", sim->cvmsg);
    if (sim->cfg.init_step > 0.0)
        BUILD_CHECK(CVodeSetInitStep(sim->mem, sim->cfg.init_step) == CV_SUCCESS, "init_step rejected");
    /* One step per CVode call: the step limit is ours (cfg.max_steps), not CVODE's. */
    CVodeSetMaxNumSteps(sim->mem, -1);

    if (sim->cfg.solver == HW_SOLVER_KLU) {
        BUILD_CHECK(build_pattern(sim) == 0, "out of memory building the Jacobian pattern");
        sim->A = SUNSparseMatrix(n, n, sim->nnz, CSC_MAT, sim->ctx);
        BUILD_CHECK(sim->A != NULL, "SUNSparseMatrix(%d, %ld) failed", n, sim->nnz);
        /* the structure is fixed: written once (cv_linsys writes only the values) */
        memcpy(SUNSparseMatrix_IndexPointers(sim->A), sim->colptr, (size_t)(n + 1) * sizeof *sim->colptr);
        memcpy(SUNSparseMatrix_IndexValues(sim->A), sim->rowval, (size_t)sim->nnz * sizeof *sim->rowval);
        sim->LS = SUNLinSol_KLU(sim->y, sim->A, sim->ctx);
        BUILD_CHECK(sim->LS != NULL, "SUNLinSol_KLU failed");
        if (sim->cfg.static_elim) {
            SUNLinearSolver klu = sim->LS;
            sim->LS = els_create(sim, klu);
            BUILD_CHECK(sim->LS != NULL, "out of memory building the static elimination");
            if (sim->LS != klu)
                sim->els = sim->LS->content;
        }
    } else {
        sim->A = SUNDenseMatrix(n, n, sim->ctx);
        BUILD_CHECK(sim->A != NULL, "SUNDenseMatrix(%d) failed", n);
        sim->LS = SUNLinSol_Dense(sim->y, sim->A, sim->ctx);
        BUILD_CHECK(sim->LS != NULL, "SUNLinSol_Dense failed");
        dm_install(sim->A);
        sim->LS->ops->setup = dn_setup;
        sim->LS->ops->solve = dn_solve;
    }
    if (sim->cfg.profile) {
        sim->LSwrap = lsw_create(sim, sim->LS);
        BUILD_CHECK(sim->LSwrap != NULL, "cannot create the profiling linear-solver wrapper");
    }
    fl = CVodeSetLinearSolver(sim->mem, sim->LSwrap ? sim->LSwrap : sim->LS, sim->A);
    BUILD_CHECK(fl == CV_SUCCESS, "CVodeSetLinearSolver failed: %s", sim->cvmsg);
    if (sim->cfg.solver == HW_SOLVER_KLU)
        BUILD_CHECK(CVodeSetLinSysFn(sim->mem, cv_linsys) == CV_SUCCESS, "CVodeSetLinSysFn failed");

    if (sim->nroots > 0) {
        sim->rootdir = calloc((size_t)sim->nroots, sizeof *sim->rootdir);
        sim->rootsfound = calloc((size_t)sim->nroots, sizeof *sim->rootsfound);
        sim->mask = calloc((size_t)sim->nroots, sizeof *sim->mask);
        BUILD_CHECK(sim->rootdir && sim->rootsfound && sim->mask, "out of memory (roots)");
        for (int k = 0; k < sim->ngroups; k++)
            for (int i = 0; i < sim->groups[k].ng; i++)
                sim->rootdir[sim->groups[k].g0 + i] = sim->groups[k].dir[i];
        BUILD_CHECK(CVodeRootInit(sim->mem, sim->nroots, cv_roots) == CV_SUCCESS, "CVodeRootInit failed");
        BUILD_CHECK(CVodeSetRootDirection(sim->mem, sim->rootdir) == CV_SUCCESS, "CVodeSetRootDirection failed");
        CVodeSetNoInactiveRootWarn(sim->mem);
    }

    sim->y0 = malloc((size_t)n * sizeof *sim->y0);
    BUILD_CHECK(sim->y0 != NULL, "out of memory");
    if (sim->hist_on) {
        size_t per = (size_t)(2 * n + 1) * sizeof(double);
        long cap = 256;
        if (hmax > 0.0) {
            double want = 2.0 * ceil(sim->hist_keep / hmax) + 64.0;
            cap = want > 65536.0 ? 65536 : (long)want;
        }
        sim->h_max = HW_SIM_HISTORY_MAX_BYTES / (long)per;
        if (sim->h_max < 1024)
            sim->h_max = 1024;
        if (cap > sim->h_max)
            cap = sim->h_max;
        sim->h_cap = cap;
        sim->h_t = malloc((size_t)cap * sizeof(double));
        sim->h_y = malloc((size_t)cap * (size_t)n * sizeof(double));
        sim->h_f = malloc((size_t)cap * (size_t)n * sizeof(double));
        BUILD_CHECK(sim->h_t && sim->h_y && sim->h_f, "out of memory (history of %ld points)", cap);
    }
#undef BUILD_CHECK
    sim->built = 1;
    return 0;
}

/* ---- history ---------------------------------------------------------------------------------------- */

/* 0 <= i <= h_cap and h_head < h_cap, so one conditional subtraction wraps (no division: the
 * history search calls this ~7 times per delayed read). */
static long hidx(const hw_sim *sim, long i)
{
    long k = sim->h_head + i;
    return k >= sim->h_cap ? k - sim->h_cap : k;
}

static void hist_drop_oldest(hw_sim *sim)
{
    sim->h_head = (sim->h_head + 1) % sim->h_cap;
    sim->h_count--;
}

/* Grow the ring (called from the driver loop only, never from a callback); 0 or HW_ERR_NOMEM. */
static int hist_grow(hw_sim *sim)
{
    long nc = sim->h_cap * 2;
    if (nc > sim->h_max)
        nc = sim->h_max;
    if (nc <= sim->h_cap)
        return HW_ERR_LIMIT;
    const size_t n = (size_t)sim->n;
    double *t = malloc((size_t)nc * sizeof *t), *y = malloc((size_t)nc * n * sizeof *y),
           *f = malloc((size_t)nc * n * sizeof *f);
    if (!t || !y || !f) {
        free(t);
        free(y);
        free(f);
        return HW_ERR_NOMEM;
    }
    for (long i = 0; i < sim->h_count; i++) {
        long k = hidx(sim, i);
        t[i] = sim->h_t[k];
        memcpy(y + (size_t)i * n, sim->h_y + (size_t)k * n, n * sizeof *y);
        memcpy(f + (size_t)i * n, sim->h_f + (size_t)k * n, n * sizeof *f);
    }
    free(sim->h_t);
    free(sim->h_y);
    free(sim->h_f);
    sim->h_t = t;
    sim->h_y = y;
    sim->h_f = f;
    sim->h_cap = nc;
    sim->h_head = 0;
    return 0;
}

static void hist_push(hw_sim *sim, double t, const double *y, const double *f)
{
    if (!sim->hist_on)
        return;
    const size_t n = (size_t)sim->n;
    /* Drop what nobody may ask for any more: keep one point at or before t − keep. */
    while (sim->h_count >= 2 && sim->h_t[hidx(sim, 1)] <= t - sim->hist_keep)
        hist_drop_oldest(sim);
    if (sim->h_count == sim->h_cap && hist_grow(sim) != 0) {
        hist_drop_oldest(sim);
        sim->h_dropped++;
    }
    long k = hidx(sim, sim->h_count);
    sim->h_t[k] = t;
    memcpy(sim->h_y + (size_t)k * n, y, n * sizeof *y);
    memcpy(sim->h_f + (size_t)k * n, f, n * sizeof *f);
    sim->h_count++;
}

static inline long hist_find(const hw_sim *sim, double t);

/* The same by bisection (the reference; the search before issue 6's second driver pass). */
static long hist_find_bisect(const hw_sim *sim, double t)
{
    long lo = 0, hi = sim->h_count - 1; /* t_lo <= t < t_hi */
    while (hi - lo > 1) {
        long mid = lo + (hi - lo) / 2;
        if (sim->h_t[hidx(sim, mid)] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

int hw_sim_check_history_search(const hw_sim *sim, char *err, size_t nerr)
{
    if (sim == NULL || !sim->built || !sim->started || !sim->hist_on || sim->h_count < 2)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "hw_sim_check_history_search: no history of 2 points");
    const long cnt = sim->h_count;
    const double tf = sim->h_t[hidx(sim, 0)], tl = sim->h_t[hidx(sim, cnt - 1)];
    long nq = 0;
    for (long i = 0; i < cnt; i++) {
        const double ti = sim->h_t[hidx(sim, i)], tn = i + 1 < cnt ? sim->h_t[hidx(sim, i + 1)] : ti;
        /* each point, its neighbours in the doubles, the midpoint and the quarter points to the next */
        const double q[6] = {ti, nextafter(ti, -INFINITY), nextafter(ti, INFINITY), 0.5 * (ti + tn),
                             ti + 0.25 * (tn - ti), ti + 0.75 * (tn - ti)};
        for (int k = 0; k < 6; k++) {
            if (!(q[k] >= tf && q[k] < tl))
                continue; /* the cases hw_sim_history_eval answers before the search */
            long a = hist_find(sim, q[k]), b = hist_find_bisect(sim, q[k]);
            if (a != b)
                return hw_errorf(err, nerr, HW_ERR_NUMERIC,
                                 "hw_sim_check_history_search: t = %.17g: interval %ld, bisection %ld (of %ld "
                                 "points)", q[k], a, b, cnt);
            nq++;
        }
    }
    if (hist_find(sim, NAN) != hist_find_bisect(sim, NAN))
        return hw_errorf(err, nerr, HW_ERR_NUMERIC, "hw_sim_check_history_search: a NaN query differs");
    return nq > 0 ? 0 : hw_errorf(err, nerr, HW_ERR_NUMERIC, "hw_sim_check_history_search: no query tested");
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
/* Largest logical i with t_i <= t (the post-event point at an event time): the interval [i, i+1]
 * of a query with t_0 <= t < t_{count−1} (count >= 2).  The times do not decrease, so that i is
 * unique: start at the guess of a uniform spacing (the steps between t − delay and t vary
 * little: the guess is typically off by a point or two) and walk down while t_i > t, then up
 * while t_{i+1} <= t.  (A bisection, hist_find_bisect, costs ~log2(count) unpredictable
 * branches; hw_sim_check_history_search compares the two.) */
/* (inside the optimize pragma of hw_sim_history_eval and inlined there: a call costs ~0.3 % of
 * the walk) */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline long hist_find(const hw_sim *sim, double t)
{
    const long cnt = sim->h_count;
    const double tf = sim->h_t[hidx(sim, 0)], tl = sim->h_t[hidx(sim, cnt - 1)];
    double g = (t - tf) / (tl - tf) * (double)(cnt - 1);
    if (!(g >= 0.0)) /* (a NaN t: then lo = 0, as the bisection gives) */
        g = 0.0;
    long lo = g < (double)(cnt - 2) ? (long)g : cnt - 2;
    while (lo > 0 && sim->h_t[hidx(sim, lo)] > t)
        lo--;
    while (lo < cnt - 2 && sim->h_t[hidx(sim, lo + 1)] <= t)
        lo++;
    return lo;
}

int hw_sim_history_eval(const hw_sim *sim, double t, double *y)
{
    if (sim == NULL || y == NULL)
        return HW_ERR_INVALID;
    const int n = sim->n;
    if (!sim->built || !sim->started)
        return HW_ERR_INVALID;
    if (t < sim->t_start) {
        memcpy(y, sim->y0, (size_t)n * sizeof *y);
        return 0;
    }
    if (!sim->hist_on || sim->h_count == 0) {
        memcpy(y, NV_DATA_S(sim->y), (size_t)n * sizeof *y);
        return HW_ERR_INVALID;
    }
    long first = hidx(sim, 0), last = hidx(sim, sim->h_count - 1);
    if (t < sim->h_t[first]) {
        memcpy(y, sim->h_y + (size_t)first * n, (size_t)n * sizeof *y);
        return HW_ERR_INVALID;
    }
    double tl = sim->h_t[last];
    if (t >= tl) {
        memcpy(y, sim->h_y + (size_t)last * n, (size_t)n * sizeof *y);
        /* A query one rounding past the last accepted point is the last point. */
        double fuzz = 100.0 * SUN_UNIT_ROUNDOFF * (fabs(tl) + 1.0);
        return t <= tl + fuzz ? 0 : HW_ERR_INVALID;
    }
    const long lo = hist_find(sim, t);
    long a = hidx(sim, lo), b = hidx(sim, lo + 1);
    double t0 = sim->h_t[a], h = sim->h_t[b] - t0;
    const double *y0 = sim->h_y + (size_t)a * n, *y1 = sim->h_y + (size_t)b * n;
    const double *f0 = sim->h_f + (size_t)a * n, *f1 = sim->h_f + (size_t)b * n;
    double s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s, h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
    for (int i = 0; i < n; i++)
        y[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    return 0;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

/* ---- running ----------------------------------------------------------------------------------------- */

static void bank_counters(hw_sim *sim)
{
    long v;
    hw_sim_bank *b = &sim->bank;
    if (CVodeGetNumSteps(sim->mem, &v) == CV_SUCCESS)
        b->steps += v;
    if (CVodeGetNumRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b->rhs += v;
    if (CVodeGetNumLinRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b->rhs_ls += v;
    if (CVodeGetNumJacEvals(sim->mem, &v) == CV_SUCCESS)
        b->jac += v;
    if (CVodeGetNumLinSolvSetups(sim->mem, &v) == CV_SUCCESS)
        b->setups += v;
    if (CVodeGetNumNonlinSolvIters(sim->mem, &v) == CV_SUCCESS)
        b->iters += v;
    if (CVodeGetNumErrTestFails(sim->mem, &v) == CV_SUCCESS)
        b->etf += v;
    if (CVodeGetNumNonlinSolvConvFails(sim->mem, &v) == CV_SUCCESS)
        b->ncf += v;
}

static long total_steps(const hw_sim *sim)
{
    long v = 0;
    CVodeGetNumSteps(sim->mem, &v);
    return sim->bank.steps + v;
}

int hw_sim_start(hw_sim *sim, double t0, const double *y0)
{
    if (sim == NULL || y0 == NULL || sim->n == 0 || !isfinite(t0)) {
        if (sim)
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: %s",
                    sim->n == 0 ? "no state parts registered" : "invalid arguments");
        return HW_ERR_INVALID;
    }
    for (int i = 0; i < sim->n; i++)
        if (!isfinite(y0[i])) {
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: initial state y[%d] (part %s) is non-finite", i,
                    part_of(sim, i));
            return HW_ERR_NONFINITE;
        }
    sim->msg[0] = sim->cvmsg[0] = sim->cbmsg[0] = '\0';
    sim->fail_flag = 0;
    if (!sim->built) {
        int st = build(sim, t0, y0, sim->msg, sizeof sim->msg);
        if (st)
            return st;
    } else {
        memcpy(NV_DATA_S(sim->y), y0, (size_t)sim->n * sizeof *y0);
        if (CVodeReInit(sim->mem, t0, sim->y) != CV_SUCCESS) {
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: CVodeReInit failed: %s", sim->cvmsg);
            return HW_ERR_SOLVER;
        }
    }
    memcpy(sim->y0, y0, (size_t)sim->n * sizeof *y0);
    sim->t_start = t0;
    sim->t = t0;
    sim->out_k = 0;
    memset(&sim->bank, 0, sizeof sim->bank);
    sim->fd_rhs = sim->extra_rhs = sim->events = sim->reinits = sim->outputs = 0;
    sim->roots_ignored = sim->warnings = 0;
    sim->time_rhs = sim->time_jac = sim->time_lin = sim->time_events = sim->time_total = 0.0;
    sim->tk_rhs = sim->tk_jac = sim->tk_lin = sim->tk_events = 0;
    sim->h_head = sim->h_count = sim->h_dropped = 0;
    sim->mask_t = -INFINITY;
    sim->mask_win = 0.0;
    for (int i = 0; i < sim->nroots; i++)
        sim->mask[i] = 0;
    sim->failed = 0;
    sim->started = 1;
    if (sim->hist_on) {
        double *f = NV_DATA_S(sim->tmp);
        int r = cv_rhs(t0, sim->y, sim->tmp, sim);
        sim->extra_rhs++;
        if (r != 0) {
            sim->started = 0;
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: right-hand side failed at the initial state: %s",
                    sim->cbmsg);
            return HW_ERR_SOLVER;
        }
        hist_push(sim, t0, y0, f);
    }
    return 0;
}

/* Emit every output time t0 + k·dt <= t (from the current step's interpolant). */
static int emit_outputs(hw_sim *sim, double t)
{
    if (sim->out_fn == NULL)
        return HW_SIM_CONTINUE;
    double fuzz = 100.0 * SUN_UNIT_ROUNDOFF * (fabs(t) + fabs(sim->out_dt));
    for (;;) {
        double tk = sim->t_start + (double)sim->out_k * sim->out_dt;
        if (tk > t + fuzz)
            return HW_SIM_CONTINUE;
        const double *yk;
        if (sim->out_k == 0 && sim->outputs == 0 && tk == sim->t_start) {
            yk = sim->y0;
        } else {
            if (CVodeGetDky(sim->mem, fmin(tk, t), 0, sim->tmp2) != CV_SUCCESS)
                return fail(sim, 0, "cannot interpolate the output at t = %.17g: %s", tk, sim->cvmsg);
            yk = NV_DATA_S(sim->tmp2);
        }
        sim->out_k++;
        sim->outputs++;
        if (sim->out_fn(tk, yk, sim->out_user) != 0)
            return HW_SIM_STOP;
    }
}

/* Record the accepted point (t, y) in the history with ẏ from the interpolant. */
static int record_step(hw_sim *sim, double t)
{
    if (!sim->hist_on)
        return 0;
    if (CVodeGetDky(sim->mem, t, 1, sim->tmp) != CV_SUCCESS) {
        fail(sim, 0, "cannot interpolate the derivative at t = %.17g: %s", t, sim->cvmsg);
        return -1;
    }
    hist_push(sim, t, NV_DATA_S(sim->y), NV_DATA_S(sim->tmp));
    return 0;
}

static int handle_root(hw_sim *sim, double t)
{
    if (CVodeGetRootInfo(sim->mem, sim->rootsfound) != CV_SUCCESS)
        return fail(sim, 0, "CVodeGetRootInfo failed at t = %.17g", t);
    /* Re-fire guard (file comment). */
    int any = 0;
    for (int i = 0; i < sim->nroots; i++) {
        if (sim->rootsfound[i] != 0 && sim->mask[i] && t - sim->mask_t <= sim->mask_win) {
            sim->rootsfound[i] = 0;
            sim->roots_ignored++;
        }
        any |= sim->rootsfound[i] != 0;
    }
    if (!any)
        return HW_SIM_CONTINUE;

    /* An output callback asking to stop does not skip the event: it is handled first. */
    int st = emit_outputs(sim, t);
    if (st == HW_SIM_FAILED)
        return st;
    int stop = st == HW_SIM_STOP;
    if (record_step(sim, t) != 0)
        return HW_SIM_FAILED;
    hw_ticks te = sim->cfg.profile ? prof_ticks() : 0;
    double *y = NV_DATA_S(sim->y);
    int unchanged = 1; /* every fired handler returned HW_SIM_UNCHANGED */
    for (int k = 0; k < sim->ngroups; k++) {
        const hw_sim_group *g = &sim->groups[k];
        int fired = 0;
        for (int i = 0; i < g->ng; i++)
            fired |= sim->rootsfound[g->g0 + i] != 0;
        if (!fired)
            continue;
        int r = g->handler(t, y, sim->rootsfound + g->g0, g->user);
        if (r < 0) {
            if (sim->cfg.profile)
                sim->tk_events += prof_ticks() - te;
            return fail(sim, 0, "event handler of group %d returned %d (%s) at t = %.17g", k, r,
                        hw_status_string(r), t);
        }
        if (r == HW_SIM_STOP)
            stop = 1;
        if (r != HW_SIM_UNCHANGED)
            unchanged = 0;
    }
    if (sim->cfg.profile)
        sim->tk_events += prof_ticks() - te;
    sim->events++;
    if (unchanged) {
        /* Nothing the RHS reads changed: CVODE continues from its own state (its next one-step
         * call returns the step end t_n > t it had already reached; CVODE's root finding handles
         * the root at t itself).  The pre-event history point above stays; no post-event one. */
        sim->t = t;
        if (sim->step_fn && sim->step_fn(t, y, sim->step_user) != 0)
            stop = 1;
        return stop ? HW_SIM_STOP : HW_SIM_CONTINUE;
    }
    for (int i = 0; i < sim->n; i++)
        if (!isfinite(y[i]))
            return fail(sim, 0, "event handler left a non-finite state y[%d] (part %s) at t = %.17g", i,
                        part_of(sim, i), t);
    if (sim->hist_on) {
        int r = cv_rhs(t, sim->y, sim->tmp, sim);
        sim->extra_rhs++;
        if (r != 0)
            return fail(sim, 0, "right-hand side failed after the event at t = %.17g", t);
        hist_push(sim, t, y, NV_DATA_S(sim->tmp));
    }
    double hlast = 0.0;
    CVodeGetLastStep(sim->mem, &hlast);
    bank_counters(sim);
    int fl = CVodeReInit(sim->mem, t, sim->y);
    if (fl != CV_SUCCESS)
        return fail(sim, fl, "in CVodeReInit at t = %.17g", t);
    sim->reinits++;
    for (int i = 0; i < sim->nroots; i++)
        sim->mask[i] = sim->rootsfound[i] != 0;
    sim->mask_t = t;
    sim->mask_win = 1000.0 * SUN_UNIT_ROUNDOFF * (fabs(t) + fabs(hlast));
    sim->t = t;
    if (sim->step_fn && sim->step_fn(t, y, sim->step_user) != 0)
        stop = 1;
    return stop ? HW_SIM_STOP : HW_SIM_CONTINUE;
}

int hw_sim_run(hw_sim *sim, double t_end)
{
    if (sim == NULL)
        return HW_SIM_FAILED;
    if (!sim->started)
        return fail(sim, 0, "hw_sim_run: hw_sim_start was not called (or failed)");
    if (sim->failed)
        return HW_SIM_FAILED; /* keep the first message; restart with hw_sim_start */
    if (!isfinite(t_end))
        return fail(sim, 0, "hw_sim_run: t_end = %g is not finite", t_end);
    double wt = wall_now();
    hw_ticks kt = prof_ticks();
    int outcome = HW_SIM_REACHED_END;
    sim->cbmsg[0] = sim->cvmsg[0] = '\0';
    if (sim->out_k == 0 && sim->outputs == 0) {
        int st = emit_outputs(sim, sim->t);
        if (st != HW_SIM_CONTINUE) {
            outcome = st == HW_SIM_STOP ? HW_SIM_STOPPED : HW_SIM_FAILED;
            goto done;
        }
    }
    if (t_end <= sim->t)
        goto done;
    long steps0 = total_steps(sim);
    double tstop_set = (double)NAN;
    int stalled = 0;
    for (;;) {
        if (!(tstop_set == t_end)) {
            int fl = CVodeSetStopTime(sim->mem, t_end);
            if (fl != CV_SUCCESS) {
                outcome = fail(sim, fl, "in CVodeSetStopTime(%.17g)", t_end);
                goto done;
            }
            tstop_set = t_end;
        }
        if (sim->cfg.max_steps > 0 && total_steps(sim) - steps0 >= sim->cfg.max_steps) {
            outcome = fail(sim, 0, "max_steps (%ld) reached at t = %.17g before t_end = %.17g", sim->cfg.max_steps,
                           sim->t, t_end);
            goto done;
        }
        double tret = sim->t;
        int fl = CVode(sim->mem, t_end, sim->y, &tret, CV_ONE_STEP);
        if (fl < 0) {
            outcome = fail(sim, fl, "at t = %.17g", tret);
            goto done;
        }
        if (fl == CV_ROOT_RETURN) {
            long reinits = sim->reinits;
            int st = handle_root(sim, tret);
            if (st == HW_SIM_FAILED) {
                outcome = HW_SIM_FAILED;
                goto done;
            }
            if (sim->reinits != reinits)
                tstop_set = (double)NAN; /* set the stop time again after a re-initialisation */
            if (st == HW_SIM_STOP) {
                outcome = HW_SIM_STOPPED;
                goto done;
            }
            continue;
        }
        /* An accepted step (CV_SUCCESS) or the stop time (CV_TSTOP_RETURN).  Stall guard: steps that
         * no longer move t (h below the resolution of t, e.g. a step pinned against a recoverable
         * RHS failure) would loop forever when max_steps is 0. */
        if (fl == CV_SUCCESS && tret - sim->t <= 4.0 * SUN_UNIT_ROUNDOFF * fabs(tret)) {
            if (++stalled >= 5) {
                double hl = 0.0;
                CVodeGetLastStep(sim->mem, &hl);
                outcome = fail(sim, 0, "integration stalled at t = %.17g (step %.3g below the resolution of t)",
                               tret, hl);
                goto done;
            }
        } else {
            stalled = 0;
        }
        sim->t = tret;
        int st = emit_outputs(sim, tret);
        if (st == HW_SIM_FAILED) {
            outcome = HW_SIM_FAILED;
            goto done;
        }
        if (record_step(sim, tret) != 0) {
            outcome = HW_SIM_FAILED;
            goto done;
        }
        if (st == HW_SIM_STOP) {
            outcome = HW_SIM_STOPPED;
            goto done;
        }
        if (sim->step_fn && sim->step_fn(tret, NV_DATA_S(sim->y), sim->step_user) != 0) {
            outcome = HW_SIM_STOPPED;
            goto done;
        }
        if (fl == CV_TSTOP_RETURN || tret >= t_end)
            break;
    }
done:;
    double dw = wall_now() - wt;
    hw_ticks dk = prof_ticks() - kt;
    sim->time_total += dw;
    if (sim->cfg.profile) {
        /* ticks → s over this run (ticks from hw_sim_start's RHS call are converted here too) */
        double spt = dk > 0 ? dw / (double)dk : 0.0;
        sim->time_rhs += (double)sim->tk_rhs * spt;
        sim->time_jac += (double)sim->tk_jac * spt;
        sim->time_lin += (double)sim->tk_lin * spt;
        sim->time_events += (double)sim->tk_events * spt;
        sim->tk_rhs = sim->tk_jac = sim->tk_lin = sim->tk_events = 0;
    }
    return outcome;
}

int hw_sim_weighted_errors(hw_sim *sim, double *e)
{
    if (sim == NULL || e == NULL || !sim->started)
        return HW_ERR_INVALID;
    if (sim->reinits > 0 && sim->t == sim->mask_t) {
        /* just re-initialised: CVODE holds no error estimate */
        for (int i = 0; i < sim->n; i++)
            e[i] = 0.0;
        return HW_OK;
    }
    if (CVodeGetEstLocalErrors(sim->mem, sim->tmp) != CV_SUCCESS ||
        CVodeGetErrWeights(sim->mem, sim->tmp2) != CV_SUCCESS)
        return HW_ERR_INVALID;
    const double *le = NV_DATA_S(sim->tmp), *w = NV_DATA_S(sim->tmp2);
    for (int i = 0; i < sim->n; i++)
        e[i] = fabs(le[i] * w[i]);
    return HW_OK;
}

double hw_sim_time(const hw_sim *sim)
{
    return sim ? sim->t : (double)NAN;
}

const double *hw_sim_state(const hw_sim *sim)
{
    if (sim == NULL || !sim->built)
        return NULL;
    return NV_DATA_S(sim->y);
}

void hw_sim_get_stats(const hw_sim *sim, hw_sim_stats *st)
{
    if (st == NULL)
        return;
    memset(st, 0, sizeof *st);
    if (sim == NULL || !sim->built)
        return;
    hw_sim_bank b = sim->bank;
    long v;
    if (CVodeGetNumSteps(sim->mem, &v) == CV_SUCCESS)
        b.steps += v;
    if (CVodeGetNumRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b.rhs += v;
    if (CVodeGetNumLinRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b.rhs_ls += v;
    if (CVodeGetNumJacEvals(sim->mem, &v) == CV_SUCCESS)
        b.jac += v;
    if (CVodeGetNumLinSolvSetups(sim->mem, &v) == CV_SUCCESS)
        b.setups += v;
    if (CVodeGetNumNonlinSolvIters(sim->mem, &v) == CV_SUCCESS)
        b.iters += v;
    if (CVodeGetNumErrTestFails(sim->mem, &v) == CV_SUCCESS)
        b.etf += v;
    if (CVodeGetNumNonlinSolvConvFails(sim->mem, &v) == CV_SUCCESS)
        b.ncf += v;
    st->steps = b.steps;
    st->rhs_evals = b.rhs + sim->extra_rhs;
    st->rhs_evals_jac = sim->cfg.solver == HW_SOLVER_KLU ? sim->fd_rhs : b.rhs_ls;
    st->jac_evals = b.jac;
    st->lin_setups = b.setups;
    st->lin_solves = b.iters;
    st->err_test_fails = b.etf;
    st->conv_fails = b.ncf;
    st->events = sim->events;
    st->reinits = sim->reinits;
    st->outputs = sim->outputs;
    int q = 0;
    double h = 0.0;
    CVodeGetLastOrder(sim->mem, &q);
    CVodeGetLastStep(sim->mem, &h);
    st->last_order = q;
    st->last_step = h;
    st->time_rhs = sim->time_rhs;
    st->time_jac = sim->time_jac;
    st->time_lin = sim->time_lin;
    st->time_events = sim->time_events;
    st->time_total = sim->time_total;
    st->jac_colors = sim->cfg.solver == HW_SOLVER_KLU ? sim->ncolors : 0;
    st->roots_ignored = sim->roots_ignored;
    st->history_points = sim->hist_on ? sim->h_count : 0;
    st->history_dropped = sim->h_dropped;
    st->warnings = sim->warnings;
    if (sim->els) {
        st->lin_peeled = sim->els->e.m;
        st->lin_core = sim->els->e.k;
        st->lin_fallbacks = sim->els->fallbacks;
    }
}

const char *hw_sim_message(const hw_sim *sim)
{
    return sim ? sim->msg : "";
}

hw_sim_failure hw_sim_failure_kind(const hw_sim *sim)
{
    if (sim == NULL || !sim->failed)
        return HW_SIM_FAIL_NONE;
    switch (sim->fail_flag) {
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
        return HW_SIM_FAIL_RHS;
    default:
        return HW_SIM_FAIL_OTHER;
    }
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

/* ---- self-check of the vector kernels (hw_sim_check_vector_ops) ------------------------------------ */

/* Bitwise comparison of two arrays. */
static int same_bits(const double *a, const double *b, sunindextype n)
{
    return memcmp(a, b, (size_t)n * sizeof *a) == 0;
}

int hw_sim_check_vector_ops(int n, unsigned seed, char *err, size_t nerr)
{
    if (n < 1 || n > 4096)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "hw_sim_check_vector_ops: n = %d, expected 1..4096", n);
    SUNContext ctx = NULL;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return hw_errorf(err, nerr, HW_ERR_SOLVER, "hw_sim_check_vector_ops: SUNContext_Create failed");
    /* L*: the library's kernels (reference); M*: ours.  Inputs x, y, w; outputs z. */
    N_Vector L[4] = {NULL}, M[4] = {NULL};
    int bad = 0, st = 0;
    char what[160] = "";
    for (int k = 0; k < 4; k++) {
        L[k] = N_VNew_Serial(n, ctx);
        M[k] = N_VNew_Serial(n, ctx);
        if (L[k] == NULL || M[k] == NULL) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_vector_ops: out of memory");
            goto out;
        }
        nv_install(M[k]);
    }
    /* scalars that select every special case of N_VLinearSum and N_VScale, and plain ones */
    static const double sc[] = {1.0, -1.0, 0.0, 2.0, -2.0, 0.3, -0.3, 1e-300, 7.5e10};
    const int nsc = (int)(sizeof sc / sizeof sc[0]);
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 8; trial++) {
        /* inputs: mixed magnitudes and signs, some exact zeros, ±0 */
        for (int k = 0; k < 3; k++) {
            double *l = NV_DATA_S(L[k]), *m = NV_DATA_S(M[k]);
            for (int i = 0; i < n; i++) {
                s = s * 1103515245u + 12345u;
                double u = (double)((s >> 8) & 0xffffff) / 16777216.0;
                s = s * 1103515245u + 12345u;
                int e = (int)((s >> 8) % 41) - 20;
                double v = (u - 0.5) * pow(10.0, e);
                if (k == 2)
                    v = fabs(v) + 1e-3; /* weights: positive */
                if ((s >> 4) % 17 == 0)
                    v = (s >> 5) % 2 ? 0.0 : -0.0;
                l[i] = m[i] = v;
            }
        }
#define CHECK_VEC(name, kz)                                                                            \
    do {                                                                                               \
        if (!same_bits(NV_DATA_S(L[kz]), NV_DATA_S(M[kz]), n) && bad++ == 0)         \
            snprintf(what, sizeof what, "%s (trial %d, a = %g, b = %g)", name, trial, a, b);           \
    } while (0)
#define CHECK_VAL(name, lv, mv)                                                                        \
    do {                                                                                               \
        double lv_ = (lv), mv_ = (mv);                                                                 \
        if (memcmp(&lv_, &mv_, sizeof lv_) != 0 && bad++ == 0)                                         \
            snprintf(what, sizeof what, "%s (trial %d)", name, trial);                                 \
    } while (0)
        double a = 0.0, b = 0.0;
        /* copy of the inputs so that aliased calls start from the same data */
        double *x0 = malloc((size_t)n * 2 * sizeof *x0);
        if (x0 == NULL) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_vector_ops: out of memory");
            goto out;
        }
        memcpy(x0, NV_DATA_S(L[0]), (size_t)n * sizeof *x0);
        memcpy(x0 + n, NV_DATA_S(L[1]), (size_t)n * sizeof *x0);
        for (int ia = 0; ia < nsc; ia++)
            for (int ib = 0; ib < nsc; ib++)
                for (int alias = 0; alias < 3; alias++) { /* z separate, z = x, z = y */
                    a = sc[ia];
                    b = sc[ib];
                    for (int k = 0; k < 2; k++) {
                        memcpy(NV_DATA_S(L[k]), x0 + (size_t)k * n, (size_t)n * sizeof *x0);
                        memcpy(NV_DATA_S(M[k]), x0 + (size_t)k * n, (size_t)n * sizeof *x0);
                    }
                    int kz = alias == 0 ? 3 : alias - 1;
                    N_VLinearSum_Serial(a, L[0], b, L[1], L[kz]);
                    M[0]->ops->nvlinearsum(a, M[0], b, M[1], M[kz]);
                    CHECK_VEC("N_VLinearSum", kz);
                    if (ib == 0 && alias < 2) {
                        N_VScale_Serial(a, L[0], L[alias == 0 ? 3 : 0]);
                        M[0]->ops->nvscale(a, M[0], M[alias == 0 ? 3 : 0]);
                        CHECK_VEC("N_VScale", alias == 0 ? 3 : 0);
                    }
                }
        memcpy(NV_DATA_S(L[0]), x0, (size_t)n * sizeof *x0);
        memcpy(NV_DATA_S(M[0]), x0, (size_t)n * sizeof *x0);
        free(x0);
        a = b = 0.0;
        N_VConst_Serial(0.37, L[3]);
        M[0]->ops->nvconst(0.37, M[3]);
        CHECK_VEC("N_VConst", 3);
        N_VProd_Serial(L[0], L[1], L[3]);
        M[0]->ops->nvprod(M[0], M[1], M[3]);
        CHECK_VEC("N_VProd", 3);
        N_VDiv_Serial(L[0], L[2], L[3]);
        M[0]->ops->nvdiv(M[0], M[2], M[3]);
        CHECK_VEC("N_VDiv", 3);
        N_VAbs_Serial(L[0], L[3]);
        M[0]->ops->nvabs(M[0], M[3]);
        CHECK_VEC("N_VAbs", 3);
        N_VInv_Serial(L[2], L[3]);
        M[0]->ops->nvinv(M[2], M[3]);
        CHECK_VEC("N_VInv", 3);
        N_VAddConst_Serial(L[0], -0.25, L[3]);
        M[0]->ops->nvaddconst(M[0], -0.25, M[3]);
        CHECK_VEC("N_VAddConst", 3);
        CHECK_VAL("N_VDotProd", N_VDotProd_Serial(L[0], L[1]), M[0]->ops->nvdotprod(M[0], M[1]));
        CHECK_VAL("N_VMaxNorm", N_VMaxNorm_Serial(L[0]), M[0]->ops->nvmaxnorm(M[0]));
        CHECK_VAL("N_VMin", N_VMin_Serial(L[0]), M[0]->ops->nvmin(M[0]));
        CHECK_VAL("N_VWrmsNorm", N_VWrmsNorm_Serial(L[0], L[2]), M[0]->ops->nvwrmsnorm(M[0], M[2]));
        CHECK_VAL("N_VWSqrSumLocal", N_VWSqrSumLocal_Serial(L[0], L[2]), M[0]->ops->nvwsqrsumlocal(M[0], M[2]));
        /* the mask: the sign of y */
        CHECK_VAL("N_VWrmsNormMask", N_VWrmsNormMask_Serial(L[0], L[2], L[1]),
                  M[0]->ops->nvwrmsnormmask(M[0], M[2], M[1]));
        CHECK_VAL("N_VWSqrSumMaskLocal", N_VWSqrSumMaskLocal_Serial(L[0], L[2], L[1]),
                  M[0]->ops->nvwsqrsummasklocal(M[0], M[2], M[1]));
        /* the zero vector: WrmsNorm's sqrt guard */
        N_VConst_Serial(0.0, L[3]);
        M[0]->ops->nvconst(0.0, M[3]);
        CHECK_VAL("N_VWrmsNorm(0)", N_VWrmsNorm_Serial(L[3], L[2]), M[0]->ops->nvwrmsnorm(M[3], M[2]));
#undef CHECK_VEC
#undef CHECK_VAL
    }
    if (bad)
        st = hw_errorf(err, nerr, HW_ERR_NUMERIC, "hw_sim_check_vector_ops: %d results differ from the library's; "
                       "first: %s", bad, what);
out:
    for (int k = 0; k < 4; k++) {
        if (L[k])
            N_VDestroy(L[k]);
        if (M[k])
            N_VDestroy(M[k]);
    }
    SUNContext_Free(&ctx);
    return st;
}

/* ---- self-check of the static elimination (hw_sim_check_elimination) ------------------------------ */

static unsigned lcg(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (*s >> 8) & 0xffffffu;
}

int hw_sim_check_elimination(int n, unsigned seed, char *err, size_t nerr)
{
    if (n < 2 || n > HW_ELIM_MAX_N)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "hw_sim_check_elimination: n = %d, expected 2..%d", n,
                         HW_ELIM_MAX_N);
    const size_t nn = (size_t)n * (size_t)n;
    unsigned char *P = malloc(nn);
    sunindextype *cp = malloc((size_t)(n + 1) * sizeof *cp), *rv = malloc(nn * sizeof *rv);
    double *a = malloc(nn * sizeof *a), *x = malloc((size_t)n * sizeof *x), *b = malloc((size_t)n * sizeof *b),
           *r = malloc((size_t)n * sizeof *r);
    int st = 0, used = 0, refused = 0;
    hw_elim e;
    memset(&e, 0, sizeof e);
    if (!P || !cp || !rv || !a || !x || !b || !r) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_elimination: out of memory");
        goto out;
    }
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 24 && st == 0; trial++) {
        /* a pattern like a model's: a dense core of c variables (c = 1..8), every entry else with
         * probability 1/4 (n < 8) or 2/n (about two couplings per row), plus the diagonal */
        int c = 1 + (int)(lcg(&s) % 8u);
        if (c > n)
            c = n;
        unsigned odds = n < 8 ? 4u : (unsigned)n / 2u;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                P[(size_t)j * n + i] = (unsigned char)(i == j || (i < c && j < c) || lcg(&s) % odds == 0);
        long nnz = 0;
        for (int j = 0; j < n; j++) {
            cp[j] = nnz;
            for (int i = 0; i < n; i++)
                if (P[(size_t)j * n + i]) {
                    rv[nnz] = i;
                    /* values in [-1, 1], no diagonal dominance (the core needs its pivoting), the
                     * diagonal kept away from 0 so that most static pivots pass */
                    double v = (double)lcg(&s) / 8388608.0 - 1.0;
                    a[nnz++] = i == j ? (v < 0 ? v - 0.5 : v + 0.5) : v;
                }
        }
        cp[n] = nnz;
        int bl = elim_build(&e, n, cp, rv);
        if (bl < 0) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_elimination: out of memory");
            break;
        }
        if (bl == 0)
            continue;
        if (elim_factor(&e, a) != 0) {
            refused++;
        } else {
            used++;
            for (int i = 0; i < n; i++)
                b[i] = x[i] = (double)lcg(&s) / 8388608.0 - 1.0;
            elim_solve(&e, x);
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
                               "hw_sim_check_elimination: trial %d (n %d, %d eliminated, core %d): backward "
                               "error %.3g", trial, n, e.m, e.k, rn / (an * xn + bn));
        }
        /* a tiny static pivot with updates through it must be refused (KLU takes that set-up) */
        for (int jj = 0; jj < e.m && st == 0; jj++)
            if (e.lptr[jj + 1] > e.lptr[jj] && e.uptr[jj + 1] > e.uptr[jj]) {
                double keep = a[e.dpos[jj]];
                a[e.dpos[jj]] = 1e-13;
                a[e.lpos[e.lptr[jj]]] = 1.0;
                a[e.upos[e.uptr[jj]]] = 1.0;
                if (elim_factor(&e, a) == 0)
                    st = hw_errorf(err, nerr, HW_ERR_NUMERIC,
                                   "hw_sim_check_elimination: trial %d: a pivot of 1e-13 with unit entries "
                                   "through it was accepted", trial);
                a[e.dpos[jj]] = keep;
                break;
            }
        elim_free(&e);
    }
    if (st == 0 && used == 0)
        st = hw_errorf(err, nerr, HW_ERR_NUMERIC,
                       "hw_sim_check_elimination: no trial used the static elimination (%d refused)", refused);
out:
    elim_free(&e);
    free(P);
    free(cp);
    free(rv);
    free(a);
    free(x);
    free(b);
    free(r);
    return st;
}

/* ---- self-check of the dense-path replacements (hw_sim_check_dense_ops) ---------------------------- */

int hw_sim_check_dense_ops(int n, unsigned seed, char *err, size_t nerr)
{
    if (n < 1 || n > 512)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "hw_sim_check_dense_ops: n = %d, expected 1..512", n);
    SUNContext ctx = NULL;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return hw_errorf(err, nerr, HW_ERR_SOLVER, "hw_sim_check_dense_ops: SUNContext_Create failed");
    /* L*: library objects (reference), M*: with our operations */
    SUNMatrix LA = SUNDenseMatrix(n, n, ctx), MA = SUNDenseMatrix(n, n, ctx), LB = NULL, MB = NULL;
    N_Vector Lx = N_VNew_Serial(n, ctx), Mx = N_VNew_Serial(n, ctx), bv = N_VNew_Serial(n, ctx);
    SUNLinearSolver LS = NULL, MS = NULL;
    int st = 0;
    if (LA && MA && Lx && Mx && bv) {
        LS = SUNLinSol_Dense(Lx, LA, ctx);
        MS = SUNLinSol_Dense(Mx, MA, ctx);
    }
    if (!LS || !MS) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_dense_ops: out of memory");
        goto out;
    }
    dm_install(MA);
    nv_install(Mx);
    MS->ops->setup = dn_setup;
    MS->ops->solve = dn_solve;
    LB = SUNMatClone(LA);
    MB = SUNMatClone(MA); /* dm_clone: our operations on the clone too */
    if (!LB || !MB || MB->ops->copy != dm_copy) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "hw_sim_check_dense_ops: clone failed or lost the operations");
        goto out;
    }
    const size_t nn = (size_t)n * (size_t)n;
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 12 && st == 0; trial++) {
        double *la = SM_DATA_D(LA), *ma = SM_DATA_D(MA), *b = NV_DATA_S(bv);
        for (size_t q = 0; q < nn; q++) {
            double v = (double)lcg(&s) / 8388608.0 - 1.0;
            if (lcg(&s) % 7u == 0)
                v = 0.0; /* exact zeros: the a_kj = 0 skips */
            la[q] = ma[q] = v;
        }
        for (int i = 0; i < n; i++)
            b[i] = (double)lcg(&s) / 8388608.0 - 1.0;
        const char *what = NULL;
        /* matrix operations: copy out, scale-add-identity, copy back, zero */
        SUNMatCopy(LA, LB);
        SUNMatCopy(MA, MB);
        SUNMatScaleAddI(-0.37 * (trial + 1), LB);
        SUNMatScaleAddI(-0.37 * (trial + 1), MB);
        if (memcmp(SM_DATA_D(LB), SM_DATA_D(MB), nn * sizeof(double)) != 0)
            what = "SUNMatCopy + SUNMatScaleAddI";
        SUNMatCopy(LB, LA);
        SUNMatCopy(MB, MA);
        if (!what && memcmp(la, ma, nn * sizeof(double)) != 0)
            what = "SUNMatCopy";
        if (trial == 11 && n > 1) /* a singular matrix: a zero column */
            for (int i = 0; i < n; i++)
                la[(size_t)(n / 2) * n + i] = ma[(size_t)(n / 2) * n + i] = 0.0;
        int rl = SUNLinSolSetup(LS, LA), rm = SUNLinSolSetup(MS, MA);
        if (!what && (rl != rm || SUNLinSolLastFlag(LS) != SUNLinSolLastFlag(MS)))
            what = "the set-up's return value";
        if (!what && memcmp(la, ma, nn * sizeof(double)) != 0)
            what = "the LU factors";
        if (!what && rl == 0) {
            SUNLinSolSolve(LS, LA, Lx, bv, 0.0);
            SUNLinSolSolve(MS, MA, Mx, bv, 0.0);
            if (memcmp(NV_DATA_S(Lx), NV_DATA_S(Mx), (size_t)n * sizeof(double)) != 0)
                what = "the solve";
        }
        if (!what && trial == 11 && n > 1 && rl == 0)
            what = "the singular matrix (not refused)";
        SUNMatZero(LB);
        SUNMatZero(MB);
        if (!what && memcmp(SM_DATA_D(LB), SM_DATA_D(MB), nn * sizeof(double)) != 0)
            what = "SUNMatZero";
        if (what)
            st = hw_errorf(err, nerr, HW_ERR_NUMERIC, "hw_sim_check_dense_ops: n = %d, trial %d: %s differs from "
                           "the library's", n, trial, what);
    }
out:
    if (LS)
        SUNLinSolFree(LS);
    if (MS)
        SUNLinSolFree(MS);
    if (LA)
        SUNMatDestroy(LA);
    if (MA)
        SUNMatDestroy(MA);
    if (LB)
        SUNMatDestroy(LB);
    if (MB)
        SUNMatDestroy(MB);
    if (Lx)
        N_VDestroy(Lx);
    if (Mx)
        N_VDestroy(Mx);
    if (bv)
        N_VDestroy(bv);
    SUNContext_Free(&ctx);
    return st;
}
