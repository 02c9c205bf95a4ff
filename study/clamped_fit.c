/* hillwalk — fitting the clamped model (thesis §2.1.3, steps 1–5): a GA (nsga2 with one objective)
 * for the global region, then NLopt's bounded Subplex (derivative-free; the objectives have kinks at
 * engagement/release) from the best distinct GA individuals and from the caller's warm starts, each
 * local search restarted from its own result while that improves.  In the SEC steps the search runs
 * over the engagement times only and the stiffnesses are solved for exactly (clamped_lsq.c).  NLopt
 * is used only in this file, and loaded (dlopen) only by a fit that runs a local search: the
 * programs do not link it, so the commands that never fit do not pay for its loading at start. */
#include <dlfcn.h>
#include <math.h>
#include <nlopt.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "nsga2/nsga2.h"
#include "study/clamped.h"
#include "study/clamped_internal.h"

typedef double (*objective_fn)(void *ctx, const double *x);

typedef struct min_ctx {
    objective_fn f;
    void *ctx;
    long evals;
} min_ctx;

static int ga_eval(void *ctx, const double *x, double *f, double *g)
{
    (void)g;
    min_ctx *c = ctx;
    f[0] = c->f(c->ctx, x);
    c->evals++;
    return isfinite(f[0]) ? 0 : 1;
}

static double nl_eval(unsigned nv, const double *x, double *grad, void *ctx)
{
    (void)nv;
    (void)grad;
    min_ctx *c = ctx;
    c->evals++;
    double v = c->f(c->ctx, x);
    return isfinite(v) ? v : HUGE_VAL;
}

/* The NLopt functions a local search calls, from the shared library loaded for one minimisation. */
typedef struct nlopt_api {
    void *lib;
    nlopt_opt (*create)(nlopt_algorithm, unsigned);
    void (*destroy)(nlopt_opt);
    nlopt_result (*set_lower_bounds)(nlopt_opt, const double *);
    nlopt_result (*set_upper_bounds)(nlopt_opt, const double *);
    nlopt_result (*set_min_objective)(nlopt_opt, nlopt_func, void *);
    nlopt_result (*set_maxeval)(nlopt_opt, int);
    nlopt_result (*set_xtol_rel)(nlopt_opt, double);
    nlopt_result (*set_ftol_rel)(nlopt_opt, double);
    nlopt_result (*set_initial_step)(nlopt_opt, const double *);
    nlopt_result (*optimize)(nlopt_opt, double *, double *);
} nlopt_api;

/* The library by its soname (the ABI nlopt.h describes), else the development link name. */
static const char *const NLOPT_LIBS[2] = {"libnlopt.so.0", "libnlopt.so"};

static const struct {
    const char *name;
    size_t off;
} NLOPT_FNS[] = {{"nlopt_create", offsetof(nlopt_api, create)},
                 {"nlopt_destroy", offsetof(nlopt_api, destroy)},
                 {"nlopt_set_lower_bounds", offsetof(nlopt_api, set_lower_bounds)},
                 {"nlopt_set_upper_bounds", offsetof(nlopt_api, set_upper_bounds)},
                 {"nlopt_set_min_objective", offsetof(nlopt_api, set_min_objective)},
                 {"nlopt_set_maxeval", offsetof(nlopt_api, set_maxeval)},
                 {"nlopt_set_xtol_rel", offsetof(nlopt_api, set_xtol_rel)},
                 {"nlopt_set_ftol_rel", offsetof(nlopt_api, set_ftol_rel)},
                 {"nlopt_set_initial_step", offsetof(nlopt_api, set_initial_step)},
                 {"nlopt_optimize", offsetof(nlopt_api, optimize)}};

static void nlopt_unload(nlopt_api *a)
{
    if (a->lib != NULL)
        dlclose(a->lib);
    a->lib = NULL;
}

