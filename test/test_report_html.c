/* report.html of a simulate run: it opens with the headline table (each measure beside the human
 * reference, named), then the figures in the order a gait researcher reads them (angles, moments,
 * GRF, activations, timeline, energy, static stick frames, animation), then the full summary; every
 * gait-cycle legend names the reference (Winter 1991); a malformed headline.csv is refused naming its
 * line.  With HILLWALK_BROWSER=1 and Chromium installed (Debian package chromium; a launch takes
 * seconds, so it is opt-in; skipped with a message otherwise) every figure of the run is parsed by
 * Chromium as strict XML (inline in one XHTML page: a parse error shows as a parsererror element). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/report.h"
#include "test/util.h"

static const char *const FIGS[] = {"angles.svg", "moments.svg", "grf.svg", "activations.svg", "timeline.svg",
                                   "energy.svg", "stick_frames.svg", "stick.svg"};
#define NFIGS (int)(sizeof FIGS / sizeof *FIGS)

static void test_simulate_report(void **state)
{
    (void)state;
    static char out[16384];
    char dir[64], args[256], path[256], err[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "rhtml"), 0);
    snprintf(args, sizeof args, "simulate --duration 3 --quiet --out %s/run", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/run/report.html", dir);
    char *h = hwt_read_file(path, NULL);
    assert_non_null(h);
    /* headline first, with the reference named and the measures in order */
    const char *hl = strstr(h, "<h2>Headline</h2>"), *fg = strstr(h, "<h2>Figures ("), *sm = strstr(h, "<h2>Summary</h2>");
    assert_true(hl && fg && sm && hl < fg && fg < sm);
    assert_non_null(strstr(hl, "human reference (Winter 1991)"));
    static const char *const rows[] = {"<th>Speed</th>", "<th>Step length</th>", "<th>Cadence</th>",
                                       "<th>R hip angle</th>", "<th>R ankle moment</th>", "<th>Vertical GRF first peak</th>",
                                       "<th>Vertical GRF second peak</th>", "<th>Metabolic COT (net)</th>"};
    const char *prev = hl;
    for (size_t i = 0; i < sizeof rows / sizeof *rows; i++) {
        const char *p = strstr(hl, rows[i]);
        if (!p || p < prev) fprintf(stderr, "headline row %s missing or out of order\n", rows[i]);
        assert_true(p && p > prev && p < fg);
        prev = p;
    }
    assert_non_null(strstr(hl, "<th>Speed</th><td>1.")); /* the model's speed, then Winter's 1.325 */
    assert_non_null(strstr(hl, "<td>1.325</td><td>m/s</td>"));
    /* figures in reading order */
    prev = fg;
    for (int i = 0; i < NFIGS; i++) {
        char needle[64];
        snprintf(needle, sizeof needle, "<img src=\"%s\"", FIGS[i]);
        const char *p = strstr(h, needle);
        if (!p || p < prev) fprintf(stderr, "figure %s missing or out of order\n", FIGS[i]);
        assert_true(p && p > prev && p < sm);
        prev = p;
    }
    assert_non_null(strstr(h, "external_loads.xml</a>"));
    free(h);
    /* the reference is named in every gait-cycle legend */
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/run/%s", dir, FIGS[i]);
        assert_true(hwt_count_in_file(path, ">Winter 1991 (mean", NULL) >= 1);
        assert_int_equal(hwt_count_in_file(path, ">reference<", NULL), 0);
    }

    /* Chromium parses every figure as strict XML */
    const char *want = getenv("HILLWALK_BROWSER");
    if (!want || strcmp(want, "1") != 0) {
        fprintf(stderr, "test_report_html: figures not checked in a browser (HILLWALK_BROWSER=1 and the chromium "
                        "package do it)\n");
    } else if (system("command -v chromium >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_report_html: HILLWALK_BROWSER=1 but chromium is not installed (apt-get install "
                        "chromium): figures not checked in a browser\n");
    } else {
        snprintf(path, sizeof path, "%s/all.xhtml", dir);
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fputs("<html xmlns=\"http://www.w3.org/1999/xhtml\"><body>\n", f);
        for (int i = 0; i < NFIGS; i++) {
            char p[256];
            snprintf(p, sizeof p, "%s/run/%s", dir, FIGS[i]);
            char *s = hwt_read_file(p, NULL);
            assert_non_null(s);
            const char *b = strstr(s, "<svg");
            assert_non_null(b);
            fputs(b, f);
            free(s);
        }
        fputs("</body></html>\n", f);
        assert_int_equal(fclose(f), 0);
        char cmd[768];
        snprintf(cmd, sizeof cmd, "timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom "
                                  "file://%s/all.xhtml > %s/dom.txt 2>/dev/null", dir, dir);
        int rc = system(cmd);
        snprintf(path, sizeof path, "%s/dom.txt", dir);
        char *dom = hwt_read_file(path, NULL);
        if (rc != 0 || !dom || !strstr(dom, "<svg")) {
            fprintf(stderr, "test_report_html: chromium did not run here (status %d): figures not checked\n", rc);
        } else {
            if (strstr(dom, "parsererror")) fprintf(stderr, "%.2000s\n", strstr(dom, "parsererror"));
            assert_null(strstr(dom, "parsererror"));
            int nsvg = 0;
            for (const char *p = strstr(dom, "<svg"); p; p = strstr(p + 1, "<svg")) nsvg++;
            assert_int_equal(nsvg, NFIGS);
        }
        free(dom);
    }

    /* a malformed headline.csv is refused, naming its line, and nothing is written */
    snprintf(path, sizeof path, "%s/run/headline.csv", dir);
    assert_int_equal(hwt_write_file(path, "# reference: x\nmeasure,unit,model,reference,note\nSpeed,m/s,1\n"), 0);
    snprintf(path, sizeof path, "%s/run", dir);
    assert_int_equal(hw_report_build(path, NULL, err, sizeof err), HW_ERR_PARSE);
    assert_non_null(strstr(err, "headline.csv:3:"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* report --beside: the other run's headline values in a column named as asked, matched by measure
 * ("–" where it lacks one), and a relative link to its report; a missing folder is refused. */
static void test_beside(void **state)
{
    (void)state;
    static char out[4096];
    char dir[64], path[256], args[512], err[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "rbeside"), 0);
    static const char *const sub[2] = {"a", "a/b"};
    static const char *const csv[2] = {
        "# reference: Winter 1991\nmeasure,unit,model,reference,note\nSpeed,m/s,1.25,1.325,\n"
        "Cadence,steps/min,94.5,105.3,\n",
        "# reference: Winter 1991\nmeasure,unit,model,reference,note\nSpeed,m/s,1.365,1.325,\n"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, sub[k]);
        assert_int_equal(mkdir(path, 0755), 0);
        snprintf(path, sizeof path, "%s/%s/headline.csv", dir, sub[k]);
        assert_int_equal(hwt_write_file(path, csv[k]), 0);
        snprintf(path, sizeof path, "%s/%s/x.svg", dir, sub[k]);
        assert_int_equal(hwt_write_file(path, "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n"), 0);
    }
    snprintf(args, sizeof args, "report %s/a --beside %s/a/b --beside-name GH2010", dir, dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/a/report.html", dir);
    char *h = hwt_read_file(path, NULL);
    assert_non_null(h);
    assert_non_null(strstr(h, "<th>model</th><th>GH2010</th><th>human reference (Winter 1991)</th>"));
    assert_non_null(strstr(h, "<th>Speed</th><td>1.25</td><td>1.365</td><td>1.325</td>"));
    assert_non_null(strstr(h, "<th>Cadence</th><td>94.5</td><td>–</td><td>105.3</td>"));
    assert_non_null(strstr(h, "<a href=\"b/report.html\">GH2010</a>"));
    free(h);
    /* the other way round: a link up */
    snprintf(path, sizeof path, "%s/a/b", dir);
    char bes[128];
    snprintf(bes, sizeof bes, "%s/a", dir);
    assert_int_equal(hw_report_build_beside(path, bes, "Endo 2012", NULL, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/a/b/report.html", dir);
    h = hwt_read_file(path, NULL);
    assert_non_null(h);
    assert_non_null(strstr(h, "<a href=\"../report.html\">Endo 2012</a>"));
    assert_non_null(strstr(h, "<th>Speed</th><td>1.365</td><td>1.25</td><td>1.325</td>"));
    free(h);
    snprintf(path, sizeof path, "%s/a", dir);
    assert_int_equal(hw_report_build_beside(path, "/nonexistent/run", "x", NULL, err, sizeof err), HW_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/run"));
    snprintf(args, sizeof args, "report %s/a --beside-name x", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 2);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_simulate_report),
        cmocka_unit_test(test_beside),
    };
    return cmocka_run_group_tests_name("report_html", tests, NULL, NULL);
}
