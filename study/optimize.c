/* hillwalk — running a study: NSGA-II (constrained domination) over the nsga2 process pool, a
 * checkpoint every generation, the evaluation record files, progress (study/study.h).
 *
 * The genes are the parameters normalised to [0, 1] by their bounds (ARCHITECTURE.md, "The
 * Chapter 3 study").  Each evaluation returns, besides the objectives and the two constraints (fall, speed window), the
 * gait measures of study.h's packing; they travel through the pool as extra constraint slots of an
 * enlarged problem and are taken off by this file's evaluator before NSGA-II sees the batch, so the
 * record files hold every evaluation's measures whatever process evaluated it.
 *
 * Resume: the checkpoint holds the population; the record files are cut back to the checkpoint's
 * generation (a run killed inside a generation re-evaluates it, with the same results), so a resumed
 * study ends with the same files as an uninterrupted one.  The checkpoint records the run's identity
 * (the nsga2 settings, a content hash of the study, model, params and reference files, and the
 * settings that can differ between runs of the same files); --resume refuses a checkpoint of another
 * identity and a new run refuses to overwrite another's checkpoint unless forced. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/doc.h"
#include "model/sections.h"
#include "nsga2/nsga2.h"
#include "study/internal.h"

#define NCON 3

typedef struct opt {
    const hw_study *s;
    const hw_study_run_def *def;
    hw_study_eval ev;
    hw_nsga2 *run;
    hw_nsga2_evaluator inner;
    hw_nsga2_problem prob_aux;
    int ncon_aux;
    double *fbuf, *gbuf;
    int cap;
    FILE *evals_fp, *arch_fp, *log_fp;
    long walkers, steady, feasible, fallers;
    double sim_time;   /* s simulated by this process's evaluations */
    double t0;
    int gen0;
    int tty_line;      /* an updating progress line is open */
    char idtext[10][4096]; /* identity field values (copied by hw_nsga2_create) */
} opt;

