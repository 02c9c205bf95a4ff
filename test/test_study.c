/* study/: study files and single evaluations.
 *  - the shipped example study loads with its values and the documented defaults;
 *  - per_kg bounds and starts are multiplied by the model's body mass;
 *  - bad study files (unknown parameter, lower > upper, start outside its bounds, missing or unknown
 *    objective, bad number, ...) are refused with file:line of the offending entry;
 *  - an evaluation at the starts equals a plain run of the walker with the same parameters (the
 *    same gait measures bit for bit), its speed violation is the distance to the window;
 *  - a fall is infeasible with violation 10 + 10 / max(D + N, 0.1), objectives 10 / (D + N) and 1,
 *    and more progress is less infeasible;
 *  - the evaluation outputs survive packing for the pool;
 *  - `constraints: {limit_work_max}`: bad values refused with file:line, the violation is the
 *    excess over the bound of the limit work gait/ measures on the same run;
 *  - a run's identity leaves out the study file's generations: entry (the budget; not the legacy
 *    hash of older checkpoints);
 *  - a run's identity leaves out the study file's robust: entry, in every YAML form, and nothing
 *    else. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gait/gait.h"
#include "study/internal.h"
#include "study/study.h"
#include "test/util.h"

static hw_study S; /* large: static storage, set up per test */

