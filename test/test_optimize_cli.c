/* `hillwalk optimize` on a tiny GH2010 study (population 8, 2 generations, 3 s walks):
 *  - it runs end to end: every result file, the optimum's run folder, an optimum that is the best-R
 *    walker of archive.csv inside the COT band, re-simulated identically from optimal.yaml; the
 *    first evaluation is the starts exactly; the optimum's comparison.md holds every Chapter 3 table
 *    (those of the three individuals too);
 *  - the front and every record file are byte-identical with 1 and 2 worker processes;
 *  - a run killed by SIGKILL inside a generation (serial evaluator) and resumed with --resume ends
 *    with the same files; a --resume of another study run (seed, duration) and an overwrite without
 *    --force are refused (exit 1), --force starts afresh;
 *  - --extend continues the run to a larger budget with the files of a fresh run of that budget
 *    (also with another worker count, and after a SIGKILL during the extension); a smaller budget
 *    and another run are refused;
 *  - a re-choice replaces the individuals' run folders, and the tables read only the present choice;
 *  - bad study files get file:line messages and exit 1, usage errors exit 2. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "report/ch3_out.h"
#include "study/internal.h"
#include "test/util.h"

typedef struct fixture {
    char dir[256];      /* temporary folder */
    char study[512];    /* the tiny study file */
    char ref_out[512];  /* the reference run (1 worker) */
} fixture;

static const char *const STUDY_BODY =
    "duration: 3\n"
    "speed_window: [1.0, 1.5]\n"
    "parameters:\n"
    "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
    "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
    "  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
    "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6, start: 0.5}\n"
    "objectives: [cot_metab, one_minus_mean_R]\n"
    "population: 8\n"
    "generations: 2\n"
    "seed: 3\n"
    "seeding: {fraction: 0.25, spread: 0.05}\n";

static int run(const char *args, char *out, size_t n)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "optimize %s", args);
    return hwt_run(cmd, out, n);
}

static char *slurp(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return hwt_read_file(p, NULL);
}

static int file_exists(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct stat st;
    return stat(p, &st) == 0 && st.st_size > 0;
}

static int write_study(const char *path, const char *body)
{
    char cwd[2048], text[8192];
    if (!getcwd(cwd, sizeof cwd))
        return -1;
    snprintf(text, sizeof text, "model: %s/data/models/gh2010.yaml\n%s", cwd, body);
    return hwt_write_file(path, text);
}

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f || hwt_mkdtemp(f->dir, sizeof f->dir, "optimize_cli") != 0)
        return -1;
    snprintf(f->study, sizeof f->study, "%s/tiny.yaml", f->dir);
    snprintf(f->ref_out, sizeof f->ref_out, "%s/w1", f->dir);
    if (write_study(f->study, STUDY_BODY) != 0)
        return -1;
    char args[2048], out[16384];
    snprintf(args, sizeof args, "--study %s --workers 1 --out %s", f->study, f->ref_out);
    int st = run(args, out, sizeof out);
    if (st != 0) {
        fprintf(stderr, "reference run: exit %d\n%s\n", st, out);
        return -1;
    }
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    if (f)
        hwt_rmtree(f->dir);
    free(f);
    return 0;
}

