/* hillwalk — the Chapter 3 outputs of a run's unit trace (model/walker.h hw_walker_trace;
 * report/ch3_internal.h hw_ch3_units): every gait-cycle curve is the mean ± SD over the analysed
 * strides of the right leg (heel strike to heel strike, 101 points, the record interpolated
 * linearly in time), as Figs 3-7..3-10.
 *   ch3_cycles.csv        the curves plotted: whole-body energies, each right-leg unit's power at
 *                         each joint (the soft joint limits' too, by their names: knee_r_min_...), the AP reflex components, the AP CE length, the HAT lean
 *   table3_6.csv/.md      per stride of the right leg, mean over the analysed strides, ÷ M g L_leg:
 *                         ET_k-h = Σ over the knee–hip clutches ½(W_hip − W_knee) (Eq. 2.7, + knee
 *                         to hip), ET_a-k = ½(W_ankle side − W_knee) of the ankle–knee clutch (its
 *                         ankle side: −W_knee − ΔE, its energy balance), ActPos / ActNeg = the Hill
 *                         CEs' positive / negative work ∫(−F_CE v_CE)±, ActNet their sum, ElaPos =
 *                         the energy given back by every spring of the leg (series elements,
 *                         clutches, ligament, Achilles: the sum of the decreases of each one's stored
 *                         energy); %REC = Eq. 2.12 from the mean cycles of the whole-body kinetic +
 *                         potential energy and of the elastic energy of both legs
 *   fig3_11_energy.svg    kinetic + potential, elastic and total energy variation ÷ (M g h_CM)
 *                         (h_CM: the standing COM height of the model's body)
 *   fig3_12_unit_power.svg  right-leg unit powers at the ankle, knee and hip with the EMG-on bars
 *                         (Perry 1992, the Chapter 2 model's `emg:` entries)
 *   fig3_13_ap_reflex.svg the right AP's reflex terms (control.h hw_ctrl_term_value of each term
 *                         on AP_r with a muscle sensor, its sensor read from the trace at t − delay,
 *                         its machine state replayed from the event log)
 * Table 3.10 is report/ch3_table10.c's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/ch3_internal.h"
#include "report/clamped_out.h"
#include "report/plot.h"
#include "study/clamped.h"

#define NP HW_GAIT_POINTS
#define MAXS 10

/* Strides and the linear interpolation of a per-sample series at stride percent. */
typedef struct cyc {
    const hw_walker *w;
    int ns;
    double t0[MAXS], t1[MAXS];
} cyc;

double hw_ch3_at_time(const hw_walker *w, const double *x, double t)
{
    int lo = 0, hi = w->nrec - 1;
    if (t <= w->rec[0].t)
        return x[0];
    if (t >= w->rec[hi].t)
        return x[hi];
    lo = hw_walker_rec_index(w, t); /* rec[lo].t <= t < rec[lo + 1].t */
    hi = lo + 1;
    const double a = (t - w->rec[lo].t) / (w->rec[hi].t - w->rec[lo].t);
    return x[lo] + a * (x[hi] - x[lo]);
}

static void cycle_mean(const cyc *c, const double *x, double *mean, double *sd)
{
    for (int p = 0; p < NP; p++) {
        double s = 0, s2 = 0, v[MAXS];
        for (int k = 0; k < c->ns; k++) {
            v[k] = hw_ch3_at_time(c->w, x, c->t0[k] + p / 100.0 * (c->t1[k] - c->t0[k]));
            s += v[k];
        }
        mean[p] = c->ns ? s / c->ns : (double)NAN;
        for (int k = 0; k < c->ns; k++)
            s2 += (v[k] - mean[p]) * (v[k] - mean[p]);
        sd[p] = c->ns > 1 ? sqrt(s2 / (c->ns - 1)) : (double)NAN;
    }
}

/* Integral of x over [a, b] (trapezoid on the record's samples, the ends interpolated). */
static double integral(const hw_walker *w, const double *x, double a, double b)
{
    double s = 0, tp = a, xp = hw_ch3_at_time(w, x, a);
    for (int i = 0; i < w->nrec; i++) {
        const double t = w->rec[i].t;
        if (t <= a)
            continue;
        const double tt = t < b ? t : b, xt = t < b ? x[i] : hw_ch3_at_time(w, x, b);
        s += 0.5 * (xp + xt) * (tt - tp);
        tp = tt, xp = xt;
        if (t >= b)
            break;
    }
    return s;
}

