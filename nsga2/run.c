/* nsga2 main loop (Deb et al. 2002, Section III-C): initial population; then per generation binary
 * tournament selection, SBX + polynomial mutation of the whole offspring batch, one batch
 * evaluation, and elitist survival from parents + offspring by non-domination rank and crowding. */
#define _DEFAULT_SOURCE /* madvise(MADV_POPULATE_WRITE) where available (populations, below) */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "nsga2/internal.h"

hw_nsga2_config hw_nsga2_default_config(void)
{
    hw_nsga2_config c;
    memset(&c, 0, sizeof c);
    c.pop_size = 100;
    c.generations = 0;
    c.max_evals = 25000;
    c.seed = 1;
    c.pc = 0.9;
    c.eta_c = 20.0;
    c.pm = -1.0;
    c.eta_m = 20.0;
    c.checkpoint_every = 1;
    c.hv_every = 1;
    return c;
}

/* Arrays of at least this many bytes have their pages made present in one call. */
#define POPULATE_MIN (64 << 10)

/* n elements of size bytes, zeroed.  A large array's whole pages are first made present and
 * writable by one madvise (Linux 5.14), where first touching them one by one would fault each page
 * in separately, several times dearer on some machines (virtual ones above all); without it, or if
 * it fails, the pages fault in as they are touched: only the cost differs. */
static void *alloc_zeroed(size_t n, size_t size)
{
#if defined(MADV_POPULATE_WRITE)
    if (n > 0 && size <= ((size_t)-1) / n && n * size >= POPULATE_MIN) {
        const size_t bytes = n * size;
        char *p = malloc(bytes);
        if (p == NULL)
            return NULL;
        const long pg = sysconf(_SC_PAGESIZE);
        if (pg > 0) {
            const uintptr_t a = ((uintptr_t)p + (uintptr_t)pg - 1) / (uintptr_t)pg * (uintptr_t)pg;
            const uintptr_t b = ((uintptr_t)p + bytes) / (uintptr_t)pg * (uintptr_t)pg;
            if (b > a)
                (void)madvise((void *)a, b - a, MADV_POPULATE_WRITE);
        }
        memset(p, 0, bytes);
        return p;
    }
#endif
    return calloc(n, size);
}

int hw_nsga2_pop_init(hw_nsga2_pop *p, int cap, int nvar, int nobj, int ncon)
{
    memset(p, 0, sizeof *p);
    if (cap < 0 || nvar < 1 || nobj < 1 || ncon < 0)
        return HW_ERR_INVALID;
    size_t c = cap > 0 ? (size_t)cap : 1;
    p->cap = cap;
    p->nvar = nvar;
    p->nobj = nobj;
    p->ncon = ncon;
    p->x = alloc_zeroed(c * (size_t)nvar, sizeof *p->x);
    p->f = alloc_zeroed(c * (size_t)nobj, sizeof *p->f);
    p->g = ncon > 0 ? alloc_zeroed(c * (size_t)ncon, sizeof *p->g) : NULL;
    p->cv = alloc_zeroed(c, sizeof *p->cv);
    p->status = alloc_zeroed(c, sizeof *p->status);
    p->rank = alloc_zeroed(c, sizeof *p->rank);
    p->crowd = alloc_zeroed(c, sizeof *p->crowd);
    if (!p->x || !p->f || (ncon > 0 && !p->g) || !p->cv || !p->status || !p->rank || !p->crowd) {
        hw_nsga2_pop_deinit(p);
        return HW_ERR_NOMEM;
    }
    return 0;
}

void hw_nsga2_pop_deinit(hw_nsga2_pop *p)
{
    free(p->x);
    free(p->f);
    free(p->g);
    free(p->cv);
    free(p->status);
    free(p->rank);
    free(p->crowd);
    memset(p, 0, sizeof *p);
}

