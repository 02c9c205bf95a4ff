/* model/walker: the assembled GH2010 walker end to end.
 *  - a standing model without reflexes (every stimulation at the floor) collapses, the same way twice;
 *  - the delay scheme (history, step capped at the shortest delay) against a run with a 4x finer cap;
 *  - GH2010 (data/models/gh2010.yaml: published gains) walks 20 s at 1.1-1.5 m/s, every stride through
 *    swing -> stance -> ds -> swing, joint-angle R vs Winter > 0.8, a double-humped vertical GRF,
 *    and its summary hashes to a pinned value (determinism);
 *  - a rerun of one walker (after a parameter change, after an out-of-memory run) equals a fresh one;
 *  - summary.json reports the JSON writer's status;
 *  - bad inputs: missing file, unknown parameter. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/hw.h"
#include "gait/gait.h"
#include "model/walker.h"
#include "report/walker_out.h"
#include "test/util.h"

static const char *MODEL = "data/models/gh2010.yaml";
static const char *WALK = NULL; /* the model file itself walks */
static const char *REF = "data/reference/winter1991_normal.csv";

#define MAX_Y_TEST (2 * HW_MAX_Q + 2 * HW_MAX_MUSCLES + 2)
static hw_walker_model M; /* large: static storage, set up per test */

