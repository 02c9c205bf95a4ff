/* The CLI a new user meets:
 *  - every subcommand's --help describes every option it parses: each "--option" that
 *    apps/cmd_<name>.c compares an argument with (strcmp(x, "--option")) must begin an indented
 *    line of `hillwalk <name> --help` followed by its description;
 *  - hillwalk --version names the version and the git revision (or "unknown"), the libraries and
 *    the CPU, and every summary.json carries the same "build" stamp;
 *  - hillwalk verify passes on the shipped hashes and fails (exit 1, FAIL) on a wrong one;
 *  - the program runs from another folder (data found next to the executable), HILLWALK_DATA is
 *    the one override, --out naming a file and --workers beyond the maximum are refused with a
 *    message. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test/util.h"

static char OUT[1 << 16];

static int run_cli(const char *fmt, ...)
{
    char args[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return hwt_run(args, OUT, sizeof OUT);
}

/* 1 if some line of help starts with blanks, then opt, then a blank or the end of the line. */
static int described(const char *help, const char *opt)
{
    size_t k = strlen(opt);
    for (const char *l = help; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
        const char *p = l;
        if (*p != ' ')
            continue;
        while (*p == ' ')
            p++;
        if (strncmp(p, opt, k) == 0 && (p[k] == ' ' || p[k] == '\n' || p[k] == '\0'))
            return 1;
    }
    return 0;
}

static void test_help_describes_every_option(void **state)
{
    (void)state;
    static const char *const cmds[] = {"simulate", "passive", "fit",    "energetics", "nsga2",
                                       "report",   "monitor", "verify", "optimize",   "worker",
                                       "sweep",    "precision", "robust"};
    regex_t re;
    assert_int_equal(regcomp(&re, "strcmp\\([^,()]+, \"(--[a-z0-9-]+)\"\\)", REG_EXTENDED), 0);
    int total = 0, missing = 0;
    for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; c++) {
        char path[256];
        snprintf(path, sizeof path, "apps/cmd_%s.c", cmds[c]);
        char *src = hwt_read_file(path, NULL);
        assert_non_null(src);
        assert_int_equal(run_cli("%s --help", cmds[c]), 0);
        const char *p = src;
        regmatch_t m[2];
        while (regexec(&re, p, 2, m, 0) == 0) {
            char opt[64];
            int len = (int)(m[1].rm_eo - m[1].rm_so);
            snprintf(opt, sizeof opt, "%.*s", len, p + m[1].rm_so);
            p += m[0].rm_eo;
            if (strcmp(opt, "--help") == 0)
                continue;
            total++;
            if (!described(OUT, opt)) {
                print_error("hillwalk %s --help does not describe %s\n", cmds[c], opt);
                missing++;
            }
        }
        free(src);
    }
    regfree(&re);
    assert_int_equal(missing, 0);
    /* the scan found the options (a broken pattern would pass vacuously) */
    assert_true(total > 60);
    /* and the rule itself rejects an option that is only listed in the synopsis */
    assert_false(described("usage: hillwalk x [--foo N]\n  --bar N  the bar\n", "--foo"));
    assert_true(described("usage: hillwalk x [--foo N]\n  --foo N  the foo\n", "--foo"));
}

