/* hillwalk — the clamped fit over the participants (see report/clamped_table.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/clamped_table.h"
#include "report/plot.h"

#define NCOL 9

static const char *const COLS[NCOL] = {"rk", "cmt", "et_k_h", "et_a_k", "rec_pct",
                                       "act_net", "act_pos", "act_neg", "ela_pos"};
static const char *const HEAD[NCOL] = {"Rk", "cmt", "ET k→h", "ET a→k", "%REC",
                                       "ActNet", "ActPos", "ActNeg", "ElaPos"};

/* Why the spread is what it is: said in every cohort table. */
static const char *const SCALING_NOTE =
    "The participants' own gait curves are not public: every participant's fit uses the same "
    "reference data (per kg), scaled to that participant's mass, leg length, centre-of-mass height "
    "and speed of Table A.1. The spread of our columns therefore comes from scaling alone, while "
    "the thesis's spread includes nine people's different gaits.";

static void measures(const hw_clamped_result *r, double v[NCOL])
{
    const double x[NCOL] = {r->r2_knee, r->cmt,     r->et_k_h,  r->et_a_k, r->rec_pct,
                            r->act_net, r->act_pos, r->act_neg, r->ela_pos};
    memcpy(v, x, sizeof x);
}

/* Mean and sample SD (n − 1, as the thesis's tables) of the finite values. */
static void mean_sd(const double *v, int n, double *mean, double *sd)
{
    double s = 0, q = 0;
    int k = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) {
            s += v[i];
            k++;
        }
    *mean = k ? s / k : (double)NAN;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i]))
            q += (v[i] - *mean) * (v[i] - *mean);
    *sd = k > 1 ? sqrt(q / (k - 1)) : (double)NAN;
}

static int close_both(FILE *f, FILE *g, const char *dir, const char *what, char *err, size_t n)
{
    int bad = 0;
    if (f)
        bad |= fclose(f) != 0;
    if (g)
        bad |= fclose(g) != 0;
    return bad ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s/%s", dir, what) : 0;
}

static void fmt_msd(char *b, size_t n, double m, double sd, int dec)
{
    if (isfinite(sd))
        snprintf(b, n, "%.*f ± %.*f", dec, m, dec, sd);
    else
        snprintf(b, n, "%.*f", dec, m);
}

static int decimals(int col)
{
    return col == 4 ? 1 : (col == 0 ? 3 : 4);
}

static int write_table21(const char *dir, const hw_clamped_run *run, const hw_clamped_cohort *c,
                         char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "comparison.csv", err, n);
    FILE *g = f ? hw_open_in_dir(dir, "comparison.md", err, n) : NULL;
    if (!f || !g) {
        close_both(f, g, dir, "comparison", err, n);
        return HW_ERR_IO;
    }
    double v[HW_MAX_PARTICIPANTS][NCOL], col[HW_MAX_PARTICIPANTS];
    fprintf(f, "participant");
    for (int k = 0; k < NCOL; k++)
        fprintf(f, ",%s,thesis_%s", COLS[k], COLS[k]);
    fprintf(f, "\n");
    fprintf(g, "# Table 2.1 over the participants (this fit vs Endo 2012)\n\n"
               "Model `%s`, data `%s`, seed %llu, thesis values from `%s/table2_1_clamped_model.csv` "
               "(in parentheses). Mean ± SD: sample SD (n − 1) over the participants, as the "
               "thesis.\n\n**%s**\n\n| participant |",
            run->model_file, run->data_file, (unsigned long long)run->seed, run->thesis_dir,
            SCALING_NOTE);
    for (int k = 0; k < NCOL; k++)
        fprintf(g, " %s |", HEAD[k]);
    fprintf(g, "\n|---|");
    for (int k = 0; k < NCOL; k++)
        fprintf(g, "---|");
    fprintf(g, "\n");
    for (int p = 0; p < c->np; p++) {
        double th[NCOL];
        char key[16];
        snprintf(key, sizeof key, "%d", c->id[p]);
        for (int k = 0; k < NCOL; k++)
            th[k] = (double)NAN;
        hw_clamped_thesis_row(run->thesis_dir, "table2_1_clamped_model.csv", key, th, NCOL);
        measures(&c->fam[p]->res[0], v[p]);
        fprintf(f, "%d", c->id[p]);
        fprintf(g, "| %d |", c->id[p]);
        for (int k = 0; k < NCOL; k++) {
            fprintf(f, ",%.6g,%.6g", v[p][k], th[k]);
            fprintf(g, " %.*f (%.*f) |", decimals(k), v[p][k], decimals(k), th[k]);
        }
        fprintf(f, "\n");
        fprintf(g, "\n");
    }
    double tm[NCOL], ts[NCOL];
    for (int k = 0; k < NCOL; k++)
        tm[k] = ts[k] = (double)NAN;
    hw_clamped_thesis_row(run->thesis_dir, "table2_1_clamped_model.csv", "mean", tm, NCOL);
    hw_clamped_thesis_row(run->thesis_dir, "table2_1_clamped_model.csv", "sd", ts, NCOL);
    fprintf(g, "\n| quantity | this fit, mean ± SD | thesis, mean ± SD | within the thesis's mean "
               "± 2 SD |\n|---|---|---|---|\n");
    for (int k = 0; k < NCOL; k++) {
        double m, sd;
        for (int p = 0; p < c->np; p++)
            col[p] = v[p][k];
        mean_sd(col, c->np, &m, &sd);
        char a[64], b[64];
        fmt_msd(a, sizeof a, m, sd, decimals(k));
        fmt_msd(b, sizeof b, tm[k], ts[k], decimals(k));
        const char *in = isfinite(ts[k]) ? (fabs(m - tm[k]) <= 2 * ts[k] ? "yes" : "**no**")
                                         : "(no SD printed)";
        fprintf(g, "| %s | %s | %s | %s |\n", HEAD[k], a, b, in);
        fprintf(f, "%s,%.6g,%.6g", k == 0 ? "mean" : "", m, tm[k]);
        fprintf(f, "\n");
    }
    return close_both(f, g, dir, "comparison.csv or .md", err, n);
}

