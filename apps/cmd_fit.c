/* hillwalk fit — the kinematically clamped leg model of thesis Chapter 2 fitted to gait data.
 *
 *   hillwalk fit [--data FILE] [--participant N] [--participants FILE] [--model FILE]
 *                [--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N]
 *                [--thesis DIR] [--table2-2] --out DIR
 *
 * Writes into DIR: summary.json (every Table 2.1 number and more), curves.csv, units.csv (per-unit
 * curves), fig2_6a_knee_moment.svg, fig2_7_energies.svg, fig2_8_sequence.svg, fig2_9_unit_power.svg,
 * comparison.md/.csv (this run beside the thesis), and with --table2-2 table2_2.csv/.md.
 * Exit status: 0 ok, 1 runtime failure, 2 usage error or bad input file. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "apps/cmds.h"
#include "gait/anthro.h"
#include "gait/refdata.h"
#include "report/anim.h"
#include "report/json.h"
#include "report/plot.h"
#include "study/clamped.h"

static const char *const USAGE =
    "hillwalk fit [--data FILE] [--participant N] [--participants FILE] [--model FILE] "
    "[--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N] [--thesis DIR] "
    "[--table2-2] --out DIR";

#define MAX_REMOVE 8

typedef struct fit_opts {
    const char *data, *participants, *model, *out, *thesis;
    const char *remove[MAX_REMOVE];
    int nremove;
    int participant;
    uint64_t seed;
    int ga_pop, ga_gens, local_evals; /* -1: model file's */
    int table22;
} fit_opts;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static FILE *open_out(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "hillwalk fit: cannot write %s (%s)\n", path, strerror(errno));
    return f;
}

static const char *kind_name(hw_clamped_kind k)
{
    return k == HW_CLAMPED_SEC ? "sec" : k == HW_CLAMPED_SEA ? "sea" : "ligament";
}

/* ---- figures (report/plot.h) --------------------------------------------------------------------- */

/* Report a plot error; 0 or -1. */
static int plot_status(int st, const char *err)
{
    if (st)
        fprintf(stderr, "hillwalk fit: %s\n", err);
    return st ? -1 : 0;
}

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
                       const hw_clamped_result *r)
{
    double pct[HW_REF_N], sd[HW_REF_N];
    percent_axis(pct);
    char title[160], path[4096], err[512];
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
    return plot_status(hw_plot_chart_write(path, &c, 640, 400, err, sizeof err), err);
}

/* Fig. 2-7: potential/kinetic, elastic and total energy (variation about the mean) / (M g h_cm). */
static int write_fig27(const char *dir, const hw_clamped_input *in, const hw_clamped_result *r)
{
    double pct[HW_REF_N], cv[3][HW_REF_N];
    percent_axis(pct);
    const double norm = 1.0 / (in->mass * 9.81 * in->cm_height);
    const double *src[3] = {r->E_pk, r->E_el, r->E_tot};
    static const char *const label[3] = {"kinetic/potential (COM + segments)",
                                         "elastic (all springs)", "total"};
    static const char *const color[3] = {"#d62728", "#2ca02c", "#1f77b4"};
    char title[160], path[4096], err[512];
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
    return plot_status(hw_plot_chart_write(path, &c, 680, 420, err, sizeof err), err);
}

/* Fig. 2-9: per-unit power at each joint (ankle, knee, hip), with a bar row per unit for the samples
 * where the model engages it and a grey row for its muscle's EMG-on intervals. */
static int write_fig29(const char *dir, const hw_clamped_model *m, const hw_clamped_result *r)
{
    static const char *const pname[3] = {"(c) hip", "(b) knee", "(a) ankle"};
    static const int order[3] = {HW_CLAMPED_ANKLE, HW_CLAMPED_KNEE, HW_CLAMPED_HIP};
    static hw_plot_chart c[3];
    static double curves[3][HW_CLAMPED_MAX_UNITS][HW_REF_N];
    static char rowlab[3][HW_PLOT_MAX_ROWS][HW_NAME_MAX + 24];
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
    char path[4096], err[512];
    join_path(path, sizeof path, dir, "fig2_9_unit_power.svg");
    return plot_status(hw_plot_figure_write(path, &fig, err, sizeof err), err);
}