hw_study_run_def hw_study_default_run_def(void)
{
    hw_study_run_def d;
    memset(&d, 0, sizeof d);
    d.workers = -1;
    d.program = "hillwalk optimize";
    return d;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- evaluation -------------------------------------------------------------------------------- */

/* The pool's evaluation function: u (nvar genes) → f (nobj), g (NCON + HW_STUDY_NAUX). */
int hw_study_eval_fn(void *ctx, const double *u, double *f, double *g)
{
    const hw_study_eval *e = ctx;
    double x[HW_STUDY_MAX_VARS];
    hw_study_denormalise(e->s, u, x);
    hw_study_result r;
    char err[256];
    int st = hw_study_evaluate(e, x, &r, err, sizeof err);
    if (st)
        return st;
    memcpy(f, r.f, sizeof *f * (size_t)e->s->nobj);
    g[0] = -r.v_fall;
    g[1] = -r.v_speed;
    g[2] = -r.v_limit;
    hw_study_result_pack(&r, g + NCON);
    return 0;
}

static int ensure(opt *o, int n)
{
    if (n <= o->cap)
        return 0;
    const hw_study *s = o->s;
    double *f = realloc(o->fbuf, sizeof *f * (size_t)n * (size_t)s->nobj);
    if (f)
        o->fbuf = f;
    double *g = realloc(o->gbuf, sizeof *g * (size_t)n * (size_t)o->ncon_aux);
    if (g)
        o->gbuf = g;
    if (!f || !g)
        return HW_ERR_NOMEM;
    o->cap = n;
    return 0;
}

/* NSGA-II's evaluator: the inner one (pool or serial) on the enlarged problem; the measures go to
 * the record files, objectives and constraints to NSGA-II. */
static int study_batch(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *f,
                       double *g, int *status)
{
    opt *o = ctx;
    const hw_study *s = o->s;
    if (ensure(o, n) != 0)
        return HW_ERR_NOMEM;
    memset(o->gbuf, 0, sizeof *o->gbuf * (size_t)n * (size_t)o->ncon_aux);
    int st = o->inner.eval_batch(o->inner.ctx, &o->prob_aux, n, x, o->fbuf, o->gbuf, status);
    if (st)
        return st;
    int gen = hw_nsga2_generation(o->run) + 1;
    for (int i = 0; i < n; i++) {
        const double *gi = o->gbuf + (size_t)i * o->ncon_aux, *aux = gi + NCON;
        memcpy(f + (size_t)i * s->nobj, o->fbuf + (size_t)i * s->nobj, sizeof *f * (size_t)s->nobj);
        memcpy(g + (size_t)i * prob->ncon, gi, sizeof *g * NCON);
        double xp[HW_STUDY_MAX_VARS], cvs[4] = {-gi[0] - gi[1] - gi[2], -gi[0], -gi[1], -gi[2]};
        hw_study_denormalise(s, x + (size_t)i * s->nvar, xp);
        int ok = status[i] == HW_NSGA2_EVAL_OK;
        if (ok)
            o->sim_time += aux[2];
        hw_study_csv_row(o->evals_fp, s, gen, i, status[i], xp, f + (size_t)i * s->nobj, cvs, aux);
        if (ok && (int)aux[0] == HW_WALKER_COMPLETED) {
            hw_study_csv_row(o->arch_fp, s, gen, i, status[i], xp, f + (size_t)i * s->nobj, cvs,
                             aux);
            o->walkers++;
            o->steady += aux[1] != 0.0;
            o->feasible += cvs[0] == 0.0;
        } else if (ok)
            o->fallers++;
    }
    if (fflush(o->evals_fp) != 0 || fflush(o->arch_fp) != 0)
        return HW_ERR_IO;
    return 0;
}

/* Gene u with lo + u (hi − lo) == x exactly where a few ulps of u allow it (the seed at the starts
 * evaluates the starts themselves), else the nearest. */
static double gene_of(const hw_study_var *v, double x)
{
    double r = v->hi - v->lo;
    if (!(r > 0))
        return 0.0;
    double u = fmin(1.0, fmax(0.0, (x - v->lo) / r));
    double best = u, err = fabs(v->lo + u * r - x);
    double dn = u, up = u;
    for (int k = 0; k < 8 && err > 0; k++) {
        dn = nextafter(dn, 0.0);
        up = nextafter(up, 1.0);
        double c[2] = {dn, up};
        for (int j = 0; j < 2; j++) {
            double e = fabs(v->lo + c[j] * r - x);
            if (e < err) {
                err = e;
                best = c[j];
            }
        }
    }
    return best;
}

/* Initial population: uniform in the bounds, then the first round(fraction N) individuals at the
 * starts (the first exactly, the others scattered by ± spread of each range). */
static void init_seeded(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                        const hw_nsga2_rand *r, int n, double *x)
{
    const hw_study *s = ctx;
    hw_nsga2_init_uniform(NULL, cfg, prob, r, n, x);
    int k = (int)floor(s->seed_fraction * n + 0.5);
    for (int i = 0; i < k && i < n; i++)
        for (int j = 0; j < s->nvar; j++) {
            const hw_study_var *v = &s->var[j];
            if (!v->has_start)
                continue;
            double u = gene_of(v, v->x0);
            if (i > 0)
                u = fmin(1.0, fmax(0.0, u + s->seed_spread * (2.0 * r->uniform(r->ctx) - 1.0)));
            x[(size_t)i * s->nvar + j] = u;
        }
}

/* ---- progress and log -------------------------------------------------------------------------- */

static void fmt_time(char *b, size_t n, double t)
{
    if (!isfinite(t) || t < 0)
        snprintf(b, n, "?");
    else if (t < 60)
        snprintf(b, n, "%.0fs", t);
    else if (t < 3600)
        snprintf(b, n, "%dm%02ds", (int)(t / 60), (int)fmod(t, 60));
    else
        snprintf(b, n, "%dh%02dm", (int)(t / 3600), (int)fmod(t / 60, 60));
}

static int on_gen(void *ctx, const hw_nsga2_progress *p)
{
    opt *o = ctx;
    const hw_study *s = o->s;
    fprintf(o->log_fp, "%d,%ld,%ld,%ld,%ld,%ld,%ld,%d,%d", p->generation, p->evals, p->failures,
            o->walkers, o->steady, o->feasible, o->fallers, p->nfeasible, p->nfront);
    for (int j = 0; j < s->nobj; j++)
        fprintf(o->log_fp, isfinite(p->best[j]) ? ",%.17g" : ",nan", p->best[j]);
    fprintf(o->log_fp, ",%.17g\n", p->hv);
    fflush(o->log_fp);
    FILE *pf = o->def->progress;
    if (!pf)
        return o->def->on_generation ? o->def->on_generation(o->def->on_generation_ctx, p) : 0;
    double el = now_s() - o->t0;
    int done = p->generation - o->gen0, left = s->generations - p->generation;
    char te[32], tl[32], line[512];
    fmt_time(te, sizeof te, el);
    fmt_time(tl, sizeof tl, done > 0 ? el / done * left : (double)NAN);
    int k = snprintf(line, sizeof line, "%s: gen %d/%d  evals %ld  walkers %ld (%ld in window)  best",
                     s->name, p->generation, s->generations, p->evals, o->walkers, o->feasible);
    for (int j = 0; j < s->nobj && k > 0 && (size_t)k < sizeof line; j++) {
        int ob = s->obj[j];
        static const char *const labs[HW_STUDY_NOBJ_KINDS] = {"COT", "R", "COTmech", "Rmoment",
                                                              "Rhip", "Rknee", "Rankle", "Rmin"};
        const char *lab = ob >= 0 && ob < HW_STUDY_NOBJ_KINDS ? labs[ob] : "?";
        double v = ob == HW_STUDY_COT_METAB || ob == HW_STUDY_COT_MECH ? p->best[j] : 1.0 - p->best[j];
        k += snprintf(line + k, sizeof line - (size_t)k, isfinite(p->best[j]) ? " %s %.4f" : " %s -",
                      lab, v);
    }
    if (k > 0 && (size_t)k < sizeof line)
        snprintf(line + k, sizeof line - (size_t)k, "  hv %.4g  %s elapsed, %s left", p->hv, te,
                 left > 0 ? tl : "0s");
    if (o->def->progress_tty) {
        fprintf(pf, "\r%s\033[K", line);
        o->tty_line = 1;
    } else
        fprintf(pf, "%s\n", line);
    fflush(pf);
    return o->def->on_generation ? o->def->on_generation(o->def->on_generation_ctx, p) : 0;
}

static void log_header(FILE *fp, const hw_study *s)
{
    fprintf(fp, "generation,evals,failures,walkers,steady,in_window,fallers,pop_feasible,front");
    for (int j = 0; j < s->nobj; j++)
        fprintf(fp, ",best_%s", hw_study_obj_name(s->obj[j]));
    fprintf(fp, ",hv\n");
}

/* ---- identity ---------------------------------------------------------------------------------- */

/* Content hash of the study file and its bases, each in turn (but its robust: and generations:
 * entries: hw_study_file_hash),
 * the model file and every file it is read from (its includes, to any depth; a derived model's
 * base and the base's files: hw_model_docs_load's file list), the base params and the reference
 * curves, into *h; into *legacy the same with the study file's generations: entry in, the hash of
 * checkpoints written before the budget was left out of it. */
static int study_hash(const hw_study *s, uint64_t *h, uint64_t *legacy, char *err, size_t n)
{
    *h = *legacy = HW_NSGA2_HASH_INIT;
    int st;
    for (int i = 0; i < s->nfile; i++) /* the study file, then its bases */
        if ((st = hw_study_file_hash(s->file[i], 1, h, err, n)) ||
            (st = hw_study_file_hash(s->file[i], 0, legacy, err, n)))
            return st;
    const char *files[3] = {s->model, s->params[0] ? s->params : NULL, s->ref};
    for (int i = 0; i < 3 && st == 0; i++)
        if (files[i] && !(st = hw_nsga2_hash_file(files[i], h, err, n)))
            st = hw_nsga2_hash_file(files[i], legacy, err, n);
    if (st)
        return st;
    hw_model_docs d;
    if ((st = hw_model_docs_load(&d, s->model, err, n)))
        return st;
    for (int i = 1; st == 0 && i < d.nfile; i++) /* file 0 is the model file, hashed above */
        if (!(st = hw_nsga2_hash_file(d.file[i], h, err, n)))
            st = hw_nsga2_hash_file(d.file[i], legacy, err, n);
    hw_model_docs_free(&d);
    return st;
}

/* The shortest %g form of v that reads back to v exactly, appended to b[n] at *len. */
static void put_num(char *b, size_t n, size_t *len, const char *sep, double v)
{
    char t[40];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(t, sizeof t, "%.*g", prec, v);
        if (strtod(t, NULL) == v)
            break;
    }
    if (*len < n)
        *len += (size_t)snprintf(b + *len, n - *len, "%s%s", sep, t);
}