static void test_example_study(void **state)
{
    (void)state;
    char err[1024] = "";
    int st = hw_study_load(&S, "data/studies/gh2010_reflex.yaml", err, sizeof err);
    if (st)
        fail_msg("%s", err);
    assert_string_equal(S.name, "gh2010_reflex");
    assert_string_equal(S.model, "data/studies/../models/gh2010.yaml");
    assert_string_equal(S.params, "");
    assert_int_equal(S.nvar, 8);
    assert_string_equal(S.var[0].key, "controllers.terms.sol_kf.kp");
    assert_true(S.var[0].lo == 0.96 && S.var[0].hi == 1.44 && S.var[0].x0 == 1.2);
    assert_string_equal(S.var[7].key, "controllers.terms.glu_kf.kp");
    assert_int_equal(S.nobj, 2);
    assert_int_equal(S.obj[0], HW_STUDY_COT_METAB);
    assert_int_equal(S.obj[1], HW_STUDY_ONE_MINUS_R);
    assert_true(S.speed_on && S.speed_lo == 1.2 && S.speed_hi == 1.35);
    assert_true(S.fall_base == 10 && S.fall_scale == 10 && S.fall_min_progress == 0.1);
    assert_int_equal(S.pop, 100);
    assert_int_equal(S.generations, 200);
    assert_true(S.pc == 0.9 && S.eta_c == 15 && S.pm < 0 && S.eta_m == 20);
    assert_true(S.seed_fraction == 0.1 && S.seed_spread == 0.05);
    assert_true(S.cot_lo == 0.19 && S.cot_hi == 0.28);
    assert_true(fabs(S.mass - 80.0) < 1e-12);
    assert_int_equal(S.robust_trials, 0); /* no robust: entry, the first choice */
    /* the Chapter 3 study's robust choice: 8 copies at 1e-13, 1e-9, 1e-6, up to 2000 candidates
     * (its pick is the 204th); its base params are the swing PD's */
    static hw_study C;
    if (hw_study_load(&C, "data/studies/endo2012_ch3.yaml", err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(C.robust_trials, 8);
    assert_int_equal(C.robust_nscales, 3);
    assert_true(C.robust_scale[0] == 1e-13 && C.robust_scale[1] == 1e-9 && C.robust_scale[2] == 1e-6);
    assert_int_equal(C.robust_candidates, 2000);
    assert_string_equal(C.params, "data/studies/../params/endo2012_swing_pd.yaml");
    /* its variant with the model file's PD: no base params, the model file's walker as the seeds,
     * the default 100 candidates, the same 27 parameters */
    static hw_study V;
    if (hw_study_load(&V, "data/studies/endo2012_ch3_model_pd.yaml", err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_string_equal(V.params, "");
    assert_string_equal(V.seed_starts, "data/studies/../params/endo2012_p1_walker.yaml");
    assert_int_equal(V.robust_candidates, 100);
    assert_int_equal(V.nvar, C.nvar);
    for (int j = 0; j < V.nvar; j++)
        assert_string_equal(V.var[j].key, C.var[j].key);
    /* the genes map onto the bounds */
    double u[HW_STUDY_MAX_VARS] = {0}, x[HW_STUDY_MAX_VARS];
    u[0] = 1.0;
    u[1] = 0.5;
    hw_study_denormalise(&S, u, x);
    assert_true(x[0] == 1.44 && fabs(x[1] - 1.1) < 1e-15 && x[2] == 0.88);
}

/* A test's temporary folder (set up and removed around each test that writes study files) and the
 * study file in it. */
typedef struct fixture {
    char dir[256], path[512];
} fixture;

static int fixture_up(void **state)
{
    static fixture f;
    if (hwt_mkdtemp(f.dir, sizeof f.dir, "study") != 0)
        return -1;
    *state = &f;
    return 0;
}

static int fixture_down(void **state)
{
    const fixture *f = *state;
    return hwt_rmtree(f->dir);
}

/* The study file f->dir/study.yaml with the model given absolutely, `body` appended; returns its
 * path. */
static const char *write_study(fixture *f, const char *body)
{
    char cwd[2048], model[4096];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(model, sizeof model, "%s/data/models/gh2010.yaml", cwd);
    char *text = malloc(strlen(body) + 8192);
    assert_non_null(text);
    sprintf(text, "model: %s\n%s", model, body);
    snprintf(f->path, sizeof f->path, "%s/study.yaml", f->dir);
    assert_int_equal(hwt_write_file(f->path, text), 0);
    free(text);
    return f->path;
}

/* The study at path loaded into S and its evaluation set up in *e. */
static void load_eval(const char *path, hw_study_eval *e)
{
    char err[1024] = "";
    if (hw_study_load(&S, path, err, sizeof err) != 0 ||
        hw_study_eval_init(e, &S, err, sizeof err) != 0)
        fail_msg("%s", err);
}

/* One evaluation of e at x into *r. */
static void evaluate(hw_study_eval *e, const double *x, hw_study_result *r)
{
    char err[1024] = "";
    if (hw_study_evaluate(e, x, r, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static hw_walker_model M;
static hw_gait_summary G;

/* 3 s of GH2010 with key[i] = x[i] (i < n) run directly, not through a study: its gait summary
 * into G and (lw not NULL) its limit work into *lw. */
static void walk_directly(const char *const *key, const double *x, int n, hw_limit_work *lw)
{
    char err[1024] = "";
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    M.duration = 3.0;
    for (int i = 0; i < n; i++)
        assert_int_equal(hw_walker_set_param(&M, key[i], x[i], err, sizeof err), 0);
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(hw_gait_summarise(&w, "data/reference/winter1991_normal.csv", &G, err,
                                       sizeof err), 0);
    if (lw)
        assert_int_equal(hw_gait_limit_work(&w, &G, lw), 0);
    hw_walker_deinit(&w);
}

static const char *const KP = "controllers.terms.sol_kf.kp";

static void test_per_kg(void **state)
{
    char err[1024] = "";
    const char *path = write_study(*state, "parameters:\n"
                "  - {name: muscles.list.SOL_l.Fmax, lower: 40, upper: 60, start: 50, per_kg: true}\n"
                "  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2, per_kg: false}\n"
                "objectives: [one_minus_mean_R]\n");
    int st = hw_study_load(&S, path, err, sizeof err);
    if (st)
        fail_msg("%s", err);
    assert_true(S.var[0].per_kg && S.var[0].lo == 40 * 80.0 && S.var[0].hi == 60 * 80.0 &&
                S.var[0].x0 == 50 * 80.0);
    assert_true(!S.var[1].per_kg && S.var[1].lo == 1 && S.var[1].hi == 2 && !S.var[1].has_start);
    assert_string_equal(S.name, "study");
}

/* The head of most bad studies below: one free parameter (file lines 2-3), one objective (line 4). */
#define ONE_KP "parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\n"
#define ONE_KP_COT ONE_KP "objectives: [cot_metab]\n"

static void test_bad_studies(void **state)
{
    static const struct {
        const char *body, *want;
        int line; /* 0: no line check */
    } bad[] = {
        {ONE_KP "  - {name: controllers.terms.nope.kp, lower: 1, upper: 2}\nobjectives: [cot_metab]\n",
         "unknown parameter 'controllers.terms.nope.kp'", 4},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 2, upper: 1}\nobjectives: [cot_metab]\n",
         "lower 2 > upper 1", 3},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2, start: 3}\nobjectives: [cot_metab]\n",
         "start 3 outside its bounds [1, 2]", 3},
        {ONE_KP, "missing 'objectives'", 1},
        {ONE_KP "objectives: []\n", "objectives: 0 given", 4},
        {ONE_KP "objectives: [speed]\n", "unknown objective 'speed'", 4},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: abc, upper: 2}\nobjectives: [cot_metab]\n",
         "'abc' is not a number", 3},
        {ONE_KP_COT "population: 7\n", "population 7", 5},
        {ONE_KP_COT "speed_window: [1.4, 1.2]\n", "speed_window: [1.4, 1.2]", 5},
        {ONE_KP "  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\nobjectives: [cot_metab]\n",
         "already free (line 3)", 4},
        {"parameters:\n  - {name: run.duration, lower: 1, upper: 2}\nobjectives: [cot_metab]\n",
         "cannot be free", 3},
        {"parameters:\n  - {name: \"controllers.terms.sol_kf.kp,x\", lower: 1, upper: 2}\nobjectives: [cot_metab]\n",
         "without commas", 3},
        {"parameters:\n  - {name: muscles.list.SOL_l.Fmax, lower: -1, upper: 2}\nobjectives: [cot_metab]\n",
         "expected a value > 0", 3},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2, per_kg: maybe}\nobjectives: [cot_metab]\n",
         "expected true or false", 3},
        {ONE_KP_COT "generashuns: 3\n", "unknown key 'generashuns'", 5},
        {ONE_KP_COT "seed: -3\n", "seed '-3'", 5},
        {ONE_KP_COT "crossover: {probability: 1.5}\n", "crossover: 1.5", 5},
        {ONE_KP_COT "constraints: {limit_work_max: -1}\n",
         "constraints: -1 (expected 1e-09 <= limit_work_max", 5},
        {ONE_KP_COT "constraints: {limit_work_max: lots}\n", "'lots' is not a number", 5},
        {ONE_KP_COT "constraints:\n  limit_work_max: {knee: 0}\n",
         "limit_work_max: 0 (expected 1e-09 <= knee", 6},
        {ONE_KP_COT "constraints:\n  limit_work_max: {shin: 3}\n", "unknown key 'shin'", 6},
        {ONE_KP_COT "constraints: {work_max: 3}\n", "unknown key 'work_max'", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: toe, from: 15, to: 50, deg: 0}}\n",
         "constraints.angle_min.joint: 'toe' (expected hip, knee or ankle)", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: knee, from: 50, to: 15, deg: 0}}\n",
         "constraints.angle_min: from 50, to 15 (expected whole percent points with from <= to)", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: knee, from: 12.5, to: 50, deg: 0}}\n",
         "expected whole percent points", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: knee, from: 15, to: 101, deg: 0}}\n",
         "constraints.angle_min: 101 (expected 0 <= to <= 100)", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: knee, from: 15, to: 50}}\n",
         "constraints.angle_min: missing 'deg'", 5},
        {ONE_KP_COT "constraints: {angle_min: {joint: knee, from: 15, to: 50, deg: 0, leg: r}}\n",
         "unknown key 'leg'", 5},
        {ONE_KP_COT "constraints: {angle_max: {joint: foot, from: 30, to: 55, deg: 12}}\n",
         "constraints.angle_max.joint: 'foot' (expected hip, knee or ankle)", 5},
        {ONE_KP_COT "constraints: {angle_max: {joint: ankle, from: 55, to: 30, deg: 12}}\n",
         "constraints.angle_max: from 55, to 30 (expected whole percent points with from <= to)", 5},
        {ONE_KP_COT "constraints: {angle_max: {joint: ankle, from: -1, to: 55, deg: 12}}\n",
         "constraints.angle_max: -1 (expected 0 <= from <= 100)", 5},
        {ONE_KP_COT "constraints: {angle_max: {joint: ankle, to: 55, deg: 12}}\n",
         "constraints.angle_max: missing 'from'", 5},
        {ONE_KP_COT "constraints: {angle_max: {joint: ankle, from: 30, to: 55, deg: 200}}\n",
         "constraints.angle_max: 200 (expected -180 <= deg <= 180)", 5},
        {ONE_KP "objectives: [cot_metab, one_minus_R_toe]\n",
         "unknown objective 'one_minus_R_toe' (expected cot_metab, one_minus_mean_R, cot_mech, "
         "one_minus_mean_R_moment, one_minus_R_hip, one_minus_R_knee, one_minus_R_ankle or "
         "one_minus_min_R)", 4},
        {ONE_KP "objectives: [one_minus_R_knee, cot_metab, one_minus_R_knee]\n",
         "objective 'one_minus_R_knee' given twice", 4},
        {ONE_KP_COT "robust: {trials: 8}\n", "robust: missing 'scale'", 5},
        {ONE_KP_COT "robust: {trials: 8, scale: 1.5}\n", "robust: scale 1.5 (expected 0 < scale < 1)", 5},
        {ONE_KP_COT "robust:\n  trials: 2.5\n  scale: 1e-9\n",
         "robust: trials 2.5, candidates 100 (expected whole numbers)", 6},
        {ONE_KP_COT "robust: {trials: 1001, scale: 1e-9}\n", "robust: 1001 (expected 0 <= trials <= 1000)", 5},
        {ONE_KP_COT "robust: {trials: 8, scale: 1e-9, tries: 3}\n", "unknown key 'tries'", 5},
        {ONE_KP_COT "robust: {trials: 8, scale: [1e-9, 2]}\n", "robust: scale 2 (expected 0 < scale < 1)", 5},
        {ONE_KP_COT "robust: {trials: 8, scale: [1e-13, 1e-9, 1e-6, 1e-3, 0.1]}\n", "scale", 5},
        {ONE_KP_COT "robust: {trials: 8, scale: []}\n", "robust: missing 'scale'", 5},
    };
    fixture *f = *state;
    char path[512], err[1024], want[600];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_study(f, bad[i].body);
        snprintf(path, sizeof path, "%s", f->path);
        err[0] = '\0';
        int st = hw_study_load(&S, path, err, sizeof err);
        if (st == 0 || strstr(err, bad[i].want) == NULL)
            fail_msg("case %zu: status %d, message '%s' (expected '%s')", i, st, err, bad[i].want);
        snprintf(want, sizeof want, "%s:%d: ", path, bad[i].line);
        if (bad[i].line && strncmp(err, want, strlen(want)) != 0)
            fail_msg("case %zu: '%s' does not start with '%s'", i, err, want);
    }
    /* a study whose model does not exist */
    snprintf(path, sizeof path, "%s/nomodel.yaml", f->dir);
    assert_int_equal(hwt_write_file(path, "model: nowhere.yaml\nparameters:\n  - {name: a.kp, "
                                          "lower: 1, upper: 2}\nobjectives: [cot_metab]\n"), 0);
    assert_int_not_equal(hw_study_load(&S, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "nowhere.yaml"));
}

