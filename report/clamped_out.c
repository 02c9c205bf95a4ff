/* hillwalk — the outputs of a clamped-model fit (see report/clamped_out.h): summary.json, the
 * gait-cycle curves, the thesis figures 2-6a, 2-7, 2-8 and 2-9, the comparison with Table 2.1 and the
 * rows of Table 2.2.  Every figure goes through report/plot.h or report/anim.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/anim.h"
#include "report/clamped_out.h"
#include "report/json.h"
#include "report/plot.h"

static const char *kind_name(hw_clamped_kind k)
{
    return k == HW_CLAMPED_SEC ? "sec" : k == HW_CLAMPED_SEA ? "sea" : "ligament";
}

/* ---- figures ---------------------------------------------------------------------------------- */

static void join_path(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

/* 0, 1, .., 100 (% of the gait cycle). */
static void percent_axis(double pct[HW_REF_N])
{
    for (int i = 0; i < HW_REF_N; i++)
        pct[i] = i;
}

/* A chart over the gait cycle: x 0..100 %, y = 0 drawn. */
static void cycle_chart(hw_plot_chart *c, const char *title, const char *xlabel, const char *ylabel,
                        hw_plot_legend legend)
{
    hw_plot_chart_init(c, title, xlabel, ylabel);
    c->xlim[0] = 0;
    c->xlim[1] = 100;
    c->zero_line = 1;
    c->legend = legend;
}

/* Fig. 2-6 (a): knee moment, reference (± SD band if the data file has one), model, R². */
static int write_fig26(const char *dir, const hw_clamped_input *in, const hw_refdata *ref,
                       const hw_clamped_result *r, char *err, size_t n)
{
    double pct[HW_REF_N], sd[HW_REF_N];
    percent_axis(pct);
    char title[160], path[4096];
    snprintf(title, sizeof title, "Knee moment, reference vs clamped model (cf. thesis Fig. 2-6a): "
                                  "R\xc2\xb2 = %.3f", r->r2_knee);
    hw_plot_chart c;
    cycle_chart(&c, title, "Gait cycle (%)", "Knee moment (N m, extensor +)", HW_PLOT_LEGEND_INSIDE);
    hw_plot_series *s = hw_plot_add_series(&c, "reference (biological)", HW_REF_N, pct,
                                           in->moment[HW_CLAMPED_KNEE]);
    s->color = "#d62728";
    s->width = 2;
    if (ref->has_sd & (1u << HW_REF_KNEE_MOMENT)) {
        for (int i = 0; i < HW_REF_N; i++)
            sd[i] = ref->sd[HW_REF_KNEE_MOMENT][i] * in->mass;
        s->sd = sd;
    }
    s = hw_plot_add_series(&c, "model (SEC sum)", HW_REF_N, pct, r->M_model[HW_CLAMPED_KNEE]);
    s->color = "#2ca02c";
    s->width = 2;
    s->dash = "6,3";
    join_path(path, sizeof path, dir, "fig2_6a_knee_moment.svg");
    return hw_plot_chart_write(path, &c, 640, 400, err, n);
}

/* Fig. 2-7: potential/kinetic, elastic and total energy (variation about the mean) / (M g h_cm). */
static int write_fig27(const char *dir, const hw_clamped_input *in, const hw_clamped_result *r,
                       char *err, size_t n)
{
    double pct[HW_REF_N], cv[3][HW_REF_N];
    percent_axis(pct);
    const double norm = 1.0 / (in->mass * 9.81 * in->cm_height);
    const double *src[3] = {r->E_pk, r->E_el, r->E_tot};
    static const char *const label[3] = {"kinetic/potential (COM + segments)",
                                         "elastic (all springs)", "total"};
    static const char *const color[3] = {"#d62728", "#2ca02c", "#1f77b4"};
    char title[160], path[4096];
    snprintf(title, sizeof title, "Whole-body energy, both legs (cf. thesis Fig. 2-7): "
                                  "%%REC (Eq. 2.12) = %.1f %%", r->rec_pct);
    hw_plot_chart c;
    cycle_chart(&c, title, "Gait cycle (%)", "Energy / (M g h_cm), mean removed", HW_PLOT_LEGEND_BELOW);
    for (int k = 0; k < 3; k++) {
        double mean = 0;
        for (int i = 0; i < HW_CLAMPED_M; i++)
            mean += src[k][i];
        mean /= HW_CLAMPED_M;
        for (int i = 0; i < HW_REF_N; i++)
            cv[k][i] = (src[k][i] - mean) * norm;
        hw_plot_series *s = hw_plot_add_series(&c, label[k], HW_REF_N, pct, cv[k]);
        s->color = color[k];
        s->width = 2;
    }
    join_path(path, sizeof path, dir, "fig2_7_energies.svg");
    return hw_plot_chart_write(path, &c, 680, 420, err, n);
}

/* Fig. 2-9: per-unit power at each joint (ankle, knee, hip), with a bar row per unit for the samples
 * where the model engages it and a grey row for its muscle's EMG-on intervals. */
static int write_fig29(const char *dir, const hw_clamped_model *m, const hw_clamped_result *r,
                       char *err, size_t n)
{
    static const char *const pname[3] = {"(c) hip", "(b) knee", "(a) ankle"};
    static const int order[3] = {HW_CLAMPED_ANKLE, HW_CLAMPED_KNEE, HW_CLAMPED_HIP};
    struct {
        hw_plot_chart c[3];
        double curves[3][HW_CLAMPED_MAX_UNITS][HW_REF_N];
        char rowlab[3][HW_PLOT_MAX_ROWS][HW_NAME_MAX + 24];
    } *ws = calloc(1, sizeof *ws);
    if (!ws)
        return hw_errorf(err, n, HW_ERR_NOMEM, "fig2_9_unit_power.svg: out of memory");
    hw_plot_chart *c = ws->c;
    double(*curves)[HW_CLAMPED_MAX_UNITS][HW_REF_N] = ws->curves;
    char(*rowlab)[HW_PLOT_MAX_ROWS][HW_NAME_MAX + 24] = ws->rowlab;
    double pct[HW_REF_N];
    percent_axis(pct);
    hw_plot_figure fig;
    hw_plot_figure_init(&fig, "Unit power at each joint, engagement and EMG (cf. thesis Fig. 2-9)",
                        3, 1);
    fig.panel_w = 860;
    fig.panel_h = 360;
    for (int pi = 0; pi < 3; pi++) {
        int j = order[pi];
        hw_plot_chart *ch = &c[pi];
        cycle_chart(ch, pname[j], pi == 2 ? "Gait cycle (%)" : NULL, "Power (W)", HW_PLOT_LEGEND_RIGHT);
        int row = 0;
        for (int u = 0; u < m->nu && row + 2 <= HW_PLOT_MAX_ROWS; u++) {
            if (!m->u[u].enabled || m->u[u].arm[j] == 0)
                continue;
            const hw_clamped_unit_out *o = &r->u[u];
            int a = ch->nseries;
            for (int i = 0; i < HW_REF_N; i++)
                curves[pi][a][i] =
                    o->P[j][i] + ((j == HW_CLAMPED_ANKLE && m->u[u].junction) ? o->P[3][i] : 0);
            /* palette colour 7 is grey: keep grey for the EMG rows */
            const char *col = hw_plot_palette(u < 7 ? u : u + 1);
            hw_plot_series *s = hw_plot_add_series(ch, m->u[u].name, HW_REF_N, pct, curves[pi][a]);
            if (!s)
                break;
            s->color = col;
            s->width = 1.8;
            /* model engaged: runs of on[i] over [i, i + 1] */
            snprintf(rowlab[pi][row], sizeof rowlab[pi][row], "%s engaged", m->u[u].name);
            hw_plot_add_bar(ch, row, rowlab[pi][row], 0, 0, col); /* empty: the row keeps its label */
            for (int i = 0; i < HW_CLAMPED_M; i++) {
                if (!o->on[i] || (i > 0 && o->on[i - 1]))
                    continue;
                int e = i;
                while (e < HW_CLAMPED_M && o->on[e])
                    e++;
                if (hw_plot_add_bar(ch, row, rowlab[pi][row], i, e, col))
                    break;
            }
            row++;
            if (m->u[u].emg[0] && m->u[u].nemg > 0) {
                snprintf(rowlab[pi][row], sizeof rowlab[pi][row], "%s EMG on", m->u[u].emg);
                for (int e = 0; e < m->u[u].nemg; e++)
                    hw_plot_add_bar(ch, row, rowlab[pi][row], m->u[u].emg_on[e][0],
                                    m->u[u].emg_on[e][1], "#777");
                row++;
            }
        }
        fig.panel[pi] = ch;
    }
    char path[4096];
    join_path(path, sizeof path, dir, "fig2_9_unit_power.svg");
    int st = hw_plot_figure_write(path, &fig, err, n);
    free(ws);
    return st;
}

/* Fig. 2-8: stick figures of the reference leg at nine instants with engaged units drawn
 * (blue: spring storing / actuator absorbing, red: releasing / generating).  Drawn with the old
 * schematic geometry in px relative to the hip (y down), converted to m (y up) at SC px/m. */
#define FIG28_FRAMES 9
#define FIG28_SEG (8 + HW_CLAMPED_MAX_UNITS)
static int write_fig28(const char *dir, const hw_clamped_model *m, const hw_clamped_input *in,
                       const hw_clamped_result *r, char *err, size_t n)
{
    static const int pct[FIG28_FRAMES] = {0, 10, 40, 47, 55, 62, 70, 85, 96};
    struct {
        double seg[FIG28_FRAMES][FIG28_SEG][4];
        const char *color[FIG28_FRAMES][FIG28_SEG];
        double packed[FIG28_FRAMES * FIG28_SEG * 4];
        const char *pcol[FIG28_FRAMES * FIG28_SEG];
    } *ws = calloc(1, sizeof *ws);
    if (!ws)
        return hw_errorf(err, n, HW_ERR_NOMEM, "fig2_8_sequence.svg: out of memory");
    double(*seg)[FIG28_SEG][4] = ws->seg;
    const char *(*color)[FIG28_SEG] = ws->color;
    double *packed = ws->packed;
    const char **pcol = ws->pcol;
    double width[FIG28_SEG] = {0};
    char lab[FIG28_FRAMES][32];
    const char *labp[FIG28_FRAMES];
    const hw_anthro_leg *a = &in->anthro;
    const double sc = 150.0 / (a->length[0] + a->length[1]); /* px per m */
    const int nseg = 8 + m->nu;
    for (int k = 0; k < nseg; k++)
        width[k] = k < 8 ? 4 : (m->u[k - 8].kind == HW_CLAMPED_SEA ? 5 : 2.5);
#define PUT(k_, kk, x1_, y1_, x2_, y2_, col_)                                                      \
    do {                                                                                           \
        seg[k_][kk][0] = (x1_) / sc;                                                               \
        seg[k_][kk][1] = -(y1_) / sc;                                                              \
        seg[k_][kk][2] = (x2_) / sc;                                                               \
        seg[k_][kk][3] = -(y2_) / sc;                                                              \
        color[k_][kk] = (col_);                                                                    \
    } while (0)
    for (int k = 0; k < FIG28_FRAMES; k++) {
        int i = pct[k];
        snprintf(lab[k], sizeof lab[k], "(%d) %d%%", k + 1, i);
        labp[k] = lab[k];
        const double hx = 0, hy = 0;
        for (int kk = 0; kk < nseg; kk++)
            PUT(k, kk, (double)NAN, (double)NAN, (double)NAN, (double)NAN, NULL);
        for (int leg = 1; leg >= 0; leg--) {
            int s = leg ? (i + 50) % HW_CLAMPED_M : i;
            double th = in->theta[HW_CLAMPED_HIP][s], ps = th - in->theta[HW_CLAMPED_KNEE][s];
            double pf = ps + in->theta[HW_CLAMPED_ANKLE][s];
            double kx = hx + sc * a->length[0] * sin(th), ky = hy + sc * a->length[0] * cos(th);
            double ax = kx + sc * a->length[1] * sin(ps), ay = ky + sc * a->length[1] * cos(ps);
            double tx = ax + sc * 0.75 * a->length[2] * cos(pf),
                   ty = ay - sc * 0.75 * a->length[2] * sin(pf);
            double heelx = ax - sc * 0.25 * a->length[2] * cos(pf),
                   heely = ay + sc * 0.25 * a->length[2] * sin(pf);
            const char *col = leg ? "#bbb" : "#333";
            int b = leg ? 0 : 4; /* the other leg first: drawn behind */
            PUT(k, b + 0, hx, hy, kx, ky, col);
            PUT(k, b + 1, kx, ky, ax, ay, col);
            PUT(k, b + 2, ax, ay, tx, ty, col);
            PUT(k, b + 3, tx, ty, heelx, heely, col);
            if (leg)
                continue;
            /* units of the reference leg: a segment between two attachment points, offset to the
               unit's side (purely schematic) */
            for (int u = 0; u < m->nu; u++) {
                if (!m->u[u].enabled || !r->u[u].on[s])
                    continue;
                const hw_clamped_unit *un = &m->u[u];
                double pw = 0;
                for (int c = 0; c < 4; c++)
                    pw += r->u[u].P[c][s];
                if (un->kind == HW_CLAMPED_SEA)
                    pw = r->u[u].Pm[s];
                /* spring: delivering power to the joints = releasing (red) */
                const char *uc = pw > 0 ? "#d62728" : "#1f77b4";
                double x1, y1, x2, y2;
                double side = 1.0;
                if (un->arm[HW_CLAMPED_KNEE] != 0)
                    side = un->arm[HW_CLAMPED_KNEE] > 0 ? 1.0 : -1.0; /* extensors in front */
                else if (un->arm[HW_CLAMPED_ANKLE] != 0)
                    side = un->arm[HW_CLAMPED_ANKLE] > 0 ? -1.0 : 1.0;
                else
                    side = un->arm[HW_CLAMPED_HIP] > 0 ? -1.0 : 1.0;
                double off = 6.0 * side;
                if (un->arm[HW_CLAMPED_HIP] != 0 && un->arm[HW_CLAMPED_KNEE] != 0) {
                    x1 = hx + off; y1 = hy - 10; x2 = kx + off; y2 = ky + 12;
                } else if (un->arm[HW_CLAMPED_HIP] != 0) {
                    x1 = hx + off; y1 = hy - 18; x2 = hx + 0.4 * (kx - hx) + off;
                    y2 = hy + 0.4 * (ky - hy);
                } else if (un->arm[HW_CLAMPED_KNEE] != 0 && un->arm[HW_CLAMPED_ANKLE] != 0) {
                    x1 = hx + 0.8 * (kx - hx) + off; y1 = hy + 0.8 * (ky - hy);
                    x2 = heelx + 2 * off; y2 = heely - 6;
                } else if (un->arm[HW_CLAMPED_KNEE] != 0) {
                    x1 = hx + 0.6 * (kx - hx) + off; y1 = hy + 0.6 * (ky - hy);
                    x2 = kx + 0.2 * (ax - kx) + off; y2 = ky + 0.2 * (ay - ky);
                } else {
                    x1 = kx + 0.4 * (ax - kx) + off; y1 = ky + 0.4 * (ay - ky);
                    x2 = un->arm[HW_CLAMPED_ANKLE] > 0 ? heelx : ax + 0.5 * (tx - ax);
                    y2 = un->arm[HW_CLAMPED_ANKLE] > 0 ? heely - 4 : ay + 0.5 * (ty - ay);
                }
                PUT(k, 8 + u, x1, y1, x2, y2, uc);
            }
        }
    }
#undef PUT
    hw_frames_input fr = {.nframes = FIG28_FRAMES,
                          .nseg = nseg,
                          .title = "Walking sequence with engaged units (cf. thesis Fig. 2-8)",
                          .caption = "Reference leg dark, other leg grey. Thin lines: engaged SECs / "
                                     "stretched ligament; thick: active SEA.\nRed: delivering energy "
                                     "to the joints (spring releasing, motor generating); blue: "
                                     "absorbing (spring storing, motor braking).",
                          .label = labp,
                          .seg_width = width,
                          .width = 900,
                          .height = 215};
    /* the arrays are [frame][FIG28_SEG]: pack them to nseg per frame */
    for (int k = 0; k < FIG28_FRAMES; k++)
        for (int kk = 0; kk < nseg; kk++) {
            memcpy(&packed[((size_t)k * (size_t)nseg + (size_t)kk) * 4], seg[k][kk],
                   sizeof seg[k][kk]);
            pcol[(size_t)k * (size_t)nseg + (size_t)kk] = color[k][kk];
        }
    fr.seg = packed;
    fr.color = pcol;
    char path[4096];
    join_path(path, sizeof path, dir, "fig2_8_sequence.svg");
    int st = hw_anim_write_frames(path, &fr, err, n);
    free(ws);
    return st;
}

/* ---- CSV curves ------------------------------------------------------------------------------- */

static int write_curves(const char *dir, const hw_clamped_model *m, const hw_clamped_input *in,
                        const hw_clamped_result *r, char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "curves.csv", err, n);
    if (!f)
        return HW_ERR_IO;
    fprintf(f, "# hillwalk fit: gait-cycle curves (one leg unless noted). Angles deg (flexion/"
               "dorsiflexion +), moments N m (extensor/plantarflexor +), forces N, energies J.\n");
    fprintf(f, "percent,hip_angle_deg,knee_angle_deg,ankle_angle_deg,hip_moment_ref,"
               "knee_moment_ref,ankle_moment_ref,hip_moment_model,knee_moment_model,"
               "ankle_moment_model,achilles_force,achilles_length,com_height,com_vx,com_vy,"
               "E_pot,E_kin,E_rel_segments,E_pk,E_elastic_both_legs,E_total\n");
    for (int i = 0; i < HW_REF_N; i++) {
        fprintf(f, "%d", i);
        for (int j = 0; j < 3; j++)
            fprintf(f, ",%.4f", in->theta[j][i] / HW_DEG);
        for (int j = 0; j < 3; j++)
            fprintf(f, ",%.4f", in->moment[j][i]);
        for (int j = 0; j < 3; j++)
            fprintf(f, ",%.4f", r->M_model[j][i]);
        fprintf(f, ",%.3f,%.6f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", r->F_ach[i],
                r->x_ach[i], r->com_h[i], r->com_vx[i], r->com_vy[i], r->E_pot[i], r->E_kin[i],
                r->E_rel[i], r->E_pk[i], r->E_el[i], r->E_tot[i]);
    }
    if (fclose(f) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/curves.csv", dir);
    f = hw_open_in_dir(dir, "units.csv", err, n);
    if (!f)
        return HW_ERR_IO;
    fprintf(f, "# per-unit curves: F force (N or N m), s stretch (m or rad), E spring energy (J), "
               "M_<joint> moment (N m), P_<joint> power delivered (W; P_junction: to the Achilles "
               "junction), Pm motor power (W, + concentric), on engaged/active\n");
    fprintf(f, "unit,percent,F,s,E,M_hip,M_knee,M_ankle,P_hip,P_knee,P_ankle,P_junction,Pm,on\n");
    for (int u = 0; u < m->nu; u++) {
        if (!m->u[u].enabled)
            continue;
        const hw_clamped_unit_out *o = &r->u[u];
        for (int i = 0; i < HW_REF_N; i++)
            fprintf(f, "%s,%d,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%d\n",
                    m->u[u].name, i, o->F[i], o->s[i], o->E[i], o->M[0][i], o->M[1][i],
                    o->M[2][i], o->P[0][i], o->P[1][i], o->P[2][i], o->P[3][i], o->Pm[i],
                    o->on[i]);
    }
    if (fclose(f) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/units.csv", dir);
    return 0;
}

/* ---- summary.json ----------------------------------------------------------------------------- */

static int write_summary(const char *dir, const hw_clamped_run *o, const hw_clamped_model *m,
                         const hw_participant *pp, const hw_clamped_input *in,
                         const hw_refdata *ref, const hw_clamped_result *r,
                         const hw_clamped_fit_info *info, char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "summary.json", err, n);
    if (!f)
        return HW_ERR_IO;
    const double MgL = in->mass * 9.81 * in->leg_length;
    hw_json j;
    hw_json_init(&j, f);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "command", "hillwalk fit");
    hw_json_build(&j);
    hw_json_str(&j, "model", m->name);
    hw_json_str(&j, "model_file", o->model_file);
    hw_json_str(&j, "data_file", o->data_file);
    hw_json_str(&j, "data_source", ref->source);
    hw_json_object(&j, "participant", 0);
    hw_json_int(&j, "id", pp->id);
    hw_json_sig(&j, "mass_kg", pp->mass, 6);
    hw_json_sig(&j, "leg_length_m", pp->leg_length, 6);
    hw_json_sig(&j, "cm_height_m", pp->cm_height, 6);
    hw_json_sig(&j, "speed_table_a1_m_per_s", pp->speed, 6);
    hw_json_fixed(&j, "height_estimate_m", in->anthro.height, 4);
    hw_json_end(&j);
    hw_json_sig(&j, "speed_m_per_s", in->speed, 6);
    hw_json_sig(&j, "stride_time_s", in->stride_time, 6);
    hw_json_fixed(&j, "stride_length_m", r->stride_length, 4);
    hw_json_uint(&j, "seed", (unsigned long long)o->seed);
    hw_json_array(&j, "removed", 0);
    for (int u = 0; u < m->nu; u++)
        if (!m->u[u].enabled)
            hw_json_str(&j, NULL, m->u[u].name);
    hw_json_end(&j);
    hw_json_object(&j, "table2_1", 0);
    hw_json_sig(&j, "rk", r->r2_knee, 6);
    hw_json_sig(&j, "cmt", r->cmt, 6);
    hw_json_sig(&j, "et_k_h", r->et_k_h, 6);
    hw_json_sig(&j, "et_a_k", r->et_a_k, 6);
    hw_json_sig(&j, "rec_pct", r->rec_pct, 6);
    hw_json_sig(&j, "act_net", r->act_net, 6);
    hw_json_sig(&j, "act_pos", r->act_pos, 6);
    hw_json_sig(&j, "act_neg", r->act_neg, 6);
    hw_json_sig(&j, "ela_pos", r->ela_pos, 6);
    hw_json_end(&j);
    hw_json_object(&j, "normalisation", 0);
    hw_json_fixed(&j, "M_g_L_leg_J", MgL, 4);
    hw_json_fixed(&j, "M_g_D_N_m", in->mass * 9.81 * r->stride_length, 4);
    hw_json_str(&j, "cmt_definition", "positive motor work of the force sources of both legs over "
                                      "one stride / (M g D), D = speed * stride time");
    hw_json_sig(&j, "cmt_one_leg", r->cmt_one_leg, 6);
    hw_json_end(&j);
    hw_json_object(&j, "r2", 0);
    hw_json_sig(&j, "knee", r->r2_knee, 6);
    hw_json_sig(&j, "ankle", r->r2_ankle, 6);
    hw_json_sig(&j, "hip", r->r2_hip, 6);
    hw_json_end(&j);
    hw_json_object(&j, "work_J", 0);
    hw_json_fixed(&j, "act_pos", r->act_pos_J, 4);
    hw_json_fixed(&j, "act_neg", r->act_neg_J, 4);
    hw_json_fixed(&j, "et_k_h", r->et_k_h_J, 4);
    hw_json_fixed(&j, "et_a_k", r->et_a_k_J, 4);
    hw_json_fixed(&j, "achilles_released", r->ach_release, 4);
    static const char *const jn[3] = {"hip", "knee", "ankle"};
    hw_json_object(&j, "net_joint_reference", 0);
    for (int k = 0; k < 3; k++)
        hw_json_fixed(&j, jn[k], r->W_ref[k], 4);
    hw_json_end(&j);
    hw_json_object(&j, "net_joint_model", 0);
    for (int k = 0; k < 3; k++)
        hw_json_fixed(&j, jn[k], r->W_model[k], 4);
    hw_json_end(&j);
    hw_json_end(&j);
    hw_json_object(&j, "energetics", 0);
    hw_json_sig(&j, "rec_pct", r->rec_pct, 6);
    hw_json_fixed(&j, "W_pk_J", r->W_pk, 4);
    hw_json_fixed(&j, "W_el_J", r->W_el, 4);
    hw_json_fixed(&j, "W_tot_J", r->W_tot, 4);
    hw_json_str(&j, "com_method",
                "COM acceleration = (GRF of both legs, the second shifted by 50 %)/M - g, mean "
                "removed, integrated twice (periodic trapezoid, mean velocity removed); mean height "
                "= Table A.1 CM height; mean forward velocity = speed; segment kinetic energy about "
                "the COM from the clamped angles with Dempster/Winter segments (HAT upright, moving "
                "with the hip)");
    hw_json_end(&j);
    hw_json_object(&j, "energy_transfer_per_unit", 0);
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        const hw_clamped_unit_out *uo = &r->u[u];
        if (!un->enabled || un->kind != HW_CLAMPED_SEC || un->arm[HW_CLAMPED_KNEE] == 0 ||
            (!un->junction && un->arm[HW_CLAMPED_HIP] == 0))
            continue;
        double J = un->junction
                       ? 0.5 * ((uo->W[HW_CLAMPED_ANKLE] + uo->W[3]) - uo->W[HW_CLAMPED_KNEE])
                       : 0.5 * (uo->W[HW_CLAMPED_HIP] - uo->W[HW_CLAMPED_KNEE]);
        hw_json_object(&j, un->name, 0);
        hw_json_str(&j, "direction", un->junction ? "knee->ankle" : "knee->hip");
        hw_json_fixed(&j, "J", J, 4);
        hw_json_fixed(&j, "normalised", J / MgL, 5);
        hw_json_end(&j);
    }
    hw_json_end(&j);
    hw_json_object(&j, "feasibility", 0);
    hw_json_sig(&j, "sea_push_max", r->sea_push, 4);
    hw_json_sig(&j, "hip_moment_unmatched_Nm", r->hip_unmatched, 4);
    hw_json_end(&j);
    hw_json_object(&j, "achilles", 0);
    hw_json_fixed(&j, "k_N_per_m", r->par.k_achilles, 1);
    hw_json_fixed(&j, "rest_length_m", r->par.l_achilles, 4);
    hw_json_fixed(&j, "arm_m", r->par.r_achilles, 4);
    hw_json_sig(&j, "youngs_modulus_Pa", m->ach_Y, 6);
    hw_json_sig(&j, "csa_m2", m->ach_csa * in->mass / m->ach_csa_ref_mass, 4);
    hw_json_end(&j);
    hw_json_array(&j, "units", 1);
    int nparam = m->achilles ? 2 : 0; /* the Achilles stiffness and rest length */
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        const hw_clamped_unit_out *uo = &r->u[u];
        hw_json_object(&j, NULL, 0);
        hw_json_str(&j, "name", un->name);
        hw_json_str(&j, "kind", kind_name(un->kind));
        hw_json_bool(&j, "enabled", un->enabled);
        if (un->enabled) {
            hw_json_sig(&j, "k", r->par.k[u], 6);
            hw_json_str(&j, "k_unit", un->rotary ? "N m/rad" : "N/m");
            hw_json_sig(&j, "k_per_kg", r->par.k[u] / in->mass, 6);
            nparam++;
            if (un->kind == HW_CLAMPED_SEC) {
                hw_json_fixed(&j, "engage_pct", r->par.t0[u], 3);
                hw_json_fixed(&j, "release_pct", uo->t_release, 3);
                nparam++;
            }
            if (un->kind == HW_CLAMPED_LIGAMENT) {
                hw_json_fixed(&j, "engage_angle_deg", r->par.angle[u] / HW_DEG, 3);
                nparam++;
            }
            hw_json_array(&j, "arms_m", 0);
            for (int k = 0; k < 3; k++)
                hw_json_fixed(&j, NULL, r->par.arm[u][k], 4);
            hw_json_end(&j);
            hw_json_object(&j, "work_J", 0);
            for (int k = 0; k < 3; k++)
                hw_json_fixed(&j, jn[k], uo->W[k], 4);
            hw_json_fixed(&j, "junction", uo->W[3], 4);
            hw_json_end(&j);
            hw_json_fixed(&j, "spring_released_J", uo->E_release, 4);
            if (un->kind == HW_CLAMPED_SEA) {
                hw_json_fixed(&j, "motor_pos_J", uo->Wm_pos, 4);
                hw_json_fixed(&j, "motor_neg_J", uo->Wm_neg, 4);
            }
        }
        hw_json_end(&j);
    }
    hw_json_end(&j);
    hw_json_int(&j, "n_parameters", nparam);
    hw_json_object(&j, "fit", 0);
    hw_json_fixed(&j, "seconds", o->seconds, 3);
    hw_json_int(&j, "ga_population", m->fit.ga_pop);
    hw_json_int(&j, "ga_generations", m->fit.ga_gens);
    hw_json_int(&j, "local_max_evals", m->fit.local_evals);
    hw_json_int(&j, "local_starts", m->fit.local_starts);
    hw_json_array(&j, "steps", 0);
    for (int s = 2; s <= 5; s++) {
        hw_json_object(&j, NULL, 0);
        hw_json_int(&j, "step", s);
        hw_json_int(&j, "evals", info->evals[s]);
        hw_json_sig(&j, "ga_best", info->ga_best[s], 6);
        hw_json_sig(&j, "final", info->objective[s], 6);
        hw_json_end(&j);
    }
    hw_json_end(&j);
    hw_json_end(&j);
    hw_json_end(&j);
    int st = hw_json_finish(&j);
    if (fclose(f) != 0 && st == 0)
        st = HW_ERR_IO;
    if (st)
        return hw_errorf(err, n, st, "summary.json: %s", hw_status_string(st));
    return 0;
}

