/* hillwalk — Tables 3.2–3.6 over the nine participants' studies (report/ch3_out.h,
 * hw_ch3_participants_write), from each study's optimal/ch3_measures.csv. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc.h"
#include "report/ch3_out.h"
#include "report/clamped_out.h"

#define HW_CH3_MAX_P 32

const char *const hw_ch3_meas_key[HW_CH3_NMEAS] = {
    "speed",         "step_length",    "stride_time",  "r_ankle_angle", "r_knee_angle",
    "r_hip_angle",   "r_ankle_torque", "r_knee_torque", "r_hip_torque", "cot_metabolic",
    "cot_mechanical", "et_k_h",        "et_a_k",       "rec_pct",       "act_net",
    "act_pos",       "act_neg",        "ela_pos",      "strides_used"};

int hw_ch3_measures_read(const char *dir, double *v)
{
    char path[4200], line[512];
    for (int k = 0; k < HW_CH3_NMEAS; k++)
        v[k] = NAN;
    snprintf(path, sizeof path, "%s/ch3_measures.csv", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    while (fgets(line, sizeof line, f)) {
        char *c = strchr(line, ',');
        if (line[0] == '#' || !c)
            continue;
        *c = '\0';
        for (int k = 0; k < HW_CH3_NMEAS; k++)
            if (strcmp(line, hw_ch3_meas_key[k]) == 0)
                v[k] = strtod(c + 1, NULL);
    }
    fclose(f);
    return 0;
}

static void mean_sd(const double *x, int n, double *mean, double *sd, int *used)
{
    double s = 0, s2 = 0;
    int k = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(x[i]))
            s += x[i], k++;
    *mean = k ? s / k : (double)NAN;
    for (int i = 0; i < n; i++)
        if (isfinite(x[i]))
            s2 += (x[i] - *mean) * (x[i] - *mean);
    *sd = k > 1 ? sqrt(s2 / (k - 1)) : (double)NAN;
    *used = k;
}

typedef struct tdef {
    const char *base, *title, *note;
    int first, count; /* measure indices */
} tdef;

static const tdef TABLES[] = {
    {"table3_2", "Table 3.2: walking speed, step length and stride time", NULL, 0, 3},
    {"table3_3", "Table 3.3: R of the joint angles", NULL, 3, 3},
    {"table3_4", "Table 3.4: R of the joint torques",
     "The thesis prints the hip SD as 0.10; its nine values give 0.18.", 6, 3},
    {"table3_5", "Table 3.5: metabolic and mechanical cost of transport",
     "The thesis prints the mean metabolic COT as 0.22; its nine values give 0.231.  Its participant "
     "9 row equals participant 7's (probably a copy error): p9's targets are unreliable.", 9, 2},
    {"table3_6", "Table 3.6: energy transfer, recovery and work (÷ M g L_leg; %REC in %)",
     "The thesis's participant 9 row equals participant 7's in all seven columns (probably a copy "
     "error).", 11, 7},
};

static void fmt(char *b, size_t n, double v)
{
    if (isfinite(v))
        snprintf(b, n, fabs(v) < 1 ? "%.3f" : "%.2f", v);
    else
        snprintf(b, n, "–");
}

/* One participant's budget from dir/summary.json ("nsga2": population, generations, seed;
 * "evaluations"), as "population P × G generations, seed S, E evaluations"; "budget unknown" when the
 * file or an entry is missing (a folder not written by `optimize`). */
static void study_budget(const char *dir, char *b, size_t bn)
{
    char path[4200], e[256];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    snprintf(b, bn, "budget unknown (no readable %s)", path);
    hw_doc *doc = hw_doc_load(path, e, sizeof e);
    if (!doc)
        return;
    const hw_node *root = hw_doc_root(doc), *ga = hw_node_get(root, "nsga2");
    int pop, gens, seed, evals;
    if (ga && hw_node_int(ga, "population", &pop, e, sizeof e) == 0 &&
        hw_node_int(ga, "generations", &gens, e, sizeof e) == 0 &&
        hw_node_int(ga, "seed", &seed, e, sizeof e) == 0 &&
        hw_node_int(root, "evaluations", &evals, e, sizeof e) == 0)
        snprintf(b, bn, "population %d × %d generations, seed %d, %d evaluations", pop, gens, seed,
                 evals);
    hw_doc_destroy(&doc);
}

