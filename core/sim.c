/* hillwalk — the integrator driver's set-up: the system's definition (parts, Jacobian pattern,
 * tolerances, events, callbacks), the CVODE objects built from it, and hw_sim_start.  The run itself
 * (steps, events, outputs, statistics) is in sim_run.c: the two halves share only struct hw_sim and
 * the RHS wrapper, and together would pass 1 000 lines.  core/sim_internal.h lists the other files.
 *
 * - Everything hw_sim_add_part .. hw_sim_enable_history declares is only recorded; the first
 *   hw_sim_start builds the CVODE objects from it (build) and later calls re-initialise them.
 * - Linear solver: KLU on the declared pattern with the coloured finite-difference Jacobian
 *   (sim_jac.c), wrapped by the static elimination where the pattern allows it (sim_elim.c); or the
 *   dense solver on CVODE's own DQ Jacobian with the driver's LU (sim_dense.c).  Every vector gets
 *   the driver's kernels (sim_vec.c).  With cfg.profile a wrapper times the linear solver.
 * - CVODE callbacks (here, since they are set at build): the RHS checks y and ẏ for non-finite
 *   values and returns +1 (recoverable: CVODE shrinks the step) naming the component and time for
 *   the failure message; a root function's non-finite value or nonzero return is fatal.
 * - The step is capped at the history's minimum delay, so a delayed read never passes the last
 *   accepted point (sim_history.c). */
#include "core/sim_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* ---- small helpers ----------------------------------------------------------------------------- */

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

const char *hw_sim_part_name(const hw_sim *sim, int i)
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

int hw_sim_cv_rhs(realtype t, N_Vector yv, N_Vector ydv, void *ud)
{
    hw_sim *sim = ud;
    const double *y = NV_DATA_S(yv);
    double *yd = NV_DATA_S(ydv);
    const int n = sim->n;
    if (!hw_all_finite(y, n)) /* the vectorised test first; the scan only names the component */
        for (int i = 0; i < n; i++)
            if (!isfinite(y[i])) {
                set_msg(sim->cbmsg, sizeof sim->cbmsg, "non-finite state y[%d] (part %s) = %g at t = %.17g",
                        i, hw_sim_part_name(sim, i), y[i], t);
                return 1;
            }
    hw_ticks t0 = sim->cfg.profile ? hw_sim_ticks() : 0;
    int r = sim->rhs(t, y, yd, sim->user);
    if (sim->cfg.profile)
        sim->tk_rhs += hw_sim_ticks() - t0;
    if (r != 0) {
        set_msg(sim->cbmsg, sizeof sim->cbmsg, "right-hand side returned %d (%s) at t = %.17g", r,
                r > 0 ? "recoverable" : "fatal", t);
        return r > 0 ? 1 : -1;
    }
    if (!hw_all_finite(yd, n))
        for (int i = 0; i < n; i++)
            if (!isfinite(yd[i])) {
                set_msg(sim->cbmsg, sizeof sim->cbmsg,
                        "non-finite derivative ydot[%d] (part %s) = %g at t = %.17g", i,
                        hw_sim_part_name(sim, i), yd[i], t);
                return 1;
            }
    return 0;
}

static int cv_roots(realtype t, N_Vector yv, realtype *g, void *ud)
{
    hw_sim *sim = ud;
    const double *y = NV_DATA_S(yv);
    hw_ticks t0 = sim->cfg.profile ? hw_sim_ticks() : 0;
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
        sim->tk_events += hw_sim_ticks() - t0;
    return ret;
}

/* ---- profiling linear-solver wrapper ------------------------------------------------------------- */

/* Profiling wrapper around a linear solver (only when cfg.profile). */
typedef struct hw_sim_lswrap {
    SUNLinearSolver inner;
    struct hw_sim *sim;
} hw_sim_lswrap;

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
    hw_ticks t0 = hw_sim_ticks();
    int r = SUNLinSolSetup(w->inner, A);
    w->sim->tk_lin += hw_sim_ticks() - t0;
    return r;
}
static int lsw_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    hw_sim_lswrap *w = S->content;
    hw_ticks t0 = hw_sim_ticks();
    int r = SUNLinSolSolve(w->inner, A, x, b, tol);
    w->sim->tk_lin += hw_sim_ticks() - t0;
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

