/* hillwalk simulate — run a walker model file to its duration or a fall; write summary.json and
 * gait-cycle CSVs (model mean ± SD over the last 10 strides beside the reference).
 *
 * Every input is checked before the run (model, parameters, --duration range, the reference file,
 * the --out folder: created and writable), so a bad input never costs a full simulation. */
#include <stdio.h>
#include <string.h>

#include "apps/cmds.h"
#include "dds/live.h"
#include "gait/refdata.h"
#include "report/simulate.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk simulate [--model FILE] [--params FILE] [--duration S] [--out DIR]\n"
    "                         [--solver klu|dense] [--rtol R] [--atol A] [--ref FILE] [--push SPEC]\n"
    "                         [--quiet] [--profile] [--ch3] [--participant N|all] [--live [--live-rate HZ]\n"
    "                         [--domain N] [--run-id ID] [--live-wait S] [--live-linger S] [--ros2]]\n"
    "  --model FILE     walker model file (default DATA/models/gh2010.yaml)\n"
    "  --params FILE    parameter overrides (set: {name: value})\n"
    "  --push SPEC      push the HAT: KEY=VALUE,... with force (N, signed), angle_deg (0 forward,\n"
    "                   90 up), duration (s, default 0.1) and t (start, s, default 5), or event\n"
    "                   (touchdown, liftoff, ...), leg, count (the count-th event), phase (of the\n"
    "                   gait cycle after it, 0..1) and delay (s); e.g. force=-150,event=touchdown,\n"
    "                   leg=l,count=4,phase=0.3\n"
    "  --duration S     simulated time, s, 0 < S <= 3600 (default: the model's run.duration, 20)\n"
    "  --out DIR        write summary.json, gait_cycle.csv, timeseries.csv, events.csv, the SVG\n"
    "                   figures, OpenSim files (kinematics.sto, grf.mot, external_loads.xml)\n"
    "                   and report.html there\n"
    "  --ref FILE       reference gait cycle (default DATA/reference/winter1991_normal.csv)\n"
    "  --solver klu|dense  linear solver of the Newton iteration (default: the model file's, klu)\n"
    "  --rtol R         relative tolerance (default: the model file's integrator.rtol)\n"
    "  --atol A         absolute tolerance (default: the model file's integrator.atol)\n"
    "  --quiet          no progress and status lines on stderr (the summary still goes to stdout)\n"
    "  --profile        time the right-hand side, Jacobian, linear solver and events (summary.json\n"
    "                   \"profile_s\"; the timers cost a few per cent of the run)\n"
    "  --ch3            also write the thesis's Chapter 3 tables (3.2-3.7, 3.10: CSV and\n"
    "                   markdown), comparison.md beside the thesis and Figs 3-7 to 3-13 into --out\n"
    "  --participant N|all  scale a model with an anthropometry: section to participant N of\n"
    "                   DATA/participants.csv (thesis Table A.1: body, muscle lengths, moment arms,\n"
    "                   stiffnesses; model/walker.h); all: every participant, run folders\n"
    "                   --out/pN\n"
    "  --live           publish the walk's state on DDS while it runs (best-effort: never waits\n"
    "                   for a reader) and its summary at the end (reliable, transient-local);\n"
    "                   watch with `hillwalk monitor`\n"
    "  --live-rate HZ   samples per simulated second (default 100)\n"
    "  --domain N       DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n"
    "  --run-id ID      the run's key on the domain (default host:pid)\n"
    "  --live-wait S    before the run, wait up to S s for a monitor to connect (default 0)\n"
    "  --live-linger S  after the run, keep the summary available to late monitors S s (default 0)\n"
    "  --ros2           with --live: also the joint angles and velocities as ROS 2\n"
    "                   sensor_msgs/msg/JointState on /hillwalk/joint_states (DDS topic\n"
    "                   rt/hillwalk/joint_states; plot it with PlotJuggler, Foxglove, ros2 topic)\n"
    "exit status: 0 when the run was simulated and its outputs written, whatever its outcome\n"
    "  (completed, fell, non-finite state, integrator failure: see summary.json \"outcome\");\n"
    "  1 runtime failure (unreadable or invalid model, parameter or reference file, --out not\n"
    "  writable, out of memory); 2 usage error\n";

