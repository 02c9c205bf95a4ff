/* hillwalk sweep — a robustness map: one walk per point of a grid of one to four varied quantities,
 * or of K random samples of them (study/sweep.h), on forked workers or on a DDS farm
 * (apps/sweep_dds.h); writes sweep.csv and sweep.svg
 * (report/sweep_out.h).  Every input is checked before the first walk (model, parameters, both
 * ends of every axis, the reference, --out).  The axes are given as --vary NAME=LO:HI:N, or in the
 * older form --param NAME --from A --to B --steps N [--param2 ... --steps2 N] (the same axes). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "apps/sweep_dds.h"
#include "gait/refdata.h"
#include "model/walker.h"
#include "report/sweep_out.h"
#include "study/sweep.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk sweep [--model FILE] [--params FILE] [--push SPEC] [--duration S] [--workers W]\n"
    "                      --vary NAME=LO:HI:N [--vary ...] [--seeds K [--seed S]]\n"
    "                      [--ref FILE] [--color speed|cot] --out DIR\n"
    HW_SWEEP_DDS_USAGE_LINE
    "       hillwalk sweep ... --param NAME --from A --to B --steps N\n"
    "                      [--param2 NAME --from2 A --to2 B --steps2 N] --out DIR\n"
    "  --model FILE     walker model file (default DATA/models/gh2010.yaml)\n"
    "  --params FILE    parameter overrides applied before the sweep (set: {name: value})\n"
    "  --push SPEC      a push on the HAT in every walk, as simulate --push (KEY=VALUE,...: force,\n"
    "                   angle_deg, duration, t, event, leg, count, phase, delay); vary it with\n"
    "                   --vary push.force=..., push.phase=...\n"
    "  --duration S     simulated time of every walk, 0 < S <= 3600 (default: the model's)\n"
    "  --workers W      worker processes, 0..256 (0 = one per core; default 1; with --farm: local\n"
    "                   processes beside the farm's workers, default none)\n"
    "  --vary NAME=LO:HI:N   a varied quantity and its grid: N values from LO to HI, ends included\n"
    "                   (N = 1..1000; up to 4 axes, the grid is their product).  NAME is a\n"
    "                   parameter path (controllers.terms.sol_kf.kp, initial.qd.x,\n"
    "                   ground.terrain.step.height, push.force, paths joined by '+'), gain:TERM (a\n"
    "                   factor on the kp and kd of the controller term TERM) or gains (a factor on\n"
    "                   kp and kd of every term that reads a sensor); paths ending in .seed or\n"
    "                   .count take rounded values\n"
    "  --seeds K        K random samples instead of the grid: every axis uniform in [LO, HI]\n"
    "                   (then NAME=LO:HI suffices)\n"
    "  --seed S         the samples' seed (default 1): the same seed, the same samples\n"
    "  --ref FILE       reference gait cycle for R (default DATA/reference/winter1991_normal.csv)\n"
    "  --color speed|cot   colour of the completed walks in the map (default speed)\n"
    "  --param NAME     the older form of an axis: --param NAME --from A --to B --steps N is\n"
    "  --from A         --vary NAME=A:B:N (and --param2 NAME --from2 A --to2 B --steps2 N a\n"
    "  --to B           second axis)\n"
    "  --steps N\n"
    "  --out DIR        write sweep.csv (one row per walk: values, outcome, time walked, distance,\n"
    "                   speed, steps, strides, COT, R of angles and moments) and sweep.svg (the map\n"
    "                   over the first two axes: walk/fall, speed or COT as colour) there\n"
    HW_SWEEP_DDS_USAGE
    "The map is the same whatever the number of workers, local or on the farm.\n"
    "exit status: 0 when every walk ran and the files were written (whatever the walks' outcomes);\n"
    "  1 runtime failure (unreadable or invalid model, parameter or reference file, an axis the\n"
    "  model refuses, --out not writable); 2 usage error (including a malformed --vary)\n";

typedef struct axis_opt {
    char name[HW_SWEEP_NAME_MAX];
    double from, to;
    long steps;
    int have_name, have_from, have_to, have_steps;
} axis_opt;

int hw_cmd_sweep(int argc, char **argv)
{
    char ref_buf[4200], model_buf[4200];
    const char *model = hw_data_path("models/gh2010.yaml", model_buf, sizeof model_buf);
    const char *params = NULL, *out = NULL;
    const char *ref = hw_data_path("reference/winter1991_normal.csv", ref_buf, sizeof ref_buf);
    const char *color = "speed", *push = NULL;
    double duration = 0.0, seed = 1.0;
    long workers = 1, seeds = 0;
    static axis_opt ax[HW_SWEEP_MAX_AXES];
    memset(ax, 0, sizeof ax);
    int nvary = 0, old_form = 0, workers_set = 0;
    char msg[1024];
    hw_sweep_dds dds;
    hw_sweep_dds_init(&dds);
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
        } else if (strcmp(a, "--push") == 0 && has) {
            push = argv[++i];
        } else if (strcmp(a, "--ref") == 0 && has) {
            ref = argv[++i];
        } else if (strcmp(a, "--color") == 0 && has) {
            color = argv[++i];
            if (strcmp(color, "speed") != 0 && strcmp(color, "cot") != 0)
                return hw_cmd_usage_error("sweep", USAGE, "--color: expected speed or cot, got '%s'",
                                          color);
        } else if (strcmp(a, "--duration") == 0 && has) {
            if (hw_cmd_parse_double(argv[++i], &duration) != 0 || !(duration > 0 && duration <= 3600))
                return hw_cmd_usage_error("sweep", USAGE, "--duration: expected 0 < S <= 3600, got '%s'",
                                          argv[i]);
        } else if (strcmp(a, "--workers") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 0, 256, &workers) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "--workers: expected 0..256, got '%s'", argv[i]);
            workers_set = 1;
        } else if (strcmp(a, "--seeds") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 1, HW_SWEEP_MAX_POINTS, &seeds) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "--seeds: expected 1..%d samples, got '%s'",
                                          HW_SWEEP_MAX_POINTS, argv[i]);
        } else if (strcmp(a, "--seed") == 0 && has) {
            long sv = 0;
            if (hw_cmd_parse_long(argv[++i], 0, 4294967295L, &sv) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "--seed: expected an integer 0..4294967295, "
                                          "got '%s'", argv[i]);
            seed = (double)sv;
        } else if (strcmp(a, "--vary") == 0 && has) {
            if (nvary >= HW_SWEEP_MAX_AXES)
                return hw_cmd_usage_error("sweep", USAGE, "--vary: at most %d axes", HW_SWEEP_MAX_AXES);
            int steps = 0;
            axis_opt *o = &ax[nvary];
            if (hw_sweep_parse_vary(argv[++i], 1, o->name, sizeof o->name, &o->from, &o->to, &steps,
                                    msg, sizeof msg) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s", msg);
            o->steps = steps;
            o->have_name = o->have_from = o->have_to = 1;
            o->have_steps = steps > 0;
            nvary++;
        } else if (strcmp(base, "--param") == 0 && has) {
            snprintf(ax[k].name, sizeof ax[k].name, "%s", argv[++i]);
            ax[k].have_name = 1;
            old_form = 1;
        } else if ((strcmp(base, "--from") == 0 || strcmp(base, "--to") == 0) && has) {
            int to = base[2] == 't';
            if (hw_cmd_parse_double(argv[++i], to ? &ax[k].to : &ax[k].from) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s: expected a finite number, got '%s'", a,
                                          argv[i]);
            *(to ? &ax[k].have_to : &ax[k].have_from) = 1;
            old_form = 1;
        } else if (strcmp(base, "--steps") == 0 && has) {
            if (hw_cmd_parse_long(argv[++i], 1, HW_SWEEP_MAX_STEPS, &ax[k].steps) != 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s: expected an integer 1..%d, got '%s'", a,
                                          HW_SWEEP_MAX_STEPS, argv[i]);
            ax[k].have_steps = 1;
            old_form = 1;
        } else {
            int r = hw_sweep_dds_option(&dds, a, has ? argv[i + 1] : NULL, msg, sizeof msg);
            if (r < 0)
                return hw_cmd_usage_error("sweep", USAGE, "%s", msg);
            if (r == 0)
                return hw_cmd_usage_error("sweep", USAGE, "unknown or incomplete option '%s'", a);
            i += r - 1;
        }
    }
    int naxes = nvary;
    if (old_form && nvary > 0)
        return hw_cmd_usage_error("sweep", USAGE, "give the axes either as --vary or as --param ... "
                                  "--steps, not both");
    if (old_form) {
        naxes = ax[1].have_name || ax[1].have_from || ax[1].have_to || ax[1].have_steps ? 2 : 1;
        for (int k = 0; k < naxes; k++) {
            const char *sfx = k ? "2" : "";
            if (!ax[k].have_name || !ax[k].have_from || !ax[k].have_to || !ax[k].have_steps)
                return hw_cmd_usage_error("sweep", USAGE,
                                          "axis %d: expected --param%s NAME --from%s A --to%s B --steps%s N",
                                          k + 1, sfx, sfx, sfx, sfx);
        }
    }
    if (naxes == 0)
        return hw_cmd_usage_error("sweep", USAGE, "expected at least one --vary NAME=LO:HI:N");
    for (int k = 0; k < naxes && seeds == 0; k++)
        if (!ax[k].have_steps)
            return hw_cmd_usage_error("sweep", USAGE, "--vary %s=%g:%g: expected NAME=LO:HI:N (N grid "
                                      "values; LO:HI alone needs --seeds K)", ax[k].name, ax[k].from,
                                      ax[k].to);
    if (!out)
        return hw_cmd_usage_error("sweep", USAGE, "expected --out DIR");
    char err[2048];
    hw_walker_model *m = malloc(sizeof *m);
    hw_refdata *rd = malloc(sizeof *rd);
    int rc = 1;
    hw_sweep s;
    memset(&s, 0, sizeof s);
    hw_sweep_axis axes[HW_SWEEP_MAX_AXES];
    if (!m || !rd) {
        snprintf(err, sizeof err, "out of memory");
        goto fail;
    }
    if (hw_walker_model_load(m, model, params, err, sizeof err) != 0)
        goto fail;
    if (duration > 0.0)
        m->duration = duration;
    if (push && hw_walker_set_push(m, push, err, sizeof err) != 0)
        goto fail;
    for (int k = 0; k < naxes; k++)
        if (hw_sweep_axis_init(&axes[k], m, ax[k].name, ax[k].from, ax[k].to,
                               ax[k].steps > 0 ? (int)ax[k].steps : 1, err, sizeof err) != 0)
            goto fail;
    if (hw_refdata_load(rd, ref, msg, sizeof msg) != 0) {
        snprintf(err, sizeof err, "reference data (--ref): %s", msg);
        goto fail;
    }
    if (hw_mkdirs(out) != 0) {
        snprintf(err, sizeof err, "%s: cannot create the output folder", out);
        goto fail;
    }
    hw_sweep_opts opts = {(int)workers, (int)seeds, seed, rd, NULL};
    const hw_farm_sweep_def fd = {model, params, ref, m->duration, push, axes, naxes};
    if (hw_sweep_dds_open(&dds, &fd, m, rd, workers_set ? (int)workers : -1, &opts, err,
                          sizeof err) != 0) {
        char e2[sizeof err];
        memcpy(e2, err, sizeof err);
        snprintf(err, sizeof err, "--farm: %.2000s", e2);
        goto fail;
    }
    long nw = seeds;
    for (int k = 0; k < naxes && seeds == 0; k++)
        nw = k ? nw * axes[k].steps : axes[k].steps;
    fprintf(stderr, "hillwalk sweep: %s, %ld walks of %.4g s ...\n", model, nw, m->duration);
    int run = hw_sweep_run(&s, m, axes, naxes, &opts, err, sizeof err);
    hw_sweep_dds_close(&dds, stderr);
    if (run != 0)
        goto fail;
    s.map_cot = strcmp(color, "cot") == 0;
    if (hw_sweep_write_files(out, &s, err, sizeof err) != 0)
        goto fail;
    int completed = 0, failed = 0;
    for (int p = 0; p < s.npoints; p++) {
        completed += s.pt[p].status == 0 && s.pt[p].outcome == HW_WALKER_COMPLETED;
        failed += s.pt[p].status != 0;
    }
    printf("%d walks of %.4g s: %d completed, %d ended early, %d could not run; wrote %s/sweep.csv "
           "and %s/sweep.svg\n", s.npoints, m->duration, completed, s.npoints - completed - failed,
           failed, out, out);
    rc = 0;
fail:
    hw_sweep_dds_close(&dds, NULL);
    if (rc)
        fprintf(stderr, "hillwalk sweep: %s\n", err);
    hw_sweep_free(&s);
    free(rd);
    free(m);
    return rc;
}