/* The sum of the decreases of x over (a, b]. */
static double decreases(const hw_walker *w, const double *x, double a, double b)
{
    double s = 0, xp = hw_ch3_at_time(w, x, a);
    for (int i = 0; i < w->nrec; i++) {
        const double t = w->rec[i].t;
        if (t <= a)
            continue;
        const double xt = t < b ? x[i] : hw_ch3_at_time(w, x, b);
        if (xt < xp)
            s += xp - xt;
        xp = xt;
        if (t >= b)
            break;
    }
    return s;
}

/* The unit's name and whether it is the right leg's ("_<leg 1>"); base gets the name without it. */
static const char *unit_name(const hw_walker_model *m, const hw_walker_trace *t, int u)
{
    switch (t->kind[u]) {
    case 0: return m->mus.m[t->index[u]].name;
    case 1: return m->secs.sec[t->index[u]].name;
    case 2:
    case 4: return m->secs.spring[t->index[u]].name;
    default: return m->secs.junction[t->index[u]].name;
    }
}

static int right_leg(const hw_walker_model *m, const char *name, char *base, size_t n)
{
    const char *u = strrchr(name, '_');
    if (m->ctrl.nlegs < 2 || !u || strcmp(u + 1, m->ctrl.leg[1].name) != 0)
        return 0;
    snprintf(base, n, "%.*s", (int)(u - name), name);
    return 1;
}

/* Joint (0 hip, 1 knee, 2 ankle) of coordinate q for the right leg, or -1. */
static int joint_of(const hw_walker_model *m, int q)
{
    static const char *const jn[3] = {"hip", "knee", "ankle"};
    if (q < 3 || m->ctrl.nlegs < 2)
        return -1;
    for (int j = 0; j < 3; j++) {
        char name[HW_NAME_MAX + 8];
        snprintf(name, sizeof name, "%s_%s", jn[j], m->ctrl.leg[1].name);
        if (hw_skeleton_q_index(&m->skel, name) == q)
            return j;
    }
    return -1;
}

/* Series of trace column c of unit u over the record (x[nrec]). */
static void column(const hw_walker *w, int u, int c, double *x)
{
    for (int i = 0; i < w->nrec; i++) {
        const double *r = hw_walker_trace_row(&w->trace, i, u);
        x[i] = r ? r[c] : 0.0;
    }
}

/* Standing COM height and hip height (leg length) of the model's body, all joints at 0. */
static void standing(const hw_walker_model *m, double *h_com, double *h_hip)
{
    double q[HW_MAX_Q] = {0}, z[HW_MAX_Q] = {0}, com[2], ph[2] = {0, 0}, pf[2] = {0, 0};
    hw_kin k;
    hw_kin_update(&m->skel, q, z, &k);
    hw_kin_com(&m->skel, &k, com, NULL);
    const int hi = m->hip_point, fi = m->ctrl.nlegs > 0 ? m->ctrl.leg[0].heel : -1;
    if (hi >= 0)
        hw_kin_point(&m->skel, &k, m->skel.point[hi].body, m->skel.point[hi].r, ph, NULL);
    if (fi >= 0)
        hw_kin_point(&m->skel, &k, m->skel.point[fi].body, m->skel.point[fi].r, pf, NULL);
    *h_com = com[1] - pf[1];
    *h_hip = m->anthro_leg > 0 ? m->anthro_leg : ph[1] - pf[1];
}

