/* hillwalk — the Chapter 3 figures of a walker run and of a study (report/ch3_out.h):
 *   fig3_7_angles.svg   ankle, knee, hip angle (rad) over the gait cycle, mean ± SD vs the reference
 *   fig3_8_states.svg   the ankle, knee and hip machines of the right leg over a 3 s window (the
 *                       thesis's 9.5–12.5 s when the run covers it, else its last 3 s) with the
 *                       seven events numbered (1) HS, (2) FF, (3) max stance knee flexion,
 *                       (4) contralateral HS, (5) TO, (6) knee reaches θ_k, (7) max knee extension
 *   fig3_9_torques.svg  joint moments (N·m), mean ± SD vs the reference
 *   fig3_10_grf.svg     stance GRF ÷ BW (0 to toe-off) with the toe-off percent
 *   fig3_5_walkers.svg  a study's walkers on the R–COT plane (hw_ch3_fig3_5)
 * The events are read from the walker's event log (w->cd.log): HS, FF and TO are the ankle
 * machine's touchdown, flat_foot and liftoff transitions (the first machine's when the model has no
 * machine named "ankle"), (3) and (7) the knee machine's q_min transitions in stance and q_max in
 * swing, (6) its reference crossings (q_up, q_down, or entered with a guard). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/ch3_internal.h"
#include "report/plot.h"

#define DEG (3.14159265358979323846 / 180.0)

static double toe_off_pct(const double *fy)
{
    for (int p = 20; p < HW_GAIT_POINTS; p++)
        if (isfinite(fy[p]) && fy[p] < 0.02)
            return p;
    return NAN;
}

static int find_machine(const hw_ctrl *c, const char *name)
{
    for (int i = 0; i < c->nmachines; i++)
        if (strcmp(c->machine[i].name, name) == 0)
            return i;
    return -1;
}

/* Three gait-cycle panels (ankle, knee, hip) of mean ± SD scaled by `scale`, the reference dashed. */
static int cycle_figure(const char *path, const char *title, const char *ylab, const double (*mean)[HW_GAIT_POINTS],
                        const double (*sd)[HW_GAIT_POINTS], const double (*ref)[HW_GAIT_POINTS], int have_ref,
                        const double *R, double scale, const char *ref_label, char *err, size_t n)
{
    static const char *const jn[3] = {"Ankle", "Knee", "Hip"};
    double pct[HW_GAIT_POINTS], y[3][HW_GAIT_POINTS], s[3][HW_GAIT_POINTS], yr[3][HW_GAIT_POINTS];
    char pt[3][64];
    hw_plot_chart c[3];
    hw_plot_figure f;
    hw_plot_figure_init(&f, title, 1, 3);
    f.panel_w = 400;
    f.panel_h = 320;
    for (int p = 0; p < HW_GAIT_POINTS; p++)
        pct[p] = p;
    for (int k = 0; k < 3; k++) {
        const int j = 2 - k; /* the summary's order is hip, knee, ankle */
        for (int p = 0; p < HW_GAIT_POINTS; p++) {
            y[k][p] = scale * mean[j][p];
            s[k][p] = scale * sd[j][p];
            yr[k][p] = scale * ref[j][p];
        }
        if (isfinite(R[j]))
            snprintf(pt[k], sizeof pt[k], "%s (R = %.2f)", jn[k], R[j]);
        else
            snprintf(pt[k], sizeof pt[k], "%s", jn[k]);
        hw_plot_chart_init(&c[k], pt[k], "Gait cycle (%)", ylab);
        c[k].xlim[0] = 0;
        c[k].xlim[1] = 100;
        c[k].zero_line = 1;
        c[k].legend = k ? HW_PLOT_LEGEND_NONE : HW_PLOT_LEGEND_BELOW;
        hw_plot_series *m = hw_plot_add_series(&c[k], "model (mean ± SD)", HW_GAIT_POINTS, pct, y[k]);
        if (m) {
            m->sd = s[k];
            m->color = "#d62728";
        }
        if (have_ref) {
            hw_plot_series *r = hw_plot_add_series(&c[k], ref_label, HW_GAIT_POINTS, pct, yr[k]);
            if (r) {
                r->color = "#333333";
                r->dash = "6,3";
            }
        }
        f.panel[k] = &c[k];
    }
    return hw_plot_figure_write(path, &f, err, n);
}