/* The identity fields beyond what the nsga2 run records itself (sizes, seed, operators, gene
 * bounds, the budget: its generations, which an extension may raise) and the content hash: every setting that can differ between two runs of the same files
 * (command-line overrides, values taken from the model).  Values are written into text[n]. */
static int identity_fields(const opt *o, hw_nsga2_id_field *f, char (*text)[4096])
{
    const hw_study *s = o->s;
    static const char *const keys[] = {"duration", "leg_length", "speed_window", "falls",
                                       "objectives", "init_seeding", "parameter_bounds"};
    const size_t N = sizeof text[0];
    size_t len[7] = {0};
    for (int k = 0; k < 7; k++) {
        text[k][0] = '\0';
        f[k].key = keys[k];
        f[k].value = text[k];
    }
    put_num(text[0], N, &len[0], "", o->ev.model->duration);
    put_num(text[1], N, &len[1], "", o->ev.leg_length);
    if (s->speed_on) {
        put_num(text[2], N, &len[2], "", s->speed_lo);
        put_num(text[2], N, &len[2], " ", s->speed_hi);
    } else
        len[2] = (size_t)snprintf(text[2], N, "none");
    put_num(text[3], N, &len[3], "", s->fall_base);
    put_num(text[3], N, &len[3], " ", s->fall_scale);
    put_num(text[3], N, &len[3], " ", s->fall_min_progress);
    if (len[3] < N)
        len[3] += (size_t)snprintf(text[3] + len[3], N - len[3], " %d", o->ev.min_strides);
    for (int j = 0; j < s->nobj; j++) {
        if (len[4] < N)
            len[4] += (size_t)snprintf(text[4] + len[4], N - len[4], "%s%s", j ? " " : "",
                                       hw_study_obj_name(s->obj[j]));
        put_num(text[4], N, &len[4], " ", s->hv_ref[j]);
    }
    len[5] = (size_t)snprintf(text[5], N, "seeded");
    put_num(text[5], N, &len[5], " ", s->seed_fraction);
    put_num(text[5], N, &len[5], " ", s->seed_spread);
    /* physical bounds: per_kg ones depend on the model's mass */
    for (int i = 0; i < s->nvar; i++) {
        put_num(text[6], N, &len[6], i ? " " : "", s->var[i].lo);
        put_num(text[6], N, &len[6], " ", s->var[i].hi);
    }
    int nf = 7;
    if (s->lim_on) { /* a study without constraints keeps the identity it always had */
        static const char *const lk[4] = {"limit_work_max", "hip", "knee", "ankle"};
        text[nf][0] = '\0';
        f[nf].key = "constraints";
        f[nf].value = text[nf];
        size_t l = 0;
        for (int k = 0; k < 4; k++)
            if (s->lim_max[k] >= 0.0) {
                if (l < N)
                    l += (size_t)snprintf(text[nf] + l, N - l, "%s%s", l ? " " : "", lk[k]);
                put_num(text[nf], N, &l, " ", s->lim_max[k]);
            }
        if (s->ang_joint >= 0) {
            static const char *const jn[3] = {"hip", "knee", "ankle"};
            if (l < N)
                l += (size_t)snprintf(text[nf] + l, N - l, "%sangle_min %s %d %d", l ? " " : "",
                                      jn[s->ang_joint], s->ang_from, s->ang_to);
            put_num(text[nf], N, &l, " ", s->ang_min_deg);
        }
        if (s->angx_joint >= 0) {
            static const char *const jn[3] = {"hip", "knee", "ankle"};
            if (l < N)
                l += (size_t)snprintf(text[nf] + l, N - l, "%sangle_max %s %d %d", l ? " " : "",
                                      jn[s->angx_joint], s->angx_from, s->angx_to);
            put_num(text[nf], N, &l, " ", s->ang_max_deg);
        }
        nf++;
    }
    if (s->starts[0]) { /* starts from a file (hw_study_set_starts): their values, "-" for none */
        text[nf][0] = '\0';
        f[nf].key = "starts";
        f[nf].value = text[nf];
        size_t l = 0;
        for (int i = 0; i < s->nvar; i++) {
            if (s->var[i].has_start)
                put_num(text[nf], N, &l, i ? " " : "", s->var[i].x0);
            else if (l < N)
                l += (size_t)snprintf(text[nf] + l, N - l, "%s-", i ? " " : "");
        }
        nf++;
    }
    return nf;
}