/* ---- thesis tables ---------------------------------------------------------------------------- */

int hw_clamped_thesis_row(const char *dir, const char *file, const char *key, double *vals, int max)
{
    char path[4096], line[1024];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    int got = -1;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        char *c = strchr(line, ',');
        if (!c)
            continue;
        *c = '\0';
        if (strcmp(line, key) != 0)
            continue;
        got = 0;
        char *p = c + 1;
        while (got < max) {
            char *e = NULL;
            double v = strtod(p, &e);
            vals[got++] = (e == p) ? (double)NAN : v;
            char *nc = strchr(p, ',');
            if (!nc)
                break;
            p = nc + 1;
        }
        break;
    }
    fclose(f);
    return got;
}

/* The data file has a "#! meta source=" line (the loader's default source is the file name). */
static int has_source(const hw_clamped_run *run)
{
    return run->data_source && *run->data_source && (!run->data_file || strcmp(run->data_source, run->data_file));
}

/* A short name of the data set for prose (gait/refdata.h), without quotes (it goes into a CSV cell). */
static void data_label(const hw_clamped_run *run, char *out, size_t n)
{
    hw_refdata_label(has_source(run) ? run->data_source : run->data_file, out, n);
    for (char *c = out; *c; c++)
        if (*c == '"') *c = '\'';
}

