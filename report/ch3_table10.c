/* hillwalk — thesis Table 3.10 (§3.4, @124493): each series-elastic clutch of the run re-modelled as
 * a Hill CE with a linear series spring by the Appendix B procedure (study/appendix_b.h
 * hw_appendix_b_traj_best), over the mean gait cycle (report/ch3_internal.h hw_ch3_table10).
 *
 * Per clutch: its stretch s and force F from the unit trace (model/walker.h hw_walker_trace), the
 * mean over the analysed strides of the right leg at NS phases (each stride resampled linearly in
 * time, as the other gait-cycle curves); a rotary clutch becomes a length change r·s and a force F/r
 * with the CE parameter file's arm r.  The stretch enters as s₊ = max(s, 0): an engaged clutch can be
 * slack (s < 0, no force: it engaged while shortening), and a slack MTU's CE carries no force and
 * costs nothing wherever it is, so the mean cycle keeps x = F/k' exactly.  That is Eq. B.1 with k' = the clutch's stiffness (k/r²): the
 * MTU length change and force are enforced, the CE follows l_CE = l_opt + x − F/k, and the series
 * stiffness k ≥ k' of least metabolic cost is searched (the thesis's k/k' > 1: "motion of CE and
 * total MTU are always in the same direction").  At k = k' the CE is isometric: the clutch itself,
 * costed as an isometric Hill muscle; the table's ratios are against that (the thesis normalises by
 * "the optimization result of NSGA-II", the clutch).  Costs per stride / (M g D_stride).  The Hill
 * parameters (Fmax, l_opt, v_max, arm) per clutch come from data/endo2012/table3_10_hill.csv (not
 * thesis numbers: the thesis takes them from [21] and prints none); the shape constants are Table
 * B.1's.  Written for the left leg (the thesis's); the total adds both legs' clutches to the run's
 * muscle COT. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/ch3_internal.h"
#include "report/clamped_out.h"
#include "study/appendix_b.h"

#define NS 1000 /* samples of the mean cycle */
#define MAXS 10
#define NGRID 201 /* k/k' grid on [1, KHI] */
#define KHI 3.0

/* Thesis unit keys (table3_7_unit_contribution.csv) by clutch base name. */
static const struct {
    const char *base, *key;
} UNITS[] = {{"KE", "knee_extensor"},        {"KHP", "knee_hip_posterior"}, {"KF", "knee_flexor"},
             {"KHA", "knee_hip_anterior"},   {"AKP", "ankle_knee_posterior"}, {"AD", "ankle_dorsiflexor"}};
#define NU (int)(sizeof UNITS / sizeof UNITS[0])

/* One row of table3_10_hill.csv. */
typedef struct hill_row {
    int have;
    double Fmax, l_opt, vmax, arm;
    char analogue[64];
} hill_row;

static int hill_read(const char *path, const char *base, hill_row *h)
{
    memset(h, 0, sizeof *h);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        line[strcspn(line, "\r\n")] = '\0';
        char *c = strchr(line, ',');
        if (!c || (size_t)(c - line) != strlen(base) || strncmp(line, base, strlen(base)) != 0)
            continue;
        double v[4];
        const char *p = c + 1;
        for (int k = 0; k < 4; k++) {
            char *e;
            v[k] = strtod(p, &e);
            if (e == p)
                v[k] = NAN;
            p = strchr(p, ',');
            p = p ? p + 1 : "";
        }
        snprintf(h->analogue, sizeof h->analogue, "%s", p);
        h->Fmax = v[0], h->l_opt = v[1], h->vmax = v[2], h->arm = v[3];
        h->have = h->Fmax > 0 && h->l_opt > 0 && h->vmax > 0;
        break;
    }
    fclose(f);
    return 0;
}

/* One clutch's result. */
typedef struct t10 {
    int sec;                  /* clutch index */
    int unit;                 /* UNITS index, -1 */
    int left;                 /* of the left leg */
    int engaged;              /* its mean-cycle force is positive somewhere */
    int feasible;             /* some k in [k', KHI k'] is feasible */
    hill_row h;
    double arm;               /* m (rotary; NaN for a linear clutch) */
    double kp, k;             /* k' and the best k, N/m */
    hw_appendix_b_result iso, best;
    double cot_iso, cot_best; /* per stride / (M g D) */
} t10;