#define HW_STR2(x) #x
#define HW_STR(x) HW_STR2(x)

const char *hw_sim_sundials_version(void) { return SUNDIALS_VERSION; }

const char *hw_sim_suitesparse_version(void)
{
#if defined(SUITESPARSE_MAIN_VERSION)
    return HW_STR(SUITESPARSE_MAIN_VERSION) "." HW_STR(SUITESPARSE_SUB_VERSION) "." HW_STR(
        SUITESPARSE_SUBSUB_VERSION) " (KLU " HW_STR(KLU_MAIN_VERSION) "." HW_STR(KLU_SUB_VERSION) "." HW_STR(KLU_SUBSUB_VERSION) ")";
#else
    return "KLU " HW_STR(KLU_MAIN_VERSION) "." HW_STR(KLU_SUB_VERSION) "." HW_STR(KLU_SUBSUB_VERSION);
#endif
}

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
    c.static_elim = 1;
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
    if (c.jac_every < 0 || c.setup_every < 0 || (c.jac_keep != 0 && c.jac_keep != 1)) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: jac_every = %ld, setup_every = %ld, jac_keep = %d, "
                  "expected >= 0, >= 0, 0 or 1", c.jac_every, c.setup_every, c.jac_keep);
        return NULL;
    }
    if (!(c.event_step >= 0.0 && c.event_step <= 1e3) || !(c.nl_coef >= 0.0 && c.nl_coef <= 1.0) ||
        !(c.eta_cf >= 0.0 && c.eta_cf < 1.0) || !(c.eta_fixed == 0.0 || (c.eta_fixed >= 1.0 && c.eta_fixed <= 10.0)) ||
        c.nl_iters < 0 || c.nl_iters > 100) {
        hw_errorf(err, n, HW_ERR_INVALID, "hw_sim_create: event_step = %g, nl_coef = %g, eta_cf = %g, eta_fixed = %g, "
                  "nl_iters = %d, expected 0..1e3, 0..1, 0 <= eta_cf < 1, 0 or 1..10, 0..100", c.event_step,
                  c.nl_coef, c.eta_cf, c.eta_fixed, c.nl_iters);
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
    free(sim->ucol);
    sim->ucol = NULL;
    sim->nucols = 0;
    free(sim->rootdir);
    free(sim->rootsfound);
    free(sim->mask);
    hw_sim_history_free(sim);
    free(sim->y0);
    sim->colptr = sim->rowval = NULL;
    sim->color_ptr = sim->color_cols = NULL;
    sim->inc = NULL;
    sim->jval = NULL;
    sim->diagpos = NULL;
    sim->rootdir = sim->rootsfound = sim->mask = NULL;
    sim->y0 = NULL;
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
    free(sim->jcols);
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

int hw_sim_set_jacobian(hw_sim *sim, hw_jac_fn fn, void *user)
{
    if (sim == NULL || sim->built)
        return HW_ERR_INVALID;
    sim->jac_fn = fn;
    sim->jac_user = user;
    return 0;
}

int hw_sim_jac_columns(hw_sim *sim, int c0, int nc)
{
    if (sim == NULL || sim->built || nc <= 0 || c0 < 0 || c0 > sim->n - nc)
        return HW_ERR_INVALID;
    if (grow((void **)&sim->jcols, &sim->cap_jcols, sim->njcols + 1, sizeof *sim->jcols))
        return HW_ERR_NOMEM;
    sim->jcols[sim->njcols++] = (hw_sim_atol){c0, nc, 0.0};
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

int hw_sim_set_sampler(hw_sim *sim, double dt, hw_sample_fn fn, void *user)
{
    if (sim == NULL || (fn && !(dt > 0.0 && isfinite(dt))))
        return HW_ERR_INVALID;
    sim->samp_fn = fn;
    sim->samp_user = user;
    sim->samp_dt = dt;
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

/* Effective maximum step: the user's, capped by the history's minimum delay. */
static double max_step_eff(const hw_sim *sim)
{
    double h = sim->cfg.max_step;
    if (sim->hist_on && sim->hist_min_delay > 0.0)
        h = h > 0.0 ? fmin(h, sim->hist_min_delay) : sim->hist_min_delay;
    return h;
}

/* The CVODE objects, the linear solver and the workspaces, at the first hw_sim_start. */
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
    hw_sim_vec_install(sim->y);
    hw_sim_vec_install(sim->tmp);
    hw_sim_vec_install(sim->tmp2);
    sim->mem = CVodeCreate(CV_BDF, sim->ctx);
    BUILD_CHECK(sim->mem != NULL, "CVodeCreate failed");
    CVodeSetErrHandlerFn(sim->mem, cv_err, sim);
    fl = CVodeInit(sim->mem, hw_sim_cv_rhs, t0, sim->y);
    BUILD_CHECK(fl == CV_SUCCESS, "CVodeInit failed (%d): %s", fl, sim->cvmsg);
    CVodeSetUserData(sim->mem, sim);
    if (sim->natols > 0) {
        sim->atolv = N_VNew_Serial(n, sim->ctx);
        BUILD_CHECK(sim->atolv != NULL, "cannot allocate the tolerance vector");
        hw_sim_vec_install(sim->atolv);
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
    if (sim->cfg.nl_coef > 0.0)
        BUILD_CHECK(CVodeSetNonlinConvCoef(sim->mem, sim->cfg.nl_coef) == CV_SUCCESS, "nl_coef rejected");
    if (sim->cfg.nl_iters > 0)
        BUILD_CHECK(CVodeSetMaxNonlinIters(sim->mem, sim->cfg.nl_iters) == CV_SUCCESS, "nl_iters rejected");
    if (sim->cfg.eta_cf > 0.0)
        BUILD_CHECK(CVodeSetEtaConvFail(sim->mem, sim->cfg.eta_cf) == CV_SUCCESS, "eta_cf rejected");
    if (sim->cfg.eta_fixed > 0.0)
        BUILD_CHECK(CVodeSetEtaFixedStepBounds(sim->mem, 0.0, sim->cfg.eta_fixed) == CV_SUCCESS,
                    "eta_fixed rejected: %s", sim->cvmsg);
    /* One step per CVode call: the step limit is ours (cfg.max_steps), not CVODE's. */
    CVodeSetMaxNumSteps(sim->mem, -1);

    if (sim->cfg.solver == HW_SOLVER_KLU) {
        BUILD_CHECK(hw_sim_jac_build(sim) == 0, "out of memory building the Jacobian pattern");
        sim->A = SUNSparseMatrix(n, n, sim->nnz, CSC_MAT, sim->ctx);
        BUILD_CHECK(sim->A != NULL, "SUNSparseMatrix(%d, %ld) failed", n, sim->nnz);
        /* the structure is fixed: written once (hw_sim_jac_linsys writes only the values) */
        memcpy(SUNSparseMatrix_IndexPointers(sim->A), sim->colptr, (size_t)(n + 1) * sizeof *sim->colptr);
        memcpy(SUNSparseMatrix_IndexValues(sim->A), sim->rowval, (size_t)sim->nnz * sizeof *sim->rowval);
        sim->LS = SUNLinSol_KLU(sim->y, sim->A, sim->ctx);
        BUILD_CHECK(sim->LS != NULL, "SUNLinSol_KLU failed");
        if (sim->cfg.static_elim) {
            SUNLinearSolver klu = sim->LS;
            sim->LS = hw_sim_elim_solver(sim, klu);
            BUILD_CHECK(sim->LS != NULL, "out of memory building the static elimination");
            if (sim->LS != klu)
                sim->els = sim->LS->content;
        }
    } else {
        sim->A = SUNDenseMatrix(n, n, sim->ctx);
        BUILD_CHECK(sim->A != NULL, "SUNDenseMatrix(%d) failed", n);
        sim->LS = SUNLinSol_Dense(sim->y, sim->A, sim->ctx);
        BUILD_CHECK(sim->LS != NULL, "SUNLinSol_Dense failed");
        hw_sim_dense_install(sim->LS, sim->A);
    }
    if (sim->cfg.profile) {
        sim->LSwrap = lsw_create(sim, sim->LS);
        BUILD_CHECK(sim->LSwrap != NULL, "cannot create the profiling linear-solver wrapper");
    }
    fl = CVodeSetLinearSolver(sim->mem, sim->LSwrap ? sim->LSwrap : sim->LS, sim->A);
    BUILD_CHECK(fl == CV_SUCCESS, "CVodeSetLinearSolver failed: %s", sim->cvmsg);
    if (sim->cfg.jac_every > 0)
        BUILD_CHECK(CVodeSetJacEvalFrequency(sim->mem, sim->cfg.jac_every) == CV_SUCCESS, "jac_every rejected");
    if (sim->cfg.setup_every > 0)
        BUILD_CHECK(CVodeSetLSetupFrequency(sim->mem, sim->cfg.setup_every) == CV_SUCCESS,
                    "setup_every rejected");
    if (sim->cfg.solver == HW_SOLVER_KLU)
        BUILD_CHECK(CVodeSetLinSysFn(sim->mem, hw_sim_jac_linsys) == CV_SUCCESS, "CVodeSetLinSysFn failed");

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
    BUILD_CHECK(hw_sim_history_alloc(sim, hmax) == 0, "out of memory (history of %ld points)", sim->h_cap);
#undef BUILD_CHECK
    sim->built = 1;
    return 0;
}

/* ---- start ------------------------------------------------------------------------------------------ */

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
                    hw_sim_part_name(sim, i));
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
        if (sim->cfg.event_step > 0.0)
            CVodeSetInitStep(sim->mem, sim->cfg.init_step); /* the run's first step again */
        if (CVodeReInit(sim->mem, t0, sim->y) != CV_SUCCESS) {
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: CVodeReInit failed: %s", sim->cvmsg);
            return HW_ERR_SOLVER;
        }
    }
    memcpy(sim->y0, y0, (size_t)sim->n * sizeof *y0);
    sim->t_start = t0;
    sim->t = t0;
    sim->out_k = 0;
    sim->samp_k = 1;
    sim->samp_t = t0 + sim->samp_dt;
    sim->samples = 0;
    memset(&sim->bank, 0, sizeof sim->bank);
    sim->fd_rhs = sim->extra_rhs = sim->events = sim->reinits = sim->outputs = 0;
    sim->roots_ignored = sim->warnings = 0;
    sim->time_rhs = sim->time_jac = sim->time_lin = sim->time_events = sim->time_total = 0.0;
    sim->tk_rhs = sim->tk_jac = sim->tk_lin = sim->tk_events = 0;
    sim->h_head = sim->h_count = sim->h_dropped = 0;
    sim->mask_t = -HUGE_VAL;
    sim->mask_win = 0.0;
    for (int i = 0; i < sim->nroots; i++)
        sim->mask[i] = 0;
    sim->failed = 0;
    sim->jac_have = sim->jac_kept = 0;
    sim->started = 1;
    if (sim->hist_on) {
        double *f = NV_DATA_S(sim->tmp);
        int r = hw_sim_cv_rhs(t0, sim->y, sim->tmp, sim);
        sim->extra_rhs++;
        if (r != 0) {
            sim->started = 0;
            set_msg(sim->msg, sizeof sim->msg, "hw_sim_start: right-hand side failed at the initial state: %s",
                    sim->cbmsg);
            return HW_ERR_SOLVER;
        }
        hw_sim_history_push(sim, t0, y0, f);
    }
    return 0;
}
