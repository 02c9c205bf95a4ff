/* hillwalk — the figures and OpenSim files of a walking run (ARCHITECTURE.md), written with the shared
 * output layer (report/plot.h) from a finished hw_walker and its hw_gait_summary:
 *   angles.svg      hip/knee/ankle angle over the gait cycle, model mean ± SD vs the reference ± SD
 *   moments.svg     joint moments, model mean ± SD vs the reference
 *   grf.svg         vertical and horizontal GRF of the right leg (BW), with toe-off markers
 *   activations.svg muscle activations over the last seconds (both legs), right heel strikes marked
 *   timeline.svg    gait state machines over the last seconds (thesis Fig. 3-8)
 *   stick.svg       animated stick figure with GRF arrows (SMIL; open in a browser)
 *   kinematics.sto, grf.mot, external_loads.xml: OpenSim files mapped onto gait10dof18musc
 *                   (report/walker_opensim.c) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "gait/refdata.h"
#include "model/walker.h"
#include "report/anim.h"
#include "report/plot.h"
#include "report/walker_figures.h"
#include "report/walker_headline.h"
#include "report/walker_opensim.h"

#define WINDOW_S 4.0   /* s: time-series figures show the last WINDOW_S of the run */
#define ANIM_FPS 25.0
#define ANIM_MAX_FRAMES 1000

static const char *const jname[3] = {"Hip", "Knee", "Ankle"};

/* Percent of the first point at or after 20 % where a vertical GRF curve drops below 2 % BW (toe-off
 * of the mean cycle); NaN if none. */
static double toe_off(const double *fy, double thresh)
{
    for (int p = 20; p < HW_GAIT_POINTS; p++)
        if (isfinite(fy[p]) && fy[p] < thresh) return p;
    return NAN;
}

/* Gait-cycle panels: model mean ± SD and (optional) reference ± SD. */
static int gait_figure(const char *path, const char *title, int np, const char *const *ptitle,
                       const char *ylab, const double *const *mean, const double *const *sd,
                       const double *const *ref, const double *const *ref_sd,
                       const int *has_ref_sd, const double *to_model, const double *to_ref, int zero,
                       const char *ref_label, char *err, size_t n)
{
    double pct[HW_GAIT_POINTS];
    for (int p = 0; p < HW_GAIT_POINTS; p++) pct[p] = p;
    hw_plot_chart c[4];
    hw_plot_figure f;
    hw_plot_figure_init(&f, title, 1, np);
    f.panel_w = 400;
    f.panel_h = 340;
    for (int k = 0; k < np; k++) {
        hw_plot_chart_init(&c[k], ptitle[k], "Gait cycle (%)", ylab);
        c[k].xlim[0] = 0;
        c[k].xlim[1] = 100;
        c[k].zero_line = zero;
        c[k].legend = k > 0 ? HW_PLOT_LEGEND_NONE : HW_PLOT_LEGEND_BELOW; /* one legend, hiding no curve */
        if (ref) {
            hw_plot_series *s = hw_plot_add_series(&c[k], ref_label, HW_GAIT_POINTS, pct, ref[k]);
            s->color = "#555555";
            s->dash = "6,3";
            if (ref_sd && has_ref_sd && has_ref_sd[k]) s->sd = ref_sd[k];
        }
        hw_plot_series *s = hw_plot_add_series(&c[k], "model (mean ± SD)", HW_GAIT_POINTS, pct, mean[k]);
        s->color = "#d62728";
        s->width = 2;
        s->sd = sd[k];
        if (to_model && isfinite(*to_model)) hw_plot_add_marker(&c[k], *to_model, "TO", "#d62728");
        if (to_ref && isfinite(*to_ref)) hw_plot_add_marker(&c[k], *to_ref, "TO ref", "#555555");
        f.panel[k] = &c[k];
    }
    return hw_plot_figure_write(path, &f, err, n);
}