int hw_ch3_participants_write(const char *out, const char *const *dirs, const int *ids, int np,
                              const char *thesis_dir, char *err, size_t n)
{
    double (*v)[HW_CH3_NMEAS] = calloc((size_t)(np > 0 ? np : 1), sizeof *v);
    int *have = calloc((size_t)(np > 0 ? np : 1), sizeof *have);
    if (!v || !have) {
        free(v);
        free(have);
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    }
    for (int p = 0; p < np; p++) {
        char d[4200];
        snprintf(d, sizeof d, "%s/optimal", dirs[p]);
        have[p] = hw_ch3_measures_read(d, v[p]) == 0;
    }
    /* the thesis's per-participant rows (table3_forward_model.csv: the measures from index 3 on) */
    double th[10][16];
    int have_th[10] = {0};
    for (int p = 0; p < 10; p++) {
        char key[16];
        snprintf(key, sizeof key, "%d", p);
        for (int k = 0; k < 16; k++)
            th[p][k] = NAN;
        if (thesis_dir)
            have_th[p] = hw_clamped_thesis_row(thesis_dir, "table3_forward_model.csv", p ? key : "mean",
                                               th[p], 15) == 15;
    }
    double th_sd[16];
    int have_sd = thesis_dir && hw_clamped_thesis_row(thesis_dir, "table3_forward_model.csv", "sd", th_sd, 15) == 15;
    int st = 0;
    FILE *cmp = hw_open_in_dir(out, "comparison.md", err, n);
    if (!cmp) {
        free(v);
        free(have);
        return HW_ERR_IO;
    }
    fprintf(cmp, "# Chapter 3 over the participants beside the thesis\n\nEach participant's study in "
                 "its folder (pN/); the model values are its optimum's (pN/optimal/ch3_measures.csv). "
                 "The thesis's values: data/endo2012 (Endo 2012 Tables 3.2–3.6; its participants' "
                 "own gait data are not public: R here is against the study's reference curves).\n\n");
    for (int p = 0; p < np; p++) {
        char budget[4400];
        study_budget(dirs[p], budget, sizeof budget);
        fprintf(cmp, "- participant %d: %s%s\n", ids[p], budget,
                have[p] ? "" : "; no optimum (no walker in the speed window): left out of the means");
    }
    fprintf(cmp, "\n");
    for (size_t t = 0; t < sizeof TABLES / sizeof TABLES[0] && st == 0; t++) {
        const tdef *d = &TABLES[t];
        char name[64];
        snprintf(name, sizeof name, "%s.csv", d->base);
        FILE *f = hw_open_in_dir(out, name, err, n);
        snprintf(name, sizeof name, "%s.md", d->base);
        FILE *md = f ? hw_open_in_dir(out, name, err, n) : NULL;
        if (!md) {
            if (f)
                fclose(f);
            st = HW_ERR_IO;
            break;
        }
        fprintf(f, "# %s: model (each participant's optimum) and thesis\nparticipant", d->title);
        for (int k = 0; k < d->count; k++)
            fprintf(f, ",%s,thesis_%s", hw_ch3_meas_key[d->first + k], hw_ch3_meas_key[d->first + k]);
        fputc('\n', f);
        FILE *o2[2] = {md, cmp};
        for (int o = 0; o < 2; o++) {
            fprintf(o2[o], "%s %s\n\n| participant |", o ? "##" : "#", d->title);
            for (int k = 0; k < d->count; k++)
                fprintf(o2[o], " %s | thesis |", hw_ch3_meas_key[d->first + k]);
            fprintf(o2[o], "\n|---|");
            for (int k = 0; k < d->count; k++)
                fprintf(o2[o], "---|---|");
            fprintf(o2[o], "\n");
        }
        for (int p = 0; p < np; p++) {
            fprintf(f, "%d", ids[p]);
            for (int o = 0; o < 2; o++)
                fprintf(o2[o], "| %d |", ids[p]);
            for (int k = 0; k < d->count; k++) {
                const int m = d->first + k;
                const double x = have[p] ? v[p][m] : (double)NAN;
                const int tp = ids[p] >= 1 && ids[p] <= 9 && have_th[ids[p]] && m >= 3;
                const double tv = tp ? th[ids[p]][m - 3] : (double)NAN;
                fprintf(f, isfinite(x) ? ",%.10g" : ",nan", x);
                fprintf(f, isfinite(tv) ? ",%.10g" : ",", tv);
                char a[32], b[32];
                fmt(a, sizeof a, x);
                fmt(b, sizeof b, tv);
                for (int o = 0; o < 2; o++)
                    fprintf(o2[o], " %s | %s |", have[p] ? a : "no optimum", b);
            }
            fputc('\n', f);
            for (int o = 0; o < 2; o++)
                fprintf(o2[o], "\n");
        }
        /* mean ± SD: the model's, the thesis's printed and recomputed from its nine rows */
        const char *rl[3] = {"mean ± SD (model)", "mean ± SD (thesis, printed)",
                             "mean ± SD (thesis, from its nine values)"};
        for (int r = 0; r < 3; r++) {
            fprintf(f, "%s", r == 0 ? "mean_sd" : r == 1 ? "thesis_printed_mean_sd" : "thesis_recomputed_mean_sd");
            for (int o = 0; o < 2; o++)
                fprintf(o2[o], "| %s |", rl[r]);
            for (int k = 0; k < d->count; k++) {
                const int m = d->first + k;
                double x[HW_CH3_MAX_P], mu = NAN, sd = NAN;
                int used = 0;
                if (r == 0) {
                    for (int p = 0; p < np && p < HW_CH3_MAX_P; p++)
                        x[p] = have[p] ? v[p][m] : (double)NAN;
                    mean_sd(x, np < HW_CH3_MAX_P ? np : HW_CH3_MAX_P, &mu, &sd, &used);
                } else if (m >= 3 && r == 1 && have_th[0] && have_sd) {
                    mu = th[0][m - 3], sd = th_sd[m - 3];
                } else if (m >= 3 && r == 2) {
                    for (int p = 1; p <= 9; p++)
                        x[p - 1] = have_th[p] ? th[p][m - 3] : (double)NAN;
                    mean_sd(x, 9, &mu, &sd, &used);
                }
                fprintf(f, isfinite(mu) ? ",%.10g" : ",nan", mu);
                fprintf(f, isfinite(sd) ? ",%.10g" : ",nan", sd);
                char a[32], b[32];
                fmt(a, sizeof a, mu);
                fmt(b, sizeof b, sd);
                for (int o = 0; o < 2; o++)
                    fprintf(o2[o], " %s ± %s | |", a, b);
            }
            fputc('\n', f);
            for (int o = 0; o < 2; o++)
                fprintf(o2[o], "\n");
        }
        for (int o = 0; o < 2; o++) {
            if (t == 0)
                fprintf(o2[o], "\nThe thesis prints Table 3.2 as mean ± SD only: model 1.28 ± 0.04 m/s, "
                               "0.80 ± 0.07 m, 1.25 ± 0.04 s; human 1.27 ± 0.11, 0.67 ± 0.06, 1.04 ± "
                               "0.10 (data/endo2012/table3_misc.csv).\n");
            if (d->note)
                fprintf(o2[o], "\n%s\n", d->note);
            fprintf(o2[o], "\n");
        }
        if (fclose(f) != 0)
            st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/%s.csv", out, d->base);
        if (fclose(md) != 0 && st == 0)
            st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/%s.md", out, d->base);
    }
    if (fclose(cmp) != 0 && st == 0)
        st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/comparison.md", out);
    free(v);
    free(have);
    return st;
}
