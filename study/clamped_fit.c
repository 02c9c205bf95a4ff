/* hillwalk — fitting the clamped model (thesis §2.1.3, steps 1–5): a GA (nsga2 with one objective)
 * for the global region, then NLopt's bounded Subplex (derivative-free; the objectives have kinks at
 * engagement/release) from the best distinct GA individuals.  NLopt is used only in this file. */
#include <math.h>
#include <nlopt.h>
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

/* Minimise f over the box [lo, hi] (nvar <= HW_CLAMPED_MAX_PARAMS): GA then local searches.  x gets
 * the best point; returns 0 or a negative status. */
static int minimise(objective_fn f, void *ctx, int nvar, const double *lo, const double *hi,
                    const hw_clamped_fit_def *fd, uint64_t seed, double *x, double *fbest,
                    double *ga_best, long *evals, char *err, size_t n)
{
    min_ctx mc = {f, ctx, 0};
    double starts[8][HW_CLAMPED_MAX_PARAMS];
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
        int maxs = fd->local_starts < 8 ? fd->local_starts : 8;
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
    *fbest = HUGE_VAL;
    memcpy(x, starts[0], sizeof(double) * (size_t)nvar);
    for (int s = 0; s < nstart; s++) {
        double xs[HW_CLAMPED_MAX_PARAMS], step[HW_CLAMPED_MAX_PARAMS], fv = f(ctx, starts[s]);
        memcpy(xs, starts[s], sizeof(double) * (size_t)nvar);
        if (fd->local_evals > 0) {
            nlopt_opt o = nlopt_create(NLOPT_LN_SBPLX, (unsigned)nvar);
            if (!o)
                return hw_errorf(err, n, HW_ERR_NOMEM, "NLopt: cannot create the optimiser");
            for (int v = 0; v < nvar; v++) {
                step[v] = hi[v] > lo[v] ? 0.02 * (hi[v] - lo[v]) : 1e-6;
                if (xs[v] < lo[v])
                    xs[v] = lo[v];
                if (xs[v] > hi[v])
                    xs[v] = hi[v];
            }
            nlopt_set_lower_bounds(o, lo);
            nlopt_set_upper_bounds(o, hi);
            nlopt_set_min_objective(o, nl_eval, &mc);
            nlopt_set_maxeval(o, fd->local_evals);
            nlopt_set_xtol_rel(o, 1e-10);
            nlopt_set_ftol_rel(o, 1e-13);
            nlopt_set_initial_step(o, step);
            double fl = HUGE_VAL;
            nlopt_result res = nlopt_optimize(o, xs, &fl);
            nlopt_destroy(o);
            if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
                return hw_errorf(err, n, HW_ERR_SOLVER, "NLopt Subplex failed (code %d)", (int)res);
            if (fl < fv)
                fv = fl;
            else
                memcpy(xs, starts[s], sizeof(double) * (size_t)nvar);
        }
        if (fv < *fbest) {
            *fbest = fv;
            memcpy(x, xs, sizeof(double) * (size_t)nvar);
        }
    }
    *evals = mc.evals;
    return 0;
}

/* ---- steps 2 and 3: SEC least squares --------------------------------------------------------- */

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
} sec_ctx;

/* x = (k per kg, t0 %) per unit. */
static double sec_obj(void *vctx, const double *x)
{
    sec_ctx *c = vctx;
    double sum[HW_CLAMPED_M], fj[HW_CLAMPED_M];
    memset(sum, 0, sizeof sum);
    memset(fj, 0, sizeof fj);
    for (int a = 0; a < c->nu; a++) {
        int u = c->idx[a];
        hw_clamped_sec_eval(&c->g[a], x[2 * a] * c->mass, x[2 * a + 1], c->dt, c->p->arm[u],
                            c->m->u[u].junction, &c->out);
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            sum[i] += c->out.M[c->joint][i];
            if (c->m->u[u].junction)
                fj[i] += c->out.F[i];
        }
    }
    double e = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double d = c->target[i] - sum[i];
        e += d * d;
        double push = fj[i] - c->F_ach[i]; /* the ankle SEA would have to push */
        if (push > 0)
            e += c->w_push * (c->r_ach * push) * (c->r_ach * push);
    }
    return e;
}

static int fit_secs(const hw_clamped_model *m, const hw_clamped_input *in, hw_clamped_params *p,
                    const double *x_ach, const double *F_ach, int step, uint64_t seed,
                    hw_clamped_fit_info *info, char *err, size_t n)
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
        lo[2 * a] = un->k_lo;
        hi[2 * a] = un->k_hi;
        lo[2 * a + 1] = un->t_lo;
        hi[2 * a + 1] = un->t_hi;
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double t = in->moment[c->joint][i];
        c->target[i] = step == 2 ? (t < 0 ? t : 0.0) : t; /* step 2: the dorsiflexor part */
    }
    int st = 0;
    if (c->nu > 0) {
        double fb = 0, gb = 0;
        long ev = 0;
        st = minimise(sec_obj, c, 2 * c->nu, lo, hi, &m->fit, seed, x, &fb, &gb, &ev, err, n);
        if (!st) {
            for (int a = 0; a < c->nu; a++) {
                p->k[c->idx[a]] = x[2 * a] * in->mass;
                p->t0[c->idx[a]] = hw_clamped_wrap(x[2 * a + 1]);
            }
            if (info) {
                info->evals[step] = ev;
                info->objective[step] = fb;
                info->ga_best[step] = gb;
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
    for (int a = 0; a < c->nlig; a++) {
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
                   const hw_clamped_result *r, uint64_t seed, hw_clamped_fit_info *info, char *err,
                   size_t n)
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
    int st = 0;
    if (nv > 0 && c->nsea > 0) {
        double fb = 0, gb = 0;
        long ev = 0;
        st = minimise(hip_obj, c, nv, lo, hi, &m->fit, seed, x, &fb, &gb, &ev, err, n);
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
                     const hw_clamped_result *r, uint64_t seed, hw_clamped_fit_info *info,
                     char *err, size_t n)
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
        st = minimise(ankle_obj, c, 1, &lo, &hi, &m->fit, seed, &x, &fb, &gb, &ev, err, n);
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

int hw_clamped_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                   hw_clamped_result *r, hw_clamped_fit_info *info, char *err, size_t n)
{
    HW_ASSERT(m != NULL && in != NULL && r != NULL);
    if (info)
        memset(info, 0, sizeof *info);
    hw_clamped_params p;
    hw_clamped_params_default(m, in, &p);
    /* step 1: Achilles force and junction motion (fixed by the ankle moment and the literature
       constants) */
    double F_ach[HW_REF_N], x_ach[HW_REF_N], E_ach[HW_REF_N];
    hw_clamped_achilles(in, &p, F_ach, x_ach, E_ach);
    /* steps 2 and 3: SEC least squares (independent seeds per step, derived from the run's seed) */
    int st = fit_secs(m, in, &p, x_ach, F_ach, 2, seed ^ 0x2000u, info, err, n);
    if (!st)
        st = fit_secs(m, in, &p, x_ach, F_ach, 3, seed ^ 0x3000u, info, err, n);
    if (st)
        return st;
    hw_clamped_evaluate(m, in, &p, r);
    /* step 4: hip SEA springs + ligament; step 5: ankle SEA spring */
    st = fit_hip(m, in, &p, r, seed ^ 0x4000u, info, err, n);
    if (!st)
        st = fit_ankle(m, in, &p, r, seed ^ 0x5000u, info, err, n);
    if (st)
        return st;
    hw_clamped_evaluate(m, in, &p, r);
    return 0;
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
