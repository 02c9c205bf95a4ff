/* hillwalk dds/ — the farm's master side (dds/farm.h): the problem, the workers present, tasks out,
 * results in.
 *
 * A worker is used once (1) its FarmJoin for this study says ok and is alive and (2) the master's
 * task writer has matched the worker's task reader (tasks are volatile: one written before the match
 * would never arrive).  The worker, for its part, says ok only once its result writer has matched
 * this master's result reader.  Each live worker holds at most `jobs` tasks.  A worker whose
 * FarmJoin says it leaves or goes not-alive (its lease expired) loses its tasks to the others; a
 * task lost with HW_FARM_MAX_LOSSES workers fails as LOST (it may be what kills them).
 *
 * Deadline (hw_farm_def.deadline): a worker evaluates the tasks it holds as one batch, so when one
 * of them hangs none of them comes back, and which one hangs cannot be told.  A worker holding a
 * task past the deadline is therefore marked stalled (it gets no task until it answers again) and
 * every task it holds is retried alone: on an idle worker that gets nothing else until it answers.
 * A retried task that passes the deadline again hung by itself and fails as TIMEOUT with the
 * reason in the log, as the local pool's timeout fails it; the others complete.  Results are
 * accepted from whichever worker answers first.
 *
 * Local evaluations (hw_farm_def.local): a thread of the farm waits for sub-batches of at most
 * local_slots tasks, evaluates them with the local evaluator and raises a guard condition on the
 * batch loop's waitset.  The batch loop hands the thread its next sub-batch as soon as it is idle,
 * before the workers get theirs (no network between), so the local slots are never starved; the
 * tasks it holds belong to no worker (no loss, no deadline: the local pool's timeout applies).  A
 * fatal failure of the local evaluator ends the batch with its status, as the pool alone would. */
#include <inttypes.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/hw.h"
#include "dds/farm.h"
#include "dds/hwdds_internal.h"

#define HW_FARM_MAX_LOSSES 3
#define TAKE_MAX 64

/* LEAVING: handed back, gets no more; STALLED: held a task past the deadline, gets no more until it
 * answers */
enum { W_PENDING, W_LIVE, W_LEAVING, W_REFUSED, W_GONE, W_STALLED };

/* tw[j] of a task no one holds, of one the local evaluator holds (else: the worker's index) */
#define T_FREE (-1)
#define T_LOCAL (-2)

/* The local evaluator's thread and the sub-batch it holds. */
enum { L_IDLE, L_WORK, L_DONE };
typedef struct flocal {
    hw_nsga2_evaluator ev;
    int slots, started, stop, state, k, rc;
    const hw_nsga2_problem *prob; /* the batch's (valid while state is L_WORK) */
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    dds_entity_t gc; /* raised when a sub-batch is done */
    int *idx, *st;   /* (slots) task index, status */
    double *x, *f, *g;
} flocal;

typedef struct fworker {
    char name[64];
    int state;
    int jobs, busy;
    int alone; /* holds a retried task: gets nothing else until it answers */
    dds_guid_t pp; /* its participant */
} fworker;

struct hw_farm {
    hwdds_node nd;
    dds_entity_t wprob, wtask, rjoin, rres, ws, rc_join, rc_res;
    char id[64];
    uint64_t hash;
    int nvar, nobj, ncon;
    double wait_s, deadline, last_live, t0;
    FILE *log;
    fworker *w;
    int nw, capw, rr;
    long long next_task;
    /* per task of the current batch */
    int *tw, *tlost;
    unsigned char *tdone, *tretry; /* tretry: passed the deadline once, now retried alone */
    double *tsent;
    int tcap;
    flocal *loc; /* NULL: no local evaluations */
    hw_farm_stats stats;
};

uint64_t hw_farm_hash(const char *kind, const void *content, size_t len)
{
    uint64_t h = hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, kind, strlen(kind) + 1);
    return hw_nsga2_hash_bytes(h, content, len);
}

