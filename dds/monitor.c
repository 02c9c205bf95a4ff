/* hillwalk dds/ — the monitor (dds/monitor.h). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/hw.h"
#include "dds/http.h"
#include "dds/hwdds_internal.h"
#include "dds/monitor.h"

#define MON_MAX_WALKS 32
#define MON_MAX_STUDIES 16
#define MON_TAKE 32
#define MON_FRONT 1024 /* front points kept per study for the page */

typedef struct mon_walk {
    char id[64];
    hwdds_LiveState last;   /* scalars and the states copied (sequences not kept) */
    int16_t states[hwdds_MAX_STATES];
    int nstates;
    double q[hwdds_MAX_Q];
    int nq;
    long samples;
    int have_summary;
    hwdds_RunSummary sum;
    double seen;            /* wall s of the last message */
} mon_walk;

typedef struct mon_study {
    char id[64];
    long generation;
    long long evals, failures;
    long walkers;
    double elapsed, hv, best_r, best_cot, evals_per_s;
    int npoints;
    long samples;
    double seen;
    double front[MON_FRONT][2]; /* (R, COT) */
} mon_study;

typedef struct mon {
    const hw_monitor_config *cfg;
    FILE *csv;
    double t0;
    mon_walk walk[MON_MAX_WALKS];
    int nwalk;
    mon_study study[MON_MAX_STUDIES];
    int nstudy;
    int summaries;
    int changed; /* since the last JSON snapshot */
    dds_entity_t w_ros;                   /* ros2: the JointState writer, else 0 */
    char qname[hwdds_MAX_Q][16];          /* q0, q1, ...: names of another model's joints */
    char *qname_ptr[hwdds_MAX_Q];
    long ros2_written, ros2_failed;
} mon;

static mon_walk *find_walk(mon *m, const char *id)
{
    for (int i = 0; i < m->nwalk; i++)
        if (strcmp(m->walk[i].id, id) == 0)
            return &m->walk[i];
    /* a full table recycles the entry seen longest ago */
    int k = m->nwalk < MON_MAX_WALKS ? m->nwalk++ : 0;
    for (int i = 0; m->nwalk == MON_MAX_WALKS && i < MON_MAX_WALKS; i++)
        if (m->walk[i].seen < m->walk[k].seen)
            k = i;
    memset(&m->walk[k], 0, sizeof m->walk[k]);
    snprintf(m->walk[k].id, sizeof m->walk[k].id, "%s", id);
    return &m->walk[k];
}

static mon_study *find_study(mon *m, const char *id)
{
    for (int i = 0; i < m->nstudy; i++)
        if (strcmp(m->study[i].id, id) == 0)
            return &m->study[i];
    int k = m->nstudy < MON_MAX_STUDIES ? m->nstudy++ : 0;
    for (int i = 0; m->nstudy == MON_MAX_STUDIES && i < MON_MAX_STUDIES; i++)
        if (m->study[i].seen < m->study[k].seen)
            k = i;
    memset(&m->study[k], 0, sizeof m->study[k]);
    snprintf(m->study[k].id, sizeof m->study[k].id, "%s", id);
    return &m->study[k];
}

/* "s0/s1/..." of a walk's machine states into buf. */
static void states_text(const int16_t *st, int n, char *buf, size_t bn)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < n && k + 8 < bn; i++)
        k += (size_t)snprintf(buf + k, bn - k, "%s%d", i ? "/" : "", st[i]);
}

static double walk_speed(const hwdds_LiveState *s) { return s->t > 0 ? s->distance / s->t : 0.0; }

static void csv_header(FILE *f)
{
    fprintf(f, "kind,id,wall_s,t,distance,speed,states,metab,outcome,generation,evaluations,"
               "walkers,best_r,best_cot,hypervolume\n");
}