static int grf_figure(const char *path, const hw_ch3_input *in, const char *ref_label, char *err, size_t n)
{
    const hw_gait_summary *g = in->g;
    const double grav = in->w->m->skel.gravity;
    const double to = toe_off_pct(g->grf_mean[1]);
    int have_ref = in->ref && ((in->ref->has >> HW_REF_GRF_Y) & 1) && ((in->ref->has >> HW_REF_GRF_X) & 1);
    double pct[HW_GAIT_POINTS], ref[2][HW_GAIT_POINTS];
    for (int p = 0; p < HW_GAIT_POINTS; p++) {
        pct[p] = p;
        for (int k = 0; k < 2 && have_ref; k++)
            ref[k][p] = in->ref->v[k ? HW_REF_GRF_Y : HW_REF_GRF_X][p] / grav;
    }
    const double to_ref = have_ref ? toe_off_pct(ref[1]) : (double)NAN;
    const int np = isfinite(to) ? (int)to + 1 : HW_GAIT_POINTS;
    char title[160];
    snprintf(title, sizeof title, "Stance ground reaction force, right leg (toe-off at %.0f %% of the cycle; reference %.0f %%)",
             to, to_ref);
    hw_plot_chart c;
    hw_plot_chart_init(&c, title, "Gait cycle (%)", "GRF / body weight");
    c.xlim[0] = 0;
    c.xlim[1] = isfinite(to) ? fmax(to, isfinite(to_ref) ? to_ref : 0) + 5 : 100;
    c.zero_line = 1;
    c.legend = HW_PLOT_LEGEND_BELOW;
    static const char *const lab[2] = {"horizontal (forward +)", "vertical"};
    for (int k = 1; k >= 0; k--) {
        hw_plot_series *s = hw_plot_add_series(&c, lab[k], np, pct, g->grf_mean[k]);
        if (s) {
            s->sd = g->grf_sd[k];
            s->color = k ? "#d62728" : "#1f77b4";
        }
        if (have_ref) {
            char rl[128];
            snprintf(rl, sizeof rl, "%s, %s", ref_label, lab[k]);
            hw_plot_series *r = hw_plot_add_series(&c, "", isfinite(to_ref) ? (int)to_ref + 1 : HW_GAIT_POINTS,
                                                    pct, ref[k]);
            if (r) {
                r->color = k ? "#d62728" : "#1f77b4";
                r->dash = "6,3";
                r->label = k ? "reference (dashed)" : "";
            }
        }
    }
    if (isfinite(to))
        hw_plot_add_marker(&c, to, "TO", "#d62728");
    if (isfinite(to_ref))
        hw_plot_add_marker(&c, to_ref, "TO ref", "#333333");
    return hw_plot_chart_write(path, &c, 760, 420, err, n);
}

/* Fig. 3-8: one row per machine (ankle, knee, hip, or every machine if the model has none of
 * those) of the right leg. */
