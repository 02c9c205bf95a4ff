/* model/walker_params.c and the checks the model file shares with it:
 *  - a value set through a parameter file gives the walk that the same value edited into the model
 *    file gives, bit for bit (record and final state): a muscle length (l_opt, which v_max and the
 *    MTU reference length derive from), a reflex gain, a per-part tolerance, a reflex delay (the
 *    table of distinct delays is rebuilt) and the initial height (lowered by run.ground_sink);
 *    each value also changes the walk, so the comparison can fail; on the Chapter 3 walker a
 *    clutch stiffness and a ligament angle in degrees;
 *  - derived constants do not depend on the order of the entries (v_max then l_opt or l_opt then
 *    v_max) and a refused value leaves the model unchanged;
 *  - bad integrator and run values in a model file: "file:line: integrator.rtol: expected ...",
 *    simulate exits 1 with that message; bad parameter files: file:line naming the key, the
 *    nearest valid paths for an unknown one, keys that are not settable;
 *  - integrator.atol_lce_lopt gives each muscle's CE length CVODE's error weight
 *    1/(rtol·|l_CE| + atol_lce_lopt·l_opt), the muscle's own l_opt, and 0 leaves atol_lce. */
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
#include "model/walker.h"
#include "test/util.h"

static const char *MODEL = "data/models/gh2010.yaml";
static const double WALK_S = 1.5; /* s of GH2010 walking compared (every value changes it) */
static const char *ENDO = "data/models/endo2012_walker.yaml";
static const double ENDO_S = 0.8; /* s of the Chapter 3 walker (it falls at 1.12 s) */

static hw_walker_model A, B, BASE; /* large: static storage */
static char OUT[1 << 14];

