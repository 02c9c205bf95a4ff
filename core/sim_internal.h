/* hillwalk — what the integrator's files share.  Private: included by core/sim*.c and by the
 * integrator's white-box tests (test/test_sim_*.c), never by another module; the API is core/sim.h.
 *
 * The integrator is cut by concern, one job per file:
 *   sim.c          the driver: set-up, the CVODE objects, start / run, events and re-initialisation,
 *                  output sampling, statistics, profiling
 *   sim_jac.c      the Jacobian pattern and its column colouring, the coloured finite-difference
 *                  Jacobian and the Newton matrix for KLU, the pattern diagnostic
 *   sim_elim.c     static elimination with a dense core (a linear solver around KLU)
 *   sim_dense.c    the dense path's LU and matrix operations (SUNDIALS' algorithms, built here)
 *   sim_vec.c      the serial vector kernels (SUNDIALS' algorithms, built here)
 *   sim_history.c  the history of accepted steps and its interpolation (delayed feedback)
 * The cut follows the calls: the driver calls the other files when it builds and once per step or
 * event; every hot loop (a vector kernel, an elimination solve, a history lookup, a Jacobian) sits in
 * one file together with the helpers it inlines and is entered through a SUNDIALS ops table, a CVODE
 * callback or hw_sim_history_eval, calls that were never inlined.  The one call between files inside
 * a hot path, the Jacobian's RHS call per colour (hw_sim_cv_rhs), was an out-of-line call before the
 * split too.  What the files share at run time and is small enough to inline (the profiling clock, the
 * history ring index) is static inline here.
 *
 * These files are the only ones of hillwalk that include SUNDIALS or KLU headers; this header includes
 * the few that declare the types held by struct hw_sim. */
#ifndef HW_SIM_INTERNAL_H
#define HW_SIM_INTERNAL_H

#include "core/sim.h"

#include <time.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_types.h>

/* Every vector of the integrator is serial (N_VNew_Serial and CVODE's clones of it), so the files read
 * the data pointer with NV_DATA_S instead of N_VGetArrayPointer, whose generic and serial layers are
 * two unoptimised calls (cv_rhs alone would make two per call). */

#define HW_SIM_HISTORY_MAX_BYTES (64L * 1024L * 1024L)
#define HW_SIM_MSG 1536

typedef unsigned long long hw_ticks; /* profiling clock ticks (hw_sim_ticks) */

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
    /* periodic sampler (hw_sim_set_sampler): callback, period, index and time of the next sample */
    hw_sample_fn samp_fn;
    void *samp_user;
    double samp_dt, samp_t;
    long samp_k, samples;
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
    double *jval; /* KLU: J's values in the pattern's CSC order (hw_sim_jac_linsys) */
    long *diagpos; /* position of (j, j) in the CSC arrays */
    /* user Jacobian columns (hw_sim_set_jacobian, hw_sim_jac_columns): the declared ranges, and at
     * build a flag per column (1: the callback fills it; such a column has no colour) */
    hw_jac_fn jac_fn;
    void *jac_user;
    hw_sim_atol *jcols; /* (i0, n) ranges; atol unused */
    int njcols, cap_jcols;
    unsigned char *ucol;
    int nucols;
    int jac_have;  /* jval holds a Jacobian of this run (cfg.jac_keep) */
    int jac_kept;  /* re-initialised since: the next request for a new Jacobian reuses jval once */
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
    hw_ticks tk_rhs, tk_jac, tk_lin, tk_events; /* not yet converted (hw_sim_ticks) */
    char msg[HW_SIM_MSG], cvmsg[384], cbmsg[384];
    long fail_flag; /* CVODE flag of the recorded failure (0: none, or not a CVODE flag) */
};

/* Profiling clock for the per-call timers (RHS, Jacobian, linear solver, roots, events): the x86
 * time-stamp counter where the compiler offers it (~11 ns per read against ~30 ns for clock_gettime,
 * and a profiled walk reads it ~400 k times), converted to seconds at the end of each hw_sim_run by
 * the ratio of wall clock to ticks over that run (modern x86 TSCs run at a constant rate); elsewhere
 * nanoseconds of CLOCK_MONOTONIC. */
static inline hw_ticks hw_sim_ticks(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return (hw_ticks)__builtin_ia32_rdtsc();
#else
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (hw_ticks)ts.tv_sec * 1000000000ull + (hw_ticks)ts.tv_nsec;
#endif
}

/* The values of the pattern during a user Jacobian callback (hw_sim_jac_entry). */
struct hw_sim_jac {
    const hw_sim *sim;
    double *val; /* [nnz], the pattern's CSC order */
};

/* ---- sim.c ---------------------------------------------------------------------------------------- */

/* Name of the part that holds component i of y ("?" if none). */
const char *hw_sim_part_name(const hw_sim *sim, int i);

/* The CVODE right-hand side (CVRhsFn; ud is the hw_sim): the user's RHS with the non-finite checks
 * and the profiling timer.  Also called by the finite-difference Jacobian and for history points. */
int hw_sim_cv_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud);

/* ---- sim_jac.c ------------------------------------------------------------------------------------ */

/* Build the pattern (CSC, diagonal included: colptr, rowval, nnz, diagpos) from the declared blocks,
 * its column colouring (ncolors, color_ptr, color_cols) and the Jacobian workspaces (inc, jval).
 * 0 or HW_ERR_NOMEM (what was allocated is freed by the driver's unbuild). */
