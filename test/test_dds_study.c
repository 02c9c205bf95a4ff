/* `optimize --farm` and `optimize --live` on loopback (CYCLONEDDS_URI = test/data/cyclonedds-
 * loopback.xml, set here as well as by scripts/runtests.sh; domains 219..230 from the pid, apart
 * from test_dds's and test_dds_farm's).  A tiny GH2010 study (8 walkers, 3 generations, 3 s walks)
 * evaluated by `hillwalk worker` processes that receive the study's files over DDS writes, byte for
 * byte, the evaluation record, archive, log and front of a serial run — with one worker killed
 * (SIGKILL) mid-study, one joining mid-study and one whose hash disagrees (its refusal shown by the
 * master), and in the mixed mode (--farm --workers 1) with the worker killed; a derived study
 * (`base:`) likewise, its base travelling with it.  A monitor that joins after an `optimize --live` study ended receives its last generation.
 * Every process is waited for with a deadline and killed past it; workers carry --duration-limit. */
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
#include "test/util.h"
#include "test/util_proc.h"

#define STUDY "data/studies/gh2010_reflex.yaml"

typedef hwt_farm fixture;

static int setup(void **state)
{
    static int next; /* a domain per test: 219..230, three per run */
    return hwt_farm_setup(state, "ddsstudy", 219 + (int)(getpid() % 4) * 3 + (next++ % 3));
}

/* Worker NAME, logging into NAME.log. */
static pid_t start_worker(fixture *f, const char *name, const char *salt)
{
    pid_t p = hwt_farm_start_worker(f, name, NULL, salt, 90);
    assert_true(p > 0);
    return p;
}

/* The tiny study (study: NULL for STUDY) serially into dir/serial. */
static void run_serial(const fixture *f, const char *study)
{
    char args[1024], out[4096];
    snprintf(args, sizeof args, "optimize --study '%s' --pop 8 --generations 3 --duration 3 "
             "--workers 0 --quiet --out %s/serial", study ? study : STUDY, f->p.dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
}

/* The tiny study (study: NULL for STUDY) on the farm into dir/farm, logging into master.log;
 * workers: --workers (NULL: none). */
static pid_t start_master(fixture *f, const char *study, const char *workers)
{
    char dom[16], fo[300];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(fo, sizeof fo, "%s/farm", f->p.dir);
    const char *ma[] = {"optimize", "--study", study ? study : STUDY, "--pop", "8", "--generations", "3",
                        "--duration", "3", "--farm", "--domain", dom, "--farm-wait", "30",
                        "--progress", "--out", fo, workers ? "--workers" : NULL, workers, NULL};
    pid_t m = hwt_procs_start(&f->p, "master.log", ma);
    assert_true(m > 0);
    return m;
}

/* The farm run's record, archive, log and front are the serial run's, byte for byte. */
static void assert_serial_files(const fixture *f)
{
    static const char *const files[] = {"evaluations.csv", "archive.csv", "log.csv", "front.csv"};
    for (int i = 0; i < 4; i++)
        assert_true(hwt_procs_same_file(&f->p, "serial", "farm", files[i]));
}

static void test_study_farm_survives_workers(void **state)
{
    fixture *f = *state;
    run_serial(f, NULL);
    pid_t a = start_worker(f, "a", NULL), bad = start_worker(f, "bad", "7");
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    assert_true(hwt_procs_wait_for_text(&f->p, "bad.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, NULL, NULL);
    /* killed once the first generation is in, so tasks of the second are lost with it */
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "gen 0/3", 30.0));
    kill(a, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, a, 5.0), -1);
    pid_t late = start_worker(f, "late", NULL);
    int rc = hwt_procs_wait_shown(&f->p, m, 120.0, "master.log");
    if (rc != 0)
        hwt_procs_show(&f->p, "late.log");
    assert_int_equal(rc, 0);
    assert_serial_files(f);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a joined"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a lost (liveliness)"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker late joined"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker bad refused study optimize-gh2010_reflex-"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "content hash mismatch"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "32 results"), 1); /* 8 + 3 x 8 walks */
    assert_int_equal(hwt_procs_count(&f->p, "late.log", "joined study optimize-gh2010_reflex-"), 1);
    const int rest[2] = {bad, late};
    assert_int_equal(hwt_procs_term(&f->p, rest, 2, 10.0), 0);
}