static int nlopt_load(nlopt_api *a, char *err, size_t n)
{
    memset(a, 0, sizeof *a);
    for (int i = 0; i < 2 && a->lib == NULL; i++)
        a->lib = dlopen(NLOPT_LIBS[i], RTLD_NOW | RTLD_LOCAL);
    if (a->lib == NULL)
        return hw_errorf(err, n, HW_ERR_SOLVER, "NLopt: cannot load %s (%s): install libnlopt0", NLOPT_LIBS[0],
                         dlerror());
    for (size_t i = 0; i < sizeof NLOPT_FNS / sizeof *NLOPT_FNS; i++) {
        void *p = dlsym(a->lib, NLOPT_FNS[i].name);
        if (p == NULL) {
            nlopt_unload(a);
            return hw_errorf(err, n, HW_ERR_SOLVER, "NLopt: the loaded library has no %s", NLOPT_FNS[i].name);
        }
        /* POSIX: a dlsym result converts to the function's pointer type (same size and representation) */
        memcpy((char *)a + NLOPT_FNS[i].off, &p, sizeof p);
    }
    return 0;
}

#define MAX_COLD 8
#define MAX_STARTS (MAX_COLD + HW_CLAMPED_MAX_WARM + 1)

/* One bounded Subplex search from xs (in/out, clipped to the box), repeated from its own result with
 * a fresh simplex while that still improves (Subplex can stall on the kinks at engagement and
 * release); returns the best value and adds the restarts' gain to *gain. */
static int local_search(const nlopt_api *nl, min_ctx *mc, int nvar, const double *lo, const double *hi, int maxeval,
                        double *xs, double *fv, double *gain, char *err, size_t n)
{
    double step[HW_CLAMPED_MAX_PARAMS], xt[HW_CLAMPED_MAX_PARAMS];
    for (int v = 0; v < nvar; v++) {
        step[v] = hi[v] > lo[v] ? 0.02 * (hi[v] - lo[v]) : 1e-6;
        xs[v] = xs[v] < lo[v] ? lo[v] : (xs[v] > hi[v] ? hi[v] : xs[v]);
    }
    *fv = mc->f(mc->ctx, xs);
    double first = HUGE_VAL;
    for (int rep = 0; rep < 4; rep++) {
        nlopt_opt o = nl->create(NLOPT_LN_SBPLX, (unsigned)nvar);
        if (!o)
            return hw_errorf(err, n, HW_ERR_NOMEM, "NLopt: cannot create the optimiser");
        nl->set_lower_bounds(o, lo);
        nl->set_upper_bounds(o, hi);
        nl->set_min_objective(o, nl_eval, mc);
        nl->set_maxeval(o, maxeval);
        nl->set_xtol_rel(o, 1e-10);
        nl->set_ftol_rel(o, 1e-13);
        nl->set_initial_step(o, step);
        memcpy(xt, xs, sizeof(double) * (size_t)nvar);
        double fl = HUGE_VAL;
        nlopt_result res = nl->optimize(o, xt, &fl);
        nl->destroy(o);
        if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
            return hw_errorf(err, n, HW_ERR_SOLVER, "NLopt Subplex failed (code %d)", (int)res);
        if (rep == 0)
            first = fl < *fv ? fl : *fv;
        if (!(fl < *fv - 1e-12 * fabs(*fv)))
            break;
        *fv = fl;
        memcpy(xs, xt, sizeof(double) * (size_t)nvar);
    }
    if (first > *fv)
        *gain += first - *fv;
    return 0;
}

/* Minimise f over the box [lo, hi] (nvar <= HW_CLAMPED_MAX_PARAMS): GA, then local searches from
 * the best distinct GA individuals and from the nwarm caller's starts warm[nwarm][nvar].  x gets the
 * best point; st (may be NULL) how the search went.  Returns 0 or a negative status. */
