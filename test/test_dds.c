/* dds/ on loopback (CYCLONEDDS_URI = test/data/cyclonedds-loopback.xml, set here as well as by
 * scripts/runtests.sh; domain ids from the pid, so parallel runs keep apart).  A monitor receives a
 * walk's live state at the requested rate, in order, and its summary with the walk's own figures;
 * a monitor that joins after the walk ended receives the summary (transient-local) but no live
 * sample (volatile); one that joins after a study ended receives its last generation's progress.
 * Every child process is waited for with a deadline and killed past it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test/util.h"
#include "test/util_proc.h"

typedef struct dds_fixture {
    char dir[256];
    int domain;
} dds_fixture;

static int setup(void **state)
{
    if (hwt_set_loopback_uri() != 0)
        return -1; /* run from the repository root */
    dds_fixture *f = calloc(1, sizeof *f);
    if (!f || hwt_mkdtemp(f->dir, sizeof f->dir, "dds") != 0)
        return -1;
    f->domain = 100 + (int)(getpid() % 60) * 2; /* 100..218: two per run (one per test) */
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    dds_fixture *f = *state;
    hwt_rmtree(f->dir);
    free(f);
    return 0;
}

/* The CSV rows of `kind` for run `id`: count, and the field `col` (0-based) of each row into v[]
 * (up to nv). */
static int csv_rows(const char *path, const char *kind, const char *id, int col, double *v, int nv)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    char line[1024], pre[160];
    snprintf(pre, sizeof pre, "%s,%s,", kind, id);
    int n = 0;
    while (fgets(line, sizeof line, fp))
        if (strncmp(line, pre, strlen(pre)) == 0) {
            const char *p = line;
            for (int c = 0; c < col && p; c++) {
                p = strchr(p, ',');
                p = p ? p + 1 : NULL;
            }
            if (n < nv)
                v[n] = p ? strtod(p, NULL) : (double)NAN;
            n++;
        }
    fclose(fp);
    return n;
}

static void test_monitor_gets_live_and_summary(void **state)
{
    dds_fixture *f = *state;
    char dom[16], csv[300], mlog[300], id[64], args[512], out[8192];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(csv, sizeof csv, "%s/monitor.csv", f->dir);
    snprintf(mlog, sizeof mlog, "%s/monitor.log", f->dir);
    snprintf(id, sizeof id, "live-%ld", (long)getpid());
    const char *margs[] = {"monitor", "--domain", dom, "--duration", "30", "--summaries", "1",
                           "--lines", "--csv", csv, NULL};
    pid_t mon = hwt_spawn_logged(mlog, margs);
    assert_true(mon > 0);
    assert_true(hwt_wait_for_text(mlog, "listening on domain", 10.0));
    /* 2 s at 50 Hz: samples at t = 0, 0.02, ..., 2.00 */
    snprintf(args, sizeof args,
             "simulate --duration 2 --live --live-rate 50 --live-wait 10 --domain %s --run-id %s",
             dom, id);
    int rc = hwt_run(args, out, sizeof out);
    int mrc = hwt_wait_exit(mon, 20.0);
    if (rc != 0 || mrc != 0) {
        char *ml = hwt_read_file(mlog, NULL);
        fprintf(stderr, "simulate (%d):\n%s\nmonitor (%d):\n%s\n", rc, out, mrc, ml ? ml : "");
        free(ml);
    }
    assert_int_equal(rc, 0);
    assert_int_equal(mrc, 0); /* it stopped at its first summary, well before --duration */
    assert_non_null(strstr(out, "published 101 live sample(s) (0 dropped"));
    double t[128];
    int nl = csv_rows(csv, "live", id, 3, t, 128);
    /* best-effort on loopback: everything after the match arrives; allow a few lost */
    assert_true(nl >= 90 && nl <= 101);
    for (int i = 0; i < nl && i < 128; i++) {
        assert_true(fabs(t[i] * 50.0 - round(t[i] * 50.0)) < 1e-6); /* at k / HZ */
        if (i > 0)
            assert_true(t[i] > t[i - 1]);
    }
    assert_true(fabs(t[nl - 1] - 2.0) < 1e-9);
    /* the summary carries the walk's figures: distance as simulate printed it */
    double d[2];
    assert_int_equal(csv_rows(csv, "summary", id, 4, d, 2), 1);
    const char *p = strstr(out, "distance ");
    assert_non_null(p);
    assert_true(fabs(strtod(p + 9, NULL) - d[0]) < 1e-3);
    assert_true(d[0] > 1.0);
}

