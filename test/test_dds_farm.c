/* The evaluation farm on loopback (CYCLONEDDS_URI = test/data/cyclonedds-loopback.xml, set here as
 * well as by scripts/runtests.sh; domain ids from the pid, apart from test_dds's): `nsga2 --farm` on
 * a master with `hillwalk worker` processes gives, byte for byte, the population and front of a
 * serial run — with three workers; with one killed (SIGKILL) mid-study, one joining mid-study and one
 * whose hash disagrees (its refusal in the master's log); and with one stopped by SIGTERM, which
 * hands its task back; and in the mixed mode (--farm --workers W: a local pool beside the workers)
 * with a worker and the local pool's process killed.  Every process is waited for with a deadline and killed past it; workers
 * also carry a --duration-limit so none outlives a crashed test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dds/farm.h"
#include "test/util.h"
#include "test/util_proc.h"

typedef hwt_farm farm_fixture;

static int setup(void **state)
{
    static int next; /* one domain per test within this run: 1..96, apart from test_dds's 100.. */
    return hwt_farm_setup(state, "farm", 1 + (int)(getpid() % 24) * 4 + (next++ % 4));
}

/* The serial reference: `nsga2 --workers 0` into dir/serial. */
static void run_serial(const farm_fixture *f, const char *opts)
{
    char args[1024], out[4096];
    snprintf(args, sizeof args, "nsga2 --problem ZDT1 --seed 3 %s --workers 0 --quiet --out %s/serial", opts,
             f->p.dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
}

/* Worker NAME, logging into NAME.log. */
static pid_t start_worker(farm_fixture *f, const char *name, const char *salt)
{
    pid_t p = hwt_farm_start_worker(f, name, NULL, salt, 60);
    assert_true(p > 0);
    return p;
}

/* `nsga2 --farm` on ZDT1 into dir/farm, logging into master.log; workers: --workers (NULL: none). */
static pid_t start_master(farm_fixture *f, const char *pop, const char *gens, const char *delay,
                          const char *workers)
{
    char dom[16], out[300];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(out, sizeof out, "%s/farm", f->p.dir);
    const char *a[] = {"nsga2", "--problem", "ZDT1", "--seed", "3", "--pop", pop, "--generations", gens,
                       "--eval-delay-ms", delay, "--farm", "--domain", dom, "--farm-wait", "20",
                       "--progress", "--out", out, workers ? "--workers" : NULL, workers, NULL};
    pid_t p = hwt_procs_start(&f->p, "master.log", a);
    assert_true(p > 0);
    return p;
}

static void test_three_workers_give_the_serial_front(void **state)
{
    farm_fixture *f = *state;
    run_serial(f, "--pop 20 --generations 6");
    pid_t w[3] = {start_worker(f, "w1", NULL), start_worker(f, "w2", NULL), start_worker(f, "w3", NULL)};
    for (int i = 0; i < 3; i++) {
        char log[32];
        snprintf(log, sizeof log, "w%d.log", i + 1);
        assert_true(hwt_procs_wait_for_text(&f->p, log, "waiting for studies", 10.0));
    }
    pid_t m = start_master(f, "20", "6", "10", NULL);
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 60.0, "master.log"), 0);
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "population.csv"));
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "front.csv"));
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "joined ("), 3);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "140 results"), 1); /* 20 + 6 x 20 evaluations */
    assert_int_equal(hwt_procs_term(&f->p, w, 3, 10.0), 0);
    assert_int_equal(hwt_procs_count(&f->p, "w1.log", "joined study nsga2-ZDT1-"), 1);
}

/* Worker a is killed with SIGKILL 0.6 s into the study; 'late' starts then; 'bad' hashes the
 * content differently and refuses.  Same population and front as the serial run. */
static void test_killed_late_and_mismatched_workers(void **state)
{
    farm_fixture *f = *state;
    run_serial(f, "--pop 20 --generations 10");
    pid_t a = start_worker(f, "a", NULL), b = start_worker(f, "b", NULL), bad = start_worker(f, "bad", "7");
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "bad.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, "20", "10", "30", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "worker a joined", 10.0));
    hwt_sleep(0.6);
    kill(a, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, a, 5.0), -1);
    pid_t late = start_worker(f, "late", NULL);
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 90.0, "master.log"), 0);
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "population.csv"));
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "front.csv"));
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a lost (liveliness)"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker late joined"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker bad refused study nsga2-ZDT1-"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "content hash mismatch"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "220 results"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "bad.log", "refused study"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "late.log", "joined study"), 1);
    const int rest[3] = {b, bad, late};
    assert_int_equal(hwt_procs_term(&f->p, rest, 3, 10.0), 0);
}

/* w1 is stopped by SIGTERM during a 0.6 s evaluation: it hands the task back at once and exits 0;
 * the master gives the task to w2.  Same population and front as the serial run. */
