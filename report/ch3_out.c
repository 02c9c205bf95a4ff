/* hillwalk — the Chapter 3 tables of a walker run and comparison.md (report/ch3_out.h).  The
 * figures are in report/ch3_figures.c.
 *
 * Every model number that summary.json also has is printed from the same hw_gait_summary field
 * with "%.10g" (summary.json's 10 significant digits).  The stride SDs of Table 3.2 are over the
 * strides the summary analysed (the last block of at most 10 well-formed right-leg strides, found
 * as gait/gait.c finds it).  Table 3.7 is over the whole run: each Hill muscle's metabolic energy
 * and each clutch's positive work (hw_walker.mus_metab, sec_w_pos, accumulated at the output
 * times) over M g D with D the run's distance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/ch3_internal.h"
#include "report/clamped_out.h"
#include "report/walker_out.h"

/* The thesis's numbers: participant 1, mean and SD of Tables 3.3–3.5 (table3_forward_model.csv
 * columns 1..8), Table 3.7 individual 1, Table 3.2 and the human values from table3_misc.csv. */
typedef struct thesis {
    int have_fm, have_misc;
    double p1[8], mean[8], sd[8];
    char t32_model[3][64], t32_human[3][64];
    char cot_human[2][64];
} thesis;

/* The cell of table3_misc.csv: row `key`, column col (1 = model, 2 = human). */
static int misc_cell(const char *dir, const char *key, int col, char *out, size_t n)
{
    char path[4096], line[1024];
    snprintf(path, sizeof path, "%s/table3_misc.csv", dir);
    out[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    int got = -1;
    while (got < 0 && fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        line[strcspn(line, "\r\n")] = '\0';
        char *c = strchr(line, ',');
        if (!c)
            continue;
        *c = '\0';
        if (strcmp(line, key) != 0)
            continue;
        char *p = c + 1;
        for (int k = 1; k < col && p; k++) {
            p = strchr(p, ',');
            if (p)
                p++;
        }
        if (p) { /* the cell, with "+-" written as "±" */
            size_t L = strcspn(p, ","), o = 0;
            for (size_t k = 0; k < L && o + 3 < n; k++) {
                if (p[k] == '+' && k + 1 < L && p[k + 1] == '-') {
                    memcpy(out + o, "\xc2\xb1", 2), o += 2, k++;
                } else
                    out[o++] = p[k];
            }
            out[o] = '\0';
        }
        got = 0;
    }
    fclose(f);
    return got;
}

static void thesis_load(const char *dir, thesis *t)
{
    memset(t, 0, sizeof *t);
    if (!dir)
        return;
    t->have_fm = hw_clamped_thesis_row(dir, "table3_forward_model.csv", "1", t->p1, 8) == 8 &&
                 hw_clamped_thesis_row(dir, "table3_forward_model.csv", "mean", t->mean, 8) == 8 &&
                 hw_clamped_thesis_row(dir, "table3_forward_model.csv", "sd", t->sd, 8) == 8;
    static const char *const k32[3] = {"walking_speed_m_per_s", "step_length_m", "stride_time_s"};
    t->have_misc = 1;
    for (int i = 0; i < 3; i++)
        if (misc_cell(dir, k32[i], 1, t->t32_model[i], sizeof t->t32_model[i]) != 0 ||
            misc_cell(dir, k32[i], 2, t->t32_human[i], sizeof t->t32_human[i]) != 0)
            t->have_misc = 0;
    misc_cell(dir, "metabolic_cot_human", 2, t->cot_human[0], sizeof t->cot_human[0]);
    misc_cell(dir, "mechanical_cot_human", 2, t->cot_human[1], sizeof t->cot_human[1]);
}

int hw_ch3_strides(const hw_walker *w, const hw_gait_summary *g, double *t0, double *t1, int max)
{
    return hw_gait_strides(w, g, t0, t1, max);
}

int hw_ch3_stride_sd(const hw_walker *w, const hw_gait_summary *g, double sd[3])
{
    sd[0] = sd[1] = sd[2] = NAN;
    double t0[10], t1[10], v[3][10];
    int used = hw_ch3_strides(w, g, t0, t1, 10);
    if (used < 0)
        return used;
    for (int i = 0; i < used; i++) {
        double dt = t1[i] - t0[i];
        double dx = hw_ch3_sample_at(w, t1[i])->q[0] - hw_ch3_sample_at(w, t0[i])->q[0];
        v[0][i] = dx / dt;
        v[1][i] = dx / 2.0;
        v[2][i] = dt;
    }
    for (int k = 0; k < 3 && used > 1; k++) {
        double mu = 0, s2 = 0;
        for (int i = 0; i < used; i++)
            mu += v[k][i];
        mu /= used;
        for (int i = 0; i < used; i++)
            s2 += (v[k][i] - mu) * (v[k][i] - mu);
        sd[k] = sqrt(s2 / (used - 1));
    }
    return 0;
}

const hw_walker_sample *hw_ch3_sample_at(const hw_walker *w, double t)
{
    int lo = hw_walker_rec_index(w, t);
    if (lo > w->nrec - 2) /* at or past the last sample: it and the one before */
        lo = w->nrec > 1 ? w->nrec - 2 : 0;
    const int hi = lo + 1 < w->nrec ? lo + 1 : lo;
    return fabs(w->rec[hi].t - t) < fabs(w->rec[lo].t - t) ? &w->rec[hi] : &w->rec[lo];
}

/* "%.10g" or "nan" for CSV; "%.3f" or the dash for markdown. */
static void csv_num(FILE *f, double v) { fprintf(f, isfinite(v) ? ",%.10g" : ",nan", v); }
static void md_num(FILE *f, double v, const char *fmt)
{
    if (isfinite(v))
        fprintf(f, fmt, v);
    else
        fprintf(f, "–");
}

static const char *const NO_STRIDE = "no complete stride";

/* One table's rows: label, model value, its SD (NaN: none), the thesis's participant-1 value and
 * mean ± SD (strings; "" = none), the human value. */
typedef struct row {
    const char *key, *label, *unit;
    double model, model_sd;
    double p1;
    char thesis[64], human[64];
    const char *note;
} row;

static int write_table(const char *dir, const char *base, const char *title, const char *what,
                       const row *r, int nr, FILE *cmp, char *err, size_t n)
{
    char name[128];
    snprintf(name, sizeof name, "%s.csv", base);
    FILE *f = hw_open_in_dir(dir, name, err, n);
    if (!f)
        return HW_ERR_IO;
    fprintf(f, "# %s\nquantity,unit,model,model_sd,thesis_p1,thesis_9_participants,human,note\n", title);
    for (int i = 0; i < nr; i++) {
        fprintf(f, "%s,%s", r[i].key, r[i].unit);
        csv_num(f, r[i].model);
        csv_num(f, r[i].model_sd);
        csv_num(f, r[i].p1);
        fprintf(f, ",%s,%s,%s\n", r[i].thesis, r[i].human, r[i].note ? r[i].note : "");
    }
    if (fclose(f) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/%s", dir, name);
    snprintf(name, sizeof name, "%s.md", base);
    FILE *outs[2] = {hw_open_in_dir(dir, name, err, n), cmp};
    if (!outs[0])
        return HW_ERR_IO;
    for (int o = 0; o < 2; o++) {
        FILE *g = outs[o];
        if (!g)
            continue;
        fprintf(g, "%s %s\n\n%s\n\n| %s | model | thesis p1 | thesis (9 participants) | human |\n"
                   "|---|---|---|---|---|\n", o ? "##" : "#", title, what, "quantity");
        for (int i = 0; i < nr; i++) {
            fprintf(g, "| %s%s%s%s | ", r[i].label, r[i].unit[0] ? " (" : "", r[i].unit, r[i].unit[0] ? ")" : "");
            if (r[i].note && !isfinite(r[i].model))
                fprintf(g, "%s", r[i].note);
            else {
                md_num(g, r[i].model, "%.3f");
                if (isfinite(r[i].model_sd))
                    fprintf(g, " ± %.3f", r[i].model_sd);
                if (r[i].note)
                    fprintf(g, " (%s)", r[i].note);
            }
            fprintf(g, " | ");
            md_num(g, r[i].p1, "%.3g");
            fprintf(g, " | %s | %s |\n", r[i].thesis[0] ? r[i].thesis : "–", r[i].human[0] ? r[i].human : "–");
        }
        fprintf(g, "\n");
    }
    if (fclose(outs[0]) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/%s", dir, name);
    return 0;
}

/* Table 3.7's units: the thesis's row key of table3_7_unit_contribution.csv by element base name. */
static const struct {
    const char *base, *key;
} units[] = {{"AP", "ankle_plantar_flexor"}, {"KE", "knee_extensor"},     {"HE", "hip_extensor"},
             {"HF", "hip_flexor"},           {"KHP", "knee_hip_posterior"}, {"KF", "knee_flexor"},
             {"KHA", "knee_hip_anterior"},   {"AKP", "ankle_knee_posterior"}, {"AD", "ankle_dorsiflexor"}};

/* The element's name without the leg suffix "_<leg 0>" (the left leg), or NULL if it is not the
 * left leg's. */
static int left_base(const hw_walker_model *m, const char *name, char *out, size_t n)
{
    if (m->ctrl.nlegs < 1)
        return 0;
    const char *u = strrchr(name, '_');
    if (!u || strcmp(u + 1, m->ctrl.leg[0].name) != 0)
        return 0;
    snprintf(out, n, "%.*s", (int)(u - name), name);
    return 1;
}

static int table3_7(const char *dir, const hw_ch3_input *in, FILE *cmp, char *err, size_t n)
{
    const hw_walker *w = in->w;
    const hw_walker_model *m = w->m;
    const hw_gait_summary *g = in->g;
    const double mgd = m->mass * m->skel.gravity * g->distance;
    FILE *f = hw_open_in_dir(dir, "table3_7.csv", err, n);
    FILE *md = f ? hw_open_in_dir(dir, "table3_7.md", err, n) : NULL;
    if (!md) {
        if (f)
            fclose(f);
        return HW_ERR_IO;
    }
    const char *title = "Table 3.7: per-unit contribution to the cost of transport, left leg";
    const char *what = "Hill muscles: metabolic energy / (M g D); clutches: positive work (stored energy "
                       "given back) / (M g D); soft joint limits: the work they absorb / (M g D) (the "
                       "thesis prints no limits; not part of the COT); over the whole run (D = the "
                       "distance walked).";
    fprintf(f, "# %s\n# %s\nunit,element,kind,energy_J,cot_contribution,thesis_ind1\n", title, what);
    FILE *outs[2] = {md, cmp};
    for (int o = 0; o < 2; o++)
        if (outs[o])
            fprintf(outs[o], "%s %s\n\n%s\n\n| unit | element | kind | energy (J) | contribution | thesis ind. 1 |\n"
                             "|---|---|---|---|---|---|\n", o ? "##" : "#", title, what);
    double tot_m = 0, tot_c = 0;
    for (int pass = 0; pass < 2; pass++) {
        int cnt = pass == 0 ? m->mus.n : m->secs.n;
        for (int i = 0; i < cnt; i++) {
            const char *name = pass == 0 ? m->mus.m[i].name : m->secs.sec[i].name;
            char base[HW_NAME_MAX];
            if (!left_base(m, name, base, sizeof base))
                continue;
            double e = pass == 0 ? w->mus_metab[i] : w->sec_w_pos[i];
            double c = mgd > 0 ? e / mgd : (double)NAN;
            const char *key = "";
            double th = NAN;
            for (size_t u = 0; u < sizeof units / sizeof units[0]; u++)
                if (strcmp(units[u].base, base) == 0) {
                    key = units[u].key;
                    double v[5];
                    if (in->thesis_dir &&
                        hw_clamped_thesis_row(in->thesis_dir, "table3_7_unit_contribution.csv", key, v, 1) == 1)
                        th = v[0];
                }
            (pass == 0 ? &tot_m : &tot_c)[0] += e;
            const char *kind = pass == 0 ? "hill_metabolic" : "clutch_positive_work";
            fprintf(f, "%s,%s,%s", key[0] ? key : base, name, kind);
            csv_num(f, e);
            csv_num(f, c);
            csv_num(f, th);
            fputc('\n', f);
            for (int o = 0; o < 2; o++)
                if (outs[o]) {
                    fprintf(outs[o], "| %s | %s | %s | %.4g | ", key[0] ? key : base, name,
                            pass == 0 ? "Hill, metabolic" : "clutch, positive work", e);
                    md_num(outs[o], c, "%.4f");
                    fprintf(outs[o], " | ");
                    md_num(outs[o], th, "%.3f");
                    fprintf(outs[o], " |\n");
                }
        }
    }
    /* the left leg's soft limits: the work they absorb over the whole run (gait/ hw_gait_limit_work,
       the limit torque at the output times; not a metabolic cost, but energy the units replace) */
    hw_limit_work lw;
    if (hw_gait_limit_work(w, NULL, &lw) != 0) {
        fclose(f);
        fclose(md);
        return hw_errorf(err, n, HW_ERR_NOMEM, "Table 3.7: out of memory");
    }
    static const char *const jk[3] = {"hip", "knee", "ankle"};
    for (int j = 2; j >= 0 && m->ctrl.nlegs > 0; j--) {
        if (!lw.have[0][j])
            continue;
        char key[32];
        snprintf(key, sizeof key, "%s_soft_limit", jk[j]);
        const double e = 0.0 - lw.neg[0][j], c = mgd > 0 ? e / mgd : (double)NAN;
        fprintf(f, "%s,%s_%s,soft_limit_absorbed_work", key, jk[j], m->ctrl.leg[0].name);
        csv_num(f, e);
        csv_num(f, c);
        csv_num(f, NAN);
        fputc('\n', f);
        for (int o = 0; o < 2; o++)
            if (outs[o]) {
                fprintf(outs[o], "| %s | %s_%s | soft limit, absorbed work | %.4g | ", key, jk[j],
                        m->ctrl.leg[0].name, e);
                md_num(outs[o], c, "%.4f");
                fprintf(outs[o], " | – |\n");
            }
    }
    double all_m = 0;
    for (int i = 0; i < m->mus.n; i++)
        all_m += w->mus_metab[i];
    const double exact = w->nrec > 0 ? w->rec[w->nrec - 1].metab : (double)NAN;
    for (int o = 0; o < 2; o++)
        if (outs[o])
            fprintf(outs[o], "\nLeft-leg Hill muscles %.4g J, left-leg clutches %.4g J.  All muscles' "
                             "metabolic energy summed at the output times: %.6g J; the run's metabolic "
                             "quadrature (summary.json energy_metabolic_J): %.6g J.\n\n",
                    tot_m, tot_c, all_m, exact);
    int st = fclose(f) != 0 ? HW_ERR_IO : 0;
    if (fclose(md) != 0)
        st = HW_ERR_IO;
    return st ? hw_errorf(err, n, st, "cannot write the Table 3.7 files in %s", dir) : 0;
}

/* ch3_measures.csv: the numbers of Tables 3.2–3.6 (hw_ch3_meas_key), read back by
 * `optimize --participant all` (report/ch3_all.c). */
static int measures_write(const char *dir, const hw_gait_summary *g, const double *t36, char *err,
                          size_t n)
{
    const int s = g->strides_used > 0;
    const double v[HW_CH3_NMEAS] = {
        s ? g->speed : (double)NAN, s ? g->step_length : (double)NAN, s ? g->stride_time : (double)NAN,
        s ? g->R_angle[2] : (double)NAN, s ? g->R_angle[1] : (double)NAN, s ? g->R_angle[0] : (double)NAN,
        s ? g->R_moment[2] : (double)NAN, s ? g->R_moment[1] : (double)NAN, s ? g->R_moment[0] : (double)NAN,
        g->cot_metab, g->cot_mech, t36[0], t36[1], t36[2], t36[3], t36[4], t36[5], t36[6],
        (double)g->strides_used};
    FILE *f = hw_open_in_dir(dir, "ch3_measures.csv", err, n);
    if (!f)
        return HW_ERR_IO;
    fprintf(f, "# The Chapter 3 measures of this run (Tables 3.2-3.6; the tables' files say how each "
               "is computed); nan = not defined (no complete stride)\nkey,value\n");
    for (int k = 0; k < HW_CH3_NMEAS; k++)
        fprintf(f, isfinite(v[k]) ? "%s,%.10g\n" : "%s,nan\n", hw_ch3_meas_key[k], v[k]);
    return fclose(f) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s/ch3_measures.csv", dir) : 0;
}

int hw_ch3_write(const char *dir, const hw_ch3_input *in, char *err, size_t n)
{
    const hw_gait_summary *g = in->g;
    const hw_walker *w = in->w;
    thesis t;
    thesis_load(in->thesis_dir, &t);
    const int strided = g->strides_used > 0;
    double ssd[3];
    int st = hw_ch3_stride_sd(w, g, ssd);
    if (st)
        return hw_errorf(err, n, st, "Chapter 3 tables: out of memory");
    FILE *cmp = hw_open_in_dir(dir, "comparison.md", err, n);
    if (!cmp)
        return HW_ERR_IO;
    char refname[64];
    hw_refdata_label(in->ref ? in->ref->source : NULL, refname, sizeof refname);
    fprintf(cmp, "# Chapter 3 measures beside the thesis\n\n"
                 "Model `%s` (%s, %.3f s walked of %.3f s, %d complete strides, %d analysed).  "
                 "Reference curves for R: %s%s%s%s.  Thesis values: %s (Endo 2012, participant 1's "
                 "NSGA-II optimum and the mean ± SD over the nine participants; the participants' own "
                 "gait data are not public, so R here is against the reference named above, not "
                 "against participant 1's curves).\n\n",
            w->m->name, hw_walker_outcome_name(g->outcome), g->time, w->m->duration, g->strides,
            g->strides_used, in->ref ? refname : "none (R not computed)", in->ref_path ? " (`" : "",
            in->ref_path ? in->ref_path : "", in->ref_path ? "`)" : "",
            in->thesis_dir ? in->thesis_dir : "not available");
    if (!strided)
        fprintf(cmp, "**This run has no complete stride**: the stride measures (Tables 3.2–3.4) are "
                     "not defined and the gait-cycle figures (3-7, 3-9, 3-10) are not drawn; Table "
                     "3.5 and 3.7 are over the whole run.\n\n");

    /* Table 3.2 */
    row r[3];
    memset(r, 0, sizeof r);
    static const char *const k32[3] = {"speed", "step_length", "stride_time"};
    static const char *const l32[3] = {"walking speed", "step length", "stride time"};
    static const char *const u32[3] = {"m/s", "m", "s"};
    const double v32[3] = {g->speed, g->step_length, g->stride_time};
    for (int i = 0; i < 3; i++) {
        r[i] = (row){k32[i], l32[i], u32[i], strided ? v32[i] : (double)NAN, ssd[i], NAN, "", "",
                     strided ? NULL : NO_STRIDE};
        if (t.have_misc) {
            snprintf(r[i].thesis, sizeof r[i].thesis, "%s", t.t32_model[i]);
            snprintf(r[i].human, sizeof r[i].human, "%s", t.t32_human[i]);
        }
    }
    if ((st = write_table(dir, "table3_2", "Table 3.2: walking speed, step length and stride time",
                          "Model: mean ± SD over the analysed strides (summary.json speed_m_per_s, "
                          "step_length_m, stride_time_s); the thesis gives no participant-1 row.",
                          r, 3, cmp, err, n)) != 0)
        goto fail;
    /* Tables 3.3, 3.4: thesis order ankle, knee, hip; the summary's hip, knee, ankle */
    static const char *const jk[3] = {"ankle", "knee", "hip"};
    for (int tab = 0; tab < 2; tab++) {
        for (int i = 0; i < 3; i++) {
            const double v = tab == 0 ? g->R_angle[2 - i] : g->R_moment[2 - i];
            const int c = tab * 3 + i;
            static char keys[2][3][32];
            snprintf(keys[tab][i], sizeof keys[tab][i], "R_%s_%s", jk[i], tab ? "torque" : "angle");
            r[i] = (row){keys[tab][i], jk[i], "", strided ? v : (double)NAN, NAN,
                         t.have_fm ? t.p1[c] : (double)NAN, "", "",
                         strided ? (isfinite(v) ? NULL : "no reference") : NO_STRIDE};
            if (t.have_fm)
                snprintf(r[i].thesis, sizeof r[i].thesis, "%.2f ± %.2f", t.mean[c], t.sd[c]);
        }
        if ((st = write_table(dir, tab ? "table3_4" : "table3_3",
                              tab ? "Table 3.4: R of the joint torques" : "Table 3.3: R of the joint angles",
                              tab ? "Pearson R of the mean internal joint moment over the gait cycle against "
                                    "the reference (summary.json R_*_moment); the thesis's printed hip SD 0.10 "
                                    "computes to 0.18 from its nine values."
                                  : "Pearson R of the mean joint angle over the gait cycle against the "
                                    "reference (summary.json R_*_angle).",
                              r, 3, cmp, err, n)) != 0)
            goto fail;
    }
    /* Table 3.5 */
    const double cot[2] = {g->cot_metab, g->cot_mech};
    static const char *const k35[2] = {"cot_metabolic", "cot_mechanical"};
    static const char *const l35[2] = {"metabolic COT", "mechanical COT (positive CE work)"};
    for (int i = 0; i < 2; i++) {
        r[i] = (row){k35[i], l35[i], "", cot[i], NAN, t.have_fm ? t.p1[6 + i] : (double)NAN, "", "",
                     strided ? NULL : "whole run: no complete stride"};
        if (t.have_fm)
            snprintf(r[i].thesis, sizeof r[i].thesis, i ? "%.3f ± %.3f" : "%.2f ± %.2f", t.mean[6 + i], t.sd[6 + i]);
        snprintf(r[i].human, sizeof r[i].human, "%s", t.cot_human[i]);
    }
    if ((st = write_table(dir, "table3_5", "Table 3.5: metabolic and mechanical cost of transport",
                          "Energy / (M g D) over the analysed strides (summary.json cot_metabolic, "
                          "cot_mechanical); the thesis's printed mean 0.22 of the metabolic COT computes "
                          "to 0.231 from its nine values.",
                          r, 2, cmp, err, n)) != 0)
        goto fail;
    if ((st = table3_7(dir, in, cmp, err, n)) != 0)
        goto fail;
    hw_limit_work lws;
    if ((st = hw_gait_limit_work(w, g, &lws)) != 0) {
        st = hw_errorf(err, n, st, "soft limit work: out of memory");
        goto fail;
    }
    hw_limit_work_md(cmp, w, &lws, "##");
    double t36[7] = {NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    if ((st = hw_ch3_units(dir, in, cmp, t36, err, n)) != 0 ||
        (st = hw_ch3_table10(dir, in, cmp, err, n)) != 0 ||
        (st = measures_write(dir, g, t36, err, n)) != 0)
        goto fail;
    fprintf(cmp, "Figures: fig3_7_angles.svg, fig3_8_states.svg, fig3_9_torques.svg, fig3_10_grf.svg, "
                 "fig3_11_energy.svg, fig3_12_unit_power.svg, fig3_13_ap_reflex.svg (the gait-cycle "
                 "ones only for a run with a complete stride).\n");
    if (fclose(cmp) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s/comparison.md", dir);
    return hw_ch3_figures(dir, in, err, n);
fail:
    fclose(cmp);
    return st;
}
