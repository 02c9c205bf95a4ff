/* hillwalk — the robustness check of a walker (study/robust.h).  The walks go through the nsga2
 * pool as an evaluation of x = (scale, trial, tolerance factor, HAT offset) -> the walk's measures,
 * placed by index, so the results are the same whatever the number of workers. */
#include "study/robust.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc.h"
#include "core/hw.h"
#include "gait/gait.h"
#include "gait/refdata.h"
#include "nsga2/nsga2.h"
#include "study/internal.h"

_Static_assert(HW_ROBUST_MAX_FILES == HW_STUDY_MAX_FILES && HW_STUDY_PATH == 1024,
               "hw_robust_keys.files holds a study's files");

static uint64_t splitmix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

int hw_robust_sign(const char *name, int trial)
{
    uint64_t h = hw_fnv1a(HW_FNV1A_INIT, name, strlen(name));
    return splitmix64(h ^ splitmix64((uint64_t)trial)) >> 63 ? -1 : 1;
}

double hw_robust_factor(const char *name, int trial, double scale)
{
    return trial <= 0 ? 1.0 : 1.0 + scale * (double)hw_robust_sign(name, trial);
}

/* ---- the perturbed parameters ------------------------------------------------------------------ */

static int add_key(hw_robust_keys *k, const hw_node *at, const char *name, char *err, size_t n)
{
    if (k->n >= HW_ROBUST_MAX_KEYS)
        return hw_node_errorf(at, err, n, HW_ERR_LIMIT, "more than %d parameters to perturb",
                              HW_ROBUST_MAX_KEYS);
    if (strlen(name) >= HW_ROBUST_KEY)
        return hw_node_errorf(at, err, n, HW_ERR_LIMIT, "parameter name longer than %d characters",
                              HW_ROBUST_KEY - 1);
    snprintf(k->key[k->n], HW_ROBUST_KEY, "%s", name);
    k->file[k->n] = hw_study_file_index(k->files, k->nfile, hw_node_file(at));
    k->line[k->n++] = hw_node_line(at);
    return 0;
}

int hw_robust_keys_load(hw_robust_keys *k, const char *path, char *err, size_t n)
{
    memset(k, 0, sizeof *k);
    snprintf(k->path, sizeof k->path, "%s", path);
    hw_doc *doc = NULL;
    int st = hw_study_doc_load(path, &doc, k->files, &k->nfile, err, n);
    if (st)
        return st;
    const hw_node *root = hw_doc_root(doc);
    const hw_node *set = hw_node_get(root, "set"), *ps = hw_node_get(root, "parameters");
    if (set) {
        if ((st = hw_node_expect(set, HW_NODE_MAP, "set", err, n)) == 0)
            for (int i = 0; st == 0 && i < hw_node_size(set); i++) {
                const char *key = hw_node_key_at(set, i);
                if (strncmp(key, "run.", 4) != 0 && strncmp(key, "integrator.", 11) != 0)
                    st = add_key(k, hw_node_at(set, i), key, err, n);
            }
    } else if (ps) {
        if ((st = hw_node_expect(ps, HW_NODE_SEQ, "parameters", err, n)) == 0)
            for (int i = 0; st == 0 && i < hw_node_size(ps); i++) {
                const char *name = NULL;
                const hw_node *e = hw_node_at(ps, i);
                if ((st = hw_node_expect(e, HW_NODE_MAP, "a parameter entry", err, n)) == 0 &&
                    (st = hw_node_string(e, "name", &name, err, n)) == 0)
                    st = add_key(k, e, name, err, n);
            }
    } else
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE, "neither 'set:' (a params file) nor "
                            "'parameters:' (a study file): expected the parameters to perturb");
    if (st == 0 && k->n == 0)
        st = hw_node_errorf(set ? set : ps, err, n, HW_ERR_INVALID, "no parameter to perturb "
                            "(run.* and integrator.* keys are not the walker's)");
    hw_doc_destroy(&doc);
    return st;
}

int hw_robust_keys_values(hw_robust_keys *k, const hw_walker_model *m, char *err, size_t n)
{
    for (int i = 0; i < k->n; i++) {
        char msg[768];
        int st = hw_walker_get_param(m, k->key[i], &k->value[i], msg, sizeof msg);
        if (st)
            return hw_errorf(err, n, st, "%s:%d: %s", k->files[k->file[i]], k->line[i], msg);
        if (!isfinite(k->value[i]))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s:%d: parameter '%s' is %g (expected a "
                             "finite value to perturb)", k->files[k->file[i]], k->line[i], k->key[i],
                             k->value[i]);
    }
    return 0;
}

