/* hillwalk passive — the 7-segment skeleton falling and swaying passively (joint springs and dampers)
 * on the demo penalty ground of model/passive.h.  Writes DIR/q.csv (generalised coordinates and
 * energies at every output time) and DIR/summary.json (energy balance, final posture, integrator
 * statistics): report/passive_out.h.  Exit status: 0 ok, 1 runtime failure, 2 usage error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "apps/progress.h"
#include "model/walker.h"
#include "model/passive.h"
#include "report/passive_out.h"

#define USAGE                                                                                           \
    "hillwalk passive [--model FILE] [--duration S] [--solver klu|dense] [--out DIR] [--dt S]\n"      \
    "                 [--rtol R] [--atol A] [--k-joint N*m/rad] [--c-joint N*m*s/rad] [--drop M]\n"    \
    "                 [--keep-velocity] [--progress | --quiet]\n"                                     \
    "  --model FILE        skeleton model file, includes followed (default DATA/models/skeleton7.yaml)\n" \
    "  --duration S        simulated time, 0 < S <= 3600 (default 5)\n"                               \
    "  --solver klu|dense  linear solver (default klu)\n"                                             \
    "  --out DIR           output folder: q.csv, summary.json (default out/passive)\n"               \
    "  --dt S              output interval, s (default 0.01)\n"                                       \
    "  --rtol R            relative tolerance, 0 < R < 1 (default 1e-6)\n"                           \
    "  --atol A            absolute tolerance (default 1e-8)\n"                                       \
    "  --k-joint N*m/rad   joint spring stiffness towards the initial posture (default 1000)\n"      \
    "  --c-joint N*m*s/rad joint damping (default 30)\n"                                              \
    "  --drop M            start with the lowest contact point M above the ground, 0..10 (default 0.02)\n" \
    "  --keep-velocity     start with the model file's initial velocities (default: at rest)\n"      \
    "  --progress          a progress line per simulated second on any stream (default: one\n"     \
    "                      updating line on a terminal)\n"                                           \
    "  --quiet             no progress line"

static int run(const char *model, const char *out, const char *solver, double duration, double dt,
               const hw_passive_params *pp, hw_sim_config *cfgp, hw_skeleton *skel, hw_passive *pmp,
               hw_cli_progress_mode mode);

int hw_cmd_passive(int argc, char **argv)
{
    char model_buf[4200];
    const char *model = hw_data_path("models/skeleton7.yaml", model_buf, sizeof model_buf), *out = "out/passive", *solver = "klu";
    double duration = 5.0, dt = 0.01;
    hw_passive_params pp;
    hw_passive_default_params(&pp);
    hw_sim_config cfg = hw_sim_default_config();
    hw_cli_progress_mode mode = HW_PROGRESS_AUTO;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s\n", USAGE);
            return 0;
        }
        if (strcmp(a, "--keep-velocity") == 0) {
            pp.keep_velocity = 1;
            continue;
        }
        if (strcmp(a, "--progress") == 0 || strcmp(a, "--quiet") == 0) {
            mode = a[2] == 'p' ? HW_PROGRESS_LINES : HW_PROGRESS_OFF;
            continue;
        }
        if (strncmp(a, "--", 2) != 0)
            return hw_cmd_usage_error("passive", USAGE, "unexpected argument '%s'", a);
        if (i + 1 >= argc)
            return hw_cmd_usage_error("passive", USAGE, "option '%s' needs a value or is unknown", a);
        const char *v = argv[++i];
        double x = 0.0;
        int num = hw_cmd_parse_double(v, &x) == 0;
        if (strcmp(a, "--model") == 0)
            model = v;
        else if (strcmp(a, "--out") == 0)
            out = v;
        else if (strcmp(a, "--solver") == 0) {
            if (strcmp(v, "klu") != 0 && strcmp(v, "dense") != 0)
                return hw_cmd_usage_error("passive", USAGE, "--solver '%s': expected klu or dense", v);
            solver = v;
        } else if (strcmp(a, "--duration") == 0) {
            if (!num || !hw_walker_duration_ok(x))
                return hw_cmd_usage_error("passive", USAGE, "--duration '%s': expected 0 < S <= %g s (the longest run)",
                                          v, HW_WALKER_MAX_DURATION);
            duration = x;
        } else if (strcmp(a, "--dt") == 0) {
            if (!num || !(x > 0))
                return hw_cmd_usage_error("passive", USAGE, "--dt '%s': expected seconds > 0", v);
            dt = x;
        } else if (strcmp(a, "--rtol") == 0) {
            if (!num || !(x > 0) || x >= 1)
                return hw_cmd_usage_error("passive", USAGE, "--rtol '%s': expected 0 < R < 1", v);
            cfg.rtol = x;
        } else if (strcmp(a, "--atol") == 0) {
            if (!num || !(x > 0))
                return hw_cmd_usage_error("passive", USAGE, "--atol '%s': expected > 0", v);
            cfg.atol = x;
        } else if (strcmp(a, "--k-joint") == 0) {
            if (!num || x < 0)
                return hw_cmd_usage_error("passive", USAGE, "--k-joint '%s': expected >= 0", v);
            pp.k_joint = x;
        } else if (strcmp(a, "--c-joint") == 0) {
            if (!num || x < 0)
                return hw_cmd_usage_error("passive", USAGE, "--c-joint '%s': expected >= 0", v);
            pp.c_joint = x;
        } else if (strcmp(a, "--drop") == 0) {
            if (!num || x < 0 || x > 10)
                return hw_cmd_usage_error("passive", USAGE, "--drop '%s': expected 0..10 m", v);
            pp.drop = x;
        } else
            return hw_cmd_usage_error("passive", USAGE, "unknown option '%s'", a);
    }
    cfg.solver = strcmp(solver, "dense") == 0 ? HW_SOLVER_DENSE : HW_SOLVER_KLU;
    cfg.max_steps = 2000000; /* a bound, never a hang */

    hw_skeleton *skel = malloc(sizeof *skel);
    hw_passive *pmp = malloc(sizeof *pmp);
    if (skel == NULL || pmp == NULL) {
        free(skel);
        free(pmp);
        fprintf(stderr, "hillwalk passive: out of memory\n");
        return 1;
    }
    int rc = run(model, out, solver, duration, dt, &pp, &cfg, skel, pmp, mode);
    free(skel);
    free(pmp);
    return rc;
}