/* One line of the farm's log: "farm [elapsed s]: ...". */
static void flog(hw_farm *f, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void flog(hw_farm *f, const char *fmt, ...)
{
    va_list ap;
    fprintf(f->log, "farm [%.2f s]: ", hwdds_now() - f->t0);
    va_start(ap, fmt);
    vfprintf(f->log, fmt, ap);
    va_end(ap);
}

static int guid_eq(const dds_guid_t *a, const dds_guid_t *b)
{
    return memcmp(a->v, b->v, sizeof a->v) == 0;
}

static void *local_main(void *arg)
{
    flocal *l = arg;
    pthread_mutex_lock(&l->mu);
    for (;;) {
        while (l->state != L_WORK && !l->stop)
            pthread_cond_wait(&l->cv, &l->mu);
        if (l->stop)
            break;
        pthread_mutex_unlock(&l->mu);
        int rc = l->ev.eval_batch(l->ev.ctx, l->prob, l->k, l->x, l->f, l->g, l->st);
        pthread_mutex_lock(&l->mu);
        l->rc = rc;
        l->state = L_DONE;
        (void)dds_set_guardcondition(l->gc, true);
    }
    pthread_mutex_unlock(&l->mu);
    return NULL;
}

/* The local evaluator's thread, buffers and guard condition (attached to the waitset as 2). */
static int local_start(hw_farm *f, const hw_farm_def *def)
{
    flocal *l = calloc(1, sizeof *l);
    if (!l)
        return HW_ERR_NOMEM;
    f->loc = l;
    l->ev = *def->local;
    l->slots = def->local_slots;
    const size_t k = (size_t)l->slots;
    l->idx = calloc(k, sizeof *l->idx);
    l->st = calloc(k, sizeof *l->st);
    l->x = calloc(k * (size_t)f->nvar, sizeof *l->x);
    l->f = calloc(k * (size_t)f->nobj, sizeof *l->f);
    l->g = calloc(k * (size_t)(f->ncon > 0 ? f->ncon : 1), sizeof *l->g);
    if (!l->idx || !l->st || !l->x || !l->f || !l->g)
        return HW_ERR_NOMEM;
    l->gc = dds_create_guardcondition(f->nd.pp);
    if (l->gc < 0 || dds_waitset_attach(f->ws, l->gc, 2) < 0)
        return HW_ERR_IO;
    if (pthread_mutex_init(&l->mu, NULL) != 0)
        return HW_ERR_NOMEM;
    if (pthread_cond_init(&l->cv, NULL) != 0) {
        pthread_mutex_destroy(&l->mu);
        return HW_ERR_NOMEM;
    }
    if (pthread_create(&l->th, NULL, local_main, l) != 0) {
        pthread_cond_destroy(&l->cv);
        pthread_mutex_destroy(&l->mu);
        return HW_ERR_NOMEM;
    }
    l->started = 1;
    return 0;
}

/* Stop the thread (after its sub-batch, if one is in progress) and free. */
static void local_stop(hw_farm *f)
{
    flocal *l = f->loc;
    if (!l)
        return;
    if (l->started) {
        pthread_mutex_lock(&l->mu);
        l->stop = 1;
        pthread_cond_signal(&l->cv);
        pthread_mutex_unlock(&l->mu);
        pthread_join(l->th, NULL);
        pthread_cond_destroy(&l->cv);
        pthread_mutex_destroy(&l->mu);
    }
    free(l->idx);
    free(l->st);
    free(l->x);
    free(l->f);
    free(l->g);
    free(l);
    f->loc = NULL;
}

/* The local sub-batch's results, when done: placed, the thread idle again.  The number of tasks
 * completed, or the local evaluator's fatal status (< 0). */
static int local_collect(hw_farm *f, int n, double *fo, double *g, int *status)
{
    flocal *l = f->loc;
    int done = 0, rc = 0;
    pthread_mutex_lock(&l->mu);
    if (l->state == L_DONE) {
        rc = l->rc;
        for (int q = 0; q < l->k && rc == 0; q++) {
            const int j = l->idx[q];
            if (j >= n || f->tdone[j])
                continue;
            memcpy(fo + (size_t)j * (size_t)f->nobj, l->f + (size_t)q * (size_t)f->nobj,
                   sizeof(double) * (size_t)f->nobj);
            if (f->ncon > 0)
                memcpy(g + (size_t)j * (size_t)f->ncon, l->g + (size_t)q * (size_t)f->ncon,
                       sizeof(double) * (size_t)f->ncon);
            status[j] = l->st[q];
            f->tdone[j] = 1;
            f->tw[j] = T_FREE;
            done++;
        }
        f->stats.local += done;
        l->state = L_IDLE;
        l->k = 0;
    }
    pthread_mutex_unlock(&l->mu);
    return rc < 0 ? rc : done;
}

/* An idle local thread gets up to `slots` tasks no one holds. */
static void local_give(hw_farm *f, const hw_nsga2_problem *prob, int n, const double *x)
{
    flocal *l = f->loc;
    pthread_mutex_lock(&l->mu);
    if (l->state == L_IDLE) {
        int k = 0;
        for (int j = 0; j < n && k < l->slots; j++)
            if (!f->tdone[j] && f->tw[j] == T_FREE) {
                memcpy(l->x + (size_t)k * (size_t)f->nvar, x + (size_t)j * (size_t)f->nvar,
                       sizeof(double) * (size_t)f->nvar);
                l->idx[k++] = j;
                f->tw[j] = T_LOCAL;
            }
        if (k > 0) {
            l->k = k;
            l->prob = prob;
            l->state = L_WORK;
            pthread_cond_signal(&l->cv);
        }
    }
    pthread_mutex_unlock(&l->mu);
}

static int fail_io(hw_farm *f, char *err, size_t n, const char *what, dds_return_t rc)
{
    int st = hw_errorf(err, n, HW_ERR_IO, "DDS: %s: %s", what, dds_strretcode(rc));
    hw_farm_close(&f);
    return st;
}

int hw_farm_open(hw_farm **out, const hw_farm_def *def, const hw_nsga2_problem *prob, char *err,
                 size_t n)
{
    *out = NULL;
    if (!def->study_id || !def->study_id[0] || strlen(def->study_id) > 63)
        return hw_errorf(err, n, HW_ERR_INVALID, "farm: study id: expected 1 to 63 characters");
    if (!def->program || !def->program[0] || strlen(def->program) > 127 || !def->kind ||
        !def->kind[0] || strlen(def->kind) > 31 || (def->content_len > 0 && !def->content))
        return hw_errorf(err, n, HW_ERR_INVALID, "farm: program (1..127), kind (1..31), content");
    hw_farm *f = calloc(1, sizeof *f);
    if (!f)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    snprintf(f->id, sizeof f->id, "%s", def->study_id);
    f->hash = hw_farm_hash(def->kind, def->content, def->content_len);
    f->nvar = prob->nvar;
    f->nobj = prob->nobj;
    f->ncon = prob->ncon;
    f->wait_s = def->wait_s > 0 ? def->wait_s : 60.0;
    f->deadline = def->deadline > 0 ? def->deadline : 0.0;
    f->log = def->log ? def->log : stderr;
    f->t0 = hwdds_now();
    int st = hwdds_node_open(&f->nd, def->domain, 0, err, n);
    if (st != 0) {
        free(f);
        return st;
    }
    dds_qos_t *q = hwdds_qos(HWDDS_LATEST);
    f->wprob = dds_create_writer(f->nd.pp, f->nd.problem, q, NULL);
    dds_delete_qos(q);
    q = hwdds_qos(HWDDS_PRESENCE);
    f->rjoin = dds_create_reader(f->nd.pp, f->nd.join, q, NULL);
    dds_delete_qos(q);
    q = hwdds_qos(HWDDS_FARM);
    f->rres = dds_create_reader(f->nd.pp, f->nd.result, q, NULL);
    /* a write blocked by unacknowledged tasks gives up soon, so that results keep being read */
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(50));
    f->wtask = dds_create_writer(f->nd.pp, f->nd.task, q, NULL);
    dds_delete_qos(q);
    if (f->wprob < 0 || f->rjoin < 0 || f->wtask < 0 || f->rres < 0)
        return fail_io(f, err, n, "cannot create the farm's readers and writers",
                       f->wprob < 0 ? f->wprob : f->rjoin < 0 ? f->rjoin : f->wtask < 0 ? f->wtask : f->rres);
    f->ws = dds_create_waitset(f->nd.pp);
    f->rc_join = dds_create_readcondition(f->rjoin, DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE |
                                                        DDS_ANY_INSTANCE_STATE);
    f->rc_res = dds_create_readcondition(f->rres, DDS_ANY_STATE);
    if (f->ws < 0 || f->rc_join < 0 || f->rc_res < 0 || dds_waitset_attach(f->ws, f->rc_join, 0) < 0 ||
        dds_waitset_attach(f->ws, f->rc_res, 1) < 0)
        return fail_io(f, err, n, "cannot create the farm's waitset", f->ws < 0 ? f->ws : DDS_RETCODE_ERROR);
    if (def->local) {
        if (def->local_slots < 1 || def->local_slots > 4096) {
            hw_farm_close(&f);
            return hw_errorf(err, n, HW_ERR_INVALID, "farm: local evaluator with 1..4096 slots");
        }
        if ((st = local_start(f, def)) != 0) {
            hw_farm_close(&f);
            return hw_errorf(err, n, st, "farm: cannot start the local evaluations: %s",
                             hw_status_string(st));
        }
    }

    hwdds_FarmProblem p;
    memset(&p, 0, sizeof p);
    memcpy(p.study_id, f->id, sizeof p.study_id);
    p.content_hash = f->hash;
    snprintf(p.program, sizeof p.program, "%s", def->program);
    snprintf(p.kind, sizeof p.kind, "%s", def->kind);
    p.nvar = prob->nvar;
    p.nobj = prob->nobj;
    p.ncon = prob->ncon;
    p.timeout = def->timeout;
    p.content._buffer = (uint8_t *)(uintptr_t)def->content;
    p.content._length = p.content._maximum = (uint32_t)def->content_len;
    dds_return_t rc = dds_write(f->wprob, &p);
    if (rc != 0)
        return fail_io(f, err, n, "cannot publish the problem", rc);
    f->last_live = hwdds_now();
    *out = f;
    return 0;
}

