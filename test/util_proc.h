/* hillwalk — process fixtures shared by the test programs that run several `hillwalk` processes at
 * once (the DDS suites): a set of started processes in one temporary folder, waited for with a
 * deadline and killed past it; a monotonic clock and sleep; waiting for a text in a log; showing a
 * log; byte-comparing two runs' files; the loopback CYCLONEDDS_URI.  And the fixture of the farm
 * suites (test_dds_farm, test_dds_study, test_dds_sweep): a folder and a DDS domain per test, the
 * `hillwalk worker` processes, the master's farm line, the CLI's farm usage errors and the in-process
 * round trip of a content kind.
 *
 * Linked into every test binary with the other test/util_*.c; uses neither cmocka nor DDS.  A
 * helper returns a status and the test asserts on it.  No global state. */
#ifndef HW_TEST_UTIL_PROC_H
#define HW_TEST_UTIL_PROC_H

#include <stddef.h>

#define HWT_MAXPROC 8

/* Processes started into folder dir and not yet reaped (dir is filled by hwt_mkdtemp). */
typedef struct hwt_procs {
    char dir[256];
    int pid[HWT_MAXPROC];
    int np;
} hwt_procs;

/* Monotonic clock in seconds. */
double hwt_now(void);
/* Sleep s seconds (s >= 0). */
void hwt_sleep(double s);

/* Set CYCLONEDDS_URI to file://<cwd>/test/data/cyclonedds-loopback.xml (loopback only, whoever runs
 * the binary).  0, or −1 if the working directory is not the repository root. */
int hwt_set_loopback_uri(void);

/* Wait up to `timeout` s for pid to exit; past it SIGKILL and reap it (polling every 10 ms).  The
 * exit status, or −1 (killed, or ended by a signal). */
int hwt_wait_exit(int pid, double timeout);
/* Wait up to `timeout` s until the file at path holds needle (polling every 20 ms); 1 or 0. */
int hwt_wait_for_text(const char *path, const char *needle, double timeout);

/* Start `hillwalk args...` (NULL-terminated) with stdout and stderr to dir/<log>; the pid is
 * remembered in p (up to HWT_MAXPROC).  The pid, or −1. */
int hwt_procs_start(hwt_procs *p, const char *log, const char *const *args);
/* hwt_wait_exit on pid, which p then forgets. */
int hwt_procs_wait(hwt_procs *p, int pid, double timeout);
/* hwt_procs_wait, showing dir/<log> on stderr (hwt_procs_show) when the status is not 0. */
int hwt_procs_wait_shown(hwt_procs *p, int pid, double timeout, const char *log);
/* Kill and reap every process p still holds, then remove dir and everything below it. */
void hwt_procs_cleanup(hwt_procs *p);

/* Occurrences of needle in dir/<log>, −1 if it cannot be read. */
int hwt_procs_count(const hwt_procs *p, const char *log, const char *needle);
/* hwt_wait_for_text on dir/<log>. */
int hwt_procs_wait_for_text(const hwt_procs *p, const char *log, const char *needle, double timeout);
/* Print dir/<log> to stderr under its name ("(none)" if it cannot be read). */
void hwt_procs_show(const hwt_procs *p, const char *log);
/* The files dir/a/name and dir/b/name are non-empty and byte-identical: 1; else 0, saying which
 * differ on stderr. */
int hwt_procs_same_file(const hwt_procs *p, const char *a, const char *b, const char *name);

/* Send SIGTERM to each of pid[0..n−1] and wait up to `timeout` s for each (hwt_procs_wait).  The
 * number that did not exit with status 0 (each named on stderr with its status). */
int hwt_procs_term(hwt_procs *p, const int *pid, int n, double timeout);

/* A farm suite's fixture: the processes it started in its folder, and the DDS domain its master
 * and workers meet on. */
typedef struct hwt_farm {
    hwt_procs p;
    int domain;
} hwt_farm;

/* The body of a cmocka setup: the loopback CYCLONEDDS_URI (hwt_set_loopback_uri), a new hwt_farm
 * with a fresh folder /tmp/hw_<tag>_XXXXXX and the given domain into *state.  0, or −1 (not run
 * from the repository root, out of memory, no folder). */
int hwt_farm_setup(void **state, const char *tag, int domain);
/* A cmocka teardown for hwt_farm_setup: hwt_procs_cleanup, then the fixture is freed.  0. */
int hwt_farm_teardown(void **state);

/* Start `hillwalk worker --domain D --name NAME --duration-limit LIMIT` (with --test-hash-salt SALT
 * unless salt is NULL) logging into dir/<log>.log; name NULL: named log.  The pid, or −1. */
int hwt_farm_start_worker(hwt_farm *f, const char *log, const char *name, const char *salt,
                          int limit);

/* The counters of the first farm line "<who>: farm: N tasks sent, R results, A reassigned, ...
 * losses; L evaluated locally" in dir/<log> (who e.g. "hillwalk sweep") into *results,
 * *reassigned and *local.  0, or −1 (no such line, a counter unreadable; the log on stderr). */
int hwt_procs_farm_counts(const hwt_procs *p, const char *log, const char *who, long *results,
                          long *reassigned, long *local);

/* The farm options' usage errors of a command: `hillwalk <prefix> --farm-wait 0`, `... --domain
 * 231` and `... --farm-deadline` (no value) each exit with status 2, saying "bad value '0' for
 * --farm-wait", "bad value '231' for --domain" and "--farm-deadline: missing value".  The number
 * of those that do not (each shown on stderr with its status and output). */
int hwt_farm_usage_errors(const char *prefix);

/* Make the folder root with the GH2010 model (data/models/gh2010.yaml and the two files it
 * includes) copied into root/models/, the reference curves (data/reference/winter1991_normal.csv)
 * copied to root/<ref>, and the empty folder root/<sub>.  0, or −1 (saying which on stderr). */
int hwt_farm_model_tree(const char *root, const char *sub, const char *ref);

struct hw_farm_loaded;
/* A content kind's round trip without DDS: the worker's loader load (an hw_farm_load_fn) on
 * content[len] of `kind` into *out, with TMPDIR set to the folder tmp (made here; it must not
 * exist yet) so that the loader unpacks there, and unset afterwards.  The loader's status (its
 * message on stderr when nonzero), or −1 if tmp cannot be made. */
int hwt_farm_load_in(const char *tmp,
                     int (*load)(void *ctx, const char *kind, const void *content, size_t len,
                                 struct hw_farm_loaded *out, char *err, size_t n),
                     const char *kind, const char *content, size_t len, struct hw_farm_loaded *out,
                     char *err, size_t n);

#endif