/* The q.csv logger and the progress line. */
typedef struct passive_watch {
    hw_passive_log *log;
    hw_cli_progress pr;
    double duration, next_line;
} passive_watch;

static int watch_output(double t, const double *y, void *user)
{
    passive_watch *w = user;
    int st = hw_passive_log_output(t, y, w->log);
    if (w->pr.tty || t >= w->next_line) {
        hw_cli_progress_update(&w->pr, 0, "hillwalk passive: t = %.2f / %.2f s (%.0f %%)", t, w->duration,
                               100.0 * t / w->duration);
        while (w->next_line <= t) w->next_line += 1.0;
    }
    return st;
}

static int run(const char *model, const char *out, const char *solver, double duration, double dt,
               const hw_passive_params *pp, hw_sim_config *cfgp, hw_skeleton *skel, hw_passive *pmp,
               hw_cli_progress_mode mode)
{
    char err[1024] = "";
    if (hw_passive_load_skeleton(skel, model, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk passive: %s\n", err);
        return 1;
    }
    if (hw_passive_init(pmp, skel, pp, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk passive: %s: %s\n", model, err);
        return 1;
    }
    hw_passive *pm = pmp;
    hw_sim_config cfg = *cfgp;
    if (hw_cmd_out_dir("passive", out))
        return 1;
    char path[4200];
    snprintf(path, sizeof path, "%s/q.csv", out);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "hillwalk passive: cannot write '%s': %s\n", path, strerror(errno));
        return 1;
    }
    hw_passive_csv_header(f, pm);
    hw_sim *sim = hw_passive_sim(pm, &cfg, err, sizeof err);
    if (sim == NULL) {
        fclose(f);
        fprintf(stderr, "hillwalk passive: %s\n", err);
        return 1;
    }
    hw_passive_log log = {.f = f, .pm = pm};
    passive_watch pw = {&log, {0}, duration, 1.0};
    hw_cli_progress_init(&pw.pr, stderr, mode);
    hw_sim_set_output(sim, dt, watch_output, &pw);
    const hw_passive_run r = {.model = model, .solver = solver, .duration = duration,
                              .outcome = hw_sim_run(sim, duration)};
    hw_cli_progress_clear(&pw.pr);
    int io_bad = log.io_error || fclose(f) != 0;
    snprintf(path, sizeof path, "%s/summary.json", out);
    if (hw_passive_write_summary(path, &r, pm, sim, &cfg, &log, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk passive: %s\n", err);
        hw_sim_destroy(&sim);
        return 1;
    }
    hw_passive_print_summary(stdout, &r, pm, sim, &log, out);
    int rc = 0;
    if (r.outcome == HW_SIM_FAILED) {
        fprintf(stderr, "hillwalk passive: integration failed: %s\n", hw_sim_message(sim));
        rc = 1;
    }
    if (io_bad) {
        fprintf(stderr, "hillwalk passive: error writing to '%s'\n", out);
        rc = 1;
    }
    hw_sim_destroy(&sim);
    return rc;
}