static int states_figure(const char *path, const hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    const hw_ctrl *c = &m->ctrl;
    if (c->nmachines < 1 || w->nrec < 2)
        return 0;
    const int leg = c->nlegs > 1 ? 1 : 0, contra = c->nlegs > 1 ? 0 : -1;
    int rows[3], nrows = 0;
    static const char *const want[3] = {"ankle", "knee", "hip"};
    for (int i = 0; i < 3; i++)
        if ((rows[nrows] = find_machine(c, want[i])) >= 0)
            nrows++;
    if (nrows == 0)
        for (int i = 0; i < c->nmachines && i < 3; i++)
            rows[nrows++] = i;
    const int ank = find_machine(c, "ankle") >= 0 ? find_machine(c, "ankle") : 0, knee = find_machine(c, "knee");
    const double t_end = w->rec[w->nrec - 1].t, t_start = w->rec[0].t;
    double t0 = 9.5, t1 = 12.5;
    if (t_end < t1) {
        t1 = t_end;
        t0 = fmax(t_start, t1 - 3.0);
    }
    hw_plot_timeline tl;
    memset(&tl, 0, sizeof tl);
    char rowl[3][2 * HW_NAME_MAX + 4], statel[HW_PLOT_MAX_STATES][2 * HW_NAME_MAX + 4];
    int state0[3];
    for (int r = 0; r < nrows; r++) {
        const hw_ctrl_machine *mc = &c->machine[rows[r]];
        state0[r] = tl.nstates;
        for (int s = 0; s < mc->nstates && tl.nstates < HW_PLOT_MAX_STATES; s++) {
            snprintf(statel[tl.nstates], sizeof statel[0], "%s: %s", mc->name, mc->state[s]);
            tl.state_label[tl.nstates] = statel[tl.nstates];
            tl.nstates++;
        }
        snprintf(rowl[r], sizeof rowl[0], "%s %s", mc->name, mc->per_leg ? c->leg[leg].name : "");
        tl.row_label[r] = rowl[r];
    }
    tl.nrows = nrows;
    hw_plot_interval *iv = malloc(sizeof *iv * (size_t)(w->cd.nlog + nrows));
    if (!iv)
        return hw_errorf(err, n, HW_ERR_NOMEM, "fig. 3-8: out of memory");
    int niv = 0;
    for (int r = 0; r < nrows; r++) {
        const int mi = rows[r];
        int cur = c->machine[mi].initial[leg];
        double from = t_start;
        for (int i = 0; i <= w->cd.nlog; i++) {
            const hw_ctrl_record *e = i < w->cd.nlog ? &w->cd.log[i] : NULL;
            if (e && (e->machine != mi || (c->machine[mi].per_leg && e->leg != leg)))
                continue;
            double to = e ? fmin(e->t, t1) : t1;
            int gs = state0[r] + cur;
            if (to > t0 && to > from && cur >= 0 && gs < tl.nstates && from < t1)
                iv[niv++] = (hw_plot_interval){fmax(from, t0), to, r, gs};
            if (e)
                cur = e->to, from = e->t;
        }
    }
    tl.iv = iv;
    tl.niv = niv;
    hw_plot_chart ch;
    hw_plot_chart_init(&ch, "State machines, right leg; events (1) HS (2) FF (3) max stance knee flexion "
                            "(4) contralateral HS (5) TO (6) knee reaches theta_k (7) max knee extension",
                       "Time (s)", NULL);
    ch.timeline = &tl;
    ch.legend = HW_PLOT_LEGEND_RIGHT;
    ch.xlim[0] = t0;
    ch.xlim[1] = t1;
    static const char *const evl[8] = {"", "1", "2", "3", "4", "5", "6", "7"};
    int stance = 0;
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *e = &w->cd.log[i];
        int k = 0;
        if (e->machine == ank && e->leg == leg) {
            if (e->event == HW_EV_TOUCHDOWN || e->event == HW_EV_HEEL_STRIKE)
                k = 1, stance = 1;
            else if (e->event == HW_EV_FLAT_FOOT)
                k = 2;
            else if (e->event == HW_EV_LIFTOFF)
                k = 5, stance = 0;
        } else if (e->machine == ank && e->leg == contra &&
                   (e->event == HW_EV_TOUCHDOWN || e->event == HW_EV_HEEL_STRIKE)) {
            k = 4;
        } else if (e->machine == knee && e->leg == leg) {
            if (e->event == HW_EV_Q_MIN && stance)
                k = 3;
            else if (e->event == HW_EV_Q_MAX && !stance)
                k = 7;
            else if (e->event == HW_EV_Q_UP || e->event == HW_EV_Q_DOWN || e->event == HW_EV_ENTERED)
                k = 6;
        }
        if (k && e->t >= t0 && e->t <= t1)
            hw_plot_add_marker(&ch, e->t, evl[k], k == 4 ? "#1f77b4" : "#555555");
    }
    int st = hw_plot_chart_write(path, &ch, 1000, 140 + 50.0 * nrows, err, n);
    free(iv);
    return st;
}

