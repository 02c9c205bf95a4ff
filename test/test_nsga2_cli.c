/* `hillwalk nsga2`: usage errors exit 2; a run writes its front, log, population, indicators and
 * checkpoint; a checkpoint of another run is refused, as is overwriting one without --force; a run killed by SIGKILL in the middle of a generation and resumed with --resume ends
 * with files byte-identical to an uninterrupted run (also across 1, 2 and 3 worker processes);
 * --hv-every and --igd-every leave the log's HV and IGD empty between their generations (by default
 * HV every tenth, IGD at the last only); --workers auto chooses serial or a pool by the evaluation's
 * cost; --extend continues a run to a larger budget with the files of a fresh run of that budget
 * (also after a SIGKILL during the extension), and refuses a smaller budget or another run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test/util.h"

/* Run `hillwalk nsga2 args` (test/util.h), stdout+stderr into out; the exit status. */
static int run(const char *args, char *out, size_t n)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "nsga2 %s", args);
    return hwt_run(cmd, out, n);
}

static void test_usage_errors(void **state)
{
    (void)state;
    char out[8192];
    const char *bad[] = {
        "",                                        /* no --problem */
        "--problem NOPE",                          /* unknown problem */
        "--problem ZDT1 --pop 7",                  /* odd population */
        "--problem ZDT1 --pop abc",                /* not a number */
        "--problem ZDT1 --evals 100 --generations 3",
        "--problem ZDT1 --frobnicate 3",           /* unknown option */
        "--problem ZDT1 --eta-c -1",
        "--problem ZDT1 --pc 1.5",
        "--problem ZDT1 --hv-ref 1",               /* needs two numbers */
        "--problem BNH --nobj 3",
        "--problem ZDT1 --evals 10",               /* below the population */
        "--problem",                               /* missing value */
        "--problem ZDT1 --checkpoint-every 0",
        "--problem ZDT1 --checkpoint-every 0s",
        "--problem ZDT1 --checkpoint-every xs",
        "--problem ZDT1 --checkpoint-every s",
        "--problem ZDT1 --indicators-every 0",
        "--problem ZDT1 --indicators-every never",
        "--problem ZDT1 --hv-every 0",
        "--problem ZDT1 --hv-every -3",
        "--problem ZDT1 --hv-every End",
        "--problem ZDT1 --igd-every 0",
        "--problem ZDT1 --igd-every 2x",
        "--problem ZDT1 --igd-every",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int st = run(bad[i], out, sizeof out);
        if (st != 2 || strstr(out, "usage:") == NULL)
            fail_msg("'%s': exit %d, output '%s'", bad[i], st, out);
    }
    assert_int_equal(run("--help", out, sizeof out), 0);
    assert_non_null(strstr(out, "--problem"));
}

static int file_exists(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct stat st;
    return stat(p, &st) == 0 && st.st_size > 0;
}

/* dir/name as a malloc'd string, NULL if it cannot be read. */
static char *slurp(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return hwt_read_file(p, NULL);
}