static void test_evaluate_matches_walker(void **state)
{
    hw_study_eval e;
    load_eval(write_study(*state, "duration: 3\n"
                          "parameters:\n"
                          "  - {name: controllers.terms.sol_kf.kp, lower: 1.0, upper: 1.4, start: 1.2}\n"
                          "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6, start: 0.5}\n"
                          "objectives: [one_minus_mean_R, cot_metab]\n"),
              &e);
    assert_true(e.leg_length == 1.0); /* GH2010: thigh 0.5 + shank 0.5, contact points at the ankle */
    double x[2] = {1.25, 0.55};
    hw_study_result r;
    evaluate(&e, x, &r);
    /* the same walker run directly */
    const char *const key[2] = {KP, "controllers.terms.hfl_kl.kp"};
    walk_directly(key, x, 2, NULL);
    assert_int_equal(r.outcome, HW_WALKER_COMPLETED);
    assert_int_equal((int)G.outcome, HW_WALKER_COMPLETED);
    assert_true(r.steady && r.strides_used >= 1);
    assert_true(r.time == 3.0 && r.distance == G.distance && r.speed == G.speed);
    assert_true(r.cot_metab == G.cot_metab && r.R_mean == G.R_angle_mean && r.N == G.steps);
    assert_true(r.f[0] == 1.0 - G.R_angle_mean && r.f[1] == G.cot_metab);
    assert_true(r.cost1 == r.cot_metab && r.v_fall == 0.0);
    /* speed violation: distance to [1.2, 1.35] */
    double want = G.speed < 1.2 ? 1.2 - G.speed : G.speed > 1.35 ? G.speed - 1.35 : 0.0;
    assert_true(r.v_speed == want);
    assert_true(G.speed < 1.2 && want > 0); /* 3 s of GH2010 start-up is slower than the window */
    /* packing for the pool keeps every output */
    double aux[HW_STUDY_NAUX];
    hw_study_result back;
    hw_study_result_pack(&r, aux);
    hw_study_result_unpack(aux, S.nobj, r.f, &back);
    back.v_fall = r.v_fall;
    back.v_speed = r.v_speed;
    back.v_limit = r.v_limit;
    memcpy(back.limit_joint, r.limit_joint, sizeof r.limit_joint);
    back.angle_least = r.angle_least;
    back.angle_most = r.angle_most;
    back.strides = r.strides;
    assert_memory_equal(&back, &r, sizeof r);
    /* evaluations are pure: the same vector again gives the same result */
    hw_study_result r2;
    evaluate(&e, x, &r2);
    assert_memory_equal(&r2, &r, sizeof r);
    hw_study_eval_deinit(&e);
}