void hw_farm_close(hw_farm **fp)
{
    if (!fp || !*fp)
        return;
    hw_farm *f = *fp;
    if (f->wprob > 0) {
        hwdds_FarmProblem p;
        memset(&p, 0, sizeof p);
        memcpy(p.study_id, f->id, sizeof p.study_id);
        (void)dds_dispose(f->wprob, &p); /* workers forget the study */
        (void)dds_wait_for_acks(f->wprob, DDS_MSECS(500));
    }
    local_stop(f);
    hwdds_node_close(&f->nd);
    free(f->w);
    free(f->tw);
    free(f->tlost);
    free(f->tdone);
    free(f->tretry);
    free(f->tsent);
    free(f);
    *fp = NULL;
}

hw_farm_stats hw_farm_get_stats(const hw_farm *f)
{
    return f->stats;
}

void hw_farm_log_stats(const hw_farm *f, FILE *log, const char *who)
{
    if (!f || !log)
        return;
    const hw_farm_stats *s = &f->stats;
    fprintf(log, "%s: farm: %ld tasks sent, %ld results, %ld reassigned, %ld handed back, %ld duplicates "
            "dropped, %ld retried after the deadline, %ld failed by it; %ld joins, %ld refusals, %ld "
            "losses; %ld evaluated locally\n", who, s->sent, s->results, s->reassigned, s->handed_back,
            s->duplicates, s->deadline_retried, s->deadline_failed, s->joins, s->refusals, s->losses,
            s->local);
}