/* why with every "{ref}" replaced by the data set's name. */
static void put_why(FILE *f, const char *why, const char *label)
{
    for (const char *p = why; *p;) {
        const char *q = strstr(p, "{ref}");
        if (!q) {
            fputs(p, f);
            break;
        }
        fprintf(f, "%.*s%s", (int)(q - p), p, label);
        p = q + 5;
    }
}

int hw_clamped_write_comparison(const char *dir, const hw_clamped_run *o, const hw_clamped_result *r,
                                char *err, size_t n)
{
    double p1[9], mean[9], sd[9];
    for (int k = 0; k < 9; k++)
        p1[k] = mean[k] = sd[k] = (double)NAN;
    int a = hw_clamped_thesis_row(o->thesis_dir, "table2_1_clamped_model.csv", "1", p1, 9);
    hw_clamped_thesis_row(o->thesis_dir, "table2_1_clamped_model.csv", "mean", mean, 9);
    hw_clamped_thesis_row(o->thesis_dir, "table2_1_clamped_model.csv", "sd", sd, 9);
    if (a < 0) {
        return hw_errorf(err, n, HW_ERR_NOTFOUND, "no thesis tables in %s; comparison.md not written",
                         o->thesis_dir);
    }
    const double ours[9] = {r->r2_knee, r->cmt,     r->et_k_h,  r->et_a_k, r->rec_pct,
                            r->act_net, r->act_pos, r->act_neg, r->ela_pos};
    static const char *const names[9] = {"Rk (knee R^2, Eq. 2.5)", "cmt (Eq. 2.8)",
                                         "ET k->h (Eq. 2.7)",      "ET a-k (Eq. 2.7; + knee to ankle)",
                                         "%REC (Eq. 2.12)",        "ActNet",
                                         "ActPos",                 "ActNeg",
                                         "ElaPos"};
    static const char *const why[9] = {
        "the data ({ref}) may be smoother than one participant's mean (an ensemble average is), which "
        "helps the fit; "
        "moment arms are GH2010's, not the thesis's (unpublished) ones",
        "both legs' positive motor work / (M g D) (the thesis does not say one or two legs; one leg "
        "gives half, see summary.json cmt_one_leg); the data and speed of {ref}, not participant 1's",
        "depends on the knee-hip moment arms (thesis values unpublished; RF arms assumed) and on "
        "the hip/knee angles of {ref}; participant 1's own data are not available",
        "reported + for knee-to-ankle transfer through the gastrocnemius SEC (the thesis's "
        "direction for this column, see clamped.h); depends on the Achilles stiffness/length "
        "(scaled literature values) and the GAS arms",
        "COM motion reconstructed from the GRF of {ref} by double integration (the thesis used VICON "
        "segment positions, Eq. 2.11); our elastic energy includes every spring of both legs",
        "net = hip + ankle + model knee work; the net joint works of {ref} differ from participant 1's "
        "(16.5 J ankle, 16.9 J hip, -6.2 J knee)",
        "positive motor work of one leg's three SEAs; spring constants re-optimised on {ref}",
        "negative motor work (eccentric) of the SEAs; not minimised by the procedure, so it follows "
        "from the choice of the spring constants",
        "energy released by all springs of one leg (SECs, SEA springs, ligament, Achilles); which "
        "springs the thesis counted is not stated"};
    FILE *f = hw_open_in_dir(dir, "comparison.csv", err, n);
    FILE *g = f ? hw_open_in_dir(dir, "comparison.md", err, n) : NULL;
    if (!f || !g) {
        if (f)
            fclose(f);
        if (g)
            fclose(g);
        return HW_ERR_IO;
    }
    fprintf(f, "quantity,this_run,thesis_participant1,thesis_mean,thesis_sd,within_thesis_range,why\n");
    char label[64];
    data_label(o, label, sizeof label);
    fprintf(g, "# This run vs Endo 2012 Table 2.1\n\nData: `%s` (%s), participant %d scaling, seed %llu. "
               "Thesis columns from `%s/table2_1_clamped_model.csv` (participant 1 and the mean ± SD "
               "over nine participants). \"In range\": within the thesis's mean ± 2 SD, or within "
               "25 %% of participant 1 where no SD is given.\n\n",
            o->data_file, has_source(o) ? o->data_source : "no source line in the file", o->participant,
            (unsigned long long)o->seed, o->thesis_dir);
    fprintf(g, "| quantity | this run | thesis P1 | thesis mean ± SD | in range | why it may differ |\n"
               "|---|---|---|---|---|---|\n");
    for (int k = 0; k < 9; k++) {
        int in;
        if (isfinite(sd[k]))
            in = fabs(ours[k] - mean[k]) <= 2 * sd[k] + 1e-12;
        else
            in = fabs(ours[k] - p1[k]) <= 0.25 * fabs(p1[k]) + 1e-12;
        fprintf(f, "%s,%.4g,%.4g,%.4g,%.4g,%s,\"", names[k], ours[k], p1[k], mean[k], sd[k], in ? "yes" : "no");
        put_why(f, in ? "" : why[k], label);
        fputs("\"\n", f);
        char msd[64];
        if (isfinite(sd[k]))
            snprintf(msd, sizeof msd, "%.4g ± %.4g", mean[k], sd[k]);
        else
            snprintf(msd, sizeof msd, "%.4g (no SD printed)", mean[k]);
        fprintf(g, "| %s | %.4g | %.4g | %s | %s | ", names[k], ours[k], p1[k], msd, in ? "yes" : "**no**");
        put_why(g, in ? "" : why[k], label);
        fputs(" |\n", g);
    }
    fprintf(g, "\nNet joint works per cycle (J): reference hip %.2f, knee %.2f, ankle %.2f; model "
               "hip %.2f, knee %.2f, ankle %.2f (thesis participant 1: hip 16.9, knee -6.2, "
               "ankle 16.5).\n",
            r->W_ref[0], r->W_ref[1], r->W_ref[2], r->W_model[0], r->W_model[1], r->W_model[2]);
    int bad = fclose(f) != 0;
    bad |= fclose(g) != 0;
    if (bad)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/comparison.csv or .md", dir);
    return 0;
}