/* Base name of a muscle: "SOL_r" -> "SOL" (suffix after the last '_' dropped when it names a leg). */
static void base_name(const char *name, const hw_ctrl *ctrl, char *out, size_t n)
{
    snprintf(out, n, "%s", name);
    char *u = strrchr(out, '_');
    if (!u) return;
    for (int l = 0; l < ctrl->nlegs; l++)
        if (strcmp(u + 1, ctrl->leg[l].name) == 0) *u = 0;
}

static int leg_of(const char *name, const hw_ctrl *ctrl)
{
    const char *u = strrchr(name, '_');
    for (int l = 0; u && l < ctrl->nlegs; l++)
        if (strcmp(u + 1, ctrl->leg[l].name) == 0) return l;
    return -1;
}

/* energy.svg: metabolic power over the last window (W/kg, central differences of the metabolic
 * energy), and over the whole run the metabolic energy, the positive CE work and the change of
 * mechanical (kinetic + potential) energy (J/kg).  tt[nw]: the window's times (samples r0 + r*dec). */
static int energy_figure(const char *dir, const hw_walker *w, const double *tt, int nw, int r0, int dec,
                         char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    double mass = m->mass > 0 ? m->mass : 1;
    int nr = w->nrec;
    int stride = nr > 2000 ? (nr + 1999) / 2000 : 1, nn = (nr + stride - 1) / stride;
    double *mem = malloc(sizeof(double) * (4 * (size_t)nn + (size_t)nw));
    if (!mem) return hw_errorf(err, n, HW_ERR_NOMEM, "energy figure: out of memory");
    double *pw = mem + 4 * (size_t)nn;
    for (int r = 0; r < nw; r++) {
        int a = r0 + r * dec, lo = a - dec < 0 ? 0 : a - dec, hi = a + dec >= nr ? nr - 1 : a + dec;
        double dt = w->rec[hi].t - w->rec[lo].t;
        pw[r] = dt > 0 ? (w->rec[hi].metab - w->rec[lo].metab) / dt / mass : (double)NAN;
    }
    double *t = mem, *em = t + nn, *wp = em + nn, *mech = wp + nn;
    for (int i = 0; i < nn; i++) {
        const hw_walker_sample *s = &w->rec[i * stride];
        t[i] = s->t;
        em[i] = s->metab / mass;
        wp[i] = s->work_pos / mass;
        mech[i] = (s->energy_mech - w->rec[0].energy_mech) / mass;
    }
    hw_plot_chart c[2];
    hw_plot_chart_init(&c[0], "Metabolic power (last seconds)", "Time (s)", "Power (W/kg)");
    hw_plot_series *s = hw_plot_add_series(&c[0], "metabolic power", nw, tt, pw);
    s->color = "#d62728";
    c[0].legend = HW_PLOT_LEGEND_NONE;
    c[0].xlim[0] = tt[0];
    c[0].xlim[1] = tt[nw - 1];
    hw_plot_chart_init(&c[1], "Energy over the run", "Time (s)", "Energy (J/kg)");
    c[1].legend = HW_PLOT_LEGEND_INSIDE;
    c[1].zero_line = 1;
    hw_plot_add_series(&c[1], "metabolic energy", nn, t, em)->color = "#d62728";
    hw_plot_add_series(&c[1], "positive CE work", nn, t, wp)->color = "#1f77b4";
    s = hw_plot_add_series(&c[1], "mechanical energy change", nn, t, mech);
    s->color = "#2ca02c";
    s->dash = "5,3";
    hw_plot_figure f;
    hw_plot_figure_init(&f, "Energy: metabolic power and mechanical work", 1, 2);
    f.panel_w = 520;
    f.panel_h = 300;
    f.panel[0] = &c[0];
    f.panel[1] = &c[1];
    char path[2048];
    snprintf(path, sizeof path, "%s/energy.svg", dir);
    int st = hw_plot_figure_write(path, &f, err, n);
    free(mem);
    return st;
}

static int stick_frames(const char *dir, const hw_walker *w, char *err, size_t n);

