/* `hillwalk optimize --starts PARAMS` (study/study.h hw_study_set_starts): the initial population
 * seeded from a params file instead of the study file's starts, on a tiny study of the Endo walker
 * (2 parameters, population 4, 1 generation, 0.2 s walks):
 *  - the first evaluation is the file's values exactly; for participant 5 they are the values
 *    written for the model's own body (participant 1) scaled as the model scales (a rotary clutch
 *    stiffness × μλ, a reflex gain unscaled); a parameter the file does not name keeps the study's
 *    start;
 *  - the starts are part of the checkpoint's identity: a --resume with other starts is refused;
 *  - a whole walker's file seeds the free names when its other names hold the study's values;
 *    a study's base params are scaled for a participant as the starts are;
 *  - a missing file, a name that is neither a free parameter nor at the study's value, a value
 *    outside its bounds (as written, or once scaled to the participant) get "file:line: ..." and
 *    exit 1;
 *  - the shipped nine-participant study files hold their participant-1 optimum scaled to each of
 *    the nine bodies inside their bounds, which the participant-1 study's bounds do not. */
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

#include "gait/refdata.h"
#include "study/study.h"
#include "test/util.h"

static char dir[256], study[400], study_pd[400];

static int setup(void **state)
{
    (void)state;
    char cwd[1024], text[2048];
    if (hwt_mkdtemp(dir, sizeof dir, "starts") != 0 || !getcwd(cwd, sizeof cwd))
        return -1;
    snprintf(study, sizeof study, "%s/tiny.yaml", dir);
    snprintf(text, sizeof text,
             "name: tiny_starts\nmodel: %s/data/models/endo2012_walker.yaml\nduration: 0.2\n"
             "speed_window: [0.5, 3.0]\n"
             "parameters:\n"
             "  - {name: \"secs.KE_$leg.stiffness\", lower: 0.01, upper: 15.0, start: 2.4615, per_kg: true}\n"
             "  - {name: controllers.terms.ap_f.kp, lower: 0.0, upper: 3.0, start: 1.2}\n"
             "objectives: [cot_metab, one_minus_mean_R]\npopulation: 4\ngenerations: 1\nseed: 5\n"
             "seeding: {fraction: 0.25, spread: 0.05}\n", cwd);
    if (hwt_write_file(study, text) != 0)
        return -1;
    /* the same study on base params that set a value of the model's (the ankle swing PD's
     * stiffness, a joint torque gain: × μλ for another body) */
    char pd[400];
    snprintf(pd, sizeof pd, "%s/pd.yaml", dir);
    snprintf(study_pd, sizeof study_pd, "%s/tiny_pd.yaml", dir);
    if (hwt_write_file(pd, "set:\n  controllers.terms.ankle_pd.kp: -20\n") != 0)
        return -1;
    char *p = strstr(text, "duration:");
    char text_pd[2400];
    snprintf(text_pd, sizeof text_pd, "%.*sparams: pd.yaml\n%s", (int)(p - text), text, p);
    return hwt_write_file(study_pd, text_pd);
}

static int teardown(void **state)
{
    (void)state;
    hwt_rmtree(dir);
    return 0;
}

/* The parameter values of evaluations.csv's first row (generation 0, index 0). */
static void first_row(const char *out, double *x)
{
    char path[600];
    snprintf(path, sizeof path, "%s/evaluations.csv", out);
    char *csv = hwt_read_file(path, NULL);
    assert_non_null(csv);
    const char *row = strstr(csv, "\n0,0,");
    assert_non_null(row);
    const char *p = row + 1;
    for (int k = 0; k < 4; k++) /* generation, index, status, outcome */
        p = strchr(p, ',') + 1;
    x[0] = strtod(p, NULL);
    x[1] = strtod(strchr(p, ',') + 1, NULL);
    free(csv);
}

static void write_starts(const char *name, const char *body)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    assert_int_equal(hwt_write_file(path, body), 0);
}