/* Fig. 2-8: stick figures of the reference leg at nine instants with engaged units drawn
 * (blue: spring storing / actuator absorbing, red: releasing / generating).  Drawn with the old
 * schematic geometry in px relative to the hip (y down), converted to m (y up) at SC px/m. */
#define FIG28_FRAMES 9
#define FIG28_SEG (8 + HW_CLAMPED_MAX_UNITS)
static int write_fig28(const char *dir, const hw_clamped_model *m, const hw_clamped_input *in,
                       const hw_clamped_result *r)
{
    static const int pct[FIG28_FRAMES] = {0, 10, 40, 47, 55, 62, 70, 85, 96};
    static double seg[FIG28_FRAMES][FIG28_SEG][4];
    static const char *color[FIG28_FRAMES][FIG28_SEG];
    static double width[FIG28_SEG];
    static char lab[FIG28_FRAMES][32];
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
    static double packed[FIG28_FRAMES * FIG28_SEG * 4];
    static const char *pcol[FIG28_FRAMES * FIG28_SEG];
    for (int k = 0; k < FIG28_FRAMES; k++)
        for (int kk = 0; kk < nseg; kk++) {
            memcpy(&packed[((size_t)k * (size_t)nseg + (size_t)kk) * 4], seg[k][kk],
                   sizeof seg[k][kk]);
            pcol[(size_t)k * (size_t)nseg + (size_t)kk] = color[k][kk];
        }
    fr.seg = packed;
    fr.color = pcol;
    char path[4096], err[512];
    join_path(path, sizeof path, dir, "fig2_8_sequence.svg");
    return plot_status(hw_anim_write_frames(path, &fr, err, sizeof err), err);
}

/* ---- CSV curves ------------------------------------------------------------------------------- */

static int write_curves(const char *dir, const hw_clamped_model *m, const hw_clamped_input *in,
                        const hw_clamped_result *r)
{
    FILE *f = open_out(dir, "curves.csv");
    if (!f)
        return -1;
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
    fclose(f);
    f = open_out(dir, "units.csv");
    if (!f)
        return -1;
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
    return fclose(f);
}

/* ---- summary.json ----------------------------------------------------------------------------- */

static int write_summary(const char *dir, const fit_opts *o, const hw_clamped_model *m,
                         const hw_participant *pp, const hw_clamped_input *in,
                         const hw_refdata *ref, const hw_clamped_result *r,
                         const hw_clamped_fit_info *info, double seconds)
{
    FILE *f = open_out(dir, "summary.json");
    if (!f)
        return -1;
    const double MgL = in->mass * 9.81 * in->leg_length;
    hw_json j;
    hw_json_init(&j, f);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "command", "hillwalk fit");
    hw_json_str(&j, "model", m->name);
    hw_json_str(&j, "model_file", o->model);
    hw_json_str(&j, "data_file", o->data);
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
    int nparam = 2;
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
    hw_json_fixed(&j, "seconds", seconds, 3);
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
    if (st)
        fprintf(stderr, "hillwalk fit: summary.json: %s\n", hw_status_string(st));
    return (fclose(f) || st) ? -1 : 0;
}

/* ---- thesis tables ---------------------------------------------------------------------------- */

/* Read one row (first column == key) of a thesis CSV into vals (after the key); returns count. */
static int thesis_row(const char *dir, const char *file, const char *key, double *vals, int max)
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

typedef struct cmp_row {
    const char *name, *fmt;
    double ours, thesis1, mean, sd;
    const char *why;
} cmp_row;