/* Begin the checkpointed run (hw_nsga2_checkpoint_begin: a resume loads a checkpoint of the same
 * identity and budget, an extension one of a budget up to the run's; a new run refuses a folder
 * holding a checkpoint unless forced); an extension notes the new budget in budget.csv, a new run
 * removes the result files of an earlier one. */
static int begin(opt *o, char *err, size_t n)
{
    const char *out = o->def->out;
    const int mode = o->def->extend   ? HW_NSGA2_BEGIN_EXTEND
                     : o->def->resume ? HW_NSGA2_BEGIN_RESUME
                                      : HW_NSGA2_BEGIN_NEW;
    char ck[HW_STUDY_PATH + 32], bp[HW_STUDY_PATH + 32];
    snprintf(ck, sizeof ck, "%s/checkpoint.txt", out);
    snprintf(bp, sizeof bp, "%s/budget.csv", out);
    int st = hw_nsga2_checkpoint_begin(o->run, ck, mode, o->def->force, err, n);
    if (st) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", err);
        if (mode != HW_NSGA2_BEGIN_NEW)
            hw_errorf(err, n, st, "cannot %s: %s%s", o->def->extend ? "extend" : "resume", msg,
                      st == HW_ERR_LIMIT     ? " (--extend)"
                      : st == HW_ERR_INVALID ? " (to start this folder over: --force, without "
                                               "--resume or --extend)"
                                             : "");
        else
            hw_errorf(err, n, st, "%s (--resume continues it, --force starts over)", msg);
        return st;
    }
    if (mode != HW_NSGA2_BEGIN_NEW)
        return hw_nsga2_budget_note(o->run, bp, err, n);
    {
        static const char *const files[] = {"evaluations.csv", "archive.csv", "log.csv",
                                            "front.csv", "optimal.yaml", "summary.json",
                                            "budget.csv"};
        for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
            char p[HW_STUDY_PATH + 32];
            snprintf(p, sizeof p, "%s/%s", out, files[i]);
            remove(p);
        }
    }
    return 0;
}