int hw_farm_slots(const hw_farm *f)
{
    int s = 0;
    for (int i = 0; i < f->nw; i++)
        if (f->w[i].state == W_LIVE || f->w[i].state == W_STALLED)
            s += f->w[i].jobs;
    return s + (f->loc ? f->loc->slots : 0);
}

static int find_worker(hw_farm *f, const char *name)
{
    for (int i = 0; i < f->nw; i++)
        if (strcmp(f->w[i].name, name) == 0)
            return i;
    if (f->nw == f->capw) {
        int cap = f->capw ? 2 * f->capw : 16;
        fworker *w = realloc(f->w, sizeof *w * (size_t)cap);
        if (!w)
            return -1;
        f->w = w;
        f->capw = cap;
    }
    fworker *w = &f->w[f->nw];
    memset(w, 0, sizeof *w);
    snprintf(w->name, sizeof w->name, "%s", name);
    w->state = W_GONE;
    return f->nw++;
}

/* Worker i is gone: its tasks of the current batch (n of them) go back to the queue. */
static void lose_worker(hw_farm *f, int i, int n, int *status, int *done, const char *how)
{
    int moved = 0, failed = 0;
    for (int j = 0; j < n; j++)
        if (f->tw[j] == i && !f->tdone[j]) {
            f->tw[j] = T_FREE;
            if (++f->tlost[j] >= HW_FARM_MAX_LOSSES) {
                status[j] = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_LOST, 0);
                f->tdone[j] = 1;
                (*done)++;
                failed++;
            } else
                moved++;
        }
    f->stats.reassigned += moved;
    f->w[i].state = W_GONE;
    f->w[i].busy = 0;
    f->w[i].alone = 0;
    flog(f, "worker %s %s; %d task(s) reassigned%s\n", f->w[i].name, how, moved,
            failed ? ", some failed: lost with too many workers" : "");
}

