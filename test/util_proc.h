/* hillwalk — process fixtures shared by the test programs that run several `hillwalk` processes at
 * once (the DDS suites): a set of started processes in one temporary folder, waited for with a
 * deadline and killed past it; a monotonic clock and sleep; waiting for a text in a log; showing a
 * log; byte-comparing two runs' files; the loopback CYCLONEDDS_URI.
 *
 * Linked into every test binary with the other test/util_*.c; uses neither cmocka nor DDS.  A
 * helper returns a status and the test asserts on it.  No global state. */
#ifndef HW_TEST_UTIL_PROC_H
#define HW_TEST_UTIL_PROC_H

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

#endif