/* The per-joint and least-R objectives against the gait summary of the same walk run directly:
 * 3 s of GH2010, whose three angle R differ, so each objective must pick its own joint. */
static void test_joint_R_objectives(void **state)
{
    hw_study_eval e;
    load_eval(write_study(*state, "duration: 3\n"
                          "parameters:\n"
                          "  - {name: controllers.terms.sol_kf.kp, lower: 1.0, upper: 1.4, start: 1.2}\n"
                          "objectives: [one_minus_R_knee, one_minus_min_R, one_minus_R_hip, one_minus_R_ankle]\n"),
              &e);
    assert_int_equal(S.nobj, 4);
    assert_string_equal(hw_study_obj_name(S.obj[0]), "one_minus_R_knee");
    assert_string_equal(hw_study_obj_name(S.obj[1]), "one_minus_min_R");
    double x[1] = {1.25};
    hw_study_result r;
    evaluate(&e, x, &r);
    hw_study_eval_deinit(&e);
    walk_directly(&KP, x, 1, NULL);
    const double Rh = G.R_angle[0], Rk = G.R_angle[1], Ra = G.R_angle[2];
    assert_true(r.steady && isfinite(Rh) && isfinite(Rk) && isfinite(Ra));
    assert_true(Rh != Rk && Rk != Ra && Rh != Ra);
    double lo = Rh < Rk ? (Rh < Ra ? Rh : Ra) : (Rk < Ra ? Rk : Ra);
    assert_true(r.f[0] == 1.0 - Rk && r.f[2] == 1.0 - Rh && r.f[3] == 1.0 - Ra);
    assert_true(r.f[1] == 1.0 - lo);
    assert_true(r.f[1] > 1.0 - G.R_angle_mean); /* the least R lies below the mean */
}

