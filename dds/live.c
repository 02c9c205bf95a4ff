/* hillwalk dds/ — the live publisher (dds/live.h). */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/hw.h"
#include "dds/hwdds_internal.h"
#include "dds/live.h"

_Static_assert(HW_MAX_Q <= hwdds_MAX_Q, "LiveState.q holds HW_MAX_Q coordinates");
_Static_assert(HW_MAX_MUSCLES <= hwdds_MAX_MUSCLES, "LiveState holds HW_MAX_MUSCLES muscles");
_Static_assert(HW_MAX_SECS <= hwdds_MAX_CLUTCHES, "LiveState.clutch holds HW_MAX_SECS clutches");
_Static_assert(HW_CTRL_MAX_MACHINES * HW_CTRL_MAX_LEGS <= hwdds_MAX_STATES,
               "LiveState.states holds every machine of every leg");

/* One queued sample: the message and the storage its sequences point to. */
typedef struct live_slot {
    hwdds_LiveState msg;
    double q[HW_MAX_Q], qd[HW_MAX_Q];
    double act[HW_MAX_MUSCLES], lce[HW_MAX_MUSCLES], force[HW_MAX_MUSCLES];
    int16_t states[hwdds_MAX_STATES];
    bool clutch[hwdds_MAX_CLUTCHES];
} live_slot;

/* Samples queued between the walk and the writer thread (a power of two), and the writer's pause
 * when the queue is empty: 256 samples last 25 ms at 100 Hz of a walk 100 times faster than real
 * time, five pauses. */
#define LIVE_RING 256
#define LIVE_POLL_MS 5

/* The walk's thread only copies a due sample into the ring (single producer) and never waits: a
 * full ring drops the sample.  The writer thread (single consumer) hands the queued samples to
 * dds_write, so serialisation and the socket cost the walk nothing but a core's share. */

struct hw_live {
    hw_live_config cfg;
    /* --ros2: sensor_msgs/msg/JointState of the joint coordinates (q[3..nq-1], named by the
     * skeleton's joints), written by the writer thread after each LiveState */
    dds_entity_t w_ros;
    char joint[HW_MAX_Q][HW_NAME_MAX];
    char *joint_ptr[HW_MAX_Q];
    int njoint;
    char run_id[64];
    char model[256];
    hwdds_node nd;
    dds_entity_t w_live, w_summary;
    double period;   /* s of simulated time between samples */
    double t_next;   /* next due sample time */
    pthread_t thread;
    int have_thread;
    atomic_ulong head, tail;   /* samples queued / written (head - tail in the ring) */
    atomic_int stop;
    atomic_long published, failed, dropped;
    live_slot ring[LIVE_RING];
};

#define SEQ(field, buf, n) ((field)._buffer = (buf), (field)._length = (uint32_t)(n), \
                            (field)._maximum = (uint32_t)(sizeof(buf) / sizeof((buf)[0])), \
                            (field)._release = false)

static void pause_ms(int ms)
{
    struct timespec t = {0, (long)ms * 1000000L};
    nanosleep(&t, NULL);
}

static void *writer_main(void *arg)
{
    hw_live *l = arg;
    for (;;) {
        unsigned long t = atomic_load_explicit(&l->tail, memory_order_relaxed);
        const unsigned long h = atomic_load_explicit(&l->head, memory_order_acquire);
        if (t == h) {
            if (atomic_load(&l->stop))
                return NULL;
            pause_ms(LIVE_POLL_MS);
            continue;
        }
        for (; t != h; t++) {
            if (l->w_ros > 0)
                (void)hwdds_ros2_write(l->w_ros, &l->ring[t % LIVE_RING].msg, l->joint_ptr, l->njoint);
            if (dds_write(l->w_live, &l->ring[t % LIVE_RING].msg) == 0)
                atomic_fetch_add_explicit(&l->published, 1, memory_order_relaxed);
            else
                atomic_fetch_add_explicit(&l->failed, 1, memory_order_relaxed);
            if ((t + 1) % 16 == 0 || t + 1 == h)
                dds_write_flush(l->w_live);
            atomic_store_explicit(&l->tail, t + 1, memory_order_release);
        }
    }
}

/* Wait (bounded, 2 s) until the writer thread has written every queued sample. */
static void drain(hw_live *l)
{
    const double end = hwdds_now() + 2.0;
    while (atomic_load_explicit(&l->tail, memory_order_acquire) !=
               atomic_load_explicit(&l->head, memory_order_relaxed) &&
           hwdds_now() < end)
        pause_ms(1);
}