static int lines_of(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

static void test_end_to_end(void **state)
{
    fixture *f = *state;
    const char *d = f->ref_out;
    const char *files[] = {"front.csv", "archive.csv", "evaluations.csv", "log.csv", "optimal.yaml",
                           "summary.json", "checkpoint.txt", "optimal/summary.json",
                           "optimal/report.html", "optimal/gait_cycle.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        if (!file_exists(d, files[i]))
            fail_msg("%s/%s missing", d, files[i]);
    char *ev = slurp(d, "evaluations.csv"), *log = slurp(d, "log.csv"), *js = slurp(d, "summary.json");
    assert_int_equal(lines_of(ev), 1 + 24); /* 8 + 8 + 8 evaluations */
    assert_int_equal(lines_of(log), 1 + 3); /* generations 0, 1, 2 */
    /* the first individual is seeded at the starts exactly */
    const char *row1 = strchr(ev, '\n') + 1;
    assert_int_equal(strncmp(row1, "0,0,ok,", 7), 0);
    assert_non_null(strstr(row1, ",1.2,1.1000000000000001,1.2,0.5,"));
    assert_non_null(strstr(js, "\"evaluations\": 24"));
    assert_non_null(strstr(js, "\"resimulation_identical\": true"));
    assert_non_null(strstr(js, "\"cot_in_band\": true"));

    /* the optimum is the best-R walker of archive.csv in the speed window with COT in the band */
    static hw_study s;
    char err[1024] = "", path[1024];
    assert_int_equal(hw_study_load(&s, f->study, err, sizeof err), 0);
    hw_study_rows rows;
    snprintf(path, sizeof path, "%s/archive.csv", d);
    assert_int_equal(hw_study_csv_load(path, &s, &rows, err, sizeof err), 0);
    int walkers = 0, best = -1;
    for (int i = 0; i < rows.n; i++) {
        const double *v = rows.row[i].v;
        double cv = v[hw_study_col_cv(&s)], R = v[hw_study_col_aux(&s, 13)],
               cot = v[hw_study_col_aux(&s, 8)];
        assert_int_equal(rows.row[i].outcome, HW_WALKER_COMPLETED);
        walkers++;
        if (cv == 0 && cot >= 0.19 && cot <= 0.28 &&
            (best < 0 || R > rows.row[best].v[hw_study_col_aux(&s, 13)]))
            best = i;
    }
    char want[128];
    snprintf(want, sizeof want, "\"walkers\": %d", walkers);
    assert_non_null(strstr(js, want));
    assert_true(best >= 0);
    char *yaml = slurp(d, "optimal.yaml");
    for (int j = 0; j < s.nvar; j++) {
        snprintf(want, sizeof want, "  %s: %.17g\n", s.var[j].key, rows.row[best].v[j]);
        if (!strstr(yaml, want))
            fail_msg("optimal.yaml lacks '%s'", want);
    }
    assert_non_null(strstr(yaml, "  run.duration: 3\n"));
    hw_study_rows_free(&rows);
    /* the optimum's comparison.md has every Chapter 3 table: 3.2-3.7 and 3.10 of its run, 3.7-3.9
     * of the three individuals (individuals.md, one level down) */
    char *cmp = slurp(d, "optimal/comparison.md"), *ind = slurp(d, "individuals.md");
    assert_non_null(cmp);
    assert_non_null(ind);
    const char *heads[] = {"## Table 3.2:", "## Table 3.5:", "## Table 3.10:", "## The three individuals of the front",
                           "### Table 3.7: per-unit contribution to the COT, left leg", "### Table 3.8: R of the joint angles",
                           "### Table 3.9: series stiffnesses"};
    for (size_t i = 0; i < sizeof heads / sizeof heads[0]; i++)
        if (!strstr(cmp, heads[i]))
            fail_msg("optimal/comparison.md lacks '%s'", heads[i]);
    assert_non_null(strstr(cmp, "Not computed: the model has no series-elastic clutch"));
    const char *t38 = strstr(ind, "| r_knee_angle |");
    assert_non_null(t38);
    char line[256];
    snprintf(line, sizeof line, "%.*s", (int)strcspn(t38, "\n"), t38);
    assert_non_null(strstr(cmp, line));
    free(cmp);
    free(ind);
    /* optimal.yaml is a params file that simulate accepts */
    char args[2048], out[16384];
    snprintf(args, sizeof args, "simulate --quiet --params %s/optimal.yaml", d);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "outcome: completed"));
    free(ev);
    free(log);
    free(js);
    free(yaml);
}