/* The angle bounds against the mean cycle of the same walk run directly (3 s of GH2010): a lower
 * bound above the knee's least flexion in stance (15–50 %) is violated by exactly (bound − least)
 * / 10 deg, a bound below it not at all, and the least angle is taken over the window only (the
 * same 20 deg bound holds over the swing's 60–80 %); an upper bound below the stance's largest
 * flexion is violated by (largest − bound) / 10 deg, one above it (90 deg) not at all, and the
 * two bounds' violations add. */
static void test_angle_bound(void **state)
{
    hw_study_eval e;
    load_eval(write_study(*state, "duration: 3\n"
                          "speed_window: none\n"
                          "parameters:\n"
                          "  - {name: controllers.terms.sol_kf.kp, lower: 1.0, upper: 1.4, start: 1.2}\n"
                          "objectives: [cot_metab]\n"
                          "constraints: {angle_min: {joint: knee, from: 15, to: 50, deg: 30},\n"
                          "              angle_max: {joint: knee, from: 15, to: 50, deg: 90}}\n"),
              &e);
    assert_true(S.ang_joint == 1 && S.ang_from == 15 && S.ang_to == 50 && S.ang_min_deg == 30.0);
    assert_true(S.angx_joint == 1 && S.angx_from == 15 && S.angx_to == 50 && S.ang_max_deg == 90.0);
    assert_true(S.lim_on && S.lim_max[0] < 0.0);
    double x[1] = {1.25};
    hw_study_result r1, r2, r3, r4, r5;
    evaluate(&e, x, &r1);
    S.ang_min_deg = -30.0;
    evaluate(&e, x, &r2);
    S.ang_max_deg = 0.0; /* below the stance's largest flexion */
    evaluate(&e, x, &r4);
    S.ang_min_deg = 30.0; /* both violated */
    evaluate(&e, x, &r5);
    S.ang_max_deg = 90.0;
    S.ang_from = 60; /* the swing: the knee flexes far more there */
    S.ang_to = 80;
    S.ang_min_deg = 20.0;
    evaluate(&e, x, &r3);
    hw_study_eval_deinit(&e);
    walk_directly(&KP, x, 1, NULL);
    double lo = HUGE_VAL, lo_sw = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 15; i <= 50; i++) {
        lo = fmin(lo, G.angle_mean[1][i]);
        hi = fmax(hi, G.angle_mean[1][i]);
    }
    for (int i = 60; i <= 80; i++)
        lo_sw = fmin(lo_sw, G.angle_mean[1][i]);
    assert_true(r1.steady && r1.v_fall == 0.0 && r1.v_speed == 0.0);
    if (!(lo < 20.0 && lo > -30.0 && lo_sw > 20.0 && hi > 0.0 && hi < 90.0 && lo < 30.0))
        fail_msg("knee flexion 15-50 %% %.2f to %.2f, least 60-80 %% %.2f deg", lo, hi, lo_sw);
    assert_true(r1.angle_least == lo && r2.angle_least == lo && r3.angle_least == lo_sw);
    assert_true(r1.angle_most == hi && r2.angle_most == hi && r3.angle_most == hi &&
                r4.angle_most == hi && r4.angle_least == lo);
    assert_true(fabs(r1.v_limit - (30.0 - lo) / 10.0) < 1e-12);
    assert_true(r2.v_limit == 0.0 && r3.v_limit == 0.0);
    assert_true(fabs(r4.v_limit - hi / 10.0) < 1e-12);
    assert_true(fabs(r5.v_limit - ((30.0 - lo) + hi) / 10.0) < 1e-12);
}

