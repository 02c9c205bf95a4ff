/* hillwalk — thesis Fig. 3-14's three individuals of a study: Tables 3.7 (three columns), 3.8,
 * 3.9 and Figs 3-14, 3-15, 3-16 (report/ch3_out.h hw_ch3_front_write), read back from the three
 * run folders' CSVs so that each number is the one its own run folder shows; the tables also go
 * into the optimum's comparison.md. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/walker.h"
#include "report/ch3_out.h"
#include "report/clamped_out.h"
#include "report/plot.h"

#define NI 3
static const char *const DIRS[NI] = {"optimal", "individual2", "individual3"};
static const char *const PARAMS[NI] = {"optimal.yaml", "individual2.yaml", "individual3.yaml"};

/* Column `name` of a CSV's header line (after '#' comment lines) and its 101 rows, mean column. */
static int cycle_col(const char *path, const char *name, double *y)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char *line = NULL;
    size_t cap = 0;
    int c = -1, row = 0;
    while (getline(&line, &cap, f) > 0 && row < 101) {
        if (line[0] == '#')
            continue;
        if (c < 0) {
            int k = 0;
            for (char *p = line; p; k++) {
                char *e = strpbrk(p, ",\r\n");
                size_t L = e ? (size_t)(e - p) : strlen(p);
                if (L == strlen(name) && strncmp(p, name, L) == 0)
                    c = k;
                p = e && *e == ',' ? e + 1 : NULL;
            }
            if (c < 0)
                break;
            continue;
        }
        const char *p = line;
        for (int k = 0; k < c && p; k++)
            if ((p = strchr(p, ',')))
                p++;
        y[row++] = p ? strtod(p, NULL) : (double)NAN;
    }
    free(line);
    fclose(f);
    return row == 101 ? 0 : -1;
}

/* cot_contribution (column 5) of a table3_7.csv row whose first cell is key. */
static double t37_cell(const char *path, const char *key)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NAN;
    char line[512];
    double v = NAN;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, key, strlen(key)) == 0 && line[strlen(key)] == ',') {
            const char *p = line;
            for (int k = 0; k < 4 && p; k++)
                if ((p = strchr(p, ',')))
                    p++;
            v = p ? strtod(p, NULL) : (double)NAN;
            break;
        }
    fclose(f);
    return v;
}

static const char *const T37[] = {"ankle_plantar_flexor", "knee_extensor", "hip_extensor", "hip_flexor",
                                  "knee_hip_posterior", "knee_flexor", "knee_hip_anterior",
                                  "ankle_knee_posterior", "ankle_dorsiflexor", "ankle_soft_limit",
                                  "knee_soft_limit", "hip_soft_limit"};

/* individuals.md appended to the optimum's comparison.md (out/optimal/, written by its run just
 * before), one heading level down, so that every Chapter 3 table is there beside the thesis's. */
static int append_to_comparison(const char *out, char *err, size_t n)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/individuals.md", out);
    FILE *in = fopen(path, "r");
    snprintf(path, sizeof path, "%s/optimal/comparison.md", out);
    FILE *cmp = in ? fopen(path, "a") : NULL;
    if (!cmp) {
        if (in)
            fclose(in);
        return hw_errorf(err, n, HW_ERR_IO, "cannot append the individuals' tables to %s", path);
    }
    char *line = NULL;
    size_t cap = 0;
    fputc('\n', cmp);
    while (getline(&line, &cap, in) > 0)
        fprintf(cmp, "%s%s", line[0] == '#' ? "#" : "", line);
    free(line);
    fclose(in);
    return fclose(cmp) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path) : 0;
}