static void on_live(mon *m, const hwdds_LiveState *s, double now)
{
    mon_walk *w = find_walk(m, s->run_id);
    const int first = w->samples == 0;
    w->last = *s;
    w->nstates = (int)(s->states._length < hwdds_MAX_STATES ? s->states._length : hwdds_MAX_STATES);
    memcpy(w->states, s->states._buffer, (size_t)w->nstates * sizeof w->states[0]);
    w->nq = (int)(s->q._length < hwdds_MAX_Q ? s->q._length : hwdds_MAX_Q);
    memcpy(w->q, s->q._buffer, (size_t)w->nq * sizeof w->q[0]);
    m->changed = 1;
    memset(&w->last.q, 0, sizeof w->last.q); /* the loaned buffers are not kept */
    memset(&w->last.qd, 0, sizeof w->last.qd);
    memset(&w->last.act, 0, sizeof w->last.act);
    memset(&w->last.lce, 0, sizeof w->last.lce);
    memset(&w->last.force, 0, sizeof w->last.force);
    memset(&w->last.states, 0, sizeof w->last.states);
    memset(&w->last.clutch, 0, sizeof w->last.clutch);
    w->samples++;
    w->seen = now;
    char st[128];
    states_text(w->states, w->nstates, st, sizeof st);
    if (m->csv)
        fprintf(m->csv, "live,%s,%.3f,%.4f,%.4f,%.4f,%s,%.3f,,,,,,,\n", s->run_id, now - m->t0,
                s->t, s->distance, walk_speed(s), st, s->metab);
    if (first && !m->cfg->view)
        fprintf(m->cfg->out, "walk %s: live at t = %.3f s (states %s)\n", s->run_id, s->t, st);
    if (m->w_ros > 0) {
        const int nj = (int)s->q._length - 3;
        const int named = m->cfg->joint_names && m->cfg->njoint == nj;
        char *const *names = named ? (char *const *)(uintptr_t)m->cfg->joint_names : m->qname_ptr + 3;
        if (hwdds_ros2_write(m->w_ros, s, names, nj) == 0)
            m->ros2_written++;
        else
            m->ros2_failed++;
    }
}

static void on_summary(mon *m, const hwdds_RunSummary *s, double now)
{
    mon_walk *w = find_walk(m, s->run_id);
    w->have_summary = 1;
    w->sum = *s;
    m->changed = 1;
    w->seen = now;
    m->summaries++;
    if (m->csv)
        fprintf(m->csv, "summary,%s,%.3f,%.4f,%.4f,%.4f,,,%s,,,,%.4f,%.4f,\n", s->run_id,
                now - m->t0, s->t_end, s->distance, s->speed, s->outcome, s->r_angle, s->cot_metab);
    if (!m->cfg->view)
        fprintf(m->cfg->out,
                "summary %s: %s at t = %.3f s, distance %.3f m, speed %.3f m/s, steps %d, R angles "
                "%.3f, COT %.3f (%s)\n",
                s->run_id, s->outcome, s->t_end, s->distance, s->speed, (int)s->steps, s->r_angle,
                s->cot_metab, s->model);
}

static void on_progress(mon *m, const hwdds_StudyProgress *s, double now)
{
    mon_study *st = find_study(m, s->study_id);
    if (st->samples > 0 && s->elapsed > st->elapsed)
        st->evals_per_s = (double)(s->evaluations - st->evals) / (s->elapsed - st->elapsed);
    else
        st->evals_per_s = s->elapsed > 0 ? (double)s->evaluations / s->elapsed : 0.0;
    st->generation = s->generation;
    st->evals = s->evaluations;
    st->failures = s->failures;
    st->walkers = s->walkers;
    st->elapsed = s->elapsed;
    st->hv = s->hypervolume;
    st->best_r = s->best_r;
    st->best_cot = s->best_cot;
    st->npoints = (int)(s->front._length < MON_FRONT ? s->front._length : MON_FRONT);
    for (int i = 0; i < st->npoints; i++) {
        st->front[i][0] = s->front._buffer[i].r;
        st->front[i][1] = s->front._buffer[i].cot;
    }
    m->changed = 1;
    st->samples++;
    st->seen = now;
    if (m->csv)
        fprintf(m->csv, "progress,%s,%.3f,,,,,,,%ld,%lld,%ld,%.6g,%.6g,%.6g\n", s->study_id,
                now - m->t0, (long)s->generation, (long long)s->evaluations, (long)s->walkers,
                s->best_r, s->best_cot, s->hypervolume);
    if (!m->cfg->view)
        fprintf(m->cfg->out,
                "study %s: generation %ld, %lld evaluations (%.1f/s), %ld walkers, front %d, best R "
                "%.4g, best COT %.4g, HV %.4g\n",
                s->study_id, (long)s->generation, (long long)s->evaluations, st->evals_per_s,
                (long)s->walkers, st->npoints, s->best_r, s->best_cot, s->hypervolume);
}