/* The live publisher (--live) as hooks of the simulate code path: it joins the domain once every
 * input is checked, observes the walk, and publishes the summary at the end. */
typedef struct live_hooks {
    const hw_live_config *lc; /* NULL: not live */
    hw_live *lv;
    int quiet;
} live_hooks;

static int live_ready(void *ctx, char *err, size_t n)
{
    live_hooks *h = ctx;
    if (!h->lc)
        return 0;
    char msg[512];
    int st = hw_live_open(&h->lv, h->lc, msg, sizeof msg);
    if (st != 0)
        return hw_errorf(err, n, st, "--live: %s", msg);
    if (h->lc->wait_s > 0 && !hw_live_wait_reader(h->lv) && !h->quiet)
        fprintf(stderr, "hillwalk simulate: --live-wait: no monitor after %g s; running\n",
                h->lc->wait_s);
    if (!h->quiet)
        fprintf(stderr, "hillwalk simulate: live as %s\n", hw_live_run_id(h->lv));
    return 0;
}

static void live_attach(void *ctx, hw_walker *w)
{
    live_hooks *h = ctx;
    if (h->lv)
        hw_live_attach(h->lv, w);
}

static int live_finished(void *ctx, const hw_walker *w, const hw_gait_summary *g, char *err,
                         size_t n)
{
    live_hooks *h = ctx;
    if (!h->lv)
        return 0;
    char msg[512];
    int st = hw_live_publish_summary(h->lv, w, g, msg, sizeof msg);
    if (st != 0)
        return hw_errorf(err, n, st, "--live: %s", msg);
    if (!h->quiet)
        fprintf(stderr,
                "hillwalk simulate: published %ld live sample(s) (%ld dropped by a full queue) and "
                "the summary as %s\n",
                hw_live_published(h->lv), hw_live_dropped(h->lv), hw_live_run_id(h->lv));
    return 0;
}

