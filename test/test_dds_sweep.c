/* `sweep --farm` on loopback (CYCLONEDDS_URI = test/data/cyclonedds-loopback.xml, set here as well
 * as by scripts/runtests.sh; a domain from the pid, worker names and study ids carrying the pid, so
 * another suite's farm on the same domain cannot be mistaken for this one's).  A GH2010 robustness
 * map (12 or 24 walks of 8 s over the gains and the initial speed, a push in each) walked by `hillwalk worker` processes
 * that receive the model, its includes and the reference over DDS writes, byte for byte, the
 * sweep.csv and sweep.svg of a local sweep — with one worker killed (SIGKILL) mid-sweep and one whose
 * hash disagrees (its refusal shown by the master), and in the mixed mode (--farm --workers 1) with
 * the worker killed.  Without workers the sweep fails after --farm-wait with the reason.  Every
 * process is waited for with a deadline and killed past it; workers carry --duration-limit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "apps/farm_kinds.h"
#include "gait/refdata.h"
#include "test/util.h"
#include "test/util_proc.h"

#define VARY1 "gains=0.9:1.0:6"
#define VARY2 "initial.qd.x=1.2:1.4:2"   /* 12 walks */
#define VARY2_MIXED "initial.qd.x=1.2:1.4:4" /* 24 walks */
#define DURATION "8"

typedef hwt_farm fixture;

static int setup(void **state)
{
    static int next; /* a domain per test, any of 1..230 */
    return hwt_farm_setup(state, "ddssweep", 1 + (int)(((long)getpid() * 13 + next++) % 230));
}

/* Worker swNAME-pid, logging into NAME.log; its full name into full[64]. */
static pid_t start_worker(fixture *f, const char *name, const char *salt, char *full)
{
    snprintf(full, 64, "sw%s-%ld", name, (long)getpid());
    pid_t p = hwt_farm_start_worker(f, name, full, salt, 90);
    assert_true(p > 0);
    return p;
}

/* The local sweep, serial; its wall time in s (the farm's tests time their kills by it, so a slow
 * build or a loaded machine stretches them alike). */