static void test_seeded(void **state)
{
    (void)state;
    char args[2048], out[8192];
    static char big[65536];
    double x[2];
    write_starts("s1.yaml", "# the model's own body\nset:\n  secs.KE_$leg.stiffness: 200\n"
                            "  controllers.terms.ap_f.kp: 1.5\n");
    write_starts("s2.yaml", "set:\n  secs.KE_$leg.stiffness: 210\n");
    /* the model as written: the values themselves */
    snprintf(args, sizeof args, "optimize --study %s --starts %s/s1.yaml --workers 0 --quiet --out %s/a",
             study, dir, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 0);
    snprintf(out, sizeof out, "%s/a", dir);
    first_row(out, x);
    assert_true(x[0] == 200.0 && x[1] == 1.5);
    /* participant 5: the rotary stiffness × μλ, the gain as written; one name only: the other
     * parameter keeps the study's start */
    const double lam = 0.75 / 0.99, mu = 50.1 / 81.9;
    snprintf(args, sizeof args,
             "optimize --study %s --participant 5 --starts %s/s2.yaml --workers 0 --quiet --out %s/b",
             study, dir, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 0);
    snprintf(out, sizeof out, "%s/b", dir);
    first_row(out, x);
    if (!(fabs(x[0] - 210.0 * mu * lam) < 1e-9 * 210.0))
        fail_msg("participant 5's seed %.12g, expected 210 × μλ = %.12g", x[0], 210.0 * mu * lam);
    assert_true(x[1] == 1.2);
    /* the starts are in the identity: another file's values refuse the resume */
    snprintf(args, sizeof args,
             "optimize --study %s --participant 5 --starts %s/s1.yaml --workers 0 --quiet --resume "
             "--out %s/b", study, dir, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 1);
    assert_non_null(strstr(big, "starts: checkpoint"));
    /* and the same starts resume (nothing left to run) */
    snprintf(args, sizeof args,
             "optimize --study %s --participant 5 --starts %s/s2.yaml --workers 0 --quiet --resume "
             "--out %s/b", study, dir, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 0);
    /* without --starts the identity has no starts field: a run with them does not resume it */
    snprintf(args, sizeof args, "optimize --study %s --workers 0 --quiet --resume --out %s/a", study, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 1);
}

/* The study file's own `seeding: {starts: PARAMS}` (relative to the study file) seeds as --starts
 * does, and --starts replaces it; a missing file names the study's line. */
static void test_study_starts(void **state)
{
    (void)state;
    char args[2048], text[4096], path[600], out[1024];
    static char big[65536];
    double x[2];
    write_starts("s3.yaml", "set:\n  secs.KE_$leg.stiffness: 220\n  controllers.terms.ap_f.kp: 1.25\n");
    char *base = hwt_read_file(study, NULL);
    assert_non_null(base);
    snprintf(path, sizeof path, "%s/own.yaml", dir);
    snprintf(text, sizeof text, "%s", base);
    char *seeding = strstr(text, "seeding: {fraction: 0.25, spread: 0.05}");
    assert_non_null(seeding);
    snprintf(seeding, sizeof text - (size_t)(seeding - text),
             "seeding: {fraction: 0.25, spread: 0.05, starts: s3.yaml}\n");
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "optimize --study %s --workers 0 --quiet --out %s/c", path, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 0);
    snprintf(out, sizeof out, "%s/c", dir);
    first_row(out, x);
    assert_true(x[0] == 220.0 && x[1] == 1.25);
    snprintf(args, sizeof args, "optimize --study %s --starts %s/s2.yaml --workers 0 --quiet --out %s/d",
             path, dir, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 0);
    snprintf(out, sizeof out, "%s/d", dir);
    first_row(out, x);
    assert_true(x[0] == 210.0 && x[1] == 1.25); /* s2 names KE only: ap_f keeps the study's file */
    snprintf(seeding, sizeof text - (size_t)(seeding - text),
             "seeding: {fraction: 0.25, spread: 0.05, starts: gone.yaml}\n");
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "optimize --study %s --workers 0 --quiet --out %s/e", path, dir);
    assert_int_equal(hwt_run(args, big, sizeof big), 1);
    snprintf(out, sizeof out, "%s:%d: seeding: starts: ", path, 12);
    if (!strstr(big, out) || !strstr(big, "gone.yaml"))
        fail_msg("output '%s' (expected '%s... gone.yaml')", big, out);
    free(base);
}