static int minimise(objective_fn f, void *ctx, int nvar, const double *lo, const double *hi,
                    const hw_clamped_fit_def *fd, uint64_t seed, const double *warm, int nwarm,
                    double *x, double *fbest, double *ga_best, long *evals,
                    hw_clamped_search_stats *ss, char *err, size_t n)
{
    min_ctx mc = {f, ctx, 0};
    double starts[MAX_STARTS][HW_CLAMPED_MAX_PARAMS];
    int nstart = 0;
    int st = 0;
    if (fd->ga_gens > 0) {
        hw_nsga2_config cfg = hw_nsga2_default_config();
        cfg.pop_size = fd->ga_pop;
        cfg.generations = fd->ga_gens;
        cfg.max_evals = 0;
        cfg.seed = seed;
        hw_nsga2_problem prob = {.nvar = nvar, .nobj = 1, .ncon = 0, .lower = lo, .upper = hi};
        hw_nsga2_serial ser = {ga_eval, &mc};
        hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
        hw_nsga2_pop pop;
        memset(&pop, 0, sizeof pop);
        st = hw_nsga2_run(&cfg, &prob, &ev, &pop, err, n);
        if (st)
            return st;
        /* best distinct individuals (normalised distance > 0.05) as local starts */
        int *order = malloc(sizeof(int) * (size_t)pop.n);
        if (!order) {
            hw_nsga2_pop_deinit(&pop);
            return HW_ERR_NOMEM;
        }
        for (int i = 0; i < pop.n; i++)
            order[i] = i;
        for (int i = 1; i < pop.n; i++) { /* insertion sort by f, ties by index: deterministic */
            int v = order[i], j = i - 1;
            while (j >= 0 && pop.f[order[j]] > pop.f[v]) {
                order[j + 1] = order[j];
                j--;
            }
            order[j + 1] = v;
        }
        int maxs = fd->local_starts < MAX_COLD ? fd->local_starts : MAX_COLD;
        if (maxs < 1)
            maxs = 1;
        for (int a = 0; a < pop.n && nstart < maxs; a++) {
            const double *xa = pop.x + (size_t)order[a] * (size_t)nvar;
            int distinct = 1;
            for (int s = 0; s < nstart && distinct; s++) {
                double d = 0;
                for (int v = 0; v < nvar; v++) {
                    double w = hi[v] > lo[v] ? (xa[v] - starts[s][v]) / (hi[v] - lo[v]) : 0.0;
                    d += w * w;
                }
                distinct = sqrt(d) > 0.05;
            }
            if (distinct)
                memcpy(starts[nstart++], xa, sizeof(double) * (size_t)nvar);
        }
        *ga_best = pop.f[order[0]];
        free(order);
        hw_nsga2_pop_deinit(&pop);
    } else {
        for (int v = 0; v < nvar; v++)
            starts[0][v] = 0.5 * (lo[v] + hi[v]);
        nstart = 1;
        *ga_best = f(ctx, starts[0]);
    }
    const int ncold = nstart;
    if (nwarm > HW_CLAMPED_MAX_WARM)
        nwarm = HW_CLAMPED_MAX_WARM;
    for (int w = 0; w < nwarm; w++)
        memcpy(starts[nstart++], warm + (size_t)w * (size_t)nvar, sizeof(double) * (size_t)nvar);
    *fbest = HUGE_VAL;
    double best_cold = HUGE_VAL, gain = 0;
    int won = 0;
    memcpy(x, starts[0], sizeof(double) * (size_t)nvar);
    nlopt_api nl = {0};
    if (fd->local_evals > 0 && (st = nlopt_load(&nl, err, n)) != 0)
        return st;
    for (int s = 0; s < nstart; s++) {
        double xs[HW_CLAMPED_MAX_PARAMS], fv;
        memcpy(xs, starts[s], sizeof(double) * (size_t)nvar);
        if (fd->local_evals > 0)
            st = local_search(&nl, &mc, nvar, lo, hi, fd->local_evals, xs, &fv, &gain, err, n);
        else
            fv = f(ctx, xs);
        if (st) {
            nlopt_unload(&nl);
            return st;
        }
        if (s < ncold && fv < best_cold)
            best_cold = fv;
        if (fv < *fbest) {
            *fbest = fv;
            won = s;
            memcpy(x, xs, sizeof(double) * (size_t)nvar);
        }
    }
    nlopt_unload(&nl);
    *evals = mc.evals;
    if (ss) {
        ss->starts = nstart;
        ss->warm = nstart - ncold;
        ss->won_by_warm = won >= ncold;
        ss->warm_gain = best_cold - *fbest;
        ss->restart_gain = gain;
    }
    return 0;
}