void hw_nsga2_pop_copy_row(hw_nsga2_pop *dst, int j, const hw_nsga2_pop *src, int i)
{
    memcpy(dst->x + (size_t)j * dst->nvar, src->x + (size_t)i * src->nvar, sizeof(double) * (size_t)src->nvar);
    memcpy(dst->f + (size_t)j * dst->nobj, src->f + (size_t)i * src->nobj, sizeof(double) * (size_t)src->nobj);
    if (src->ncon > 0)
        memcpy(dst->g + (size_t)j * dst->ncon, src->g + (size_t)i * src->ncon,
               sizeof(double) * (size_t)src->ncon);
    dst->cv[j] = src->cv[i];
    dst->status[j] = src->status[i];
    dst->rank[j] = src->rank[i];
    dst->crowd[j] = src->crowd[i];
}

/* rows [row, row + cap) of the arena a as a population of cap rows (n = 0) whose arrays are a's */
static void pop_view(hw_nsga2_pop *v, const hw_nsga2_pop *a, int row, int cap)
{
    memset(v, 0, sizeof *v);
    v->cap = cap;
    v->nvar = a->nvar;
    v->nobj = a->nobj;
    v->ncon = a->ncon;
    v->x = a->x + (size_t)row * (size_t)a->nvar;
    v->f = a->f + (size_t)row * (size_t)a->nobj;
    v->g = a->ncon > 0 ? a->g + (size_t)row * (size_t)a->ncon : NULL;
    v->cv = a->cv + row;
    v->status = a->status + row;
    v->rank = a->rank + row;
    v->crowd = a->crowd + row;
}

/* r->pop and r->off: the halves of arena[r->cur] (the population keeps its size n) */
static void set_views(hw_nsga2 *r, int n)
{
    const int N = r->cfg.pop_size;
    pop_view(&r->pop, &r->arena[r->cur], 0, N);
    pop_view(&r->off, &r->arena[r->cur], N, N);
    r->pop.n = n;
}

void hw_nsga2_destroy(hw_nsga2 **run)
{
    if (run == NULL || *run == NULL)
        return;
    hw_nsga2 *r = *run;
    hw_nsga2_pop_deinit(&r->arena[0]);
    hw_nsga2_pop_deinit(&r->arena[1]);
    free(r->lower);
    free(r->upper);
    free(r->parents);
    free(r->idx);
    free(r->best);
    hw_nsga2_identity_free(r);
    free(r);
    *run = NULL;
}

