/* nsga2 local evaluation pool: forked worker processes, one socketpair (a bidirectional pipe that
 * never raises SIGPIPE in the master: sends use MSG_NOSIGNAL) per worker.
 *
 * Protocol (native binary doubles, so results are bit-exact): the master sends the nvar doubles of
 * one individual; the worker answers an int32 return code followed by nobj + ncon doubles.  One
 * request is outstanding per worker; the master multiplexes with poll() and enforces a per-evaluation
 * deadline (and asks the caller's cancel hook, if any, every 50 ms).  A worker that dies during an
 * evaluation (EOF) is reaped and replaced by a fresh one, and the evaluation is sent again, once, to
 * that fresh worker; if it dies again the evaluation is recorded as SIGNAL (with the signal) or LOST (with the exit status) of that second death.  The
 * master cannot tell a kill from outside (a user, the OOM killer) from a crash of the evaluation
 * itself (a segfault may be either), so it treats every death alike: an evaluation that crashes by
 * itself crashes twice and fails with its reason, one whose worker was killed is re-run and gives the
 * result any other worker would.  A worker past its deadline is killed with SIGKILL and its
 * evaluation recorded as TIMEOUT at once (a re-run would wait as long again).  Either way the batch
 * continues. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "nsga2/nsga2.h"

typedef struct worker {
    pid_t pid;
    int fd;          /* master end, non-blocking; -1 if none */
    int job;         /* individual being evaluated, -1 idle */
    double deadline; /* CLOCK_MONOTONIC seconds */
    size_t got;      /* bytes of the answer received so far */
} worker;

struct hw_nsga2_pool {
    int nw;
    double timeout;
    int (*cancel)(void *ctx);
    void *cancel_ctx;
    int nvar, nobj, ncon;
    hw_nsga2_eval_fn fn;
    void *ctx;
    worker *w;
    struct pollfd *pfd; /* (nw) */
    int *pw;            /* (nw) worker of each pollfd */
    unsigned char *ans; /* (nw * anslen) answer buffers */
    unsigned char *tries; /* (tries_cap) deaths of each individual of the current batch */
    int tries_cap;
    size_t reqlen, anslen;
    hw_nsga2_pool_stats stats;
};

hw_nsga2_pool_def hw_nsga2_default_pool_def(void)
{
    hw_nsga2_pool_def d = {0, 0.0, NULL, NULL};
    return d;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Blocking full write on the worker side (a full read is core/hw.c's hw_read_full). */
static int write_full(int fd, const void *buf, size_t n)
{
    const unsigned char *p = buf;
    while (n > 0) {
        ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            struct pollfd q = {fd, POLLOUT, 0};
            poll(&q, 1, 100);
            continue;
        }
        if (k <= 0)
            return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

static void worker_main(const hw_nsga2_pool *p, int fd)
{
    struct rlimit nocore = {0, 0};
    setrlimit(RLIMIT_CORE, &nocore); /* a crashing evaluation must not litter core files */
    /* A crash must kill the worker (so the master sees the signal), whatever handlers the parent
     * installed (a test framework's, a crash reporter's): default dispositions, nothing blocked. */
    const int crash[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS};
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    for (size_t k = 0; k < sizeof crash / sizeof crash[0]; k++)
        sigaction(crash[k], &dfl, NULL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    size_t nres = (size_t)p->nobj + (size_t)p->ncon;
    double *x = malloc(p->reqlen), *res = calloc(nres > 0 ? nres : 1, sizeof *res);
    unsigned char *out = malloc(p->anslen);
    if (x == NULL || res == NULL || out == NULL)
        _exit(3);
    while (hw_read_full(fd, x, p->reqlen) == 0) {
        memset(res, 0, sizeof *res * nres);
        int32_t rc = (int32_t)p->fn(p->ctx, x, res, p->ncon > 0 ? res + p->nobj : NULL);
        memcpy(out, &rc, sizeof rc);
        memcpy(out + sizeof rc, res, sizeof *res * nres);
        if (write_full(fd, out, p->anslen) != 0)
            break;
    }
    /* the master closed the socket (or went away): leave cleanly, buffers freed (valgrind-clean) */
    free(out);
    free(res);
    free(x);
    _exit(0);
}

static int spawn(hw_nsga2_pool *p, int i)
{
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0)
        return -1;
    pid_t pid = fork();
    if (pid < 0) {
        close(sv[0]);
        close(sv[1]);
        return -1;
    }
    if (pid == 0) {
        close(sv[0]);
        for (int j = 0; j < p->nw; j++)
            if (j != i && p->w[j].fd >= 0)
                close(p->w[j].fd);
        worker_main(p, sv[1]);
    }
    close(sv[1]);
    fcntl(sv[0], F_SETFD, FD_CLOEXEC);
    fcntl(sv[0], F_SETFL, fcntl(sv[0], F_GETFL) | O_NONBLOCK);
    p->w[i].pid = pid;
    p->w[i].fd = sv[0];
    p->w[i].job = -1;
    p->w[i].got = 0;
    return 0;
}

/* Reap worker i (killing it first if asked) and return the evaluation status its death implies. */
static int bury(hw_nsga2_pool *p, int i, int kill_first)
{
    worker *w = &p->w[i];
    int st = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_LOST, 0), ws = 0;
    /* shut the socket down, not only close this descriptor: the children of a pool created later
     * (a farm worker holds several) inherited a copy of it, and the child would never see EOF */
    if (w->fd >= 0) {
        shutdown(w->fd, SHUT_RDWR);
        close(w->fd);
    }
    w->fd = -1;
    if (w->pid > 0) {
        if (kill_first)
            kill(w->pid, SIGKILL);
        while (waitpid(w->pid, &ws, 0) < 0 && errno == EINTR)
            ;
        if (WIFSIGNALED(ws))
            st = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_SIGNAL, WTERMSIG(ws));
        else if (WIFEXITED(ws))
            st = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_LOST, WEXITSTATUS(ws));
    }
    w->pid = -1;
    w->job = -1;
    return st;
}