/* ---- steps 2 and 3: SEC least squares --------------------------------------------------------- */

/* The search runs over the engagement times only: for given times the best stiffnesses solve a
 * convex bounded least-squares problem exactly (study/clamped_lsq.c; a unit's moment is its
 * stiffness times a profile the stiffness does not change).  A removed unit is the same problem with
 * that stiffness held at zero, so from a reduced model's times the full model can only do better. */
typedef struct sec_ctx {
    const hw_clamped_model *m;
    const hw_clamped_input *in;
    int nu, idx[HW_CLAMPED_MAX_UNITS];
    hw_clamped_geom g[HW_CLAMPED_MAX_UNITS];
    hw_clamped_unit_out out;
    int joint;                   /* joint whose moment is fitted */
    double target[HW_CLAMPED_M]; /* N·m */
    const double *F_ach;         /* N */
    double r_ach, w_push, dt, mass;
    const hw_clamped_params *p;
    double klo[HW_CLAMPED_MAX_UNITS], khi[HW_CLAMPED_MAX_UNITS]; /* per kg */
    double A[HW_CLAMPED_MAX_UNITS * HW_CLAMPED_M], C[HW_CLAMPED_MAX_UNITS * HW_CLAMPED_M];
    double d[HW_CLAMPED_M];
    double k[HW_CLAMPED_MAX_UNITS]; /* per kg: the inner solution at the last times evaluated */
} sec_ctx;

/* x = t0 (%) per unit; the stiffnesses are solved for (left in c->k, per kg). */
static double sec_obj(void *vctx, const double *x)
{
    sec_ctx *c = vctx;
    int pen = 0;
    for (int a = 0; a < c->nu; a++) {
        int u = c->idx[a];
        int jn = c->m->u[u].junction;
        hw_clamped_sec_eval(&c->g[a], c->mass, x[a], c->dt, c->p->arm[u], jn, &c->out);
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            c->A[a * HW_CLAMPED_M + i] = c->out.M[c->joint][i];
            c->C[a * HW_CLAMPED_M + i] = jn ? c->r_ach * c->out.F[i] : 0.0;
        }
        pen |= jn;
    }
    hw_clamped_lsq q = {.n = c->nu,
                        .m = HW_CLAMPED_M,
                        .A = c->A,
                        .b = c->target,
                        .C = (pen && c->w_push > 0) ? c->C : NULL,
                        .d = c->d,
                        .w = c->w_push,
                        .lo = c->klo,
                        .hi = c->khi};
    for (int a = 0; a < c->nu; a++)
        c->k[a] = c->klo[a]; /* a fixed start: the objective is a function of x alone */
    return hw_clamped_lsq_solve(&q, c->k);
}