static int write_comparison(const char *dir, const fit_opts *o, const hw_clamped_result *r)
{
    double p1[9], mean[9], sd[9];
    for (int k = 0; k < 9; k++)
        p1[k] = mean[k] = sd[k] = (double)NAN;
    int a = thesis_row(o->thesis, "table2_1_clamped_model.csv", "1", p1, 9);
    thesis_row(o->thesis, "table2_1_clamped_model.csv", "mean", mean, 9);
    thesis_row(o->thesis, "table2_1_clamped_model.csv", "sd", sd, 9);
    if (a < 0) {
        fprintf(stderr, "hillwalk fit: note: no thesis tables in %s; comparison.md not written\n",
                o->thesis);
        return 0;
    }
    const double ours[9] = {r->r2_knee, r->cmt,     r->et_k_h,  r->et_a_k, r->rec_pct,
                            r->act_net, r->act_pos, r->act_neg, r->ela_pos};
    static const char *const names[9] = {"Rk (knee R^2, Eq. 2.5)", "cmt (Eq. 2.8)",
                                         "ET k->h (Eq. 2.7)",      "ET a-k (Eq. 2.7; + knee to ankle)",
                                         "%REC (Eq. 2.12)",        "ActNet",
                                         "ActPos",                 "ActNeg",
                                         "ElaPos"};
    static const char *const why[9] = {
        "Winter's ensemble average is smoother than one participant's mean, which helps the fit; "
        "moment arms are GH2010's, not the thesis's (unpublished) ones",
        "both legs' positive motor work / (M g D) (the thesis does not say one or two legs; one leg "
        "gives half, see summary.json cmt_one_leg); Winter's data and speed, not participant 1's",
        "depends on the knee-hip moment arms (thesis values unpublished; RF arms assumed) and on "
        "Winter's hip/knee angles; participant 1's own data are not available",
        "reported + for knee-to-ankle transfer through the gastrocnemius SEC (the thesis's "
        "direction for this column, see clamped.h); depends on the Achilles stiffness/length "
        "(scaled literature values) and the GAS arms",
        "COM motion reconstructed from Winter's GRF by double integration (the thesis used VICON "
        "segment positions, Eq. 2.11); our elastic energy includes every spring of both legs",
        "net = hip + ankle + model knee work; Winter's net joint works differ from participant 1's "
        "(16.5 J ankle, 16.9 J hip, -6.2 J knee)",
        "positive motor work of one leg's three SEAs; spring constants re-optimised on Winter data",
        "negative motor work (eccentric) of the SEAs; not minimised by the procedure, so it follows "
        "from the choice of the spring constants",
        "energy released by all springs of one leg (SECs, SEA springs, ligament, Achilles); which "
        "springs the thesis counted is not stated"};
    FILE *f = open_out(dir, "comparison.csv");
    FILE *g = open_out(dir, "comparison.md");
    if (!f || !g) {
        if (f)
            fclose(f);
        if (g)
            fclose(g);
        return -1;
    }
    fprintf(f, "quantity,this_run,thesis_participant1,thesis_mean,thesis_sd,within_thesis_range,why\n");
    fprintf(g, "# This run vs Endo 2012 Table 2.1\n\nData: `%s`, participant %d scaling, seed %llu. "
               "Thesis columns from `%s/table2_1_clamped_model.csv` (participant 1 and the mean ± SD "
               "over nine participants). \"In range\": within the thesis's mean ± 2 SD, or within "
               "25 %% of participant 1 where no SD is given.\n\n",
            o->data, o->participant, (unsigned long long)o->seed, o->thesis);
    fprintf(g, "| quantity | this run | thesis P1 | thesis mean ± SD | in range | why it may differ |\n"
               "|---|---|---|---|---|---|\n");
    for (int k = 0; k < 9; k++) {
        int in;
        if (isfinite(sd[k]))
            in = fabs(ours[k] - mean[k]) <= 2 * sd[k] + 1e-12;
        else
            in = fabs(ours[k] - p1[k]) <= 0.25 * fabs(p1[k]) + 1e-12;
        fprintf(f, "%s,%.4g,%.4g,%.4g,%.4g,%s,\"%s\"\n", names[k], ours[k], p1[k], mean[k], sd[k],
                in ? "yes" : "no", in ? "" : why[k]);
        char msd[64];
        if (isfinite(sd[k]))
            snprintf(msd, sizeof msd, "%.4g ± %.4g", mean[k], sd[k]);
        else
            snprintf(msd, sizeof msd, "%.4g (no SD printed)", mean[k]);
        fprintf(g, "| %s | %.4g | %.4g | %s | %s | %s |\n", names[k], ours[k], p1[k], msd,
                in ? "yes" : "**no**", in ? "" : why[k]);
    }
    fprintf(g, "\nNet joint works per cycle (J): reference hip %.2f, knee %.2f, ankle %.2f; model "
               "hip %.2f, knee %.2f, ankle %.2f (thesis participant 1: hip 16.9, knee -6.2, "
               "ankle 16.5).\n",
            r->W_ref[0], r->W_ref[1], r->W_ref[2], r->W_model[0], r->W_model[1], r->W_model[2]);
    fclose(f);
    return fclose(g);
}