static void same_files(const char *a, const char *b)
{
    const char *names[] = {"front.csv", "evaluations.csv", "archive.csv", "log.csv",
                           "optimal.yaml", "checkpoint.txt", "optimal/gait_cycle.csv",
                           "optimal/timeseries.csv"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char *x = slurp(a, names[i]), *y = slurp(b, names[i]);
        assert_non_null(x);
        assert_non_null(y);
        if (strcmp(x, y) != 0)
            fail_msg("%s differs between %s and %s", names[i], a, b);
        free(x);
        free(y);
    }
}

static void test_workers_identical(void **state)
{
    fixture *f = *state;
    char d2[512], args[2048], out[16384];
    snprintf(d2, sizeof d2, "%s/w2", f->dir);
    snprintf(args, sizeof args, "--study %s --workers 2 --quiet --out %s", f->study, d2);
    assert_int_equal(run(args, out, sizeof out), 0);
    same_files(f->ref_out, d2);
}

static void test_kill_and_resume(void **state)
{
    fixture *f = *state;
    char d[512], args[2048], out[16384];
    snprintf(d, sizeof d, "%s/killed", f->dir);
    assert_int_equal(mkdir(d, 0755), 0);
    /* kill as soon as generation 0 is checkpointed: it is then evaluating generation 1 (8 serial
     * walks of 3 s, ~0.3 s; the checkpoint takes well under a millisecond) */
    const char *argv[] = {"optimize", "--study", f->study, "--workers", "0", "--out", d, NULL};
    int killed_at = hwt_kill_after_checkpoint(argv, d, 0, 1, 60000);
    assert_true(killed_at >= 0 && killed_at < 2);
    assert_false(file_exists(d, "front.csv")); /* it had not finished */
    printf("# killed after the checkpoint of generation %d; resuming\n", killed_at);

    /* a resume of another run (another seed) is refused; so is a fresh start over it */
    snprintf(args, sizeof args, "--study %s --seed 4 --quiet --resume --out %s", f->study, d);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "cannot resume"));
    assert_non_null(strstr(out, "belongs to another run"));
    assert_non_null(strstr(out, "seed: checkpoint '3', this run '4'"));
    snprintf(args, sizeof args, "--study %s --duration 2.5 --quiet --resume --out %s", f->study, d);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "duration: checkpoint '3', this run '2.5'"));
    snprintf(args, sizeof args, "--study %s --quiet --out %s", f->study, d);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "already holds a checkpoint (run of 'tiny', generation"));

    snprintf(args, sizeof args, "--study %s --workers 2 --quiet --resume --out %s", f->study, d);
    assert_int_equal(run(args, out, sizeof out), 0);
    same_files(f->ref_out, d);

    /* --force starts a new run in the folder (here a smaller one) */
    snprintf(args, sizeof args, "--study %s --pop 4 --generations 1 --quiet --force --out %s",
             f->study, d);
    assert_int_equal(run(args, out, sizeof out), 0);
    char *ev = slurp(d, "evaluations.csv");
    assert_int_equal(lines_of(ev), 1 + 8);
    free(ev);
}

/* --extend: the reference run (2 generations) extended to 4 on 2 workers, and a copy of it killed
 * by SIGKILL during its extension (serial) and extended again, end with the files of a fresh
 * 4-generation run (1 worker) byte for byte: record files, front, log, checkpoint, optimum, tables;
 * summary.json shows the budget history; so does an extension by the study file's own generations
 * (the file's generations: entry is not part of the identity's hash).  Refused, the folder unchanged: a budget below the
 * generation reached (naming both), a larger one without --extend, another seed or duration. */