/* ---- one fit ---------------------------------------------------------------------------------- */

int hw_clamped_write_outputs(const char *dir, const hw_clamped_run *run, const hw_clamped_model *m,
                             const hw_participant *pp, const hw_clamped_input *in,
                             const hw_refdata *ref, const hw_clamped_result *r,
                             const hw_clamped_fit_info *info, char *err, size_t n)
{
    /* every file is attempted; the first failure is reported */
    char e[1024];
    int first = 0, st;
#define TRY(call)                                                                                  \
    do {                                                                                           \
        if ((st = (call)) != 0 && first == 0) {                                                    \
            first = st;                                                                            \
            snprintf(err, n, "%s", e);                                                             \
        }                                                                                          \
    } while (0)
    TRY(write_summary(dir, run, m, pp, in, ref, r, info, e, sizeof e));
    TRY(write_curves(dir, m, in, r, e, sizeof e));
    TRY(write_fig26(dir, in, ref, r, e, sizeof e));
    TRY(write_fig27(dir, in, r, e, sizeof e));
    TRY(write_fig28(dir, m, in, r, e, sizeof e));
    TRY(write_fig29(dir, m, r, e, sizeof e));
#undef TRY
    return first;
}

/* ---- Table 2.2 -------------------------------------------------------------------------------- */