/* ---- one fit ---------------------------------------------------------------------------------- */

static int do_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                  hw_clamped_result *r, hw_clamped_fit_info *info, double *secs)
{
    char err[512];
    double t = now_s();
    int st = hw_clamped_fit(m, in, seed, r, info, err, sizeof err);
    *secs = now_s() - t;
    if (st) {
        fprintf(stderr, "hillwalk fit: fit failed: %s\n", err);
        return st;
    }
    /* Valid but extreme model constants (e.g. an Achilles arm of 1e-300 m) can overflow; report it
     * instead of writing inf/nan into summary.json.  NaN is legitimate only for R² (a constant
     * reference moment) and %REC (no GRF). */
    const struct {
        const char *name;
        double v;
    } chk[] = {{"cmt", r->cmt},
               {"ActPos", r->act_pos},
               {"ActNeg", r->act_neg},
               {"ElaPos", r->ela_pos},
               {"ET k->h", r->et_k_h},
               {"ET a->k", r->et_a_k},
               {"Achilles energy", r->ach_release},
               {"W_tot", r->W_tot},
               {"knee R2", isnan(r->r2_knee) ? 0.0 : r->r2_knee}};
    for (size_t i = 0; i < sizeof chk / sizeof chk[0]; i++)
        if (!isfinite(chk[i].v)) {
            fprintf(stderr, "hillwalk fit: the fit gave a non-finite %s (%g); check the model "
                            "file's constants\n", chk[i].name, chk[i].v);
            return HW_ERR_NUMERIC;
        }
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit_out *o = &r->u[u];
        double s = o->E_release + o->Wm_pos + o->Wm_neg + r->par.k[u];
        for (int j = 0; j < HW_CLAMPED_NJ + 1; j++)
            s += o->W[j];
        if (m->u[u].enabled && !isfinite(s)) {
            fprintf(stderr, "hillwalk fit: the fit gave non-finite works for unit '%s'; check the "
                            "model file's constants\n", m->u[u].name);
            return HW_ERR_NUMERIC;
        }
    }
    return 0;
}

static const char *const TABLE22_UNITS[] = {"hip_ligament",       "ankle_dorsiflexor",
                                            "ankle_knee_posterior", "knee_extensor",
                                            "knee_flexor",        "knee_hip_anterior",
                                            "knee_hip_posterior"};