static void draw(const mon *m, double now)
{
    FILE *f = m->cfg->out;
    fprintf(f, "\033[H\033[2J");
    fprintf(f, "hillwalk monitor — domain %d, %.0f s  (Ctrl-C to quit)\n\n", m->cfg->domain,
            now - m->t0);
    fprintf(f, "%-28s %9s %9s %8s %9s  %s\n", "walk", "t (s)", "dist (m)", "v (m/s)", "E (J)",
            "states / result");
    for (int i = 0; i < m->nwalk; i++) {
        const mon_walk *w = &m->walk[i];
        char st[128];
        states_text(w->states, w->nstates, st, sizeof st);
        if (w->have_summary)
            fprintf(f, "%-28.28s %9.3f %9.3f %8.3f %9s  %s, R %.3f, COT %.3f\n", w->id,
                    w->sum.t_end, w->sum.distance, w->sum.speed, "", w->sum.outcome,
                    w->sum.r_angle, w->sum.cot_metab);
        else
            fprintf(f, "%-28.28s %9.3f %9.3f %8.3f %9.1f  %s\n", w->id, w->last.t,
                    w->last.distance, walk_speed(&w->last), w->last.metab, st);
    }
    fprintf(f, "\n%-28s %6s %10s %8s %7s %9s %9s %9s\n", "study", "gen", "evals", "evals/s",
            "walkers", "best R", "best COT", "HV");
    for (int i = 0; i < m->nstudy; i++) {
        const mon_study *s = &m->study[i];
        fprintf(f, "%-28.28s %6ld %10lld %8.1f %7ld %9.4g %9.4g %9.4g\n", s->id, s->generation,
                s->evals, s->evals_per_s, s->walkers, s->best_r, s->best_cot, s->hv);
    }
    fflush(f);
}

/* ---- the JSON snapshot of the page ---------------------------------------------------------- */

typedef struct jbuf {
    char *p;
    size_t len, cap;
    int bad;
} jbuf;

static void jput(jbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void jput(jbuf *b, const char *fmt, ...)
{
    for (int tries = 0; tries < 2 && !b->bad; tries++) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->p ? b->p + b->len : NULL, b->p ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->bad = 1;
            return;
        }
        if (b->p && b->len + (size_t)k < b->cap) {
            b->len += (size_t)k;
            return;
        }
        size_t cap = b->cap ? b->cap : 4096;
        while (cap <= b->len + (size_t)k)
            cap *= 2;
        char *np = realloc(b->p, cap);
        if (!np) {
            b->bad = 1;
            return;
        }
        b->p = np;
        b->cap = cap;
    }
}

/* A number, or null when not finite (JSON has no NaN). */
static void jnum(jbuf *b, const char *sep, double v)
{
    if (isfinite(v))
        jput(b, "%s%.17g", sep, v);
    else
        jput(b, "%snull", sep);
}

/* A JSON string of an id or name (quotes, backslashes and control characters escaped). */
static void jstr(jbuf *b, const char *s)
{
    jput(b, "\"");
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            jput(b, "\\%c", c);
        else if (c < 0x20)
            jput(b, "\\u%04x", c);
        else
            jput(b, "%c", c);
    }
    jput(b, "\"");
}