int hw_clamped_table22_begin(hw_clamped_table22 *t, const char *dir, const hw_clamped_run *run,
                             char *err, size_t n)
{
    t->run = run;
    t->csv = hw_open_in_dir(dir, "table2_2.csv", err, n);
    t->md = t->csv ? hw_open_in_dir(dir, "table2_2.md", err, n) : NULL;
    if (!t->csv || !t->md) {
        if (t->csv)
            fclose(t->csv);
        t->csv = t->md = NULL;
        return HW_ERR_IO;
    }
    FILE *f = t->csv, *g = t->md;
    fprintf(f, "removed,rk,cmt,et_k_h,et_a_k,act_net,act_pos,act_neg,ela_pos,thesis_rk,thesis_cmt,"
               "thesis_et_k_h,thesis_et_a_k,thesis_act_net,thesis_act_pos,thesis_act_neg,"
               "thesis_ela_pos\n");
    fprintf(g, "# Table 2.2: component removal (this run vs thesis)\n\nEach row re-fits the model "
               "(steps 1–5, seed %llu) with one unit removed. Thesis values in parentheses "
               "(participant 1's own data; ours: `%s` with participant %d scaling).\n\n"
               "| removed | Rk | cmt | ET k→h | ET k→a | ActNet | ActPos | ActNeg | ElaPos | note |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n",
            (unsigned long long)run->seed, run->data_file, run->participant);
    return 0;
}

