/* hillwalk dds/ — the study progress publisher (dds/progress.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/hw.h"
#include "dds/hwdds_internal.h"
#include "dds/progress.h"

struct hw_progress {
    hwdds_node nd;
    dds_entity_t w;
    char id[64];
    double t0, linger_s;
};

int hw_progress_open(hw_progress **out, int domain, const char *study_id, double linger_s,
                     char *err, size_t n)
{
    *out = NULL;
    if (!study_id || !study_id[0] || strlen(study_id) > 63)
        return hw_errorf(err, n, HW_ERR_INVALID, "study id '%s': expected 1 to 63 characters",
                         study_id ? study_id : "");
    if (!(linger_s >= 0.0 && linger_s <= 3600.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "linger %g s: expected 0 to 3600", linger_s);
    hw_progress *pg = calloc(1, sizeof *pg);
    if (!pg)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    snprintf(pg->id, sizeof pg->id, "%s", study_id);
    pg->linger_s = linger_s;
    int st = hwdds_node_open(&pg->nd, domain, 0, err, n);
    if (st != 0) {
        free(pg);
        return st;
    }
    dds_qos_t *q = hwdds_qos(HWDDS_LATEST);
    pg->w = dds_create_writer(pg->nd.pp, pg->nd.progress, q, NULL);
    dds_delete_qos(q);
    if (pg->w < 0) {
        st = hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create the progress writer: %s",
                       dds_strretcode(pg->w));
        hwdds_node_close(&pg->nd);
        free(pg);
        return st;
    }
    pg->t0 = hwdds_now();
    *out = pg;
    return 0;
}

int hw_progress_publish(hw_progress *pg, const hw_nsga2_progress *p, int walkers, double r_sign,
                        char *err, size_t n)
{
    hw_progress_map m = {0, 0.0, r_sign, p->pop->nobj > 1 ? 1 : -1, NULL, NULL};
    return hw_progress_publish_map(pg, p, walkers, &m, err, n);
}

int hw_progress_publish_map(hw_progress *pg, const hw_nsga2_progress *p, int walkers,
                            const hw_progress_map *m, char *err, size_t n)
{
    const hw_nsga2_pop *pop = p->pop;
    hwdds_StudyProgress s;
    memset(&s, 0, sizeof s);
    memcpy(s.study_id, pg->id, sizeof s.study_id);
    s.generation = p->generation;
    s.evaluations = p->evals;
    s.failures = p->failures;
    s.walkers = walkers;
    s.elapsed = hwdds_now() - pg->t0;
    s.hypervolume = p->hv;
    s.best_r = NAN;
    s.best_cot = NAN;
    hwdds_FrontPoint *pts = calloc((size_t)(pop->n > 0 ? pop->n : 1), sizeof *pts);
    if (!pts)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    int np = 0, best = -1;
    for (int i = 0; i < pop->n; i++) {
        if (pop->rank[i] != 1 || pop->cv[i] > 0.0)
            continue;
        const double *f = pop->f + (size_t)i * (size_t)pop->nobj;
        pts[np].r = m->r_obj >= 0 && m->r_obj < pop->nobj ? m->r_offset + m->r_scale * f[m->r_obj]
                                                           : (double)NAN;
        pts[np].cot = m->cot_obj >= 0 && m->cot_obj < pop->nobj ? f[m->cot_obj] : (double)NAN;
        if (best < 0 || pts[np].r > s.best_r) {
            best = i;
            s.best_r = pts[np].r;
            s.best_cot = pts[np].cot;
        }
        np++;
    }
    s.front._buffer = pts;
    s.front._length = s.front._maximum = (uint32_t)np;
    double *bx = NULL;
    if (best >= 0) {
        s.best._buffer = pop->x + (size_t)best * (size_t)pop->nvar;
        s.best._length = s.best._maximum = (uint32_t)pop->nvar;
        if (m->x_map && (bx = malloc(sizeof *bx * (size_t)pop->nvar)) != NULL) {
            m->x_map(m->x_ctx, s.best._buffer, bx);
            s.best._buffer = bx;
        }
    }
    dds_return_t rc = dds_write(pg->w, &s);
    free(bx);
    free(pts);
    if (rc != 0)
        return hw_errorf(err, n, HW_ERR_IO, "DDS: cannot publish the progress: %s",
                         dds_strretcode(rc));
    return 0;
}

void hw_progress_close(hw_progress *pg)
{
    if (!pg)
        return;
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(pg->w, &st) == 0 && st.current_count > 0)
        (void)dds_wait_for_acks(pg->w, DDS_SECS(2));
    if (pg->linger_s > 0.0)
        dds_sleepfor((dds_duration_t)(pg->linger_s * 1e9));
    hwdds_node_close(&pg->nd);
    free(pg);
}