int hw_ch3_figures(const char *dir, const hw_ch3_input *in, char *err, size_t n)
{
    const hw_gait_summary *g = in->g;
    char path[4096], rname[64];
    int st;
    hw_refdata_label(in->ref ? in->ref->source : NULL, rname, sizeof rname);
    if (g->strides_used > 0) {
        snprintf(path, sizeof path, "%s/fig3_7_angles.svg", dir);
        if ((st = cycle_figure(path, "Fig. 3-7: joint angles, right leg (flexion +, ankle dorsiflexion +)",
                               "Angle (rad)", g->angle_mean, g->angle_sd, g->ref_angle, g->have_ref, g->R_angle,
                               DEG, rname, err, n)) != 0)
            return st;
        snprintf(path, sizeof path, "%s/fig3_9_torques.svg", dir);
        if ((st = cycle_figure(path, "Fig. 3-9: internal joint moments, right leg (extensor / plantarflexor +)",
                               "Moment (N m)", g->moment_mean, g->moment_sd, g->ref_moment, g->have_ref,
                               g->R_moment, in->w->m->mass, rname, err, n)) != 0)
            return st;
        snprintf(path, sizeof path, "%s/fig3_10_grf.svg", dir);
        if ((st = grf_figure(path, in, rname, err, n)) != 0)
            return st;
    }
    snprintf(path, sizeof path, "%s/fig3_8_states.svg", dir);
    return states_figure(path, in->w, err, n);
}

/* Column index of name in a CSV header line (modified in place), or -1. */
static int column(char *hdr, const char *name)
{
    int k = 0;
    for (char *tok = hdr; tok; k++) {
        char *nx = strchr(tok, ',');
        size_t L = nx ? (size_t)(nx - tok) : strcspn(tok, "\r\n");
        if (strlen(name) == L && strncmp(tok, name, L) == 0)
            return k;
        tok = nx ? nx + 1 : NULL;
    }
    return -1;
}

static double field(const char *line, int col)
{
    const char *p = line;
    for (int k = 0; k < col && p; k++)
        if ((p = strchr(p, ',')) != NULL)
            p++;
    if (!p)
        return NAN;
    char *e;
    double v = strtod(p, &e);
    return e == p ? (double)NAN : v;
}