int hw_cmd_simulate(int argc, char **argv)
{
    char model_buf[4200], ref_buf[4200];
    const char *model = hw_data_path("models/gh2010.yaml", model_buf, sizeof model_buf);
    const char *params = NULL, *out = NULL;
    const char *ref = hw_data_path("reference/winter1991_normal.csv", ref_buf, sizeof ref_buf);
    const char *solver = NULL, *participant = NULL, *push = NULL;
    double duration = 0.0, rtol = 0.0, atol = 0.0;
    int quiet = 0, profile = 0, live = 0, ch3 = 0;
    char thesis_buf[4200];
    hw_live_config lc = hw_live_default_config();
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (strcmp(a, "--model") == 0 && has)
            model = argv[++i];
        else if (strcmp(a, "--params") == 0 && has)
            params = argv[++i];
        else if (strcmp(a, "--out") == 0 && has)
            out = argv[++i];
        else if (strcmp(a, "--push") == 0 && has)
            push = argv[++i];
        else if (strcmp(a, "--ref") == 0 && has)
            ref = argv[++i];
        else if (strcmp(a, "--solver") == 0 && has)
            solver = argv[++i];
        else if (strcmp(a, "--quiet") == 0)
            quiet = 1;
        else if (strcmp(a, "--profile") == 0)
            profile = 1;
        else if (strcmp(a, "--participant") == 0 && has)
            participant = argv[++i];
        else if (strcmp(a, "--ch3") == 0)
            ch3 = 1;
        else if (strcmp(a, "--live") == 0)
            live = 1;
        else if (strcmp(a, "--ros2") == 0)
            lc.ros2 = 1;
        else if (strcmp(a, "--run-id") == 0 && has)
            lc.run_id = argv[++i];
        else if (strcmp(a, "--domain") == 0 && has) {
            long d = 0;
            if (hw_cmd_parse_long(argv[++i], 0, 230, &d) != 0)
                return hw_cmd_usage_error("simulate", USAGE,
                                          "--domain: expected an integer 0..230, got '%s'", argv[i]);
            lc.domain = (int)d;
        } else if ((strcmp(a, "--live-rate") == 0 || strcmp(a, "--live-wait") == 0 ||
                    strcmp(a, "--live-linger") == 0) &&
                   has) {
            double v = 0.0;
            const int rate = a[7] == 'r';
            if (hw_cmd_parse_double(argv[++i], &v) != 0 || !(rate ? v > 0 && v <= 1e6 : v >= 0 && v <= 3600))
                return hw_cmd_usage_error("simulate", USAGE, "%s: expected %s, got '%s'", a,
                                          rate ? "0 < HZ <= 1e6" : "0 <= S <= 3600", argv[i]);
            if (rate)
                lc.rate_hz = v;
            else if (a[7] == 'w')
                lc.wait_s = v;
            else
                lc.linger_s = v;
        }
        else if ((strcmp(a, "--duration") == 0 || strcmp(a, "--rtol") == 0 ||
                  strcmp(a, "--atol") == 0) &&
                 has) {
            double v = 0.0;
            if (hw_cmd_parse_double(argv[++i], &v) != 0 || !(v > 0))
                return hw_cmd_usage_error("simulate", USAGE,
                                          "%s: expected a finite positive number, got '%s'", a,
                                          argv[i]);
            if (a[2] == 'd' && !hw_walker_duration_ok(v))
                return hw_cmd_usage_error("simulate", USAGE,
                                          "--duration %s: expected 0 < S <= %g s (the longest run)",
                                          argv[i], HW_WALKER_MAX_DURATION);
            if (a[2] == 'd')
                duration = v;
            else if (a[2] == 'r')
                rtol = v;
            else
                atol = v;
        } else
            return hw_cmd_usage_error("simulate", USAGE, "unknown or incomplete option '%s'", a);
    }
    if (solver && strcmp(solver, "klu") != 0 && strcmp(solver, "dense") != 0)
        return hw_cmd_usage_error("simulate", USAGE, "--solver: expected klu or dense, got '%s'",
                                  solver);
    if (lc.ros2 && !live)
        return hw_cmd_usage_error("simulate", USAGE, "--ros2 publishes with --live: give both");
    live_hooks lh = {live ? &lc : NULL, NULL, quiet};
    lc.model = model;
    hw_simulate_req rq = {model, params, ref, out, solver, duration, rtol, atol, profile, stdout,
                          quiet ? NULL : stderr, "hillwalk simulate", live_ready, live_attach,
                          live_finished, &lh,
                          ch3 ? hw_data_path("endo2012", thesis_buf, sizeof thesis_buf) : NULL,
                          0.0, 0.0, push};
    if (ch3 && !out)
        return hw_cmd_usage_error("simulate", USAGE, "--ch3 writes into the run folder: give --out DIR");
    char err[1024] = "";
    if (!participant) {
        int st = hw_simulate_run(&rq, NULL, err, sizeof err);
        hw_live_close(lh.lv);
        if (st != 0) {
            fprintf(stderr, "hillwalk simulate: %s\n", err);
            return 1;
        }
        return 0;
    }
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    char pbuf[4200], dir[4200];
    int rc = hw_cmd_participants("simulate", USAGE, participant,
                                 hw_data_path("participants.csv", pbuf, sizeof pbuf), pp,
                                 HW_MAX_PARTICIPANTS, &np);
    if (rc == 0 && np > 1 && (!out || live))
        rc = hw_cmd_usage_error("simulate", USAGE, "--participant all writes one run folder per "
                                "participant: give --out DIR (and no --live)");
    for (int k = 0; k < np && rc == 0; k++) {
        rq.mass = pp[k].mass;
        rq.leg_length = pp[k].leg_length;
        if (np > 1) {
            snprintf(dir, sizeof dir, "%s/p%d", out, pp[k].id);
            rq.out = dir;
        }
        if (!quiet)
            fprintf(stderr, "hillwalk simulate: participant %d (%g kg, leg %g m)\n", pp[k].id,
                    pp[k].mass, pp[k].leg_length);
        if (hw_simulate_run(&rq, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk simulate: participant %d: %s\n", pp[k].id, err);
            rc = 1;
        }
    }
    hw_live_close(lh.lv);
    return rc;
}