static void load(const char *params)
{
    char err[1024] = "";
    int st = hw_walker_model_load(&M, MODEL, params, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
}

static void run(hw_walker *w)
{
    char err[512] = "";
    int st = hw_walker_init(w, &M, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(hw_walker_run(w), 0);
}

/* No reflexes: all muscles at the stimulation floor (0.01).  Standing straight on both feet, the
 * body cannot hold itself: it must fall (hip below 0.7 m) within 3 s, and twice identically. */
static void test_standing_zero_stimulation_collapses(void **state)
{
    (void)state;
    double t_fall[2], x_end[2];
    for (int r = 0; r < 2; r++) {
        load(NULL);
        M.ctrl.nterms = 0;
        M.duration = 3.0;
        for (int i = 2; i < M.skel.nq; i++)
            M.skel.q0[i] = 0.0;
        for (int i = 0; i < M.skel.nq; i++)
            M.skel.qd0[i] = 0.0;
        M.skel.q0[1] = 1.0 - 0.002; /* both feet flat, 2 mm into the ground */
        M.ctrl.machine[0].initial[1] = M.ctrl.machine[0].initial[0];
        hw_walker w;
        run(&w);
        assert_int_equal(w.outcome, HW_WALKER_FELL);
        t_fall[r] = w.t_end;
        x_end[r] = hw_walker_state(&w)[w.off_q + 1];
        hw_walker_deinit(&w);
    }
    /* a free fall of the hip by 0.3 m takes 0.25 s: a collapse resisted by passive muscle and limits
     * takes longer, but well under the 3 s run */
    assert_true(t_fall[0] > 0.25 && t_fall[0] < 3.0);
    assert_true(t_fall[0] == t_fall[1]);
    assert_true(x_end[0] == x_end[1]);
}

/* The delay scheme against a 4x finer step cap (1.25 ms instead of the 5 ms shortest delay), 3 s of
 * walking: the hip travel agrees to 1 mm.  Both runs are integration-error limited (rtol 1e-6; the
 * cap rarely binds), and bench_walk's tolerance study puts that error near 1e-5 relative (3e-5 m
 * here), so 1 mm leaves margin while a delay-scheme error (a step across t - delay) would show as
 * centimetres. */
static void test_delay_step_cap_vs_finer(void **state)
{
    (void)state;
    double x[2];
    for (int r = 0; r < 2; r++) {
        load(WALK);
        M.duration = 3.0;
        /* Both runs at 10x tighter tolerances: at the default ones this model's own integration
         * error in the hip travel at 3 s is 0.4-1.3 mm (vs rtol 1e-8: rtol 1e-6 runs with and
         * without the cap land 1.3 mm apart, the same run with or without a handful of CVODE
         * restarts 0.2-2.3 mm apart; walker-speed.md), so the 1 mm bound would test integration
         * noise, not the delay scheme.  At 10x tighter both agree with rtol 1e-8 to < 0.1 mm. */
        M.cfg.rtol *= 0.1;
        M.cfg.atol *= 0.1;
        M.atol_q *= 0.1;
        M.atol_qd *= 0.1;
        M.atol_a *= 0.1;
        M.atol_lce *= 0.1;
        M.atol_energy *= 0.1;
        if (r == 1)
            M.cfg.max_step = 0.00125;
        hw_walker w;
        run(&w);
        assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
        x[r] = hw_walker_state(&w)[w.off_q];
        hw_walker_deinit(&w);
    }
    fprintf(stderr, "hip travel at 3 s: %.5f m (cap 5 ms) vs %.5f m (cap 1.25 ms)\n", x[0], x[1]);
    assert_true(fabs(x[0] - x[1]) < 1e-3);
}

static void test_gh2010_walks_20s(void **state)
{
    (void)state;
    load(WALK);
    assert_true(M.duration == 20.0);
    hw_walker w;
    run(&w);
    static hw_gait_summary g;
    char err[512] = "";
    assert_int_equal(hw_gait_summarise(&w, REF, &g, err, sizeof err), 0);
    hw_walker_print_summary(stderr, &w, &g);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    assert_true(g.speed >= 1.1 && g.speed <= 1.5);
    assert_true(g.strides >= 10);
    assert_int_equal(g.sequence_ok, g.strides);
    assert_true(g.R_angle_mean > 0.8);
    /* double hump: both peaks at least 0.2 BW above the mid-stance valley */
    assert_true(g.grf_peak1 > g.grf_valley + 0.2 && g.grf_peak2 > g.grf_valley + 0.2);
    /* human-like stride (Winter 1991 normal cadence: 1.14 s at 1.33 m/s; GH2010 reports ~1.1-1.2 s):
     * the misread stance trunk PD (gated positive, on in double support) gave 0.94 s strides at
     * 128 steps/min and passes every other check above, so this bound is what catches it */
    assert_true(g.stride_time > 1.0 && g.stride_time < 1.35);
    /* determinism: a hash of the measures (not of wall-clock numbers); pinned after the stance trunk
     * PD correction (published law: no positive gate, stance only) — re-pin only after checking the
     * run still walks with the expected events */
    char buf[1024];
    snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g %d %d %.9g %.9g %.9g %.9g %.9g %ld %ld",
             g.time, g.distance, g.speed, g.step_length, g.steps, g.strides, g.R_angle_mean,
             g.R_moment_mean, g.grf_peak1, g.grf_peak2, g.cot_metab, w.stats.steps, w.stats.events);
    /* FNV-1a from 1469598103934665603 (not FNV's offset basis: the pin was taken with it) */
    uint64_t h = hw_fnv1a(UINT64_C(1469598103934665603), buf, strlen(buf));
    fprintf(stderr, "summary: %s\nhash: %016llx\n", buf, (unsigned long long)h);
    /* HILLWALK_GH2010_HASH (hex) may replace the pin (e.g. checking a re-pin elsewhere) but cannot
     * switch the check off: 0 or a value that is not a whole hex number fails the test */
    const char *pin = getenv("HILLWALK_GH2010_HASH");
    /* The pin: the published GH2010 walk (init files' values and initial state) at the default
     * tolerances — 20 s, 35 steps, 17/17 strides with the expected sequence, 1.3608 m/s.  Re-pin
     * only after checking that; the commit that re-pins says what changed and by how much. */
    unsigned long long expect = 0xbbefd350ceb7d6f4ull;
    if (pin) {
        char *end = NULL;
        expect = strtoull(pin, &end, 16);
        if (end == pin || *end != '\0' || expect == 0)
            fail_msg("HILLWALK_GH2010_HASH='%s': expected a nonzero hex hash", pin);
    }
    assert_true(h == expect);
    hw_walker_deinit(&w);
}

/* Per-run reset (final-review finding 4).  (a) A second hw_walker_run of one walker after a muscle
 * parameter changed must give bit for bit what a fresh walker with that parameter gives.  The
 * muscle cache is keyed on its inputs (l_MTU, S, a, l_CE), not on the parameters, so the test makes
 * the second run start where the first ended: the standing model without reflexes (every S at the
 * floor), restarted from the first run's end state, whose muscles the first run's last record
 * evaluated with the old Fmax.  Without the reset the second run's first RHS reuses those Hill
 * outputs.  (b) A run after an out-of-memory run must run (rec_oom cleared; record() sets it).
 * Bitwise equality is the right check: both runs evaluate the same expressions in the same order. */
static void test_rerun_resets_per_run_state(void **state)
{
    (void)state;
    load(NULL);
    M.ctrl.nterms = 0; /* every stimulation at the floor: S is the same at every t */
    M.stance_foot_at_rest = 0;
    M.duration = 0.2; /* before the collapse (> 0.25 s, test above) */
    const int mi = hw_muscle_index(&M.mus, "SOL_l");
    assert_true(mi >= 0);
    hw_walker w;
    run(&w); /* first run at the original Fmax */
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    const double *y = hw_walker_state(&w);
    for (int i = 0; i < w.nq; i++) {
        M.skel.q0[i] = y[w.off_q + i];
        M.skel.qd0[i] = y[w.off_qd + i];
    }
    for (int i = 0; i < w.nm; i++) {
        M.a0[i] = y[w.off_a + i];
        M.lce0[i] = y[w.off_l + i];
    }
    M.mus.m[mi].p.Fmax *= 1.5;
    assert_int_equal(hw_hill_finalize(&M.mus.m[mi].p, NULL, 0), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    double y_again[MAX_Y_TEST];
    const size_t ny = (size_t)w.ny;
    assert_true(ny <= MAX_Y_TEST);
    memcpy(y_again, hw_walker_state(&w), sizeof(double) * ny);
    const long steps_again = w.stats.steps, rhs_again = w.rhs_calls;
    const hw_walker_outcome out_again = w.outcome; /* a fall is fine: the same one in all runs */
    /* an out-of-memory run leaves rec_oom set; the next run must not return HW_ERR_NOMEM at once */
    w.rec_oom = 1;
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.rec_oom, 0);
    assert_int_equal(w.outcome, out_again);
    assert_int_equal(w.stats.steps, steps_again);
    hw_walker_deinit(&w);

    hw_walker fresh; /* M: the changed Fmax and the restart state */
    run(&fresh);
    assert_int_equal(fresh.outcome, out_again);
    assert_int_equal(fresh.stats.steps, steps_again);
    assert_int_equal(fresh.rhs_calls, rhs_again); /* counters are per run too */
    assert_memory_equal(hw_walker_state(&fresh), y_again, sizeof(double) * ny);
    hw_walker_deinit(&fresh);
}

/* Sign of every muscle's moment (our own-error check no. 1): at the GH2010 initial posture a pulling
 * force must produce the action of GH2010's table on the clinical angles: SOL, GAS plantarflex
 * (dorsiflexion down), TA dorsiflexes; VAS extends the knee (flexion down), GAS and HAM flex it;
 * GLU, HAM extend the hip (flexion down), HFL flexes it. */
static void test_muscle_moment_signs(void **state)
{
    (void)state;
    load(NULL);
    struct { const char *m, *joint; int sign; } exp[] = {
        {"SOL", "ankle", -1}, {"GAS", "ankle", -1}, {"TA", "ankle", +1}, {"VAS", "knee", -1},
        {"GAS", "knee", +1},  {"HAM", "knee", +1},  {"HAM", "hip", -1},  {"GLU", "hip", -1},
        {"HFL", "hip", +1},
    };
    for (int leg = 0; leg < 2; leg++)
        for (size_t k = 0; k < sizeof exp / sizeof exp[0]; k++) {
            char mn[32], jn[32];
            snprintf(mn, sizeof mn, "%s_%s", exp[k].m, leg ? "r" : "l");
            snprintf(jn, sizeof jn, "%s_%s", exp[k].joint, leg ? "r" : "l");
            int mi = hw_muscle_index(&M.mus, mn), qi = hw_skeleton_q_index(&M.skel, jn);
            assert_true(mi >= 0 && qi >= 3);
            double Q[HW_MAX_Q] = {0};
            hw_geom_add_torques(&M.mus.m[mi].g, M.skel.q0, 100.0, Q);
            /* generalised force on q → on the clinical angle: times joint_sign */
            double tau_clin = Q[qi] * M.skel.body[qi - 2].joint_sign;
            if (!(tau_clin * exp[k].sign > 0))
                fprintf(stderr, "%s on %s: clinical torque %g\n", mn, jn, tau_clin);
            assert_true(tau_clin * exp[k].sign > 0);
        }
}

/* Parameter files reach every kind of entry they name (all leg copies of a named term). */
static void test_params_apply(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "walker_params"), 0); /* no fixed paths */
    snprintf(path, sizeof path, "%s/good_params.yaml", dir);
    assert_int_equal(hwt_write_file(path, "set:\n  controllers.terms.sol_kf.kp: 1.5\n"
                                          "  muscles.list.VAS_l.Fmax: 5000\n"
                                          "  initial.q.theta: -0.2\n  initial.qd.x: 1.1\n"
                                          "  run.duration: 7\n  integrator.rtol: 1e-5\n"),
                     0);
    char err[1024] = "";
    int st = hw_walker_model_load(&M, MODEL, path, err, sizeof err);
    hwt_rmtree(dir);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    int hits = 0;
    for (int i = 0; i < M.ctrl.nterms; i++)
        if (strcmp(M.ctrl.term[i].name, "sol_kf") == 0) {
            assert_true(M.ctrl.term[i].kp == 1.5);
            hits++;
        }
    assert_int_equal(hits, 2); /* both legs */
    assert_true(M.mus.m[hw_muscle_index(&M.mus, "VAS_l")].p.Fmax == 5000);
    assert_true(M.mus.m[hw_muscle_index(&M.mus, "VAS_r")].p.Fmax == 6000);
    assert_true(M.skel.q0[2] == -0.2 && M.skel.qd0[0] == 1.1);
    assert_true(M.duration == 7 && M.cfg.rtol == 1e-5);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    char err[1024] = "";
    assert_true(hw_walker_model_load(&M, "no/such/model.yaml", NULL, err, sizeof err) < 0);
    assert_non_null(strstr(err, "no/such/model.yaml"));
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "walker_bad"), 0);
    snprintf(path, sizeof path, "%s/bad_params.yaml", dir);
    assert_int_equal(hwt_write_file(path, "set:\n  controllers.terms.no_such_term.kp: 1\n"), 0);
    err[0] = '\0';
    assert_true(hw_walker_model_load(&M, MODEL, path, err, sizeof err) < 0);
    hwt_rmtree(dir);
    assert_non_null(strstr(err, "bad_params.yaml:2"));
    assert_non_null(strstr(err, "no_such_term.kp"));
}