/* New FarmJoin samples: joins, refusals, losses. */
static void read_joins(hw_farm *f, int n, int *status, int *done)
{
    void *ptr[TAKE_MAX] = {NULL};
    dds_sample_info_t info[TAKE_MAX];
    int k = dds_read_mask(f->rjoin, ptr, info, TAKE_MAX, TAKE_MAX,
                          DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE);
    for (int s = 0; s < k; s++) {
        const hwdds_FarmJoin *j = ptr[s];
        if (strcmp(j->study_id, f->id) != 0)
            continue;
        int i = find_worker(f, j->worker);
        if (i < 0)
            continue;
        fworker *w = &f->w[i];
        if (info[s].instance_state != DDS_IST_ALIVE) { /* lease expired (a leaving worker says so first) */
            if (w->state == W_LIVE || w->state == W_PENDING || w->state == W_LEAVING || w->state == W_STALLED) {
                lose_worker(f, i, n, status, done, "lost (liveliness)");
                f->stats.losses++;
            }
            continue;
        }
        if (!info[s].valid_data)
            continue;
        if (!j->ok && (w->state == W_LIVE || w->state == W_PENDING || w->state == W_LEAVING || w->state == W_STALLED)) {
            char how[600];
            snprintf(how, sizeof how, "left (%s)", j->message);
            lose_worker(f, i, n, status, done, how);
            f->stats.leaves++;
            continue;
        }
        if (!j->ok) {
            if (w->state != W_REFUSED) {
                flog(f, "worker %s refused study %s: %s\n", j->worker, f->id, j->message);
                            f->stats.refusals++;
            }
            w->state = W_REFUSED;
            continue;
        }
        if (w->state == W_LIVE || w->state == W_PENDING || w->state == W_LEAVING || w->state == W_STALLED)
            continue;
        dds_builtintopic_endpoint_t *ep = dds_get_matched_publication_data(f->rjoin,
                                                                           info[s].publication_handle);
        if (!ep)
            continue;
        w->pp = ep->participant_key;
        dds_builtintopic_free_endpoint(ep);
        w->jobs = j->jobs > 0 ? j->jobs : 1;
        w->busy = 0;
        w->state = W_PENDING;
    }
    if (k > 0)
        dds_return_loan(f->rjoin, ptr, k);
}

/* Pending workers whose task reader the task writer has matched become live. */
static int check_pending(hw_farm *f)
{
    int pending = 0;
    for (int i = 0; i < f->nw; i++)
        pending += f->w[i].state == W_PENDING;
    if (!pending)
        return 0;
    dds_instance_handle_t h[256];
    int k = dds_get_matched_subscriptions(f->wtask, h, 256);
    for (int m = 0; m < k && m < 256; m++) {
        dds_builtintopic_endpoint_t *ep = dds_get_matched_subscription_data(f->wtask, h[m]);
        if (!ep)
            continue;
        for (int i = 0; i < f->nw; i++)
            if (f->w[i].state == W_PENDING && guid_eq(&f->w[i].pp, &ep->participant_key)) {
                f->w[i].state = W_LIVE;
                f->stats.joins++;
                pending--;
                flog(f, "worker %s joined (%d job%s)\n", f->w[i].name, f->w[i].jobs,
                        f->w[i].jobs == 1 ? "" : "s");
                        }
        dds_builtintopic_free_endpoint(ep);
    }
    return pending;
}

static int send_task(hw_farm *f, int i, long long base, int j, const double *x)
{
    hwdds_FarmTask t;
    memset(&t, 0, sizeof t);
    memcpy(t.study_id, f->id, sizeof t.study_id);
    t.task_id = base + j;
    memcpy(t.worker, f->w[i].name, sizeof t.worker);
    t.content_hash = f->hash;
    t.attempt = f->tlost[j];
    t.x._buffer = (double *)(uintptr_t)(x + (size_t)j * (size_t)f->nvar);
    t.x._length = t.x._maximum = (uint32_t)f->nvar;
    dds_return_t rc = dds_write(f->wtask, &t);
    if (rc == DDS_RETCODE_TIMEOUT)
        return 1; /* the readers' acknowledgements lag (a loaded machine): try again later */
    if (rc != 0) {
        flog(f, "cannot send task %lld: %s\n", (long long)t.task_id, dds_strretcode(rc));
        return HW_ERR_IO;
    }
    f->tw[j] = i;
    f->tsent[j] = hwdds_now();
    f->w[i].busy++;
    f->w[i].alone = f->tretry[j];
    f->stats.sent++;
    return 0;
}

