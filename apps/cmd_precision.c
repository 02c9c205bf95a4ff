/* hillwalk precision — work-precision diagrams of a walker model's integration: every solver setting
 * over a ladder of tolerances against a reference run 100× tighter (study/precision.h), written as
 * precision_runs.csv, precision.csv and precision.svg (report/precision_out.h).  Every option and
 * every setting is checked before the first walk. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "apps/progress.h"
#include "model/walker.h"
#include "report/precision_out.h"
#include "study/precision.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk precision [--model FILE] [--params FILE] [--duration S] [--rtol LIST]\n"
    "                          [--solver LIST] [--starts N] [--quiet | --progress] --out DIR\n"
    "  --model FILE     walker model file (default DATA/models/gh2010.yaml)\n"
    "  --params FILE    parameter overrides (set: {name: value})\n"
    "  --duration S     simulated time of every walk, 0 < S <= 3600 (default: the model's)\n"
    "  --rtol LIST      the tolerance ladder, comma-separated, each 1e-11 <= rtol < 1 (default\n"
    "                   1e-4,1e-5,1e-6,1e-7); a rung scales every tolerance of the model (atol and\n"
    "                   the per-part atols too) by rtol / the model's rtol\n"
    "  --solver LIST    solver settings, comma-separated, each NAME[+KEY=VALUE...]: NAME klu or\n"
    "                   dense; KEY jacobian (fd|analytic), max_order, static_elim, jac_every,\n"
    "                   setup_every, jac_keep, init_step, max_step, event_step, nl_coef,\n"
    "                   nl_iters, eta_cf, eta_fixed, atol_q, atol_qd, atol_a, atol_lce,\n"
    "                   atol_energy, atol_lce_lopt (integrator keys of the model file; an atol is\n"
    "                   scaled with the rung like the model's),\n"
    "                   e.g. klu,klu+static_elim=0,dense,klu+max_order=5 (default klu)\n"
    "  --starts N       starts per run, 1..101 (the HAT angle perturbed by k*3e-9 rad; errors are\n"
    "                   rms and max over them; default 1)\n"
    "  --out DIR        write precision_runs.csv, precision.csv and precision.svg there\n"
    "  --quiet          no progress line\n"
    "  --progress       one progress line per run, on any stream (for logs)\n"
    "The reference of each start is the model's own setting at every tolerance 100x tighter than\n"
    "the tightest rung.  Errors: speed, step length and COT (relative), event times (s), trajectory\n"
    "(largest coordinate difference, m or rad); work: RHS calls, steps, wall time.\n"
    "exit status: 0 when every run was made and the files written; 1 runtime failure (model or\n"
    "  parameter file invalid, a setting the model refuses, a reference run that does not\n"
    "  complete, --out not writable); 2 usage error\n";

static void show(void *ctx, int done, int total)
{
    hw_cli_progress_update(ctx, done == total, "run %d/%d", done, total);
}

/* Split a comma-separated list in place into at most max items. */
static int split(char *s, char **items, int max)
{
    int k = 0;
    for (char *save = NULL, *t = strtok_r(s, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (k == max)
            return -1;
        items[k++] = t;
    }
    return k;
}

int hw_cmd_precision(int argc, char **argv)
{
    char model_buf[4200];
    const char *model = hw_data_path("models/gh2010.yaml", model_buf, sizeof model_buf);
    const char *params = NULL, *out = NULL;
    const char *rtol_s = "1e-4,1e-5,1e-6,1e-7", *solver_s = "klu";
    double duration = 0.0;
    long starts = 1;
    hw_cli_progress_mode pmode = HW_PROGRESS_AUTO;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (strcmp(a, "--model") == 0 && has) {
            model = argv[++i];
        } else if (strcmp(a, "--params") == 0 && has) {
            params = argv[++i];
        } else if (strcmp(a, "--out") == 0 && has) {
            out = argv[++i];
        } else if (strcmp(a, "--rtol") == 0 && has) {
            rtol_s = argv[++i];
        } else if (strcmp(a, "--solver") == 0 && has) {
            solver_s = argv[++i];
        } else if (strcmp(a, "--duration") == 0 && has) {
            if (hw_cmd_parse_double(argv[++i], &duration) != 0 || !(duration > 0 && duration <= 3600))
                return hw_cmd_usage_error("precision", USAGE, "--duration: expected 0 < S <= 3600, got '%s'",
                                          argv[i]);
        } else if (strcmp(a, "--starts") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 1, HW_PREC_MAX_STARTS, &starts) != 0)
                return hw_cmd_usage_error("precision", USAGE, "--starts: expected 1..%d, got '%s'",
                                          HW_PREC_MAX_STARTS, argv[i]);
        } else if (strcmp(a, "--quiet") == 0) {
            pmode = HW_PROGRESS_OFF;
        } else if (strcmp(a, "--progress") == 0) {
            pmode = HW_PROGRESS_LINES;
        } else {
            return hw_cmd_usage_error("precision", USAGE, "unknown or incomplete option '%s'", a);
        }
    }
    if (!out)
        return hw_cmd_usage_error("precision", USAGE, "expected --out DIR");
    char rbuf[1024], sbuf[2048];
    if (strlen(rtol_s) >= sizeof rbuf || strlen(solver_s) >= sizeof sbuf)
        return hw_cmd_usage_error("precision", USAGE, "--rtol or --solver list too long");
    memcpy(rbuf, rtol_s, strlen(rtol_s) + 1);
    memcpy(sbuf, solver_s, strlen(solver_s) + 1);
    char *ritems[HW_PREC_MAX_RUNGS], *sitems[HW_PREC_MAX_SETTINGS];
    int nr = split(rbuf, ritems, HW_PREC_MAX_RUNGS), ns = split(sbuf, sitems, HW_PREC_MAX_SETTINGS);
    if (nr < 1)
        return hw_cmd_usage_error("precision", USAGE, "--rtol: expected 1..%d comma-separated values, got '%s'",
                                  HW_PREC_MAX_RUNGS, rtol_s);
    if (ns < 1)
        return hw_cmd_usage_error("precision", USAGE, "--solver: expected 1..%d comma-separated settings, "
                                  "got '%s'", HW_PREC_MAX_SETTINGS, solver_s);
    double rtol[HW_PREC_MAX_RUNGS];
    for (int r = 0; r < nr; r++)
        if (hw_cmd_parse_double(ritems[r], &rtol[r]) != 0 || !(rtol[r] >= 1e-11 && rtol[r] < 1.0))
            return hw_cmd_usage_error("precision", USAGE, "--rtol: expected values 1e-11 <= rtol < 1, got '%s'",
                                      ritems[r]);
    char err[2048];
    int rc = 1;
    hw_walker_model *m = malloc(sizeof *m);
    hw_prec_setting *set = malloc(sizeof *set * HW_PREC_MAX_SETTINGS);
    hw_precision *p = calloc(1, sizeof *p);
    if (!m || !set || !p) {
        snprintf(err, sizeof err, "out of memory");
        goto fail;
    }
    if (hw_walker_model_load(m, model, params, err, sizeof err) != 0)
        goto fail;
    if (duration > 0.0)
        m->duration = duration;
    for (int s = 0; s < ns; s++)
        if (hw_prec_setting_parse(&set[s], m, sitems[s], err, sizeof err) != 0)
            goto fail;
    if (hw_cmd_out_dir("precision", out) != 0) {
        free(m);
        free(set);
        free(p);
        return 1;
    }
    hw_cli_progress pr;
    hw_cli_progress_init(&pr, stderr, pmode);
    if (pmode != HW_PROGRESS_OFF)
        fprintf(stderr, "hillwalk precision: %s, %d setting(s) x %d rung(s) x %ld start(s) + references, "
                "%.4g s each ...\n", model, ns, nr, starts, m->duration);
    int st = hw_precision_run(p, m, set, ns, rtol, nr, (int)starts, show, &pr, err, sizeof err);
    hw_cli_progress_clear(&pr);
    if (st != 0 || hw_precision_write_files(out, p, err, sizeof err) != 0)
        goto fail;
    printf("%d runs + %ld reference(s) at rtol %.3g; wrote %s/precision.csv, %s/precision_runs.csv and "
           "%s/precision.svg\n", ns * nr * (int)starts, starts, p->ref_rtol, out, out, out);
    rc = 0;
fail:
    if (rc)
        fprintf(stderr, "hillwalk precision: %s\n", err);
    if (p)
        hw_precision_free(p);
    free(p);
    free(set);
    free(m);
    return rc;
}