static void test_version_and_build_stamp(void **state)
{
    (void)state;
    assert_int_equal(run_cli("--version"), 0);
    assert_non_null(strstr(OUT, "hillwalk 0.9.0 (git "));
    assert_non_null(strstr(OUT, "sundials:    6."));
    assert_non_null(strstr(OUT, "suitesparse: "));
    assert_non_null(strstr(OUT, "cpu:         "));
    char rev[64] = "";
    const char *g = strstr(OUT, "(git ");
    assert_non_null(g);
    sscanf(g + 5, "%63[^)]", rev);
    assert_true(strlen(rev) >= 7); /* 12 hex digits, or "unknown" */
    char dir[256];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "cli_help"), 0);
    assert_int_equal(run_cli("simulate --duration 0.2 --quiet --out %s", dir), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *js = hwt_read_file(path, NULL);
    assert_non_null(js);
    char want[128];
    snprintf(want, sizeof want, "\"git_rev\": \"%s\"", rev);
    assert_non_null(strstr(js, "\"build\": {"));
    assert_non_null(strstr(js, want));
    assert_non_null(strstr(js, "\"sundials\": \"6."));
    assert_non_null(strstr(js, "\"cflags\": \"-std=c11"));
    free(js);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_verify(void **state)
{
    (void)state;
    assert_int_equal(run_cli("verify"), 0);
    assert_non_null(strstr(OUT, "PASS walk"));
    assert_non_null(strstr(OUT, "PASS fit"));
    assert_non_null(strstr(OUT, "PASS nsga2"));
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "cli_help"), 0);
    snprintf(path, sizeof path, "%s/verify.yaml", dir);
    /* one hash off by one digit: the walk hash's first digit, whatever it is, changed */
    char from[16], to[16], expect[32];
    {
        FILE *f = fopen("data/verify.yaml", "r");
        assert_non_null(f);
        char text[4096];
        size_t got = fread(text, 1, sizeof text - 1, f);
        fclose(f);
        text[got] = '\0';
        const char *w = strstr(text, "walk: \"");
        assert_non_null(w);
        const char d = w[7], e = d == '0' ? '1' : '0';
        snprintf(from, sizeof from, "walk: \"%c", d);
        snprintf(to, sizeof to, "walk: \"%c", e);
        snprintf(expect, sizeof expect, "expected %c", e);
    }
    assert_int_equal(hwt_write_model_variant("data/verify.yaml", path, from, to), 0);
    assert_int_equal(run_cli("verify --case walk --file %s", path), 1);
    assert_non_null(strstr(OUT, "FAIL walk"));
    assert_non_null(strstr(OUT, expect));
    assert_int_equal(run_cli("verify --case nope"), 2);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_runs_from_anywhere(void **state)
{
    (void)state;
    char exe[PATH_MAX], dir[256];
    assert_non_null(realpath(hwt_hillwalk(), exe));
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "cli_help"), 0);
    /* from another folder: the defaults (model, reference, front) are found beside build/ */
    char args[8192];
    snprintf(args, sizeof args, "--version >/dev/null; cd %s && %s simulate --duration 0.3 --quiet --out run", dir, exe);
    assert_int_equal(run_cli("%s", args), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/run/summary.json", dir);
    assert_true(hwt_count_in_file(path, "data/models/gh2010.yaml", NULL) > 0);
    snprintf(args, sizeof args, "--version >/dev/null; cd %s && %s nsga2 --problem ZDT1 --pop 12 "
             "--generations 1 --workers 0 --quiet --out ns", dir, exe);
    assert_int_equal(run_cli("%s", args), 0);
    snprintf(path, sizeof path, "%s/ns/indicators.json", dir);
    assert_int_equal(hwt_count_in_file(path, "\"igd\": null", NULL), 0);
    /* HILLWALK_DATA: the one override, used as given and named when it holds nothing */
    snprintf(args, sizeof args, "--version >/dev/null; cd %s && HILLWALK_DATA=%s/none %s simulate --duration 0.1", dir, dir, exe);
    assert_int_equal(run_cli("%s", args), 1);
    assert_non_null(strstr(OUT, "/none/models/gh2010.yaml: cannot read"));
    /* every command's default model is DATA's, not a path relative to the current folder */
    static const char *const model_cmds[] = {"sweep --vary gains=1:1:1", "precision", "robust --perturb x.yaml"};
    for (size_t c = 0; c < sizeof model_cmds / sizeof model_cmds[0]; c++) {
        snprintf(args, sizeof args, "--version >/dev/null; cd %s && HILLWALK_DATA=%s/none %s %s --duration 0.1 --out o",
                 dir, dir, exe, model_cmds[c]);
        assert_int_equal(run_cli("%s", args), 1);
        if (!strstr(OUT, "/none/models/gh2010.yaml"))
            print_error("%s: %s\n", model_cmds[c], OUT);
        assert_non_null(strstr(OUT, "/none/models/gh2010.yaml"));
    }
    /* --out naming a file */
    snprintf(path, sizeof path, "%s/file.txt", dir);
    assert_int_equal(hwt_write_file(path, "x\n"), 0);
    assert_int_equal(run_cli("simulate --duration 0.1 --out %s", path), 1);
    assert_non_null(strstr(OUT, "names a file, not a folder"));
    assert_int_equal(run_cli("nsga2 --problem ZDT1 --generations 1 --out %s", path), 1);
    assert_non_null(strstr(OUT, "names a file, not a folder"));
    /* --workers beyond the maximum */
    assert_int_equal(run_cli("nsga2 --problem ZDT1 --workers 100000 --out %s/w", dir), 2);
    assert_non_null(strstr(OUT, "--workers '100000': expected auto or 0..1024"));
    /* --model /dev/zero: refused at once, naming it */
    assert_int_equal(run_cli("simulate --model /dev/zero"), 1);
    assert_non_null(strstr(OUT, "/dev/zero: YAML file is a device"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_describes_every_option),
        cmocka_unit_test(test_version_and_build_stamp),
        cmocka_unit_test(test_verify),
        cmocka_unit_test(test_runs_from_anywhere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