static void test_fall_scoring(void **state)
{
    /* with too little vastus force feedback the knee gives way: falls after 0.7 s and 0.9 s */
    hw_study_eval e;
    load_eval(write_study(*state, "duration: 4\n"
                          "parameters:\n"
                          "  - {name: controllers.terms.vas_kf.kp, lower: 0, upper: 1.2}\n"
                          "objectives: [cot_metab, one_minus_mean_R]\n"),
              &e);
    double x0[1] = {0.0}, x1[1] = {0.3};
    hw_study_result a, b;
    evaluate(&e, x0, &a);
    evaluate(&e, x1, &b);
    hw_study_eval_deinit(&e);
    for (int k = 0; k < 2; k++) {
        const hw_study_result *r = k ? &b : &a;
        if (r->outcome == HW_WALKER_COMPLETED)
            fail_msg("controllers.terms.vas_kf.kp = %g walked %g s", k ? x1[0] : x0[0], r->time);
        double p = r->D + r->N;
        assert_true(r->time < 4.0 && !r->steady);
        assert_true(r->D == r->distance / 1.0);
        assert_true(fabs(r->v_fall - (10.0 + 10.0 / fmax(p, 0.1))) < 1e-12);
        assert_true(r->v_speed == 0.0);
        assert_true(fabs(r->cost1 - 10.0 / p) < 1e-12);
        assert_true(fabs(r->f[0] - 10.0 / fmax(p, 0.1)) < 1e-12 && r->f[1] == 1.0);
        assert_true(r->v_fall > 10.0);
    }
    /* the one that got further is less infeasible */
    const hw_study_result *far = a.D + a.N > b.D + b.N ? &a : &b, *near = far == &a ? &b : &a;
    assert_true(far->D + far->N > near->D + near->N);
    assert_true(far->v_fall < near->v_fall);
}

/* A run that lasts the duration but completes fewer strides than min_strides does not walk: it is
 * infeasible, below every fall, and less so the more strides (then steps and distance) it made. */
static void test_standing_scoring(void **state)
{
    static const char *const body[3] = {
        "duration: 4\n", /* default min_strides: one per 2 s = 2 */
        "duration: 4\nfalls: {min_strides: 6}\n",
        "duration: 0.05\nfalls: {min_strides: 6}\n"}; /* standing still (below) */
    hw_study_result r[3];
    double x[1] = {1.2};
    for (int k = 0; k < 3; k++) {
        char text[512];
        snprintf(text, sizeof text,
                 "%sparameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1.0, upper: 1.4}\n"
                 "objectives: [cot_metab, one_minus_mean_R]\n", body[k]);
        hw_study_eval e;
        load_eval(write_study(*state, text), &e);
        if (k < 2)
            assert_int_equal(e.min_strides, k ? 6 : 2);
        evaluate(&e, x, &r[k]);
        hw_study_eval_deinit(&e);
        assert_int_equal(r[k].outcome, HW_WALKER_COMPLETED);
    }
    /* GH2010 walks 4 s: 2 .. 5 complete strides */
    assert_true(r[0].strides >= 2 && r[0].strides < 6 && r[0].strides == r[1].strides);
    assert_true(r[0].steady && r[0].v_fall == 0.0 && r[0].v_speed > 0.0);
    /* the same walk asked for 6 strides: not walking, violation 10 (1 − min(s, D) / 6) */
    double p = r[1].D + r[1].N, P = fmin(r[1].strides, r[1].D) / 6.0;
    assert_true(!r[1].steady && r[1].v_speed == 0.0);
    assert_true(fabs(r[1].v_fall - 10.0 * (1.0 - P)) < 1e-12);
    assert_true(r[1].v_fall > 0.0 && r[1].v_fall < 10.0);
    assert_true(r[1].f[0] == 10.0 / p && r[1].f[1] == 1.0); /* objectives as a fall's */
    /* standing still (0.05 s: no stride, one touch-down at most) is the most infeasible non-fall */
    const hw_study_result *st = &r[2];
    assert_true(st->strides == 0 && !st->steady);
    assert_true(st->v_fall > r[1].v_fall && st->v_fall <= 10.0 && st->v_fall > 9.0);
}

/* constraints: {limit_work_max: ...}: the evaluation's limit work is gait/'s over the analysed
 * strides of the same run, a bound below it makes the walker infeasible by (W − bound) / bound and
 * changes nothing else, a bound above it nothing at all. */
static void test_limit_constraint(void **state)
{
    char body[2048];
    static const char *const base = "duration: 3\n"
                                    "parameters:\n"
                                    "  - {name: controllers.terms.sol_kf.kp, lower: 1.0, upper: 1.4}\n"
                                    "objectives: [one_minus_mean_R, cot_metab]\n";
    double x[1] = {1.2};
    hw_study_result r[4];
    hw_study_eval e;
    /* the run itself */
    hw_limit_work lw;
    walk_directly(&KP, x, 1, &lw);
    const double W = lw.absorbed, K = fmax(-lw.neg[0][1], -lw.neg[1][1]);
    assert_true(lw.strides >= 1 && W > 1.0 && K > 0.5);
    const double bounds[4][2] = {{-1, -1}, {0.5 * W, -1}, {-1, 0.25 * K}, {2 * W, 2 * K}};
    for (int k = 0; k < 4; k++) {
        int len = snprintf(body, sizeof body, "%s", base);
        if (bounds[k][0] > 0 && bounds[k][1] > 0)
            snprintf(body + len, sizeof body - (size_t)len,
                     "constraints: {limit_work_max: {knee: %.17g}}\n", bounds[k][1]);
        else if (bounds[k][0] > 0)
            snprintf(body + len, sizeof body - (size_t)len, "constraints: {limit_work_max: %.17g}\n",
                     bounds[k][0]);
        else if (bounds[k][1] > 0)
            snprintf(body + len, sizeof body - (size_t)len,
                     "constraints:\n  limit_work_max: {knee: %.17g}\n", bounds[k][1]);
        load_eval(write_study(*state, body), &e);
        assert_int_equal(S.lim_on, k > 0);
        evaluate(&e, x, &r[k]);
        hw_study_eval_deinit(&e);
        assert_true(r[k].steady && r[k].limit_work == W);
    }
    assert_true(r[0].v_limit == 0.0 && r[3].v_limit == 0.0);
    assert_true(r[1].v_limit == (W - 0.5 * W) / (0.5 * W));
    assert_true(r[2].v_limit == (K - 0.25 * K) / (0.25 * K));
    for (int k = 1; k < 4; k++) {
        r[k].v_limit = 0.0;
        assert_memory_equal(&r[k], &r[0], sizeof r[0]);
    }
}