/* ---- the run ----------------------------------------------------------------------------------- */

static FILE *open_record(const char *dir, const char *name, const hw_study *s, int resume, int gen,
                         char *err, size_t n)
{
    char p[HW_STUDY_PATH + 32];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if (resume && hw_study_csv_truncate(p, s, gen, err, n) != 0)
        return NULL;
    FILE *fp = fopen(p, resume ? "a" : "w");
    if (!fp) {
        hw_errorf(err, n, HW_ERR_IO, "%s: %s", p, strerror(errno));
        return NULL;
    }
    if (!resume)
        hw_study_csv_header(fp, s);
    return fp;
}

/* Counters of the kept rows of a resumed run. */
static int count_rows(opt *o, char *err, size_t n)
{
    char p[HW_STUDY_PATH + 32];
    snprintf(p, sizeof p, "%s/evaluations.csv", o->def->out);
    hw_study_rows r;
    int st = hw_study_csv_load(p, o->s, &r, err, n);
    if (st)
        return st;
    int cv = hw_study_col_cv(o->s), sd = hw_study_col_aux(o->s, 1);
    for (int i = 0; i < r.n; i++) {
        if (!r.row[i].ok)
            continue;
        if (r.row[i].outcome == HW_WALKER_COMPLETED) {
            o->walkers++;
            o->steady += r.row[i].v[sd] != 0.0;
            o->feasible += r.row[i].v[cv] == 0.0;
        } else
            o->fallers++;
    }
    hw_study_rows_free(&r);
    return 0;
}