/* The mixed mode, `optimize --farm --workers 1`: the master's local pool evaluates beside worker
 * a, which is killed (SIGKILL) after a generation it walked in; the local pool finishes the study
 * alone.
 * The serial run's record, archive, log and front; every walk placed once, some on each side. */
static void test_study_mixed_local_and_worker(void **state)
{
    fixture *f = *state;
    run_serial(f, NULL);
    pid_t a = start_worker(f, "a", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, NULL, "1");
    /* The local pool walks from the start, a only from when the master has heard of it, which on
     * a loaded machine can be late in the first generation, with no walk left for a.  The
     * generation after the one in progress then starts with a live and ends only with a result of
     * a's; a is killed once it has ended, with generations left. */
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", "worker a joined", 30.0));
    char gen[32];
    snprintf(gen, sizeof gen, ": gen %d/3", hwt_procs_count(&f->p, "master.log", ": gen ") + 1);
    assert_true(hwt_procs_wait_for_text(&f->p, "master.log", gen, 30.0));
    kill(a, SIGKILL);
    assert_int_equal(hwt_procs_wait(&f->p, a, 5.0), -1);
    assert_int_equal(hwt_procs_wait_shown(&f->p, m, 120.0, "master.log"), 0);
    assert_serial_files(f);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a joined"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker a lost (liveliness)"), 1);
    long results = -1, reassigned = -1, local = -1;
    assert_int_equal(hwt_procs_farm_counts(&f->p, "master.log", "hillwalk optimize", &results,
                                           &reassigned, &local), 0);
    assert_true(results > 0 && local > 0);
    assert_int_equal(results + local, 32); /* 8 + 3 x 8 walks */
}

/* A derived study (`base:` in another folder, study/study_derive.c) on the farm: its base travels
 * with it (a worker without it would refuse the study), and worker a's record, archive, log and
 * front are the serial run's. */
static void test_derived_study_farm(void **state)
{
    fixture *f = *state;
    char root[400], b[500], d[520];
    snprintf(root, sizeof root, "%s/tree", f->p.dir);
    assert_int_equal(hwt_farm_model_tree(root, "studies", "models/ref.csv"), 0);
    snprintf(b, sizeof b, "%s/studies/b.yaml", root);
    static const char *const base =
        "model: ../models/gh2010.yaml\nreference: ../models/ref.csv\nparameters:\n"
        "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44}\n"
        "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32}\n"
        "  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.44}\n"
        "objectives: [cot_metab, one_minus_mean_R]\n";
    static const char *const derived =
        "base: ../b.yaml\nremove_parameters: [controllers.terms.gas_kf.kp]\nparameters:\n"
        "  - {name: controllers.terms.sol_kf.kp, upper: 1.3}\n"
        "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6}\n";
    assert_int_equal(hwt_write_file(b, base), 0);
    snprintf(d, sizeof d, "%s/studies/v", root);
    assert_int_equal(mkdir(d, 0700), 0);
    snprintf(d, sizeof d, "%s/studies/v/d.yaml", root);
    assert_int_equal(hwt_write_file(d, derived), 0);
    run_serial(f, d);
    pid_t a = start_worker(f, "a", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "a.log", "waiting for studies", 10.0));
    pid_t m = start_master(f, d, NULL);
    int rc = hwt_procs_wait_shown(&f->p, m, 120.0, "master.log");
    if (rc != 0)
        hwt_procs_show(&f->p, "a.log");
    assert_int_equal(rc, 0);
    assert_serial_files(f);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "32 results"), 1); /* 8 + 3 x 8 walks */
    assert_int_equal(hwt_procs_count(&f->p, "a.log", "joined study optimize-d-"), 1);
    const int rest[1] = {a};
    assert_int_equal(hwt_procs_term(&f->p, rest, 1, 10.0), 0);
}

