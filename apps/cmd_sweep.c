/* hillwalk sweep — a robustness map: one walk per point of a 1-D or 2-D grid of a parameter or a
 * gain scale (study/sweep.h), on forked workers; writes sweep.csv and sweep.svg (report/sweep_out.h).
 * Every input is checked before the first walk (model, parameters, both ends of every axis, --out). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "model/walker.h"
#include "report/sweep_out.h"
#include "study/sweep.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk sweep [--model FILE] [--params FILE] [--duration S] [--workers W]\n"
    "                      --param NAME --from A --to B --steps N\n"
    "                      [--param2 NAME --from2 A --to2 B --steps2 N] --out DIR\n"
    "  --model FILE     walker model file (default data/models/gh2010.yaml)\n"
    "  --params FILE    parameter overrides applied before the sweep (set: {name: value})\n"
    "  --duration S     simulated time of every walk, 0 < S <= 3600 (default: the model's)\n"
    "  --workers W      worker processes, 0..256 (0 = one per core; default 1)\n"
    "  --param NAME     the varied quantity: a parameter path (controllers.terms.sol_kf.kp,\n"
    "                   initial.qd.x, paths joined by '+'), gain:TERM (a factor on the kp and kd of\n"
    "                   the controller term TERM) or gains (a factor on kp and kd of every term\n"
    "                   that reads a sensor)\n"
    "  --from A --to B --steps N   its grid: N values from A to B, ends included (N = 1..1000)\n"
    "  --param2 ... --steps2 N     a second axis: a 2-D map\n"
    "  --out DIR        write sweep.csv (one row per walk: values, outcome, time walked, distance,\n"
    "                   speed, steps, strides, COT) and sweep.svg there\n"
    "The map is the same whatever the number of workers.\n"
    "exit status: 0 when every walk ran and the files were written (whatever the walks' outcomes);\n"
    "  1 runtime failure (unreadable or invalid model or parameter file, an axis the model refuses,\n"
    "  --out not writable); 2 usage error\n";

typedef struct axis_opt {
    const char *name;
    double from, to;
    long steps;
    int have_from, have_to, have_steps;
} axis_opt;

int hw_cmd_sweep(int argc, char **argv)
{
    const char *model = "data/models/gh2010.yaml", *params = NULL, *out = NULL;
    double duration = 0.0;
    long workers = 1;
    axis_opt ax[2];
    memset(ax, 0, sizeof ax);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        int k = a[strlen(a) - 1] == '2' ? 1 : 0;
        char base[32];
        snprintf(base, sizeof base, "%.*s", (int)strlen(a) - k, a);
        if (strcmp(a, "--model") == 0 && has) {
            model = argv[++i];
        } else if (strcmp(a, "--params") == 0 && has) {
            params = argv[++i];
        } else if (strcmp(a, "--out") == 0 && has) {
            out = argv[++i];
        } else if (strcmp(a, "--duration") == 0 && has) {
            if (hw_cmd_parse_double(argv[++i], &duration) != 0 || !(duration > 0 && duration <= 3600))
                return hw_cmd_usage_error("sweep", USAGE, "--duration: expected 0 < S <= 3600, got '%s'",
                                          argv[i]);
        } else if (strcmp(a, "--workers") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 0, 256, &workers) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "--workers: expected 0..256, got '%s'", argv[i]);
        } else if (strcmp(base, "--param") == 0 && has) {
            ax[k].name = argv[++i];
        } else if ((strcmp(base, "--from") == 0 || strcmp(base, "--to") == 0) && has) {
            int to = base[2] == 't';
            if (hw_cmd_parse_double(argv[++i], to ? &ax[k].to : &ax[k].from) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s: expected a finite number, got '%s'", a,
                                          argv[i]);
            *(to ? &ax[k].have_to : &ax[k].have_from) = 1;
        } else if (strcmp(base, "--steps") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 1, HW_SWEEP_MAX_STEPS, &ax[k].steps) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s: expected an integer 1..%d, got '%s'", a,
                                          HW_SWEEP_MAX_STEPS, argv[i]);
            ax[k].have_steps = 1;
        } else {
            return hw_cmd_usage_error("sweep", USAGE, "unknown or incomplete option '%s'", a);
        }
    }
    int naxes = ax[1].name || ax[1].have_from || ax[1].have_to || ax[1].have_steps ? 2 : 1;
    for (int k = 0; k < naxes; k++) {
        const char *sfx = k ? "2" : "";
        if (!ax[k].name || !ax[k].have_from || !ax[k].have_to || !ax[k].have_steps)
            return hw_cmd_usage_error("sweep", USAGE,
                                      "axis %d: expected --param%s NAME --from%s A --to%s B --steps%s N",
                                      k + 1, sfx, sfx, sfx, sfx);
    }
    if (!out)
        return hw_cmd_usage_error("sweep", USAGE, "expected --out DIR");
    char err[2048];
    hw_walker_model *m = malloc(sizeof *m);
    if (!m) {
        fprintf(stderr, "hillwalk sweep: out of memory\n");
        return 1;
    }
    int rc = 1;
    hw_sweep s;
    memset(&s, 0, sizeof s);
    hw_sweep_axis axes[2];
    if (hw_walker_model_load(m, model, params, err, sizeof err) != 0)
        goto fail;
    if (duration > 0.0)
        m->duration = duration;
    for (int k = 0; k < naxes; k++)
        if (hw_sweep_axis_init(&axes[k], m, ax[k].name, ax[k].from, ax[k].to, (int)ax[k].steps, err,
                               sizeof err) != 0)
            goto fail;
    if (hw_mkdirs(out) != 0) {
        snprintf(err, sizeof err, "%s: cannot create the output folder", out);
        goto fail;
    }
    fprintf(stderr, "hillwalk sweep: %s, %d walks of %.4g s ...\n", model,
            naxes == 1 ? axes[0].steps : axes[0].steps * axes[1].steps, m->duration);
    if (hw_sweep_run(&s, m, axes, naxes, (int)workers, err, sizeof err) != 0)
        goto fail;
    if (hw_sweep_write_files(out, &s, err, sizeof err) != 0)
        goto fail;
    int completed = 0, failed = 0;
    for (int p = 0; p < s.npoints; p++) {
        completed += s.pt[p].status == 0 && s.pt[p].outcome == HW_WALKER_COMPLETED;
        failed += s.pt[p].status != 0;
    }
    printf("%d walks: %d completed, %d ended early, %d could not run; wrote %s/sweep.csv and "
           "%s/sweep.svg\n", s.npoints, completed, s.npoints - completed - failed, failed, out, out);
    rc = 0;
fail:
    if (rc)
        fprintf(stderr, "hillwalk sweep: %s\n", err);
    hw_sweep_free(&s);
    free(m);
    return rc;
}