static void test_bad_starts(void **state)
{
    (void)state;
    static const struct {
        const char *file, *body, *participant, *want;
        int line;
    } bad[] = {
        /* a name the study does not free, with another value than the study's model's */
        {"u.yaml", "set:\n  secs.KE_$leg.stiffness: 200\n  controllers.terms.ap_l.kp: 1\n", "",
         "'controllers.terms.ap_l.kp' = 1 is not a parameter of the study", 3},
        {"k.yaml", "set:\n  secs.KE_$leg.stiffness: 200\n  controllers.terms.no_such.kp: 1\n", "",
         "no_such", 3},
        {"o.yaml", "set:\n  controllers.terms.ap_f.kp: 3.5\n", "", "outside its bounds [0, 3]", 2},
        /* inside participant 1's bounds (≥ 0.819 N·m/rad), × μλ = 0.417 below participant 5's
         * 0.01 × 50.1 = 0.501 */
        {"s.yaml", "set:\n  secs.KE_$leg.stiffness: 0.9\n", "--participant 5",
         "(for participant 5: 50.1 kg, leg 0.75 m) outside its bounds", 2},
        {"n.yaml", "set:\n  secs.KE_$leg.stiffness: -1\n", "", "expected a value > 0", 2},
        {"t.yaml", "sett:\n  secs.KE_$leg.stiffness: 1\n", "", "the starts file", 1},
    };
    char args[2048], want[700];
    static char out[65536];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_starts(bad[i].file, bad[i].body);
        snprintf(args, sizeof args, "optimize --study %s %s --starts %s/%s --quiet --out %s/bad%zu",
                 study, bad[i].participant, dir, bad[i].file, dir, i);
        int st = hwt_run(args, out, sizeof out);
        snprintf(want, sizeof want, "%s/%s:%d: ", dir, bad[i].file, bad[i].line);
        if (st != 1 || !strstr(out, want) || !strstr(out, bad[i].want))
            fail_msg("case %zu: exit %d, output '%s' (expected exit 1, '%s...%s')", i, st, out,
                     want, bad[i].want);
    }
    snprintf(args, sizeof args, "optimize --study %s --starts %s/none.yaml --quiet --out %s/bad9",
             study, dir, dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "none.yaml"));
    assert_int_equal(hwt_run("optimize --study x --out y --starts", out, sizeof out), 2);
}

/* A starts file may describe a whole walker (another study's optimal.yaml): a name the study does
 * not free is accepted when it holds the study model's own value (to the bit), and the free ones
 * seed as usual; test_bad_starts refuses another value. */
static void test_whole_walker_starts(void **state)
{
    (void)state;
    static hw_walker_model m;
    char err[1024], body[512], args[2048], out[600];
    static char big[65536];
    double ap_l, x[2];
    assert_int_equal(hw_walker_model_load(&m, "data/models/endo2012_walker.yaml", NULL, err,
                                          sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&m, "controllers.terms.ap_l.kp", &ap_l, err, sizeof err), 0);
    snprintf(body, sizeof body, "set:\n  secs.KE_$leg.stiffness: 200\n  controllers.terms.ap_l.kp: "
             "%.17g\n  controllers.terms.ap_f.kp: 1.25\n  run.duration: 20\n", ap_l);
    write_starts("w.yaml", body);
    snprintf(args, sizeof args, "optimize --study %s --starts %s/w.yaml --workers 0 --quiet --out %s/w",
             study, dir, dir);
    if (hwt_run(args, big, sizeof big) != 0)
        fail_msg("%s", big);
    snprintf(out, sizeof out, "%s/w", dir);
    first_row(out, x);
    assert_true(x[0] == 200.0 && x[1] == 1.25);
}

/* A study's base params are written for the model file's own body, as the starts are: for a
 * participant every evaluation's model has them scaled as the model scales its own values, and
 * optimal.yaml writes them as that model holds them (absolute, as its free parameters). */