int hw_live_open(hw_live **out, const hw_live_config *c, char *err, size_t n)
{
    *out = NULL;
    if (!(c->rate_hz > 0.0 && c->rate_hz <= 1e6))
        return hw_errorf(err, n, HW_ERR_INVALID, "live rate %g Hz: expected 0 < HZ <= 1e6",
                         c->rate_hz);
    if (c->run_id && (c->run_id[0] == '\0' || strlen(c->run_id) > 63))
        return hw_errorf(err, n, HW_ERR_INVALID, "run id '%s': expected 1 to 63 characters",
                         c->run_id);
    if (!(c->wait_s >= 0.0 && c->wait_s <= 3600.0) || !(c->linger_s >= 0.0 && c->linger_s <= 3600.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "live wait/linger: expected 0 to 3600 s");
    hw_live *l = calloc(1, sizeof *l);
    if (!l)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    l->cfg = *c;
    if (c->run_id) {
        snprintf(l->run_id, sizeof l->run_id, "%s", c->run_id);
    } else {
        char host[40] = "host";
        gethostname(host, sizeof host - 1);
        host[sizeof host - 1] = '\0';
        snprintf(l->run_id, sizeof l->run_id, "%s:%ld", host, (long)getpid());
    }
    snprintf(l->model, sizeof l->model, "%s", c->model ? c->model : "");
    l->cfg.run_id = l->run_id;
    l->cfg.model = l->model;
    l->period = 1.0 / c->rate_hz;
    int st = hwdds_node_open(&l->nd, c->domain, 1, err, n);
    if (st != 0) {
        free(l);
        return st;
    }
    dds_qos_t *q = hwdds_qos(HWDDS_LIVE);
    l->w_live = dds_create_writer(l->nd.pp, l->nd.live, q, NULL);
    dds_delete_qos(q);
    q = hwdds_qos(HWDDS_LATEST);
    l->w_summary = dds_create_writer(l->nd.pp, l->nd.summary, q, NULL);
    dds_delete_qos(q);
    if (c->ros2) {
        l->w_ros = hwdds_ros2_writer(l->nd.pp, err, n);
        if (l->w_ros < 0) {
            hwdds_node_close(&l->nd);
            free(l);
            return HW_ERR_IO;
        }
    }
    if (l->w_live < 0 || l->w_summary < 0) {
        st = hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create the live writers: %s",
                       dds_strretcode(l->w_live < 0 ? l->w_live : l->w_summary));
        hwdds_node_close(&l->nd);
        free(l);
        return st;
    }
    for (int i = 0; i < LIVE_RING; i++)
        memcpy(l->ring[i].msg.run_id, l->run_id, sizeof l->ring[i].msg.run_id);
    if (pthread_create(&l->thread, NULL, writer_main, l) != 0) {
        hwdds_node_close(&l->nd);
        free(l);
        return hw_errorf(err, n, HW_ERR_NOMEM, "cannot start the live writer thread");
    }
    l->have_thread = 1;
    *out = l;
    return 0;
}

const char *hw_live_run_id(const hw_live *l) { return l->run_id; }
long hw_live_published(hw_live *l)
{
    drain(l);
    return atomic_load(&l->published);
}
long hw_live_failed(hw_live *l)
{
    drain(l);
    return atomic_load(&l->failed);
}
long hw_live_dropped(hw_live *l) { return atomic_load(&l->dropped); }