int hw_study_optimize(const hw_study *s, const hw_study_run_def *def, hw_study_run_result *res,
                      char *err, size_t n)
{
    memset(res, 0, sizeof *res);
    opt o;
    memset(&o, 0, sizeof o);
    o.s = s;
    o.def = def;
    o.t0 = now_s();
    o.ncon_aux = NCON + HW_STUDY_NAUX;
    double lower[HW_STUDY_MAX_VARS], upper[HW_STUDY_MAX_VARS];
    for (int i = 0; i < s->nvar; i++) {
        lower[i] = 0.0;
        upper[i] = 1.0;
    }
    hw_nsga2_problem prob = {s->nvar, s->nobj, NCON, lower, upper};
    o.prob_aux = prob;
    o.prob_aux.ncon = o.ncon_aux;
    hw_nsga2_pool *pool = NULL;
    hw_nsga2_serial ser = {hw_study_eval_fn, &o.ev};
    hw_study_rows rows = {0};
    char ck[HW_STUDY_PATH + 32], lp[HW_STUDY_PATH + 32];
    snprintf(ck, sizeof ck, "%s/checkpoint.txt", def->out);
    snprintf(lp, sizeof lp, "%s/log.csv", def->out);
    int st = hw_study_eval_init(&o.ev, s, err, n);
    if (st)
        return st;

    hw_nsga2_config cfg = hw_nsga2_default_config();
    cfg.pop_size = s->pop;
    cfg.generations = s->generations;
    cfg.max_evals = 0;
    cfg.seed = s->seed;
    cfg.pc = s->pc;
    cfg.eta_c = s->eta_c;
    cfg.pm = s->pm;
    cfg.eta_m = s->eta_m;
    cfg.ops.init = init_seeded;
    cfg.ops.ctx = (void *)s;
    cfg.hv_ref = s->nobj <= 3 ? s->hv_ref : NULL;
    cfg.on_generation = on_gen;
    cfg.on_generation_ctx = &o;
    cfg.checkpoint_path = ck;
    cfg.checkpoint_every = 1;
    uint64_t hash = 0, legacy = 0;
    hw_nsga2_id_field fields[sizeof o.idtext / sizeof o.idtext[0]];
    if ((st = study_hash(s, &hash, &legacy, err, n)))
        goto done;
    cfg.identity.name = s->name;
    cfg.identity.hash = hash;
    cfg.identity.hash_alt = legacy;
    cfg.identity.program = def->program;
    cfg.identity.fields = fields;
    cfg.identity.nfields = identity_fields(&o, fields, o.idtext);
    if ((st = hw_nsga2_create(&o.run, &cfg, &prob, err, n)) || (st = begin(&o, err, n)))
        goto done;
    int gen = hw_nsga2_generation(o.run);
    long evals0 = hw_nsga2_evals(o.run);
    o.gen0 = gen;
    if (!(o.evals_fp = open_record(def->out, "evaluations.csv", s, def->resume, gen, err, n)) ||
        !(o.arch_fp = open_record(def->out, "archive.csv", s, def->resume, gen, err, n))) {
        st = HW_ERR_IO;
        goto done;
    }
    if (def->resume) {
        if ((st = count_rows(&o, err, n)))
            goto done;
        if (hw_log_truncate(lp, gen, 0) != 0 || !(o.log_fp = fopen(lp, "a"))) {
            st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot resume the log: %s", lp, strerror(errno));
            goto done;
        }
    } else if ((o.log_fp = fopen(lp, "w")) != NULL)
        log_header(o.log_fp, s);
    else {
        st = hw_errorf(err, n, HW_ERR_IO, "%s: %s", lp, strerror(errno));
        goto done;
    }
    o.inner = hw_nsga2_serial_evaluator(&ser);
    if (def->evaluator)
        o.inner = *def->evaluator;
    else if (def->workers != 0) {
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = def->workers < 0 ? 0 : def->workers;
        pd.timeout = def->timeout;
        fflush(NULL); /* the children must not inherit unwritten buffers */
        if ((st = hw_nsga2_pool_create(&pool, &pd, &o.prob_aux, hw_study_eval_fn, &o.ev, err, n)))
            goto done;
        o.inner = hw_nsga2_pool_evaluator(pool);
    }
    hw_nsga2_evaluator ev = {study_batch, &o};
    if (!(gen >= 0 && hw_nsga2_done(o.run)) && (st = hw_nsga2_solve(o.run, &ev, err, n)))
        goto done;
    if (o.tty_line) {
        fputc('\n', def->progress);
        o.tty_line = 0;
    }
    if (fflush(o.evals_fp) != 0 || fflush(o.arch_fp) != 0) {
        st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot write the record files", def->out);
        goto done;
    }
    char ep[HW_STUDY_PATH + 32];
    snprintf(ep, sizeof ep, "%s/evaluations.csv", def->out);
    if ((st = hw_study_csv_load(ep, s, &rows, err, n)) ||
        (st = hw_study_write_results(def->out, s, o.ev.model->duration, hw_nsga2_population(o.run),
                                        &rows, &o.inner, &o.prob_aux, res, err, n)))
        goto done;
    res->generations = hw_nsga2_generation(o.run);
    res->evals = hw_nsga2_evals(o.run);
    res->evals_run = res->evals - evals0;
    res->sim_time_run = o.sim_time;
    res->failures = hw_nsga2_failures(o.run);
    res->walkers = o.walkers;
    res->steady = o.steady;
    res->feasible = o.feasible;
    res->fallers = o.fallers;
done:
    if (o.tty_line)
        fputc('\n', def->progress);
    res->wall = now_s() - o.t0;
    hw_nsga2_pool_destroy(&pool);
    hw_nsga2_destroy(&o.run);
    hw_study_rows_free(&rows);
    if (o.evals_fp)
        fclose(o.evals_fp);
    if (o.arch_fp)
        fclose(o.arch_fp);
    if (o.log_fp)
        fclose(o.log_fp);
    free(o.fbuf);
    free(o.gbuf);
    hw_study_eval_deinit(&o.ev);
    return st;
}