static int fit_secs(const hw_clamped_model *m, const hw_clamped_input *in, hw_clamped_params *p,
                    const double *x_ach, const double *F_ach, int step, uint64_t seed,
                    const hw_clamped_params *warm, int nwarm, hw_clamped_fit_info *info, char *err,
                    size_t n)
{
    sec_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return HW_ERR_NOMEM;
    c->m = m;
    c->in = in;
    c->p = p;
    c->joint = step == 2 ? HW_CLAMPED_ANKLE : HW_CLAMPED_KNEE;
    c->F_ach = F_ach;
    c->r_ach = p->r_achilles;
    c->w_push = step == 3 ? m->fit.w_push : 0.0;
    c->dt = in->stride_time / HW_CLAMPED_M;
    c->mass = in->mass;
    double lo[HW_CLAMPED_MAX_PARAMS], hi[HW_CLAMPED_MAX_PARAMS], x[HW_CLAMPED_MAX_PARAMS];
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        if (!un->enabled || un->kind != HW_CLAMPED_SEC)
            continue;
        int spans_knee = un->arm[HW_CLAMPED_KNEE] != 0;
        int ankle_only = !spans_knee && un->arm[HW_CLAMPED_ANKLE] != 0 && !un->junction;
        if ((step == 3 && !spans_knee) || (step == 2 && !ankle_only))
            continue;
        int a = c->nu++;
        c->idx[a] = u;
        hw_clamped_geom_build(un, p->arm[u], in, x_ach, &c->g[a]);
        c->klo[a] = un->k_lo;
        c->khi[a] = un->k_hi;
        lo[a] = un->t_lo;
        hi[a] = un->t_hi;
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double t = in->moment[c->joint][i];
        c->target[i] = step == 2 ? (t < 0 ? t : 0.0) : t; /* step 2: the dorsiflexor part */
        c->d[i] = c->r_ach * F_ach[i];
    }
    /* warm starts: their engagement times, moved into this unit's window by whole cycles */
    double wx[HW_CLAMPED_MAX_WARM * HW_CLAMPED_MAX_UNITS];
    if (nwarm > HW_CLAMPED_MAX_WARM)
        nwarm = HW_CLAMPED_MAX_WARM;
    for (int w = 0; w < nwarm; w++)
        for (int a = 0; a < c->nu; a++) {
            double t = warm[w].t0[c->idx[a]];
            while (t > hi[a] && t - 100.0 >= lo[a] - 1e-9)
                t -= 100.0;
            while (t < lo[a] && t + 100.0 <= hi[a] + 1e-9)
                t += 100.0;
            wx[w * c->nu + a] = t;
        }
    int st = 0;
    if (c->nu == 0 && info) { /* nothing to fit: the objective is the whole target */
        double e = 0;
        for (int i = 0; i < HW_CLAMPED_M; i++)
            e += c->target[i] * c->target[i];
        info->objective[step] = info->ga_best[step] = e;
    }
    if (c->nu > 0) {
        double fb = 0, gb = 0;
        long ev = 0;
        hw_clamped_search_stats ss;
        st = minimise(sec_obj, c, c->nu, lo, hi, &m->fit, seed, wx, nwarm, x, &fb, &gb, &ev, &ss,
                      err, n);
        if (!st) {
            sec_obj(c, x);
            for (int a = 0; a < c->nu; a++) {
                p->k[c->idx[a]] = c->k[a] * in->mass;
                p->t0[c->idx[a]] = hw_clamped_wrap(x[a]);
            }
            if (info) {
                info->evals[step] = ev;
                info->objective[step] = fb;
                info->ga_best[step] = gb;
                info->search[step] = ss;
            }
        }
    }
    free(c);
    return st;
}

/* ---- step 4: hip SEA springs and ligament ----------------------------------------------------- */

typedef struct hip_ctx {
    const hw_clamped_model *m;
    const hw_clamped_params *p;
    int nsea, sea[4], nlig, lig[4];
    int lig_on; /* 0: the ligaments are held at zero stiffness and x has the SEAs only */
    hw_clamped_geom gsea[4], glig[4];
    double base[HW_CLAMPED_M]; /* hip moment minus the knee–hip SEC moments, N·m */
    hw_clamped_unit_out out;
    double dt, mass;
} hip_ctx;

/* x = (k per kg for each SEA, then k per kg and angle rad for each ligament). */
static double hip_obj(void *vctx, const double *x)
{
    hip_ctx *c = vctx;
    double R[HW_CLAMPED_M], F[HW_CLAMPED_M];
    memcpy(R, c->base, sizeof R);
    for (int a = 0; c->lig_on && a < c->nlig; a++) {
        int u = c->lig[a];
        hw_clamped_ligament_eval(&c->glig[a], x[c->nsea + 2 * a] * c->mass, x[c->nsea + 2 * a + 1],
                                 c->dt, c->p->arm[u], &c->out);
        for (int i = 0; i < HW_CLAMPED_M; i++)
            R[i] -= c->out.M[HW_CLAMPED_HIP][i];
    }
    double wpos = 0;
    int used_pos = 0, used_neg = 0;
    for (int a = 0; a < c->nsea; a++) {
        int u = c->sea[a];
        double arm = c->p->arm[u][HW_CLAMPED_HIP];
        int *used = arm > 0 ? &used_pos : &used_neg;
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            double need = R[i] / arm;
            F[i] = (!*used && need > 0) ? need : 0.0;
        }
        *used = 1;
        hw_clamped_sea_eval(&c->gsea[a], F, x[a] * c->mass, c->dt, c->p->arm[u], 0, &c->out);
        wpos += c->out.Wm_pos;
    }
    return wpos;
}

