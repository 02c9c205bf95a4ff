/* hillwalk — gait measures of a finished walker run (see gait/gait.h).
 *
 * Gait cycle: right (second leg) touch-down to the next right touch-down (the controller's logged
 * swing→stance transitions), resampled to 101 points by linear interpolation of the recorded series
 * (output_dt, 1 ms by default).  The last ≤ 10 complete strides are averaged (mean ± SD).  R is the
 * Pearson correlation of the mean model curve with the reference curve (Tables 3.3–3.4).  COT:
 * metabolic energy (Eq. 3.13, net: no basal term) and positive CE work over the analysed strides,
 * divided by m·g·distance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"

#define MAX_STRIDES 1024

static double pearson(const double *a, const double *b, int n)
{
    double ma = 0, mb = 0;
    for (int i = 0; i < n; i++) {
        ma += a[i];
        mb += b[i];
    }
    ma /= n;
    mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; i++) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return (saa > 0 && sbb > 0) ? sab / sqrt(saa * sbb) : (double)NAN;
}

/* Linear interpolation of a recorded quantity at time t. */
typedef double (*getter)(const hw_walker_sample *s, int leg, int k);

static double sample_at(const hw_walker *w, double t, getter g, int leg, int k)
{
    double dt = w->m->output_dt;
    double u = (t - w->rec[0].t) / dt;
    int i = (int)floor(u);
    if (i < 0)
        return g(&w->rec[0], leg, k);
    if (i >= w->nrec - 1)
        return g(&w->rec[w->nrec - 1], leg, k);
    double f = u - i;
    return (1 - f) * g(&w->rec[i], leg, k) + f * g(&w->rec[i + 1], leg, k);
}

static double get_angle(const hw_walker_sample *s, int leg, int k) { return s->angle[leg][k] / HW_DEG; }
static double get_moment(const hw_walker_sample *s, int leg, int k) { return s->moment[leg][k]; }
static double get_grf(const hw_walker_sample *s, int leg, int k) { return s->grf[leg][k]; }
static double get_x(const hw_walker_sample *s, int leg, int k)
{
    (void)leg;
    (void)k;
    return s->q[0];
}
static double get_metab(const hw_walker_sample *s, int leg, int k)
{
    (void)leg;
    (void)k;
    return s->metab;
}
static double get_work(const hw_walker_sample *s, int leg, int k)
{
    (void)leg;
    (void)k;
    return s->work_pos;
}

int hw_gait_summarise(const hw_walker *w, const char *ref_csv, hw_gait_summary *g, char *err,
                      size_t n)
{
    /* the reference's errors come after the summary's own (as when the file was read last) */
    hw_refdata *ref = NULL;
    int lst = 0;
    if (ref_csv) {
        ref = malloc(sizeof *ref);
        if (!ref)
            lst = hw_errorf(err, n, HW_ERR_NOMEM, "summary: out of memory");
        else if ((lst = hw_refdata_load(ref, ref_csv, err, n)) != 0) {
            free(ref);
            ref = NULL;
        }
    }
    int st = hw_gait_summarise_ref(w, ref, g, err, n);
    free(ref);
    return st != 0 ? st : lst;
}

void hw_gait_grf_humps(const double fy[HW_GAIT_POINTS], double *impact, double *peak1, double *valley,
                       double *peak2)
{
    /* vertical GRF double hump: peaks in 8–30 % and 30–62 % (after the touch-down impact, which
     * is reported on its own from 0–8 %), valley between */
    int i1 = 8, i2 = 30;
    *impact = 0.0;
    for (int p = 0; p < 8; p++)
        if (fy[p] > *impact)
            *impact = fy[p];
    for (int p = 8; p <= 30; p++)
        if (fy[p] > fy[i1])
            i1 = p;
    for (int p = 30; p <= 62; p++)
        if (fy[p] > fy[i2])
            i2 = p;
    *peak1 = fy[i1];
    *peak2 = fy[i2];
    *valley = *peak1;
    for (int p = i1; p <= i2; p++)
        if (fy[p] < *valley)
            *valley = fy[p];
}