int hw_nsga2_create(hw_nsga2 **out, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob, char *err,
                    size_t errn)
{
    *out = NULL;
    if (cfg->pop_size < 4 || cfg->pop_size % 2 != 0)
        return hw_errorf(err, errn, HW_ERR_INVALID, "population size must be even and >= 4 (got %d)",
                         cfg->pop_size);
    if (cfg->generations < 0 || cfg->max_evals < 0 || (cfg->generations == 0 && cfg->max_evals == 0))
        return hw_errorf(err, errn, HW_ERR_INVALID, "need a budget: generations > 0 or max_evals > 0");
    if (cfg->max_evals > 0 && cfg->max_evals < cfg->pop_size)
        return hw_errorf(err, errn, HW_ERR_INVALID, "max_evals %ld is below the population size %d",
                         cfg->max_evals, cfg->pop_size);
    if (!(cfg->pc >= 0.0 && cfg->pc <= 1.0) || !(cfg->pm <= 1.0) || !(cfg->eta_c >= 0.0) ||
        !(cfg->eta_m >= 0.0))
        return hw_errorf(err, errn, HW_ERR_INVALID,
                         "need 0 <= pc <= 1, pm <= 1 (negative = 1/n), eta_c >= 0, eta_m >= 0");
    if (!(cfg->checkpoint_seconds >= 0.0) || cfg->checkpoint_seconds > 1e9)
        return hw_errorf(err, errn, HW_ERR_INVALID, "checkpoint_seconds must be in [0, 1e9] (got %g)",
                         cfg->checkpoint_seconds);
    if (prob->nvar < 1 || prob->nobj < 1 || prob->ncon < 0 || !prob->lower || !prob->upper)
        return hw_errorf(err, errn, HW_ERR_INVALID, "problem needs nvar >= 1, nobj >= 1, ncon >= 0, bounds");
    for (int j = 0; j < prob->nvar; j++)
        if (!(isfinite(prob->lower[j]) && isfinite(prob->upper[j]) && prob->lower[j] <= prob->upper[j]))
            return hw_errorf(err, errn, HW_ERR_INVALID, "variable %d: bounds [%g, %g] are not finite and ordered",
                             j, prob->lower[j], prob->upper[j]);
    hw_nsga2 *r = calloc(1, sizeof *r);
    if (r == NULL)
        return HW_ERR_NOMEM;
    int N = cfg->pop_size, nv = prob->nvar;
    r->cfg = *cfg;
    r->prob = *prob;
    r->lower = malloc(sizeof *r->lower * (size_t)nv);
    r->upper = malloc(sizeof *r->upper * (size_t)nv);
    r->parents = malloc(sizeof *r->parents * (size_t)N);
    r->idx = malloc(sizeof *r->idx * (size_t)(2 * N));
    r->best = malloc(sizeof *r->best * (size_t)prob->nobj);
    int st = 0;
    if (!r->lower || !r->upper || !r->parents || !r->idx || !r->best)
        st = HW_ERR_NOMEM;
    for (int a = 0; a < 2 && st == 0; a++)
        st = hw_nsga2_pop_init(&r->arena[a], 2 * N, nv, prob->nobj, prob->ncon);
    if (st != 0) {
        hw_nsga2_destroy(&r);
        return hw_errorf(err, errn, st, "out of memory for a population of %d", N);
    }
    set_views(r, 0);
    memcpy(r->lower, prob->lower, sizeof *r->lower * (size_t)nv);
    memcpy(r->upper, prob->upper, sizeof *r->upper * (size_t)nv);
    r->prob.lower = r->lower;
    r->prob.upper = r->upper;
    if (r->cfg.ops.init == NULL)
        r->cfg.ops.init = hw_nsga2_init_uniform;
    if (r->cfg.ops.select == NULL)
        r->cfg.ops.select = hw_nsga2_select_tournament;
    if (r->cfg.ops.crossover == NULL)
        r->cfg.ops.crossover = hw_nsga2_crossover_sbx;
    if (r->cfg.ops.mutate == NULL)
        r->cfg.ops.mutate = hw_nsga2_mutate_pm;
    if ((st = hw_nsga2_identity_build(r, err, errn)) != 0) {
        hw_nsga2_destroy(&r);
        return st;
    }
    /* the identity is copied; its borrowed strings must not be reached through the run later */
    r->cfg.identity.name = r->cfg.identity.program = NULL;
    r->cfg.identity.fields = NULL;
    r->cfg.identity.nfields = 0;
    hw_nsga2_rng_seed(&r->rng, cfg->seed);
    r->rand = hw_nsga2_rand_from_rng(&r->rng);
    r->generation = -1;
    r->ck_generations = r->ck_generation = -1;
    r->ck_max_evals = -1;
    *out = r;
    return 0;
}

/* Evaluate rows [0, p->n) of p; failed evaluations become infeasible with FAIL values.  Non-finite
 * results are caught here, for every backend. */
