/* hillwalk — process fixtures for the test programs (test/util_proc.h). */
#include "test/util_proc.h"

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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

int hwt_procs_wait_shown(hwt_procs *p, int pid, double timeout, const char *log)
{
    int rc = hwt_procs_wait(p, pid, timeout);
    if (rc != 0) {
        fprintf(stderr, "exit status %d, ", rc);
        hwt_procs_show(p, log);
    }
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

int hwt_procs_term(hwt_procs *p, const int *pid, int n, double timeout)
{
    int bad = 0;
    for (int i = 0; i < n; i++)
        kill((pid_t)pid[i], SIGTERM);
    for (int i = 0; i < n; i++) {
        int rc = hwt_procs_wait(p, pid[i], timeout);
        if (rc != 0) {
            fprintf(stderr, "process %d: exit status %d after SIGTERM\n", pid[i], rc);
            bad++;
        }
    }
    return bad;
}

/* ---- the farm suites' fixture ---------------------------------------------------------------- */

int hwt_farm_setup(void **state, const char *tag, int domain)
{
    if (hwt_set_loopback_uri() != 0)
        return -1;
    hwt_farm *f = calloc(1, sizeof *f);
    if (!f || hwt_mkdtemp(f->p.dir, sizeof f->p.dir, tag) != 0) {
        free(f);
        return -1;
    }
    f->domain = domain;
    *state = f;
    return 0;
}

int hwt_farm_teardown(void **state)
{
    hwt_farm *f = *state;
    hwt_procs_cleanup(&f->p);
    free(f);
    return 0;
}

int hwt_farm_start_worker(hwt_farm *f, const char *log, const char *name, const char *salt,
                          int limit)
{
    char dom[16], lim[16], lp[80];
    snprintf(dom, sizeof dom, "%d", f->domain);
    snprintf(lim, sizeof lim, "%d", limit);
    snprintf(lp, sizeof lp, "%s.log", log);
    const char *a[] = {"worker", "--domain", dom, "--name", name ? name : log, "--duration-limit",
                       lim, salt ? "--test-hash-salt" : NULL, salt, NULL};
    return hwt_procs_start(&f->p, lp, a);
}

int hwt_procs_farm_counts(const hwt_procs *p, const char *log, const char *who, long *results,
                          long *reassigned, long *local)
{
    char path[512], line[128], fmt[192];
    in_dir(p, log, path, sizeof path);
    snprintf(line, sizeof line, "%s: farm: ", who);
    snprintf(fmt, sizeof fmt, "%s%%*d tasks sent, %%ld results, %%ld reassigned", line);
    char *t = hwt_read_file(path, NULL), *at = t ? strstr(t, line) : NULL;
    const char *q = at ? strstr(at, "losses; ") : NULL;
    int ok = q && sscanf(at, fmt, results, reassigned) == 2 &&
             sscanf(q, "losses; %ld evaluated locally", local) == 1;
    if (!ok)
        fprintf(stderr, "%s: no farm line of %s with its counters:\n%s\n", log, who, t ? t : "(none)");
    free(t);
    return ok ? 0 : -1;
}

int hwt_farm_usage_errors(const char *prefix)
{
    static const char *const opt[3][2] = {
        {"--farm-wait 0", "bad value '0' for --farm-wait"},
        {"--domain 231", "bad value '231' for --domain"},
        {"--farm-deadline", "--farm-deadline: missing value"},
    };
    int bad = 0;
    for (int i = 0; i < 3; i++) {
        char args[512], out[4096];
        snprintf(args, sizeof args, "%s %s", prefix, opt[i][0]);
        int rc = hwt_run(args, out, sizeof out);
        if (rc != 2 || !strstr(out, opt[i][1])) {
            fprintf(stderr, "hillwalk %s: status %d (expected 2 saying \"%s\"), output:\n%s\n", args,
                    rc, opt[i][1], out);
            bad++;
        }
    }
    return bad;
}

/* Copy the file src to root/rel. */
static int copy_into(const char *root, const char *src, const char *rel)
{
    char p[600];
    snprintf(p, sizeof p, "%s/%s", root, rel);
    char *t = hwt_read_file(src, NULL);
    int st = t ? hwt_write_file(p, t) : -1;
    free(t);
    if (st)
        fprintf(stderr, "cannot copy %s to %s\n", src, p);
    return st;
}

int hwt_farm_model_tree(const char *root, const char *sub, const char *ref)
{
    static const char *const model[3] = {"gh2010.yaml", "skeleton7.yaml", "gh2010_muscles.yaml"};
    const char *dirs[3] = {"", "models", sub};
    for (int i = 0; i < 3; i++) {
        char d[600];
        snprintf(d, sizeof d, "%s%s%s", root, i ? "/" : "", dirs[i]);
        if (mkdir(d, 0700) != 0) {
            fprintf(stderr, "cannot make the folder %s\n", d);
            return -1;
        }
    }
    for (int i = 0; i < 3; i++) {
        char src[128], rel[128];
        snprintf(src, sizeof src, "data/models/%s", model[i]);
        snprintf(rel, sizeof rel, "models/%s", model[i]);
        if (copy_into(root, src, rel) != 0)
            return -1;
    }
    return copy_into(root, "data/reference/winter1991_normal.csv", ref);
}

int hwt_farm_load_in(const char *tmp,
                     int (*load)(void *ctx, const char *kind, const void *content, size_t len,
                                 struct hw_farm_loaded *out, char *err, size_t n),
                     const char *kind, const char *content, size_t len, struct hw_farm_loaded *out,
                     char *err, size_t n)
{
    if (mkdir(tmp, 0700) != 0 || setenv("TMPDIR", tmp, 1) != 0) {
        fprintf(stderr, "cannot make the folder %s for TMPDIR\n", tmp);
        return -1;
    }
    int st = load(NULL, kind, content, len, out, err, n);
    unsetenv("TMPDIR");
    if (st)
        fprintf(stderr, "load: %s\n", err);
    return st;
}