static void publish_json(const mon *m, hw_http *h, double now)
{
    jbuf b = {0};
    jput(&b, "{\"domain\":%d,\"wall\":%.3f,\"walks\":[", m->cfg->domain, now - m->t0);
    for (int i = 0; i < m->nwalk; i++) {
        const mon_walk *w = &m->walk[i];
        jput(&b, "%s{\"id\":", i ? "," : "");
        jstr(&b, w->id);
        jnum(&b, ",\"t\":", w->have_summary ? w->sum.t_end : w->last.t);
        jnum(&b, ",\"distance\":", w->have_summary ? w->sum.distance : w->last.distance);
        jnum(&b, ",\"speed\":", w->have_summary ? w->sum.speed : walk_speed(&w->last));
        jnum(&b, ",\"metab\":", w->last.metab);
        jput(&b, ",\"samples\":%ld,\"q\":[", w->samples);
        for (int k = 0; k < w->nq; k++)
            jnum(&b, k ? "," : "", w->q[k]);
        jput(&b, "],\"states\":[");
        for (int k = 0; k < w->nstates; k++)
            jput(&b, "%s%d", k ? "," : "", w->states[k]);
        jput(&b, "],\"outcome\":");
        if (w->have_summary) {
            jstr(&b, w->sum.outcome);
            jnum(&b, ",\"r_angle\":", w->sum.r_angle);
            jnum(&b, ",\"cot_metab\":", w->sum.cot_metab);
        } else
            jput(&b, "null");
        jput(&b, "}");
    }
    jput(&b, "],\"studies\":[");
    for (int i = 0; i < m->nstudy; i++) {
        const mon_study *s = &m->study[i];
        jput(&b, "%s{\"id\":", i ? "," : "");
        jstr(&b, s->id);
        jput(&b, ",\"generation\":%ld,\"evaluations\":%lld,\"failures\":%lld,\"walkers\":%ld",
             s->generation, s->evals, s->failures, s->walkers);
        jnum(&b, ",\"evals_per_s\":", s->evals_per_s);
        jnum(&b, ",\"hypervolume\":", s->hv);
        jnum(&b, ",\"best_r\":", s->best_r);
        jnum(&b, ",\"best_cot\":", s->best_cot);
        jput(&b, ",\"front\":[");
        for (int k = 0; k < s->npoints; k++) {
            jput(&b, "%s[", k ? "," : "");
            jnum(&b, "", s->front[k][0]);
            jnum(&b, ",", s->front[k][1]);
            jput(&b, "]");
        }
        jput(&b, "]}");
    }
    jput(&b, "]}\n");
    if (!b.bad)
        hw_http_set_json(h, b.p, b.len);
    free(b.p);
}

/* Take what a reader holds and hand each valid sample to fn. */
#define DRAIN(reader, type, fn)                                                                   \
    do {                                                                                          \
        void *buf[MON_TAKE] = {NULL};                                                             \
        dds_sample_info_t info[MON_TAKE];                                                         \
        int k;                                                                                    \
        while ((k = dds_take((reader), buf, info, MON_TAKE, MON_TAKE)) > 0) {                     \
            for (int i_ = 0; i_ < k; i_++)                                                        \
                if (info[i_].valid_data)                                                          \
                    fn(m, (const type *)buf[i_], hwdds_now());                                   \
            dds_return_loan((reader), buf, k);                                                    \
            if (k < MON_TAKE)                                                                     \
                break;                                                                            \
        }                                                                                         \
    } while (0)