/* A worker refuses a study it cannot load (a missing file in the content is not possible from the
 * CLI; a study naming an unknown kind is: the nsga2 worker test covers that) — here: a study whose
 * model is named by an absolute path is refused with the reason, and the master shows it. */
static void test_absolute_model_path_is_refused(void **state)
{
    fixture *f = *state;
    char cwd[1024], sp[400], text[3 * 1024 + 512], dom[16], so[300];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(sp, sizeof sp, "%s/abs.yaml", f->p.dir);
    snprintf(text, sizeof text,
             "model: %s/data/models/gh2010.yaml\n"
             "reference: %s/data/reference/winter1991_normal.csv\n"
             "parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44}\n"
             "objectives: [cot_metab, one_minus_mean_R]\npopulation: 4\ngenerations: 1\n",
             cwd, cwd);
    assert_int_equal(hwt_write_file(sp, text), 0);
    pid_t w = start_worker(f, "w", NULL);
    assert_true(hwt_procs_wait_for_text(&f->p, "w.log", "waiting for studies", 10.0));
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(so, sizeof so, "%s/abs", f->p.dir);
    const char *ma[] = {"optimize", "--study", sp, "--duration", "1", "--farm", "--domain", dom,
                        "--farm-wait", "3", "--quiet", "--out", so, NULL};
    pid_t m = hwt_procs_start(&f->p, "master.log", ma);
    assert_true(m > 0);
    assert_int_equal(hwt_procs_wait(&f->p, m, 30.0), 1); /* no live worker for 3 s */
    if (hwt_procs_count(&f->p, "master.log", "names its model or params file by an absolute path") != 1)
        hwt_procs_show(&f->p, "master.log");
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "worker w refused study optimize-abs-"), 1);
    assert_int_equal(hwt_procs_count(&f->p, "master.log", "names its model or params file by an absolute path"), 1);
    kill(w, SIGTERM);
    assert_int_equal(hwt_procs_wait(&f->p, w, 10.0), 0);
}

static void test_late_monitor_gets_study_progress(void **state)
{
    fixture *f = *state;
    char dom[16], out[300], done[340], id[64], want[160];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(out, sizeof out, "%s/live", f->p.dir);
    snprintf(done, sizeof done, "%s/summary.json", out);
    snprintf(id, sizeof id, "ostudy-%ld", (long)getpid());
    const char *oa[] = {"optimize", "--study", STUDY, "--pop", "8", "--generations", "2",
                        "--duration", "3", "--workers", "0", "--quiet", "--live", "--domain", dom,
                        "--study-id", id, "--live-linger", "20", "--out", out, NULL};
    pid_t o = hwt_procs_start(&f->p, "optimize.log", oa);
    assert_true(o > 0);
    int ended = 0;
    for (double end = hwt_now() + 60.0; !ended && hwt_now() < end; hwt_sleep(0.05))
        ended = access(done, R_OK) == 0;
    assert_true(ended);
    const char *mo[] = {"monitor", "--domain", dom, "--duration", "1.5", "--lines", NULL};
    pid_t mon = hwt_procs_start(&f->p, "monitor.log", mo);
    assert_int_equal(hwt_procs_wait(&f->p, mon, 20.0), 0);
    kill(o, SIGTERM);
    hwt_procs_wait(&f->p, o, 5.0);
    snprintf(want, sizeof want, "study %s: generation 2, 24 evaluations", id);
    if (hwt_procs_count(&f->p, "monitor.log", want) != 1)
        hwt_procs_show(&f->p, "monitor.log");
    assert_int_equal(hwt_procs_count(&f->p, "monitor.log", want), 1);
}