/* A study file's part of the identity leaves out its top-level robust: entry, whole lines of it,
 * in every way YAML can write it, and nothing else: each text hashes as its `without` (the text
 * with the entry's lines cut; NULL: the text itself, nothing left out).  The shipped studies with
 * an entry hash as their text without its last three lines (the entry), the others as
 * hw_nsga2_hash_file; a YAML error is an error. */
static void test_identity_skips_robust(void **state)
{
    (void)state;
    static const struct {
        const char *with, *without;
    } idc[] = {
        /* block maps: at the end, in the middle; blank and comment lines among its lines; its
         * comments; blank and comment lines at column 0 after it belong to what follows */
        {"a: 1\nrobust:\n  trials: 8\n  scale: [1e-9, 1e-6]\n", "a: 1\n"},
        {"a: 1\nrobust:\n  trials: 8\n  scale: [1e-9, 1e-6]\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\nrobust:\n  trials: 8\n\n# the scales\n  scale:\n    - 1e-9\n    - 1e-6\nb: 2\n",
         "a: 1\nb: 2\n"},
        {"a: 1\nrobust:   # why\n  trials: 8\n  # more\n   \nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\nrobust:\n  trials: 8\n\n# b's\nb: 2\n", "a: 1\n\n# b's\nb: 2\n"},
        {"a: 1\nrobust:\n    trials: 8\n    scale: 1e-9\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\nrobust:\nb: 2\n", "a: 1\nb: 2\n"},
        /* flow maps: one line with a comment, continued indented and at column 0 */
        {"a: 1\nrobust: {trials: 8, scale: [1e-9]}  # c\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\nrobust: {trials: 8,\n         scale: [1e-9, 1e-6]}\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\nrobust: {trials: 8,\nscale: [1e-9,\n1e-6]}\nb: 2\n", "a: 1\nb: 2\n"},
        /* an indented root; quoted keys, a space before the colon, `? robust` */
        {"  a: 1\n  robust:\n    trials: 8\n  b: 2\n", "  a: 1\n  b: 2\n"},
        {"a: 1\n\"robust\": {trials: 8}\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\n'robust' : {trials: 8}\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\n? robust\n: {trials: 8}\nb: 2\n", "a: 1\nb: 2\n"},
        /* CRLF and CR line ends, a byte order mark, a document end marker */
        {"a: 1\r\nrobust:\r\n  trials: 8\r\n  scale: 1e-9\r\nb: 2\r\n", "a: 1\r\nb: 2\r\n"},
        {"a: 1\r\nrobust:\r\n  trials: 8\r\n\r\n  scale: 1e-9\r\nb: 2\r\n", "a: 1\r\nb: 2\r\n"},
        {"a: 1\rrobust:\r  trials: 8\rb: 2\r", "a: 1\rb: 2\r"},
        {"robust: {trials: 8}\ra: 1\r", "a: 1\r"},
        {"\xEF\xBB\xBFrobust: {trials: 8}\na: 1\n", "\xEF\xBB\xBF" "a: 1\n"},
        {"a: 1\nrobust: {trials: 8}\n...\n", "a: 1\n...\n"},
        /* not the entry: other keys with the word, strings, a block scalar, a comment, a nested
         * key; a flow-style root, where the entry shares a line with others */
        {"a: 1\nrobustness: 2\nnot_robust: 3\n", NULL},
        {"a: \"x\nrobust: y\"\nb: 2\n", NULL},
        {"a: 'x\nrobust: y'\nb: 2\n", NULL},
        {"notes: |\n  robust: 1\nb: 2\n", NULL},
        {"# robust: {trials: 8}\na: 1\n", NULL},
        {"a:\n  robust: {trials: 8}\nb: 2\n", NULL},
        {"{a: 1, robust: {trials: 8},\n b: 2}\n", NULL},
        {"{a: 1,\n robustness: 2, robust: {trials: 8}}\n", NULL},
    };
    char err[1024] = "";
    for (size_t i = 0; i < sizeof idc / sizeof idc[0]; i++) {
        const char *w = idc[i].without ? idc[i].without : idc[i].with;
        uint64_t want = hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, w, strlen(w));
        uint64_t h = HW_NSGA2_HASH_INIT;
        if (hw_study_text_hash(idc[i].with, strlen(idc[i].with), "t.yaml", 0, &h, err, sizeof err))
            fail_msg("case %zu: %s", i, err);
        if (h != want)
            fail_msg("case %zu: the hash is not that of %s", i, idc[i].without ? "the text without the "
                     "entry" : "the whole text");
    }
    /* the shipped studies */
    static const char *const shipped[] = {"data/studies/endo2012_ch3.yaml",
                                          "data/studies/endo2012_amputee.yaml",
                                          "data/studies/gh2010_reflex.yaml"};
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        size_t len;
        char *text = hwt_read_file(shipped[i], &len);
        assert_non_null(text);
        char *entry = strstr(text, "\nrobust:");
        size_t keep = entry ? (size_t)(entry + 1 - text) : len;
        if (entry) /* the entry is the file's last three lines */
            assert_non_null(strstr(entry, "\n  trials: 8\n  scale: [1.0e-13, 1.0e-9, 1.0e-6]\n"));
        assert_true(i == 2 ? entry == NULL : entry != NULL && text[len - 1] == '\n');
        uint64_t h = HW_NSGA2_HASH_INIT, whole = HW_NSGA2_HASH_INIT;
        assert_int_equal(hw_study_file_hash(shipped[i], 0, &h, err, sizeof err), 0);
        assert_true(h == hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, text, keep));
        assert_int_equal(hw_nsga2_hash_file(shipped[i], &whole, err, sizeof err), 0);
        assert_int_equal(h == whole, entry == NULL);
        free(text);
    }
    /* errors */
    uint64_t h = HW_NSGA2_HASH_INIT;
    assert_int_not_equal(hw_study_text_hash("a: [1\n", 6, "t.yaml", 0, &h, err, sizeof err), 0);
    assert_non_null(strstr(err, "t.yaml:"));
    assert_int_not_equal(hw_study_file_hash("nowhere/study.yaml", 0, &h, err, sizeof err), 0);
    assert_non_null(strstr(err, "nowhere/study.yaml"));
}