static void test_late_monitor_gets_summary(void **state)
{
    dds_fixture *f = *state;
    char dom[16], csv[300], mlog[300], slog[300], id[64];
    snprintf(dom, sizeof dom, "%d", f->domain + 1);
    snprintf(csv, sizeof csv, "%s/late.csv", f->dir);
    snprintf(mlog, sizeof mlog, "%s/late.log", f->dir);
    snprintf(slog, sizeof slog, "%s/sim.log", f->dir);
    snprintf(id, sizeof id, "late-%ld", (long)getpid());
    const char *sargs[] = {"simulate", "--duration", "1", "--live", "--domain", dom, "--run-id",
                           id, "--live-linger", "20", NULL};
    pid_t sim = hwt_spawn_logged(slog, sargs);
    assert_true(sim > 0);
    /* the walk has ended and its summary is written before the monitor starts */
    int ended = hwt_wait_for_text(slog, "and the summary as", 20.0);
    const char *margs[] = {"monitor", "--domain", dom, "--duration", "15", "--summaries", "1",
                           "--lines", "--csv", csv, NULL};
    pid_t mon = ended ? hwt_spawn_logged(mlog, margs) : -1;
    int mrc = mon > 0 ? hwt_wait_exit(mon, 20.0) : -2;
    kill(sim, SIGTERM); /* still lingering */
    hwt_wait_exit(sim, 5.0);
    assert_true(ended);
    assert_int_equal(mrc, 0);
    double d[2];
    assert_int_equal(csv_rows(csv, "summary", id, 4, d, 2), 1);
    assert_true(d[0] > 0.5);
    assert_int_equal(csv_rows(csv, "live", id, 3, d, 2), 0); /* live state is volatile */
}

static void test_late_monitor_gets_progress(void **state)
{
    dds_fixture *f = *state;
    char dom[16], out[300], mlog[300], nlog[300], id[64], done[340], want[128];
    snprintf(dom, sizeof dom, "%d", f->domain + 1); /* after the summary test on this domain */
    snprintf(out, sizeof out, "%s/zdt1", f->dir);
    snprintf(mlog, sizeof mlog, "%s/prog.log", f->dir);
    snprintf(nlog, sizeof nlog, "%s/nsga2.log", f->dir);
    snprintf(done, sizeof done, "%s/indicators.json", out);
    snprintf(id, sizeof id, "study-%ld", (long)getpid());
    const char *nargs[] = {"nsga2", "--problem", "ZDT1", "--pop", "8", "--generations", "5",
                           "--workers", "0", "--out", out, "--quiet", "--live", "--domain", dom,
                           "--study-id", id, "--live-linger", "20", NULL};
    pid_t ns = hwt_spawn_logged(nlog, nargs);
    assert_true(ns > 0);
    int ended = 0;
    for (double end = hwt_now() + 20.0; !ended && hwt_now() < end; hwt_sleep(0.02))
        ended = access(done, R_OK) == 0;
    hwt_sleep(0.1); /* the outputs are written before the last progress is acknowledged */
    const char *margs[] = {"monitor", "--domain", dom, "--duration", "1.5", "--lines", NULL};
    pid_t mon = ended ? hwt_spawn_logged(mlog, margs) : -1;
    int mrc = mon > 0 ? hwt_wait_exit(mon, 20.0) : -2;
    kill(ns, SIGTERM);
    hwt_wait_exit(ns, 5.0);
    assert_true(ended);
    assert_int_equal(mrc, 0);
    snprintf(want, sizeof want, "study %s: generation 5, 48 evaluations", id);
    if (hwt_count_in_file(mlog, want, NULL) != 1) {
        char *ml = hwt_read_file(mlog, NULL);
        fprintf(stderr, "monitor:\n%s\n", ml ? ml : "");
        free(ml);
    }
    assert_int_equal(hwt_count_in_file(mlog, want, NULL), 1); /* the latest, once */
}

static void test_usage_errors(void **state)
{
    (void)state;
    char out[4096];
    const char *bad[] = {"monitor --domain 231", "monitor --duration -1", "monitor --frob",
                         "simulate --live --live-rate 0", "simulate --live --domain x",
                         "simulate --live --live-wait -2"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = hwt_run(bad[i], out, sizeof out);
        if (rc != 2)
            fprintf(stderr, "'%s' -> %d:\n%s\n", bad[i], rc, out);
        assert_int_equal(rc, 2);
        assert_non_null(strstr(out, "usage"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_monitor_gets_live_and_summary),
        cmocka_unit_test(test_late_monitor_gets_summary),
        cmocka_unit_test(test_late_monitor_gets_progress),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