int hw_sim_jac_build(hw_sim *sim);
/* The Newton matrix A = I − γJ for KLU from the coloured finite-difference J (CVLsLinSysFn; ud is the
 * hw_sim). */
int hw_sim_jac_linsys(realtype t, N_Vector y, N_Vector fy, SUNMatrix A, booleantype jok, booleantype *jcur,
                      realtype gamma, void *ud, N_Vector t1, N_Vector t2, N_Vector t3);

/* ---- sim_elim.c ----------------------------------------------------------------------------------- */

#define HW_ELIM_GROWTH 1e6  /* largest accepted update |l_ij·u_jk|, relative to max |m| */
#define HW_ELIM_MAX_N 128   /* larger systems: plain KLU (the build-time greedy search is O(n^4) at worst) */
#define HW_ELIM_MAX_CORE 64 /* larger dense cores: plain KLU */

/* The elimination program of one pattern (built once) and its last factorisation. */
typedef struct hw_sim_elim {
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
    int npure;          /* back substitution order (set by hw_sim_elim_factor): bord[0..npure) are the */
    int *bord;          /* [m] pivots with no nonzero U entry, then the others, descending */
    double *z;          /* [k] scratch */
} hw_sim_elim;

/* Build the elimination program for the CSC pattern (colptr, rowval) of an n×n matrix whose diagonal
 * is in the pattern.  Returns 1 if it applies (m >= 1 and a core of at most HW_ELIM_MAX_CORE), 0 if
 * not (plain KLU; e holds nothing), HW_ERR_NOMEM. */
int hw_sim_elim_build(hw_sim_elim *e, int n, const sunindextype *colptr, const sunindextype *rowval);
/* Factor the matrix with CSC values a[nnz] (the pattern of the build).  Returns 0, or 1 if a static
 * pivot fails the growth test or the core is singular (then KLU takes the set-up). */
int hw_sim_elim_factor(hw_sim_elim *e, const double *a);
/* Solve in place: x = M⁻¹ x with the factors of the last hw_sim_elim_factor that returned 0. */
void hw_sim_elim_solve(const hw_sim_elim *e, double *x);
/* Free e's arrays and zero it (e may be NULL or already freed). */
void hw_sim_elim_free(hw_sim_elim *e);
/* The linear solver: wraps klu (owned from here on) if sim's pattern allows static elimination and
 * returns the wrapper (then sim->els is its content); returns klu itself if it does not, NULL on
 * out-of-memory (klu freed). */
SUNLinearSolver hw_sim_elim_solver(hw_sim *sim, SUNLinearSolver klu);
/* lin_peeled, lin_core and lin_fallbacks of st from sim->els (left alone if NULL). */
void hw_sim_elim_stats(const hw_sim *sim, hw_sim_stats *st);

/* ---- sim_dense.c ---------------------------------------------------------------------------------- */

/* Install the driver's dense LU (set-up and solve of LS, a SUNLinSol_Dense) and matrix operations
 * (zero, copy, scale-add-identity, clone of A, a SUNDenseMatrix; clones keep them). */
void hw_sim_dense_install(SUNLinearSolver LS, SUNMatrix A);

/* ---- sim_vec.c ------------------------------------------------------------------------------------ */

/* Install the driver's vector kernels in v's ops table (before any clone is made: N_VClone copies the
 * table, so every vector CVODE creates from v uses them): the AVX2 set where this build and the
 * processor have it, the baseline set otherwise (the same bits). */
void hw_sim_vec_install(N_Vector v);

/* The sets of kernels: the baseline instruction set, and AVX2 (x86-64 with GCC). */
enum { HW_SIM_VEC_BASE = 0, HW_SIM_VEC_AVX2 = 1 };

/* Install the set `set` in v's ops table: 0, or HW_ERR_INVALID when this build or this processor has
 * no such set (v unchanged). */
int hw_sim_vec_install_set(N_Vector v, int set);

/* ---- sim_history.c -------------------------------------------------------------------------------- */

/* Physical slot of logical history point i: 0 <= i <= h_cap and h_head < h_cap, so one conditional
 * subtraction wraps (no division: a history lookup computes ~7 of these). */
static inline long hw_sim_hidx(const hw_sim *sim, long i)
{
    long k = sim->h_head + i;
    return k >= sim->h_cap ? k - sim->h_cap : k;
}

/* Size and allocate the ring for a maximum step hmax (0: unlimited).  0 or HW_ERR_NOMEM. */
int hw_sim_history_alloc(hw_sim *sim, double hmax);
/* Free the ring (safe on a ring never allocated). */
void hw_sim_history_free(hw_sim *sim);
/* Append the accepted point (t, y, ẏ = f), dropping what is older than t − keep; a no-op with the
 * history off.  Grows the ring (allocates): called from the driver loop only, never from a callback. */
void hw_sim_history_push(hw_sim *sim, double t, const double *y, const double *f);
/* The interval hw_sim_history_eval uses for t (history of at least 2 points, t_0 <= t < t_last): the
 * largest logical i with t_i <= t (0 for a NaN).  For the tests of the search. */
long hw_sim_history_find(const hw_sim *sim, double t);

#endif