int hw_walker_figures_write(const char *dir, const hw_walker *w, const hw_gait_summary *g,
                            const char *ref_csv, char *err, size_t n)
{
    hw_refdata ref; /* an unreadable reference only loses the bands, as documented */
    const int have = ref_csv && hw_refdata_load(&ref, ref_csv, NULL, 0) == 0;
    return hw_walker_figures_write_ref(dir, w, g, have ? &ref : NULL, err, n);
}

int hw_walker_figures_write_ref(const char *dir, const hw_walker *w, const hw_gait_summary *g,
                                const hw_refdata *ref, char *err, size_t n)
{
    if (!dir || !w || !g) return hw_errorf(err, n, HW_ERR_INVALID, "walker figures: NULL argument");
    if (w->nrec < 2 || !w->rec)
        return hw_errorf(err, n, HW_ERR_INVALID, "walker figures: the run recorded %d samples, need at least 2",
                         w->nrec);
    const hw_walker_model *m = w->m;
    const hw_skeleton *sk = &m->skel;
    char path[2048];
    int st = 0;
    double grav = sk->gravity > 0 ? sk->gravity : 9.81;

    /* reference SD (angles, GRF) straight from the reference data, when given */
    const int have_ref = ref != NULL;
    double ref_sd[3][HW_GAIT_POINTS], ref_grf[2][HW_GAIT_POINTS], ref_grf_sd[2][HW_GAIT_POINTS];
    int has_sd[3] = {0, 0, 0}, has_grf[2] = {0, 0}, has_grf_sd[2] = {0, 0};
    if (have_ref) {
        for (int k = 0; k < 3; k++) {
            has_sd[k] = (ref->has_sd >> (HW_REF_HIP_ANGLE + k)) & 1;
            for (int p = 0; p < HW_GAIT_POINTS; p++) ref_sd[k][p] = ref->sd[HW_REF_HIP_ANGLE + k][p] / HW_DEG;
        }
        for (int k = 0; k < 2; k++) {
            int col = k ? HW_REF_GRF_Y : HW_REF_GRF_X;
            has_grf[k] = (ref->has >> col) & 1;
            has_grf_sd[k] = (ref->has_sd >> col) & 1;
            for (int p = 0; p < HW_GAIT_POINTS; p++) {
                ref_grf[k][p] = ref->v[col][p] / grav;
                ref_grf_sd[k][p] = ref->sd[col][p] / grav;
            }
        }
    }
    /* every legend names the reference (e.g. "Winter 1991") */
    char rname[64], rlab[96], rlab_sd[96];
    hw_refdata_label(have_ref ? ref->source : NULL, rname, sizeof rname);
    snprintf(rlab, sizeof rlab, "%s (mean)", rname);
    snprintf(rlab_sd, sizeof rlab_sd, "%s (mean ± SD)", rname);
    double to_m = toe_off(g->grf_mean[1], 0.02), to_r = have_ref && has_grf[1] ? toe_off(ref_grf[1], 0.02) : (double)NAN;
    int have_cycle = g->strides_used > 0;

    if (have_cycle) {
        const char *pt[3];
        char tb[3][64];
        for (int k = 0; k < 3; k++) {
            if (isfinite(g->R_angle[k])) snprintf(tb[k], sizeof tb[k], "%s (R = %.3f)", jname[k], g->R_angle[k]);
            else snprintf(tb[k], sizeof tb[k], "%s", jname[k]);
            pt[k] = tb[k];
        }
        const double *am[3], *as[3], *ar[3], *ars[3], *mm[3], *ms[3], *mr[3];
        for (int k = 0; k < 3; k++) {
            am[k] = g->angle_mean[k], as[k] = g->angle_sd[k], ar[k] = g->ref_angle[k], ars[k] = ref_sd[k];
            mm[k] = g->moment_mean[k], ms[k] = g->moment_sd[k], mr[k] = g->ref_moment[k];
        }
        snprintf(path, sizeof path, "%s/angles.svg", dir);
        st = gait_figure(path, "Joint angles, right leg (flexion +, ankle dorsiflexion +)", 3, pt, "Angle (deg)",
                         am, as, g->have_ref ? ar : NULL, have_ref ? ars : NULL, has_sd, &to_m, &to_r, 0, rlab_sd, err, n);
        if (st) return st;
        for (int k = 0; k < 3; k++) {
            if (isfinite(g->R_moment[k])) snprintf(tb[k], sizeof tb[k], "%s (R = %.3f)", jname[k], g->R_moment[k]);
            else snprintf(tb[k], sizeof tb[k], "%s", jname[k]);
        }
        snprintf(path, sizeof path, "%s/moments.svg", dir);
        st = gait_figure(path, "Internal joint moments, right leg (extensor / plantarflexor +)", 3, pt,
                         "Moment (N m/kg)", mm, ms, g->have_ref ? mr : NULL, NULL, NULL, &to_m, &to_r, 1, rlab, err, n);
        if (st) return st;
        /* panel 0 vertical (index 1 of the summary's x, y), panel 1 horizontal */
        static const char *const gt[2] = {"Vertical GRF", "Horizontal GRF (forward +)"};
        const double *gm[2] = {g->grf_mean[1], g->grf_mean[0]}, *gs[2] = {g->grf_sd[1], g->grf_sd[0]};
        const double *gr[2] = {ref_grf[1], ref_grf[0]}, *grs[2] = {ref_grf_sd[1], ref_grf_sd[0]};
        int hs2[2] = {has_grf_sd[1], has_grf_sd[0]};
        snprintf(path, sizeof path, "%s/grf.svg", dir);
        st = gait_figure(path, "Ground reaction force, right leg", 2, gt, "Force (body weights)", gm, gs,
                         have_ref && has_grf[0] && has_grf[1] ? gr : NULL, grs, hs2, &to_m, &to_r, 1, rlab_sd, err, n);
        if (st) return st;
    }

    /* ---- time series of the last WINDOW_S seconds ---- */
    int nr = w->nrec;
    double t_end = w->rec[nr - 1].t, t0 = fmax(w->rec[0].t, t_end - WINDOW_S);
    int r0 = 0;
    while (r0 < nr - 2 && w->rec[r0].t < t0) r0++;
    /* one plotted point per ~5 ms keeps the file small (the activation dynamics have tau = 10 ms) */
    int dec = m->output_dt > 0 ? (int)(0.005 / m->output_dt + 0.5) : 1;
    if (dec < 1) dec = 1;
    int nw = (nr - r0 + dec - 1) / dec;
    double *buf = malloc(sizeof(double) * (size_t)nw * (size_t)(1 + m->mus.n));
    if (!buf) return hw_errorf(err, n, HW_ERR_NOMEM, "walker figures: out of memory");
    double *tt = buf;
    for (int r = 0; r < nw; r++) tt[r] = w->rec[r0 + r * dec].t;
    if (m->mus.n > 0) {
        hw_plot_chart c[HW_PLOT_MAX_PANELS];
        char names[HW_PLOT_MAX_PANELS][HW_NAME_MAX];
        int np = 0;
        for (int i = 0; i < m->mus.n; i++) {
            char b[HW_NAME_MAX];
            base_name(m->mus.m[i].name, &m->ctrl, b, sizeof b);
            int k = 0;
            while (k < np && strcmp(names[k], b)) k++;
            if (k == np) {
                if (np == HW_PLOT_MAX_PANELS) continue; /* more muscle groups than panels: the rest left out */
                snprintf(names[np], HW_NAME_MAX, "%s", b);
                hw_plot_chart_init(&c[np], names[np], "Time (s)", "Activation");
                c[np].ylim[0] = 0;
                c[np].ylim[1] = 1;
                c[np].xlim[0] = tt[0];
                c[np].xlim[1] = tt[nw - 1];
                c[np].legend = HW_PLOT_LEGEND_NONE; /* the figure title says which line is which leg */
                np++;
            }
            double *a = buf + (size_t)nw * (size_t)(1 + i);
            for (int r = 0; r < nw; r++) a[r] = w->rec[r0 + r * dec].act[i];
            int leg = leg_of(m->mus.m[i].name, &m->ctrl);
            hw_plot_series *s = hw_plot_add_series(&c[k], m->mus.m[i].name, nw, tt, a);
            if (!s) continue;
            s->color = leg == 0 ? "#1f77b4" : "#d62728";
            if (leg == 0) s->dash = "5,3";
        }
        /* right heel strikes (first machine: swing -> stance of leg 1) as markers */
        int leg = m->ctrl.nlegs > 1 ? 1 : 0;
        int stance = m->ctrl.nmachines ? hw_ctrl_state_index(&m->ctrl, 0, "stance") : -1;
        for (int i = 0; i < w->cd.nlog; i++) {
            const hw_ctrl_record *e = &w->cd.log[i];
            if (e->machine == 0 && e->leg == leg && e->to == stance && e->t >= tt[0])
                for (int k = 0; k < np; k++) hw_plot_add_marker(&c[k], e->t, "HS", "#999999");
        }
        hw_plot_figure f;
        int cols = np > 1 ? 2 : 1;
        hw_plot_figure_init(&f, "Muscle activations (solid: right leg, dashed: left; HS: right heel strike)",
                            (np + cols - 1) / cols, cols);
        f.panel_w = 520;
        f.panel_h = 200;
        for (int k = 0; k < np; k++) f.panel[k] = &c[k];
        snprintf(path, sizeof path, "%s/activations.svg", dir);
        st = hw_plot_figure_write(path, &f, err, n);
        if (st) goto done;
    }

    /* ---- state timeline (Fig. 3-8) over the same window ---- */
    if (m->ctrl.nmachines > 0) {
        hw_plot_timeline tl;
        memset(&tl, 0, sizeof tl);
        char rowl[HW_PLOT_MAX_ROWS][2 * HW_NAME_MAX + 4], statel[HW_PLOT_MAX_STATES][2 * HW_NAME_MAX + 4];
        int row_m[HW_PLOT_MAX_ROWS], row_leg[HW_PLOT_MAX_ROWS], state0[HW_CTRL_MAX_MACHINES];
        for (int mi = 0; mi < m->ctrl.nmachines; mi++) {
            const hw_ctrl_machine *mc = &m->ctrl.machine[mi];
            state0[mi] = tl.nstates;
            for (int s = 0; s < mc->nstates && tl.nstates < HW_PLOT_MAX_STATES; s++) {
                if (m->ctrl.nmachines > 1) snprintf(statel[tl.nstates], sizeof statel[0], "%s: %s", mc->name, mc->state[s]);
                else snprintf(statel[tl.nstates], sizeof statel[0], "%s", mc->state[s]);
                tl.state_label[tl.nstates] = statel[tl.nstates];
                tl.nstates++;
            }
            int nl = mc->per_leg ? m->ctrl.nlegs : 1;
            for (int l = 0; l < nl && tl.nrows < HW_PLOT_MAX_ROWS; l++) {
                if (mc->per_leg) snprintf(rowl[tl.nrows], sizeof rowl[0], "%s %s", mc->name, m->ctrl.leg[l].name);
                else snprintf(rowl[tl.nrows], sizeof rowl[0], "%s", mc->name);
                tl.row_label[tl.nrows] = rowl[tl.nrows];
                row_m[tl.nrows] = mi;
                row_leg[tl.nrows] = l;
                tl.nrows++;
            }
        }
        hw_plot_interval *iv = malloc(sizeof *iv * (size_t)(w->cd.nlog + tl.nrows));
        if (!iv) {
            st = hw_errorf(err, n, HW_ERR_NOMEM, "walker figures: out of memory");
            goto done;
        }
        int niv = 0;
        for (int r = 0; r < tl.nrows; r++) {
            int mi = row_m[r], l = row_leg[r];
            int cur = m->ctrl.machine[mi].initial[l];
            double from = w->rec[0].t;
            for (int i = 0; i <= w->cd.nlog; i++) {
                const hw_ctrl_record *e = i < w->cd.nlog ? &w->cd.log[i] : NULL;
                if (e && (e->machine != mi || (m->ctrl.machine[mi].per_leg && e->leg != l))) continue;
                double to = e ? e->t : t_end;
                int gs = state0[mi] + cur;
                if (to > t0 && to > from && cur >= 0 && gs < tl.nstates)
                    iv[niv++] = (hw_plot_interval){fmax(from, t0), to, r, gs};
                if (e) cur = e->to, from = e->t;
            }
        }
        tl.iv = iv;
        tl.niv = niv;
        hw_plot_chart c;
        hw_plot_chart_init(&c, "Gait state machines (cf. thesis Fig. 3-8)", "Time (s)", NULL);
        c.timeline = &tl;
        c.legend = HW_PLOT_LEGEND_RIGHT;
        c.xlim[0] = t0;
        c.xlim[1] = t_end;
        snprintf(path, sizeof path, "%s/timeline.svg", dir);
        st = hw_plot_chart_write(path, &c, 900, 120 + 40.0 * tl.nrows, err, n);
        free(iv);
        if (st) goto done;
    }

    /* ---- energy, headline, stick figures (static frames and animated), OpenSim files ---- */
    st = energy_figure(dir, w, tt, nw, r0, dec, err, n);
    if (st) goto done;
    hw_limit_work lw;
    if ((st = hw_gait_limit_work(w, g, &lw)) != 0) {
        st = hw_errorf(err, n, st, "soft limit work: out of memory");
        goto done;
    }
    st = hw_walker_headline_write(dir, g, &lw, ref, grav, err, n);
    if (st) goto done;
    st = stick_frames(dir, w, err, n);
    if (st) goto done;
    st = hw_walker_stick_write(dir, w, err, n);
    if (st) goto done;
    st = hw_walker_opensim_write(dir, w, err, n);
done:
    free(buf);
    return st;
}