double hw_live_writer_cpu(hw_live *l)
{
    clockid_t id;
    struct timespec ts;
    if (!l->have_thread || pthread_getcpuclockid(l->thread, &id) != 0 ||
        clock_gettime(id, &ts) != 0)
        return -1.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int matched(dds_entity_t w)
{
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(w, &st) == 0 && st.current_count > 0;
}

int hw_live_wait_reader(hw_live *l)
{
    const double end = hwdds_now() + l->cfg.wait_s;
    while (!matched(l->w_live) && !(l->w_ros > 0 && matched(l->w_ros))) {
        if (hwdds_now() >= end)
            return 0;
        dds_sleepfor(DDS_MSECS(10));
    }
    return 1;
}

void hw_live_publish(hw_live *l, const hw_walker *w, const hw_walker_sample *s, const double *y)
{
    const unsigned long h = atomic_load_explicit(&l->head, memory_order_relaxed);
    if (h - atomic_load_explicit(&l->tail, memory_order_acquire) >= LIVE_RING) {
        atomic_fetch_add_explicit(&l->dropped, 1, memory_order_relaxed);
        return;
    }
    live_slot *sl = &l->ring[h % LIVE_RING];
    const hw_walker_model *m = w->m;
    hwdds_LiveState *g = &sl->msg;
    g->seq = (int64_t)h;
    g->t = s->t;
    g->duration = m->duration;
    g->distance = w->nrec > 0 ? s->q[0] - w->rec[0].q[0] : 0.0;
    memcpy(sl->q, s->q, (size_t)w->nq * sizeof(double));
    memcpy(sl->qd, s->qd, (size_t)w->nq * sizeof(double));
    memcpy(sl->act, s->act, (size_t)w->nm * sizeof(double));
    memcpy(sl->force, s->force, (size_t)w->nm * sizeof(double));
    for (int i = 0; i < w->nm; i++)
        sl->lce[i] = y[w->off_l + i];
    SEQ(g->q, sl->q, w->nq);
    SEQ(g->qd, sl->qd, w->nq);
    SEQ(g->act, sl->act, w->nm);
    SEQ(g->lce, sl->lce, w->nm);
    SEQ(g->force, sl->force, w->nm);
    for (int k = 0; k < 2; k++) {
        g->grf_x[k] = s->grf[k][0];
        g->grf_y[k] = s->grf[k][1];
        g->cop[k] = s->cop[k];
    }
    const int nl = m->ctrl.nlegs, nmach = m->ctrl.nmachines;
    for (int i = 0; i < nmach; i++)
        for (int k = 0; k < nl; k++)
            sl->states[i * nl + k] = (int16_t)w->cd.state[i][k];
    SEQ(g->states, sl->states, nmach * nl);
    g->nlegs = (int16_t)nl;
    for (int i = 0; i < m->secs.n; i++)
        sl->clutch[i] = w->sec[i].engaged != 0;
    SEQ(g->clutch, sl->clutch, m->secs.n);
    g->metab = s->metab;
    atomic_store_explicit(&l->head, h + 1, memory_order_release);
}

static void observe(void *ctx, const hw_walker *w, const hw_walker_sample *s, const double *y)
{
    hw_live *l = ctx;
    if (s->t < l->t_next)
        return;
    hw_live_publish(l, w, s, y);
    /* the next due time: the first k / HZ after t (no drift from summing periods) */
    l->t_next = (floor(s->t * l->cfg.rate_hz + 1e-9) + 1.0) * l->period;
}

void hw_live_attach(hw_live *l, hw_walker *w)
{
    l->t_next = 0.0;
    const hw_skeleton *sk = &w->m->skel;
    l->njoint = 0;
    for (int b = 1; b < sk->nb && l->njoint < HW_MAX_Q; b++) {
        snprintf(l->joint[l->njoint], sizeof l->joint[0], "%s", sk->body[b].joint_name);
        l->joint_ptr[l->njoint] = l->joint[l->njoint];
        l->njoint++;
    }
    w->observer = observe;
    w->observer_ctx = l;
}

int hw_live_publish_summary(hw_live *l, const hw_walker *w, const hw_gait_summary *g, char *err,
                            size_t n)
{
    drain(l); /* the summary follows the walk's last sample */
    hwdds_RunSummary s;
    memset(&s, 0, sizeof s);
    memcpy(s.run_id, l->run_id, sizeof s.run_id);
    snprintf(s.model, sizeof s.model, "%s", l->model);
    snprintf(s.outcome, sizeof s.outcome, "%s", hw_walker_outcome_name(w->outcome));
    s.t_end = w->t_end;
    s.distance = g->distance;
    s.speed = g->speed;
    s.steps = g->steps;
    s.r_angle = g->R_angle_mean;
    s.r_moment = g->R_moment_mean;
    s.cot_metab = g->cot_metab;
    s.wall = w->wall;
    dds_return_t rc = dds_write(l->w_summary, &s);
    dds_write_flush(l->w_summary);
    if (rc != 0)
        return hw_errorf(err, n, HW_ERR_IO, "DDS: cannot publish the run summary: %s",
                         dds_strretcode(rc));
    return 0;
}

void hw_live_close(hw_live *l)
{
    if (!l)
        return;
    if (l->have_thread) {
        atomic_store(&l->stop, 1);
        pthread_join(l->thread, NULL);
    }
    if (matched(l->w_summary))
        (void)dds_wait_for_acks(l->w_summary, DDS_SECS(2));
    if (l->cfg.linger_s > 0.0)
        dds_sleepfor((dds_duration_t)(l->cfg.linger_s * 1e9));
    hwdds_node_close(&l->nd);
    free(l);
}