static double local_sweep(fixture *f, const char *vary2)
{
    char args[1024], out[4096];
    const double t0 = hwt_now();
    snprintf(args, sizeof args, "sweep --vary " VARY1 " --vary %s --duration " DURATION
             " --push force=30,duration=0.1,t=2 --out %s/local", vary2, f->p.dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    return hwt_now() - t0;
}

static pid_t start_master(fixture *f, const char *vary2, const char *workers)
{
    char dom[16], fo[300];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(fo, sizeof fo, "%s/farm", f->p.dir);
    const char *ma[] = {"sweep", "--vary", VARY1, "--vary", vary2, "--duration", DURATION,
                        "--push", "force=30,duration=0.1,t=2", "--farm", "--domain", dom,
                        "--farm-wait", "30", "--out", fo, workers ? "--workers" : NULL, workers,
                        NULL};
    pid_t m = hwt_procs_start(&f->p, "master.log", ma);
    assert_true(m > 0);
    return m;
}

/* Worker `name` in use by the master: the master logs that it joined once it has the worker's
 * FarmJoin and reaches its task reader, and hands it a walk in the same pass.  The worker's own
 * "joined study" says less: that its result writer reaches the master, not that the master has
 * heard of it yet (on a loaded machine its FarmJoin can reach the master much later, and a worker
 * killed before that was never known to the master, which is then right to log no loss). */
static void wait_master_uses(fixture *f, const char *name)
{
    char want[160];
    snprintf(want, sizeof want, "worker %s joined", name);
    if (!hwt_procs_wait_for_text(&f->p, "master.log", want, 30.0))
        hwt_procs_show(&f->p, "master.log");
    assert_int_equal(hwt_procs_count(&f->p, "master.log", want), 1);
}

static void test_sweep_farm_survives_a_killed_worker(void **state)
{
    fixture *f = *state;
    char a[64], b[64], bad[64], want[160];
    const double t_local = local_sweep(f, VARY2);
    pid_t pa = start_worker(f, "a", NULL, a), pbad = start_worker(f, "bad", "7", bad);
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "bad.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, VARY2, NULL);
    /* killed while it holds a walk: b starts once the master uses a, so by the kill the two have
     * walked at most 0.4 of the serial time and a holds one of the walks left; the master can
     * finish only by losing a and giving its walk to b */
    wait_master_uses(f, a);
    pid_t pb = start_worker(f, "b", NULL, b);
    hwt_sleep(0.2 * t_local);
    kill(pa, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, pa, 5.0), -1);
    assert_true(hwt_procs_wait_for_text(&f->p, "b.log", "waiting for studies", 10.0));
    int rc = hwt_procs_wait_shown(&f->p, m, 120.0, "master.log");
    if (rc != 0)
        hwt_procs_show(&f->p, "b.log");
    assert_int_equal(rc, 0);
    assert_true(hwt_procs_same_file(&f->p, "local", "farm", "sweep.csv"));
    assert_true(hwt_procs_same_file(&f->p, "local", "farm", "sweep.svg"));
    snprintf(want, sizeof want, "worker %s lost (liveliness)", a);
    if (hwt_procs_count(&f->p, "master.log", want) != 1) /* what the master saw instead */
        hwt_procs_show(&f->p, "master.log");
    assert_int_equal(hwt_procs_count(&f->p, "master.log", want), 1);
    snprintf(want, sizeof want, "worker %s refused study sweep-gh2010-", bad);
    if (hwt_procs_count(&f->p, "master.log", want) != 1)
        hwt_procs_show(&f->p, "master.log");
    assert_int_equal(hwt_procs_count(&f->p, "master.log", want), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "content hash mismatch"), 1);
    long results = 0, reassigned = 0, local = 0;
    assert_int_equal(hwt_procs_farm_counts(&f->p, "master.log", "hillwalk sweep", &results, &reassigned,
                                           &local), 0);
    assert_int_equal(results, 12);
    assert_true(reassigned >= 1); /* a held a walk when it died */
    assert_int_equal(local, 0);
    const int rest[2] = {pb, pbad};
    assert_int_equal(hwt_procs_term(&f->p, rest, 2, 10.0), 0);
}

/* `sweep --farm --workers 1`: the master's local pool walks beside worker a, which is killed
 * mid-sweep (after it delivered some walks: on the two slots the sweep takes about half the serial
 * time, a quarter of which a walks, from the master's first use of it, before it is killed);
 * the local pool finishes alone.  The local files; every walk placed once, some on each side. */
static void test_sweep_mixed_local_and_worker(void **state)
{
    fixture *f = *state;
    char a[64], want[160];
    const double t_local = local_sweep(f, VARY2_MIXED);
    pid_t pa = start_worker(f, "a", NULL, a);
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, VARY2_MIXED, "1");
    wait_master_uses(f, a);
    hwt_sleep(0.25 * t_local);
    kill(pa, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, pa, 5.0), -1);
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 120.0, "master.log"), 0);
    assert_true(hwt_procs_same_file(&f->p, "local", "farm", "sweep.csv"));
    assert_true(hwt_procs_same_file(&f->p, "local", "farm", "sweep.svg"));
    snprintf(want, sizeof want, "worker %s lost (liveliness)", a);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", want), 1);
    long results = -1, reassigned = -1, local = -1;
    assert_int_equal(hwt_procs_farm_counts(&f->p, "master.log", "hillwalk sweep", &results, &reassigned,
                                           &local), 0);
    assert_true(results > 0 && local > 0);
    assert_int_equal(results + local, 24);
}