/* ---- stick figure ---------------------------------------------------------------------------------- */

int hw_walker_stick_segments(const hw_skeleton *s, int max, int *from_body, int *from_point, int *to_body,
                      int *to_point)
{
    int ns = 0;
    for (int b = 0; b < s->nb; b++) {
        /* origin of b to each child's origin (the child's joint, in b's frame) */
        for (int c = b + 1; c < s->nb; c++) {
            if (s->body[c].parent != b) continue;
            if (hypot(s->body[c].joint[0], s->body[c].joint[1]) < 1e-3) continue;
            if (ns == max) return HW_ERR_LIMIT;
            from_body[ns] = b, from_point[ns] = -1, to_body[ns] = c, to_point[ns] = -1;
            ns++;
        }
        /* origin to each named point of b away from it, and a sole between the first and last point of
         * a body without children (the foot: heel to ball) */
        int first = -1, last = -1, has_child = 0;
        for (int c = b + 1; c < s->nb; c++) has_child |= s->body[c].parent == b;
        for (int p = 0; p < s->np; p++) {
            if (s->point[p].body != b || hypot(s->point[p].r[0], s->point[p].r[1]) < 1e-3) continue;
            int dup = 0; /* a point at a child's joint is drawn already */
            for (int c = b + 1; c < s->nb; c++)
                if (s->body[c].parent == b && hypot(s->point[p].r[0] - s->body[c].joint[0],
                                                    s->point[p].r[1] - s->body[c].joint[1]) < 1e-3) dup = 1;
            if (dup) continue;
            if (ns == max) return HW_ERR_LIMIT;
            from_body[ns] = b, from_point[ns] = -1, to_body[ns] = b, to_point[ns] = p;
            ns++;
            if (first < 0) first = p;
            last = p;
        }
        if (!has_child && first >= 0 && last != first) {
            if (ns == max) return HW_ERR_LIMIT;
            from_body[ns] = b, from_point[ns] = first, to_body[ns] = b, to_point[ns] = last;
            ns++;
        }
    }
    return ns;
}