static int fit_hip(const hw_clamped_model *m, const hw_clamped_input *in, hw_clamped_params *p,
                   const hw_clamped_result *r, uint64_t seed, const hw_clamped_params *warm,
                   int nwarm, hw_clamped_fit_info *info, char *err, size_t n)
{
    hip_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return HW_ERR_NOMEM;
    c->m = m;
    c->p = p;
    c->dt = in->stride_time / HW_CLAMPED_M;
    c->mass = in->mass;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        c->base[i] = in->moment[HW_CLAMPED_HIP][i];
        for (int u = 0; u < m->nu; u++)
            if (m->u[u].enabled && m->u[u].kind == HW_CLAMPED_SEC)
                c->base[i] -= r->u[u].M[HW_CLAMPED_HIP][i];
    }
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        if (!un->enabled || un->arm[HW_CLAMPED_HIP] == 0)
            continue;
        if (un->kind == HW_CLAMPED_SEA && c->nsea < 4) {
            hw_clamped_geom_build(un, p->arm[u], in, r->x_ach, &c->gsea[c->nsea]);
            c->sea[c->nsea++] = u;
        } else if (un->kind == HW_CLAMPED_LIGAMENT && c->nlig < 4) {
            hw_clamped_geom_build(un, p->arm[u], in, r->x_ach, &c->glig[c->nlig]);
            c->lig[c->nlig++] = u;
        }
    }
    double lo[HW_CLAMPED_MAX_PARAMS], hi[HW_CLAMPED_MAX_PARAMS], x[HW_CLAMPED_MAX_PARAMS];
    int nv = 0;
    for (int a = 0; a < c->nsea; a++) {
        lo[nv] = m->u[c->sea[a]].k_lo;
        hi[nv++] = m->u[c->sea[a]].k_hi;
    }
    for (int a = 0; a < c->nlig; a++) {
        const hw_clamped_unit *un = &m->u[c->lig[a]];
        lo[nv] = un->k_lo;
        hi[nv++] = un->k_hi;
        lo[nv] = un->a_lo;
        hi[nv++] = un->a_hi;
    }
    /* warm starts: the caller's, and the model with its ligaments at zero stiffness (searched
       first), so the ligament can only lower the hip motors' work */
    double wx[HW_CLAMPED_MAX_WARM * HW_CLAMPED_MAX_PARAMS];
    int nw = 0;
    int st = 0;
    long ev0 = 0;
    if (nwarm > HW_CLAMPED_MAX_WARM - 1)
        nwarm = HW_CLAMPED_MAX_WARM - 1;
    for (int w = 0; w < nwarm; w++, nw++) {
        int v = 0;
        for (int a = 0; a < c->nsea; a++)
            wx[nw * nv + v++] = warm[w].k[c->sea[a]] / in->mass;
        for (int a = 0; a < c->nlig; a++) {
            wx[nw * nv + v++] = warm[w].k[c->lig[a]] / in->mass;
            wx[nw * nv + v++] = warm[w].angle[c->lig[a]];
        }
    }
    if (c->nlig > 0 && c->nsea > 0) {
        double xs[HW_CLAMPED_MAX_PARAMS], fb = 0, gb = 0;
        c->lig_on = 0;
        st = minimise(hip_obj, c, c->nsea, lo, hi, &m->fit, seed ^ 0x40u, NULL, 0, xs, &fb, &gb,
                      &ev0, NULL, err, n);
        int v = 0;
        for (int a = 0; a < c->nsea; a++)
            wx[nw * nv + v++] = xs[a];
        for (int a = 0; a < c->nlig; a++) {
            wx[nw * nv + v++] = lo[c->nsea + 2 * a] > 0 ? lo[c->nsea + 2 * a] : 0.0;
            wx[nw * nv + v++] = 0.5 * (lo[c->nsea + 2 * a + 1] + hi[c->nsea + 2 * a + 1]);
        }
        nw++;
    }
    c->lig_on = 1;
    if (!st && nv > 0 && c->nsea > 0) {
        double fb = 0, gb = 0;
        long ev = 0;
        hw_clamped_search_stats ss;
        st = minimise(hip_obj, c, nv, lo, hi, &m->fit, seed, wx, nw, x, &fb, &gb, &ev, &ss, err, n);
        ev += ev0;
        if (!st && info)
            info->search[4] = ss;
        if (!st) {
            for (int a = 0; a < c->nsea; a++)
                p->k[c->sea[a]] = x[a] * in->mass;
            for (int a = 0; a < c->nlig; a++) {
                p->k[c->lig[a]] = x[c->nsea + 2 * a] * in->mass;
                p->angle[c->lig[a]] = x[c->nsea + 2 * a + 1];
            }
            if (info) {
                info->evals[4] = ev;
                info->objective[4] = fb;
                info->ga_best[4] = gb;
            }
        }
    }
    free(c);
    return st;
}