static int evaluate(hw_nsga2 *r, const hw_nsga2_evaluator *ev, hw_nsga2_pop *p, char *err, size_t errn)
{
    int n = p->n, m = p->nobj, nc = p->ncon;
    memset(p->f, 0, sizeof *p->f * (size_t)n * (size_t)m);
    if (nc > 0)
        memset(p->g, 0, sizeof *p->g * (size_t)n * (size_t)nc);
    memset(p->status, 0, sizeof *p->status * (size_t)n);
    int st = ev->eval_batch(ev->ctx, &r->prob, n, p->x, p->f, nc > 0 ? p->g : NULL, p->status);
    if (st != 0)
        return hw_errorf(err, errn, st < 0 ? st : HW_ERR_CHILD, "evaluator failed: %s",
                         hw_status_string(st < 0 ? st : HW_ERR_CHILD));
    for (int i = 0; i < n; i++) {
        double *f = p->f + (size_t)i * m, *g = nc > 0 ? p->g + (size_t)i * nc : NULL;
        if (p->status[i] == HW_NSGA2_EVAL_OK && !(hw_all_finite(f, m) && (nc == 0 || hw_all_finite(g, nc))))
            p->status[i] = HW_NSGA2_EVAL_NONFINITE;
        if (p->status[i] != HW_NSGA2_EVAL_OK) {
            int kind = HW_NSGA2_EVAL_KIND(p->status[i]);
            r->failures++;
            r->fail_kind[kind < HW_NSGA2_NKIND ? kind : HW_NSGA2_EVAL_LOST]++;
            for (int k = 0; k < m; k++)
                f[k] = HW_NSGA2_FAIL_F;
            for (int k = 0; k < nc; k++)
                g[k] = 0.0;
            p->cv[i] = HW_NSGA2_FAIL_CV;
            continue;
        }
        double cv = 0.0;
        for (int k = 0; k < nc; k++)
            if (g[k] < 0.0)
                cv -= g[k];
        p->cv[i] = cv;
    }
    r->evals += n;
    return 0;
}

typedef struct cidx {
    double c;
    int i;
} cidx;

/* Larger crowding first; ties by index (deterministic). */
static int cmp_crowd_desc(const void *a, const void *b)
{
    const cidx *x = a, *y = b;
    if (x->c > y->c)
        return -1;
    if (x->c < y->c)
        return 1;
    return (x->i > y->i) - (x->i < y->i);
}

/* Rank p (all rows), crowding per front.  If keep > 0, also write into dst the `keep` survivors:
 * whole fronts in order, the last one truncated by descending crowding (Deb's crowding_fill). */
static int rank_and_crowd(hw_nsga2 *r, hw_nsga2_pop *p, hw_nsga2_pop *dst, int keep)
{
    int n = p->n, m = p->nobj;
    int nfront = hw_nsga2_sort(n, m, p->f, p->cv, p->rank);
    if (nfront < 0)
        return nfront;
    /* counting sort of the indices by rank: members of front k are contiguous, in index order */
    int *cnt = calloc((size_t)nfront + 2, sizeof *cnt);
    if (cnt == NULL)
        return HW_ERR_NOMEM;
    for (int i = 0; i < n; i++)
        cnt[p->rank[i] + 1]++;
    for (int k = 1; k <= nfront + 1; k++)
        cnt[k] += cnt[k - 1];
    for (int i = 0; i < n; i++)
        r->idx[cnt[p->rank[i]]++] = i;
    /* cnt[k] now holds the end of front k (1-based fronts start at cnt[k-1]) */
    int st = 0, taken = 0;
    for (int k = 1; k <= nfront && st == 0; k++) {
        int b = k == 1 ? 0 : cnt[k - 1], e = cnt[k];
        if (keep > 0 && taken >= keep)
            break;
        st = hw_nsga2_crowding(m, p->f, r->idx + b, e - b, p->crowd);
        if (st != 0 || keep <= 0)
            continue;
        if (taken + (e - b) <= keep) {
            for (int j = b; j < e; j++)
                hw_nsga2_pop_copy_row(dst, taken++, p, r->idx[j]);
        } else if (taken < keep) {
            cidx *c = malloc(sizeof *c * (size_t)(e - b));
            if (c == NULL) {
                st = HW_ERR_NOMEM;
                break;
            }
            for (int j = b; j < e; j++) {
                c[j - b].c = p->crowd[r->idx[j]];
                c[j - b].i = r->idx[j];
            }
            qsort(c, (size_t)(e - b), sizeof *c, cmp_crowd_desc);
            for (int j = 0; taken < keep; j++)
                hw_nsga2_pop_copy_row(dst, taken++, p, c[j].i);
            free(c);
        }
    }
    free(cnt);
    if (st == 0 && keep > 0)
        dst->n = taken;
    return st;
}