/* integrator: static_elim selects the KLU path's static-pivot elimination (1, the default) or KLU on
 * the whole Newton matrix (0); anything else is an error naming the file and line.  Both solve the
 * same Newton systems, so 1 s of walking agrees to the integration error: the hip travel to 1e-4 m
 * (the default tolerances' error is ~1e-5 relative, i.e. ~1e-5 m on ~1.3 m; rounding differences
 * between the two factorisations grow no faster than that error over 1 s, ~30 events). */
static void test_static_elim_option(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "walker_elim"), 0);
    snprintf(path, sizeof path, "%s/bad.yaml", dir);
    assert_int_equal(hwt_write_model_variant(MODEL, path, "integrator: {", "integrator: {static_elim: 2, "), 0);
    assert_true(hw_walker_model_load(&M, path, NULL, err, sizeof err) < 0);
    fprintf(stderr, "%s\n", err);
    assert_non_null(strstr(err, "bad.yaml:"));
    assert_non_null(strstr(err, "integrator.static_elim: expected 1"));
    snprintf(path, sizeof path, "%s/plain.yaml", dir);
    assert_int_equal(hwt_write_model_variant(MODEL, path, "integrator: {", "integrator: {static_elim: 0, "), 0);
    double x[2];
    for (int k = 0; k < 2; k++) {
        int st = hw_walker_model_load(&M, k == 0 ? path : MODEL, NULL, err, sizeof err);
        if (st)
            fprintf(stderr, "%s\n", err);
        assert_int_equal(st, 0);
        assert_int_equal(M.cfg.static_elim, k);
        M.duration = 1.0;
        hw_walker w;
        run(&w);
        assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
        x[k] = hw_walker_state(&w)[w.off_q];
        hw_walker_deinit(&w);
    }
    hwt_rmtree(dir);
    fprintf(stderr, "hip travel after 1 s: %.9f m (KLU alone) vs %.9f m (elimination)\n", x[0], x[1]);
    assert_true(fabs(x[0] - x[1]) < 1e-4);
}