static int write_table22(const char *dir, const fit_opts *o, const hw_clamped_model *base,
                         const hw_clamped_input *in, const hw_clamped_result *full)
{
    FILE *f = open_out(dir, "table2_2.csv");
    FILE *g = open_out(dir, "table2_2.md");
    if (!f || !g) {
        if (f)
            fclose(f);
        if (g)
            fclose(g);
        return 1;
    }
    fprintf(f, "removed,rk,cmt,et_k_h,et_a_k,act_net,act_pos,act_neg,ela_pos,thesis_rk,thesis_cmt,"
               "thesis_et_k_h,thesis_et_a_k,thesis_act_net,thesis_act_pos,thesis_act_neg,"
               "thesis_ela_pos\n");
    fprintf(g, "# Table 2.2: component removal (this run vs thesis)\n\nEach row re-fits the model "
               "(steps 1–5, seed %llu) with one unit removed. Thesis values in parentheses "
               "(participant 1's own data; ours: `%s` with participant %d scaling).\n\n"
               "| removed | Rk | cmt | ET k→h | ET k→a | ActNet | ActPos | ActNeg | ElaPos | note |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n",
            (unsigned long long)o->seed, o->data, o->participant);
    static hw_clamped_result r;
    int st = 0;
    for (int k = -1; k < 7 && !st; k++) {
        const char *name = k < 0 ? "none" : TABLE22_UNITS[k];
        hw_clamped_model m = *base;
        char err[512];
        const hw_clamped_result *rr = full;
        if (k >= 0) {
            if (hw_clamped_remove(&m, name, err, sizeof err)) {
                fprintf(stderr, "hillwalk fit: --table2-2: %s (skipped)\n", err);
                continue;
            }
            hw_clamped_fit_info info;
            double secs;
            if ((st = do_fit(&m, in, o->seed, &r, &info, &secs)))
                break;
            rr = &r;
        }
        double th[8];
        for (int q = 0; q < 8; q++)
            th[q] = (double)NAN;
        thesis_row(o->thesis, "table2_2_component_removal.csv", name, th, 8);
        double v[8] = {rr->r2_knee, rr->cmt,     rr->et_k_h,  rr->et_a_k,
                       rr->act_net, rr->act_pos, rr->act_neg, rr->ela_pos};
        fprintf(f, "%s", name);
        for (int q = 0; q < 8; q++)
            fprintf(f, ",%.4g", v[q]);
        for (int q = 0; q < 8; q++)
            fprintf(f, ",%.4g", th[q]);
        fprintf(f, "\n");
        fprintf(g, "| %s |", name);
        for (int q = 0; q < 8; q++)
            fprintf(g, " %.3g (%.3g) |", v[q], th[q]);
        /* why the Rk pattern differs: who carries the knee moment where the removed unit did */
        char note[512] = "";
        if (isfinite(th[0]) && (th[0] < 0.8) != (v[0] < 0.8)) {
            size_t l = (size_t)snprintf(note, sizeof note, "Rk pattern differs; units pulling at "
                                                           "the knee at 40 %%:");
            for (int u = 0; u < m.nu; u++)
                if (m.u[u].enabled && rr->u[u].on[40] && rr->u[u].M[HW_CLAMPED_KNEE][40] != 0 &&
                    l < sizeof note)
                    l += (size_t)snprintf(note + l, sizeof note - l, " %s (on %.1f%%->%.1f%%)",
                                          m.u[u].name, rr->par.t0[u], rr->u[u].t_release);
        }
        fprintf(g, " %s |\n", note);
        fprintf(stderr, "hillwalk fit: table 2.2: removed %-22s Rk %.3f  cmt %.4f\n", name,
                rr->r2_knee, rr->cmt);
    }
    fclose(f);
    fclose(g);
    return st ? 1 : 0;
}

/* ---- CLI -------------------------------------------------------------------------------------- */