/* World position of a segment end: body origin (point < 0) or a named point. */
static void seg_end(const hw_skeleton *s, const hw_kin *k, int b, int p, double out[2])
{
    double zero[2] = {0, 0}, v[2];
    hw_kin_point(s, k, b, p >= 0 ? s->point[p].r : zero, out, v);
}

#define MAX_SEG 48

/* The stick figure's segments: from (fb, fp) to (tb, tp), as hw_walker_stick_segments gives them. */
typedef struct {
    int n, fb[MAX_SEG], fp[MAX_SEG], tb[MAX_SEG], tp[MAX_SEG];
} stick_segs;

/* The recorded sample in force at time ti (the last with t <= ti; *r is the search's cursor, so
 * increasing times scan the record once) and its segments' end points, 4 per segment into o. */
static const hw_walker_sample *stick_pose(const hw_skeleton *sk, const stick_segs *g, const hw_walker *w,
                                          double ti, int *r, double *o)
{
    while (*r + 1 < w->nrec && w->rec[*r + 1].t <= ti + 1e-12) (*r)++;
    const hw_walker_sample *smp = &w->rec[*r];
    hw_kin k;
    hw_kin_update(sk, smp->q, smp->qd, &k);
    for (int j = 0; j < g->n; j++) {
        seg_end(sk, &k, g->fb[j], g->fp[j], o + 4 * j);
        seg_end(sk, &k, g->tb[j], g->tp[j], o + 4 * j + 2);
    }
    return smp;
}