/* Kind "study" without DDS: a study in folders with blanks in their names, its model with two
 * includes, packed by the master's code and unpacked by the worker's, evaluates the same gene
 * vectors to the same bits as the study read in place; the unpacked folder is gone afterwards. */
static void test_study_content_round_trip(void **state)
{
    fixture *f = *state;
    char root[400], sp[500], err[2048];
    snprintf(root, sizeof root, "%s/my study", f->p.dir);
    assert_int_equal(hwt_farm_model_tree(root, "the studies", "models/ref.csv"), 0);
    snprintf(sp, sizeof sp, "%s/the studies/s.yaml", root);
    assert_int_equal(hwt_write_file(sp, "model: ../models/gh2010.yaml\nreference: ../models/ref.csv\n"
                                        "duration: 1.5\nparameters:\n"
                                        "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44}\n"
                                        "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32}\n"
                                        "objectives: [cot_metab, one_minus_mean_R]\n"), 0);
    static hw_study s;
    static hw_study_eval e;
    assert_int_equal(hw_study_load(&s, sp, err, sizeof err), 0);
    s.duration = 2.0; /* the master's --duration travels with the content */
    char *content = NULL;
    size_t len = 0;
    assert_int_equal(hw_farm_study_content(&s, &content, &len, err, sizeof err), 0);
    assert_non_null(strstr(content, "study the studies/s.yaml\n"));
    assert_non_null(strstr(content, "file models/skeleton7.yaml "));
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s/tmp", f->p.dir);
    hw_farm_loaded L;
    memset(&L, 0, sizeof L);
    assert_int_equal(hwt_farm_load_in(tmp, hw_farm_load, "study", content, len, &L, err, sizeof err), 0);
    assert_int_equal(L.nvar, 2);
    assert_int_equal(L.nobj, 2);
    assert_int_equal(L.ncon, HW_STUDY_NCON_EVAL);
    assert_int_equal(hw_study_eval_init(&e, &s, err, sizeof err), 0);
    const double u[3][2] = {{0.5, 0.5}, {0.1, 0.9}, {1.0, 0.0}};
    for (int k = 0; k < 3; k++) {
        double fa[2], fb[2], ga[HW_STUDY_NCON_EVAL], gb[HW_STUDY_NCON_EVAL];
        assert_int_equal(hw_study_eval_fn(&e, u[k], fa, ga), 0);
        assert_int_equal(L.fn(L.ctx, u[k], fb, gb), 0);
        assert_memory_equal(fa, fb, sizeof fa);
        assert_memory_equal(ga, gb, sizeof ga);
    }
    hw_study_eval_deinit(&e);
    L.release(L.ctx);
    assert_int_equal(rmdir(tmp), 0); /* nothing left of the unpacked files */
    /* a study scaled to a participant: the scaling travels with the content */
    static hw_study sp3;
    assert_int_equal(hw_study_load_as(&sp3, "data/studies/endo2012_ch3.yaml", 3, 50.1, 0.75, err,
                                      sizeof err), 0);
    sp3.duration = 0.3;
    free(content);
    assert_int_equal(hw_farm_study_content(&sp3, &content, &len, err, sizeof err), 0);
    assert_non_null(strstr(content, "participant 3 50.1 0.75\n"));
    assert_int_equal(hw_farm_load(NULL, "study", content, len, &L, err, sizeof err), 0);
    const hw_study_eval *v = L.ctx; /* the kind's evaluation context (hw_study_eval_fn's) */
    assert_int_equal(v->s->participant, 3);
    assert_true(v->s->p_mass == 50.1 && v->s->p_leg == 0.75 && v->s->var[0].lo == sp3.var[0].lo);
    assert_int_equal(hw_study_eval_init(&e, &sp3, err, sizeof err), 0);
    double ua[HW_STUDY_MAX_VARS], fa[4], fb[4], ga[HW_STUDY_NCON_EVAL], gb[HW_STUDY_NCON_EVAL];
    for (int j = 0; j < sp3.nvar; j++)
        ua[j] = 0.5;
    assert_int_equal(hw_study_eval_fn(&e, ua, fa, ga), 0);
    assert_int_equal(L.fn(L.ctx, ua, fb, gb), 0);
    assert_memory_equal(fa, fb, sizeof fa[0] * (size_t)sp3.nobj);
    assert_memory_equal(ga, gb, sizeof ga);
    hw_study_eval_deinit(&e);
    L.release(L.ctx);
    /* a derived study: its base (in the folder above, by a relative path) travels with it and
     * the worker evaluates what the master does; a base named by an absolute path is refused */
    static hw_study sd;
    char dp[520], ab[1200];
    snprintf(dp, sizeof dp, "%s/the studies/v", root);
    assert_int_equal(mkdir(dp, 0700), 0);
    snprintf(dp, sizeof dp, "%s/the studies/v/d.yaml", root);
    assert_int_equal(hwt_write_file(dp, "base: ../s.yaml\nparameters:\n"
                                        "  - {name: controllers.terms.gas_kf.kp, upper: 1.2}\n"), 0);
    assert_int_equal(hw_study_load(&sd, dp, err, sizeof err), 0);
    free(content);
    assert_int_equal(hw_farm_study_content(&sd, &content, &len, err, sizeof err), 0);
    assert_non_null(strstr(content, "study the studies/v/d.yaml\n"));
    assert_non_null(strstr(content, "file the studies/s.yaml "));
    assert_int_equal(hwt_farm_load_in(tmp, hw_farm_load, "study", content, len, &L, err, sizeof err), 0);
    assert_int_equal(hw_study_eval_init(&e, &sd, err, sizeof err), 0);
    for (int k = 0; k < 3; k++) { /* the study's objectives and constraints (fa.. above) */
        assert_int_equal(hw_study_eval_fn(&e, u[k], fa, ga), 0);
        assert_int_equal(L.fn(L.ctx, u[k], fb, gb), 0);
        assert_memory_equal(fa, fb, sizeof fa[0] * 2);
        assert_memory_equal(ga, gb, sizeof ga);
    }
    hw_study_eval_deinit(&e);
    L.release(L.ctx);
    assert_int_equal(rmdir(tmp), 0);
    snprintf(ab, sizeof ab, "base: %s/the studies/s.yaml\n", root);
    assert_int_equal(hwt_write_file(dp, ab), 0);
    assert_int_equal(hw_study_load(&sd, dp, err, sizeof err), 0);
    free(content);
    assert_int_equal(hw_farm_study_content(&sd, &content, &len, err, sizeof err), 0);
    assert_int_not_equal(hwt_farm_load_in(tmp, hw_farm_load, "study", content, len, &L, err,
                                          sizeof err), 0);
    assert_non_null(strstr(err, "the study derives from"));
    assert_non_null(strstr(err, "by an absolute path"));
    assert_int_equal(rmdir(tmp), 0);
    /* a path with '..' is refused */
    const char bad[] = "hillwalk-study 1\nstudy ../s.yaml\n";
    assert_int_not_equal(hw_farm_load(NULL, "study", bad, sizeof bad - 1, &L, err, sizeof err), 0);
    assert_non_null(strstr(err, "relative path without '..'"));
    free(content);
}

static void test_optimize_dds_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(hwt_farm_usage_errors("optimize --study x --out y"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_study_farm_survives_workers, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_study_mixed_local_and_worker, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_derived_study_farm, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_absolute_model_path_is_refused, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_late_monitor_gets_study_progress, setup, hwt_farm_teardown),
        cmocka_unit_test_setup_teardown(test_study_content_round_trip, setup, hwt_farm_teardown),
        cmocka_unit_test(test_optimize_dds_usage_errors),
    };
    return cmocka_run_group_tests_name("dds_study", tests, NULL, NULL);
}
