/* hillwalk robust — is a walker's walk a property of the walker or of the last bits of its
 * parameters?  N perturbed copies per scale (study/robust.h), the walk as loaded and at tighter
 * tolerances, written as robust_runs.csv and robust.md (report/robust_out.h) and the table on
 * stdout.  Every option and the perturbed parameters are checked before the first walk. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "gait/refdata.h"
#include "model/walker.h"
#include "report/robust_out.h"
#include "study/robust.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk robust [--model FILE] [--params FILE] [--perturb FILE] [--trials N] [--scale LIST]\n"
    "                       [--hat RAD] [--tight F] [--tolerances F] [--duration S]\n"
    "                       [--window LO:HI] [--workers W] [--ref FILE] --out DIR\n"
    "  --model FILE     walker model file (default DATA/models/gh2010.yaml)\n"
    "  --params FILE    parameter overrides (set: {name: value}), e.g. a study's optimal.yaml\n"
    "  --perturb FILE   the parameters to perturb: a params file's set: keys (but run.* and\n"
    "                   integrator.*) or a study file's parameters (default: --params; required\n"
    "                   without it)\n"
    "  --trials N       perturbed copies per scale, 1..1000 (default 8)\n"
    "  --scale LIST     relative perturbation sizes, comma-separated, each 0 <= S < 1 (default\n"
    "                   1e-13,1e-9,1e-6,1e-3): trial k multiplies every perturbed parameter by\n"
    "                   1 + S*sign, the sign a fixed function of the parameter's name and k\n"
    "  --hat RAD        also offset the initial HAT angle by +-RAD in every trial (default 0)\n"
    "  --tight F        walk the unperturbed walker once more with every tolerance times F,\n"
    "                   0 < F < 1, or 0 for none (default 0.1)\n"
    "  --tolerances F   every walk with every tolerance of the model times F, 0 < F <= 10\n"
    "                   (default 1)\n"
    "  --duration S     simulated time of every walk, 0 < S <= 3600 (default: the model's or the\n"
    "                   params file's run.duration)\n"
    "  --window LO:HI   count the walks whose speed lies in [LO, HI] m/s (default: none)\n"
    "  --workers W      worker processes, 1..64 (default 1)\n"
    "  --ref FILE       reference gait cycle for R (default DATA/reference/winter1991_normal.csv)\n"
    "  --out DIR        write robust_runs.csv (one row per walk) and robust.md (the table) there\n"
    "The walks are the same whatever the number of workers.\n"
    "exit status: 0 when every walk ran and the files were written (whatever the walks' outcomes);\n"
    "  1 runtime failure (unreadable or invalid model, params, perturb or reference file, with\n"
    "  file:line; --out not writable); 2 usage error\n";

int hw_cmd_robust(int argc, char **argv)
{
    const char *cmd = "robust";
    char model_buf[4200], ref_buf[4200];
    const char *model = hw_data_path("models/gh2010.yaml", model_buf, sizeof model_buf);
    const char *ref = hw_data_path("reference/winter1991_normal.csv", ref_buf, sizeof ref_buf);
    const char *params = NULL, *perturb = NULL, *out = NULL, *scale_s = "1e-13,1e-9,1e-6,1e-3";
    hw_robust_def d;
    memset(&d, 0, sizeof d);
    d.trials = 8;
    d.tight = 0.1;
    d.workers = 1;
    double duration = 0.0, lo = 1.0, hi = 0.0, tol = 1.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long l;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (v == NULL)
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s' or missing value", a);
        i++;
        if (strcmp(a, "--model") == 0)
            model = v;
        else if (strcmp(a, "--params") == 0)
            params = v;
        else if (strcmp(a, "--perturb") == 0)
            perturb = v;
        else if (strcmp(a, "--out") == 0)
            out = v;
        else if (strcmp(a, "--ref") == 0)
            ref = v;
        else if (strcmp(a, "--scale") == 0)
            scale_s = v;
        else if (strcmp(a, "--trials") == 0) {
            if (hw_cmd_parse_long(v, 1, HW_ROBUST_MAX_TRIALS, &l) != 0)
                return hw_cmd_usage_error(cmd, USAGE, "--trials: expected 1..%d, got '%s'",
                                          HW_ROBUST_MAX_TRIALS, v);
            d.trials = (int)l;
        } else if (strcmp(a, "--workers") == 0) {
            if (hw_cmd_parse_long(v, 1, 64, &l) != 0)
                return hw_cmd_usage_error(cmd, USAGE, "--workers: expected 1..64, got '%s'", v);
            d.workers = (int)l;
        } else if (strcmp(a, "--hat") == 0) {
            if (hw_cmd_parse_double(v, &d.hat) != 0 || !(d.hat >= 0.0 && d.hat < 1.0))
                return hw_cmd_usage_error(cmd, USAGE, "--hat: expected 0 <= RAD < 1, got '%s'", v);
        } else if (strcmp(a, "--tight") == 0) {
            if (hw_cmd_parse_double(v, &d.tight) != 0 || !(d.tight >= 0.0 && d.tight < 1.0))
                return hw_cmd_usage_error(cmd, USAGE, "--tight: expected 0 (none) or 0 < F < 1, "
                                          "got '%s'", v);
        } else if (strcmp(a, "--tolerances") == 0) {
            if (hw_cmd_parse_double(v, &tol) != 0 || !(tol > 0.0 && tol <= 10.0))
                return hw_cmd_usage_error(cmd, USAGE, "--tolerances: expected 0 < F <= 10, got '%s'",
                                          v);
        } else if (strcmp(a, "--duration") == 0) {
            if (hw_cmd_parse_double(v, &duration) != 0 || !(duration > 0 && duration <= 3600))
                return hw_cmd_usage_error(cmd, USAGE, "--duration: expected 0 < S <= 3600, got '%s'",
                                          v);
        } else if (strcmp(a, "--window") == 0) {
            char buf[128], *colon;
            snprintf(buf, sizeof buf, "%s", v);
            if (!(colon = strchr(buf, ':')) || (*colon = '\0', hw_cmd_parse_double(buf, &lo)) != 0 ||
                hw_cmd_parse_double(colon + 1, &hi) != 0 || !(lo >= 0.0 && lo <= hi))
                return hw_cmd_usage_error(cmd, USAGE, "--window: expected LO:HI m/s with 0 <= LO "
                                          "<= HI, got '%s'", v);
        } else
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", a);
    }
    if (!out)
        return hw_cmd_usage_error(cmd, USAGE, "expected --out DIR");
    if (!perturb && !params)
        return hw_cmd_usage_error(cmd, USAGE, "expected --perturb FILE (the parameters to perturb) "
                                  "or --params FILE");
    {
        char buf[1024];
        if (strlen(scale_s) >= sizeof buf)
            return hw_cmd_usage_error(cmd, USAGE, "--scale: list too long");
        snprintf(buf, sizeof buf, "%s", scale_s);
        for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
            if (d.nscales == HW_ROBUST_MAX_SCALES)
                return hw_cmd_usage_error(cmd, USAGE, "--scale: at most %d values",
                                          HW_ROBUST_MAX_SCALES);
            double s;
            if (hw_cmd_parse_double(t, &s) != 0 || !(s >= 0.0 && s < 1.0))
                return hw_cmd_usage_error(cmd, USAGE, "--scale: expected values 0 <= S < 1, got '%s'",
                                          t);
            d.scale[d.nscales++] = s;
        }
        if (d.nscales == 0)
            return hw_cmd_usage_error(cmd, USAGE, "--scale: expected 1..%d comma-separated values",
                                      HW_ROBUST_MAX_SCALES);
    }
    char err[2048];
    int rc = 1;
    hw_walker_model *m = malloc(sizeof *m);
    hw_robust_keys *k = malloc(sizeof *k);
    hw_refdata *rd = malloc(sizeof *rd);
    hw_robust r;
    memset(&r, 0, sizeof r);
    if (!m || !k || !rd) {
        snprintf(err, sizeof err, "out of memory");
        goto fail;
    }
    if (hw_walker_model_load(m, model, params, err, sizeof err) != 0 ||
        hw_robust_keys_load(k, perturb ? perturb : params, err, sizeof err) != 0 ||
        hw_robust_keys_values(k, m, err, sizeof err) != 0)
        goto fail;
    if (hw_refdata_load(rd, ref, err, sizeof err) != 0)
        goto fail;
    if (duration > 0.0)
        m->duration = duration;
    if (tol != 1.0)
        hw_robust_scale_tolerances(m, tol);
    d.ref = rd;
    if (hw_cmd_out_dir(cmd, out) != 0) {
        rc = 1;
        err[0] = '\0';
        goto fail;
    }
    fprintf(stderr, "hillwalk robust: %s%s%s, %d parameter(s) of %s perturbed, %d scale(s) x %d "
            "trial(s) + %d, %g s each ...\n", model, params ? " with " : "", params ? params : "",
            k->n, k->path, d.nscales, d.trials, 1 + (d.tight > 0), m->duration);
    if (hw_robust_run(&r, m, k, &d, err, sizeof err) != 0)
        goto fail;
    char title[4200];
    int tl = snprintf(title, sizeof title, "%s%s%s", model, params ? " with " : "", params ? params : "");
    if (tol != 1.0 && tl > 0 && (size_t)tl < sizeof title)
        snprintf(title + tl, sizeof title - (size_t)tl, ", tolerances × %g", tol);
    if (hw_robust_write_files(out, &r, title, lo, hi, err, sizeof err) != 0)
        goto fail;
    hw_robust_write_md(stdout, &r, title, lo, hi);
    printf("\nwrote %s/robust_runs.csv and %s/robust.md\n", out, out);
    rc = 0;
fail:
    if (rc && err[0])
        fprintf(stderr, "hillwalk robust: %s\n", err);
    hw_robust_free(&r);
    free(m);
    free(k);
    free(rd);
    return rc;
}
