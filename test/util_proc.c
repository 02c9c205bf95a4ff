/* hillwalk — process fixtures for the test programs (test/util_proc.h). */
#include "test/util_proc.h"

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test/util.h"

double hwt_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void hwt_sleep(double s)
{
    struct timespec t = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&t, NULL);
}

int hwt_set_loopback_uri(void)
{
    static const char cfg[] = "test/data/cyclonedds-loopback.xml";
    char cwd[PATH_MAX], uri[PATH_MAX + 64];
    if (!getcwd(cwd, sizeof cwd) || access(cfg, R_OK) != 0)
        return -1;
    snprintf(uri, sizeof uri, "file://%s/%s", cwd, cfg);
    return setenv("CYCLONEDDS_URI", uri, 1) == 0 ? 0 : -1;
}

int hwt_wait_exit(int pid, double timeout)
{
    const double end = hwt_now() + timeout;
    int st = 0;
    for (;;) {
        pid_t r = waitpid((pid_t)pid, &st, WNOHANG);
        if (r == (pid_t)pid)
            return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        if (r < 0 || hwt_now() > end)
            break;
        hwt_sleep(0.01);
    }
    kill((pid_t)pid, SIGKILL);
    waitpid((pid_t)pid, &st, 0);
    return -1;
}

int hwt_wait_for_text(const char *path, const char *needle, double timeout)
{
    const double end = hwt_now() + timeout;
    do {
        if (hwt_count_in_file(path, needle, NULL) > 0)
            return 1;
        hwt_sleep(0.02);
    } while (hwt_now() < end);
    return 0;
}

static void in_dir(const hwt_procs *p, const char *name, char *path, size_t n)
{
    snprintf(path, n, "%s/%s", p->dir, name);
}

int hwt_procs_start(hwt_procs *p, const char *log, const char *const *args)
{
    char path[512];
    in_dir(p, log, path, sizeof path);
    int pid = hwt_spawn_logged(path, args);
    if (pid > 0 && p->np < HWT_MAXPROC)
        p->pid[p->np++] = pid;
    return pid;
}

int hwt_procs_wait(hwt_procs *p, int pid, double timeout)
{
    int rc = hwt_wait_exit(pid, timeout);
    for (int i = 0; i < p->np; i++)
        if (p->pid[i] == pid)
            p->pid[i] = p->pid[--p->np];
    return rc;
}

void hwt_procs_cleanup(hwt_procs *p)
{
    while (p->np > 0)
        hwt_procs_wait(p, p->pid[0], 0.0);
    if (p->dir[0])
        hwt_rmtree(p->dir);
}

int hwt_procs_count(const hwt_procs *p, const char *log, const char *needle)
{
    char path[512];
    in_dir(p, log, path, sizeof path);
    return hwt_count_in_file(path, needle, NULL);
}

int hwt_procs_wait_for_text(const hwt_procs *p, const char *log, const char *needle, double timeout)
{
    char path[512];
    in_dir(p, log, path, sizeof path);
    return hwt_wait_for_text(path, needle, timeout);
}

void hwt_procs_show(const hwt_procs *p, const char *log)
{
    char path[512];
    in_dir(p, log, path, sizeof path);
    char *t = hwt_read_file(path, NULL);
    fprintf(stderr, "%s:\n%s\n", log, t ? t : "(none)");
    free(t);
}

int hwt_procs_same_file(const hwt_procs *p, const char *a, const char *b, const char *name)
{
    char pa[512], pb[512];
    snprintf(pa, sizeof pa, "%s/%s/%s", p->dir, a, name);
    snprintf(pb, sizeof pb, "%s/%s/%s", p->dir, b, name);
    size_t la = 0, lb = 0;
    char *ta = hwt_read_file(pa, &la), *tb = hwt_read_file(pb, &lb);
    int same = ta && tb && la > 0 && la == lb && memcmp(ta, tb, la) == 0;
    if (!same)
        fprintf(stderr, "%s and %s differ\n", pa, pb);
    free(ta);
    free(tb);
    return same;
}