void hw_clamped_table22_row(hw_clamped_table22 *t, const char *removed, const hw_clamped_model *m,
                            const hw_clamped_result *r)
{
    double th[8];
    for (int q = 0; q < 8; q++)
        th[q] = (double)NAN;
    hw_clamped_thesis_row(t->run->thesis_dir, "table2_2_component_removal.csv", removed, th, 8);
    double v[8] = {r->r2_knee, r->cmt,     r->et_k_h,  r->et_a_k,
                   r->act_net, r->act_pos, r->act_neg, r->ela_pos};
    fprintf(t->csv, "%s", removed);
    for (int q = 0; q < 8; q++)
        fprintf(t->csv, ",%.4g", v[q]);
    for (int q = 0; q < 8; q++)
        fprintf(t->csv, ",%.4g", th[q]);
    fprintf(t->csv, "\n");
    fprintf(t->md, "| %s |", removed);
    for (int q = 0; q < 8; q++)
        fprintf(t->md, " %.3g (%.3g) |", v[q], th[q]);
    /* why the Rk pattern differs: who carries the knee moment where the removed unit did */
    char note[512] = "";
    if (isfinite(th[0]) && (th[0] < 0.8) != (v[0] < 0.8)) {
        size_t l = (size_t)snprintf(note, sizeof note, "Rk pattern differs; units pulling at "
                                                       "the knee at 40 %%:");
        for (int u = 0; u < m->nu; u++)
            if (m->u[u].enabled && r->u[u].on[40] && r->u[u].M[HW_CLAMPED_KNEE][40] != 0 &&
                l < sizeof note)
                l += (size_t)snprintf(note + l, sizeof note - l, " %s (on %.1f%%->%.1f%%)",
                                      m->u[u].name, r->par.t0[u], r->u[u].t_release);
    }
    fprintf(t->md, " %s |\n", note);
}

int hw_clamped_table22_end(hw_clamped_table22 *t, char *err, size_t n)
{
    int bad = fclose(t->csv) != 0;
    bad |= fclose(t->md) != 0;
    t->csv = t->md = NULL;
    return bad ? hw_errorf(err, n, HW_ERR_IO, "cannot write table2_2.csv or table2_2.md") : 0;
}
