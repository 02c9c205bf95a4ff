/* hillwalk — the `simulate` code path (apps/simulate.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/simulate.h"
#include "report/report.h"
#include "gait/refdata.h"
#include "report/walker_figures.h"
#include "report/walker_out.h"

int hw_simulate_run(const hw_simulate_req *rq, hw_gait_summary *g_out)
{
    const char *cmd = rq->cmd ? rq->cmd : "simulate";
    hw_walker_model *m = malloc(sizeof *m);
    hw_refdata *rd = malloc(sizeof *rd);
    hw_gait_summary *g = malloc(sizeof *g);
    char err[1024] = "";
    int rc = 1, have_w = 0;
    hw_walker w;
    if (!m || !rd || !g) {
        fprintf(stderr, "hillwalk %s: out of memory\n", cmd);
        goto done;
    }
    if (hw_walker_model_load(m, rq->model, rq->params, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk %s: %s\n", cmd, err);
        goto done;
    }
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
    if (rq->ref && hw_refdata_load(rd, rq->ref, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk %s: reference data (--ref): %s\n", cmd, err);
        goto done;
    }
    const hw_refdata *rdp = rq->ref ? rd : NULL;
    const char *out = rq->out;
    if (out) {
        if (hw_mkdirs(out) != 0) {
            fprintf(stderr, "hillwalk %s: --out: cannot create '%s': %s\n", cmd, out,
                    strerror(errno));
            goto done;
        }
        if (access(out, W_OK | X_OK) != 0) {
            fprintf(stderr, "hillwalk %s: --out: folder '%s' is not writable: %s\n", cmd, out,
                    strerror(errno));
            goto done;
        }
    }
    if (hw_walker_init(&w, m, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk %s: %s\n", cmd, err);
        goto done;
    }
    have_w = 1;
    if (!rq->quiet)
        fprintf(stderr, "hillwalk %s: %s, %.1f s ...\n", cmd, rq->model, m->duration);
    if (hw_walker_run(&w) != 0) {
        fprintf(stderr, "hillwalk %s: %s\n", cmd, w.message);
        goto done;
    }
    if (hw_gait_summarise_ref(&w, rdp, g, err, sizeof err) != 0 && !rq->quiet)
        fprintf(stderr, "hillwalk %s: warning: %s\n", cmd, err);
    if (rq->summary)
        hw_walker_print_summary(rq->summary, &w, g);
    rc = 0;
    if (out) {
        if (hw_walker_write_outputs(out, rq->model, rq->params, &w, g, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk %s: %s\n", cmd, err);
            rc = 1;
        } else if (w.nrec < 2) {
            /* a run that ends at t = 0 (e.g. falls at once) has no time series to plot: its
             * summary.json and CSVs are its result */
            if (!rq->quiet)
                fprintf(stderr, "hillwalk %s: wrote %s/summary.json (%d sample(s): no figures)\n",
                        cmd, out, w.nrec);
        } else if (hw_walker_figures_write_ref(out, &w, g, rdp, err, sizeof err) != 0 ||
                   hw_report_build(out, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk %s: %s\n", cmd, err);
            rc = 1;
        } else if (!rq->quiet) {
            fprintf(stderr, "hillwalk %s: wrote %s/summary.json, figures and report.html\n", cmd,
                    out);
        }
    }
    if (g_out)
        memcpy(g_out, g, sizeof *g);
done:
    if (have_w)
        hw_walker_deinit(&w);
    free(m);
    free(rd);
    free(g);
    return rc;
}