int hw_nsga2_pool_create(hw_nsga2_pool **out, const hw_nsga2_pool_def *def, const hw_nsga2_problem *prob,
                         hw_nsga2_eval_fn fn, void *ctx, char *err, size_t errn)
{
    *out = NULL;
    int nw = def->workers;
    if (nw <= 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        nw = c > 0 ? (int)c : 1;
    }
    if (nw > 4096 || fn == NULL || prob->nvar < 1 || prob->nobj < 1 || prob->ncon < 0)
        return hw_errorf(err, errn, HW_ERR_INVALID, "pool: need 1..4096 workers, an evaluation function, sizes");
    hw_nsga2_pool *p = calloc(1, sizeof *p);
    if (p == NULL)
        return HW_ERR_NOMEM;
    p->nw = nw;
    p->timeout = def->timeout;
    p->cancel = def->cancel;
    p->cancel_ctx = def->cancel_ctx;
    p->nvar = prob->nvar;
    p->nobj = prob->nobj;
    p->ncon = prob->ncon;
    p->fn = fn;
    p->ctx = ctx;
    p->reqlen = sizeof(double) * (size_t)prob->nvar;
    p->anslen = sizeof(int32_t) + sizeof(double) * ((size_t)prob->nobj + (size_t)prob->ncon);
    p->w = calloc((size_t)nw, sizeof *p->w);
    p->pfd = calloc((size_t)nw, sizeof *p->pfd);
    p->pw = calloc((size_t)nw, sizeof *p->pw);
    p->ans = calloc((size_t)nw, p->anslen);
    if (!p->w || !p->pfd || !p->pw || !p->ans) {
        hw_nsga2_pool_destroy(&p);
        return HW_ERR_NOMEM;
    }
    for (int i = 0; i < nw; i++) {
        p->w[i].fd = -1;
        p->w[i].pid = -1;
        p->w[i].job = -1;
    }
    for (int i = 0; i < nw; i++)
        if (spawn(p, i) != 0) {
            int e = errno;
            hw_nsga2_pool_destroy(&p);
            return hw_errorf(err, errn, HW_ERR_CHILD, "pool: cannot start worker %d: %s", i, strerror(e));
        }
    *out = p;
    return 0;
}

void hw_nsga2_pool_destroy(hw_nsga2_pool **pp)
{
    if (pp == NULL || *pp == NULL)
        return;
    hw_nsga2_pool *p = *pp;
    /* closing the pipe makes an idle worker exit; a busy one (only after a fatal error) is killed */
    for (int i = 0; i < p->nw && p->w; i++)
        if (p->w[i].pid > 0)
            bury(p, i, p->w[i].job >= 0);
    free(p->w);
    free(p->pfd);
    free(p->pw);
    free(p->ans);
    free(p->tries);
    free(p);
    *pp = NULL;
}

int hw_nsga2_pool_workers(const hw_nsga2_pool *p)
{
    return p->nw;
}

hw_nsga2_pool_stats hw_nsga2_pool_get_stats(const hw_nsga2_pool *p)
{
    return p->stats;
}

/* Replace dead worker i (already buried). */
static int respawn(hw_nsga2_pool *p, int i)
{
    if (spawn(p, i) != 0)
        return HW_ERR_CHILD;
    p->stats.respawns++;
    return 0;
}

/* Send job j to idle worker i; a worker found dead is replaced once. */
static int dispatch(hw_nsga2_pool *p, int i, int j, const double *x)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        if (write_full(p->w[i].fd, x + (size_t)j * p->nvar, p->reqlen) == 0) {
            p->w[i].job = j;
            p->w[i].got = 0;
            p->w[i].deadline = now_s() + p->timeout;
            p->stats.evals++;
            return 0;
        }
        bury(p, i, 1);
        if (respawn(p, i) != 0)
            return HW_ERR_CHILD;
    }
    return HW_ERR_CHILD;
}