static void test_sigterm_hands_back(void **state)
{
    farm_fixture *f = *state;
    run_serial(f, "--pop 4 --generations 1");
    pid_t w1 = start_worker(f, "w1", NULL), w2 = start_worker(f, "w2", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "w1.log", "waiting for studies", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "w2.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, "4", "1", "600", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "worker w1 joined", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "worker w2 joined", 10.0));
    hwt_sleep(0.3);
    const double t0 = hwt_now();
    kill(w1, SIGTERM);
    assert_int_equal(hwt_procs_wait(&f->p, w1, 5.0), 0);
    assert_true(hwt_now() - t0 < 2.0); /* did not finish the remaining evaluations first */
    assert_int_equal(hwt_procs_count(&f->p, "w1.log", "handed back task"), 1);
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 30.0, "master.log"), 0);
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "population.csv"));
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "front.csv"));
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker w1 handed back task"), 1);
    /* its leave notice follows the hand-back (asserted above); a master that finishes the batch
     * on w2 first may exit before reading it, so it is logged at most once */
    assert_true(hwt_procs_count(&f->p, "master.log", "worker w1 left (stopping)") <= 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "8 results"), 1);
    kill(w2, SIGTERM);
    assert_int_equal(hwt_procs_wait(&f->p, w2, 10.0), 0);
}

/* Kind "hang" of the deadline test: f = (x0, 1 - x0), but x0 > 0.9 sleeps 6 s first. */
static int hang_fn(void *ctx, const double *x, double *fo, double *g)
{
    (void)ctx;
    (void)g;
    if (x[0] > 0.9)
        hwt_sleep(6.0);
    fo[0] = x[0];
    fo[1] = 1.0 - x[0];
    return 0;
}

static int hang_load(void *ctx, const char *kind, const void *content, size_t len, hw_farm_loaded *out,
                     char *err, size_t n)
{
    (void)ctx;
    (void)content;
    (void)len;
    if (strcmp(kind, "hang") != 0) {
        snprintf(err, n, "not hang");
        return -1;
    }
    *out = (hw_farm_loaded){hang_fn, NULL, NULL, 2, 2, 0};
    return 0;
}

/* A worker process of kind "hang" (forked from the test before it joins the domain itself). */
static pid_t fork_hang_worker(farm_fixture *f, const char *name)
{
    fflush(NULL);
    pid_t p = fork();
    if (p == 0) {
        char log[512], err[256];
        snprintf(log, sizeof log, "%s/%s.log", f->p.dir, name);
        FILE *lf = fopen(log, "w");
        hw_farm_worker_def d = {.domain = f->domain, .jobs = 1, .duration_limit = 30, .name = name,
                                .program = "test hang 1", .load = hang_load, .log = lf};
        int st = hw_farm_worker_run(&d, err, sizeof err);
        if (lf)
            fclose(lf);
        _exit(st == 0 ? 0 : 1);
    }
    if (p > 0 && f->p.np < HWT_MAXPROC)
        f->p.pid[f->p.np++] = p;
    return p;
}

/* A task that hangs on a worker (no pool timeout there) passes the master's 0.5 s deadline: its
 * worker stalls, the task is retried alone on another, passes it again and fails as TIMEOUT; the
 * batch's other tasks complete with their values, within a bounded time, and the next batch runs
 * at once on the worker left. */