static void test_extend(void **state)
{
    fixture *f = *state;
    char d4[512], dx[512], dk[512], args[2048], out[16384], cp[2200];
    snprintf(d4, sizeof d4, "%s/g4", f->dir);
    snprintf(dx, sizeof dx, "%s/ext", f->dir);
    snprintf(dk, sizeof dk, "%s/extkilled", f->dir);
    snprintf(args, sizeof args, "--study %s --generations 4 --workers 1 --quiet --out %s", f->study, d4);
    assert_int_equal(run(args, out, sizeof out), 0);
    snprintf(cp, sizeof cp, "cp -r %s %s && cp -r %s %s", f->ref_out, dx, f->ref_out, dk);
    assert_int_equal(system(cp), 0);
    char *ck = slurp(dx, "checkpoint.txt");
    assert_non_null(strstr(ck, "\nid generations 2\n"));
    static const struct {
        const char *opts, *want;
        int st;
    } bad[] = {
        {"--generations 1 --extend", "the run has reached generation 2, beyond this run's budget of 1 generation", 1},
        {"--generations 4 --resume", "budget is 2 generations, this run's 4 generations: a resume keeps the budget", 1},
        {"--generations 4 --seed 4 --extend", "cannot extend: ", 1},
        {"--generations 4 --duration 2.5 --extend", "duration: checkpoint '3', this run '2.5'", 1},
        {"--generations 4 --extend --force", "usage:", 2},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(args, sizeof args, "--study %s --quiet %s --out %s", f->study, bad[k].opts, dx);
        int st = run(args, out, sizeof out);
        if (st != bad[k].st || !strstr(out, bad[k].want))
            fail_msg("'%s': exit %d, output '%s'", bad[k].opts, st, out);
        char *ck2 = slurp(dx, "checkpoint.txt");
        assert_string_equal(ck, ck2);
        free(ck2);
    }
    free(ck);
    snprintf(args, sizeof args, "--study %s --generations 4 --workers 2 --quiet --resume --out %s", f->study, dx);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "extend the run to continue it to the larger one (--extend)"));
    snprintf(args, sizeof args, "--study %s --generations 4 --seed 4 --quiet --extend --out %s", f->study, dx);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "belongs to another run: seed: checkpoint '3', this run '4'"));
    snprintf(args, sizeof args, "--study %s --generations 4 --workers 2 --quiet --extend --out %s", f->study, dx);
    assert_int_equal(run(args, out, sizeof out), 0);
    /* killed after the checkpoint of generation 3, then extended again */
    const char *argv[] = {"optimize", "--study", f->study, "--generations", "4", "--workers", "0", "--extend",
                          "--out", dk, NULL};
    int killed_at = hwt_kill_after_checkpoint(argv, dk, 3, 1, 60000);
    assert_int_equal(killed_at, 3);
    snprintf(args, sizeof args, "--study %s --generations 4 --workers 1 --quiet --extend --out %s", f->study, dk);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *tables[] = {"individuals.md", "table3_7_individuals.csv", "table3_8_9.csv"};
    const char *dirs[2] = {dx, dk};
    for (int k = 0; k < 2; k++) {
        same_files(d4, dirs[k]);
        for (size_t i = 0; i < 3; i++) {
            char *x = slurp(d4, tables[i]), *y = slurp(dirs[k], tables[i]);
            if (!x || !y || strcmp(x, y) != 0)
                fail_msg("%s differs between %s and %s", tables[i], d4, dirs[k]);
            free(x);
            free(y);
        }
        char *note = slurp(dirs[k], "budget.csv"), *js = slurp(dirs[k], "summary.json");
        assert_string_equal(note, "from_generation,generations,max_evals\n0,2,0\n2,4,0\n");
        assert_non_null(strstr(js, "\"generations\": 4, \"budget_history\": [{\"from_generation\": 0, "
                                   "\"generations\": 2}, {\"from_generation\": 2, \"generations\": 4}], "
                                   "\"extended\": true"));
        free(note);
        free(js);
    }
    char *js = slurp(d4, "summary.json");
    assert_non_null(strstr(js, "\"budget_history\": [{\"from_generation\": 0, \"generations\": 4}], "
                               "\"extended\": false"));
    free(js);
    assert_false(file_exists(d4, "budget.csv"));
    /* the study file's own generations raised (not part of the hash: the budget), as --extend's
     * budget; a plain --resume is refused */
    char s4[512], d5[512];
    snprintf(s4, sizeof s4, "%s/s4", f->dir);
    assert_int_equal(mkdir(s4, 0755), 0);
    snprintf(s4, sizeof s4, "%s/s4/tiny.yaml", f->dir); /* the same name, tiny */
    char *body = hwt_read_file(f->study, NULL), *g = strstr(body, "generations: 2\n");
    assert_non_null(g);
    g[13] = '4';
    assert_int_equal(hwt_write_file(s4, body), 0);
    free(body);
    snprintf(d5, sizeof d5, "%s/ext_study", f->dir);
    snprintf(cp, sizeof cp, "cp -r %s %s", f->ref_out, d5);
    assert_int_equal(system(cp), 0);
    snprintf(args, sizeof args, "--study %s --workers 1 --quiet --resume --out %s", s4, d5);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "(--extend)"));
    snprintf(args, sizeof args, "--study %s --workers 1 --quiet --extend --out %s", s4, d5);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *rec[] = {"front.csv", "evaluations.csv", "archive.csv", "log.csv", "checkpoint.txt"};
    for (size_t i = 0; i < sizeof rec / sizeof rec[0]; i++) {
        char *x = slurp(d4, rec[i]), *y = slurp(d5, rec[i]);
        if (!x || !y || strcmp(x, y) != 0)
            fail_msg("%s differs between %s and %s", rec[i], d4, d5);
        free(x);
        free(y);
    }
    /* the finished extension: not cut back below what it reached */
    snprintf(args, sizeof args, "--study %s --quiet --extend --out %s", f->study, dx);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "reached generation 4, beyond this run's budget of 2 generations"));
}

