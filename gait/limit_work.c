/* hillwalk — the soft joint limits' work per stride from a run's record (gait/gait.h
 * hw_gait_limit_work) and the analysed strides' times (hw_gait_strides). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"

int hw_gait_strides(const hw_walker *w, const hw_gait_summary *g, double *t0, double *t1, int max)
{
    const hw_walker_model *m = w->m;
    if (g->strides_used < 1 || m->ctrl.nmachines < 1)
        return 0;
    int leg = m->ctrl.nlegs > 1 ? 1 : 0;
    int stance = hw_ctrl_state_index(&m->ctrl, 0, "stance"), ds = hw_ctrl_state_index(&m->ctrl, 0, "ds"),
        swing = hw_ctrl_state_index(&m->ctrl, 0, "swing");
    int cap = 64, nhs = 0;
    double *hs = malloc(sizeof *hs * (size_t)cap);
    if (!hs)
        return HW_ERR_NOMEM;
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *r = &w->cd.log[i];
        if (r->machine != 0 || r->to != stance || r->from != swing || r->leg != leg)
            continue;
        if (nhs == cap) {
            double *p = realloc(hs, sizeof *hs * (size_t)(cap *= 2));
            if (!p) {
                free(hs);
                return HW_ERR_NOMEM;
            }
            hs = p;
        }
        hs[nhs++] = r->t;
    }
    /* the last block of well-formed strides (stance→ds→swing→stance), as gait.c */
    int e = nhs - 2;
    if (w->outcome != HW_WALKER_COMPLETED)
        e--;
    int used = 0;
    for (; e >= 0 && used < g->strides_used && used < max; e--) {
        int seq[8], ns = 0;
        for (int i = 0; i < w->cd.nlog; i++) {
            const hw_ctrl_record *r = &w->cd.log[i];
            if (r->machine == 0 && r->leg == leg && r->t > hs[e] && r->t <= hs[e + 1] && ns < 8)
                seq[ns++] = r->to;
        }
        if (!(ns == 3 && seq[0] == ds && seq[1] == swing && seq[2] == stance))
            break;
        t0[used] = hs[e];
        t1[used] = hs[e + 1];
        used++;
    }
    free(hs);
    return used;
}

/* Adds the positive and negative parts of the integral of the linear interpolant from pa (at the
 * start) to pb over dt. */
static void split(double pa, double pb, double dt, double *pos, double *neg)
{
    if (pa >= 0.0 && pb >= 0.0)
        *pos += 0.5 * (pa + pb) * dt;
    else if (pa <= 0.0 && pb <= 0.0)
        *neg += 0.5 * (pa + pb) * dt;
    else { /* one sign change inside: the interpolant's zero at f·dt */
        const double f = pa / (pa - pb);
        const double a = 0.5 * pa * f * dt, b = 0.5 * pb * (1.0 - f) * dt;
        *(pa > 0.0 ? pos : neg) += a;
        *(pb > 0.0 ? pos : neg) += b;
    }
}

int hw_gait_limit_work(const hw_walker *w, const hw_gait_summary *g, hw_limit_work *lw)
{
    const hw_walker_model *m = w->m;
    memset(lw, 0, sizeof *lw);
    for (int i = 0; i < m->secs.ns; i++) {
        if (m->secs.spring[i].kind != HW_SPRING_LIMIT)
            continue;
        for (int l = 0; l < m->ctrl.nlegs && l < 2; l++) {
            static const char *const jn[3] = {"hip", "knee", "ankle"};
            for (int j = 0; j < 3; j++) {
                char name[HW_NAME_MAX + 8];
                snprintf(name, sizeof name, "%s_%s", jn[j], m->ctrl.leg[l].name);
                if (hw_skeleton_q_index(&m->skel, name) == m->secs.spring[i].body + 2)
                    lw->have[l][j] = 1;
            }
        }
    }
    if (w->nrec < 2)
        return 0;
    double t0[16], t1[16];
    int ns = g ? hw_gait_strides(w, g, t0, t1, 16) : 0;
    if (ns < 0)
        return ns;
    double a = w->rec[0].t, b = w->rec[w->nrec - 1].t;
    if (ns > 0) {
        a = t0[ns - 1], b = t1[0]; /* the block runs backwards from the last stride */
        for (int k = 0; k < ns; k++)
            a = fmin(a, t0[k]), b = fmax(b, t1[k]);
    }
    lw->strides = ns;
    lw->t0 = a, lw->t1 = b;
    double pl0[2][3], pn0[2][3], pl1[2][3], pn1[2][3];
    hw_walker_limit_power(w, &w->rec[0], pl0, pn0);
    double netp[2][3] = {{0}}, netn[2][3] = {{0}};
    for (int i = 1; i < w->nrec; i++) {
        hw_walker_limit_power(w, &w->rec[i], pl1, pn1);
        const double ta = w->rec[i - 1].t, tb = w->rec[i].t;
        const double lo = fmax(ta, a), hi = fmin(tb, b);
        if (hi > lo && tb > ta) {
            const double fa = (lo - ta) / (tb - ta), fb = (hi - ta) / (tb - ta);
            for (int l = 0; l < 2; l++)
                for (int j = 0; j < 3; j++) {
                    const double la = pl0[l][j] + fa * (pl1[l][j] - pl0[l][j]),
                                 lb = pl0[l][j] + fb * (pl1[l][j] - pl0[l][j]);
                    const double na = pn0[l][j] + fa * (pn1[l][j] - pn0[l][j]),
                                 nb = pn0[l][j] + fb * (pn1[l][j] - pn0[l][j]);
                    split(la, lb, hi - lo, &lw->pos[l][j], &lw->neg[l][j]);
                    split(na, nb, hi - lo, &netp[l][j], &netn[l][j]);
                }
        }
        memcpy(pl0, pl1, sizeof pl0);
        memcpy(pn0, pn1, sizeof pn0);
        if (tb >= b)
            break;
    }
    const double d = ns > 0 ? (double)ns : 1.0;
    for (int l = 0; l < 2; l++)
        for (int j = 0; j < 3; j++) {
            lw->pos[l][j] /= d, lw->neg[l][j] /= d;
            lw->net[l][j] = (netp[l][j] + netn[l][j]) / d;
            lw->absorbed -= lw->neg[l][j];
            if (lw->have[l][j] && -lw->neg[l][j] > lw->absorbed_max)
                lw->absorbed_max = -lw->neg[l][j];
        }
    return 0;
}