static void test_deadline_fails_the_hung_task(void **state)
{
    farm_fixture *f = *state;
    pid_t w[3] = {fork_hang_worker(f, "h1"), fork_hang_worker(f, "h2"), fork_hang_worker(f, "h3")};
    for (int i = 0; i < 3; i++) {
        char log[32];
        snprintf(log, sizeof log, "h%d.log", i + 1);
        assert_true(w[i] > 0);
        assert_true(hwt_procs_wait_for_text(&f->p, log, "waiting for studies", 10.0));
    }
    char lp[512], err[256];
    snprintf(lp, sizeof lp, "%s/master.log", f->p.dir);
    FILE *log = fopen(lp, "w");
    assert_non_null(log);
    setvbuf(log, NULL, _IOLBF, 0);
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    hw_nsga2_problem prob = {2, 2, 0, lo, hi};
    hw_farm_def fd = {.domain = f->domain, .study_id = "hang", .program = "test hang 1",
                      .kind = "hang", .content = "x", .content_len = 1, .wait_s = 10,
                      .deadline = 0.5, .log = log};
    hw_farm *farm = NULL;
    assert_int_equal(hw_farm_open(&farm, &fd, &prob, err, sizeof err), 0);
    hw_nsga2_evaluator ev = hw_farm_evaluator(farm);
    double x[12], fo[12];
    int status[6];
    for (int j = 0; j < 6; j++) {
        x[2 * j] = j == 2 ? 0.95 : 0.1 * j;
        x[2 * j + 1] = 0.5;
    }
    const double t0 = hwt_now();
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 6, x, fo, NULL, status), 0);
    const double took = hwt_now() - t0;
    for (int j = 0; j < 6; j++) {
        if (j == 2) {
            assert_int_equal(HW_NSGA2_EVAL_KIND(status[j]), HW_NSGA2_EVAL_TIMEOUT);
            continue;
        }
        assert_int_equal(status[j], HW_NSGA2_EVAL_OK);
        assert_true(fo[2 * j] == x[2 * j] && fo[2 * j + 1] == 1.0 - x[2 * j]);
    }
    assert_true(took > 0.9 && took < 4.0); /* two deadlines, not the 6 s hang */
    int again[2];
    const double t1 = hwt_now();
    assert_int_equal(ev.eval_batch(ev.ctx, &prob, 2, x, fo, NULL, again), 0); /* x0 0 and 0.1 */
    assert_true(again[0] == HW_NSGA2_EVAL_OK && again[1] == HW_NSGA2_EVAL_OK);
    assert_true(hwt_now() - t1 < 2.0); /* on the worker left, not after the stalled ones */
    hw_farm_stats fs = hw_farm_get_stats(farm);
    assert_int_equal(fs.deadline_failed, 1);
    hw_farm_close(&farm);
    fclose(log);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "stalled: no result within 0.5 s"), 2);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "task 2 failed: no result within the deadline"), 1);
    assert_int_equal(hwt_procs_term(&f->p, w, 3, 10.0), 0);
}

/* The master's first child (its local pool's worker), or 0. */
static pid_t first_child(pid_t pid)
{
    char path[64];
    snprintf(path, sizeof path, "/proc/%d/task/%d/children", (int)pid, (int)pid);
    FILE *fp = fopen(path, "r");
    int c = 0;
    if (fp) {
        if (fscanf(fp, "%d", &c) != 1)
            c = 0;
        fclose(fp);
    }
    return (pid_t)c;
}

/* The mixed mode, `--farm --workers 1`: a local pool evaluates beside the workers.  Worker a is
 * killed (SIGKILL) mid-study and so is the local pool's process once; b evaluates throughout.  Same
 * population and front as the serial run; every evaluation placed once, some of them local. */
static void test_mixed_local_and_workers(void **state)
{
    farm_fixture *f = *state;
    run_serial(f, "--pop 20 --generations 10");
    pid_t a = start_worker(f, "a", NULL), b = start_worker(f, "b", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "b.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, "20", "10", "30", "1");
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "worker a joined", 10.0));
    hwt_sleep(0.5);
    kill(a, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, a, 5.0), -1);
    pid_t c = first_child(m);
    assert_true(c > 0);
    kill(c, SIGKILL); /* the pool replaces it and evaluates its individual again */
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 90.0, "master.log"), 0);
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "population.csv"));
    assert_true(hwt_procs_same_file(&f->p, "serial", "farm", "front.csv"));
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a lost (liveliness)"), 1);
    long results = -1, reassigned = -1, local = -1;
    assert_int_equal(hwt_procs_farm_counts(&f->p, "master.log", "hillwalk nsga2", &results,
                                           &reassigned, &local), 0);
    assert_true(results > 0 && local > 0);
    assert_int_equal(results + local, 220); /* 20 + 10 x 20 evaluations, each placed once */
    kill(b, SIGTERM);
    assert_int_equal(hwt_procs_wait(&f->p, b, 10.0), 0);
}

static void test_worker_usage_errors(void **state)
{
    (void)state;
    char out[4096];
    assert_int_equal(hwt_run("worker --jobs 0", out, sizeof out), 2);
    assert_non_null(strstr(out, "--jobs: expected 1..4096, got '0'"));
    assert_int_equal(hwt_run("worker --domain 999", out, sizeof out), 2);
    assert_non_null(strstr(out, "--domain: expected 0..230"));
    assert_int_equal(hwt_run("worker --bogus 1", out, sizeof out), 2);
    assert_non_null(strstr(out, "unknown option '--bogus'"));
    assert_int_equal(hwt_run("nsga2 --problem ZDT1 --farm --farm-wait 0", out, sizeof out), 2);
    assert_non_null(strstr(out, "bad value '0' for --farm-wait"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_three_workers_give_the_serial_front, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_killed_late_and_mismatched_workers, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_sigterm_hands_back, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_deadline_fails_the_hung_task, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_mixed_local_and_workers, setup, hwt_farm_teardown),
        cmocka_unit_test(test_worker_usage_errors),
    };
    return cmocka_run_group_tests_name("dds_farm", tests, NULL, NULL);
}