int hw_ch3_fig3_5(const char *dir, const char *archive_csv, double cot_lo, double cot_hi,
                  hw_ch3_point optimum, hw_ch3_point gh2010, char *err, size_t n)
{
    FILE *f = fopen(archive_csv, "r");
    if (!f)
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", archive_csv, strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    int cR = -1, cC = -1, lineno = 0, np = 0, capp = 0, st = 0;
    double *xs = NULL, *ys = NULL;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        if (lineno == 1) {
            char *h1 = strdup(line), *h2 = strdup(line);
            cR = h1 ? column(h1, "R_mean") : -1;
            cC = h2 ? column(h2, "cot_metab") : -1;
            free(h1);
            free(h2);
            if (cR < 0 || cC < 0) {
                st = hw_errorf(err, n, HW_ERR_PARSE, "%s:1: expected a header with the columns R_mean and "
                               "cot_metab (a study's archive.csv)", archive_csv);
                break;
            }
            continue;
        }
        double R = field(line, cR), c = field(line, cC);
        if (!isfinite(R) || !isfinite(c))
            continue;
        if (np == capp) {
            capp = capp ? 2 * capp : 256;
            double *a = realloc(xs, sizeof *xs * (size_t)capp), *b = a ? realloc(ys, sizeof *ys * (size_t)capp) : NULL;
            if (a)
                xs = a;
            if (!b) {
                st = hw_errorf(err, n, HW_ERR_NOMEM, "fig. 3-5: out of memory");
                break;
            }
            ys = b;
        }
        xs[np] = R, ys[np] = c, np++;
    }
    free(line);
    fclose(f);
    if (st == 0 && lineno == 0)
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s:1: empty file; expected a study's archive.csv", archive_csv);
    char path[4096];
    FILE *csv = NULL;
    if (st == 0) {
        snprintf(path, sizeof path, "%s/fig3_5_walkers.csv", dir);
        if (!(csv = fopen(path, "w")))
            st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    }
    if (st == 0) {
        fprintf(csv, "# Fig. 3-5: walkers on the R-COT plane; human COT band [%g, %g]\nkind,R_mean,cot_metab\n",
                cot_lo, cot_hi);
        for (int i = 0; i < np; i++)
            fprintf(csv, "walker,%.10g,%.10g\n", xs[i], ys[i]);
        fprintf(csv, "optimum,%.10g,%.10g\ngh2010,%.10g,%.10g\n", optimum.R, optimum.cot, gh2010.R, gh2010.cot);
        if (fclose(csv) != 0)
            st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    }
    if (st == 0) {
        hw_plot_chart c;
        char title[160];
        snprintf(title, sizeof title, "Fig. 3-5: %d walkers of the study; human COT band %g-%g (grey)", np, cot_lo, cot_hi);
        hw_plot_chart_init(&c, title, "R (mean of ankle, knee, hip angle R)", "Metabolic COT");
        c.legend = HW_PLOT_LEGEND_BELOW;
        double lo = 1.0, hi = 0.0;
        for (int i = 0; i < np; i++)
            lo = fmin(lo, xs[i]), hi = fmax(hi, xs[i]);
        if (isfinite(gh2010.R))
            lo = fmin(lo, gh2010.R), hi = fmax(hi, gh2010.R);
        if (!(hi > lo))
            lo = 0.7, hi = 1.0;
        const double bx[2] = {lo, hi}, blo[2] = {cot_lo, cot_lo}, bhi[2] = {cot_hi, cot_hi};
        hw_plot_series *s;
        if ((s = hw_plot_add_series(&c, "human COT band", 2, bx, blo)))
            s->color = "#999999", s->dash = "4,3";
        if ((s = hw_plot_add_series(&c, "", 2, bx, bhi)))
            s->color = "#999999", s->dash = "4,3";
        if (np > 0 && (s = hw_plot_add_series(&c, "walkers", np, xs, ys)))
            s->style = HW_PLOT_MARKS, s->color = "#1f77b4", s->mark_radius = 2;
        if (isfinite(optimum.R) && isfinite(optimum.cot) &&
            (s = hw_plot_add_series(&c, "optimum", 1, &optimum.R, &optimum.cot)))
            s->style = HW_PLOT_MARKS, s->color = "#d62728", s->mark_radius = 6;
        if (isfinite(gh2010.R) && isfinite(gh2010.cot) &&
            (s = hw_plot_add_series(&c, "GH2010 walker (same measures)", 1, &gh2010.R, &gh2010.cot)))
            s->style = HW_PLOT_MARKS, s->color = "#2ca02c", s->mark_radius = 6;
        snprintf(path, sizeof path, "%s/fig3_5_walkers.svg", dir);
        st = hw_plot_chart_write(path, &c, 720, 520, err, n);
    }
    free(xs);
    free(ys);
    return st;
}
