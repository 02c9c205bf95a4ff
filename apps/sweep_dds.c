/* hillwalk sweep — --farm (apps/sweep_dds.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/sweep_dds.h"
#include "core/hw.h"
#include "dds/farm.h"

void hw_sweep_dds_init(hw_sweep_dds *d)
{
    memset(d, 0, sizeof *d);
    d->domain = -1;
    d->farm_wait = 60.0;
}

int hw_sweep_dds_option(hw_sweep_dds *d, const char *a, const char *v, char *msg, size_t n)
{
    if (strcmp(a, "--farm") == 0) {
        d->farm = 1;
        return 1;
    }
    if (strcmp(a, "--domain") && strcmp(a, "--farm-wait") && strcmp(a, "--farm-deadline"))
        return 0;
    if (!v) {
        snprintf(msg, n, "%s: missing value", a);
        return -1;
    }
    int bad;
    if (strcmp(a, "--domain") == 0)
        bad = hw_cmd_parse_long(v, 0, 230, &d->domain);
    else if (strcmp(a, "--farm-wait") == 0)
        bad = hw_cmd_parse_double(v, &d->farm_wait) || !(d->farm_wait > 0 && d->farm_wait <= 1e6);
    else
        bad = hw_cmd_parse_double(v, &d->deadline) || !(d->deadline > 0 && d->deadline <= 1e6);
    if (bad) {
        snprintf(msg, n, "bad value '%s' for %s", v, a);
        return -1;
    }
    return 2;
}

int hw_sweep_dds_open(hw_sweep_dds *d, const hw_farm_sweep_def *fd, const hw_walker_model *base,
                      const struct hw_refdata *ref, int local_workers, hw_sweep_opts *o, char *err,
                      size_t n)
{
    if (!d->farm)
        return 0;
    const char *b = strrchr(fd->model, '/');
    b = b ? b + 1 : fd->model;
    const char *dot = strrchr(b, '.');
    int bl = dot && dot > b ? (int)(dot - b) : (int)strlen(b);
    snprintf(d->id, sizeof d->id, "sweep-%.*s-%ld", bl < 30 ? bl : 30, b, (long)getpid());
    size_t len = 0;
    int st = hw_farm_sweep_content(fd, &d->content, &len, err, n);
    if (st)
        return st;
    double lo[HW_SWEEP_MAX_AXES], hi[HW_SWEEP_MAX_AXES];
    hw_nsga2_problem prob = hw_sweep_problem(fd->axes, fd->naxes, lo, hi);
    if (local_workers >= 0) { /* forked before DDS: the children do not inherit its threads */
        if ((st = hw_sweep_eval_init(&d->lev, base, ref, fd->axes, fd->naxes, err, n)) != 0)
            return st;
        d->lev_init = 1;
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = local_workers;
        fflush(NULL);
        if ((st = hw_nsga2_pool_create(&d->pool, &pd, &prob, hw_sweep_eval_fn, &d->lev, err, n)) != 0)
            return st;
        d->local = hw_nsga2_pool_evaluator(d->pool);
    }
    char prog[160];
    hw_farm_def def = {.domain = (int)d->domain, .study_id = d->id,
                       .program = hw_farm_program(prog, sizeof prog), .kind = "sweep",
                       .content = d->content, .content_len = len, .timeout = 0.0,
                       .wait_s = d->farm_wait, .deadline = d->deadline, .log = stderr,
                       .local = d->pool ? &d->local : NULL,
                       .local_slots = d->pool ? hw_nsga2_pool_workers(d->pool) : 0};
    if ((st = hw_farm_open(&d->f, &def, &prob, err, n)) != 0)
        return st;
    d->ev = hw_farm_evaluator(d->f);
    o->evaluator = &d->ev;
    return 0;
}

void hw_sweep_dds_close(hw_sweep_dds *d, FILE *log)
{
    hw_farm_log_stats(d->f, log, "hillwalk sweep");
    hw_farm_close(&d->f); /* its local thread stopped before the pool goes */
    hw_nsga2_pool_destroy(&d->pool);
    if (d->lev_init)
        hw_sweep_eval_deinit(&d->lev);
    d->lev_init = 0;
    free(d->content);
    d->content = NULL;
}