/* ---- step 5: the ankle SEA spring ------------------------------------------------------------- */

typedef struct ank_ctx {
    const hw_clamped_params *p;
    int u;
    hw_clamped_geom g;
    double F[HW_CLAMPED_M];
    hw_clamped_unit_out out;
    double dt, mass;
} ank_ctx;

static double ankle_obj(void *vctx, const double *x)
{
    ank_ctx *c = vctx;
    hw_clamped_sea_eval(&c->g, c->F, x[0] * c->mass, c->dt, c->p->arm[c->u], 1, &c->out);
    return c->out.Wm_pos;
}

static int fit_ankle(const hw_clamped_model *m, const hw_clamped_input *in, hw_clamped_params *p,
                     const hw_clamped_result *r, uint64_t seed, const hw_clamped_params *warm,
                     int nwarm, hw_clamped_fit_info *info, char *err, size_t n)
{
    int st = 0;
    for (int u = 0; u < m->nu && !st; u++) {
        const hw_clamped_unit *un = &m->u[u];
        if (!un->enabled || un->kind != HW_CLAMPED_SEA || !un->junction)
            continue;
        ank_ctx *c = calloc(1, sizeof *c);
        if (!c)
            return HW_ERR_NOMEM;
        c->p = p;
        c->u = u;
        c->dt = in->stride_time / HW_CLAMPED_M;
        c->mass = in->mass;
        hw_clamped_geom_build(un, p->arm[u], in, r->x_ach, &c->g);
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            c->F[i] = r->F_ach[i];
            for (int v = 0; v < m->nu; v++)
                if (m->u[v].enabled && m->u[v].kind == HW_CLAMPED_SEC && m->u[v].junction)
                    c->F[i] -= r->u[v].F[i];
        }
        double lo = un->k_lo, hi = un->k_hi, x = 0, fb = 0, gb = 0;
        long ev = 0;
        hw_clamped_search_stats ss;
        double wx[HW_CLAMPED_MAX_WARM];
        int nw = nwarm < HW_CLAMPED_MAX_WARM ? nwarm : HW_CLAMPED_MAX_WARM;
        for (int w = 0; w < nw; w++)
            wx[w] = warm[w].k[u] / in->mass;
        st = minimise(ankle_obj, c, 1, &lo, &hi, &m->fit, seed, wx, nw, &x, &fb, &gb, &ev, &ss,
                      err, n);
        if (!st && info)
            info->search[5] = ss;
        if (!st) {
            p->k[u] = x * in->mass;
            if (info) {
                info->evals[5] = ev;
                info->objective[5] = fb;
                info->ga_best[5] = gb;
            }
        }
        free(c);
    }
    return st;
}