static void test_outputs(void **state)
{
    (void)state;
    char dir[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_cli"), 0);
    snprintf(args, sizeof args, "--problem ZDT1 --pop 20 --generations 10 --workers 0 --quiet --out %s", dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *files[] = {"front.csv", "population.csv", "log.csv", "indicators.json", "checkpoint.txt"};
    for (int i = 0; i < 5; i++)
        assert_true(file_exists(dir, files[i]));
    char *js = slurp(dir, "indicators.json"), *log = slurp(dir, "log.csv");
    assert_non_null(strstr(js, "\"hv_ref\": [1, 1]"));
    /* found through hw_data_path: the data folder beside build/ */
    assert_non_null(strstr(js, "data/pareto-fronts/ZDT1.pf\""));
    assert_non_null(strstr(js, "\"evals\": 220"));
    /* header + generations 0..10 */
    int lines = 0;
    for (char *c = log; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 12);
    free(js);
    free(log);
    /* --resume of a finished run just rewrites the outputs; of a missing checkpoint fails (exit 1) */
    assert_int_equal(run(strcat(args, " --resume"), out, sizeof out), 0);
    snprintf(args, sizeof args, "--problem ZDT1 --pop 20 --generations 10 --quiet --out %s/none --resume", dir);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "cannot resume"));
    /* which generations of 0..10 have HV and IGD in log.csv (the rest leave them empty), and
     * whether hypervolume.svg has an HV and an IGD panel (a curve needs two values) */
    static const struct {
        const char *opts;
        int hv_every, igd_every; /* 0: the last generation only */
        int hv_panel, igd_panel;
    } cad[] = {
        {"", 10, 0, 1, 0},                                  /* the defaults */
        {"--indicators-every 4", 4, 4, 1, 1},
        {"--hv-every 3 --igd-every 5", 3, 5, 1, 1},
        {"--igd-every 2 --hv-every end", 0, 2, 0, 1},
        {"--indicators-every end", 0, 0, 0, 0},             /* no figure: nothing to draw */
        {"--indicators-every 4 --igd-every end", 4, 0, 1, 0}, /* the later option wins */
    };
    for (size_t q = 0; q < sizeof cad / sizeof *cad; q++) {
        snprintf(args, sizeof args, "--problem ZDT1 --pop 20 --generations 10 --workers 0 --quiet --force "
                 "%s --out %s", cad[q].opts, dir);
        assert_int_equal(run(args, out, sizeof out), 0);
        log = slurp(dir, "log.csv");
        int gen = -1;
        for (char *c = log, *e; (e = strchr(c, '\n')) != NULL; c = e + 1, gen++) {
            if (gen < 0)
                continue; /* header */
            const char *igd = e, *hv = e;
            while (igd > c && igd[-1] != ',')
                igd--;
            hv = igd - 1;
            while (hv > c && hv[-1] != ',')
                hv--;
            int has_hv = igd - 1 > hv, has_igd = e > igd;
            int want_hv = gen == 10 || (cad[q].hv_every && gen % cad[q].hv_every == 0);
            int want_igd = gen == 10 || (cad[q].igd_every && gen % cad[q].igd_every == 0);
            if (has_hv != want_hv || has_igd != want_igd)
                fail_msg("%s: log.csv generation %d: '%.*s'", cad[q].opts, gen, (int)(e - c), c);
        }
        assert_int_equal(gen, 11);
        free(log);
        /* the final indicators whatever the cadence */
        js = slurp(dir, "indicators.json");
        assert_null(strstr(js, "\"hv\": null"));
        assert_null(strstr(js, "\"igd\": null"));
        free(js);
        char p[512];
        snprintf(p, sizeof p, "%s/hypervolume.svg", dir);
        int panels = cad[q].hv_panel + cad[q].igd_panel;
        assert_int_equal(file_exists(dir, "hypervolume.svg"), panels > 0);
        if (panels > 0) {
            assert_int_equal(hwt_count_in_file(p, "Hypervolume of the first front", NULL) > 0, cad[q].hv_panel);
            assert_int_equal(hwt_count_in_file(p, "IGD to the reference front", NULL) > 0, cad[q].igd_panel);
        }
    }
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* --workers auto stays in this process for a cheap evaluation (ZDT1: well under a microsecond) and
 * takes a pool for a slow one (5 ms) when the machine has more than one core; the front is the same. */
static void test_workers_auto(void **state)
{
    (void)state;
    char dir[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_auto"), 0);
    snprintf(args, sizeof args, "--problem ZDT1 --pop 20 --generations 3 --workers auto --progress --out %s", dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "--workers auto: "));
    assert_non_null(strstr(out, "serial, in this process"));
    char *f0 = slurp(dir, "front.csv");
    snprintf(args, sizeof args, "--problem ZDT1 --pop 20 --generations 3 --workers auto --eval-delay-ms 5 "
             "--progress --force --out %s", dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    if (sysconf(_SC_NPROCESSORS_ONLN) > 1)
        assert_non_null(strstr(out, "a pool of one worker per core"));
    char *f1 = slurp(dir, "front.csv");
    assert_string_equal(f0, f1);
    free(f0);
    free(f1);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* The checkpoint identifies its run: --resume with another problem of the same size (ZDT1 -> ZDT2) or
 * another seed is refused naming what differs, a new run refuses to overwrite a checkpoint unless
 * --force, and a format-1 checkpoint is refused with what to do.  Refusals leave the folder as it was. */
static void test_refusals(void **state)
{
    (void)state;
    char dir[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_refuse"), 0);
    const char *common = "--pop 20 --generations 6 --workers 0 --quiet";
    snprintf(args, sizeof args, "--problem ZDT1 %s --out %s", common, dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    char *ck = slurp(dir, "checkpoint.txt"), *log = slurp(dir, "log.csv"), *front = slurp(dir, "front.csv");
    struct {
        const char *args;
        const char *want;
    } cases[] = {
        {"--problem zdt2 --resume", "belongs to another run: name: checkpoint 'ZDT1', this run 'ZDT2'"},
        {"--problem ZDT1 --seed 5 --resume", "belongs to another run: seed: checkpoint '1', this run '5'"},
        {"--problem ZDT1 --hv-ref 2,2 --resume", "hv_ref: checkpoint '1 1', this run '2 2'"},
        {"--problem ZDT1", "checkpoint.txt already holds a checkpoint (run of 'ZDT1', generation 6)"},
        {"--problem zdt2", "a new run would overwrite it"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        snprintf(args, sizeof args, "%s %s --out %s", cases[k].args, common, dir);
        int st = run(args, out, sizeof out);
        if (st != 1 || strstr(out, cases[k].want) == NULL)
            fail_msg("'%s': exit %d, output '%s'", args, st, out);
        char *ck2 = slurp(dir, "checkpoint.txt"), *log2 = slurp(dir, "log.csv"), *front2 = slurp(dir, "front.csv");
        assert_string_equal(ck, ck2);
        assert_string_equal(log, log2);
        assert_string_equal(front, front2);
        free(ck2);
        free(log2);
        free(front2);
    }
    assert_non_null(strstr(out, "--resume, --force"));
    snprintf(args, sizeof args, "--problem ZDT1 --resume --force %s --out %s", common, dir);
    assert_int_equal(run(args, out, sizeof out), 2);
    /* --force starts over: the checkpoint is now ZDT2's */
    snprintf(args, sizeof args, "--problem zdt2 --force %s --out %s", common, dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    char *ck2 = slurp(dir, "checkpoint.txt");
    assert_non_null(strstr(ck2, "\nid name ZDT2\n"));
    free(ck2);
    /* a checkpoint of format 1 (no identity) */
    char p[512];
    snprintf(p, sizeof p, "%s/checkpoint.txt", dir);
    assert_int_equal(hwt_write_file(p, "hillwalk-nsga2-checkpoint 1\nsizes 20 30 2 0\n"), 0);
    snprintf(args, sizeof args, "--problem ZDT2 --resume %s --out %s", common, dir);
    assert_int_equal(run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "format 1"));
    assert_non_null(strstr(out, "without --resume, with --force"));
    free(ck);
    free(log);
    free(front);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void same_file(const char *a, const char *b, const char *name)
{
    char *x = slurp(a, name), *y = slurp(b, name);
    assert_non_null(x);
    assert_non_null(y);
    if (strcmp(x, y) != 0)
        fail_msg("%s differs between %s and %s", name, a, b);
    free(x);
    free(y);
}

static void test_kill_and_resume(void **state)
{
    (void)state;
    char a[256], b[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(a, sizeof a, "nsga2_runa"), 0);
    assert_int_equal(hwt_mkdtemp(b, sizeof b, "nsga2_runb"), 0);
    const char *common = "--problem ZDT1 --pop 20 --generations 40 --seed 7 --eval-delay-ms 2 --quiet";
    snprintf(args, sizeof args, "%s --workers 1 --out %s", common, a);
    assert_int_equal(run(args, out, sizeof out), 0);

    /* kill once a few generations are checkpointed: it is then evaluating the next one (20
     * evaluations of 2 ms on 2 workers take ~20 ms, writing the checkpoint well under that) */
    const char *argv[] = {"nsga2", "--problem", "ZDT1", "--pop", "20", "--generations", "40", "--seed", "7",
                          "--eval-delay-ms", "2", "--quiet", "--workers", "2", "--checkpoint-every", "1",
                          "--out", b, NULL};
    int killed_at = hwt_kill_after_checkpoint(argv, b, 5, 2, 10000);
    assert_false(file_exists(b, "front.csv")); /* it had not finished */
    assert_true(killed_at >= 5 && killed_at < 40);
    printf("# killed after checkpoint of generation %d; resuming\n", killed_at);

    snprintf(args, sizeof args, "%s --workers 3 --out %s --resume", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *files[] = {"front.csv", "population.csv", "log.csv", "checkpoint.txt"};
    for (int i = 0; i < 4; i++)
        same_file(a, b, files[i]);
    assert_int_equal(hwt_rmtree(a), 0);
    assert_int_equal(hwt_rmtree(b), 0);
}

/* --extend: a finished 6-generation run extended to 12 (on 2 workers) ends with the files of a fresh
 * 12-generation run, byte for byte (log.csv's generation-6 row loses the IGD the last generation
 * had); budget.csv records the change.  A budget below the generation reached, a larger budget
 * without --extend, and another seed with --extend are refused (exit 1, the folder unchanged);
 * --extend without a budget is a usage error.  An extension killed by SIGKILL and extended again
 * ends with the same files. */
static void test_extend(void **state)
{
    (void)state;
    char a[256], b[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(a, sizeof a, "nsga2_fresh"), 0);
    assert_int_equal(hwt_mkdtemp(b, sizeof b, "nsga2_ext"), 0);
    const char *common = "--problem ZDT1 --pop 20 --seed 3 --quiet";
    /* indicators.json too where both runs had the same --workers (it records them) */
    const char *files[] = {"front.csv", "population.csv", "log.csv", "checkpoint.txt", "indicators.json"};
    snprintf(args, sizeof args, "%s --generations 12 --workers 0 --out %s", common, a);
    assert_int_equal(run(args, out, sizeof out), 0);
    snprintf(args, sizeof args, "%s --generations 6 --workers 0 --out %s", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    char *log6 = slurp(b, "log.csv");
    assert_non_null(strstr(log6, "\n6,140,")); /* the last row: its IGD computed */
    assert_int_equal(log6[strlen(log6) - 2] == ',', 0);
    free(log6);
    char *ck = slurp(b, "checkpoint.txt");
    assert_non_null(strstr(ck, "\nid generations 6\n"));
    struct {
        const char *args;
        int st;
        const char *want;
    } bad[] = {
        {"--generations 4 --extend", 1, "the run has reached generation 6, beyond this run's budget of 4 generations"},
        {"--generations 12 --resume", 1, "the checkpoint's budget is 6 generations, this run's 12 generations"},
        {"--generations 12 --seed 5 --extend", 1, "belongs to another run: seed: checkpoint '3', this run '5'"},
        {"--extend", 2, "--extend needs the budget"},
        {"--generations 12 --extend --force", 2, "not both"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(args, sizeof args, "%s --workers 0 %s --out %s", common, bad[k].args, b);
        int st = run(args, out, sizeof out);
        if (st != bad[k].st || strstr(out, bad[k].want) == NULL)
            fail_msg("'%s': exit %d, output '%s'", args, st, out);
        char *ck2 = slurp(b, "checkpoint.txt");
        assert_string_equal(ck, ck2);
        free(ck2);
    }
    assert_non_null(strstr(out, "usage:"));
    free(ck);
    assert_false(file_exists(b, "budget.csv"));
    snprintf(args, sizeof args, "%s --generations 12 --workers 2 --extend --out %s", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    for (size_t i = 0; i < 4; i++)
        same_file(a, b, files[i]);
    char *note = slurp(b, "budget.csv");
    assert_string_equal(note, "from_generation,generations,max_evals\n0,6,0\n6,12,0\n");
    free(note);
    /* the finished extension resumed as it is; a new run in the folder has no budget history */
    snprintf(args, sizeof args, "%s --generations 12 --workers 0 --resume --out %s", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    same_file(a, b, "log.csv");
    /* killed during an extension to 40 (2 ms evaluations), extended again to 40 */
    snprintf(args, sizeof args, "%s --generations 40 --workers 0 --force --out %s", common, a);
    assert_int_equal(run(args, out, sizeof out), 0);
    const char *argv[] = {"nsga2", "--problem", "ZDT1", "--pop", "20", "--seed", "3", "--quiet", "--generations",
                          "40", "--eval-delay-ms", "2", "--workers", "2", "--checkpoint-every", "1", "--extend",
                          "--out", b, NULL};
    int killed_at = hwt_kill_after_checkpoint(argv, b, 14, 2, 10000);
    assert_true(killed_at >= 14 && killed_at < 40);
    printf("# extension killed after checkpoint of generation %d; extending again\n", killed_at);
    snprintf(args, sizeof args, "%s --generations 40 --workers 0 --extend --out %s", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        same_file(a, b, files[i]);
    note = slurp(b, "budget.csv");
    assert_string_equal(note, "from_generation,generations,max_evals\n0,6,0\n6,12,0\n12,40,0\n");
    free(note);
    snprintf(args, sizeof args, "%s --generations 3 --workers 0 --force --out %s", common, b);
    assert_int_equal(run(args, out, sizeof out), 0);
    assert_false(file_exists(b, "budget.csv"));
    assert_int_equal(hwt_rmtree(a), 0);
    assert_int_equal(hwt_rmtree(b), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_outputs),
        cmocka_unit_test(test_workers_auto),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_kill_and_resume),
        cmocka_unit_test(test_extend),
    };
    return cmocka_run_group_tests_name("nsga2_cli", tests, NULL, NULL);
}