int hw_gait_summarise_ref(const hw_walker *w, const hw_refdata *ref, hw_gait_summary *g,
                          char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    memset(g, 0, sizeof *g);
    g->outcome = w->outcome;
    g->time = w->t_end;
    for (int k = 0; k < 3; k++)
        g->R_angle[k] = g->R_moment[k] = NAN;
    g->R_angle_mean = g->R_moment_mean = NAN;
    g->speed = g->step_length = g->stride_time = g->cadence = NAN;
    g->grf_peak1 = g->grf_peak2 = g->grf_valley = g->grf_impact = NAN;
    g->cot_metab = g->cot_mech = NAN;
    if (w->nrec < 2)
        return hw_errorf(err, n, HW_ERR_INVALID, "run recorded fewer than 2 samples");
    const hw_walker_sample *last = &w->rec[w->nrec - 1];
    g->distance = last->q[0] - w->rec[0].q[0];
    g->e_metab = last->metab;
    g->w_pos = last->work_pos;
    double mg = m->mass * m->skel.gravity;
    int leg = m->ctrl.nlegs > 1 ? 1 : 0;
    int stance = m->ctrl.nmachines ? hw_ctrl_state_index(&m->ctrl, 0, "stance") : -1;
    int ds = m->ctrl.nmachines ? hw_ctrl_state_index(&m->ctrl, 0, "ds") : -1;
    int swing = m->ctrl.nmachines ? hw_ctrl_state_index(&m->ctrl, 0, "swing") : -1;
    double *hs = malloc(sizeof(double) * (MAX_STRIDES + 1));
    if (!hs)
        return hw_errorf(err, n, HW_ERR_NOMEM, "summary: out of memory");
    int nhs = 0;
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *r = &w->cd.log[i];
        if (r->machine != 0 || r->to != stance || r->from != swing)
            continue;
        g->steps++;
        if (r->leg == leg && nhs <= MAX_STRIDES)
            hs[nhs++] = r->t;
    }
    g->strides = nhs > 1 ? nhs - 1 : 0;
    /* event sequence per stride: stance→ds, ds→swing, swing→stance.  ok[s] marks a stride with
     * exactly that sequence; only such strides are analysed (a stumble's touch-down/lift-off
     * chatter would otherwise count as several very short "strides"). */
    unsigned char *ok = calloc((size_t)(nhs > 1 ? nhs : 1), 1);
    if (!ok) {
        free(hs);
        return hw_errorf(err, n, HW_ERR_NOMEM, "summary: out of memory");
    }
    for (int s = 0; s + 1 < nhs; s++) {
        int seq[8], ns = 0;
        for (int i = 0; i < w->cd.nlog; i++) {
            const hw_ctrl_record *r = &w->cd.log[i];
            if (r->machine == 0 && r->leg == leg && r->t > hs[s] && r->t <= hs[s + 1] && ns < 8)
                seq[ns++] = r->to;
        }
        if (ns == 3 && seq[0] == ds && seq[1] == swing && seq[2] == stance) {
            g->sequence_ok++;
            ok[s] = 1;
        }
    }
    /* a run that did not complete: its last stride ends in the fall, not in steady walking */
    if (w->outcome != HW_WALKER_COMPLETED && nhs > 1)
        ok[nhs - 2] = 0;
    if (g->time > 0)
        g->speed = g->distance / g->time;
    if (g->distance > 0) {
        g->cot_metab = g->e_metab / (mg * g->distance);
        g->cot_mech = g->w_pos / (mg * g->distance);
    }
    /* analyse the last block of consecutive well-formed strides, at most 10 */
    int e = g->strides - 1;
    while (e >= 0 && !ok[e])
        e--;
    int used = 0;
    while (e - used >= 0 && ok[e - used] && used < 10)
        used++;
    free(ok);
    if (used < 1) {
        free(hs);
        return 0;
    }
    int s0 = e - used + 1;
    g->strides_used = used;
    double t0 = hs[s0], t1 = hs[s0 + used];
    double dist = sample_at(w, t1, get_x, 0, 0) - sample_at(w, t0, get_x, 0, 0);
    g->stride_time = (t1 - t0) / used;
    g->speed = dist / (t1 - t0);
    g->step_length = dist / used / 2.0;
    g->cadence = 120.0 / g->stride_time;
    if (dist > 0) {
        g->cot_metab = (sample_at(w, t1, get_metab, 0, 0) - sample_at(w, t0, get_metab, 0, 0)) / (mg * dist);
        g->cot_mech = (sample_at(w, t1, get_work, 0, 0) - sample_at(w, t0, get_work, 0, 0)) / (mg * dist);
    }
    /* mean ± SD curves of the analysed strides */
    for (int p = 0; p < HW_GAIT_POINTS; p++) {
        double sa[3] = {0}, sa2[3] = {0}, sm[3] = {0}, sm2[3] = {0}, sg[2] = {0}, sg2[2] = {0};
        for (int s = s0; s < s0 + used; s++) {
            double t = hs[s] + (hs[s + 1] - hs[s]) * p / 100.0;
            for (int k = 0; k < 3; k++) {
                double a = sample_at(w, t, get_angle, leg, k);
                double mo = sample_at(w, t, get_moment, leg, k) / m->mass;
                sa[k] += a;
                sa2[k] += a * a;
                sm[k] += mo;
                sm2[k] += mo * mo;
            }
            for (int k = 0; k < 2; k++) {
                double f = sample_at(w, t, get_grf, leg, k) / mg;
                sg[k] += f;
                sg2[k] += f * f;
            }
        }
        for (int k = 0; k < 3; k++) {
            g->angle_mean[k][p] = sa[k] / used;
            g->angle_sd[k][p] = sqrt(fmax(0.0, sa2[k] / used - g->angle_mean[k][p] * g->angle_mean[k][p]));
            g->moment_mean[k][p] = sm[k] / used;
            g->moment_sd[k][p] =
                sqrt(fmax(0.0, sm2[k] / used - g->moment_mean[k][p] * g->moment_mean[k][p]));
        }
        for (int k = 0; k < 2; k++) {
            g->grf_mean[k][p] = sg[k] / used;
            g->grf_sd[k][p] = sqrt(fmax(0.0, sg2[k] / used - g->grf_mean[k][p] * g->grf_mean[k][p]));
        }
    }
    hw_gait_grf_humps(g->grf_mean[1], &g->grf_impact, &g->grf_peak1, &g->grf_valley, &g->grf_peak2);
    free(hs);
    /* reference */
    if (ref) {
        g->have_ref = 1;
        double ra = 0, rm = 0;
        for (int k = 0; k < 3; k++) {
            for (int p = 0; p < HW_GAIT_POINTS; p++) {
                g->ref_angle[k][p] = ref->v[HW_REF_HIP_ANGLE + k][p] / HW_DEG;
                g->ref_moment[k][p] = ref->v[HW_REF_HIP_MOMENT + k][p];
            }
            g->R_angle[k] = pearson(g->angle_mean[k], g->ref_angle[k], HW_GAIT_POINTS);
            g->R_moment[k] = pearson(g->moment_mean[k], g->ref_moment[k], HW_GAIT_POINTS);
            ra += g->R_angle[k];
            rm += g->R_moment[k];
        }
        g->R_angle_mean = ra / 3;
        g->R_moment_mean = rm / 3;
    }
    return 0;
}