static int pool_batch(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *f, double *g,
                      int *status)
{
    hw_nsga2_pool *p = ctx;
    if (prob->nvar != p->nvar || prob->nobj != p->nobj || prob->ncon != p->ncon)
        return HW_ERR_INVALID;
    if (n > p->tries_cap) {
        unsigned char *t = realloc(p->tries, (size_t)n);
        if (t == NULL)
            return HW_ERR_NOMEM;
        p->tries = t;
        p->tries_cap = n;
    }
    if (n > 0)
        memset(p->tries, 0, (size_t)n);
    for (int j = 0; j < n; j++)
        status[j] = -1; /* not evaluated yet */
    int next = 0, done = 0, st;
    for (int i = 0; i < p->nw && next < n; i++)
        if ((st = dispatch(p, i, next++, x)) != 0)
            return st;
    while (done < n) {
        int np = 0;
        double tnow = now_s(), wait = -1.0;
        for (int i = 0; i < p->nw; i++)
            if (p->w[i].job >= 0) {
                p->pfd[np].fd = p->w[i].fd;
                p->pfd[np].events = POLLIN;
                p->pfd[np].revents = 0;
                p->pw[np++] = i;
                if (p->timeout > 0.0) {
                    double left = p->w[i].deadline - tnow;
                    if (wait < 0.0 || left < wait)
                        wait = left > 0.0 ? left : 0.0;
                }
            }
        int ms = wait < 0.0 ? -1 : (int)(wait * 1000.0) + 1;
        if (p->cancel && (ms < 0 || ms > 50))
            ms = 50;
        int k = poll(p->pfd, (nfds_t)np, ms);
        if (k < 0 && errno != EINTR)
            return HW_ERR_CHILD;
        if (p->cancel && p->cancel(p->cancel_ctx)) {
            for (int i = 0; i < p->nw; i++)
                if (p->w[i].job >= 0) {
                    bury(p, i, 1);
                    if ((st = respawn(p, i)) != 0)
                        return st;
                }
            return HW_ERR_CANCELLED;
        }
        for (int q = 0; q < np && k > 0; q++) {
            if (p->pfd[q].revents == 0)
                continue;
            int i = p->pw[q];
            worker *w = &p->w[i];
            unsigned char *buf = p->ans + (size_t)i * p->anslen;
            ssize_t r = read(w->fd, buf + w->got, p->anslen - w->got);
            if (r < 0 && (errno == EAGAIN || errno == EINTR))
                continue;
            if (r <= 0) { /* EOF or error: the worker died during the evaluation */
                int job = w->job, s = bury(p, i, 0);
                p->stats.crashes++;
                if ((st = respawn(p, i)) != 0)
                    return st;
                if (p->tries[job]++ == 0) { /* first death: the same evaluation on the fresh worker */
                    p->stats.retries++;
                    if ((st = dispatch(p, i, job, x)) != 0)
                        return st;
                    continue;
                }
                status[job] = s;
            } else {
                w->got += (size_t)r;
                if (w->got < p->anslen)
                    continue;
                int32_t rc;
                int j = w->job;
                memcpy(&rc, buf, sizeof rc);
                memcpy(f + (size_t)j * p->nobj, buf + sizeof rc, sizeof(double) * (size_t)p->nobj);
                if (p->ncon > 0)
                    memcpy(g + (size_t)j * p->ncon, buf + sizeof rc + sizeof(double) * (size_t)p->nobj,
                           sizeof(double) * (size_t)p->ncon);
                status[j] = rc == 0 ? HW_NSGA2_EVAL_OK
                                    : HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_ERROR, rc < 0 ? -(int64_t)rc : rc);
                w->job = -1;
            }
            done++;
            if (next < n && (st = dispatch(p, i, next++, x)) != 0)
                return st;
        }
        if (p->timeout > 0.0) {
            tnow = now_s();
            for (int i = 0; i < p->nw; i++)
                if (p->w[i].job >= 0 && tnow >= p->w[i].deadline) {
                    int job = p->w[i].job;
                    bury(p, i, 1);
                    p->stats.timeouts++;
                    status[job] = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_TIMEOUT, 0);
                    if ((st = respawn(p, i)) != 0)
                        return st;
                    done++;
                    if (next < n && (st = dispatch(p, i, next++, x)) != 0)
                        return st;
                }
        }
    }
    return 0;
}

hw_nsga2_evaluator hw_nsga2_pool_evaluator(hw_nsga2_pool *p)
{
    hw_nsga2_evaluator e = {pool_batch, p};
    return e;
}
