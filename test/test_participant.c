/* A walker model scaled to a participant of Table A.1 (model/walker.h hw_walker_model_load_as,
 * model/walker_participant.c): the body against the anthropometric scaling computed here from
 * Winter's fractions, the muscle lengths, moment arms, forces and stiffnesses against the model
 * file's participant-1 values times the similarity ratios (test/test_similarity.c walks them), the messages for a model without `anthropometry:` and
 * for bad participant numbers on the command line, the tables over the participants (with each
 * study's budget; `report --participants` writes the same), and
 * `optimize --participant all` killed inside a participant's study and resumed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/walker.h"
#include "report/ch3_out.h"
#include "test/util.h"

#define ENDO "data/models/endo2012_walker.yaml"

static hw_walker_model A, B;

static void rel(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol * fabs(want)))
        fail_msg("got %.12g, expected %.12g (relative tolerance %g)", got, want, tol);
}

/* Participant 5 (50.1 kg, leg 0.75 m) from the participant-1 file (81.9 kg, 0.99 m). */
static void test_scaled_participant(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&A, ENDO, NULL, err, sizeof err) != 0 ||
        hw_walker_model_load_as(&B, ENDO, NULL, 50.1, 0.75, err, sizeof err) != 0)
        fail_msg("%s", err);
    const double lam = 0.75 / 0.99, mu = 50.1 / 81.9, H = 0.75 / 0.530;
    rel(A.scale_length, 1.0, 0), rel(A.scale_mass, 1.0, 0);
    rel(B.scale_length, lam, 1e-15), rel(B.scale_mass, mu, 1e-15);
    rel(B.mass, 50.1, 1e-12);
    rel(B.anthro_leg, 0.75, 0);
    /* Winter/Dempster: thigh 0.100 M, shank 0.0465 M, thigh length 0.245 H, shank 0.246 H */
    const hw_skeleton *s = &B.skel;
    int th = hw_skeleton_body_index(s, "thigh_l"), sh = hw_skeleton_body_index(s, "shank_l");
    assert_true(th > 0 && sh > 0);
    rel(s->body[th].mass, 0.100 * 50.1, 1e-12);
    rel(s->body[sh].mass, 0.0465 * 50.1, 1e-12);
    rel(-s->body[sh].joint[1], 0.245 * H, 1e-12);
    /* standing straight, the hip is the leg length above the heel */
    double q[HW_MAX_Q] = {0}, z[HW_MAX_Q] = {0}, ph[2], pheel[2];
    hw_kin k;
    hw_kin_update(s, q, z, &k);
    const hw_point_def *hp = &s->point[hw_skeleton_point_index(s, "hip_l")],
                       *hl = &s->point[hw_skeleton_point_index(s, "heel_l")];
    hw_kin_point(s, &k, hp->body, hp->r, ph, NULL);
    hw_kin_point(s, &k, hl->body, hl->r, pheel, NULL);
    rel(ph[1] - pheel[1], 0.75, 1e-12);
    /* Froude similarity (the model's anthropometry.similarity): muscles' lengths and arms ∝ λ,
     * linear series stiffness ∝ μ/λ, Fmax ∝ μ, v_max in l_opt/s ∝ 1/√λ (in m/s ∝ √λ) */
    for (int i = 0; i < A.mus.n; i++) {
        const hw_muscle_def *a = &A.mus.m[i], *b = &B.mus.m[i];
        assert_string_equal(a->name, b->name);
        rel(b->p.l_opt, lam * a->p.l_opt, 1e-14);
        rel(b->p.l_slack, lam * a->p.l_slack, 1e-14);
        rel(b->p.k_se, mu / lam * a->p.k_se, 1e-14);
        rel(b->p.Fmax, mu * a->p.Fmax, 1e-14);
        rel(b->p.v_max, sqrt(lam) * a->p.v_max, 1e-14);
        rel(b->g.j[0].r, lam * a->g.j[0].r, 1e-14);
    }
    rel(B.mus.m[hw_muscle_index(&B.mus, "AP_l")].p.l_opt, 0.024832024371548585 * lam, 1e-14);
    /* clutches: linear arms ∝ λ, rotary signs ±1; N·m/rad stiffnesses ∝ μλ, N/m ones ∝ μ/λ */
    for (int i = 0; i < A.secs.n; i++) {
        const hw_sec_def *a = &A.secs.sec[i], *b = &B.secs.sec[i];
        rel(b->k, (a->nj == 1 ? mu * lam : mu / lam) * a->k, 1e-14);
        for (int j = 0; j < a->nj; j++)
            rel(b->R[j], (a->nj == 1 ? 1.0 : lam) * a->R[j], 1e-14);
    }
    int akp = hw_sec_index(&B.secs, "AKP_l"), ad = hw_sec_index(&B.secs, "AD_l");
    rel(B.secs.sec[akp].k, 81.90000000000002 * mu / lam, 1e-12);
    rel(fabs(B.secs.sec[akp].R[0]), 0.0495 * lam, 1e-12);
    rel(fabs(B.secs.sec[ad].R[0]), 1.0, 0);
    int lig = hw_spring_index(&B.secs, "lig_l");
    rel(B.secs.spring[lig].k, mu * lam * A.secs.spring[lig].k, 1e-14);
    rel(B.secs.spring[lig].bound, A.secs.spring[lig].bound, 0);
    /* Achilles, Eq. 2.4 for the participant: k = Y·CSA/l, CSA = 46 mm² × M/71.3, l = 0.2 m × H/1.67 */
    const hw_junction_def *j = &B.secs.junction[hw_junction_index(&B.secs, "achilles_l")];
    const double l_a = 0.20 * H / 1.67, k_a = 1.2e9 * 46e-6 * 50.1 / 71.3 / l_a;
    rel(j->l_achilles, l_a, 1e-3); /* the file's height 1.868 m is 0.99/0.530 to 4 digits */
    rel(j->k_achilles, k_a, 1e-3);
    rel(j->r_ankle, 0.0495 * lam, 1e-12);
    rel(B.fall_height, 0.495 * lam, 1e-14);
    /* ground: GH2010 k_y = M g / (0.01 m × λ): the participant's weight over a scaled sink */
    rel(B.contact.pt[0].gh.k_y / A.contact.pt[0].gh.k_y, mu / lam, 1e-12);
    rel(B.contact.pt[0].gh.v_y / A.contact.pt[0].gh.v_y, sqrt(lam), 1e-12);
    /* a walk of the scaled model starts (its initial state is consistent) */
    hw_walker w;
    B.duration = 0.05;
    assert_int_equal(hw_walker_init(&w, &B, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_true(w.t_end > 0.049);
    hw_walker_deinit(&w);
}

static void test_bad_participants(void **state)
{
    (void)state;
    char err[1024] = "", out[8192];
    assert_true(hw_walker_model_load_as(&B, "data/models/gh2010.yaml", NULL, 60, 0.9, err, sizeof err) < 0);
    assert_non_null(strstr(err, "anthropometry"));
    assert_non_null(strstr(err, "gh2010.yaml:"));
    assert_true(hw_walker_model_load_as(&B, ENDO, NULL, 5, 0.9, err, sizeof err) < 0);
    assert_non_null(strstr(err, "expected 20..300 kg"));
    const char *bad[] = {"0", "10", "x", "1.5", "-1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char args[256];
        snprintf(args, sizeof args, "simulate --model " ENDO " --participant %s --duration 0.01 --quiet", bad[i]);
        assert_int_equal(hwt_run(args, out, sizeof out), 2);
        assert_non_null(strstr(out, "expected a participant number 1..9"));
        snprintf(args, sizeof args, "optimize --study data/studies/endo2012_ch3.yaml --participant %s --out /nonexistent/x", bad[i]);
        assert_int_equal(hwt_run(args, out, sizeof out), 2);
        assert_non_null(strstr(out, "expected a participant number 1..9"));
    }
    assert_int_equal(hwt_run("simulate --participant 3 --duration 0.01 --quiet", out, sizeof out), 1);
    assert_non_null(strstr(out, "anthropometry"));
}

/* Tables over the participants from their ch3_measures.csv: the model mean ± SD recomputed here,
 * a study without an optimum listed and left out, the thesis's recomputed means beside its printed
 * ones. */
static void test_tables_over_participants(void **state)
{
    (void)state;
    char dir[256], path[2048], err[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3all"), 0);
    const double speed[3] = {1.21, 1.30, NAN};
    const char *dirs[3];
    char dd[3][300];
    int ids[3] = {1, 2, 3};
    for (int p = 0; p < 3; p++) {
        snprintf(dd[p], sizeof dd[p], "%s/p%d", dir, ids[p]);
        dirs[p] = dd[p];
        snprintf(path, sizeof path, "mkdir -p %s/optimal", dd[p]);
        assert_int_equal(system(path), 0);
        if (!isfinite(speed[p]))
            continue; /* participant 3: no optimum */
        snprintf(path, sizeof path, "%s/optimal/ch3_measures.csv", dd[p]);
        char text[256];
        snprintf(text, sizeof text, "key,value\nspeed,%.17g\nr_hip_torque,%g\n", speed[p], 0.5 + p);
        assert_int_equal(hwt_write_file(path, text), 0);
    }
    /* participant 1's budget from its summary.json; participant 2 has none */
    snprintf(path, sizeof path, "%s/summary.json", dd[0]);
    assert_int_equal(hwt_write_file(path, "{\"nsga2\": {\"population\": 100, \"generations\": 40, "
                                          "\"seed\": 1}, \"evaluations\": 4100}\n"), 0);
    assert_int_equal(hw_ch3_participants_write(dir, dirs, ids, 3, "data/endo2012", err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/comparison.md", dir);
    char *cmp = hwt_read_file(path, NULL);
    assert_non_null(cmp);
    assert_non_null(strstr(cmp, "- participant 1: population 100 × 40 generations, seed 1, 4100 evaluations\n"));
    assert_non_null(strstr(cmp, "- participant 2: budget unknown"));
    assert_non_null(strstr(cmp, "- participant 3: budget unknown"));
    assert_non_null(strstr(cmp, "no optimum (no walker in the speed window): left out of the means\n"));
    free(cmp);
    snprintf(path, sizeof path, "%s/table3_2.csv", dir);
    char *csv = hwt_read_file(path, NULL);
    assert_non_null(csv);
    const char *row = strstr(csv, "\nmean_sd,");
    assert_non_null(row);
    double mean = strtod(row + 9, NULL);
    rel(mean, 0.5 * (1.21 + 1.30), 1e-9);
    const char *sd = strchr(row + 9, ',');
    rel(strtod(sd + 1, NULL), fabs(1.30 - 1.21) / sqrt(2.0), 1e-9);
    free(csv);
    snprintf(path, sizeof path, "%s/table3_4.md", dir);
    char *md = hwt_read_file(path, NULL);
    assert_non_null(strstr(md, "| 3 | no optimum |"));
    assert_non_null(strstr(md, "0.10; its nine values give 0.18"));
    /* the thesis's hip torque R: printed 0.46 ± 0.10, from its nine values 0.456 ± 0.183 */
    assert_non_null(strstr(md, "0.456 ± 0.183"));
    free(md);
    hwt_rmtree(dir);
}

/* `optimize --participant all` on a tiny study of the Endo walker (population 4, 1 generation, 0.4 s
 * walks; ~1 s per participant): SIGKILLed as soon as participant 4's study has checkpointed its
 * first generation, then run again with --resume.  Participants 1-3 had finished: they are not run
 * again (the message, and their summary.json untouched); participant 4 resumes from its checkpoint;
 * every participant's study files and the tables over the participants equal those of an
 * uninterrupted run. */
static void test_all_kill_and_resume(void **state)
{
    (void)state;
    char dir[256], study[400], ref[400], cut[400], p4[420], args[2048], path[600], cwd[1024], b4[600];
    static char out[65536];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3allr"), 0);
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(study, sizeof study, "%s/tiny.yaml", dir);
    char text[2048];
    snprintf(text, sizeof text,
             "name: tiny_endo\nmodel: %s/" ENDO "\nduration: 0.4\nspeed_window: [0.5, 3.0]\n"
             "parameters:\n"
             "  - {name: \"secs.KE_$leg.stiffness\", lower: 0.01, upper: 15.0, start: 2.4615, per_kg: true}\n"
             "  - {name: controllers.terms.ap_f.kp, lower: 0.0, upper: 3.0, start: 1.2}\n"
             "objectives: [cot_metab, one_minus_mean_R]\npopulation: 4\ngenerations: 1\nseed: 5\n", cwd);
    assert_int_equal(hwt_write_file(study, text), 0);
    snprintf(ref, sizeof ref, "%s/ref", dir);
    snprintf(cut, sizeof cut, "%s/cut", dir);
    snprintf(p4, sizeof p4, "%s/p4", cut);
    snprintf(args, sizeof args, "optimize --study %s --participant all --workers 0 --quiet --out %s", study, ref);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    const char *argv[] = {"optimize", "--study", study, "--participant", "all", "--workers", "0", "--quiet",
                          "--out", cut, NULL};
    const int gen = hwt_kill_after_checkpoint(argv, p4, 0, 1, 120000);
    assert_true(gen >= 0);
    struct stat st1, st2;
    for (int p = 1; p <= 3; p++) {
        snprintf(path, sizeof path, "%s/p%d/summary.json", cut, p);
        assert_int_equal(stat(path, &st1), 0);
    }
    snprintf(path, sizeof path, "%s/summary.json", p4);
    assert_int_not_equal(stat(path, &st1), 0); /* killed inside participant 4 */
    snprintf(path, sizeof path, "%s/p5", cut);
    assert_int_not_equal(stat(path, &st1), 0);
    snprintf(path, sizeof path, "%s/table3_2.csv", cut);
    assert_int_not_equal(stat(path, &st1), 0);
    snprintf(path, sizeof path, "%s/p1/summary.json", cut);
    assert_int_equal(stat(path, &st1), 0);
    char *s1 = hwt_read_file(path, NULL);
    sleep(1); /* a rewrite would show in the modification time */
    snprintf(args, sizeof args, "optimize --study %s --participant all --workers 0 --resume --out %s", study, cut);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    for (int p = 1; p <= 3; p++) {
        char want[600];
        snprintf(want, sizeof want, "participant %d: finished in %s/p%d; not run again", p, cut, p);
        if (!strstr(out, want))
            fail_msg("'%s' not in the output:\n%s", want, out);
    }
    assert_null(strstr(out, "participant 4: finished"));
    /* participant 4 continued after its checkpointed generation 0 (its progress has no generation 0
     * line), participant 5 started afresh */
    const char *a4 = strstr(out, "participant 4 of 9"), *a5 = strstr(out, "participant 5 of 9");
    assert_true(a4 && a5 && a4 < a5);
    const char *g0 = strstr(a4, "gen 0/1");
    assert_true(g0 && g0 > a5);
    assert_int_equal(stat(path, &st2), 0);
    assert_true(st1.st_mtime == st2.st_mtime);
    char *s2 = hwt_read_file(path, NULL);
    assert_string_equal(s1, s2);
    free(s1);
    free(s2);
    static const char *const study_files[] = {"front.csv", "evaluations.csv", "archive.csv", "log.csv",
                                              "checkpoint.txt", "fig3_5_walkers.csv"};
    for (int p = 1; p <= 9; p++)
        for (size_t k = 0; k < sizeof study_files / sizeof study_files[0]; k++) {
            char a[700], b[700];
            snprintf(a, sizeof a, "%s/p%d/%s", ref, p, study_files[k]);
            snprintf(b, sizeof b, "%s/p%d/%s", cut, p, study_files[k]);
            char *x = hwt_read_file(a, NULL), *y = hwt_read_file(b, NULL);
            if (!x || !y || strcmp(x, y) != 0)
                fail_msg("%s and %s differ", a, b);
            free(x);
            free(y);
        }
    static const char *const tables[] = {"table3_2.csv", "table3_3.csv", "table3_4.csv", "table3_5.csv",
                                         "table3_6.csv", "comparison.md"};
    for (size_t k = 0; k < sizeof tables / sizeof tables[0]; k++) {
        char a[700], b[700];
        snprintf(a, sizeof a, "%s/%s", ref, tables[k]);
        snprintf(b, sizeof b, "%s/%s", cut, tables[k]);
        char *x = hwt_read_file(a, NULL), *y = hwt_read_file(b, NULL);
        assert_non_null(x);
        if (!y || strcmp(x, y) != 0)
            fail_msg("%s and %s differ", a, b);
        free(x);
        free(y);
    }
    /* `report --participants` over the same folders writes the same tables, and comparison.md
     * gives each study's budget, the study file's population 4, 1 generation, seed 5 */
    snprintf(b4, sizeof b4, "%s/comparison.md", ref);
    char *before = hwt_read_file(b4, NULL);
    assert_non_null(before);
    assert_non_null(strstr(before, "- participant 9: population 4 × 1 generations, seed 5, 8 evaluations"));
    snprintf(path, sizeof path, "%s/table3_3.csv", ref);
    assert_int_equal(remove(path), 0);
    snprintf(args, sizeof args, "report --participants %s", ref);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "Tables 3.2-3.6 over 9 participants"));
    char *after = hwt_read_file(b4, NULL);
    assert_non_null(after);
    assert_string_equal(before, after);
    free(before);
    free(after);
    assert_int_equal(stat(path, &st1), 0);
    snprintf(args, sizeof args, "report --participants %s/p1", ref);
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "no participant study folders"));
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scaled_participant),
        cmocka_unit_test(test_bad_participants),
        cmocka_unit_test(test_tables_over_participants),
        cmocka_unit_test(test_all_kill_and_resume),
    };
    return cmocka_run_group_tests_name("participant", tests, NULL, NULL);
}