static void report(hw_nsga2 *r, int checkpoint)
{
    const hw_nsga2_pop *p = &r->pop;
    int m = p->nobj, nfeas = 0, nfront = 0, mb = m;
    double *best = r->best;
    for (int k = 0; k < mb; k++)
        best[k] = HUGE_VAL;
    for (int i = 0; i < p->n; i++)
        if (p->cv[i] <= 0.0) {
            nfeas++;
            nfront += p->rank[i] == 1;
            for (int k = 0; k < mb; k++)
                if (p->f[(size_t)i * m + k] < best[k])
                    best[k] = p->f[(size_t)i * m + k];
        }
    double hv = NAN;
    const int every = r->cfg.hv_every > 1 ? r->cfg.hv_every : 1;
    const int hv_due = hw_nsga2_done(r) || (r->cfg.hv_every >= 0 && r->generation % every == 0);
    int *idx = NULL, nd = -1; /* the front hv is computed on, handed to on_generation too */
    if (r->cfg.hv_ref != NULL && hv_due) {
        nd = hw_nsga2_front_indices_ranked(p, &idx);
        double *ff = nd > 0 ? malloc(sizeof *ff * (size_t)nd * (size_t)m) : NULL;
        if (nd == 0)
            hv = 0.0;
        else if (ff != NULL) {
            for (int j = 0; j < nd; j++)
                memcpy(ff + (size_t)j * m, p->f + (size_t)idx[j] * m, sizeof *ff * (size_t)m);
            if (hw_nsga2_hypervolume(nd, m, ff, r->cfg.hv_ref, &hv) != 0)
                hv = NAN;
        }
        free(ff);
    }
    if (r->cfg.progress != NULL) {
        FILE *o = r->cfg.progress;
        fprintf(o, "nsga2: gen %d evals %ld failed %ld feasible %d front %d best", r->generation, r->evals,
                r->failures, nfeas, nfront);
        for (int k = 0; k < mb && k < 4; k++)
            fprintf(o, " %.6g", best[k]);
        if (r->cfg.hv_ref != NULL)
            fprintf(o, " hv %.6f", hv);
        fputc('\n', o);
        fflush(o);
    }
    if (r->cfg.on_generation != NULL) {
        hw_nsga2_progress pr = {r->generation, r->evals, r->failures, nfeas, nfront, best, hv, p,
                                nd >= 0 ? idx : NULL, nd >= 0 ? nd : -1, checkpoint};
        if (r->cfg.on_generation(r->cfg.on_generation_ctx, &pr) != 0)
            r->stop = 1;
    }
    free(idx);
}

int hw_nsga2_done(const hw_nsga2 *r)
{
    if (r->generation < 0)
        return 0;
    if (r->stop)
        return 1;
    if (r->cfg.generations > 0 && r->generation >= r->cfg.generations)
        return 1;
    if (r->cfg.max_evals > 0 && r->evals + r->cfg.pop_size > r->cfg.max_evals)
        return 1;
    return 0;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Whether the generation just finished gets a checkpoint: the last always (a finished run leaves its
 * end state); by time, the first generation that ends checkpoint_seconds after the last write or,
 * before any, after the run's start (generation 0 included: a run whose initial population takes
 * less loses less than that if killed); by generations, generation 0 and every checkpoint_every-th. */
static int checkpoint_due(const hw_nsga2 *r)
{
    if (hw_nsga2_done(r))
        return 1;
    if (r->cfg.checkpoint_seconds > 0.0)
        return now_s() - r->ckpt_time >= r->cfg.checkpoint_seconds;
    if (r->generation == 0)
        return 1;
    int every = r->cfg.checkpoint_every > 0 ? r->cfg.checkpoint_every : 1;
    return r->generation % every == 0;
}