static int unit_of(const char *base)
{
    for (int u = 0; u < NU; u++)
        if (strcmp(UNITS[u].base, base) == 0)
            return u;
    return -1;
}

/* The clutch's trace unit index, or -1. */
static int trace_unit(const hw_walker_trace *t, int sec)
{
    for (int u = 0; u < t->nu; u++)
        if (t->kind[u] == 1 && t->index[u] == sec)
            return u;
    return -1;
}

static void not_computed(FILE *md, FILE *cmp, const char *why)
{
    FILE *o[2] = {md, cmp};
    for (int k = 0; k < 2; k++)
        if (o[k])
            fprintf(o[k], "%s Table 3.10: clutches re-modelled as Hill muscles\n\nNot computed: %s.\n\n",
                    k ? "##" : "#", why);
}

static void md_num(FILE *f, double v, const char *fmt)
{
    if (isfinite(v))
        fprintf(f, fmt, v);
    else
        fputs("–", f);
}

int hw_ch3_table10(const char *dir, const hw_ch3_input *in, FILE *cmp, char *err, size_t n)
{
    const hw_walker *w = in->w;
    const hw_walker_model *m = w->m;
    const hw_walker_trace *tr = &w->trace;
    double t0[MAXS], t1[MAXS];
    int ns = hw_ch3_strides(w, in->g, t0, t1, MAXS);
    if (ns < 0)
        return hw_errorf(err, n, ns, "Table 3.10: out of memory");
    char hill_path[4200];
    snprintf(hill_path, sizeof hill_path, "%s/table3_10_hill.csv", in->thesis_dir ? in->thesis_dir : ".");
    FILE *hf = in->thesis_dir ? fopen(hill_path, "r") : NULL;
    if (hf)
        fclose(hf);
    const char *why = m->secs.n == 0                   ? "the model has no series-elastic clutch"
                      : tr->n != w->nrec || tr->nu == 0 ? "the run has no unit trace"
                      : ns < 1                          ? "no complete stride"
                      : !hf                             ? "no Hill CE parameter file (table3_10_hill.csv)"
                                                        : NULL;
    FILE *md = hw_open_in_dir(dir, "table3_10.md", err, n);
    if (!md)
        return HW_ERR_IO;
    if (why) {
        not_computed(md, cmp, why);
        return fclose(md) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s/table3_10.md", dir) : 0;
    }
    const int nr = w->nrec, nsec = m->secs.n;
    double *buf = malloc(sizeof *buf * (2 * (size_t)nr + 2 * NS));
    t10 *R = calloc((size_t)nsec, sizeof *R);
    if (!buf || !R) {
        free(buf);
        free(R);
        fclose(md);
        return hw_errorf(err, n, HW_ERR_NOMEM, "Table 3.10: out of memory");
    }
    double *ss = buf, *fs = buf + nr, *x = buf + 2 * nr, *F = x + NS;
    double T = 0, D = 0;
    for (int k = 0; k < ns; k++) {
        T += (t1[k] - t0[k]) / ns;
        D += (hw_ch3_sample_at(w, t1[k])->q[0] - hw_ch3_sample_at(w, t0[k])->q[0]) / ns;
    }
    const double MgD = m->mass * m->skel.gravity * D;
    const double L = m->anthro_leg > 0 ? m->anthro_leg : 1.0;
    int st = 0;
    for (int i = 0; i < nsec && st == 0; i++) {
        t10 *r = &R[i];
        const hw_sec_def *d = &m->secs.sec[i];
        r->sec = i, r->unit = -1;
        r->iso.cost = r->best.cost = NAN;
        r->cot_iso = r->cot_best = r->k = r->arm = NAN;
        const char *us = strrchr(d->name, '_');
        char base[HW_NAME_MAX];
        snprintf(base, sizeof base, "%.*s", us ? (int)(us - d->name) : (int)strlen(d->name), d->name);
        r->left = us && m->ctrl.nlegs > 0 && strcmp(us + 1, m->ctrl.leg[0].name) == 0;
        r->unit = unit_of(base);
        hill_read(hill_path, base, &r->h);
        const int u = trace_unit(tr, i);
        if (!r->h.have || u < 0)
            continue;
        const int rotary = d->nj == 1 && d->junction < 0;
        r->arm = rotary ? r->h.arm * L : (double)NAN;
        if (rotary && !(r->arm > 0))
            continue;
        const double sc = rotary ? r->arm : 1.0;
        r->kp = d->k / (sc * sc);
        for (int j = 0; j < nr; j++) {
            const double *row = hw_walker_trace_row(tr, j, u);
            ss[j] = (row[4] > 0 ? row[4] : 0.0) * sc, fs[j] = row[5] / sc;
        }
        double fmax = 0;
        for (int p = 0; p < NS; p++) {
            x[p] = F[p] = 0;
            for (int k = 0; k < ns; k++) {
                const double t = t0[k] + (double)p / NS * (t1[k] - t0[k]);
                x[p] += hw_ch3_at_time(w, ss, t) / ns;
                F[p] += hw_ch3_at_time(w, fs, t) / ns;
            }
            if (F[p] < 0)
                F[p] = 0;
            if (F[p] > fmax)
                fmax = F[p];
        }
        r->engaged = fmax > 0;
        if (!r->engaged)
            continue;
        hw_appendix_b_config c = hw_appendix_b_default();
        c.p.Fmax = r->h.Fmax, c.p.l_opt = r->h.l_opt, c.p.v_max = r->h.vmax * r->h.l_opt;
        hw_appendix_b_traj tj = {NS, T, x, F};
        if ((st = hw_appendix_b_traj_cost(&c, &tj, r->kp, &r->iso)) != 0)
            break;
        r->cot_iso = r->iso.energy / MgD;
        int sb = hw_appendix_b_traj_best(&c, &tj, r->kp, KHI * r->kp, NGRID, &r->k, &r->best);
        if (sb == HW_ERR_NOTFOUND) {
            r->k = NAN;
            continue;
        }
        if ((st = sb) != 0)
            break;
        r->feasible = 1;
        r->cot_best = r->best.energy / MgD;
    }
    if (st) {
        st = hw_errorf(err, n, st, "Table 3.10: invalid trajectory");
        goto done;
    }
    /* the files */
    FILE *f = hw_open_in_dir(dir, "table3_10.csv", err, n);
    if (!f) {
        st = HW_ERR_IO;
        goto done;
    }
    fprintf(f, "# Table 3.10: each clutch re-modelled as a Hill CE + linear series spring (Appendix B "
               "procedure) over the mean cycle of %d strides (T %.6g s, D %.6g m); k_prime = the clutch's "
               "stiffness as N/m, k = the series stiffness of least metabolic cost in [k', %g k']; cot = "
               "energy per stride / (M g D); ratios against k = k' (the clutch as an isometric Hill CE)\n"
               "unit,element,leg,analogue,Fmax_N,l_opt_m,v_max_m_per_s,arm_m,k_prime_N_per_m,k_N_per_m,"
               "k_ratio,thesis_k_ratio,cot_isometric,cot_optimal,cot_ratio,thesis_cot_ratio,a_max_optimal,"
               "l_ce_min_m,l_ce_max_m,v_ce_min_m_per_s,v_ce_max_m_per_s,note\n",
            ns, T, D, KHI);
    double tot_iso = 0, tot_best = 0;
    int all_ok = 1;
    for (int i = 0; i < nsec; i++) {
        const t10 *r = &R[i];
        const hw_sec_def *d = &m->secs.sec[i];
        double th[5] = {NAN, NAN, NAN, NAN, NAN};
        if (r->unit >= 0)
            hw_clamped_thesis_row(in->thesis_dir, "table3_7_unit_contribution.csv", UNITS[r->unit].key, th, 5);
        const char *note = !r->h.have ? "no Hill parameters for this clutch"
                           : !r->engaged ? "never engaged over the mean cycle"
                           : !r->feasible ? "infeasible: the CE cannot carry the force (a > 1 or v_CE beyond v_max)"
                                          : "";
        if (r->engaged && r->feasible)
            tot_iso += r->cot_iso, tot_best += r->cot_best;
        else if (r->h.have && r->engaged)
            all_ok = 0;
        const double v[] = {r->h.Fmax, r->h.l_opt, r->h.vmax * r->h.l_opt, r->arm, r->kp, r->k, r->k / r->kp,
                            th[3], r->cot_iso, r->cot_best, r->cot_best / r->cot_iso, th[4],
                            r->feasible ? r->best.a_max : (double)NAN, r->feasible ? r->best.l_ce_min : (double)NAN,
                            r->feasible ? r->best.l_ce_max : (double)NAN, r->feasible ? r->best.v_ce_min : (double)NAN,
                            r->feasible ? r->best.v_ce_max : (double)NAN};
        fprintf(f, "%s,%s,%s,%s", r->unit >= 0 ? UNITS[r->unit].key : "", d->name, r->left ? "left" : "other",
                r->h.analogue);
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            fprintf(f, isfinite(v[k]) ? ",%.10g" : ",nan", v[k]);
        fprintf(f, ",%s\n", note);
    }
    int cst = fclose(f);
    /* markdown: the left leg, thesis order */
    const double c_et = in->g->cot_metab;
    FILE *o2[2] = {md, cmp};
    for (int o = 0; o < 2; o++) {
        FILE *g = o2[o];
        if (!g)
            continue;
        fprintf(g, "%s Table 3.10: clutches re-modelled as Hill muscles (Appendix B procedure)\n\n"
                   "Each left-leg clutch's stretch and force over the mean gait cycle (%d strides, T %.3f s, "
                   "D %.3f m) are enforced on a Hill CE in series with a linear spring k; k ≥ k' (the "
                   "clutch's own stiffness) of least metabolic cost (Minetti) is searched.  Ratios are "
                   "against k = k', where the CE is isometric, i.e. the clutch itself costed as an isometric "
                   "Hill muscle (the thesis normalises by its NSGA-II solution).  Hill parameters: "
                   "`table3_10_hill.csv` (GH2010 / Delp 1990; the thesis prints none).%s\n\n"
                   "| unit | element | Hill analogue | k' (N/m) | k/k' | thesis k/k' | COT at k' | COT at k | "
                   "COT ratio | thesis COT ratio | a_max |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
                o ? "##" : "#", ns, T, D,
                ns < 3 ? "  **Only a few strides: not a steady-state mean cycle.**" : "");
        for (int u = 0; u < NU; u++) {
            double th[5] = {NAN, NAN, NAN, NAN, NAN};
            hw_clamped_thesis_row(in->thesis_dir, "table3_7_unit_contribution.csv", UNITS[u].key, th, 5);
            const t10 *r = NULL;
            for (int i = 0; i < nsec; i++)
                if (R[i].unit == u && R[i].left)
                    r = &R[i];
            fprintf(g, "| %s | %s | ", UNITS[u].key, r ? m->secs.sec[r->sec].name : "–");
            if (!r)
                fprintf(g, "– (no such unit) | – | – | ");
            else if (!r->h.have)
                fprintf(g, "– (no Hill parameters) | – | – | ");
            else {
                fprintf(g, "%s | %.4g | ", r->h.analogue, r->kp);
                if (!r->engaged)
                    fprintf(g, "– (never engaged) | ");
                else if (!r->feasible)
                    fprintf(g, "– (infeasible: a > 1) | ");
                else
                    fprintf(g, "%.3f | ", r->k / r->kp);
            }
            md_num(g, th[3], "%.2f");
            fprintf(g, " | ");
            if (r && r->engaged && r->h.have) {
                md_num(g, r->cot_iso, "%.5f");
                fprintf(g, " | ");
                md_num(g, r->cot_best, "%.5f");
                fprintf(g, " | ");
                md_num(g, r->feasible ? r->cot_best / r->cot_iso : (double)NAN, "%.3f");
            } else
                fprintf(g, "– | – | –");
            fprintf(g, " | ");
            md_num(g, th[4], "%.2f");
            fprintf(g, " | ");
            md_num(g, r && r->feasible ? r->best.a_max : (double)NAN, "%.3f");
            fprintf(g, " |\n");
        }
        fprintf(g, "\nTotal metabolic COT, both legs: the Hill muscles' (the run's c_et) %.4f + the clutches "
                   "as isometric Hill CEs %.4f = **%.4f**; with each clutch at its optimal k: %.4f + %.4f = "
                   "**%.4f**%s.  Thesis: 0.25 (NSGA-II) and 0.24 (re-optimised), @125314; its Table 3.10 "
                   "text says \"1.05~1.18\" for the stiffness, but its KHA is 1.21.\n\n",
                c_et, tot_iso, c_et + tot_iso, c_et, tot_best, c_et + tot_best,
                all_ok ? "" : " (an infeasible clutch is left out of both sums)");
    }
    if (fclose(md) != 0 || cst != 0)
        st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s/table3_10", dir);
    md = NULL;
done:
    if (md)
        fclose(md);
    free(buf);
    free(R);
    return st;
}