/* ---- the procedure ---------------------------------------------------------------------------- */

int hw_clamped_fit_from(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                        const hw_clamped_params *warm, int nwarm, hw_clamped_result *r,
                        hw_clamped_fit_info *info, char *err, size_t n)
{
    HW_ASSERT(m != NULL && in != NULL && r != NULL && (nwarm == 0 || warm != NULL));
    if (info)
        memset(info, 0, sizeof *info);
    hw_clamped_params p;
    hw_clamped_params_default(m, in, &p);
    /* step 1: Achilles force and junction motion (fixed by the ankle moment and the literature
       constants) */
    double F_ach[HW_REF_N], x_ach[HW_REF_N], E_ach[HW_REF_N];
    hw_clamped_achilles(in, &p, F_ach, x_ach, E_ach);
    /* steps 2 and 3: SEC least squares (independent seeds per step, derived from the run's seed) */
    int st = fit_secs(m, in, &p, x_ach, F_ach, 2, seed ^ 0x2000u, warm, nwarm, info, err, n);
    if (!st)
        st = fit_secs(m, in, &p, x_ach, F_ach, 3, seed ^ 0x3000u, warm, nwarm, info, err, n);
    if (st)
        return st;
    hw_clamped_evaluate(m, in, &p, r);
    /* step 4: hip SEA springs + ligament; step 5: ankle SEA spring */
    st = fit_hip(m, in, &p, r, seed ^ 0x4000u, warm, nwarm, info, err, n);
    if (!st)
        st = fit_ankle(m, in, &p, r, seed ^ 0x5000u, warm, nwarm, info, err, n);
    if (st)
        return st;
    /* a removed unit is that spring at zero */
    for (int u = 0; u < m->nu; u++)
        if (!m->u[u].enabled)
            p.k[u] = 0.0;
    hw_clamped_evaluate(m, in, &p, r);
    return 0;
}

int hw_clamped_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                   hw_clamped_result *r, hw_clamped_fit_info *info, char *err, size_t n)
{
    return hw_clamped_fit_from(m, in, seed, NULL, 0, r, info, err, n);
}

/* Valid but extreme model constants (e.g. an Achilles arm of 1e-300 m) can overflow; the outputs
 * must not carry inf/nan.  NaN is legitimate only for R² (a constant reference moment) and %REC
 * (no GRF). */
int hw_clamped_result_check(const hw_clamped_model *m, const hw_clamped_result *r, char *err,
                            size_t n)
{
    HW_ASSERT(m != NULL && r != NULL);
    const struct {
        const char *name;
        double v;
    } chk[] = {{"cmt", r->cmt},
               {"ActPos", r->act_pos},
               {"ActNeg", r->act_neg},
               {"ElaPos", r->ela_pos},
               {"ET k->h", r->et_k_h},
               {"ET a->k", r->et_a_k},
               {"Achilles energy", r->ach_release},
               {"W_tot", r->W_tot},
               {"knee R2", isnan(r->r2_knee) ? 0.0 : r->r2_knee}};
    for (size_t i = 0; i < sizeof chk / sizeof chk[0]; i++)
        if (!isfinite(chk[i].v))
            return hw_errorf(err, n, HW_ERR_NUMERIC,
                             "the fit gave a non-finite %s (%g); check the model file's constants",
                             chk[i].name, chk[i].v);
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit_out *o = &r->u[u];
        double s = o->E_release + o->Wm_pos + o->Wm_neg + r->par.k[u];
        for (int j = 0; j < HW_CLAMPED_NJ + 1; j++)
            s += o->W[j];
        if (m->u[u].enabled && !isfinite(s))
            return hw_errorf(err, n, HW_ERR_NUMERIC,
                             "the fit gave non-finite works for unit '%s'; check the model file's "
                             "constants",
                             m->u[u].name);
    }
    return 0;
}
