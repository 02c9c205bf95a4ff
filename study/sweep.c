/* hillwalk — robustness maps over a grid or random samples of parameters or gain scales
 * (study/sweep.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "nsga2/nsga2.h"
#include "study/sweep.h"

/* A point's results travel through the evaluator as objectives, which must be finite: a NaN (speed
 * or COT of a walk without strides) is sent as this value and read back as NaN. */
#define NAN_CODE (-1.0e300)
#define NRES HW_SWEEP_NRES

static int term_exists(const hw_walker_model *m, const char *name)
{
    for (int i = 0; i < m->ctrl.nterms; i++)
        if (strcmp(m->ctrl.term[i].name, name) == 0)
            return 1;
    return 0;
}

int hw_sweep_axis_init(hw_sweep_axis *a, const hw_walker_model *m, const char *name, double from,
                       double to, int steps, char *err, size_t n)
{
    memset(a, 0, sizeof *a);
    if (!name || !name[0] || strlen(name) >= sizeof a->name)
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep axis: expected a parameter path, gain:TERM "
                         "or gains (at most %d characters)", HW_SWEEP_NAME_MAX - 1);
    if (!isfinite(from) || !isfinite(to))
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep axis '%s': expected finite from and to",
                         name);
    if (steps < 1 || steps > HW_SWEEP_MAX_STEPS)
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep axis '%s': expected 1..%d steps, got %d",
                         name, HW_SWEEP_MAX_STEPS, steps);
    snprintf(a->name, sizeof a->name, "%s", name);
    const size_t len = strlen(name);
    a->integer = (len > 5 && strcmp(name + len - 5, ".seed") == 0) ||
                 (len > 6 && strcmp(name + len - 6, ".count") == 0);
    a->from = from;
    a->to = to;
    a->steps = steps;
    if (strcmp(name, "gains") == 0) {
        a->kind = HW_SWEEP_GAINS_SCALE;
    } else if (strncmp(name, "gain:", 5) == 0) {
        a->kind = HW_SWEEP_TERM_SCALE;
        if (strlen(name + 5) >= sizeof a->term || !term_exists(m, name + 5))
            return hw_errorf(err, n, HW_ERR_NOTFOUND,
                             "sweep axis '%s': no controller term named '%s' (expected gain:TERM "
                             "with a term's name, e.g. gain:sol_kf)", name, name + 5);
        snprintf(a->term, sizeof a->term, "%s", name + 5);
    } else {
        a->kind = HW_SWEEP_PARAM;
    }
    /* the model must take both ends (an unknown path or a refused value fails here, not per point) */
    hw_walker_model *t = malloc(sizeof *t);
    if (!t)
        return hw_errorf(err, n, HW_ERR_NOMEM, "sweep: out of memory");
    int st = 0;
    for (int e = 0; e < 2 && st == 0; e++) {
        *t = *m;
        char msg[1024];
        double v = e ? to : from;
        if (a->integer)
            v = round(v);
        st = hw_sweep_apply(t, a, v, msg, sizeof msg);
        if (st)
            hw_errorf(err, n, st, "sweep axis '%s' = %g: %s", name, v, msg);
    }
    free(t);
    return st;
}

double hw_sweep_axis_value(const hw_sweep_axis *a, int k)
{
    double v = a->steps <= 1 ? a->from
                             : a->from + (a->to - a->from) * (double)k / (double)(a->steps - 1);
    return a->integer ? round(v) : v;
}

static uint64_t splitmix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double hw_sweep_sample_value(const hw_sweep_axis *a, double seed, int i, int k)
{
    uint64_t z = splitmix64(splitmix64((uint64_t)seed) ^ ((uint64_t)i * HW_SWEEP_MAX_AXES + (uint64_t)k));
    double u = (double)(z >> 11) * 0x1.0p-53;
    double v = a->from + (a->to - a->from) * u;
    return a->integer ? round(v) : v;
}

/* A finite number filling all of s[0..len). */
static int parse_num(const char *s, size_t len, double *v)
{
    char buf[64];
    if (len == 0 || len >= sizeof buf)
        return -1;
    memcpy(buf, s, len);
    buf[len] = '\0';
    char *end = NULL;
    *v = strtod(buf, &end);
    return end == buf + len && isfinite(*v) ? 0 : -1;
}