/* hw_walker_write_summary_json reports the JSON writer's status (final-review finding 5; it was
 * void and dropped it): a stream that cannot be written (opened read-only: every write sets its
 * error flag) gives HW_ERR_IO; a writable one 0.  No run needed: the summary reads only fields. */
static void test_summary_json_reports_write_errors(void **state)
{
    (void)state;
    load(NULL);
    static hw_walker w;
    static hw_gait_summary g;
    memset(&w, 0, sizeof w);
    memset(&g, 0, sizeof g);
    w.m = &M;
    FILE *f = fopen("/dev/null", "r");
    assert_non_null(f);
    assert_int_equal(hw_walker_write_summary_json(f, MODEL, NULL, &w, &g), HW_ERR_IO);
    fclose(f);
    f = fopen("/dev/null", "w");
    assert_non_null(f);
    assert_int_equal(hw_walker_write_summary_json(f, MODEL, NULL, &w, &g), 0);
    fclose(f);
}

/* The CLI: a short run writes summary.json and the CSVs; usage errors exit 2, bad files 1. */
static int sh(const char *args)
{
    char out[256];
    return hwt_run(args, out, sizeof out); /* output not needed: the exit status is checked */
}

static void test_cli_simulate(void **state)
{
    (void)state;
    char dir[256], args[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "walker_cli"), 0); /* no fixed paths */
    snprintf(args, sizeof args, "simulate --duration 0.3 --quiet --out %s", dir);
    assert_int_equal(sh(args), 0);
    const char *files[] = {"summary.json", "gait_cycle.csv", "timeseries.csv", "events.csv"};
    for (int i = 0; i < 4; i++) {
        char p[512];
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        FILE *f = fopen(p, "r");
        assert_non_null(f);
        fclose(f);
    }
    char p[512];
    snprintf(p, sizeof p, "%s/summary.json", dir);
    FILE *f = fopen(p, "r");
    assert_non_null(f);
    char buf[8192];
    size_t got = fread(buf, 1, sizeof buf - 1, f);
    buf[got] = '\0';
    fclose(f);
    assert_non_null(strstr(buf, "\"outcome\": \"completed\""));
    assert_non_null(strstr(buf, "\"real_time_factor\""));
    assert_int_equal(sh("simulate --solver foo"), 2);
    assert_int_equal(sh("simulate --duration -1"), 2);
    assert_int_equal(sh("simulate --bogus"), 2);
    assert_int_equal(sh("simulate --model no/such.yaml"), 1);
    hwt_rmtree(dir);
}

