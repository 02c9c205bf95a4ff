/* hillwalk optimize — --farm and --live (apps/optimize_dds.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/farm_kinds.h"
#include "apps/optimize_dds.h"
#include "dds/farm.h"
#include "dds/progress.h"

void hw_optimize_dds_init(hw_optimize_dds *d)
{
    memset(d, 0, sizeof *d);
    d->domain = -1;
    d->farm_wait = 60.0;
    d->r_obj = d->cot_obj = -1;
}

int hw_optimize_dds_option(hw_optimize_dds *d, const char *a, const char *v, char *msg, size_t n)
{
    int bad = 0;
    if (strcmp(a, "--farm") == 0) {
        d->farm = 1;
        return 1;
    }
    if (strcmp(a, "--live") == 0) {
        d->live = 1;
        return 1;
    }
    if (strcmp(a, "--domain") && strcmp(a, "--study-id") && strcmp(a, "--farm-wait") &&
        strcmp(a, "--farm-deadline") && strcmp(a, "--live-linger"))
        return 0;
    if (!v) {
        snprintf(msg, n, "%s: missing value", a);
        return -1;
    }
    if (strcmp(a, "--domain") == 0)
        bad = hw_cmd_parse_long(v, 0, 230, &d->domain);
    else if (strcmp(a, "--study-id") == 0) {
        bad = v[0] == '\0' || strlen(v) > 50;
        d->study_id = v;
    } else if (strcmp(a, "--farm-wait") == 0)
        bad = hw_cmd_parse_double(v, &d->farm_wait) || !(d->farm_wait > 0 && d->farm_wait <= 1e6);
    else if (strcmp(a, "--farm-deadline") == 0)
        bad = hw_cmd_parse_double(v, &d->deadline) || !(d->deadline > 0 && d->deadline <= 1e6);
    else
        bad = hw_cmd_parse_double(v, &d->linger) || !(d->linger >= 0 && d->linger <= 3600);
    if (bad) {
        snprintf(msg, n, "bad value '%s' for %s", v, a);
        return -1;
    }
    return 2;
}

/* The best individual's genes as the physical parameter values. */
static void denormalise(void *ctx, const double *u, double *x)
{
    hw_study_denormalise(ctx, u, x);
}

static int on_generation(void *ctx, const hw_nsga2_progress *p)
{
    hw_optimize_dds *d = ctx;
    char err[512];
    /* opened at the first generation: after the local pool forked its children */
    if (!d->pg && hw_progress_open(&d->pg, (int)d->domain, d->id, d->linger, err, sizeof err) != 0) {
        fprintf(stderr, "\nhillwalk optimize: --live: %s\n", err);
        d->live = 0;
        return 0;
    }
    hw_progress_map m = {d->r_obj, 1.0, -1.0, d->cot_obj, denormalise, (void *)d->s};
    int walkers = d->f ? hw_farm_slots(d->f) : d->workers;
    if (hw_progress_publish_map(d->pg, p, walkers, &m, err, sizeof err) != 0)
        fprintf(stderr, "\nhillwalk optimize: --live: %s\n", err);
    return 0;
}

int hw_optimize_dds_open(hw_optimize_dds *d, const hw_study *s, hw_study_run_def *def,
                         double timeout, char *err, size_t n)
{
    d->s = s;
    char part[16] = "";
    if (s->participant > 0) /* --participant all: one study per participant */
        snprintf(part, sizeof part, "-p%d", s->participant);
    if (d->study_id)
        snprintf(d->id, sizeof d->id, "%.50s%.4s", d->study_id, part);
    else
        snprintf(d->id, sizeof d->id, "optimize-%.30s%.4s-%ld", s->name, part, (long)getpid());
    for (int j = 0; j < s->nobj; j++) {
        if (s->obj[j] == HW_STUDY_ONE_MINUS_R && d->r_obj < 0)
            d->r_obj = j;
        if ((s->obj[j] == HW_STUDY_COT_METAB || s->obj[j] == HW_STUDY_COT_MECH) && d->cot_obj < 0)
            d->cot_obj = j;
    }
    d->workers = def->workers < 0 ? (int)sysconf(_SC_NPROCESSORS_ONLN) : def->workers > 0 ? def->workers : 1;
    if (d->farm) {
        size_t len = 0;
        int st = hw_farm_study_content(s, &d->content, &len, err, n);
        if (st)
            return st;
        double lo[HW_STUDY_MAX_VARS] = {0}, hi[HW_STUDY_MAX_VARS];
        for (int i = 0; i < s->nvar; i++)
            hi[i] = 1.0;
        hw_nsga2_problem prob = {s->nvar, s->nobj, HW_STUDY_NCON_EVAL, lo, hi};
        if (def->workers != 0) { /* forked before DDS: the children do not inherit its threads */
            if ((st = hw_study_eval_init(&d->lev, s, err, n)) != 0)
                return st;
            d->lev_init = 1;
            hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
            pd.workers = def->workers < 0 ? 0 : def->workers;
            pd.timeout = timeout;
            fflush(NULL);
            if ((st = hw_nsga2_pool_create(&d->pool, &pd, &prob, hw_study_eval_fn, &d->lev, err, n)) != 0)
                return st;
            d->local = hw_nsga2_pool_evaluator(d->pool);
        }
        char prog[160];
        hw_farm_def fd = {.domain = (int)d->domain, .study_id = d->id, .program = hw_farm_program(prog, sizeof prog),
                          .kind = "study", .content = d->content, .content_len = len,
                          .timeout = timeout, .wait_s = d->farm_wait,
                          .deadline = d->deadline > 0 ? d->deadline : timeout > 0 ? 2 * timeout + 10 : 0,
                          .log = stderr, .local = d->pool ? &d->local : NULL,
                          .local_slots = d->pool ? hw_nsga2_pool_workers(d->pool) : 0};
        if ((st = hw_farm_open(&d->f, &fd, &prob, err, n)) != 0)
            return st;
        d->ev = hw_farm_evaluator(d->f);
        def->evaluator = &d->ev;
    }
    if (d->live) {
        def->on_generation = on_generation;
        def->on_generation_ctx = d;
    }
    return 0;
}

void hw_optimize_dds_close(hw_optimize_dds *d, FILE *log)
{
    hw_farm_log_stats(d->f, log, "hillwalk optimize");
    hw_progress_close(d->pg);
    d->pg = NULL;
    hw_farm_close(&d->f); /* its local thread stopped before the pool goes */
    hw_nsga2_pool_destroy(&d->pool);
    if (d->lev_init)
        hw_study_eval_deinit(&d->lev);
    d->lev_init = 0;
    free(d->content);
    d->content = NULL;
}
