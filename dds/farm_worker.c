/* hillwalk dds/ — the farm's worker side (dds/farm.h): `hillwalk worker`.
 *
 * One thread: it reads the studies' problems (checks program and hash, loads the content, keeps the
 * last CACHE_MAX loaded by hash, each with its own process pool of `jobs` children forked when it is
 * loaded), answers each with a FarmJoin, takes the tasks addressed to it and evaluates them in
 * batches (all queued tasks of one content) on that pool, and writes the results.  SIGTERM and
 * SIGINT are blocked and polled, also by the pool's cancel hook during a batch, so a stop interrupts
 * the evaluations in progress: their tasks and the queued ones are handed back (status -1) and the
 * master gives them to other workers. */
#include <inttypes.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/hw.h"
#include "dds/farm.h"
#include "dds/hwdds_internal.h"

#define CACHE_MAX 4
#define STUDY_MAX 64
#define TAKE_MAX 64

typedef struct cached {
    uint64_t hash;
    hw_farm_loaded L;
    hw_nsga2_pool *pool;
    long last_use;
} cached;

enum { S_MATCHING, S_JOINED, S_REFUSED };

typedef struct study {
    char id[64];
    uint64_t hash;
    int state;
    dds_guid_t master;
    char message[512];
} study;

typedef struct queued {
    char study_id[64];
    long long task_id;
    uint64_t hash;
    double *x;
} queued;

typedef struct worker {
    const hw_farm_worker_def *def;
    char name[64];
    FILE *log;
    hwdds_node nd;
    dds_entity_t rprob, wjoin, rtask, wres, ws;
    cached cache[CACHE_MAX];
    long uses;
    study st[STUDY_MAX];
    int nst;
    queued *q;
    int nq, capq;
    double t_end;
    sigset_t stop;
} worker;

static int stop_requested(void *ctx)
{
    worker *w = ctx;
    sigset_t pend;
    if (sigpending(&pend) == 0 && (sigismember(&pend, SIGTERM) || sigismember(&pend, SIGINT)))
        return 1;
    return w->t_end > 0.0 && hwdds_now() >= w->t_end;
}