int hw_monitor_run(const hw_monitor_config *c, char *err, size_t n)
{
    mon *m = calloc(1, sizeof *m); /* the tables hold whole samples: off the stack */
    if (!m)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    m->cfg = c;
    if (c->csv) {
        m->csv = fopen(c->csv, "w");
        if (!m->csv) {
            free(m);
            return hw_errorf(err, n, HW_ERR_IO, "--csv: cannot write '%s': %s", c->csv,
                             strerror(errno));
        }
        csv_header(m->csv);
    }
    /* SIGINT/SIGTERM blocked before DDS starts its threads (they inherit the mask), then polled */
    sigset_t stop, old;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop, &old);
    hwdds_node nd;
    memset(&nd, 0, sizeof nd);
    hw_http *http = NULL;
    int st = c->http_port > 0 ? hw_http_start(&http, c->http_port, err, n) : 0;
    if (st == 0)
        st = hwdds_node_open(&nd, c->domain, 0, err, n);
    dds_entity_t r_live = 0, r_sum = 0, r_prog = 0;
    if (st == 0) {
        /* the writer keeps only its latest sample; the reader keeps a few hundred per run so that
         * --csv records what arrived between two polls */
        dds_qos_t *q = hwdds_qos(HWDDS_LIVE);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 256);
        r_live = dds_create_reader(nd.pp, nd.live, q, NULL);
        dds_delete_qos(q);
        q = hwdds_qos(HWDDS_LATEST);
        r_sum = dds_create_reader(nd.pp, nd.summary, q, NULL);
        r_prog = dds_create_reader(nd.pp, nd.progress, q, NULL);
        dds_delete_qos(q);
        if (r_live < 0 || r_sum < 0 || r_prog < 0)
            st = hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create the monitor's readers");
    }
    if (st == 0 && c->ros2) {
        for (int i = 0; i < hwdds_MAX_Q; i++) {
            snprintf(m->qname[i], sizeof m->qname[i], "q%d", i);
            m->qname_ptr[i] = m->qname[i];
        }
        if ((m->w_ros = hwdds_ros2_writer(nd.pp, err, n)) < 0)
            st = HW_ERR_IO;
    }
    if (st == 0) {
        m->t0 = hwdds_now();
        if (!c->view) {
            fprintf(c->out, "monitor: listening on domain %d\n", c->domain);
            if (http)
                fprintf(c->out, "monitor: page on http://127.0.0.1:%d/\n", c->http_port);
            if (m->w_ros > 0)
                fprintf(c->out, "monitor: republishing live state as ROS 2 JointState on %s\n",
                        HWDDS_TOPIC_ROS2_JOINTS);
            fflush(c->out);
        }
        double next_draw = m->t0, next_json = m->t0;
        m->changed = 1;
        for (;;) {
            DRAIN(r_live, hwdds_LiveState, on_live);
            DRAIN(r_sum, hwdds_RunSummary, on_summary);
            DRAIN(r_prog, hwdds_StudyProgress, on_progress);
            const double now = hwdds_now();
            if (c->view && now >= next_draw) {
                draw(m, now);
                next_draw = now + 0.25;
            } else if (!c->view) {
                fflush(c->out);
            }
            if (m->csv)
                fflush(m->csv);
            if (http && (m->changed || now >= next_json + 1.0) && now >= next_json) {
                publish_json(m, http, now);
                m->changed = 0;
                next_json = now + 0.1;
            }
            if (c->summaries > 0 && m->summaries >= c->summaries) {
                /* a run writes its last live samples before its summary, but on another topic:
                 * those that reached their reader after this pass's live drain are taken now */
                DRAIN(r_live, hwdds_LiveState, on_live);
                break;
            }
            if (c->duration > 0 && now - m->t0 >= c->duration)
                break;
            struct timespec poll = {0, 20 * 1000000L};
            if (sigtimedwait(&stop, NULL, &poll) > 0)
                break;
        }
        if (c->view)
            draw(m, hwdds_now());
    }
    hwdds_node_close(&nd);
    hw_http_stop(http);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (m->csv && fclose(m->csv) != 0 && st == 0)
        st = hw_errorf(err, n, HW_ERR_IO, "--csv: write error on '%s'", c->csv);
    if (!c->view)
        fprintf(c->out, "monitor: %d walk(s), %d summary(ies), %d study(ies)\n", m->nwalk,
                m->summaries, m->nstudy);
    if (!c->view && c->ros2)
        fprintf(c->out, "monitor: %ld joint state(s) republished for ROS 2, %ld failed\n",
                m->ros2_written, m->ros2_failed);
    free(m);
    return st;
}