/* Place the results received; returns the number of tasks completed. */
static int take_results(hw_farm *f, long long base, int n, double *fo, double *g, int *status)
{
    void *ptr[TAKE_MAX] = {NULL};
    dds_sample_info_t info[TAKE_MAX];
    int done = 0, k;
    while ((k = dds_take(f->rres, ptr, info, TAKE_MAX, TAKE_MAX)) > 0) {
        for (int s = 0; s < k; s++) {
            const hwdds_FarmResult *r = ptr[s];
            if (!info[s].valid_data || strcmp(r->study_id, f->id) != 0)
                continue;
            long long j = r->task_id - base;
            int wi = -1;
            for (int i = 0; i < f->nw; i++)
                if (strcmp(f->w[i].name, r->worker) == 0)
                    wi = i;
            int mine = j >= 0 && j < n && wi >= 0 && f->tw[j] == wi;
            if (mine && f->w[wi].busy > 0)
                f->w[wi].busy--;
            if (mine)
                f->w[wi].alone = 0;
            if (wi >= 0 && f->w[wi].state == W_STALLED) {
                f->w[wi].state = W_LIVE;
                flog(f, "worker %s answers again\n", f->w[wi].name);
            }
            if (j < 0 || j >= n || f->tdone[j]) {
                f->stats.duplicates++;
                continue;
            }
            if (r->status < 0) { /* handed back unevaluated */
                if (mine) {
                    f->tw[j] = T_FREE;
                    f->w[wi].state = W_LEAVING;
                    f->stats.handed_back++;
                    flog(f, "worker %s handed back task %lld\n", r->worker, (long long)r->task_id);
                                }
                continue;
            }
            if (r->f._length != (uint32_t)f->nobj || r->g._length != (uint32_t)f->ncon) {
                flog(f, "worker %s sent %u objectives and %u constraints for task %lld, "
                        "expected %d and %d: result dropped\n", r->worker, r->f._length, r->g._length,
                        (long long)r->task_id, f->nobj, f->ncon);
                continue;
            }
            memcpy(fo + (size_t)j * (size_t)f->nobj, r->f._buffer, sizeof(double) * (size_t)f->nobj);
            if (f->ncon > 0)
                memcpy(g + (size_t)j * (size_t)f->ncon, r->g._buffer, sizeof(double) * (size_t)f->ncon);
            status[j] = r->status;
            f->tdone[j] = 1;
            f->stats.results++;
            done++;
        }
        dds_return_loan(f->rres, ptr, k);
    }
    return done;
}

/* Tasks held past the deadline: a first time, their worker stalls and they are retried alone; a
 * retried one fails as TIMEOUT. */
static void check_deadlines(hw_farm *f, long long base, int n, int *status, int *done)
{
    const double now = hwdds_now();
    for (int j = 0; j < n; j++) {
        if (f->tdone[j] || f->tw[j] < 0 || now - f->tsent[j] <= f->deadline)
            continue;
        const int i = f->tw[j];
        fworker *w = &f->w[i];
        if (f->tretry[j]) {
            status[j] = HW_NSGA2_EVAL_MAKE(HW_NSGA2_EVAL_TIMEOUT, 0);
            f->tdone[j] = 1;
            (*done)++;
            f->stats.deadline_failed++;
            flog(f, "task %lld failed: no result within the deadline of %g s, twice (the second "
                 "time alone on worker %s)\n", base + j, f->deadline, w->name);
        }
        int held = 0;
        for (int k = 0; k < n; k++)
            if (!f->tdone[k] && f->tw[k] == i) {
                f->tw[k] = T_FREE;
                f->tretry[k] = 1;
                held++;
            }
        f->stats.deadline_retried += held;
        w->busy = 0;
        w->alone = 0;
        if (w->state == W_LIVE)
            w->state = W_STALLED;
        flog(f, "worker %s stalled: no result within %g s; %d task(s) retried alone on other "
             "workers\n", w->name, f->deadline, held);
    }
}