int hw_robust_apply(hw_walker_model *m, const hw_robust_keys *k, int trial, double scale,
                    double hat, char *err, size_t n)
{
    if (trial <= 0)
        return 0;
    for (int i = 0; i < k->n; i++) {
        int st = hw_walker_set_param(m, k->key[i], k->value[i] * hw_robust_factor(k->key[i], trial, scale),
                                     err, n);
        if (st)
            return st;
    }
    if (hat > 0.0)
        m->skel.q0[2] += hat * (double)hw_robust_sign("initial.q.theta", trial);
    return 0;
}

void hw_robust_scale_tolerances(hw_walker_model *m, double factor)
{
    m->cfg.rtol *= factor;
    m->cfg.atol *= factor;
    m->atol_q *= factor;
    m->atol_qd *= factor;
    m->atol_a *= factor;
    m->atol_lce *= factor;
    m->atol_energy *= factor;
}

/* ---- the walks --------------------------------------------------------------------------------- */

#define NX 4
#define NRES 9
#define NAN_CODE (-1.0e300)

static double enc(double x) { return isfinite(x) ? x : NAN_CODE; }
static double dec(double x) { return x == NAN_CODE ? (double)NAN : x; }

typedef struct eval_ctx {
    const hw_walker_model *base;
    const hw_robust_keys *keys;
    const hw_refdata *ref;
    hw_walker_model *scratch;
    hw_gait_summary *g;
} eval_ctx;

/* x = scale, trial, tolerance factor, HAT offset -> f = outcome, time, speed, R_mean, R[3], COT,
 * strides.  Nonzero if the walk could not be set up or run. */
static int eval_fn(void *vctx, const double *x, double *f, double *g)
{
    (void)g;
    eval_ctx *c = vctx;
    hw_walker_model *m = c->scratch;
    *m = *c->base;
    char err[1024];
    if (hw_robust_apply(m, c->keys, (int)x[1], x[0], x[3], err, sizeof err) != 0)
        return 1;
    if (x[2] != 1.0)
        hw_robust_scale_tolerances(m, x[2]);
    hw_walker w;
    if (hw_walker_init(&w, m, err, sizeof err) != 0)
        return 2;
    int st = hw_walker_run(&w);
    if (st == 0 && hw_gait_summarise_ref(&w, c->ref, c->g, err, sizeof err) == 0) {
        const hw_gait_summary *s = c->g;
        double v[NRES] = {(double)w.outcome, w.t_end, s->speed,
                          c->ref ? s->R_angle_mean : (double)NAN,
                          c->ref ? s->R_angle[0] : (double)NAN, c->ref ? s->R_angle[1] : (double)NAN,
                          c->ref ? s->R_angle[2] : (double)NAN, s->cot_metab,
                          (double)s->sequence_ok};
        for (int i = 0; i < NRES; i++)
            f[i] = enc(v[i]);
    } else if (st == 0) { /* nothing to summarise: a run that ended at once */
        double v[NRES] = {(double)w.outcome, w.t_end, NAN, NAN, NAN, NAN, NAN, NAN, 0};
        for (int i = 0; i < NRES; i++)
            f[i] = enc(v[i]);
    }
    hw_walker_deinit(&w);
    return st != 0;
}

static void unpack(const double *f, int status, hw_robust_walk *w)
{
    memset(w, 0, sizeof *w);
    w->status = status;
    if (status != 0) {
        w->outcome = HW_WALKER_SOLVER;
        w->time = w->speed = w->R_mean = w->cot = (double)NAN;
        w->R[0] = w->R[1] = w->R[2] = (double)NAN;
        return;
    }
    w->outcome = (hw_walker_outcome)(int)f[0];
    w->time = dec(f[1]);
    w->speed = dec(f[2]);
    w->R_mean = dec(f[3]);
    for (int k = 0; k < 3; k++)
        w->R[k] = dec(f[4 + k]);
    w->cot = dec(f[7]);
    w->strides = (int)f[8];
}