/* The robust choice on the finished reference run: --resume re-chooses without a new generation
 * (the record files and the checkpoint unchanged); the candidates of robust.csv are the walkers in
 * the order of preference (the first one the plain run's optimum); the pick's copies, walked again
 * by `hillwalk robust` from optimal.yaml (another path: a params file on the model), all stay in
 * the window and the first choice's do not; a study file with a robust: entry resumes the same run
 * (the entry is not in the identity) and chooses the same, with 1 or 2 workers. */
static void test_robust_choice(void **state)
{
    fixture *f = *state;
    char d[512], d2[512], args[2048], out[16384], study2[512];
    snprintf(d, sizeof d, "%s/robust", f->dir);
    snprintf(d2, sizeof d2, "%s/robust2", f->dir);
    char cp[2200];
    snprintf(cp, sizeof cp, "cp -r %s %s && cp -r %s %s", f->ref_out, d, f->ref_out, d2);
    assert_int_equal(system(cp), 0);
    snprintf(args, sizeof args, "--study %s --workers 1 --quiet --resume --robust 4,0.1 --out %s",
             f->study, d);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *same[] = {"evaluations.csv", "archive.csv", "log.csv", "front.csv", "checkpoint.txt"};
    for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
        char *x = slurp(f->ref_out, same[i]), *y = slurp(d, same[i]);
        assert_non_null(x);
        assert_non_null(y);
        if (strcmp(x, y) != 0)
            fail_msg("%s changed by the re-choice", same[i]);
        free(x);
        free(y);
    }
    char *rc = slurp(d, "robust.csv"), *js = slurp(d, "summary.json"), *y = slurp(d, "optimal.yaml");
    char *y0 = slurp(f->ref_out, "optimal.yaml");
    assert_non_null(rc);
    /* rank 1 is the plain run's optimum */
    int g0, i0, g1, i1, gp, ip;
    assert_int_equal(sscanf(strstr(y0, "generation "), "generation %d, evaluation %d", &g0, &i0), 2);
    assert_int_equal(sscanf(strchr(rc, '\n') + 1, "1,%d,%d,", &g1, &i1), 2);
    assert_int_equal(g1, g0);
    assert_int_equal(i1, i0);
    assert_int_equal(sscanf(strstr(y, "generation "), "generation %d, evaluation %d", &gp, &ip), 2);
    assert_non_null(strstr(js, "\"robust\": {"));
    int tried = lines_of(rc) - 1;
    char want[128];
    snprintf(want, sizeof want, "\"tried\": %d", tried);
    assert_non_null(strstr(js, want));
    if (strstr(js, "\"found\": true")) {
        assert_non_null(strstr(y, "# Robust: the first of the candidates"));
        assert_non_null(strstr(rc, ",robust,"));
    } else
        assert_non_null(strstr(y, "# NOT ROBUST"));
    printf("# robust choice: %d candidate(s) tried, generation %d evaluation %d (first choice %d/%d)\n",
           tried, gp, ip, g0, i0);
    /* the pick and the first choice walked again by `hillwalk robust` */
    const char *which[2] = {d, f->ref_out};
    for (int k = 0; k < 2; k++) {
        char rargs[4096];
        snprintf(rargs, sizeof rargs, "robust --params %s/optimal.yaml --perturb %s --trials 4 "
                 "--scale 0.1 --tight 0 --window 1.0:1.5 --out %s/chk%d", which[k], f->study, f->dir, k);
        assert_int_equal(hwt_run(rargs, out, sizeof out), 0);
        int in_all = strstr(out, "| scale 0.1 | 4/4 | 4/4 |") != NULL;
        if (in_all != (k == 0 ? strstr(js, "\"found\": true") != NULL : tried == 1))
            fail_msg("optimal.yaml of %s: the command's table\n%s", which[k], out);
    }
    free(rc);
    free(js);
    free(y);
    free(y0);
    /* the entry in the study file: the same run, the same choice, 2 workers */
    snprintf(study2, sizeof study2, "%s/rob", f->dir); /* the same name, tiny */
    assert_int_equal(mkdir(study2, 0755), 0);
    snprintf(study2, sizeof study2, "%s/rob/tiny.yaml", f->dir);
    char *body = hwt_read_file(f->study, NULL);
    assert_non_null(body);
    char text[8192];
    snprintf(text, sizeof text, "%srobust:   # not part of the identity\n  trials: 4\n"
             "  scale: 0.1\n", body);
    free(body);
    assert_int_equal(hwt_write_file(study2, text), 0);
    snprintf(args, sizeof args, "--study %s --workers 2 --quiet --resume --out %s", study2, d2);
    if (run(args, out, sizeof out) != 0)
        fail_msg("the resume with the robust: entry failed:\n%s", out);
    const char *chosen[] = {"robust.csv", "optimal.yaml", "evaluations.csv"};
    for (size_t i = 0; i < sizeof chosen / sizeof chosen[0]; i++) {
        char *a = slurp(d, chosen[i]), *b = slurp(d2, chosen[i]);
        assert_non_null(b);
        /* optimal.yaml names its study file */
        if (i == 1) {
            assert_non_null(strstr(b, "rob/tiny.yaml"));
            assert_string_equal(strstr(a, "# Speed"), strstr(b, "# Speed"));
        } else if (strcmp(a, b) != 0)
            fail_msg("%s differs between --robust and the robust: entry", chosen[i]);
        free(a);
        free(b);
    }
}