static int farm_batch(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *fo,
                      double *g, int *status)
{
    hw_farm *f = ctx;
    if (prob->nvar != f->nvar || prob->nobj != f->nobj || prob->ncon != f->ncon)
        return HW_ERR_INVALID;
    if (n > f->tcap) {
        int *tw = realloc(f->tw, sizeof *tw * (size_t)n), *tl = tw ? realloc(f->tlost, sizeof *tl * (size_t)n) : NULL;
        if (tw)
            f->tw = tw;
        if (tl)
            f->tlost = tl;
        unsigned char *td = tl ? realloc(f->tdone, (size_t)n) : NULL;
        if (td)
            f->tdone = td;
        unsigned char *tr = td ? realloc(f->tretry, (size_t)n) : NULL;
        if (tr)
            f->tretry = tr;
        double *ts = tr ? realloc(f->tsent, sizeof *ts * (size_t)n) : NULL;
        if (!ts)
            return HW_ERR_NOMEM;
        f->tsent = ts;
        f->tcap = n;
    }
    for (int j = 0; j < n; j++) {
        f->tw[j] = T_FREE;
        f->tlost[j] = 0;
        f->tdone[j] = 0;
        f->tretry[j] = 0;
        f->tsent[j] = 0.0;
    }
    for (int i = 0; i < f->nw; i++) {
        f->w[i].busy = 0; /* every earlier task is complete; late answers are duplicates */
        f->w[i].alone = 0;
    }
    const long long base = f->next_task;
    f->next_task += n;
    int done = 0, warned = 0;
    while (done < n) {
        if (f->loc) {
            (void)dds_set_guardcondition(f->loc->gc, false);
            int k = local_collect(f, n, fo, g, status);
            if (k < 0) {
                flog(f, "the local evaluations failed: %s\n", hw_status_string(k));
                return k;
            }
            done += k;
            local_give(f, prob, n, x);
        }
        /* results first: a leaving worker's hand-backs are acknowledged before it says it leaves */
        done += take_results(f, base, n, fo, g, status);
        read_joins(f, n, status, &done);
        if (f->deadline > 0)
            check_deadlines(f, base, n, status, &done);
        int pending = check_pending(f);
        /* hand out the unassigned tasks, round robin over the live workers with a free slot */
        int live = 0, next = 0;
        for (int i = 0; i < f->nw; i++)
            live += f->w[i].state == W_LIVE;
        if (live > 0 || f->loc) {
            f->last_live = hwdds_now();
            warned = 0;
            for (int pass = 1; pass;) {
                pass = 0;
                for (int c = 0; c < f->nw; c++) {
                    int i = (f->rr + c) % f->nw;
                    fworker *w = &f->w[i];
                    if (w->state != W_LIVE || w->busy >= w->jobs || w->alone)
                        continue;
                    /* a retried task only to an idle worker, which then gets nothing else */
                    int j = next;
                    while (j < n && (f->tdone[j] || f->tw[j] != T_FREE || (f->tretry[j] && w->busy > 0)))
                        j++;
                    while (next < n && (f->tdone[next] || f->tw[next] != T_FREE))
                        next++;
                    if (j >= n)
                        continue;
                    int sent = send_task(f, i, base, j, x);
                    if (sent < 0)
                        return HW_ERR_IO;
                    if (sent > 0)
                        break;
                    pass = 1;
                }
                f->rr = (f->rr + 1) % (f->nw > 0 ? f->nw : 1);
            }
        } else if (done < n) {
            double idle = hwdds_now() - f->last_live;
            if (!warned && idle > 2.0) {
                flog(f, "waiting for workers on the domain (study %s)\n", f->id);
                            warned = 1;
            }
            if (idle > f->wait_s) {
                flog(f, "no live worker for %g s (study %s): giving up\n", f->wait_s, f->id);
                            return HW_ERR_TIMEOUT;
            }
        }
        if (done >= n)
            break;
        dds_attach_t trig[3];
        (void)dds_waitset_wait(f->ws, trig, 3, pending ? DDS_MSECS(5) : DDS_MSECS(100));
    }
    return 0;
}

hw_nsga2_evaluator hw_farm_evaluator(hw_farm *f)
{
    hw_nsga2_evaluator e = {farm_batch, f};
    return e;
}
