/* hillwalk dds/ — the live publisher (dds/live.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/hw.h"
#include "dds/hwdds_internal.h"
#include "dds/live.h"

_Static_assert(HW_MAX_Q <= hwdds_MAX_Q, "LiveState.q holds HW_MAX_Q coordinates");
_Static_assert(HW_MAX_MUSCLES <= hwdds_MAX_MUSCLES, "LiveState holds HW_MAX_MUSCLES muscles");
_Static_assert(HW_MAX_SECS <= hwdds_MAX_CLUTCHES, "LiveState.clutch holds HW_MAX_SECS clutches");
_Static_assert(HW_CTRL_MAX_MACHINES * HW_CTRL_MAX_LEGS <= hwdds_MAX_STATES,
               "LiveState.states holds every machine of every leg");

struct hw_live {
    hw_live_config cfg;
    char run_id[64];
    char model[256];
    hwdds_node nd;
    dds_entity_t w_live, w_summary;
    double period;   /* s of simulated time between samples */
    double t_next;   /* next due sample time */
    long published, failed;
    /* the message and the storage its sequences point to (no allocation per sample) */
    hwdds_LiveState msg;
    double q[HW_MAX_Q], qd[HW_MAX_Q];
    double act[HW_MAX_MUSCLES], lce[HW_MAX_MUSCLES], force[HW_MAX_MUSCLES];
    int16_t states[hwdds_MAX_STATES];
    bool clutch[hwdds_MAX_CLUTCHES];
};

hw_live_config hw_live_default_config(void)
{
    hw_live_config c = {.domain = -1, .rate_hz = 100.0};
    return c;
}

#define SEQ(field, buf, n) ((field)._buffer = (buf), (field)._length = (uint32_t)(n), \
                            (field)._maximum = (uint32_t)(sizeof(buf) / sizeof((buf)[0])), \
                            (field)._release = false)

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
    int st = hwdds_node_open(&l->nd, c->domain, err, n);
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
    if (l->w_live < 0 || l->w_summary < 0) {
        st = hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create the live writers: %s",
                       dds_strretcode(l->w_live < 0 ? l->w_live : l->w_summary));
        hwdds_node_close(&l->nd);
        free(l);
        return st;
    }
    memcpy(l->msg.run_id, l->run_id, sizeof l->msg.run_id);
    *out = l;
    return 0;
}

const char *hw_live_run_id(const hw_live *l) { return l->run_id; }
long hw_live_published(const hw_live *l) { return l->published; }
long hw_live_failed(const hw_live *l) { return l->failed; }

static int matched(dds_entity_t w)
{
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(w, &st) == 0 && st.current_count > 0;
}

int hw_live_wait_reader(hw_live *l)
{
    const double end = hwdds_now() + l->cfg.wait_s;
    while (!matched(l->w_live)) {
        if (hwdds_now() >= end)
            return 0;
        dds_sleepfor(DDS_MSECS(10));
    }
    return 1;
}

void hw_live_publish(hw_live *l, const hw_walker *w, const hw_walk_sample *s, const double *y)
{
    const hw_walker_model *m = w->m;
    hwdds_LiveState *g = &l->msg;
    g->seq = l->published + l->failed;
    g->t = s->t;
    g->duration = m->duration;
    g->distance = w->nrec > 0 ? s->q[0] - w->rec[0].q[0] : 0.0;
    memcpy(l->q, s->q, (size_t)w->nq * sizeof(double));
    memcpy(l->qd, s->qd, (size_t)w->nq * sizeof(double));
    memcpy(l->act, s->act, (size_t)w->nm * sizeof(double));
    memcpy(l->force, s->force, (size_t)w->nm * sizeof(double));
    for (int i = 0; i < w->nm; i++)
        l->lce[i] = y[w->off_l + i];
    SEQ(g->q, l->q, w->nq);
    SEQ(g->qd, l->qd, w->nq);
    SEQ(g->act, l->act, w->nm);
    SEQ(g->lce, l->lce, w->nm);
    SEQ(g->force, l->force, w->nm);
    for (int k = 0; k < 2; k++) {
        g->grf_x[k] = s->grf[k][0];
        g->grf_y[k] = s->grf[k][1];
        g->cop[k] = s->cop[k];
    }
    const int nl = m->ctrl.nlegs, nmach = m->ctrl.nmachines;
    for (int i = 0; i < nmach; i++)
        for (int k = 0; k < nl; k++)
            l->states[i * nl + k] = (int16_t)w->cd.state[i][k];
    SEQ(g->states, l->states, nmach * nl);
    g->nlegs = (int16_t)nl;
    for (int i = 0; i < m->secs.n; i++)
        l->clutch[i] = w->sec[i].engaged != 0;
    SEQ(g->clutch, l->clutch, m->secs.n);
    g->metab = s->metab;
    if (dds_write(l->w_live, g) == 0)
        l->published++;
    else
        l->failed++;
}

static void observe(void *ctx, const hw_walker *w, const hw_walk_sample *s, const double *y)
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
    w->observer = observe;
    w->observer_ctx = l;
}

int hw_live_publish_summary(hw_live *l, const hw_walker *w, const hw_gait_summary *g, char *err,
                            size_t n)
{
    hwdds_RunSummary s;
    memset(&s, 0, sizeof s);
    memcpy(s.run_id, l->run_id, sizeof s.run_id);
    snprintf(s.model, sizeof s.model, "%s", l->model);
    snprintf(s.outcome, sizeof s.outcome, "%s", hw_walk_outcome_name(w->outcome));
    s.t_end = w->t_end;
    s.distance = g->distance;
    s.speed = g->speed;
    s.steps = g->steps;
    s.r_angle = g->R_angle_mean;
    s.r_moment = g->R_moment_mean;
    s.cot_metab = g->cot_metab;
    s.wall = w->wall;
    dds_return_t rc = dds_write(l->w_summary, &s);
    if (rc != 0)
        return hw_errorf(err, n, HW_ERR_IO, "DDS: cannot publish the run summary: %s",
                         dds_strretcode(rc));
    return 0;
}

void hw_live_close(hw_live *l)
{
    if (!l)
        return;
    if (matched(l->w_summary))
        (void)dds_wait_for_acks(l->w_summary, DDS_SECS(2));
    if (l->cfg.linger_s > 0.0)
        dds_sleepfor((dds_duration_t)(l->cfg.linger_s * 1e9));
    hwdds_node_close(&l->nd);
    free(l);
}