/* Every participant's knee moment, reference and model, in a 3 × 3 figure. */
static int write_fig_all(const char *dir, const hw_clamped_cohort *c, char *err, size_t n)
{
    struct {
        hw_plot_chart ch[HW_MAX_PARTICIPANTS];
        char title[HW_MAX_PARTICIPANTS][64];
    } *ws = calloc(1, sizeof *ws);
    if (!ws)
        return hw_errorf(err, n, HW_ERR_NOMEM, "fig2_6a_knee_moment_all.svg: out of memory");
    hw_plot_chart *ch = ws->ch;
    char(*title)[64] = ws->title;
    double pct[HW_REF_N];
    for (int i = 0; i < HW_REF_N; i++)
        pct[i] = i;
    hw_plot_figure fig;
    int cols = 3, rows = (c->np + cols - 1) / cols;
    hw_plot_figure_init(&fig, "Knee moment fits of every participant (cf. thesis Fig. 2-6a): "
                              "reference scaled to each participant, model SEC sum",
                        rows, cols);
    fig.panel_w = 420;
    fig.panel_h = 280;
    for (int p = 0; p < c->np && p < HW_PLOT_MAX_PANELS; p++) {
        const hw_clamped_result *r = &c->fam[p]->res[0];
        snprintf(title[p], sizeof title[p], "participant %d: R\xc2\xb2 = %.3f", c->id[p], r->r2_knee);
        hw_plot_chart_init(&ch[p], title[p], p / cols == rows - 1 ? "Gait cycle (%)" : NULL,
                           p % cols == 0 ? "Knee moment (N m)" : NULL);
        ch[p].xlim[0] = 0;
        ch[p].xlim[1] = 100;
        ch[p].zero_line = 1;
        ch[p].legend = p == 0 ? HW_PLOT_LEGEND_INSIDE : HW_PLOT_LEGEND_NONE;
        hw_plot_series *s =
            hw_plot_add_series(&ch[p], "reference", HW_REF_N, pct, c->in[p]->moment[HW_CLAMPED_KNEE]);
        s->color = "#d62728";
        s->width = 2;
        s = hw_plot_add_series(&ch[p], "model", HW_REF_N, pct, r->M_model[HW_CLAMPED_KNEE]);
        s->color = "#2ca02c";
        s->width = 2;
        s->dash = "6,3";
        fig.panel[p] = &ch[p];
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/fig2_6a_knee_moment_all.svg", dir);
    int st = hw_plot_figure_write(path, &fig, err, n);
    free(ws);
    return st;
}

static int write_table22(const char *dir, const hw_clamped_run *run, const hw_clamped_cohort *c,
                         char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "table2_2.csv", err, n);
    FILE *g = f ? hw_open_in_dir(dir, "table2_2.md", err, n) : NULL;
    if (!f || !g) {
        close_both(f, g, dir, "table2_2", err, n);
        return HW_ERR_IO;
    }
    static const int cols[8] = {0, 1, 2, 3, 5, 6, 7, 8}; /* Table 2.2 has no %REC */
    fprintf(f, "removed");
    for (int q = 0; q < 8; q++)
        fprintf(f, ",%s_mean,%s_sd,thesis_%s", COLS[cols[q]], COLS[cols[q]], COLS[cols[q]]);
    fprintf(f, ",variant_fits_changed_by_warm_start,full_refits_that_changed,nesting_violations\n");
    fprintf(g, "# Table 2.2 over the participants (mean ± SD; thesis participant 1 in parentheses)\n\n"
               "Each row re-fits the model with one unit removed, for every participant (seed %llu, "
               "model `%s`, data `%s`). Cross-seeded search: each variant also starts from the full "
               "optimum and the full model is re-fitted from any variant that beats it, so the full "
               "model's objective is never worse than a variant's at the unit's fit step (relative "
               "tolerance %g). The last column counts, over the participants, the variant fits whose "
               "answer a warm start changed and the full-model re-fits that changed the full "
               "answer.\n\n**%s**\n\n| removed |",
            (unsigned long long)run->seed, run->model_file, run->data_file, HW_CLAMPED_NEST_RTOL,
            SCALING_NOTE);
    for (int q = 0; q < 8; q++)
        fprintf(g, " %s |", HEAD[cols[q]]);
    fprintf(g, " warm starts changed |\n|---|");
    for (int q = 0; q < 9; q++)
        fprintf(g, "---|");
    fprintf(g, "\n");
    int nrow = c->np ? c->fam[0]->nrow : 0;
    int vch = 0, fch = 0, viol = 0;
    for (int p = 0; p < c->np; p++) {
        vch += c->fam[p]->variants_changed;
        fch += c->fam[p]->full_changed;
        viol += c->fam[p]->nest_violations;
    }
    for (int r = 0; r < nrow; r++) {
        const char *name = c->fam[0]->removed[r];
        double th[8];
        for (int q = 0; q < 8; q++)
            th[q] = (double)NAN;
        hw_clamped_thesis_row(run->thesis_dir, "table2_2_component_removal.csv", name, th, 8);
        fprintf(f, "%s", name);
        fprintf(g, "| %s |", name);
        for (int q = 0; q < 8; q++) {
            double col[HW_MAX_PARTICIPANTS], v[NCOL], m, sd;
            for (int p = 0; p < c->np; p++) {
                measures(&c->fam[p]->res[r < c->fam[p]->nrow ? r : 0], v);
                col[p] = v[cols[q]];
            }
            mean_sd(col, c->np, &m, &sd);
            fprintf(f, ",%.6g,%.6g,%.6g", m, sd, th[q]);
            char a[64];
            fmt_msd(a, sizeof a, m, sd, decimals(cols[q]));
            fprintf(g, " %s (%.*f) |", a, decimals(cols[q]), th[q]);
        }
        fprintf(f, r == 0 ? ",%d,%d,%d\n" : ",,,\n", vch, fch, viol);
        fprintf(g, r == 0 ? " %d variant fits, %d full re-fits; %d nesting violations |\n" : " |\n",
                vch, fch, viol);
    }
    return close_both(f, g, dir, "table2_2.csv or .md", err, n);
}