static void test_base_params_scale(void **state)
{
    (void)state;
    static hw_study s;
    static hw_walker_model m, ref;
    char err[1024], args[4096], path[1200];
    static char big[65536];
    const double lam = 0.75 / 0.99, mu = 50.1 / 81.9;
    double kp, kp_ref;
    assert_int_equal(hw_study_load(&s, study_pd, err, sizeof err), 0);
    assert_int_equal(hw_study_model_load(&s, &m, err, sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&m, "controllers.terms.ankle_pd.kp", &kp, err, sizeof err), 0);
    assert_true(kp == -20.0);
    assert_int_equal(hw_study_load_as(&s, study_pd, 5, 50.1, 0.75, err, sizeof err), 0);
    assert_int_equal(hw_study_model_load(&s, &m, err, sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&m, "controllers.terms.ankle_pd.kp", &kp, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/pd.yaml", dir);
    assert_int_equal(hw_walker_model_load_as_base_params(&ref, "data/models/endo2012_walker.yaml",
                                                         path, 50.1, 0.75, err, sizeof err), 0);
    assert_int_equal(hw_walker_get_param(&ref, "controllers.terms.ankle_pd.kp", &kp_ref, err,
                                         sizeof err), 0);
    assert_memory_equal(&kp, &kp_ref, sizeof kp);
    /* 1e-12: the loader's factors are products of a few doubles, a few ulps from μλ */
    if (!(fabs(kp - -20.0 * mu * lam) < 1e-12 * 20.0))
        fail_msg("participant 5's swing PD k_p %.17g, expected -20 × μλ = %.17g", kp,
                 -20.0 * mu * lam);
    /* end to end: a study on the model-PD optimum as its base params and its starts, two of its
     * values free, for participant 2 (whose scaled optimum walks in the window): its optimal.yaml
     * gives a value it does not free as participant 2's model holds it */
    char text[4096], cwd[900], opt[1000], line[160];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(opt, sizeof opt, "%s/data/params/endo2012_p1_model_pd_optimal.yaml", cwd);
    snprintf(text, sizeof text,
             "name: tiny_base\nmodel: %s/data/models/endo2012_walker.yaml\nparams: %s\n"
             "parameters:\n"
             "  - {name: \"secs.KE_$leg.stiffness\", lower: 0.01, upper: 15.0, per_kg: true}\n"
             "  - {name: controllers.terms.ap_f.kp, lower: 0.0, upper: 3.0}\n"
             "objectives: [cot_metab, one_minus_mean_R]\npopulation: 4\ngenerations: 1\nseed: 5\n"
             "seeding: {fraction: 0.25, spread: 0.05, starts: %s}\n", cwd, opt, opt);
    snprintf(path, sizeof path, "%s/tiny_base.yaml", dir);
    assert_int_equal(hwt_write_file(path, text), 0);
    snprintf(args, sizeof args, "optimize --study %s --participant 2 --workers 0 --quiet --out %s/p2",
             path, dir);
    if (hwt_run(args, big, sizeof big) != 0)
        fail_msg("%s", big);
    assert_int_equal(hw_walker_model_load_as_base_params(&ref, "data/models/endo2012_walker.yaml",
                                                         opt, 57.2, 0.90, err, sizeof err), 0);
    double ad;
    assert_int_equal(hw_walker_get_param(&ref, "secs.AD_$leg.stiffness", &ad, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/p2/optimal.yaml", dir);
    char *y = hwt_read_file(path, NULL);
    if (!y)
        fail_msg("no %s: participant 2's scaled optimum did not walk in the window", path);
    snprintf(line, sizeof line, "  secs.AD_$leg.stiffness: %.17g\n", ad);
    if (!strstr(y, line))
        fail_msg("%s has no line '%s':\n%s", path, line, y);
    free(y);
}

/* Participant 1's optimum scaled to each participant of Table A.1 lies in the bounds of the
 * nine-participant study of its walker (optimize --starts accepts it); in endo2012_ch3.yaml's
 * bounds the HE series stiffness (× μ/λ, per kg × 1/λ) of participants 2–9 is above 15 000 N/m/kg. */
static void test_nine_bounds(void **state)
{
    (void)state;
    static const struct {
        const char *study, *optimum;
        int fits; /* the scaled optimum lies in the bounds of participants 2-9 */
    } c[] = {
        {"data/studies/endo2012_ch3_nine.yaml", "data/params/endo2012_p1_model_pd_optimal.yaml", 1},
        {"data/studies/endo2012_ch3_nine_spec_ap.yaml", "data/params/endo2012_spec_ap_p1_optimal.yaml", 1},
        {"data/studies/endo2012_ch3.yaml", "data/params/endo2012_p1_optimal.yaml", 0},
    };
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    char err[1024];
    assert_int_equal(hw_refdata_participants_load("data/participants.csv", pp, HW_MAX_PARTICIPANTS,
                                                  &np, err, sizeof err), 0);
    assert_int_equal(np, 9);
    static hw_study s;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
        for (int k = 0; k < np; k++) {
            assert_int_equal(hw_study_load_as(&s, c[i].study, pp[k].id, pp[k].mass,
                                              pp[k].leg_length, err, sizeof err), 0);
            int st = hw_study_set_starts(&s, c[i].optimum, err, sizeof err);
            if (c[i].fits || pp[k].id == 1) {
                if (st != 0)
                    fail_msg("%s, participant %d: %s", c[i].study, pp[k].id, err);
            } else if (st != HW_ERR_INVALID || !strstr(err, "start 'muscles.list.HE_$leg.k_se'")) {
                fail_msg("%s, participant %d: status %d, '%s' (expected HE k_se out of bounds)",
                         c[i].study, pp[k].id, st, err);
            }
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seeded),
        cmocka_unit_test(test_study_starts),
        cmocka_unit_test(test_bad_starts),
        cmocka_unit_test(test_whole_walker_starts),
        cmocka_unit_test(test_base_params_scale),
        cmocka_unit_test(test_nine_bounds),
    };
    return cmocka_run_group_tests_name("starts", tests, setup, teardown);
}