int hw_nsga2_step(hw_nsga2 *r, const hw_nsga2_evaluator *ev, char *err, size_t errn)
{
    int N = r->cfg.pop_size, nv = r->prob.nvar, st;
    const hw_nsga2_ops *ops = &r->cfg.ops;
    if (r->generation < 0) {
        r->ckpt_time = now_s(); /* the run's start: what a checkpoint by time is counted from */
        ops->init(ops->ctx, &r->cfg, &r->prob, &r->rand, N, r->pop.x);
        r->pop.n = N;
        if ((st = evaluate(r, ev, &r->pop, err, errn)) != 0)
            return st;
        if ((st = rank_and_crowd(r, &r->pop, NULL, 0)) != 0)
            return hw_errorf(err, errn, st, "sorting failed: %s", hw_status_string(st));
    } else {
        if ((st = ops->select(ops->ctx, &r->cfg, &r->pop, &r->rand, N, r->parents)) != 0)
            return hw_errorf(err, errn, st, "selection failed: %s", hw_status_string(st));
        /* the whole offspring batch exists before any evaluation */
        for (int k = 0; k < N; k += 2)
            ops->crossover(ops->ctx, &r->cfg, &r->prob, &r->rand, r->pop.x + (size_t)r->parents[k] * nv,
                           r->pop.x + (size_t)r->parents[k + 1] * nv, r->off.x + (size_t)k * nv,
                           r->off.x + (size_t)(k + 1) * nv);
        for (int k = 0; k < N; k++)
            ops->mutate(ops->ctx, &r->cfg, &r->prob, &r->rand, r->off.x + (size_t)k * nv);
        r->off.n = N;
        if ((st = evaluate(r, ev, &r->off, err, errn)) != 0)
            return st;
        /* parents then offspring, rows 0..2N-1 of one arena; the survivors into the other's first half */
        hw_nsga2_pop *mix = &r->arena[r->cur], next;
        mix->n = 2 * N;
        pop_view(&next, &r->arena[1 - r->cur], 0, N);
        if ((st = rank_and_crowd(r, mix, &next, N)) != 0)
            return hw_errorf(err, errn, st, "survival failed: %s", hw_status_string(st));
        r->cur = 1 - r->cur;
        set_views(r, next.n);
    }
    r->generation++;
    /* report first: a run killed between the two re-does this generation on resume */
    const int ckpt = r->cfg.checkpoint_path != NULL && checkpoint_due(r);
    report(r, ckpt);
    if (ckpt || (r->cfg.checkpoint_path != NULL && r->stop)) { /* a run stopped by the callback too */
        if ((st = hw_nsga2_save_checkpoint(r, r->cfg.checkpoint_path, err, errn)) != 0)
            return st;
        r->ckpt_time = now_s();
    }
    return 0;
}

int hw_nsga2_solve(hw_nsga2 *r, const hw_nsga2_evaluator *ev, char *err, size_t errn)
{
    do {
        int st = hw_nsga2_step(r, ev, err, errn);
        if (st != 0)
            return st;
    } while (!hw_nsga2_done(r));
    return 0;
}

const hw_nsga2_pop *hw_nsga2_population(const hw_nsga2 *r)
{
    return &r->pop;
}

int hw_nsga2_generation(const hw_nsga2 *r)
{
    return r->generation;
}

long hw_nsga2_evals(const hw_nsga2 *r)
{
    return r->evals;
}

long hw_nsga2_failures(const hw_nsga2 *r)
{
    return r->failures;
}

long hw_nsga2_failures_of_kind(const hw_nsga2 *r, int kind)
{
    return kind >= 0 && kind < HW_NSGA2_NKIND ? r->fail_kind[kind] : 0;
}

int hw_nsga2_run(const hw_nsga2_config *cfg, const hw_nsga2_problem *prob, const hw_nsga2_evaluator *ev,
                 hw_nsga2_pop *result, char *err, size_t errn)
{
    memset(result, 0, sizeof *result);
    hw_nsga2 *r;
    int st = hw_nsga2_create(&r, cfg, prob, err, errn);
    if (st != 0)
        return st;
    st = hw_nsga2_solve(r, ev, err, errn);
    if (st == 0)
        st = hw_nsga2_pop_init(result, r->pop.n, prob->nvar, prob->nobj, prob->ncon);
    if (st == 0) {
        for (int i = 0; i < r->pop.n; i++)
            hw_nsga2_pop_copy_row(result, i, &r->pop, i);
        result->n = r->pop.n;
    }
    hw_nsga2_destroy(&r);
    return st;
}