int hw_sweep_parse_vary(const char *spec, int steps_optional, char *name, size_t nn, double *lo,
                        double *hi, int *steps, char *err, size_t n)
{
    const char *form = steps_optional ? "NAME=LO:HI or NAME=LO:HI:N" : "NAME=LO:HI:N";
    const char *eq = spec ? strrchr(spec, '=') : NULL;
    if (!eq || eq == spec || (size_t)(eq - spec) >= nn)
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "--vary '%s': expected %s (a parameter path, gain:TERM or gains, then the "
                         "range, e.g. gains=0.9:1.1:5)", spec ? spec : "", form);
    snprintf(name, nn, "%.*s", (int)(eq - spec), spec);
    const char *r = eq + 1, *c1 = strchr(r, ':');
    const char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || (c2 && strchr(c2 + 1, ':')))
        return hw_errorf(err, n, HW_ERR_INVALID, "--vary '%s': expected %s after '=', got '%s'", spec,
                         form, r);
    const char *hi_end = c2 ? c2 : r + strlen(r);
    if (parse_num(r, (size_t)(c1 - r), lo) || parse_num(c1 + 1, (size_t)(hi_end - c1 - 1), hi))
        return hw_errorf(err, n, HW_ERR_INVALID, "--vary '%s': LO and HI must be finite numbers "
                         "(expected %s)", spec, form);
    *steps = 0;
    if (c2) {
        double v;
        if (parse_num(c2 + 1, strlen(c2 + 1), &v) || v != floor(v) || v < 1 || v > HW_SWEEP_MAX_STEPS)
            return hw_errorf(err, n, HW_ERR_INVALID, "--vary '%s': N must be an integer 1..%d, got '%s'",
                             spec, HW_SWEEP_MAX_STEPS, c2 + 1);
        *steps = (int)v;
    } else if (!steps_optional) {
        return hw_errorf(err, n, HW_ERR_INVALID, "--vary '%s': expected %s (N grid values; LO:HI "
                         "alone needs --seeds K)", spec, form);
    }
    return 0;
}

int hw_sweep_apply(hw_walker_model *m, const hw_sweep_axis *a, double v, char *err, size_t n)
{
    if (a->kind == HW_SWEEP_PARAM)
        return hw_walker_set_param(m, a->name, v, err, n);
    if (!isfinite(v))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a finite scale, got %g", a->name, v);
    for (int i = 0; i < m->ctrl.nterms; i++) {
        hw_ctrl_term *t = &m->ctrl.term[i];
        int hit = a->kind == HW_SWEEP_GAINS_SCALE ? t->sensor != HW_SENS_CONST
                                                  : strcmp(t->name, a->term) == 0;
        if (hit) {
            t->kp *= v;
            t->kd *= v;
        }
    }
    return hw_walker_model_finalize(m, err, n);
}

/* ---- evaluation ----------------------------------------------------------------------------- */

int hw_sweep_eval_init(hw_sweep_eval *e, const hw_walker_model *base, const hw_refdata *ref,
                       const hw_sweep_axis *axes, int naxes, char *err, size_t n)
{
    *e = (hw_sweep_eval){base, ref, axes, naxes, malloc(sizeof(hw_walker_model))};
    return e->scratch ? 0 : hw_errorf(err, n, HW_ERR_NOMEM, "sweep: out of memory");
}

void hw_sweep_eval_deinit(hw_sweep_eval *e)
{
    free(e->scratch);
    e->scratch = NULL;
}

hw_nsga2_problem hw_sweep_problem(const hw_sweep_axis *axes, int naxes, double *lo, double *hi)
{
    for (int k = 0; k < naxes; k++) {
        lo[k] = fmin(axes[k].from, axes[k].to);
        hi[k] = fmax(axes[k].from, axes[k].to);
        if (axes[k].integer) { /* the rounded values */
            lo[k] = floor(lo[k]);
            hi[k] = ceil(hi[k]);
        }
    }
    return (hw_nsga2_problem){naxes, NRES, 0, lo, hi};
}

static double enc(double x) { return isfinite(x) ? x : NAN_CODE; }
static double dec(double x) { return x == NAN_CODE ? (double)NAN : x; }

/* One point: f = outcome, time, distance, speed, steps, strides, COT.  Returns nonzero if the point
 * could not be set up or run. */
int hw_sweep_eval_fn(void *vctx, const double *x, double *f, double *g)
{
    (void)g;
    hw_sweep_eval *c = vctx;
    hw_walker_model *m = c->scratch;
    *m = *c->base;
    char err[1024];
    for (int k = 0; k < c->naxes; k++)
        if (hw_sweep_apply(m, &c->axes[k], x[k], err, sizeof err) != 0)
            return 1;
    hw_walker w;
    if (hw_walker_init(&w, m, err, sizeof err) != 0)
        return 2;
    int st = hw_walker_run(&w);
    hw_gait_summary *gs = st == 0 ? malloc(sizeof *gs) : NULL;
    if (gs && hw_gait_summarise_ref(&w, c->ref, gs, err, sizeof err) == 0) {
        f[0] = (double)gs->outcome;
        f[1] = enc(gs->time);
        f[2] = enc(gs->distance);
        f[3] = enc(gs->speed);
        f[4] = (double)gs->steps;
        f[5] = (double)gs->strides;
        f[6] = enc(gs->cot_metab);
        f[7] = enc(c->ref ? gs->R_angle_mean : (double)NAN);
        f[8] = enc(c->ref ? gs->R_moment_mean : (double)NAN);
    } else {
        st = st ? st : 3;
    }
    free(gs);
    hw_walker_deinit(&w);
    return st != 0;
}