int hw_walker_stick_write(const char *dir, const hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    const hw_skeleton *sk = &m->skel;
    stick_segs g;
    int ns = g.n = hw_walker_stick_segments(sk, MAX_SEG, g.fb, g.fp, g.tb, g.tp);
    if (ns < 1) return hw_errorf(err, n, HW_ERR_INVALID, "stick figure: the skeleton gives %d segments", ns);
    double t0 = w->rec[0].t, t1 = w->rec[w->nrec - 1].t;
    double fps = ANIM_FPS;
    if ((t1 - t0) * fps + 1 > ANIM_MAX_FRAMES) fps = (ANIM_MAX_FRAMES - 1) / (t1 - t0);
    int nf = (int)floor((t1 - t0) * fps + 1e-9) + 1;
    if (nf < 2) nf = 2;
    int nlegs = m->ctrl.nlegs > 0 && m->ctrl.nlegs <= 2 ? m->ctrl.nlegs : 0;
    double *mem = malloc(sizeof(double) * (size_t)nf * (size_t)(2 + 4 * ns + 4 * nlegs));
    if (!mem) return hw_errorf(err, n, HW_ERR_NOMEM, "stick figure: out of memory");
    double *t = mem, *fx = mem + nf, *seg = fx + nf, *force = seg + (size_t)nf * (size_t)(4 * ns);
    int r = 0;
    for (int i = 0; i < nf; i++) {
        double ti = i == nf - 1 ? t1 : t0 + i / fps;
        const hw_walker_sample *smp = stick_pose(sk, &g, w, ti, &r, seg + (size_t)i * (size_t)ns * 4);
        t[i] = t0 + (t1 - t0) * i / (nf - 1); /* evenly spaced: no keyTimes */
        fx[i] = smp->q[0];
        for (int l = 0; l < nlegs; l++) {
            double *o = force + ((size_t)i * (size_t)nlegs + (size_t)l) * 4;
            o[0] = isfinite(smp->cop[l]) ? smp->cop[l] : smp->q[0];
            o[1] = 0;
            o[2] = smp->grf[l][0];
            o[3] = smp->grf[l][1];
            if (!isfinite(o[2]) || !isfinite(o[3])) o[2] = o[3] = 0;
        }
    }
    const char *col[MAX_SEG];
    for (int j = 0; j < ns; j++) {
        const char *bn = sk->body[g.tb[j]].name;
        size_t L = strlen(bn);
        int leg = -1;
        for (int l = 0; l < m->ctrl.nlegs; l++) {
            size_t ll = strlen(m->ctrl.leg[l].name);
            if (L > ll + 1 && bn[L - ll - 1] == '_' && strcmp(bn + L - ll, m->ctrl.leg[l].name) == 0) leg = l;
        }
        col[j] = leg == 0 ? "#1f77b4" : leg == 1 ? "#d62728" : "#222222";
    }
    char title[160], path[2048];
    snprintf(title, sizeof title, "%s: %.2f s, %s (blue: left, red: right; green: GRF)", m->name, t1 - t0,
             hw_walker_outcome_name(w->outcome));
    hw_anim_input in = {0};
    in.nframes = nf;
    in.t = t;
    in.nseg = ns;
    in.seg = seg;
    in.seg_color = col;
    in.nforce = nlegs;
    in.force = nlegs ? force : NULL;
    in.force_scale = m->mass > 0 ? 0.5 / (m->mass * sk->gravity) : 0; /* body weight = 0.5 m */
    in.follow_x = fx;
    in.title = title;
    in.width = 720;
    in.height = 460;
    in.px_per_m = 180;
    snprintf(path, sizeof path, "%s/stick.svg", dir);
    int st = hw_anim_write(path, &in, err, n);
    free(mem);
    return st;
}