int hw_robust_run(hw_robust *r, const hw_walker_model *base, const hw_robust_keys *keys,
                  const hw_robust_def *d, char *err, size_t n)
{
    memset(r, 0, sizeof *r);
    if (d->trials < 1 || d->trials > HW_ROBUST_MAX_TRIALS || d->nscales < 1 ||
        d->nscales > HW_ROBUST_MAX_SCALES || !(d->hat >= 0.0 && d->hat < 1.0) ||
        !(d->tight == 0.0 || (d->tight > 0.0 && d->tight < 1.0)))
        return hw_errorf(err, n, HW_ERR_INVALID, "robust: %d trials, %d scales, HAT offset %g, "
                         "tight factor %g: expected 1..%d, 1..%d, 0 <= offset < 1 rad, 0 or 0 < "
                         "factor < 1", d->trials, d->nscales, d->hat, d->tight, HW_ROBUST_MAX_TRIALS,
                         HW_ROBUST_MAX_SCALES);
    for (int s = 0; s < d->nscales; s++)
        if (!(d->scale[s] >= 0.0 && d->scale[s] < 1.0))
            return hw_errorf(err, n, HW_ERR_INVALID, "robust: scale %g: expected 0 <= scale < 1",
                             d->scale[s]);
    r->def = *d;
    r->duration = base->duration;
    const int nw = 1 + (d->tight > 0.0) + d->nscales * d->trials;
    r->walk = calloc((size_t)d->nscales * (size_t)d->trials, sizeof *r->walk);
    double *x = calloc((size_t)nw * NX, sizeof *x), *f = calloc((size_t)nw * NRES, sizeof *f);
    int *status = calloc((size_t)nw, sizeof *status);
    eval_ctx c = {base, keys, d->ref, malloc(sizeof *c.scratch), malloc(sizeof *c.g)};
    hw_nsga2_pool *pool = NULL;
    int st = 0;
    if (!r->walk || !x || !f || !status || !c.scratch || !c.g) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "robust: out of memory");
        goto done;
    }
    /* walk 0: as loaded; 1: tight (if any); then scale-major, trial 1..N */
    int w = 0;
    x[w * NX + 2] = 1.0, w++;
    if (d->tight > 0.0)
        x[w * NX + 2] = d->tight, w++;
    for (int s = 0; s < d->nscales; s++)
        for (int k = 1; k <= d->trials; k++, w++) {
            x[w * NX + 0] = d->scale[s];
            x[w * NX + 1] = k;
            x[w * NX + 2] = 1.0;
            x[w * NX + 3] = d->hat;
        }
    double lo[NX] = {0, 0, 0, 0}, hi[NX] = {1, HW_ROBUST_MAX_TRIALS, 1, 1};
    hw_nsga2_problem prob = {NX, NRES, 0, lo, hi};
    hw_nsga2_serial ser = {eval_fn, &c};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
    if (d->workers > 1) {
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = d->workers;
        fflush(NULL);
        if ((st = hw_nsga2_pool_create(&pool, &pd, &prob, eval_fn, &c, err, n)) != 0)
            goto done;
        ev = hw_nsga2_pool_evaluator(pool);
    }
    if ((st = ev.eval_batch(ev.ctx, &prob, nw, x, f, NULL, status)) != 0) {
        hw_errorf(err, n, st, "robust: the evaluator failed (status %d)", st);
        goto done;
    }
    w = 0;
    unpack(f, status[0], &r->base), w++;
    if (d->tight > 0.0)
        unpack(f + NRES, status[1], &r->tight), w++;
    else
        r->tight.status = -1;
    for (int i = 0; i < d->nscales * d->trials; i++, w++)
        unpack(f + (size_t)w * NRES, status[w], &r->walk[i]);
done:
    hw_nsga2_pool_destroy(&pool);
    free(x);
    free(f);
    free(status);
    free(c.scratch);
    free(c.g);
    if (st)
        hw_robust_free(r);
    return st;
}

void hw_robust_free(hw_robust *r)
{
    free(r->walk);
    r->walk = NULL;
}

void hw_robust_stats_of(const hw_robust_walk *w, int n, double lo, double hi, hw_robust_stats *st)
{
    memset(st, 0, sizeof *st);
    st->n = n;
    st->speed_min = st->R_min = st->cot_min = st->fall_min = HUGE_VAL;
    st->speed_max = st->R_max = st->cot_max = st->fall_max = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        const hw_robust_walk *a = &w[i];
        if (a->status != 0 || a->outcome != HW_WALKER_COMPLETED) {
            if (a->status == 0) {
                st->fall_min = fmin(st->fall_min, a->time);
                st->fall_max = fmax(st->fall_max, a->time);
            }
            continue;
        }
        st->completed++;
        st->in_window += lo > hi || (a->speed >= lo && a->speed <= hi);
        st->speed_min = fmin(st->speed_min, a->speed);
        st->speed_max = fmax(st->speed_max, a->speed);
        st->R_min = fmin(st->R_min, a->R_mean);
        st->R_max = fmax(st->R_max, a->R_mean);
        st->cot_min = fmin(st->cot_min, a->cot);
        st->cot_max = fmax(st->cot_max, a->cot);
    }
    if (st->completed == 0)
        st->speed_min = st->speed_max = st->R_min = st->R_max = st->cot_min = st->cot_max = NAN;
    if (st->fall_min > st->fall_max)
        st->fall_min = st->fall_max = NAN;
}