int hw_sweep_run(hw_sweep *s, const hw_walker_model *base, const hw_sweep_axis *axes, int naxes,
                 const hw_sweep_opts *o, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    if (naxes < 1 || naxes > HW_SWEEP_MAX_AXES)
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep: expected 1..%d axes, got %d",
                         HW_SWEEP_MAX_AXES, naxes);
    if (o->samples < 0 || o->samples > HW_SWEEP_MAX_POINTS || !(o->seed >= 0.0 && o->seed <= 4294967295.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep: expected 0..%d samples and a seed "
                         "0..4294967295, got %d and %g", HW_SWEEP_MAX_POINTS, o->samples, o->seed);
    s->naxes = naxes;
    s->samples = o->samples;
    s->seed = o->seed;
    double np_d = 1.0;
    for (int k = 0; k < naxes; k++) {
        s->axis[k] = axes[k];
        np_d *= axes[k].steps;
    }
    if (o->samples > 0)
        np_d = o->samples;
    if (np_d > HW_SWEEP_MAX_POINTS)
        return hw_errorf(err, n, HW_ERR_LIMIT, "sweep: %.0f walks; expected at most %d", np_d,
                         HW_SWEEP_MAX_POINTS);
    s->npoints = (int)np_d;
    const int workers = o->workers;
    s->duration = base->duration;
    const int np = s->npoints;
    s->pt = calloc((size_t)np, sizeof *s->pt);
    double *x = calloc((size_t)np * HW_SWEEP_MAX_AXES, sizeof *x);
    double *f = calloc((size_t)np * NRES, sizeof *f);
    int *status = calloc((size_t)np, sizeof *status);
    hw_sweep_eval ctx;
    int st = hw_sweep_eval_init(&ctx, base, o->ref, s->axis, naxes, err, n);
    if (st == 0 && (!s->pt || !x || !f || !status))
        st = hw_errorf(err, n, HW_ERR_NOMEM, "sweep: out of memory");
    if (st)
        goto done;
    for (int p = 0; p < np; p++) {
        int rest = p;
        for (int k = 0; k < naxes; k++) {
            double v;
            if (o->samples > 0) {
                v = hw_sweep_sample_value(&axes[k], o->seed, p, k);
            } else {
                v = hw_sweep_axis_value(&axes[k], rest % axes[k].steps);
                rest /= axes[k].steps;
            }
            x[(size_t)p * naxes + k] = v;
        }
    }
    double lo[HW_SWEEP_MAX_AXES], hi[HW_SWEEP_MAX_AXES];
    hw_nsga2_problem prob = hw_sweep_problem(axes, naxes, lo, hi);
    hw_nsga2_pool *pool = NULL;
    hw_nsga2_serial ser = {hw_sweep_eval_fn, &ctx};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
    if (o->evaluator) {
        ev = *o->evaluator;
    } else if (workers != 1) {
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = workers;
        if ((st = hw_nsga2_pool_create(&pool, &pd, &prob, hw_sweep_eval_fn, &ctx, err, n)) != 0)
            goto done;
        ev = hw_nsga2_pool_evaluator(pool);
    }
    st = ev.eval_batch(ev.ctx, &prob, np, x, f, NULL, status);
    hw_nsga2_pool_destroy(&pool);
    if (st) {
        hw_errorf(err, n, st, "sweep: the evaluator failed (status %d)", st);
        goto done;
    }
    for (int p = 0; p < np; p++) {
        hw_sweep_point *q = &s->pt[p];
        const double *r = f + (size_t)p * NRES;
        for (int k = 0; k < naxes; k++)
            q->v[k] = x[(size_t)p * naxes + k];
        q->status = status[p];
        if (status[p] != 0) {
            q->outcome = HW_WALKER_SOLVER;
            q->time = q->distance = q->speed = q->cot = q->r_angles = q->r_moments = NAN;
            continue;
        }
        q->outcome = (hw_walker_outcome)(int)r[0];
        q->time = dec(r[1]);
        q->distance = dec(r[2]);
        q->speed = dec(r[3]);
        q->steps = (int)r[4];
        q->strides = (int)r[5];
        q->cot = dec(r[6]);
        q->r_angles = dec(r[7]);
        q->r_moments = dec(r[8]);
    }
done:
    hw_sweep_eval_deinit(&ctx);
    free(x);
    free(f);
    free(status);
    if (st) {
        free(s->pt);
        s->pt = NULL;
    }
    return st;
}

void hw_sweep_free(hw_sweep *s)
{
    if (!s)
        return;
    free(s->pt);
    s->pt = NULL;
    s->npoints = 0;
}