/* The robust choice walks a candidate's scales in turn and stops at the first scale where a copy
 * falls: on a re-choice at two scales every robust.csv row walked either the first scale's copies
 * with a fall among them, or both scales' with the first all walking; the verdict follows from the
 * counts of the copies walked; the pick is the first robust row.  The scales are chosen so that
 * the run has candidates of both kinds (checked: the test fails if it has not). */
static void test_robust_stops_at_a_fall(void **state)
{
    fixture *f = *state;
    char d[512], args[2048], out[16384], cp[1200];
    snprintf(d, sizeof d, "%s/staged", f->dir);
    snprintf(cp, sizeof cp, "cp -r %s %s", f->ref_out, d);
    assert_int_equal(system(cp), 0);
    snprintf(args, sizeof args, "--study %s --workers 2 --quiet --resume --robust 4,0.02,0.3 --out %s",
             f->study, d);
    assert_int_equal(run(args, out, sizeof out), 0);
    char *rc = slurp(d, "robust.csv");
    assert_non_null(rc);
    int stopped = 0, both = 0, robust_rank = 0;
    const char *line = strchr(rc, '\n') + 1;
    for (; *line; line = strchr(line, '\n') + 1) {
        int rank, copies, walked, inwin, same;
        char verdict[16];
        /* rank,generation,index,cot_in_band,R_mean,cot,speed,copies,scales,walked,in_window,verdict,same_as_rank */
        const char *p = line;
        rank = atoi(p);
        for (int k = 0; k < 7; k++)
            p = strchr(p, ',') + 1;
        copies = atoi(p);
        p = strchr(strchr(p, ',') + 1, ',') + 1; /* past copies and scales */
        if (*p == ',') { /* a repeat: no walks of its own */
            assert_int_equal(sscanf(p, ",,%15[a-z],%d", verdict, &same), 2);
            assert_true(same >= 1 && same < rank);
        } else {
            assert_int_equal(sscanf(p, "%d,%d,%15[a-z],", &walked, &inwin, verdict), 3);
            if (copies == 4) {
                stopped++;
                if (walked >= 4 || strcmp(verdict, "fell") != 0)
                    fail_msg("rank %d: stopped after the first scale with %d of 4 walked, %s", rank,
                             walked, verdict);
            } else {
                both++;
                assert_int_equal(copies, 8);
                if (walked < 4)
                    fail_msg("rank %d: walked the second scale after a fall at the first", rank);
                const char *want = walked < 8 ? "fell" : inwin < 8 ? "window" : "robust";
                assert_string_equal(verdict, want);
            }
        }
        if (strcmp(verdict, "robust") == 0 && !robust_rank)
            robust_rank = rank;
        if (!strchr(line, '\n'))
            break;
    }
    printf("# staged robust choice: %d candidate(s) stopped at the first scale, %d walked both; "
           "robust rank %d\n", stopped, both, robust_rank);
    if (!stopped || !both)
        fail_msg("the scales do not exercise both kinds of candidate:\n%s", rc);
    char *y = slurp(d, "optimal.yaml");
    assert_non_null(y);
    assert_true(robust_rank == 0 ? strstr(y, "# NOT ROBUST") != NULL
                                 : strstr(y, "# Robust: the first of the candidates") != NULL);
    free(y);
    free(rc);
}