/* No worker on the domain: the sweep fails after --farm-wait, saying why, and writes no map. */
static void test_sweep_farm_without_workers_fails_in_time(void **state)
{
    fixture *f = *state;
    char dom[16], fo[300], csv[340];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(fo, sizeof fo, "%s/none", f->p.dir);
    const char *ma[] = {"sweep", "--vary", "gains=0.9:1.0:2", "--duration", "1", "--farm",
                        "--domain", dom, "--farm-wait", "2", "--out", fo, NULL};
    const double t0 = hwt_now();
    pid_t m = hwt_procs_start(&f->p, "master.log", ma);
    assert_true(m > 0);
    assert_int_equal(hwt_procs_wait(&f->p, m, 30.0), 1);
    assert_true(hwt_now() - t0 < 20.0);
    if (hwt_procs_count(&f->p, "master.log", "hillwalk sweep: sweep: the evaluator failed") != 1)
        hwt_procs_show(&f->p, "master.log");
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "hillwalk sweep: sweep: the evaluator failed"), 1);
    snprintf(csv, sizeof csv, "%s/sweep.csv", fo);
    assert_int_not_equal(access(csv, F_OK), 0);
}

/* Kind "sweep" without DDS: a model with two includes, a params file and a reference in folders
 * with blanks in their names, packed by the master's code and unpacked by the worker's, walks the
 * same points to the same bits as the files read in place; the unpacked folder is gone afterwards;
 * bad content is refused with the line and what was expected. */