/* stick_frames.svg: 8 static frames over the last complete stride (right heel strike to the next;
 * the last 1.2 s when the run has fewer than two), labelled with their percent of the stride. */
#define NFRAMES 8
static int stick_frames(const char *dir, const hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    const hw_skeleton *sk = &m->skel;
    stick_segs g;
    int ns = g.n = hw_walker_stick_segments(sk, MAX_SEG, g.fb, g.fp, g.tb, g.tp);
    if (ns < 1) return hw_errorf(err, n, HW_ERR_INVALID, "stick frames: the skeleton gives %d segments", ns);
    double t_end = w->rec[w->nrec - 1].t, ta = fmax(w->rec[0].t, t_end - 1.2), tb_ = t_end;
    int leg = m->ctrl.nlegs > 1 ? 1 : 0, stance = m->ctrl.nmachines ? hw_ctrl_state_index(&m->ctrl, 0, "stance") : -1;
    double hs[2] = {NAN, NAN}; /* the last two right heel strikes */
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *e = &w->cd.log[i];
        if (e->machine == 0 && e->leg == leg && e->to == stance) hs[0] = hs[1], hs[1] = e->t;
    }
    int stride = isfinite(hs[0]) && isfinite(hs[1]) && hs[1] > hs[0];
    if (stride) ta = hs[0], tb_ = hs[1];
    double seg[NFRAMES * MAX_SEG * 4], ox[NFRAMES];
    const char *col[NFRAMES * MAX_SEG];
    char lab[NFRAMES][24];
    const char *labp[NFRAMES];
    int r = 0;
    for (int i = 0; i < NFRAMES; i++) {
        double ti = ta + (tb_ - ta) * i / NFRAMES;
        const hw_walker_sample *smp = stick_pose(sk, &g, w, ti, &r, seg + (size_t)i * (size_t)ns * 4);
        ox[i] = smp->q[0];
        for (int j = 0; j < ns; j++) {
            const char *bn = sk->body[g.tb[j]].name;
            size_t L = strlen(bn);
            col[i * ns + j] = L > 2 && bn[L - 2] == '_' ? (bn[L - 1] == 'r' ? "#d62728" : bn[L - 1] == 'l' ? "#1f77b4" : NULL) : NULL;
        }
        if (stride) snprintf(lab[i], sizeof lab[i], "%.0f %%", 100.0 * i / NFRAMES);
        else snprintf(lab[i], sizeof lab[i], "t = %.2f s", smp->t);
        labp[i] = lab[i];
    }
    char title[160];
    if (stride)
        snprintf(title, sizeof title, "%s: one stride, right heel strike at %.2f s to %.2f s (red: right leg)",
                 m->name, ta, tb_);
    else snprintf(title, sizeof title, "%s: the last %.2f s (red: right leg)", m->name, tb_ - ta);
    hw_frames_input in = {0};
    in.nframes = NFRAMES;
    in.nseg = ns;
    in.seg = seg;
    in.color = col;
    in.origin_x = ox;
    in.label = labp;
    in.title = title;
    in.width = 960;
    in.height = 300;
    in.ground = 1;
    char path[2048];
    snprintf(path, sizeof path, "%s/stick_frames.svg", dir);
    return hw_anim_write_frames(path, &in, err, n);
}