static int write_tableC1(const char *dir, const hw_clamped_run *run, const hw_clamped_cohort *c,
                         char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "tableC_1.csv", err, n);
    FILE *g = f ? hw_open_in_dir(dir, "tableC_1.md", err, n) : NULL;
    if (!f || !g) {
        close_both(f, g, dir, "tableC_1", err, n);
        return HW_ERR_IO;
    }
    fprintf(f, "participant,r2_knee,thesis_r2_knee\n");
    fprintf(g, "# Table C.1: knee-moment R² of the transtibial amputee model (this fit vs Endo 2012)\n\n"
               "Model `%s` (Appendix C: the artificial gastrocnemius replaces the ankle units; 12 "
               "parameters), data `%s`, seed %llu; thesis from `%s/tableC_1_amputee.csv`.\n\n**%s**\n\n"
               "| participant | R² knee | thesis |\n|---|---|---|\n",
            run->model_file, run->data_file, (unsigned long long)run->seed, run->thesis_dir,
            SCALING_NOTE);
    double col[HW_MAX_PARTICIPANTS], m, sd;
    for (int p = 0; p < c->np; p++) {
        double th = (double)NAN;
        char key[16];
        snprintf(key, sizeof key, "%d", c->id[p]);
        hw_clamped_thesis_row(run->thesis_dir, "tableC_1_amputee.csv", key, &th, 1);
        col[p] = c->fam[p]->res[0].r2_knee;
        fprintf(f, "%d,%.6g,%.6g\n", c->id[p], col[p], th);
        fprintf(g, "| %d | %.3f | %.2f |\n", c->id[p], col[p], th);
    }
    mean_sd(col, c->np, &m, &sd);
    double tm = (double)NAN, ts = (double)NAN;
    hw_clamped_thesis_row(run->thesis_dir, "tableC_1_amputee.csv", "mean", &tm, 1);
    hw_clamped_thesis_row(run->thesis_dir, "tableC_1_amputee.csv", "sd", &ts, 1);
    fprintf(f, "mean,%.6g,%.6g\nsd,%.6g,%.6g\n", m, tm, sd, ts);
    fprintf(g, "| mean ± SD | %.3f ± %.3f | %.2f ± %.2f |\n", m, sd, tm, ts);
    return close_both(f, g, dir, "tableC_1.csv or .md", err, n);
}

int hw_clamped_write_cohort(const char *dir, const hw_clamped_run *run, const hw_clamped_cohort *c,
                            char *err, size_t n)
{
    HW_ASSERT(dir != NULL && run != NULL && c != NULL && c->np > 0);
    int st = write_table21(dir, run, c, err, n);
    if (!st)
        st = write_fig_all(dir, c, err, n);
    if (!st && c->fam[0]->nrow > 1)
        st = write_table22(dir, run, c, err, n);
    if (!st && !c->fam[0]->model[0].achilles)
        st = write_tableC1(dir, run, c, err, n);
    return st;
}