static void wlog(worker *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void wlog(worker *w, const char *fmt, ...)
{
    va_list ap;
    fprintf(w->log, "hillwalk worker %s: ", w->name);
    va_start(ap, fmt);
    vfprintf(w->log, fmt, ap);
    va_end(ap);
    fputc('\n', w->log);
    fflush(w->log);
}

static cached *cache_find(worker *w, uint64_t hash)
{
    for (int i = 0; i < CACHE_MAX; i++)
        if (w->cache[i].pool && w->cache[i].hash == hash) {
            w->cache[i].last_use = ++w->uses;
            return &w->cache[i];
        }
    return NULL;
}

static void cache_drop(cached *c)
{
    hw_nsga2_pool_destroy(&c->pool);
    if (c->L.release)
        c->L.release(c->L.ctx);
    memset(c, 0, sizeof *c);
}

/* Load a problem's content into the cache (evicting the least recently used): 0 or a refusal
 * message in why. */
static int cache_load(worker *w, const hwdds_FarmProblem *p, char *why, size_t n)
{
    if (cache_find(w, p->content_hash))
        return 0;
    int slot = 0;
    for (int i = 0; i < CACHE_MAX; i++) {
        if (!w->cache[i].pool) {
            slot = i;
            break;
        }
        if (w->cache[i].last_use < w->cache[slot].last_use)
            slot = i;
    }
    cached *c = &w->cache[slot];
    if (c->pool)
        cache_drop(c);
    hw_farm_loaded L;
    memset(&L, 0, sizeof L);
    char e[400] = "";
    if (w->def->load(w->def->load_ctx, p->kind, p->content._buffer, p->content._length, &L, e,
                     sizeof e) != 0) {
        snprintf(why, n, "cannot load the %s content: %s", p->kind, e);
        return -1;
    }
    if (L.nvar != p->nvar || L.nobj != p->nobj || L.ncon != p->ncon) {
        snprintf(why, n, "the content loads as %d variables, %d objectives, %d constraints; the master "
                 "expects %d, %d, %d", L.nvar, L.nobj, L.ncon, p->nvar, p->nobj, p->ncon);
        if (L.release)
            L.release(L.ctx);
        return -1;
    }
    double lo[HW_NSGA2_BENCH_MAXVAR] = {0};
    hw_nsga2_problem prob = {L.nvar, L.nobj, L.ncon, lo, lo};
    hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
    pd.workers = w->def->jobs;
    pd.timeout = p->timeout;
    pd.cancel = stop_requested;
    pd.cancel_ctx = w;
    if (hw_nsga2_pool_create(&c->pool, &pd, &prob, L.fn, L.ctx, e, sizeof e) != 0) {
        snprintf(why, n, "cannot start the evaluation pool: %s", e);
        if (L.release)
            L.release(L.ctx);
        return -1;
    }
    c->hash = p->content_hash;
    c->L = L;
    c->last_use = ++w->uses;
    return 0;
}

static study *study_find(worker *w, const char *id)
{
    for (int i = 0; i < w->nst; i++)
        if (strcmp(w->st[i].id, id) == 0)
            return &w->st[i];
    return NULL;
}

static void write_join(worker *w, const study *s)
{
    hwdds_FarmJoin j;
    memset(&j, 0, sizeof j);
    snprintf(j.worker, sizeof j.worker, "%s", w->name);
    memcpy(j.study_id, s->id, sizeof j.study_id);
    j.content_hash = s->hash;
    j.ok = s->state == S_JOINED;
    j.jobs = w->def->jobs;
    snprintf(j.message, sizeof j.message, "%s", s->message);
    dds_return_t rc = dds_write(w->wjoin, &j);
    if (rc != 0)
        wlog(w, "cannot answer study %s: %s", s->id, dds_strretcode(rc));
}

static void forget_study(worker *w, study *s)
{
    hwdds_FarmJoin j;
    memset(&j, 0, sizeof j);
    snprintf(j.worker, sizeof j.worker, "%s", w->name);
    memcpy(j.study_id, s->id, sizeof j.study_id);
    (void)dds_dispose(w->wjoin, &j);
    *s = w->st[--w->nst];
}

/* Check a problem and answer it. */
static void consider(worker *w, const hwdds_FarmProblem *p, const dds_sample_info_t *info)
{
    study *s = study_find(w, p->study_id);
    if (s && s->hash == p->content_hash)
        return;
    if (!s) {
        if (w->nst == STUDY_MAX) {
            wlog(w, "ignoring study %s: already serving %d studies", p->study_id, STUDY_MAX);
            return;
        }
        s = &w->st[w->nst++];
    }
    memset(s, 0, sizeof *s);
    snprintf(s->id, sizeof s->id, "%s", p->study_id);
    s->hash = p->content_hash;
    dds_builtintopic_endpoint_t *ep = dds_get_matched_publication_data(w->rprob, info->publication_handle);
    if (ep) {
        s->master = ep->participant_key;
        dds_builtintopic_free_endpoint(ep);
    }
    uint64_t h = hw_farm_hash(p->kind, p->content._buffer, p->content._length);
    if (w->def->hash_salt)
        h = hw_nsga2_hash_bytes(h, &w->def->hash_salt, sizeof w->def->hash_salt);
    if (strcmp(p->program, w->def->program) != 0)
        snprintf(s->message, sizeof s->message, "another program version: the master runs '%s', this "
                 "worker '%s'", p->program, w->def->program);
    else if (h != p->content_hash)
        snprintf(s->message, sizeof s->message, "content hash mismatch: the master sent %016" PRIx64
                 ", the content hashes to %016" PRIx64 " here", p->content_hash, h);
    else if (cache_load(w, p, s->message, sizeof s->message) != 0) {
        /* message set */
    } else {
        s->state = S_MATCHING; /* joins once the result writer has matched the master */
        return;
    }
    s->state = S_REFUSED;
    wlog(w, "refused study %s: %s", s->id, s->message);
    write_join(w, s);
}

/* Problems: new ones considered, withdrawn ones forgotten. */
static void read_problems(worker *w)
{
    void *ptr[TAKE_MAX] = {NULL};
    dds_sample_info_t info[TAKE_MAX];
    int k = dds_take(w->rprob, ptr, info, TAKE_MAX, TAKE_MAX);
    for (int i = 0; i < k; i++) {
        const hwdds_FarmProblem *p = ptr[i];
        if (info[i].instance_state != DDS_IST_ALIVE) {
            study *s = study_find(w, p->study_id);
            if (s)
                forget_study(w, s);
        } else if (info[i].valid_data)
            consider(w, p, &info[i]);
    }
    if (k > 0)
        dds_return_loan(w->rprob, ptr, k);
}

/* Studies whose master the result writer now reaches are joined. */
static int check_matching(worker *w)
{
    int waiting = 0;
    dds_instance_handle_t h[256];
    int k = -1;
    for (int i = 0; i < w->nst; i++) {
        study *s = &w->st[i];
        if (s->state != S_MATCHING)
            continue;
        if (k < 0)
            k = dds_get_matched_subscriptions(w->wres, h, 256);
        int found = 0;
        for (int m = 0; m < k && m < 256 && !found; m++) {
            dds_builtintopic_endpoint_t *ep = dds_get_matched_subscription_data(w->wres, h[m]);
            if (ep) {
                found = memcmp(ep->participant_key.v, s->master.v, sizeof s->master.v) == 0;
                dds_builtintopic_free_endpoint(ep);
            }
        }
        if (found) {
            s->state = S_JOINED;
            wlog(w, "joined study %s (content %016" PRIx64 ", %d job%s)", s->id, s->hash, w->def->jobs,
                 w->def->jobs == 1 ? "" : "s");
            write_join(w, s);
        } else
            waiting++;
    }
    return waiting;
}

static int send_result(worker *w, const queued *t, int status, const char *msg, const double *f,
                       int nobj, const double *g, int ncon)
{
    hwdds_FarmResult r;
    memset(&r, 0, sizeof r);
    memcpy(r.study_id, t->study_id, sizeof r.study_id);
    r.task_id = t->task_id;
    snprintf(r.worker, sizeof r.worker, "%s", w->name);
    r.status = status;
    snprintf(r.message, sizeof r.message, "%s", msg);
    r.f._buffer = (double *)(uintptr_t)f;
    r.f._length = r.f._maximum = f ? (uint32_t)nobj : 0;
    r.g._buffer = (double *)(uintptr_t)g;
    r.g._length = r.g._maximum = g ? (uint32_t)ncon : 0;
    dds_return_t rc;
    const double give_up = hwdds_now() + 30.0;
    while ((rc = dds_write(w->wres, &r)) == DDS_RETCODE_TIMEOUT && hwdds_now() < give_up)
        ; /* the master's acknowledgements lag (a loaded machine): a result must not be lost */
    if (rc != 0)
        wlog(w, "cannot send the result of task %lld: %s", (long long)t->task_id, dds_strretcode(rc));
    return rc == 0 ? 0 : -1;
}

static void hand_back(worker *w, const queued *t)
{
    if (send_result(w, t, -1, "handed back: worker stopping", NULL, 0, NULL, 0) == 0)
        wlog(w, "handed back task %lld of study %s", (long long)t->task_id, t->study_id);
}

/* Tasks addressed to this worker join the queue; others are not ours. */
static int take_tasks(worker *w)
{
    void *ptr[TAKE_MAX] = {NULL};
    dds_sample_info_t info[TAKE_MAX];
    int k, got = 0;
    while ((k = dds_take(w->rtask, ptr, info, TAKE_MAX, TAKE_MAX)) > 0) {
        for (int i = 0; i < k; i++) {
            const hwdds_FarmTask *t = ptr[i];
            if (!info[i].valid_data || strcmp(t->worker, w->name) != 0)
                continue;
            if (w->nq == w->capq) {
                int cap = w->capq ? 2 * w->capq : 64;
                queued *q = realloc(w->q, sizeof *q * (size_t)cap);
                if (!q)
                    continue; /* the master reassigns it only if we leave; better than crashing */
                w->q = q;
                w->capq = cap;
            }
            queued *e = &w->q[w->nq];
            e->x = malloc(sizeof(double) * (t->x._length ? t->x._length : 1));
            if (!e->x)
                continue;
            memcpy(e->x, t->x._buffer, sizeof(double) * t->x._length);
            memcpy(e->study_id, t->study_id, sizeof e->study_id);
            e->task_id = t->task_id;
            e->hash = t->content_hash;
            w->nq++;
            got++;
        }
        dds_return_loan(w->rtask, ptr, k);
    }
    return got;
}

/* Evaluate the queued tasks of the first one's content on its pool.  1 when a stop interrupted it
 * (the unevaluated tasks are handed back), else 0. */
static int run_batch(worker *w)
{
    uint64_t hash = w->q[0].hash;
    cached *c = cache_find(w, hash);
    int n = 0, stopped = 0;
    for (int i = 0; i < w->nq; i++)
        if (w->q[i].hash == hash)
            n++;
    if (!c) { /* the study was withdrawn or evicted: not ours to evaluate any more */
        for (int i = 0; i < w->nq; i++)
            if (w->q[i].hash == hash)
                hand_back(w, &w->q[i]);
        goto compact;
    }
    const hw_farm_loaded *L = &c->L;
    double *x = malloc(sizeof *x * (size_t)n * (size_t)L->nvar);
    double *f = malloc(sizeof *f * (size_t)n * (size_t)L->nobj);
    double *g = L->ncon ? malloc(sizeof *g * (size_t)n * (size_t)L->ncon) : NULL;
    int *status = malloc(sizeof *status * (size_t)n);
    queued **who = malloc(sizeof *who * (size_t)n);
    if (!x || !f || (L->ncon && !g) || !status || !who) {
        wlog(w, "out of memory: handing back %d task(s)", n);
        for (int i = 0; i < w->nq; i++)
            if (w->q[i].hash == hash)
                hand_back(w, &w->q[i]);
    } else {
        int m = 0;
        for (int i = 0; i < w->nq; i++)
            if (w->q[i].hash == hash) {
                memcpy(x + (size_t)m * (size_t)L->nvar, w->q[i].x, sizeof *x * (size_t)L->nvar);
                who[m++] = &w->q[i];
            }
        double lo[HW_NSGA2_BENCH_MAXVAR] = {0};
        hw_nsga2_problem prob = {L->nvar, L->nobj, L->ncon, lo, lo};
        hw_nsga2_evaluator ev = hw_nsga2_pool_evaluator(c->pool);
        int rc = ev.eval_batch(ev.ctx, &prob, n, x, f, g, status);
        stopped = rc == HW_ERR_CANCELLED;
        for (int j = 0; j < n; j++) {
            if (rc != 0 && status[j] < 0) {
                hand_back(w, who[j]);
                continue;
            }
            char why[200] = "";
            if (status[j] != HW_NSGA2_EVAL_OK)
                hw_nsga2_eval_describe(status[j], why, sizeof why);
            send_result(w, who[j], status[j], why, f + (size_t)j * (size_t)L->nobj, L->nobj,
                        L->ncon ? g + (size_t)j * (size_t)L->ncon : NULL, L->ncon);
        }
        if (rc != 0 && !stopped)
            wlog(w, "evaluation pool failed: %s", hw_status_string(rc));
    }
    free(x);
    free(f);
    free(g);
    free(status);
    free(who);
compact:;
    int k = 0;
    for (int i = 0; i < w->nq; i++) {
        if (w->q[i].hash == hash)
            free(w->q[i].x);
        else
            w->q[k++] = w->q[i];
    }
    w->nq = k;
    return stopped;
}

static int open_worker(worker *w, char *err, size_t n)
{
    int st = hwdds_node_open(&w->nd, w->def->domain, 0, err, n);
    if (st != 0)
        return st;
    dds_qos_t *q = hwdds_qos(HWDDS_LATEST);
    w->rprob = dds_create_reader(w->nd.pp, w->nd.problem, q, NULL);
    dds_delete_qos(q);
    q = hwdds_qos(HWDDS_PRESENCE);
    w->wjoin = dds_create_writer(w->nd.pp, w->nd.join, q, NULL);
    dds_delete_qos(q);
    q = hwdds_qos(HWDDS_FARM);
    w->rtask = dds_create_reader(w->nd.pp, w->nd.task, q, NULL);
    w->wres = dds_create_writer(w->nd.pp, w->nd.result, q, NULL);
    dds_delete_qos(q);
    w->ws = dds_create_waitset(w->nd.pp);
    dds_entity_t rc1 = dds_create_readcondition(w->rprob, DDS_ANY_STATE);
    dds_entity_t rc2 = dds_create_readcondition(w->rtask, DDS_ANY_STATE);
    if (w->rprob < 0 || w->wjoin < 0 || w->rtask < 0 || w->wres < 0 || w->ws < 0 || rc1 < 0 ||
        rc2 < 0 || dds_waitset_attach(w->ws, rc1, 0) < 0 || dds_waitset_attach(w->ws, rc2, 1) < 0)
        return hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create the worker's readers and writers");
    return 0;
}

int hw_farm_worker_run(const hw_farm_worker_def *def, char *err, size_t n)
{
    if (def->jobs < 1 || def->jobs > 4096 || !def->load || !def->program)
        return hw_errorf(err, n, HW_ERR_INVALID, "worker: jobs 1..4096, a loader and a program");
    worker *w = calloc(1, sizeof *w);
    if (!w)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    w->def = def;
    w->log = def->log ? def->log : stderr;
    if (def->name && def->name[0])
        snprintf(w->name, sizeof w->name, "%s", def->name);
    else {
        char host[40] = "host";
        gethostname(host, sizeof host - 1);
        snprintf(w->name, sizeof w->name, "%s:%ld", host, (long)getpid());
    }
    sigemptyset(&w->stop);
    sigaddset(&w->stop, SIGTERM);
    sigaddset(&w->stop, SIGINT);
    sigset_t old;
    pthread_sigmask(SIG_BLOCK, &w->stop, &old); /* before DDS starts its threads: they inherit it */
    int st = open_worker(w, err, n);
    if (st == 0) {
        w->t_end = def->duration_limit > 0 ? hwdds_now() + def->duration_limit : 0.0;
        wlog(w, "on domain %d with %d job%s, waiting for studies", def->domain, def->jobs,
             def->jobs == 1 ? "" : "s");
        int stopped = 0;
        while (!stopped && !stop_requested(w)) {
            read_problems(w);
            int waiting = check_matching(w);
            take_tasks(w);
            if (w->nq > 0) {
                stopped = run_batch(w);
                continue;
            }
            dds_attach_t trig[2];
            (void)dds_waitset_wait(w->ws, trig, 2, waiting ? DDS_MSECS(5) : DDS_MSECS(50));
        }
        wlog(w, "stopping (%s)", w->t_end > 0.0 && hwdds_now() >= w->t_end ? "duration limit" : "signal");
        take_tasks(w);
        for (int i = 0; i < w->nq; i++) {
            hand_back(w, &w->q[i]);
            free(w->q[i].x);
        }
        w->nq = 0;
        (void)dds_wait_for_acks(w->wres, DDS_SECS(2));
        for (int i = 0; i < w->nst; i++)
            if (w->st[i].state == S_JOINED) {
                w->st[i].state = S_REFUSED;
                snprintf(w->st[i].message, sizeof w->st[i].message, "stopping");
                write_join(w, &w->st[i]);
            }
        (void)dds_wait_for_acks(w->wjoin, DDS_SECS(1));
        while (w->nst > 0)
            forget_study(w, &w->st[w->nst - 1]);
        (void)dds_wait_for_acks(w->wjoin, DDS_SECS(1));
    }
    for (int i = 0; i < CACHE_MAX; i++)
        if (w->cache[i].pool)
            cache_drop(&w->cache[i]);
    hwdds_node_close(&w->nd);
    const struct timespec zero = {0, 0};
    while (sigtimedwait(&w->stop, NULL, &zero) > 0)
        ; /* the stop was handled: it must not kill the process when the mask is restored */
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    free(w->q);
    free(w);
    return st;
}