int hw_ch3_front_write(const char *out, const char *model, double mass, double leg,
                       const char *thesis_dir, char *err, size_t n)
{
    char path[4400];
    int have[NI];
    double meas[NI][HW_CH3_NMEAS], k_ap[NI], k_akp[NI];
    hw_walker_model *m = malloc(sizeof *m);
    if (!m)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    for (int i = 0; i < NI; i++) {
        /* present: its params file (the present choice) and its run folder */
        char pp[4400], msg[512];
        snprintf(pp, sizeof pp, "%s/%s", out, PARAMS[i]);
        snprintf(path, sizeof path, "%s/%s", out, DIRS[i]);
        have[i] = access(pp, R_OK) == 0 && hw_ch3_measures_read(path, meas[i]) == 0;
        k_ap[i] = k_akp[i] = NAN;
        if (have[i] && hw_walker_model_load_as(m, model, pp, mass, leg, msg, sizeof msg) == 0) {
            int a = hw_muscle_index(&m->mus, "AP_l"), s = hw_sec_index(&m->secs, "AKP_l");
            k_ap[i] = a >= 0 ? m->mus.m[a].p.k_se : (double)NAN;
            k_akp[i] = s >= 0 ? m->secs.sec[s].k : (double)NAN;
        }
    }
    free(m);
    FILE *md = hw_open_in_dir(out, "individuals.md", err, n);
    if (!md)
        return HW_ERR_IO;
    fprintf(md, "# The three individuals of the front (thesis Fig. 3-14, Tables 3.7–3.9)\n\n"
                "1 = the optimum (best R in the COT band), 2 = the front's best R with a higher COT, 3 = "
                "the front's lowest COT; each simulated again into its folder (optimal/, individual2/, "
                "individual3/).\n\n");
    for (int i = 0; i < NI; i++)
        if (!have[i])
            fprintf(md, "- individual %d: none (%s)\n", i + 1,
                    i ? "the final front has no such feasible walker" : "no walker in the speed window");
    /* Table 3.7, three columns */
    FILE *c7 = hw_open_in_dir(out, "table3_7_individuals.csv", err, n);
    if (!c7) {
        fclose(md);
        return HW_ERR_IO;
    }
    fprintf(c7, "unit,ind1,ind2,ind3,thesis_ind1,thesis_ind2,thesis_ind3\n");
    fprintf(md, "\n## Table 3.7: per-unit contribution to the COT, left leg\n\n| unit | ind. 1 | ind. 2 | ind. 3 | "
                "thesis 1 | thesis 2 | thesis 3 |\n|---|---|---|---|---|---|---|\n");
    for (size_t u = 0; u < sizeof T37 / sizeof T37[0]; u++) {
        double v[NI], th[5] = {NAN, NAN, NAN, NAN, NAN};
        if (thesis_dir)
            hw_clamped_thesis_row(thesis_dir, "table3_7_unit_contribution.csv", T37[u], th, 3);
        fprintf(c7, "%s", T37[u]);
        fprintf(md, "| %s |", T37[u]);
        for (int i = 0; i < NI; i++) {
            snprintf(path, sizeof path, "%s/%s/table3_7.csv", out, DIRS[i]);
            v[i] = have[i] ? t37_cell(path, T37[u]) : (double)NAN;
            fprintf(c7, isfinite(v[i]) ? ",%.10g" : ",nan", v[i]);
            if (isfinite(v[i]))
                fprintf(md, " %.4f |", v[i]);
            else
                fprintf(md, have[i] ? " – (no such unit) |" : " – |");
        }
        for (int i = 0; i < NI; i++) {
            fprintf(c7, isfinite(th[i]) ? ",%.10g" : ",", th[i]);
            fprintf(md, isfinite(th[i]) ? " %.3f |" : " – |", th[i]);
        }
        fputc('\n', c7);
        fprintf(md, "\n");
    }
    fclose(c7);
    /* Tables 3.8 and 3.9 */
    static const double t38[3][NI] = {{0.95, 0.94, 0.78}, {0.99, 0.98, 0.97}, {0.96, 0.95, 0.93}};
    static const double t39[2][NI] = {{251120, 248850, 247069}, {40783, 41145, 42106}};
    FILE *c8 = hw_open_in_dir(out, "table3_8_9.csv", err, n);
    if (!c8) {
        fclose(md);
        return HW_ERR_IO;
    }
    fprintf(c8, "# Tables 3.8 (angle R) and 3.9 (k_SE of AP_l, N/m; AKP_l clutch, N/m) of individuals 1-3\n"
                "quantity,ind1,ind2,ind3,thesis_ind1,thesis_ind2,thesis_ind3\n");
    fprintf(md, "\n## Table 3.8: R of the joint angles\n\n| joint | ind. 1 | ind. 2 | ind. 3 | thesis 1 | thesis 2 "
                "| thesis 3 |\n|---|---|---|---|---|---|---|\n");
    static const char *const jn[3] = {"r_ankle_angle", "r_knee_angle", "r_hip_angle"};
    for (int j = 0; j < 5; j++) {
        if (j == 3)
            fprintf(md, "\n## Table 3.9: series stiffnesses (N/m)\n\n| spring | ind. 1 | ind. 2 | ind. 3 | "
                        "thesis 1 | thesis 2 | thesis 3 |\n|---|---|---|---|---|---|---|\n");
        const char *key = j < 3 ? jn[j] : j == 3 ? "k_se_AP_l" : "k_AKP_l";
        fprintf(c8, "%s", key);
        fprintf(md, "| %s |", key);
        for (int i = 0; i < NI; i++) {
            const double v = j < 3 ? (have[i] ? meas[i][3 + j] : (double)NAN) : j == 3 ? k_ap[i] : k_akp[i];
            fprintf(c8, isfinite(v) ? ",%.10g" : ",nan", v);
            if (isfinite(v))
                fprintf(md, j < 3 ? " %.3f |" : " %.0f |", v);
            else
                fprintf(md, have[i] && j >= 3 ? " – (no such unit) |" : " – |");
        }
        for (int i = 0; i < NI; i++) {
            const double v = j < 3 ? t38[j][i] : t39[j - 3][i];
            fprintf(c8, ",%.10g", v);
            fprintf(md, j < 3 ? " %.2f |" : " %.0f |", v);
        }
        fputc('\n', c8);
        fprintf(md, "\n");
    }
    fclose(c8);
    fprintf(md, "\nThe thesis's Table 3.9 caption says \"ankle-hip\" for the ankle–knee posterior spring (a "
                "typo); Fig. 3-16's caption names individuals 1 and 3, its text 1 and 2.\n");
    int st = fclose(md) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s/individuals.md", out) : 0;
    if (st == 0 && have[0])
        st = append_to_comparison(out, err, n);
    /* Figs 3-15, 3-16 */
    double pct[101], y[NI][101];
    for (int p = 0; p < 101; p++)
        pct[p] = p;
    static const char *const lab[NI] = {"individual 1 (optimum)", "individual 2 (high R)", "individual 3 (low COT)"};
    static const char *const col[NI] = {"#d62728", "#1f77b4", "#2ca02c"};
    for (int fg = 0; fg < 2 && st == 0; fg++) {
        hw_plot_chart c;
        hw_plot_chart_init(&c, fg ? "Fig. 3-16: HAT lean over the gait cycle (rad, forward +)"
                                  : "Fig. 3-15: AP CE length over the gait cycle, right leg (m)",
                           "Gait cycle (%)", fg ? "HAT angle (rad)" : "CE length (m)");
        c.xlim[0] = 0, c.xlim[1] = 100;
        c.legend = HW_PLOT_LEGEND_BELOW;
        int any = 0;
        for (int i = 0; i < NI; i++) {
            snprintf(path, sizeof path, "%s/%s/ch3_cycles.csv", out, DIRS[i]);
            if (!have[i] || cycle_col(path, fg ? "hat_lean_rad" : "AP_r_l_ce_m", y[i]) != 0)
                continue;
            hw_plot_series *s = hw_plot_add_series(&c, lab[i], 101, pct, y[i]);
            if (s)
                s->color = col[i];
            any = 1;
        }
        if (any) {
            snprintf(path, sizeof path, "%s/%s", out, fg ? "fig3_16_hat.svg" : "fig3_15_ap_lce.svg");
            st = hw_plot_chart_write(path, &c, 720, 420, err, n);
        }
    }
    /* Fig. 3-14: the front with the three */
    snprintf(path, sizeof path, "%s/front.csv", out);
    FILE *f = fopen(path, "r");
    if (st == 0 && f) {
        char *line = NULL;
        size_t cap = 0;
        int cR = -1, cC = -1, np = 0;
        double R[1024], C[1024];
        while (getline(&line, &cap, f) > 0) {
            char *p = line;
            if (cR < 0) {
                int k = 0;
                for (char *q = p; q; k++) {
                    char *e = strpbrk(q, ",\r\n");
                    size_t L = e ? (size_t)(e - q) : strlen(q);
                    if (L == 6 && strncmp(q, "R_mean", 6) == 0)
                        cR = k;
                    if (L == 9 && strncmp(q, "cot_metab", 9) == 0)
                        cC = k;
                    q = e && *e == ',' ? e + 1 : NULL;
                }
                if (cR < 0 || cC < 0)
                    break;
                continue;
            }
            double v[2] = {NAN, NAN};
            int k = 0;
            for (char *q = p; q; k++) {
                if (k == cR || k == cC)
                    v[k == cC] = strtod(q, NULL);
                q = strchr(q, ',');
                q = q ? q + 1 : NULL;
            }
            if (isfinite(v[0]) && isfinite(v[1]) && np < 1024)
                R[np] = v[0], C[np] = v[1], np++;
        }
        free(line);
        hw_plot_chart c;
        hw_plot_chart_init(&c, "Fig. 3-14: the final front and individuals 1-3", "R (mean angle R)", "Metabolic COT");
        c.legend = HW_PLOT_LEGEND_BELOW;
        hw_plot_series *s;
        if (np > 0 && (s = hw_plot_add_series(&c, "front (feasible and not)", np, R, C)))
            s->style = HW_PLOT_MARKS, s->color = "#999999", s->mark_radius = 3;
        double pr[NI], pc[NI];
        for (int i = 0; i < NI; i++) {
            pr[i] = have[i] ? (meas[i][3] + meas[i][4] + meas[i][5]) / 3 : (double)NAN;
            pc[i] = have[i] ? meas[i][9] : (double)NAN;
            if (isfinite(pr[i]) && isfinite(pc[i]) && (s = hw_plot_add_series(&c, lab[i], 1, &pr[i], &pc[i])))
                s->style = HW_PLOT_MARKS, s->color = col[i], s->mark_radius = 6;
        }
        snprintf(path, sizeof path, "%s/fig3_14_front.svg", out);
        if (np > 0 || have[0])
            st = hw_plot_chart_write(path, &c, 720, 520, err, n);
    }
    if (f)
        fclose(f);
    return st;
}
