/* Feedback of long commands: without a terminal nsga2 and passive print no per-step lines but their
 * one-line summary; --progress gives one line per generation (nsga2) or simulated second (passive);
 * on a terminal (util-linux `script`; skipped with a message when it is absent) the progress is one
 * line updated in place with carriage returns.  nsga2 writes front.svg, hypervolume.svg and
 * report.html, and `hillwalk report` accepts its folder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test/util.h"

static int count(const char *s, const char *needle)
{
    int c = 0;
    for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle)) c++;
    return c;
}

static void test_nsga2_feedback_and_figures(void **state)
{
    (void)state;
    static char out[65536];
    char dir[64], args[512], path[160];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "prog"), 0);
    /* not a terminal: the summary line only */
    snprintf(args, sizeof args, "nsga2 --problem ZDT1 --pop 20 --generations 30 --workers 0 --out %s/a", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_int_equal(count(out, "\n"), 1);
    assert_non_null(strstr(out, "hillwalk nsga2: ZDT1: 30 generations, "));
    assert_non_null(strstr(out, ", hv "));
    assert_non_null(strstr(out, ", IGD 0."));
    assert_non_null(strstr(out, "; results in "));
    /* --progress: a line per generation (for logs), then the summary */
    snprintf(args, sizeof args, "nsga2 --problem ZDT1 --pop 20 --generations 30 --workers 0 --progress --out %s/b",
             dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_int_equal(count(out, "hillwalk nsga2: gen "), 31); /* generation 0 (the initial population) .. 30 */
    assert_non_null(strstr(out, "gen 30/30, 620 evals"));
    /* the latest hypervolume on every line (generation 0 has one); IGD, computed at the last
     * generation only by default, on its line and the summary */
    assert_int_equal(count(out, ", hv "), 32);
    assert_int_equal(count(out, ", IGD "), 2);
    assert_null(strstr(out, "nan"));
    /* --quiet: nothing */
    snprintf(args, sizeof args, "nsga2 --problem ZDT1 --pop 20 --generations 3 --workers 0 --quiet --out %s/c", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_string_equal(out, "");
    /* the pictures and the report */
    const char *files[] = {"front.svg", "hypervolume.svg", "report.html"};
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/a/%s", dir, files[i]);
        char *s = hwt_read_file(path, NULL);
        if (!s) fprintf(stderr, "missing %s\n", path);
        assert_non_null(s);
        if (i < 2) assert_true(strstr(s, "<svg") && strstr(s, "</svg>") && !strstr(s, "nan"));
        free(s);
    }
    snprintf(path, sizeof path, "%s/a/front.svg", dir);
    assert_int_equal(hwt_count_in_file(path, "reference front", NULL) > 0, 1);
    assert_int_equal(hwt_count_in_file(path, "first front", NULL) > 0, 1);
    /* by default the hypervolume every tenth generation, IGD at the last only: one curve */
    snprintf(path, sizeof path, "%s/a/hypervolume.svg", dir);
    assert_int_equal(hwt_count_in_file(path, "Hypervolume of the first front", NULL) > 0, 1);
    assert_int_equal(hwt_count_in_file(path, "IGD", NULL), 0);
    snprintf(args, sizeof args, "report %s/a", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "(2 figures)"));
    snprintf(path, sizeof path, "%s/a/report.html", dir);
    assert_int_equal(hwt_count_in_file(path, "front.svg", NULL) > 0, 1);
    assert_int_equal(hwt_count_in_file(path, "<th>problem</th><td>ZDT1</td>", NULL), 1); /* indicators.json */

    /* on a terminal: one line updated in place */
    if (system("command -v script >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_progress: util-linux 'script' not found: terminal progress not checked\n");
    } else {
        char cmd[1024];
        snprintf(cmd, sizeof cmd,
                 "script -qec '%s nsga2 --problem ZDT1 --pop 20 --generations 200 --workers 0 --out %s/t' "
                 "/dev/null > %s/tty.txt 2>&1 </dev/null",
                 hwt_hillwalk(), dir, dir);
        assert_int_equal(system(cmd), 0);
        snprintf(path, sizeof path, "%s/tty.txt", dir);
        char *s = hwt_read_file(path, NULL);
        assert_non_null(s);
        assert_true(count(s, "\r") >= 1);       /* the line was drawn and cleared */
        assert_true(count(s, "\n") <= 2);       /* no scrolling lines: the summary only */
        assert_non_null(strstr(s, "hillwalk nsga2: ZDT1: 200 generations"));
        free(s);
    }
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_passive_feedback_and_cap(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], args[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "progp"), 0);
    snprintf(args, sizeof args, "passive --duration 2 --out %s/a", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_null(strstr(out, "t = "));
    assert_non_null(strstr(out, "passive: wrote "));
    snprintf(args, sizeof args, "passive --duration 2 --progress --out %s/a", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_int_equal(count(out, "hillwalk passive: t = "), 2);
    assert_non_null(strstr(out, "t = 2.00 / 2.00 s (100 %)"));
    /* the duration is capped like simulate's */
    snprintf(args, sizeof args, "passive --duration 3601 --out %s/b", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 2);
    assert_non_null(strstr(out, "expected 0 < S <= 3600 s"));
    snprintf(args, sizeof args, "passive --duration inf --out %s/b", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 2);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nsga2_feedback_and_figures),
        cmocka_unit_test(test_passive_feedback_and_cap),
    };
    return cmocka_run_group_tests_name("progress", tests, NULL, NULL);
}