/* The identity's hash leaves out the top-level generations: entry too (the budget, recorded in the
 * checkpoint by itself), the legacy hash does not: each text hashes as its `without` (NULL: the
 * whole text) with skip_budget, and as the whole text without it (the texts without a robust:
 * entry, which both leave out). */
static void test_identity_skips_budget(void **state)
{
    (void)state;
    static const struct {
        const char *with, *without;
    } idc[] = {
        {"a: 1\ngenerations: 200\nb: 2\n", "a: 1\nb: 2\n"},
        {"generations: 4   # more\nrobust: {trials: 8}\na: 1\n", "a: 1\n"},
        {"a: 1\nrobust:\n  trials: 8\ngenerations:\n  4\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: 1\n'generations' : 4\r\nb: 2\n", "a: 1\nb: 2\n"},
        {"a: {generations: 4}\n", NULL},
        {"{a: 1, generations: 4}\n", NULL},
        {"a: 1\ngenerations_max: 4\n", NULL},
    };
    char err[1024] = "";
    for (size_t i = 0; i < sizeof idc / sizeof idc[0]; i++) {
        const char *w = idc[i].without ? idc[i].without : idc[i].with;
        uint64_t want = hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, w, strlen(w)), h = HW_NSGA2_HASH_INIT;
        if (hw_study_text_hash(idc[i].with, strlen(idc[i].with), "t.yaml", 1, &h, err, sizeof err))
            fail_msg("case %zu: %s", i, err);
        if (h != want)
            fail_msg("case %zu: the hash is not that of %s", i, idc[i].without ? idc[i].without : "the text");
        if (strstr(idc[i].with, "robust"))
            continue;
        h = HW_NSGA2_HASH_INIT;
        assert_int_equal(hw_study_text_hash(idc[i].with, strlen(idc[i].with), "t.yaml", 0, &h, err, sizeof err), 0);
        if (h != hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, idc[i].with, strlen(idc[i].with)))
            fail_msg("case %zu: the legacy hash is not that of the whole text", i);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_study),
        cmocka_unit_test_setup_teardown(test_per_kg, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_bad_studies, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_evaluate_matches_walker, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_joint_R_objectives, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_angle_bound, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_fall_scoring, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_standing_scoring, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_limit_constraint, fixture_up, fixture_down),
        cmocka_unit_test(test_identity_skips_robust),
        cmocka_unit_test(test_identity_skips_budget),
    };
    return cmocka_run_group_tests_name("study", tests, NULL, NULL);
}