static void test_sweep_content_round_trip(void **state)
{
    fixture *f = *state;
    char root[400], mp[500], pp[500], rp[500], err[2048];
    snprintf(root, sizeof root, "%s/my sweep", f->p.dir);
    assert_int_equal(hwt_farm_model_tree(root, "the params", "ref.csv"), 0);
    snprintf(mp, sizeof mp, "%s/models/gh2010.yaml", root);
    snprintf(pp, sizeof pp, "%s/the params/p.yaml", root);
    snprintf(rp, sizeof rp, "%s/ref.csv", root);
    assert_int_equal(hwt_write_file(pp, "set: {controllers.terms.sol_kf.kp: 1.25}\n"), 0);
    static hw_walker_model m;
    static hw_refdata ref;
    hw_sweep_axis ax[2];
    assert_int_equal(hw_walker_model_load(&m, mp, pp, err, sizeof err), 0);
    m.duration = 1.5;
    const char *push = "force=40,duration=0.1,t=0.8";
    assert_int_equal(hw_walker_set_push(&m, push, err, sizeof err), 0);
    assert_int_equal(hw_sweep_axis_init(&ax[0], &m, "gain:sol_kf", 0.9, 1.1, 3, err, sizeof err), 0);
    assert_int_equal(hw_sweep_axis_init(&ax[1], &m, "push.force", 0.0, 60.0, 2, err, sizeof err), 0);
    assert_int_equal(hw_refdata_load(&ref, rp, err, sizeof err), 0);
    const hw_farm_sweep_def d = {mp, pp, rp, m.duration, push, ax, 2};
    char *content = NULL;
    size_t len = 0;
    assert_int_equal(hw_farm_sweep_content(&d, &content, &len, err, sizeof err), 0);
    assert_non_null(strstr(content, "model models/gh2010.yaml\n"));
    assert_non_null(strstr(content, "params the params/p.yaml\n"));
    assert_non_null(strstr(content, "file models/skeleton7.yaml "));
    assert_non_null(strstr(content, "axis 0.9 1.1 3 gain:sol_kf\n"));
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s/tmp", f->p.dir);
    hw_farm_loaded L;
    memset(&L, 0, sizeof L);
    assert_int_equal(hwt_farm_load_in(tmp, hw_farm_load, "sweep", content, len, &L, err, sizeof err), 0);
    assert_int_equal(L.nvar, 2);
    assert_int_equal(L.nobj, HW_SWEEP_NRES);
    assert_int_equal(L.ncon, 0);
    hw_sweep_eval e;
    assert_int_equal(hw_sweep_eval_init(&e, &m, &ref, ax, 2, err, sizeof err), 0);
    const double x[3][2] = {{1.0, 0.0}, {0.9, 60.0}, {1.1, 30.0}};
    for (int k = 0; k < 3; k++) {
        double fa[HW_SWEEP_NRES], fb[HW_SWEEP_NRES];
        assert_int_equal(hw_sweep_eval_fn(&e, x[k], fa, NULL), 0);
        assert_int_equal(L.fn(L.ctx, x[k], fb, NULL), 0);
        assert_memory_equal(fa, fb, sizeof fa);
    }
    /* the params file and the push travelled: without them the walk differs */
    static hw_walker_model plain;
    assert_int_equal(hw_walker_model_load(&plain, mp, NULL, err, sizeof err), 0);
    plain.duration = 1.5;
    hw_sweep_eval ep;
    assert_int_equal(hw_sweep_eval_init(&ep, &plain, &ref, ax, 2, err, sizeof err), 0);
    double fa[HW_SWEEP_NRES], fb[HW_SWEEP_NRES];
    assert_int_equal(hw_sweep_eval_fn(&ep, x[0], fa, NULL), 0);
    assert_int_equal(L.fn(L.ctx, x[0], fb, NULL), 0);
    assert_true(memcmp(fa, fb, sizeof fa) != 0);
    hw_sweep_eval_deinit(&ep);
    hw_sweep_eval_deinit(&e);
    L.release(L.ctx);
    assert_int_equal(rmdir(tmp), 0); /* nothing left of the unpacked files */
    /* bad content */
    const char dotdot[] = "hillwalk-sweep 1\nmodel ../m.yaml\n";
    assert_int_not_equal(hw_farm_load(NULL, "sweep", dotdot, sizeof dotdot - 1, &L, err, sizeof err), 0);
    assert_non_null(strstr(err, "content:2: 'model ../m.yaml' (expected model, params, ref"));
    const char noaxis[] = "hillwalk-sweep 1\nmodel m.yaml\nref r.csv\nduration 1\nfile m.yaml 1\nx\n";
    assert_int_not_equal(hw_farm_load(NULL, "sweep", noaxis, sizeof noaxis - 1, &L, err, sizeof err), 0);
    assert_non_null(strstr(err, "content: expected model, ref, duration, an axis and files"));
    const char study[] = "hillwalk-study 1\n";
    assert_int_not_equal(hw_farm_load(NULL, "sweep", study, sizeof study - 1, &L, err, sizeof err), 0);
    assert_non_null(strstr(err, "content:1: 'hillwalk-study 1' (expected 'hillwalk-sweep 1')"));
    /* an axis the worker's model refuses is refused at load, naming the axis */
    static const char bad_axis[] = "axis 0 1 2 gain:no_such_term\n";
    char *text = malloc(len + sizeof bad_axis);
    assert_non_null(text);
    char *at = strstr(content, "axis 0.9");
    size_t head = (size_t)(at - content);
    memcpy(text, content, head);
    memcpy(text + head, bad_axis, sizeof bad_axis - 1);
    memcpy(text + head + sizeof bad_axis - 1, at, len - head);
    assert_int_not_equal(hw_farm_load(NULL, "sweep", text, len + sizeof bad_axis - 1, &L, err,
                                      sizeof err), 0);
    assert_non_null(strstr(err, "no controller term named 'no_such_term'"));
    free(text);
    free(content);
}

static void test_sweep_dds_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(hwt_farm_usage_errors("sweep --vary gains=1:1:1 --out y"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_sweep_farm_survives_a_killed_worker, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_sweep_mixed_local_and_worker, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_sweep_farm_without_workers_fails_in_time, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_sweep_content_round_trip, setup, hwt_farm_teardown),
        cmocka_unit_test(test_sweep_dds_usage_errors),
    };
    return cmocka_run_group_tests_name("dds_sweep", tests, NULL, NULL);
}
