/* Robustness of the walker and its CLI:
 *  - every subcommand: --help prints usage and exits 0, no "usage: usage:", bad options exit 2;
 *  - simulate --duration / params run.duration / hw_walker_init: range checked before any cast
 *    (1e308, nan, inf, 0, > 3600 s), the 1 ms record grows past its first chunk;
 *  - simulate checks --ref and --out before the run (exit 1, message, no output folder);
 *  - unknown top-level sections (simulate, includes, passive) are errors with file:line;
 *  - walker outcomes "integrator failure" (max_steps) and "non-finite state", a fall at t = 0:
 *    outcome, message, summary.json, exit status 0 (documented in simulate --help);
 *  - reference data in degrees labelled angle=rad is rejected with file:line:column;
 *  - clutch (SEC) entry actions: engaged on a gait event, store energy, release at zero stretch;
 *    a forced release (disengage action) counts the energy it discards; unknown clutch names are
 *    load errors.
 * Temporary files live in hwt_mkdtemp folders (no fixed paths: make test and make asan may run at
 * the same time). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "model/walker.h"
#include "test/util.h"

static const char *MODEL = "data/models/gh2010.yaml";

static hw_walker_model M; /* large: static storage */

static char OUT[1 << 16];

static int run_cli(const char *fmt, ...)
{
    char args[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    int rc = hwt_run(args, OUT, sizeof OUT);
    return rc;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* ---- CLI usage ------------------------------------------------------------------------------- */

static void test_help_and_usage_of_every_subcommand(void **state)
{
    (void)state;
    static const char *const cmds[] = {"simulate", "passive",   "fit",    "energetics", "nsga2",
                                       "optimize", "worker",    "monitor", "sweep",     "precision",
                                       "robust",   "report",    "verify"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        int rc = run_cli("%s --help", cmds[i]);
        if (rc != 0 || !strstr(OUT, "usage:") || strstr(OUT, "usage: usage:"))
            fprintf(stderr, "%s --help: rc %d\n%s\n", cmds[i], rc, OUT);
        assert_int_equal(rc, 0);
        assert_non_null(strstr(OUT, "usage:"));
        assert_null(strstr(OUT, "usage: usage:"));
        rc = run_cli("%s --no-such-option", cmds[i]);
        assert_int_equal(rc, 2);
        assert_null(strstr(OUT, "usage: usage:"));
    }
    /* help lists every command, and none as a stub (each one above runs) */
    assert_int_equal(run_cli("help"), 0);
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char line[64];
        snprintf(line, sizeof line, "\n  %s ", cmds[i]);
        assert_non_null(strstr(OUT, line));
    }
    assert_null(strstr(OUT, "not implemented"));
}

/* ---- duration -------------------------------------------------------------------------------- */

static void test_duration_range_cli(void **state)
{
    (void)state;
    static const char *const bad[] = {"1e308", "nan", "inf", "-1", "0", "3600.5", "1e300x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = run_cli("simulate --quiet --duration %s", bad[i]);
        if (rc != 2)
            fprintf(stderr, "--duration %s: rc %d\n%s\n", bad[i], rc, OUT);
        assert_int_equal(rc, 2);
        assert_non_null(strstr(OUT, "--duration"));
        assert_non_null(strstr(OUT, bad[i]));
    }
    assert_non_null(strstr(OUT, "usage:"));
}

static void test_duration_range_params_and_library(void **state)
{
    (void)state;
    char dir[256], p[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_dur"), 0);
    snprintf(p, sizeof p, "%s/params.yaml", dir);
    assert_int_equal(hwt_write_file(p, "set:\n  run.duration: 1e300\n"), 0);
    assert_true(hw_walker_model_load(&M, MODEL, p, err, sizeof err) < 0);
    assert_non_null(strstr(err, "params.yaml:2:"));
    assert_non_null(strstr(err, "run.duration"));
    assert_int_equal(run_cli("simulate --quiet --params %s", p), 1);
    assert_non_null(strstr(OUT, "params.yaml:2:"));
    /* the library itself: a model set up by code is checked before the record is sized */
    assert_int_equal(hw_walker_model_load(&M, MODEL, NULL, err, sizeof err), 0);
    const double durations[] = {1e300, (double)NAN, (double)INFINITY, -1.0, 0.0, 4000.0};
    for (size_t i = 0; i < sizeof durations / sizeof durations[0]; i++) {
        hw_walker w;
        M.duration = durations[i];
        err[0] = '\0';
        assert_true(hw_walker_init(&w, &M, err, sizeof err) < 0);
        assert_non_null(strstr(err, "duration"));
    }
    M.duration = 20.0;
    M.output_dt = 1e-300; /* 2e301 samples: must not reach an int cast */
    hw_walker w;
    assert_true(hw_walker_init(&w, &M, err, sizeof err) < 0);
    assert_non_null(strstr(err, "output_dt"));
    hwt_rmtree(dir);
}

/* The record grows past its first chunk (32768 samples): 3.5 s at 0.1 ms = 35001 samples, every
 * one at its output time (spacing 1e-4 s to rounding) and the last at the end. */
static void test_record_grows(void **state)
{
    (void)state;
    char err[1024] = "";
    assert_int_equal(hw_walker_model_load(&M, MODEL, NULL, err, sizeof err), 0);
    M.duration = 3.5;
    M.output_dt = 1e-4;
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_true(w.caprec < 35001); /* the first chunk does not hold the run */
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    assert_true(w.caprec >= w.nrec);
    assert_true(w.nrec >= 35000 && w.nrec <= 35002);
    for (int i = 1; i < w.nrec; i++)
        assert_true(fabs(w.rec[i].t - w.rec[i - 1].t - 1e-4) < 1e-9);
    assert_true(fabs(w.rec[w.nrec - 1].t - 3.5) < 1e-4);
    hw_walker_deinit(&w);
}

/* Out of memory while the record grows: in a child process whose address space is capped at its
 * size after hw_walker_init + 50 MB, a 10 s run at 0.1 ms (100 001 samples, ~124 MB) cannot grow
 * its 40 MB first chunk twice; the run must stop with HW_ERR_NOMEM and a message, not crash.
 * Skipped under AddressSanitizer (its shadow memory needs terabytes of address space). */
static void test_record_out_of_memory(void **state)
{
    (void)state;
#if defined(__SANITIZE_ADDRESS__)
    skip();
#else
    char err[1024] = "";
    assert_int_equal(hw_walker_model_load(&M, MODEL, NULL, err, sizeof err), 0);
    M.duration = 10.0;
    M.output_dt = 1e-4;
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        hw_walker w;
        if (hw_walker_init(&w, &M, err, sizeof err) != 0)
            _exit(10);
        long pages = 0;
        FILE *f = fopen("/proc/self/statm", "r");
        if (!f || fscanf(f, "%ld", &pages) != 1)
            _exit(11);
        fclose(f);
        struct rlimit rl;
        rl.rlim_cur = rl.rlim_max = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (50u << 20);
        if (setrlimit(RLIMIT_AS, &rl) != 0)
            _exit(12);
        int rc = hw_walker_run(&w);
        int ok = rc == HW_ERR_NOMEM && w.rec_oom && strstr(w.message, "out of memory") &&
                 w.nrec == w.caprec && w.nrec >= 32768 && w.nrec < 100001;
        fprintf(stderr, "child: rc %d, %d samples recorded: %s\n", rc, w.nrec, w.message);
        _exit(ok ? 0 : 13);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
#endif
}

/* ---- inputs checked before the run ----------------------------------------------------------- */

static void test_ref_and_out_checked_before_the_run(void **state)
{
    (void)state;
    char dir[256], out[512], ref[512], file[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_ref"), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    /* missing reference: exit 1 naming it, nothing simulated (no summary printed), no folder */
    assert_int_equal(run_cli("simulate --quiet --ref %s/missing.csv --out %s", dir, out), 1);
    assert_non_null(strstr(OUT, "missing.csv"));
    assert_null(strstr(OUT, "outcome:"));
    assert_false(exists(out));
    /* reference with a NaN (line 12, column 3) */
    char *text = hwt_read_file("data/reference/winter1991_normal.csv", NULL);
    assert_non_null(text);
    char *row = strstr(text, "\n2,");
    assert_non_null(row);
    char *c = strchr(row + 3, ',');
    assert_non_null(c);
    memcpy(row + 3, "nan", 3); /* "18.92" -> "nan2" ... keep the row's column count */
    memmove(row + 6, c, strlen(c) + 1);
    snprintf(ref, sizeof ref, "%s/nan.csv", dir);
    assert_int_equal(hwt_write_file(ref, text), 0);
    free(text);
    assert_int_equal(run_cli("simulate --quiet --ref %s --out %s", ref, out), 1);
    assert_non_null(strstr(OUT, "nan.csv:12: column 2"));
    assert_null(strstr(OUT, "outcome:"));
    assert_false(exists(out));
    /* --out below a regular file cannot be created */
    snprintf(file, sizeof file, "%s/plain", dir);
    assert_int_equal(hwt_write_file(file, "x\n"), 0);
    assert_int_equal(run_cli("simulate --quiet --out %s/sub", file), 1);
    assert_non_null(strstr(OUT, "--out"));
    assert_non_null(strstr(OUT, "plain/sub"));
    assert_null(strstr(OUT, "outcome:"));
    hwt_rmtree(dir);
}

/* Degree data labelled angle=rad: rejected at the first angle beyond 2*pi, with file:line:column. */
static void test_reference_in_degrees_labelled_rad(void **state)
{
    (void)state;
    char dir[256], ref[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_rad"), 0);
    char *text = hwt_read_file("data/reference/winter1991_normal.csv", NULL);
    assert_non_null(text);
    char *u = strstr(text, "angle=deg");
    assert_non_null(u);
    memcpy(u + 6, "rad", 3);
    snprintf(ref, sizeof ref, "%s/rad.csv", dir);
    assert_int_equal(hwt_write_file(ref, text), 0);
    free(text);
    assert_int_equal(run_cli("simulate --quiet --ref %s", ref), 1);
    assert_non_null(strstr(OUT, "rad.csv:11: column 2 (hip_angle)"));
    assert_non_null(strstr(OUT, "degree"));
    hwt_rmtree(dir);
}

/* ---- unknown sections ------------------------------------------------------------------------ */

/* gh2010.yaml copied with absolute includes, `extra` appended. */
static void write_model(const char *path, const char *extra, const char *inc_extra)
{
    char *text = hwt_read_file(MODEL, NULL);
    assert_non_null(text);
    char cwd[PATH_MAX];
    assert_non_null(realpath("data/models", cwd));
    const char *inc = "include: [skeleton7.yaml, gh2010_muscles.yaml]";
    char *at = strstr(text, inc);
    assert_non_null(at);
    size_t len = strlen(text) + 4 * PATH_MAX + strlen(extra) + 64;
    char *o = malloc(len);
    assert_non_null(o);
    snprintf(o, len, "%.*sinclude: [%s/skeleton7.yaml, %s/gh2010_muscles.yaml%s%s]%s%s",
             (int)(at - text), text, cwd, cwd, inc_extra ? ", " : "", inc_extra ? inc_extra : "",
             at + strlen(inc), extra);
    assert_int_equal(hwt_write_file(path, o), 0);
    free(o);
    free(text);
}

static int count_lines(const char *path)
{
    int lines = 0;
    assert_true(hwt_count_in_file(path, "\n", &lines) >= 0);
    return lines;
}

static void test_unknown_sections(void **state)
{
    (void)state;
    char dir[256], model[512], inc[512], sk[512], expect[640];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_sec"), 0);
    snprintf(model, sizeof model, "%s/typo.yaml", dir);
    write_model(model, "muscels:\n  - {}\n", NULL);
    int line = count_lines(model) - 1; /* the appended key's line */
    assert_int_equal(run_cli("simulate --quiet --model %s", model), 1);
    snprintf(expect, sizeof expect, "typo.yaml:%d: unknown section 'muscels' (expected one of: ",
             line);
    if (!strstr(OUT, expect))
        fprintf(stderr, "expected '%s' in:\n%s\n", expect, OUT);
    assert_non_null(strstr(OUT, expect));
    assert_non_null(strstr(OUT, "muscles"));
    assert_null(strstr(OUT, "outcome:"));
    /* in an include */
    snprintf(inc, sizeof inc, "%s/inc.yaml", dir);
    assert_int_equal(hwt_write_file(inc, "# an include\nstate_machine: []\n"), 0);
    write_model(model, "", inc);
    assert_int_equal(run_cli("simulate --quiet --model %s", model), 1);
    assert_non_null(strstr(OUT, "inc.yaml:2: unknown section 'state_machine'"));
    /* passive on a skeleton file */
    char *text = hwt_read_file("data/models/skeleton7.yaml", NULL);
    assert_non_null(text);
    size_t tl = strlen(text);
    char *t2 = malloc(tl + 32);
    assert_non_null(t2);
    snprintf(t2, tl + 32, "%s%sbodis: []\n", text, tl && text[tl - 1] != '\n' ? "\n" : "");
    snprintf(sk, sizeof sk, "%s/sk.yaml", dir);
    assert_int_equal(hwt_write_file(sk, t2), 0);
    free(t2);
    free(text);
    assert_int_equal(run_cli("passive --model %s --duration 0.05 --out %s/p", sk, dir), 1);
    snprintf(expect, sizeof expect, "sk.yaml:%d: unknown section 'bodis'", count_lines(sk));
    assert_non_null(strstr(OUT, expect));
    hwt_rmtree(dir);
}

/* `achilles:` is a section the walker knows (Achilles junctions, read with the clutches), not a
 * misspelling: the sections check must let it through to the clutch loader, whose message names
 * the file (here: the GH2010 joint-limit shortcut beside it needs the map form). */
static void test_achilles_section_refused_by_name(void **state)
{
    (void)state;
    char dir[256], model[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_ach"), 0);
    snprintf(model, sizeof model, "%s/ach.yaml", dir);
    write_model(model, "achilles:\n  - {name: a}\n", NULL);
    assert_true(hw_walker_model_load(&M, model, NULL, err, sizeof err) < 0);
    fprintf(stderr, "%s\n", err);
    assert_null(strstr(err, "unknown section"));
    assert_non_null(strstr(err, "ach.yaml:"));
    hwt_rmtree(dir);
}

/* ---- outcomes -------------------------------------------------------------------------------- */

static void params_file(char *path, size_t n, const char *dir, const char *name, const char *text)
{
    snprintf(path, n, "%s/%s", dir, name);
    assert_int_equal(hwt_write_file(path, text), 0);
}

/* A step budget the run cannot meet: "integrator failure" naming max_steps; via the CLI the run's
 * summary.json is written with that outcome and the exit status is 0 (the run was simulated). */
static void test_outcome_solver_failure(void **state)
{
    (void)state;
    char dir[256], p[512], sum[600], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_solver"), 0);
    params_file(p, sizeof p, dir, "steps.yaml", "set:\n  integrator.max_steps: 200\n");
    assert_int_equal(hw_walker_model_load(&M, MODEL, p, err, sizeof err), 0);
    assert_int_equal(M.cfg.max_steps, 200);
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_SOLVER);
    assert_non_null(strstr(w.message, "integrator failure"));
    assert_non_null(strstr(w.message, "max_steps"));
    assert_true(w.t_end > 0.0 && w.t_end < 1.0);
    hw_walker_deinit(&w);
    assert_int_equal(run_cli("simulate --quiet --params %s --out %s/o", p, dir), 0);
    snprintf(sum, sizeof sum, "%s/o/summary.json", dir);
    assert_int_equal(hwt_count_in_file(sum, "\"integrator failure\"", NULL), 1);
    hwt_rmtree(dir);
}

/* A vanishing activation time constant (1e-300 s: ȧ = (S − a)/τ overflows) makes the derivatives
 * non-finite at once; CVODE gives up on the repeated RHS failures: outcome "non-finite state". */
static void test_outcome_nonfinite(void **state)
{
    (void)state;
    char dir[256], p[512], sum[600], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_nan"), 0);
    params_file(p, sizeof p, dir, "tau.yaml", "set:\n  muscles.list.SOL_l.tau: 1e-300\n");
    assert_int_equal(hw_walker_model_load(&M, MODEL, p, err, sizeof err), 0);
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    if (w.outcome != HW_WALKER_NONFINITE)
        fprintf(stderr, "outcome %s: %s\n", hw_walker_outcome_name(w.outcome), w.message);
    assert_int_equal(w.outcome, HW_WALKER_NONFINITE);
    assert_non_null(strstr(w.message, "non-finite"));
    assert_true(w.t_nonfinite >= 0.0 && w.t_nonfinite < 1e-3);
    hw_walker_deinit(&w);
    assert_int_equal(run_cli("simulate --quiet --params %s --out %s/o", p, dir), 0);
    snprintf(sum, sizeof sum, "%s/o/summary.json", dir);
    assert_int_equal(hwt_count_in_file(sum, "\"non-finite state\"", NULL), 1);
    hwt_rmtree(dir);
}

/* Starting 5 m below the ground is a fall at t = 0: summary.json says so, no figures, exit 0. */
static void test_fall_at_t0_writes_summary(void **state)
{
    (void)state;
    char dir[256], p[512], sum[600];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_fall"), 0);
    params_file(p, sizeof p, dir, "low.yaml", "set:\n  initial.q.y: -5\n");
    int rc = run_cli("simulate --params %s --out %s/o", p, dir);
    if (rc != 0)
        fprintf(stderr, "%s\n", OUT);
    assert_int_equal(rc, 0);
    assert_non_null(strstr(OUT, "no figures"));
    snprintf(sum, sizeof sum, "%s/o/summary.json", dir);
    assert_int_equal(hwt_count_in_file(sum, "\"fell\"", NULL), 1);
    hwt_rmtree(dir);
}

/* ---- clutches -------------------------------------------------------------------------------- */

/* test/data/clutch_walker.yaml: GH2010 with a knee clutch per leg, engaged on entering stance.
 * Over 2 s: the right leg touches down (0.17 s) and the left again (0.90 s), so both clutches
 * engage; each stores energy (stance flexion stretches it) and releases itself at zero stretch —
 * the root's location error is CVODE's root tolerance (~1e-14 s here) times the knee rate (a few
 * rad/s), so |s| < 1e-9 rad leaves a wide margin, while a release at a wrong time (e.g. on the
 * next sample) would leave |s| ~ 1e-3 rad.  No energy is discarded (no forced release).  The left
 * leg starts in stance, so its clutch engages at t = 0 (the initial state's entry action, with
 * zero stretch); the run departs from GH2010's as the clutch acts. */
static void test_clutch_engage_store_release(void **state)
{
    (void)state;
    char err[1024] = "";
    int st = hw_walker_model_load(&M, "test/data/clutch_walker.yaml", NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(M.secs.n, 2);
    assert_true(M.secs.ns > 0); /* the joint limits are still there */
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    double t_first = 1e9;
    for (int i = 0; i < 2; i++) {
        const hw_sec_state *s = &w.sec[i];
        fprintf(stderr, "%s: engaged %d x (last %.4f s), released %d x (last %.4f s, s = %.3g), "
                        "E_max %.4f J, lost %.3g J\n",
                M.secs.sec[i].name, s->n_engage, s->t_engage, s->n_release, s->t_release,
                w.sec_s_release[i], w.sec_e_max[i], s->lost);
        assert_true(s->n_engage >= 1);
        assert_true(s->n_release >= 1);
        assert_true(fabs(w.sec_s_release[i]) < 1e-9);
        assert_true(w.sec_e_max[i] > 1e-3); /* > 1 mJ: 40 N*m/rad at a few degrees */
        assert_true(s->lost == 0.0);
    }
    /* first engagement: the first entry into stance after t = 0 (the log of transitions) */
    int st_stance = hw_ctrl_state_index(&M.ctrl, 0, "stance");
    for (int k = 0; k < w.cd.nlog && t_first > 1e8; k++)
        if (w.cd.log[k].machine == 0 && w.cd.log[k].to == st_stance)
            t_first = w.cd.log[k].t;
    fprintf(stderr, "first stance entry %.4f s\n", t_first);
    assert_true(t_first > 0.05 && t_first < 1.0);
    /* the moment record includes the clutch torque: compare with GH2010 itself */
    static hw_walker_model G;
    assert_int_equal(hw_walker_model_load(&G, MODEL, NULL, err, sizeof err), 0);
    G.duration = M.duration;
    hw_walker g;
    assert_int_equal(hw_walker_init(&g, &G, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&g), 0);
    double before = 0.0, after = 0.0;
    int n = w.nrec < g.nrec ? w.nrec : g.nrec;
    for (int k = 0; k < n; k++) {
        double d = fabs(w.rec[k].q[1] - g.rec[k].q[1]);
        if (w.rec[k].t < t_first)
            before = d > before ? d : before;
        else
            after = d > after ? d : after;
    }
    fprintf(stderr, "first engagement %.4f s; hip height difference before %.3g m, after %.3g m\n",
            t_first, before, after);
    (void)before;
    assert_true(after > 1e-4); /* the clutch acts */
    /* the initial state's entry action: the left clutch is engaged from t = 0 */
    M.duration = 0.001;
    hw_walker w0;
    assert_int_equal(hw_walker_init(&w0, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w0), 0);
    assert_int_equal(w0.sec[0].engaged, 1);
    assert_true(w0.sec[0].t_engage == 0.0);
    assert_int_equal(w0.sec[1].engaged, 0);
    hw_walker_deinit(&w0);
    hw_walker_deinit(&g);
    hw_walker_deinit(&w);
}

/* test/data/clutch_walker.yaml written to path with absolute includes and the entry action text
 * `from` replaced by `to`. */
static void write_clutch_variant(const char *path, const char *from, const char *to)
{
    assert_int_equal(hwt_write_model_variant("test/data/clutch_walker.yaml", path, from, to), 0);
}

static void test_clutch_unknown_name(void **state)
{
    (void)state;
    char dir[256], model[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_clutch"), 0);
    snprintf(model, sizeof model, "%s/bad_clutch.yaml", dir);
    write_clutch_variant(model, "engage: knee_clutch_$leg", "engage: knee_clitch_$leg");
    assert_true(hw_walker_model_load(&M, model, NULL, err, sizeof err) < 0);
    assert_non_null(strstr(err, "bad_clutch.yaml"));
    assert_non_null(strstr(err, "knee_clitch_l"));
    assert_non_null(strstr(err, "secs"));
    hwt_rmtree(dir);
}

/* Forced release: engaged on entering double support (the trailing knee then flexes for push-off,
 * stretching the clutch) and disengaged on entering swing, while still stretched.  Every engagement
 * ends in a release, and the energy still stored at the forced release is counted as lost (> 0). */
static void test_clutch_forced_release(void **state)
{
    (void)state;
    char dir[256], model[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "robust_force"), 0);
    snprintf(model, sizeof model, "%s/forced.yaml", dir);
    write_clutch_variant(model, "{state: stance, engage: knee_clutch_$leg}",
                         "{state: ds, engage: knee_clutch_$leg}\n"
                         "      - {state: swing, disengage: knee_clutch_$leg}");
    int st = hw_walker_model_load(&M, model, NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    int forced = 0;
    for (int i = 0; i < 2; i++) {
        const hw_sec_state *s = &w.sec[i];
        fprintf(stderr, "%s: engaged %d x, released %d x (engaged now %d), lost %.4g J, E_max %.4g J\n",
                M.secs.sec[i].name, s->n_engage, s->n_release, s->engaged, s->lost, w.sec_e_max[i]);
        assert_int_equal(s->n_engage, s->n_release + s->engaged);
        forced += s->lost > 0.0;
    }
    assert_true(forced >= 1);
    hw_walker_deinit(&w);
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_and_usage_of_every_subcommand),
        cmocka_unit_test(test_duration_range_cli),
        cmocka_unit_test(test_duration_range_params_and_library),
        cmocka_unit_test(test_record_grows),
        cmocka_unit_test(test_record_out_of_memory),
        cmocka_unit_test(test_ref_and_out_checked_before_the_run),
        cmocka_unit_test(test_reference_in_degrees_labelled_rad),
        cmocka_unit_test(test_unknown_sections),
        cmocka_unit_test(test_achilles_section_refused_by_name),
        cmocka_unit_test(test_outcome_solver_failure),
        cmocka_unit_test(test_outcome_nonfinite),
        cmocka_unit_test(test_fall_at_t0_writes_summary),
        cmocka_unit_test(test_clutch_engage_store_release),
        cmocka_unit_test(test_clutch_unknown_name),
        cmocka_unit_test(test_clutch_forced_release),
    };
    return cmocka_run_group_tests_name("robust", tests, NULL, NULL);
}
