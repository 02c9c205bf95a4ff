/* hillwalk — the `simulate` code path (report/simulate.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gait/refdata.h"
#include "report/ch3_out.h"
#include "report/prosthesis_out.h"
#include "report/report.h"
#include "report/simulate.h"
#include "report/walker_figures.h"
#include "report/walker_out.h"

/* mkdir -p; 0 or -1 with errno (ENOTDIR when a part of the path is a file). */
static int mkdirs(const char *path)
{
    char p[4096];
    if (snprintf(p, sizeof p, "%s", path) >= (int)sizeof p) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (char *c = p + 1;; c++)
        if (*c == '/' || *c == '\0') {
            char end = *c;
            *c = '\0';
            struct stat sb;
            if (mkdir(p, 0777) != 0 && errno != EEXIST)
                return -1;
            if (stat(p, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
                errno = ENOTDIR;
                return -1;
            }
            if (end == '\0')
                return 0;
            *c = '/';
        }
}

/* The run folder: created with its parents if missing, and writable (the messages of the CLI's
 * hw_cmd_out_dir, which this layer cannot call). */
static int out_dir(const char *dir, char *err, size_t n)
{
    struct stat sb;
    if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode))
        return hw_errorf(err, n, HW_ERR_IO, "--out '%s' names a file, not a folder; expected a "
                         "folder (created if missing)", dir);
    if (mkdirs(dir) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "--out: cannot create folder '%s': %s", dir,
                         strerror(errno));
    if (access(dir, W_OK | X_OK) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "--out: folder '%s' is not writable: %s", dir,
                         strerror(errno));
    return 0;
}

int hw_simulate_run(const hw_simulate_req *rq, hw_gait_summary *g_out, char *err, size_t n)
{
    const char *lp = rq->log_prefix ? rq->log_prefix : "hillwalk";
    hw_walker_model *m = malloc(sizeof *m);
    hw_refdata *rd = malloc(sizeof *rd);
    hw_gait_summary *g = malloc(sizeof *g);
    char msg[1024] = "";
    int st = 0, have_w = 0;
    hw_walker w;
    if (!m || !rd || !g) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        goto done;
    }
    if ((st = hw_walker_model_load_as(m, rq->model, rq->params, rq->mass, rq->leg_length, err, n)) != 0)
        goto done;
    if (rq->push && (st = hw_walker_set_push(m, rq->push, err, n)) != 0)
        goto done;
    if (rq->duration > 0)
        m->duration = rq->duration;
    if (rq->rtol > 0)
        m->cfg.rtol = rq->rtol;
    if (rq->atol > 0)
        m->cfg.atol = rq->atol;
    if (rq->solver)
        m->cfg.solver = strcmp(rq->solver, "dense") == 0 ? HW_SOLVER_DENSE : HW_SOLVER_KLU;
    m->cfg.profile = rq->profile;
    /* the reference and the output folder are checked before the run, not after it; the
     * reference is read once, here, for the summary and the figures */
    if (rq->ref && (st = hw_refdata_load(rd, rq->ref, msg, sizeof msg)) != 0) {
        hw_errorf(err, n, st, "reference data (--ref): %s", msg);
        goto done;
    }
    const hw_refdata *rdp = rq->ref ? rd : NULL;
    const char *out = rq->out;
    if (out && (st = out_dir(out, err, n)) != 0)
        goto done;
    if (rq->ready && (st = rq->ready(rq->hook_ctx, err, n)) != 0)
        goto done;
    if ((st = hw_walker_init(&w, m, err, n)) != 0)
        goto done;
    have_w = 1;
    w.trace_units = rq->ch3_thesis_dir != NULL && out != NULL; /* the Chapter 3 unit outputs */
    if (out && m->pros.on) {
        /* every prosthesis sample, for prosthesis.csv */
        const double ns = m->duration / m->pros.p.dt + 2.0;
        w.pros_trace_cap = ns < 4e6 ? (int)ns : 4000000;
        w.pros_trace = malloc(sizeof *w.pros_trace * (size_t)w.pros_trace_cap);
        if (!w.pros_trace) {
            st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory (prosthesis trace)");
            goto done;
        }
    }
    if (rq->attach)
        rq->attach(rq->hook_ctx, &w);
    if (rq->log)
        fprintf(rq->log, "%s: %s, %.1f s ...\n", lp, rq->model, m->duration);
    if ((st = hw_walker_run(&w)) != 0) {
        hw_errorf(err, n, st, "%s", w.message);
        goto done;
    }
    if (hw_gait_summarise_ref(&w, rdp, g, msg, sizeof msg) != 0 && rq->log)
        fprintf(rq->log, "%s: warning: %s\n", lp, msg);
    if (rq->summary) {
        hw_walker_print_summary(rq->summary, &w, g);
        fflush(rq->summary);
    }
    int st_hook = 0;
    char msg_hook[1024] = "";
    if (rq->finished)
        st_hook = rq->finished(rq->hook_ctx, &w, g, msg_hook, sizeof msg_hook);
    if (out) {
        if ((st = hw_walker_write_outputs(out, rq->model, rq->params, &w, g, err, n)) != 0)
            goto done;
        if (w.pros_trace && (st = hw_prosthesis_write_csv(out, &w, err, n)) != 0)
            goto done;
        if (rq->ch3_thesis_dir) {
            const hw_ch3_input ci = {&w, g, rdp, rq->ref, rq->ch3_thesis_dir};
            if ((st = hw_ch3_write(out, &ci, err, n)) != 0)
                goto done;
        }
        if (w.nrec < 2) {
            /* a run that ends at t = 0 (e.g. falls at once) has no time series to plot: its
             * summary.json and CSVs are its result */
            if (rq->log)
                fprintf(rq->log, "%s: wrote %s/summary.json (%d sample(s): no figures)\n", lp, out,
                        w.nrec);
        } else if ((st = hw_walker_figures_write_ref(out, &w, g, rdp, err, n)) != 0 ||
                   (st = hw_report_build(out, NULL, err, n)) != 0) {
            goto done;
        } else if (rq->log) {
            fprintf(rq->log, "%s: wrote %s/summary.json, figures and report.html\n", lp, out);
        }
    }
    if (g_out)
        memcpy(g_out, g, sizeof *g);
    if (st_hook)
        st = hw_errorf(err, n, st_hook, "%s", msg_hook);
done:
    if (have_w) {
        free(w.pros_trace);
        hw_walker_deinit(&w);
    }
    free(m);
    free(rd);
    free(g);
    return st;
}