int hw_cmd_fit(int argc, char **argv)
{
    fit_opts o = {.data = "data/reference/winter1991_normal.csv",
                  .participants = "data/participants.csv",
                  .model = "data/models/endo2012_clamped.yaml",
                  .thesis = "data/endo2012",
                  .participant = 1,
                  .seed = 1,
                  .ga_pop = -1,
                  .ga_gens = -1,
                  .local_evals = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        long v = 0;
        if (strcmp(a, "--table2-2") == 0) {
            o.table22 = 1;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s\n", USAGE);
            return 0;
        }
        if (!has)
            return hw_cmd_usage_error("fit", USAGE, "option '%s' needs a value or is unknown", a);
        const char *val = argv[++i];
        if (strcmp(a, "--data") == 0)
            o.data = val;
        else if (strcmp(a, "--participants") == 0)
            o.participants = val;
        else if (strcmp(a, "--model") == 0)
            o.model = val;
        else if (strcmp(a, "--out") == 0)
            o.out = val;
        else if (strcmp(a, "--thesis") == 0)
            o.thesis = val;
        else if (strcmp(a, "--remove") == 0) {
            if (o.nremove >= MAX_REMOVE)
                return hw_cmd_usage_error("fit", USAGE, "at most %d --remove options", MAX_REMOVE);
            o.remove[o.nremove++] = val;
        } else if (strcmp(a, "--participant") == 0) {
            if (hw_cmd_parse_long(val, 1, HW_MAX_PARTICIPANTS, &v))
                return hw_cmd_usage_error("fit", USAGE, "--participant '%s': expected 1..%d", val,
                                          HW_MAX_PARTICIPANTS);
            o.participant = (int)v;
        } else if (strcmp(a, "--seed") == 0) {
            char *e = NULL;
            errno = 0;
            unsigned long long s = strtoull(val, &e, 10);
            if (errno || e == val || *e || val[0] == '-')
                return hw_cmd_usage_error("fit", USAGE, "--seed '%s': expected an unsigned integer",
                                          val);
            o.seed = (uint64_t)s;
        } else if (strcmp(a, "--ga-pop") == 0) {
            if (hw_cmd_parse_long(val, 4, 100000, &v) || v % 2)
                return hw_cmd_usage_error("fit", USAGE, "--ga-pop '%s': expected an even number >= 4",
                                          val);
            o.ga_pop = (int)v;
        } else if (strcmp(a, "--ga-gens") == 0) {
            if (hw_cmd_parse_long(val, 0, 1000000, &v))
                return hw_cmd_usage_error("fit", USAGE, "--ga-gens '%s': expected >= 0", val);
            o.ga_gens = (int)v;
        } else if (strcmp(a, "--local-evals") == 0) {
            if (hw_cmd_parse_long(val, 0, 10000000, &v))
                return hw_cmd_usage_error("fit", USAGE, "--local-evals '%s': expected >= 0", val);
            o.local_evals = (int)v;
        } else {
            return hw_cmd_usage_error("fit", USAGE, "unknown option '%s'", a);
        }
    }
    if (!o.out)
        return hw_cmd_usage_error("fit", USAGE, "--out DIR is required");

    char err[1024];
    static hw_refdata ref;
    if (hw_refdata_load(&ref, o.data, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    if (hw_anthro_participants_load(o.participants, pp, HW_MAX_PARTICIPANTS, &np, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    const hw_participant *part = NULL;
    for (int k = 0; k < np; k++)
        if (pp[k].id == o.participant)
            part = &pp[k];
    if (!part)
        return hw_cmd_usage_error("fit", USAGE, "participant %d not in %s (%d participants)",
                                  o.participant, o.participants, np);
    static hw_clamped_model m;
    if (hw_clamped_load(&m, o.model, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    for (int k = 0; k < o.nremove; k++)
        if (hw_clamped_remove(&m, o.remove[k], err, sizeof err))
            return hw_cmd_usage_error("fit", USAGE, "--remove: %s", err);
    if (o.ga_pop > 0)
        m.fit.ga_pop = o.ga_pop;
    if (o.ga_gens >= 0)
        m.fit.ga_gens = o.ga_gens;
    if (o.local_evals >= 0)
        m.fit.local_evals = o.local_evals;
    static hw_clamped_input in;
    if (hw_clamped_input_from_ref(&in, &ref, part, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    if (hw_mkdirs(o.out)) {
        fprintf(stderr, "hillwalk fit: cannot create %s (%s)\n", o.out, strerror(errno));
        return 1;
    }
    static hw_clamped_result r;
    hw_clamped_fit_info info;
    double secs = 0;
    if (do_fit(&m, &in, o.seed, &r, &info, &secs))
        return 1;
    int bad = 0;
    bad |= write_summary(o.out, &o, &m, part, &in, &ref, &r, &info, secs) != 0;
    bad |= write_curves(o.out, &m, &in, &r) != 0;
    bad |= write_fig26(o.out, &in, &ref, &r) != 0;
    bad |= write_fig27(o.out, &in, &r) != 0;
    bad |= write_fig28(o.out, &m, &in, &r) != 0;
    bad |= write_fig29(o.out, &m, &r) != 0;
    bad |= write_comparison(o.out, &o, &r) != 0;
    if (bad)
        return 1;
    printf("hillwalk fit: %s, participant %d, seed %llu: knee R2 %.3f, cmt %.4f, %%REC %.1f, "
           "ET k->h %.4f, ET a->k %.4f, ActNet %.4f, ActPos %.4f, ActNeg %.4f, ElaPos %.4f "
           "(%.2f s) -> %s\n",
           ref.source[0] ? o.data : o.data, o.participant, (unsigned long long)o.seed, r.r2_knee,
           r.cmt, r.rec_pct, r.et_k_h, r.et_a_k, r.act_net, r.act_pos, r.act_neg, r.ela_pos, secs,
           o.out);
    if (o.table22 && write_table22(o.out, &o, &m, &in, &r))
        return 1;
    return 0;
}