/* A re-choice (a resume of the finished run) removes the individuals' run folders of an earlier
 * choice before it simulates the present ones.  The tiny run's front has no individual 2: a
 * folder individual2/ (here a copy of optimal/, as an earlier choice would leave it) is removed, a
 * file left in individual3/ is gone, and the tables are the run's own.  Tables 3.7-3.9 count an
 * individual only with its params file (the present choice): a folder alone reads as "none". */
static void test_stale_individuals(void **state)
{
    fixture *f = *state;
    char d[512], args[2048], out[16384], cp[3000], p[700];
    char *ref = slurp(f->ref_out, "individuals.md");
    assert_non_null(ref);
    assert_non_null(strstr(ref, "- individual 2: none (the final front has no such feasible walker)"));
    free(ref);
    snprintf(d, sizeof d, "%s/stale", f->dir);
    snprintf(cp, sizeof cp, "cp -r %s %s && cp -r %s/optimal %s/individual2 && touch %s/individual3/stale",
             f->ref_out, d, d, d, d);
    assert_int_equal(system(cp), 0);
    snprintf(args, sizeof args, "--study %s --workers 1 --quiet --resume --out %s", f->study, d);
    assert_int_equal(run(args, out, sizeof out), 0);
    snprintf(p, sizeof p, "%s/individual2", d);
    assert_int_equal(access(p, F_OK), -1);
    snprintf(p, sizeof p, "%s/individual3/stale", d);
    assert_int_equal(access(p, F_OK), -1);
    snprintf(p, sizeof p, "%s/individual3/summary.json", d);
    assert_int_equal(access(p, F_OK), 0);
    const char *tables[] = {"individuals.md", "table3_7_individuals.csv", "table3_8_9.csv"};
    for (size_t i = 0; i < 3; i++) {
        char *x = slurp(f->ref_out, tables[i]), *y = slurp(d, tables[i]);
        assert_non_null(x);
        assert_non_null(y);
        assert_string_equal(x, y);
        free(x);
        free(y);
    }
    snprintf(cp, sizeof cp, "cp -r %s/optimal %s/individual2", d, d);
    assert_int_equal(system(cp), 0);
    char err[512] = "";
    assert_int_equal(hw_ch3_front_write(d, "data/models/gh2010.yaml", 0.0, 0.0, "data/endo2012", err, sizeof err), 0);
    char *md = slurp(d, "individuals.md");
    assert_non_null(md);
    assert_non_null(strstr(md, "- individual 2: none (the final front has no such feasible walker)"));
    assert_null(strstr(md, "- individual 3: none"));
    free(md);
}