/* Fig. 3-13's terms: value of controller term i at every sample (reflex input at t − delay). */
static void term_series(const hw_walker *w, int ti, double *x, double *buf)
{
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
    const int nm = m->mus.n;
    double *f = buf, *l = buf + nm, *v = buf + 2 * nm;
    hw_ctrl_data d;
    memset(&d, 0, sizeof d);
    for (int mc = 0; mc < c->nmachines; mc++)
        for (int g = 0; g < c->nlegs; g++)
            d.state[mc][g] = c->machine[mc].initial[g];
    int li = 0;
    const double delay = c->delay[c->term[ti].delay];
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    memset(io, 0, sizeof io);
    for (int k = 0; k < c->ndelays; k++)
        io[k].mus_f = f, io[k].mus_l = l, io[k].mus_v = v;
    for (int i = 0; i < w->nrec; i++) {
        const double t = w->rec[i].t;
        while (li < w->cd.nlog && w->cd.log[li].t <= t) {
            d.state[w->cd.log[li].machine][w->cd.log[li].leg] = w->cd.log[li].to;
            li++;
        }
        /* the sensors at t − delay, from the trace (interpolated between samples) */
        const double ts = t - delay;
        int j = i;
        while (j > 0 && w->rec[j].t > ts)
            j--;
        const int j1 = j + 1 < w->nrec ? j + 1 : j;
        const double a = w->rec[j1].t > w->rec[j].t ? (ts - w->rec[j].t) / (w->rec[j1].t - w->rec[j].t) : 0.0;
        const double aa = a < 0 ? 0 : a > 1 ? 1 : a;
        for (int mu = 0; mu < nm; mu++) {
            const hw_hill_params *p = &m->mus.m[mu].p;
            const double *r0 = hw_walker_trace_row(&w->trace, j, mu), *r1 = hw_walker_trace_row(&w->trace, j1, mu);
            f[mu] = ((1 - aa) * r0[7] + aa * r1[7]) / p->Fmax;
            l[mu] = ((1 - aa) * r0[4] + aa * r1[4]) / p->l_opt;
            v[mu] = ((1 - aa) * r0[5] + aa * r1[5]) / fabs(p->v_max);
        }
        x[i] = hw_ctrl_term_value(c, &d, ti, io);
    }
}

typedef struct series {
    char name[96];
    double mean[NP], sd[NP];
} series;

static int add_series(series **S, int *ns, int *cap, const char *name, const cyc *c, const double *x)
{
    if (*ns == *cap) {
        int nc = *cap ? 2 * *cap : 32;
        series *p = realloc(*S, sizeof *p * (size_t)nc);
        if (!p)
            return HW_ERR_NOMEM;
        *S = p, *cap = nc;
    }
    series *s = &(*S)[(*ns)++];
    snprintf(s->name, sizeof s->name, "%s", name);
    cycle_mean(c, x, s->mean, s->sd);
    return 0;
}

static const series *find(const series *S, int ns, const char *name)
{
    for (int i = 0; i < ns; i++)
        if (strcmp(S[i].name, name) == 0)
            return &S[i];
    return NULL;
}

/* EMG-on intervals of the Chapter 2 model's unit for a walker unit base name (Perry 1992). */
typedef struct emg_set {
    int have;
    hw_clamped_model cm;
} emg_set;

static const struct {
    const char *base, *unit;
} UNIT_KEYS[] = {{"AP", "ankle_plantar_flexor"}, {"KE", "knee_extensor"},     {"HE", "hip_extensor"},
                 {"HF", "hip_flexor"},           {"KHP", "knee_hip_posterior"}, {"KF", "knee_flexor"},
                 {"KHA", "knee_hip_anterior"},   {"AKP", "ankle_knee_posterior"}, {"AD", "ankle_dorsiflexor"},
                 {"lig", "hip_ligament"}};

static const hw_clamped_unit *emg_of(const emg_set *e, const char *base)
{
    if (!e->have)
        return NULL;
    for (size_t k = 0; k < sizeof UNIT_KEYS / sizeof UNIT_KEYS[0]; k++)
        if (strcmp(UNIT_KEYS[k].base, base) == 0) {
            int i = hw_clamped_unit_index(&e->cm, UNIT_KEYS[k].unit);
            return i >= 0 && e->cm.u[i].nemg > 0 ? &e->cm.u[i] : NULL;
        }
    return NULL;
}