/* hw_walker_rec_index against a linear search for the last sample at or before t, on a record
 * with a repeated time: before the first sample (0), on and between samples, past the last, and
 * an empty record (-1). */
static void test_rec_index(void **state)
{
    (void)state;
    static hw_walker_sample rec[6];
    const double times[6] = {0.0, 0.001, 0.002, 0.002, 0.003, 0.004};
    for (int i = 0; i < 6; i++)
        rec[i].t = times[i];
    hw_walker w;
    memset(&w, 0, sizeof w);
    w.rec = rec;
    assert_int_equal(hw_walker_rec_index(&w, 0.0), -1);
    for (w.nrec = 1; w.nrec <= 6; w.nrec++)
        for (double t = -0.001; t <= 0.0051; t += 0.00025) {
            int want = 0;
            for (int i = 0; i < w.nrec; i++)
                if (rec[i].t <= t)
                    want = i;
            if (hw_walker_rec_index(&w, t) != want)
                fail_msg("%d samples, t %g: %d (expected %d)", w.nrec, t, hw_walker_rec_index(&w, t),
                         want);
        }
    w.nrec = 6;
    assert_int_equal(hw_walker_rec_index(&w, 0.002), 3); /* the last of the repeated time */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_static_elim_option),
        cmocka_unit_test(test_muscle_moment_signs),
        cmocka_unit_test(test_params_apply),
        cmocka_unit_test(test_summary_json_reports_write_errors),
        cmocka_unit_test(test_cli_simulate),
        cmocka_unit_test(test_standing_zero_stimulation_collapses),
        cmocka_unit_test(test_delay_step_cap_vs_finer),
        cmocka_unit_test(test_rerun_resets_per_run_state),
        cmocka_unit_test(test_gh2010_walks_20s),
        cmocka_unit_test(test_rec_index),
    };
    return cmocka_run_group_tests_name("walker", tests, NULL, NULL);
}