static int load(hw_walker_model *m, const char *model, const char *params)
{
    char err[1024] = "";
    int st = hw_walker_model_load(m, model, params, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    return st;
}

/* FNV-1a of the record and of the final state of a WALK_S run of m. */
typedef struct walk_hash {
    uint64_t rec, end;
    int nrec;
} walk_hash;


static walk_hash walk(hw_walker_model *m, double duration)
{
    walk_hash h = {0, 0, 0};
    m->duration = duration;
    hw_walker w;
    char err[512] = "";
    int st = hw_walker_init(&w, m, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    h.rec = hw_fnv1a(HW_FNV1A_INIT, w.rec, (size_t)w.nrec * sizeof *w.rec);
    h.end = hw_fnv1a(HW_FNV1A_INIT, hw_walker_state(&w), (size_t)w.ny * sizeof(double));
    h.nrec = w.nrec;
    hw_walker_deinit(&w);
    return h;
}

/* hillwalk with printf-style arguments; output in OUT, returns the exit status. */
static int cli(const char *fmt, ...)
{
    char args[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return hwt_run(args, OUT, sizeof OUT);
}

static int copy_file(const char *src, const char *dst)
{
    char *t = hwt_read_file(src, NULL);
    int st = t ? hwt_write_file(dst, t) : -1;
    free(t);
    return st;
}

/* The model folder's three files in dir, with `from` replaced by `to` in `file` (one of them). */
static void model_copy(const char *dir, const char *file, const char *from, const char *to)
{
    static const char *const files[] = {"gh2010.yaml", "skeleton7.yaml", "gh2010_muscles.yaml"};
    for (int i = 0; i < 3; i++) {
        char src[512], dst[512];
        snprintf(src, sizeof src, "data/models/%s", files[i]);
        snprintf(dst, sizeof dst, "%s/%s", dir, files[i]);
        if (strcmp(files[i], file) == 0)
            assert_int_equal(hwt_write_model_variant(src, dst, from, to), 0);
        else
            assert_int_equal(copy_file(src, dst), 0);
    }
}

/* ---- a parameter file equals an edit of the model file --------------------------------------- */

typedef struct variant {
    const char *file, *from, *to; /* the edit of the model files */
    const char *param;            /* the same value as a parameter */
} variant;

static void test_params_equal_model_edits(void **state)
{
    (void)state;
    static const variant v[] = {
        {"gh2010_muscles.yaml", "      l_opt: 0.04\n", "      l_opt: 0.042\n",
         "muscles.list.SOL_l.l_opt: 0.042"},
        {"gh2010.yaml", "force: SOL_$leg, kp: 1.2,", "force: SOL_$leg, kp: 1.3,",
         "controllers.terms.sol_kf.kp: 1.3"},
        {"gh2010.yaml", "atol_qd: 1.0e-3", "atol_qd: 2.0e-3", "integrator.atol_qd: 2.0e-3"},
        {"gh2010.yaml", "kp: 1.2, delay: 0.020}", "kp: 1.2, delay: 0.015}",
         "controllers.terms.sol_kf.delay: 0.015"},
        {"skeleton7.yaml", "    y: 0.998097\n", "    y: 0.9985\n", "initial.q.y: 0.9985"},
        {"gh2010.yaml", "states: [stance], const: 0.08}", "states: [stance], const: 0.09}",
         "controllers.terms.vas_s0.const: 0.09"},
        {"gh2010.yaml", "states: [ds], const: 0.25}", "states: [ds], const: 0.25, gain: 1.2}",
         "controllers.terms.ds_hfl.gain: 1.2"},
    };
    assert_int_equal(load(&BASE, MODEL, NULL), 0);
    const walk_hash h0 = walk(&BASE, WALK_S);
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        char dir[256], model[512], params[512], text[256];
        assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_edit"), 0);
        model_copy(dir, v[i].file, v[i].from, v[i].to);
        snprintf(model, sizeof model, "%s/gh2010.yaml", dir);
        snprintf(params, sizeof params, "%s/p.yaml", dir);
        snprintf(text, sizeof text, "set:\n  %s\n", v[i].param);
        assert_int_equal(hwt_write_file(params, text), 0);
        assert_int_equal(load(&A, model, NULL), 0);
        assert_int_equal(load(&B, MODEL, params), 0);
        hwt_rmtree(dir);
        const walk_hash ha = walk(&A, WALK_S), hb = walk(&B, WALK_S);
        if (ha.rec != hb.rec || ha.end != hb.end)
            fprintf(stderr, "%s: edited %016llx %016llx, parameter %016llx %016llx\n", v[i].param,
                    (unsigned long long)ha.rec, (unsigned long long)ha.end,
                    (unsigned long long)hb.rec, (unsigned long long)hb.end);
        assert_int_equal(ha.nrec, hb.nrec);
        assert_true(ha.rec == hb.rec);
        assert_true(ha.end == hb.end);
        if (ha.rec == h0.rec)
            fprintf(stderr, "%s: the walk did not change\n", v[i].param);
        assert_true(ha.rec != h0.rec); /* the value changes the walk */
    }
}

/* The same for the Chapter 3 walker's elements (one file, no includes): a clutch stiffness and a
 * ligament's engagement angle in degrees. */
static void test_params_equal_model_edits_ch3(void **state)
{
    (void)state;
    static const variant v[] = {
        {"endo2012_walker.yaml", "sign: 1, stiffness: 241.64049382846912}", "sign: 1, stiffness: 300}",
         "secs.KE_l.stiffness: 300"},
        {"endo2012_walker.yaml", "angle: -0.25971829303936,", "angle_deg: -15,",
         "ligaments.lig_l.angle_deg: -15"},
    };
    assert_int_equal(load(&BASE, ENDO, NULL), 0);
    const walk_hash h0 = walk(&BASE, ENDO_S);
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        char dir[256], model[512], params[512], text[256];
        assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_ch3"), 0);
        snprintf(model, sizeof model, "%s/%s", dir, v[i].file);
        snprintf(params, sizeof params, "%s/p.yaml", dir);
        snprintf(text, sizeof text, "set:\n  %s\n", v[i].param);
        assert_int_equal(hwt_write_model_variant(ENDO, model, v[i].from, v[i].to), 0);
        assert_int_equal(hwt_write_file(params, text), 0);
        assert_int_equal(load(&A, model, NULL), 0);
        assert_int_equal(load(&B, ENDO, params), 0);
        hwt_rmtree(dir);
        const walk_hash ha = walk(&A, ENDO_S), hb = walk(&B, ENDO_S);
        assert_int_equal(ha.nrec, hb.nrec);
        assert_true(ha.rec == hb.rec && ha.end == hb.end);
        assert_true(ha.rec != h0.rec);
    }
}

/* v_max is written in l_opt/s: the absolute v_max follows l_opt whatever the order of the entries;
 * the MTU reference length follows l_opt and l_slack. */
static void test_derived_constants(void **state)
{
    (void)state;
    char err[512] = "";
    assert_int_equal(load(&A, MODEL, NULL), 0);
    B = A;
    const int i = hw_muscle_index(&A.mus, "TA_l");
    assert_true(i >= 0);
    assert_int_equal(hw_walker_set_param(&A, "muscles.list.TA_l.v_max", 10, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&A, "muscles.list.TA_l.l_opt", 0.05, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&B, "muscles.list.TA_l.l_opt", 0.05, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&B, "muscles.list.TA_l.v_max", 10, err, sizeof err), 0);
    assert_true(A.mus.m[i].p.v_max == 10 * 0.05 && B.mus.m[i].p.v_max == 10 * 0.05);
    assert_int_equal(hw_walker_set_param(&A, "muscles.list.TA_l.l_slack", 0.25, err, sizeof err),
                     0);
    assert_true(A.mus.m[i].g.l_ref == 0.05 + 0.25);
    /* a refused value leaves the model as it was */
    B = A;
    assert_true(hw_walker_set_param(&A, "muscles.list.TA_l.w", 2.0, err, sizeof err) < 0);
    assert_non_null(strstr(err, "muscles.list.TA_l.w: w must be in (0, 1)"));
    assert_true(memcmp(&A.mus, &B.mus, sizeof A.mus) == 0);
    /* the initial height is the written one lowered by run.ground_sink (0 in gh2010.yaml) */
    assert_int_equal(hw_walker_set_param(&A, "run.ground_sink", 0.001, err, sizeof err), 0);
    assert_true(A.skel.q0[1] == A.initial_y - 0.001);
    assert_true(B.skel.q0[1] == B.initial_y && B.ground_sink == 0.0);
}

/* ---- errors ---------------------------------------------------------------------------------- */

/* Line of the first line of file that contains needle (1-based), or -1. */
static int line_of(const char *file, const char *needle)
{
    char *t = hwt_read_file(file, NULL);
    if (!t)
        return -1;
    const char *at = strstr(t, needle);
    int line = -1;
    if (at) {
        line = 1;
        for (const char *p = t; p < at; p++)
            line += *p == '\n';
    }
    free(t);
    return line;
}

static void test_model_file_value_errors(void **state)
{
    (void)state;
    static const struct {
        const char *from, *to, *expect;
    } bad[] = {
        {"rtol: 1.0e-6", "rtol: -1", "integrator.rtol: expected a finite value > 0, got -1"},
        {"rtol: 1.0e-6", "rtol: 0", "integrator.rtol: expected a finite value > 0, got 0"},
        {"atol: 1.0e-8", "atol: -1e-8", "integrator.atol: expected a finite value > 0"},
        {"atol_qd: 1.0e-3", "atol_qd: -1", "integrator.atol_qd: expected a finite value >= 0"},
        {"max_order: 3", "max_order: 7", "integrator.max_order: expected an integer 1..5, got 7"},
        {"max_order: 3", "max_order: 2.5", "integrator.max_order: expected an integer 1..5"},
        {"max_order: 3", "max_order: 3, max_steps: -4", "integrator.max_steps: expected an "
                                                        "integer"},
        {"max_order: 3", "max_order: 3, max_step: -0.1", "integrator.max_step: expected a finite"},
        {"solver: klu", "solver: lu", "integrator.solver: expected klu or dense, got 'lu'"},
        {"output_dt: 0.001", "output_dt: 0.5", "run.output_dt: expected 0 < output_dt <= 0.1 s"},
        {"duration: 20.0", "duration: 4000", "run.duration: expected 0 < duration <= 3600 s"},
        {"muscle_initial: {a: 0.01}", "muscle_initial: {a: 2}", "muscle_initial.a: expected an "
                                                               "activation in [0, 1]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char dir[256], path[512], expect[512], err[1024] = "";
        assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_model"), 0);
        snprintf(path, sizeof path, "%s/bad.yaml", dir);
        assert_int_equal(hwt_write_model_variant(MODEL, path, bad[i].from, bad[i].to), 0);
        const int line = line_of(path, bad[i].to);
        assert_true(line > 0);
        snprintf(expect, sizeof expect, "bad.yaml:%d: %s", line, bad[i].expect);
        assert_true(hw_walker_model_load(&A, path, NULL, err, sizeof err) == HW_ERR_INVALID);
        if (!strstr(err, expect))
            fprintf(stderr, "expected '%s'\n     got '%s'\n", expect, err);
        assert_non_null(strstr(err, expect));
        if (i == 0) { /* the CLI: exit status 1, the same message */
            assert_int_equal(cli("simulate --quiet --model %s --out %s/o", path, dir), 1);
            assert_non_null(strstr(OUT, expect));
        }
        hwt_rmtree(dir);
    }
}

/* `initial:` in a model file whose skeleton comes from an include overrides the included
 * coordinates (an angle in degrees with _deg); an unknown coordinate and a position in degrees are
 * refused with the key's line. */
static void test_model_file_initial(void **state)
{
    (void)state;
    static const struct {
        const char *to, *expect;
    } bad[] = {
        {"muscle_initial: {a: 0.01}\ninitial: {q: {elbow: 1}}", "initial: unknown coordinate 'elbow'"},
        {"muscle_initial: {a: 0.01}\ninitial: {q: {x_deg: 1}}", "initial: unknown coordinate 'x_deg'"},
    };
    char dir[256], path[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_initial"), 0);
    snprintf(path, sizeof path, "%s/init.yaml", dir);
    assert_int_equal(hwt_write_model_variant(MODEL, path, "muscle_initial: {a: 0.01}",
                                             "muscle_initial: {a: 0.01}\n"
                                             "initial: {q: {x: 0.5, knee_l_deg: 10}, qd: {theta: 0.2}}"),
                     0);
    if (hw_walker_model_load(&A, path, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(load(&B, MODEL, NULL), 0);
    const int k = hw_skeleton_q_index(&A.skel, "knee_l");
    assert_true(k > 2 && A.skel.q0[0] == 0.5 && A.skel.q0[k] == 10 * HW_DEG && A.skel.qd0[2] == 0.2);
    assert_true(B.skel.q0[0] != 0.5 && B.skel.q0[k] != 10 * HW_DEG && B.skel.qd0[2] != 0.2);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(hwt_write_model_variant(MODEL, path, "muscle_initial: {a: 0.01}", bad[i].to), 0);
        char expect[512];
        snprintf(expect, sizeof expect, "init.yaml:%d: %s", line_of(path, "initial: {q:"), bad[i].expect);
        assert_int_equal(hw_walker_model_load(&A, path, NULL, err, sizeof err), HW_ERR_NOTFOUND);
        if (!strstr(err, expect))
            fail_msg("expected '%s', got '%s'", expect, err);
    }
    hwt_rmtree(dir);
}

/* A parameter file's errors name its file and the key's line; an unknown path lists the nearest
 * valid ones (an old or shortened spelling finds the model-file path). */
static void test_params_file_errors(void **state)
{
    (void)state;
    static const struct {
        const char *key, *value, *expect;
    } bad[] = {
        {"muscle.SOL_l.l_opt", "0.05", "unknown parameter 'muscle.SOL_l.l_opt' (nearest: "
                                       "muscles.list.SOL_l.l_opt, "},
        {"sol_kf.kp", "1.3", "unknown parameter 'sol_kf.kp' (nearest: controllers.terms.sol_kf.kp"},
        {"initial_qd.x", "1.2", "(nearest: initial.qd.x, "},
        {"initial.theta", "-0.1", "(nearest: initial.q.theta, "},
        {"integrator.rtool", "1e-6", "(nearest: integrator.rtol, "},
        {"muscles.list.SOL_x.l_opt", "0.05", "(nearest: muscles.list.SOL_l.l_opt, "},
        {"integrator.rtol", "-1", "integrator.rtol: expected a finite value > 0, got -1"},
        {"integrator.max_steps", "1.5", "integrator.max_steps: expected an integer 0..1e12"},
        {"run.duration", "0", "run.duration: expected 0 < duration <= 3600 s, got 0"},
        {"muscles.list.SOL_l.l_opt", "0", "muscles.list.SOL_l.l_opt: expected a value > 0, got 0"},
        {"muscles.list.SOL_l.s_min", "2", "muscles.list.SOL_l.s_min: stimulation clamp must"},
        {"muscles.list.SOL_l.series", "1", "muscles.list.SOL_l.series: not settable from a "
                                           "parameter file (not a number"},
        {"controllers.terms.s0_sol.cnst", "0.02", "(nearest: controllers.terms.s0_sol.const, "},
        {"controllers.terms.sol_kf.gate", "1", "controllers.terms.sol_kf.gate: not settable"},
        {"controllers.terms.sol_kf.delay", "2", "controllers.terms.sol_kf.delay: expected a delay "
                                                "in [0, 1] s, got 2"},
        {"controllers.s_min", "1", "controllers.s_min: expected 0 <= s_min < s_max <= 1"},
        {"integrator.solver", "1", "integrator.solver: not settable from a parameter file"},
        {"initial.q.x_deg", "1", "unknown parameter 'initial.q.x_deg'"},
    };
    char dir[256], path[512], text[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_bad"), 0);
    snprintf(path, sizeof path, "%s/p.yaml", dir);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        /* the bad entry on line 3, after a good one */
        snprintf(text, sizeof text, "set:\n  run.fall_height: 0.6\n  %s: %s\n", bad[i].key,
                 bad[i].value);
        assert_int_equal(hwt_write_file(path, text), 0);
        err[0] = '\0';
        assert_true(hw_walker_model_load(&A, MODEL, path, err, sizeof err) < 0);
        if (!strstr(err, "p.yaml:3: ") || !strstr(err, bad[i].expect))
            fprintf(stderr, "expected 'p.yaml:3: ...%s'\n     got '%s'\n", bad[i].expect, err);
        assert_non_null(strstr(err, "p.yaml:3: "));
        assert_non_null(strstr(err, bad[i].expect));
    }
    /* a top-level key other than set:, and the CLI's exit status */
    assert_int_equal(hwt_write_file(path, "set:\n  run.fall_height: 0.6\nsett: {}\n"), 0);
    assert_true(hw_walker_model_load(&A, MODEL, path, err, sizeof err) < 0);
    assert_non_null(strstr(err, "p.yaml:3: "));
    assert_non_null(strstr(err, "sett"));
    assert_int_equal(hwt_write_file(path, "set:\n  integrator.rtol: -1\n"), 0);
    assert_int_equal(cli("simulate --quiet --params %s --out %s/o", path, dir), 1);
    assert_non_null(strstr(OUT, "p.yaml:2: integrator.rtol: expected a finite value > 0"));
    hwt_rmtree(dir);
}

/* Every path the parameter files document is accepted on GH2010 (and leaves a loadable model). */
static void test_params_paths_accepted(void **state)
{
    (void)state;
    static const char *const ok[] = {
        "run.duration: 5", "run.fall_height: 0.6", "run.output_dt: 0.002", "run.ground_sink: 0.001",
        "run.stance_foot_at_rest: 0", "integrator.rtol: 1e-5", "integrator.atol: 1e-7",
        "integrator.max_step: 0.01", "integrator.init_step: 1e-5", "integrator.max_order: 4",
        "integrator.max_steps: 100000", "integrator.atol_q: 1e-7", "integrator.atol_qd: 1e-4",
        "integrator.atol_a: 1e-6", "integrator.atol_lce: 1e-7", "integrator.atol_energy: 1e-3",
        "integrator.atol_lce_lopt: 1e-6",
        "integrator.static_elim: 0", "muscle_initial.a: 0.02", "initial.q.theta_deg: -5",
        "initial.qd.x: 1.2", "initial.qd.knee_l_deg: 10", "muscles.list.GAS_r.Fmax: 1600",
        "muscles.list.GAS_r.tau: 0.02", "muscles.list.GAS_r.pe: 0", "controllers.s_max: 0.9",
        "controllers.terms.glu_pd.kd: -0.25", "controllers.terms.ta_kl.x0_deg: 40",
        "controllers.terms.ta_sol.gain: -0.8",
    };
    char dir[256], path[512], text[256];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "params_ok"), 0);
    snprintf(path, sizeof path, "%s/p.yaml", dir);
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        snprintf(text, sizeof text, "set:\n  %s\n", ok[i]);
        assert_int_equal(hwt_write_file(path, text), 0);
        if (load(&A, MODEL, path) != 0)
            fprintf(stderr, "refused: %s\n", ok[i]);
        assert_int_equal(load(&A, MODEL, path), 0);
    }
    hwt_rmtree(dir);
    /* the last one reached both leg copies of the named term */
    int hits = 0;
    for (int i = 0; i < A.ctrl.nterms; i++)
        if (strcmp(A.ctrl.term[i].name, "ta_sol") == 0) {
            assert_true(A.ctrl.term[i].gain == -0.8);
            hits++;
        }
    assert_int_equal(hits, 2);
}

/* The error weights CVODE uses at each step are computed from the previous step's state, so the
 * hook compares them with the state it saw at its previous call (an event between two calls can
 * leave a call without the exact state: most calls, not all, must match to rounding). */
typedef struct weights_seen {
    const hw_walker_model *m;
    double prev[2 * HW_MAX_Q + 2 * HW_MAX_MUSCLES + 2]; /* the walker's largest state */
    int calls, exact, far;
    double worst;
} weights_seen;

static void weights_hook(void *ctx, hw_walker *w, double t, const double *y)
{
    (void)t;
    weights_seen *s = ctx;
    double wt[sizeof s->prev / sizeof s->prev[0]];
    if (s->calls++ > 0 && hw_sim_error_weights(w->sim, wt) == 0) {
        int exact = 1;
        for (int i = 0; i < w->nm; i++) {
            const hw_walker_model *m = s->m;
            const double lopt = m->mus.m[i].p.l_opt,
                         atol = m->atol_lce_lopt > 0.0 ? m->atol_lce_lopt * lopt
                                : m->atol_lce > 0.0    ? m->atol_lce
                                                       : m->cfg.atol,
                         expect = m->cfg.rtol * fabs(s->prev[w->off_l + i]) + atol,
                         rel = fabs(1.0 / wt[w->off_l + i] - expect) / expect;
            exact &= rel <= 1e-12;
            s->far += rel > 0.02;
            if (rel > s->worst)
                s->worst = rel;
        }
        s->exact += exact;
    }
    memcpy(s->prev, y, (size_t)w->ny * sizeof *y);
}

static void lce_weights(const char *set, weights_seen *s)
{
    char dir[256], path[512], text[256];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "lce_lopt"), 0);
    snprintf(path, sizeof path, "%s/p.yaml", dir);
    snprintf(text, sizeof text, "set: {%s}\n", set);
    assert_int_equal(hwt_write_file(path, text), 0);
    assert_int_equal(load(&A, MODEL, path), 0);
    hwt_rmtree(dir);
    A.duration = 0.3;
    static hw_walker w;
    char err[512];
    assert_int_equal(hw_walker_init(&w, &A, err, sizeof err), 0);
    *s = (weights_seen){.m = &A};
    w.step_hook = weights_hook;
    w.step_hook_ctx = s;
    assert_int_equal(hw_walker_run(&w), 0);
    hw_walker_deinit(&w);
    print_message("%s: %d steps and events, %d with every l_CE weight exact, worst %.2g\n", set,
                  s->calls, s->exact, s->worst);
}

static void test_atol_lce_lopt(void **state)
{
    (void)state;
    weights_seen on, off;
    lce_weights("integrator.atol_lce_lopt: 1.0e-6", &on);
    lce_weights("integrator.atol_lce_lopt: 0", &off);
    for (const weights_seen *s = &on; s; s = s == &on ? &off : NULL) {
        assert_true(s->calls > 100);
        assert_true(s->exact >= 0.9 * s->calls);
        assert_int_equal(s->far, 0);
    }
    /* the two differ: SOL's l_opt 0.04 m gives 4e-8 m where atol gives 1e-8 m */
    assert_true(A.atol_lce_lopt == 0.0 && A.mus.m[0].p.l_opt == 0.04 && A.cfg.atol == 1e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_derived_constants),
        cmocka_unit_test(test_model_file_value_errors),
        cmocka_unit_test(test_model_file_initial),
        cmocka_unit_test(test_params_file_errors),
        cmocka_unit_test(test_params_paths_accepted),
        cmocka_unit_test(test_params_equal_model_edits),
        cmocka_unit_test(test_params_equal_model_edits_ch3),
        cmocka_unit_test(test_atol_lce_lopt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