static void test_bad_input(void **state)
{
    fixture *f = *state;
    static const struct {
        const char *body, *want;
        int line;
    } bad[] = {
        {"parameters:\n  - {name: controllers.terms.sol_kf.kq, lower: 1, upper: 2}\nobjectives: [cot_metab]\n",
         "unknown parameter 'controllers.terms.sol_kf.kq'", 3},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 2, upper: 1}\nobjectives: [cot_metab]\n",
         "lower 2 > upper 1", 3},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2, start: 0.5}\nobjectives: [cot_metab]\n",
         "outside its bounds", 3},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\n", "missing 'objectives'", 1},
    };
    char path[512], args[2048], out[16384], want[700];
    snprintf(path, sizeof path, "%s/bad.yaml", f->dir);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(write_study(path, bad[i].body), 0);
        snprintf(args, sizeof args, "--study %s --quiet --out %s/bad_out", path, f->dir);
        int st = run(args, out, sizeof out);
        snprintf(want, sizeof want, "hillwalk optimize: %s:%d: ", path, bad[i].line);
        if (st != 1 || !strstr(out, want) || !strstr(out, bad[i].want))
            fail_msg("case %zu: exit %d, output '%s' (expected exit 1, '%s...%s')", i, st, out,
                     want, bad[i].want);
    }
    const char *usage[] = {"", "--study x.yaml", "--out x", "--study x --out y --pop 7",
                           "--study x --out y --workers -2", "--study x --out y --frob 1",
                           "--study x --out y --resume --force", "--study x --out y --duration 0",
                           "--study x --out y --robust 0,1e-9", "--study x --out y --robust 8",
                           "--study x --out y --robust 8,1", "--study x --out y --robust 8,1e-9,x",
                           "--study x --out y --robust 8,1e-13,1e-9,1e-6,1e-3,0.1"};
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        int st = run(usage[i], out, sizeof out);
        if (st != 2 || !strstr(out, "usage:"))
            fail_msg("'%s': exit %d, output '%s'", usage[i], st, out);
    }
    assert_int_equal(run("--help", out, sizeof out), 0);
    assert_non_null(strstr(out, "--study FILE"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_end_to_end),
        cmocka_unit_test(test_workers_identical),
        cmocka_unit_test(test_kill_and_resume),
        cmocka_unit_test(test_extend),
        cmocka_unit_test(test_robust_choice),
        cmocka_unit_test(test_robust_stops_at_a_fall),
        cmocka_unit_test(test_stale_individuals),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("optimize_cli", tests, setup, teardown);
}