static const char *const COLORS[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                     "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

static int fig3_12(const char *dir, const hw_walker_model *m, const series *S, int ns,
                   const emg_set *emg, char *err, size_t n)
{
    static const char *const jn[3] = {"Hip", "Knee", "Ankle"};
    static const char *const jk[3] = {"hip", "knee", "ankle"};
    double pct[NP];
    for (int p = 0; p < NP; p++)
        pct[p] = p;
    hw_plot_chart c[3];
    hw_plot_figure f;
    hw_plot_figure_init(&f, "Fig. 3-12: unit power at each joint, right leg (W, + delivered to the "
                            "joint), with the EMG-on intervals of the anatomical correspondents", 3, 1);
    f.panel_w = 760;
    f.panel_h = 300;
    char titles[3][64], labels[3][16][64];
    for (int j = 2, panel = 0; j >= 0; j--, panel++) {
        snprintf(titles[panel], sizeof titles[panel], "(%c) %s", 'a' + panel, jn[j]);
        hw_plot_chart_init(&c[panel], titles[panel], "Gait cycle (%)", "Power (W)");
        c[panel].xlim[0] = 0, c[panel].xlim[1] = 100;
        c[panel].zero_line = 1;
        c[panel].legend = HW_PLOT_LEGEND_RIGHT;
        int k = 0, row = 0;
        for (int i = 0; i < ns && k < 16; i++) {
            const char *us = strstr(S[i].name, "_power_");
            if (!us || strcmp(us + 7, jk[j]) != 0)
                continue;
            snprintf(labels[panel][k], sizeof labels[panel][k], "%.*s", (int)(us - S[i].name), S[i].name);
            hw_plot_series *s = hw_plot_add_series(&c[panel], labels[panel][k], NP, pct, S[i].mean);
            const char *col = COLORS[k % 10];
            if (s)
                s->color = col;
            const hw_clamped_unit *u = emg_of(emg, labels[panel][k]);
            (void)m;
            if (u) {
                for (int b = 0; b < u->nemg; b++)
                    hw_plot_add_bar(&c[panel], row, u->emg, u->emg_on[b][0], u->emg_on[b][1], col);
                row++;
            }
            k++;
        }
        f.panel[panel] = &c[panel];
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/fig3_12_unit_power.svg", dir);
    return hw_plot_figure_write(path, &f, err, n);
}

static int curves_figure(const char *path, const char *title, const char *ylab, const series *const *s,
                         const char *const *lab, int k, char *err, size_t n)
{
    double pct[NP];
    for (int p = 0; p < NP; p++)
        pct[p] = p;
    hw_plot_chart c;
    hw_plot_chart_init(&c, title, "Gait cycle (%)", ylab);
    c.xlim[0] = 0, c.xlim[1] = 100;
    c.zero_line = 1;
    c.legend = HW_PLOT_LEGEND_BELOW;
    for (int i = 0; i < k; i++)
        if (s[i]) {
            hw_plot_series *p = hw_plot_add_series(&c, lab[i], NP, pct, s[i]->mean);
            if (p)
                p->sd = s[i]->sd, p->color = COLORS[i % 10];
        }
    return hw_plot_chart_write(path, &c, 760, 420, err, n);
}

int hw_ch3_units(const char *dir, const hw_ch3_input *in, FILE *cmp, double t36[7], char *err, size_t n)
{
    const hw_walker *w = in->w;
    const hw_walker_model *m = w->m;
    const hw_walker_trace *t = &w->trace;
    for (int k = 0; k < 7; k++)
        t36[k] = NAN;
    cyc c = {w, 0, {0}, {0}};
    int st = hw_ch3_strides(w, in->g, c.t0, c.t1, MAXS);
    if (st < 0)
        return hw_errorf(err, n, st, "Chapter 3 unit outputs: out of memory");
    c.ns = st;
    const char *why = t->n != w->nrec || t->nu == 0 ? "the run has no unit trace"
                      : c.ns < 1                     ? "no complete stride"
                      : m->ctrl.nlegs < 2            ? "the model has no second leg"
                                                     : NULL;
    if (cmp)
        fprintf(cmp, "## Table 3.6, Figs 3-11..3-13 (unit trace)\n\n");
    if (why) {
        if (cmp)
            fprintf(cmp, "Not computed: %s (Table 3.6, ch3_cycles.csv and Figs 3-11, 3-12, 3-13 need "
                         "at least one complete stride of a walker with a unit trace).\n\n", why);
        FILE *f = hw_open_in_dir(dir, "table3_6.md", err, n);
        if (!f)
            return HW_ERR_IO;
        fprintf(f, "# Table 3.6\n\nNot computed: %s.\n", why);
        return fclose(f) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s/table3_6.md", dir) : 0;
    }
    const int nr = w->nrec;
    double *x = malloc(sizeof *x * (size_t)nr * 4 + sizeof *x * 3 * (size_t)m->mus.n);
    series *S = NULL;
    int ns = 0, cap = 0;
    emg_set *emg = calloc(1, sizeof *emg);
    if (!x || !emg) {
        free(x);
        free(emg);
        return hw_errorf(err, n, HW_ERR_NOMEM, "Chapter 3 unit outputs: out of memory");
    }
    double *y = x + nr, *el = x + 2 * nr, *tmp = x + 3 * nr, *buf = x + 4 * nr;
    double h_com, L;
    standing(m, &h_com, &L);
    const double Mg = m->mass * m->skel.gravity, MgL = Mg * L;
    /* whole-body energies (Fig. 3-11, %REC): kinetic + potential, elastic of every spring */
    for (int i = 0; i < nr; i++) {
        y[i] = w->rec[i].energy_mech;
        el[i] = 0;
        for (int u = 0; u < t->nu; u++)
            if (t->kind[u] != 4) /* the soft limits are viscoelastic stops, not springs */
                el[i] += hw_walker_trace_row(t, i, u)[0];
        tmp[i] = y[i] + el[i];
    }
    const double *ser[3] = {y, el, tmp};
    static const char *const en[3] = {"energy_kinetic_potential_J", "energy_elastic_J", "energy_total_J"};
    for (int k = 0; k < 3 && st >= 0; k++)
        st = add_series(&S, &ns, &cap, en[k], &c, ser[k]);
    /* Table 3.6 per stride, right leg */
    double et_kh = 0, et_ak = 0, apos = 0, aneg = 0, ela = 0;
    int have_kh = 0, have_ak = 0;
    for (int u = 0; u < t->nu && st >= 0; u++) {
        char base[HW_NAME_MAX], nm[128];
        const char *name = unit_name(m, t, u);
        const int lim = t->kind[u] == 4; /* a soft limit: named by its joint, not by a leg suffix */
        if (lim ? joint_of(m, t->q[u][0]) < 0 : !right_leg(m, name, base, sizeof base))
            continue;
        if (lim)
            snprintf(base, sizeof base, "%s", name);
        double Wj[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            const int j = joint_of(m, t->q[u][k]);
            if (j < 0)
                continue;
            column(w, u, 1 + k, tmp);
            for (int s = 0; s < c.ns; s++)
                Wj[j] += integral(w, tmp, c.t0[s], c.t1[s]) / c.ns;
            static const char *const jk[3] = {"hip", "knee", "ankle"};
            snprintf(nm, sizeof nm, "%s_power_%s", name, jk[j]);
            st = add_series(&S, &ns, &cap, nm, &c, tmp);
        }
        column(w, u, 0, tmp);
        for (int s = 0; s < c.ns && !lim; s++)
            ela += decreases(w, tmp, c.t0[s], c.t1[s]) / c.ns;
        if (t->kind[u] == 0) { /* CE work */
            for (int i = 0; i < nr; i++) {
                const double *r = hw_walker_trace_row(t, i, u);
                const double p = -r[6] * r[5];
                y[i] = p > 0 ? p : 0, el[i] = p < 0 ? p : 0;
            }
            for (int s = 0; s < c.ns; s++) {
                apos += integral(w, y, c.t0[s], c.t1[s]) / c.ns;
                aneg += integral(w, el, c.t0[s], c.t1[s]) / c.ns;
            }
            if (strcmp(base, "AP") == 0) {
                column(w, u, 4, tmp);
                snprintf(nm, sizeof nm, "%s_l_ce_m", name);
                st = add_series(&S, &ns, &cap, nm, &c, tmp);
            }
        }
        if (t->kind[u] == 1 && (strcmp(base, "KHA") == 0 || strcmp(base, "KHP") == 0)) {
            et_kh += 0.5 * (Wj[0] - Wj[1]);
            have_kh = 1;
        }
        if (t->kind[u] == 1 && strcmp(base, "AKP") == 0) {
            double dE = 0;
            for (int s = 0; s < c.ns; s++)
                dE += (hw_ch3_at_time(w, tmp, c.t1[s]) - hw_ch3_at_time(w, tmp, c.t0[s])) / c.ns;
            et_ak += 0.5 * ((-Wj[1] - dE) - Wj[1]);
            have_ak = 1;
        }
    }
    /* the AP reflex terms (Fig. 3-13) and the HAT lean (Fig. 3-16) */
    const int ap = m->ctrl.nlegs > 1 ? hw_muscle_index(&m->mus, "AP_r") : -1;
    for (int i = 0; i < m->ctrl.nterms && ap >= 0 && st >= 0; i++) {
        const hw_ctrl_term *tm = &m->ctrl.term[i];
        if (tm->muscle != ap || (tm->sensor != HW_SENS_FORCE && tm->sensor != HW_SENS_LENGTH &&
                                 tm->sensor != HW_SENS_VELOCITY))
            continue;
        term_series(w, i, tmp, buf);
        static const char *const sn[] = {"", "force", "length", "velocity"};
        char nm[64];
        snprintf(nm, sizeof nm, "AP_r_reflex_%s", sn[tm->sensor]);
        st = add_series(&S, &ns, &cap, nm, &c, tmp);
    }
    for (int i = 0; i < nr; i++)
        tmp[i] = -w->rec[i].q[2]; /* forward lean + */
    if (st >= 0)
        st = add_series(&S, &ns, &cap, "hat_lean_rad", &c, tmp);
    if (st < 0) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "Chapter 3 unit outputs: out of memory");
        goto done;
    }
    /* %REC from the mean cycles */
    const series *epk = find(S, ns, en[0]), *eel = find(S, ns, en[1]);
    double rec = hw_clamped_rec_pct(epk->mean, eel->mean, NULL, NULL, NULL);
    const double v36[7] = {have_kh ? et_kh / MgL : (double)NAN, have_ak ? et_ak / MgL : (double)NAN, rec,
                           (apos + aneg) / MgL, apos / MgL, aneg / MgL, ela / MgL};
    memcpy(t36, v36, sizeof v36);
    /* ch3_cycles.csv */
    FILE *f = hw_open_in_dir(dir, "ch3_cycles.csv", err, n);
    if (!f) {
        st = HW_ERR_IO;
        goto done;
    }
    fprintf(f, "# Mean and SD over the %d analysed strides of the right leg (heel strike to heel strike); "
               "energies J, powers W (+ delivered to the joint), l_ce m, reflex terms (stimulation), "
               "hat_lean rad (forward +); standing COM height %.10g m, leg length %.10g m\npct", c.ns, h_com, L);
    for (int i = 0; i < ns; i++)
        fprintf(f, ",%s,%s_sd", S[i].name, S[i].name);
    fputc('\n', f);
    for (int p = 0; p < NP; p++) {
        fprintf(f, "%d", p);
        for (int i = 0; i < ns; i++)
            fprintf(f, isfinite(S[i].sd[p]) ? ",%.10g,%.10g" : ",%.10g,nan", S[i].mean[p], S[i].sd[p]);
        fputc('\n', f);
    }
    if (fclose(f) != 0) {
        st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/ch3_cycles.csv", dir);
        goto done;
    }
    /* Table 3.6 */
    double th[16];
    const int have_th = in->thesis_dir &&
                        hw_clamped_thesis_row(in->thesis_dir, "table3_forward_model.csv", "1", th, 15) == 15;
    static const char *const k36[7] = {"et_k_h", "et_a_k", "rec_pct", "act_net", "act_pos", "act_neg", "ela_pos"};
    static const char *const l36[7] = {"ET k→h", "ET a→k", "%REC", "ActNet", "ActPos", "ActNeg", "ElaPos"};
    FILE *tc = hw_open_in_dir(dir, "table3_6.csv", err, n), *tm = tc ? hw_open_in_dir(dir, "table3_6.md", err, n) : NULL;
    if (!tm) {
        if (tc)
            fclose(tc);
        st = HW_ERR_IO;
        goto done;
    }
    fprintf(tc, "# Table 3.6: per stride of the right leg (mean over %d strides) / (M g L_leg), %%REC in %%\n"
                "quantity,model,thesis_p1\n", c.ns);
    FILE *o2[2] = {tm, cmp};
    for (int o = 0; o < 2; o++)
        if (o2[o])
            fprintf(o2[o], "%s Table 3.6: energy transfer, recovery and work\n\nPer stride of the right leg, "
                           "mean over the %d analysed strides, ÷ M g L_leg (%.4g kg, L_leg %.4g m); %%REC "
                           "(Eq. 2.12) from the mean cycles of both legs.%s\n\n| quantity | model | thesis p1 |\n"
                           "|---|---|---|\n", o ? "###" : "#", c.ns, m->mass, L,
                    c.ns < 3 ? "  **Only a few strides: these are not steady-state means.**" : "");
    for (int k = 0; k < 7; k++) {
        const double tv = have_th ? th[8 + k] : (double)NAN;
        fprintf(tc, isfinite(v36[k]) ? "%s,%.10g" : "%s,nan", k36[k], v36[k]);
        fprintf(tc, isfinite(tv) ? ",%.10g\n" : ",\n", tv);
        for (int o = 0; o < 2; o++)
            if (o2[o]) {
                fprintf(o2[o], "| %s | ", l36[k]);
                fprintf(o2[o], isfinite(v36[k]) ? (k == 2 ? "%.1f" : "%.4f") : "– (no such unit)", v36[k]);
                fprintf(o2[o], isfinite(tv) ? (k == 2 ? " | %.1f |\n" : " | %.3f |\n") : " | – |\n", tv);
            }
    }
    if (cmp)
        fprintf(cmp, "\nThe thesis's participant 9 row equals participant 7's (a copy error).  Its p1 "
                     "transfers in joules: ankle→knee 0.13 J, knee→hip 1.8 J (KHA) + 0.1 J (KHP); "
                     "here %.3g J and %.3g J.\n\n", et_ak, et_kh);
    st = fclose(tc) != 0 ? HW_ERR_IO : 0;
    if (fclose(tm) != 0 || st) {
        st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/table3_6", dir);
        goto done;
    }
    /* Fig. 3-11: energy variation ÷ M g h_CM */
    series norm[3];
    const series *np3[3];
    for (int k = 0; k < 3; k++) {
        const series *s = find(S, ns, en[k]);
        double mu = 0;
        for (int p = 0; p < NP - 1; p++)
            mu += s->mean[p] / (NP - 1);
        for (int p = 0; p < NP; p++)
            norm[k].mean[p] = (s->mean[p] - mu) / (Mg * h_com), norm[k].sd[p] = s->sd[p] / (Mg * h_com);
        np3[k] = &norm[k];
    }
    static const char *const el3[3] = {"kinetic + potential", "elastic (all springs)", "total"};
    char path[4200], title[200];
    snprintf(path, sizeof path, "%s/fig3_11_energy.svg", dir);
    snprintf(title, sizeof title, "Fig. 3-11: energy variation / (M g h_CM), h_CM %.3f m (%%REC %.1f)", h_com, rec);
    if ((st = curves_figure(path, title, "Energy / (M g h_CM)", np3, el3, 3, err, n)) != 0)
        goto done;
    /* Fig. 3-12 with the Chapter 2 model's EMG intervals */
    if (in->thesis_dir) {
        char cm[4200], msg[256];
        snprintf(cm, sizeof cm, "%s/../models/endo2012_clamped.yaml", in->thesis_dir);
        emg->have = hw_clamped_load(&emg->cm, cm, msg, sizeof msg) == 0;
    }
    if ((st = fig3_12(dir, m, S, ns, emg, err, n)) != 0)
        goto done;
    /* Fig. 3-13 */
    static const char *const rn[3] = {"AP_r_reflex_force", "AP_r_reflex_velocity", "AP_r_reflex_length"};
    static const char *const rl[3] = {"force", "velocity", "length"};
    const series *rs[3] = {find(S, ns, rn[0]), find(S, ns, rn[1]), find(S, ns, rn[2])};
    if (rs[0] || rs[1] || rs[2]) {
        snprintf(path, sizeof path, "%s/fig3_13_ap_reflex.svg", dir);
        if ((st = curves_figure(path, "Fig. 3-13: AP reflex components, right leg (stimulation)",
                                "Feedback term", rs, rl, 3, err, n)) != 0)
            goto done;
    }
done:
    free(S);
    free(x);
    free(emg);
    return st;
}
