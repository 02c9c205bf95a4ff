/* hillwalk — the result files of a finished study: front.csv, the choice of the optimum and
 * optimal.yaml (study/study.h, study/internal.h).  summary.json is report/study_out.c's. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc.h"
#include "nsga2/nsga2.h"
#include "study/internal.h"

/* Write a parsed row again (front.csv takes the evaluation's row as recorded). */
static void put_row(FILE *fp, const hw_study *s, const hw_study_row *r)
{
    double aux[HW_STUDY_NAUX];
    aux[0] = r->outcome;
    for (int k = 1; k < HW_STUDY_NAUX; k++)
        aux[k] = r->v[hw_study_col_aux(s, k)];
    hw_study_csv_row(fp, s, r->gen, r->idx, r->ok ? HW_NSGA2_EVAL_OK : HW_NSGA2_EVAL_ERROR, r->v,
                     r->v + hw_study_col_f(s), r->v + hw_study_col_cv(s), aux);
}

/* The first successful evaluation of exactly the parameters x, or -1. */
static int find_row(const hw_study *s, const hw_study_rows *rows, const double *x)
{
    for (int i = 0; i < rows->n; i++) {
        if (!rows->row[i].ok)
            continue;
        int j = 0;
        while (j < s->nvar && rows->row[i].v[j] == x[j])
            j++;
        if (j == s->nvar)
            return i;
    }
    return -1;
}

/* The header lines of a robust choice (res, or NULL without one). */
static void robust_header(FILE *fp, const hw_study *s, const hw_study_run_result *res)
{
    if (!res || s->robust_trials <= 0)
        return;
    int rej = res->robust_tried - res->robust_found;
    char sc[128];
    size_t l = 0;
    for (int q = 0; q < s->robust_nscales && l < sizeof sc; q++)
        l += (size_t)snprintf(sc + l, sizeof sc - l, "%s%g", q ? ", " : "", s->robust_scale[q]);
    if (res->robust_found)
        fprintf(fp, "# Robust: the first of the candidates in that order whose %d perturbed copies "
                "at each scale\n# (every free parameter x (1 +- S), S = %s; study/robust.h) walk "
                "the duration in the\n# speed window; %d before it rejected (%d: a copy fell or "
                "stopped walking, %d: a copy left\n# the window; %d of them repeat an earlier "
                "candidate's parameters), robust.csv.\n", s->robust_trials, sc, rej,
                res->robust_rej_fell, res->robust_rej_window, res->robust_repeats);
    else
        fprintf(fp, "# NOT ROBUST: none of the %d candidates tried had all %d perturbed copies "
                "(x (1 +- S),\n# S = %s) walk the duration in the speed window (%d: a copy fell or "
                "stopped walking, %d: a copy left the\n# window; robust.csv); this is the first "
                "choice.\n", res->robust_tried, s->robust_trials, sc,
                res->robust_rej_fell, res->robust_rej_window);
}

static int write_optimal_yaml(const char *path, const hw_study *s, const hw_study_row *r,
                              double duration, int in_band, const char *what,
                              const hw_study_run_result *res, char *err, size_t n)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    double R = r->v[hw_study_col_aux(s, 13)], cot = r->v[hw_study_col_aux(s, 8)];
    fprintf(fp, "# hillwalk optimize: %s of study '%s' (%s), generation %d, evaluation %d.\n",
            what ? what : "the optimum", s->name, s->path, r->gen, r->idx);
    if (what)
        fprintf(fp, "# Mean joint-angle R %.4f, net metabolic COT %.4f.\n", R, cot);
    else if (in_band)
        fprintf(fp, "# The best mean joint-angle R (%.4f) of the walkers in the speed window whose net "
                "metabolic COT (%.4f)\n# lies in the human band [%g, %g].\n", R, cot, s->cot_lo,
                s->cot_hi);
    else
        fprintf(fp, "# No %swalker in the speed window had its net metabolic COT in the band [%g, %g]: "
                "this is the best\n# mean joint-angle R (%.4f) of all of them, COT %.4f.\n",
                res && res->robust_found ? "robust " : "", s->cot_lo, s->cot_hi, R, cot);
    robust_header(fp, s, what ? NULL : res);
    fprintf(fp, "# Speed %.4f m/s.  Base params (%s) and the free parameters; the run's duration.\n"
            "# Simulate it: hillwalk simulate --model %s --params <this file>\nset:\n",
            r->v[hw_study_col_aux(s, 7)], s->params[0] ? s->params : "none", s->model);
    int st = 0;
    if (s->params[0]) {
        /* the base params as the evaluations used them: written for the model's own body, so for
         * a participant the values of the participant's model (absolute, as the free ones) */
        hw_doc *doc = hw_doc_load(s->params, err, n);
        hw_walker_model *m = doc && s->p_mass > 0 ? malloc(sizeof *m) : NULL;
        char msg[768];
        if (!doc)
            st = HW_ERR_IO;
        else if (s->p_mass > 0 && !m)
            st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        else if (m && (st = hw_study_model_load(s, m, msg, sizeof msg)))
            hw_errorf(err, n, st, "%s: model: %s", s->path, msg);
        const hw_node *set = st ? NULL : hw_node_get(hw_doc_root(doc), "set");
        for (int i = 0; st == 0 && set && i < hw_node_size(set); i++) {
            const char *key = hw_node_key_at(set, i);
            int free_ = strcmp(key, "run.duration") == 0;
            for (int j = 0; j < s->nvar && !free_; j++)
                free_ = strcmp(s->var[j].key, key) == 0;
            double v;
            if (free_)
                continue;
            if (m ? (st = hw_walker_get_param(m, key, &v, msg, sizeof msg)) != 0
                  : (st = hw_node_as_double(hw_node_at(set, i), &v, err, n)) != 0) {
                if (m)
                    hw_errorf(err, n, st, "%s: %s", s->params, msg);
            } else {
                fprintf(fp, "  %s: %.17g\n", key, v);
            }
        }
        free(m);
        hw_doc_destroy(&doc);
        if (st) {
            fclose(fp);
            return st;
        }
    }
    for (int j = 0; j < s->nvar; j++)
        fprintf(fp, "  %s: %.17g\n", s->var[j].key, r->v[j]);
    fprintf(fp, "  run.duration: %.17g\n", duration);
    if (fclose(fp) != 0 && st == 0)
        st = hw_errorf(err, n, HW_ERR_IO, "%s: write error", path);
    return st;
}

static void row_result(const hw_study *s, const hw_study_row *r, hw_study_result *o)
{
    double aux[HW_STUDY_NAUX];
    aux[0] = r->outcome;
    for (int k = 1; k < HW_STUDY_NAUX; k++)
        aux[k] = r->v[hw_study_col_aux(s, k)];
    hw_study_result_unpack(aux, s->nobj, r->v + hw_study_col_f(s), o);
    o->v_fall = r->v[hw_study_col_cv(s) + 1];
    o->v_speed = r->v[hw_study_col_cv(s) + 2];
    o->v_limit = r->v[hw_study_col_cv(s) + 3];
}

int hw_study_write_results(const char *dir, const hw_study *s, double duration,
                           const hw_nsga2_pop *pop, const hw_study_rows *rows,
                           const hw_nsga2_evaluator *ev, const hw_nsga2_problem *prob,
                           hw_study_run_result *res, char *err, size_t n)
{
    char path[HW_STUDY_PATH + 32];
    int *idx = NULL, k = hw_nsga2_front_indices(pop, &idx);
    if (k < 0)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    snprintf(path, sizeof path, "%s/front.csv", dir);
    FILE *fp = fopen(path, "w");
    double *ff = malloc(sizeof *ff * (size_t)(k > 0 ? k : 1) * (size_t)s->nobj);
    int st = 0;
    if (!fp || !ff) {
        st = hw_errorf(err, n, fp ? HW_ERR_NOMEM : HW_ERR_IO, "%s: cannot write", path);
        goto done;
    }
    hw_study_csv_header(fp, s);
    for (int i = 0; i < k; i++) {
        double x[HW_STUDY_MAX_VARS];
        hw_study_denormalise(s, pop->x + (size_t)idx[i] * s->nvar, x);
        memcpy(ff + (size_t)i * s->nobj, pop->f + (size_t)idx[i] * s->nobj,
               sizeof *ff * (size_t)s->nobj);
        int r = find_row(s, rows, x);
        if (r < 0) {
            st = hw_errorf(err, n, HW_ERR_INVALID, "%s: a front member is not in evaluations.csv "
                           "(the record files do not belong to this checkpoint)", dir);
            goto done;
        }
        put_row(fp, s, &rows->row[r]);
    }
    res->front_size = k;
    res->hv = NAN;
    if (s->nobj <= 5 && hw_nsga2_hypervolume(k, s->nobj, ff, s->hv_ref, &res->hv) != 0)
        res->hv = NAN;
    int *order = NULL, nc = hw_study_candidates(s, rows, &order), best = nc > 0 ? order[0] : -1;
    if (nc < 0) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        goto done;
    }
    snprintf(path, sizeof path, "%s/robust.csv", dir);
    remove(path);
    if (best >= 0) {
        res->first_generation = rows->row[best].gen;
        res->first_index = rows->row[best].idx;
    }
    if (best >= 0 && s->robust_trials > 0 && ev && prob)
        st = hw_study_robust_choose(dir, s, rows, order, nc, ev, prob, res, &best, err, n);
    free(order);
    snprintf(path, sizeof path, "%s/optimal.yaml", dir);
    remove(path);
    res->have_optimal = best >= 0;
    res->optimal_in_band = 0;
    if (best >= 0 && st == 0) {
        const hw_study_row *r = &rows->row[best];
        const double cot = r->v[hw_study_col_aux(s, 8)];
        const int in_band = cot >= s->cot_lo && cot <= s->cot_hi;
        res->optimal_in_band = in_band;
        res->optimal_generation = r->gen;
        res->optimal_index = r->idx;
        memcpy(res->optimal_x, r->v, sizeof(double) * (size_t)s->nvar);
        row_result(s, r, &res->optimal);
        st = write_optimal_yaml(path, s, r, duration, in_band, NULL, res, err, n);
    }
    /* thesis Fig. 3-14's individuals 2 (high R, higher COT) and 3 (low COT) among the final
     * front's feasible walkers: 2 the best R with a COT above the optimum's, 3 the lowest COT
     * (ties: the better R); neither the optimum's evaluation */
    res->have_ind2 = res->have_ind3 = 0;
    for (int w = 2; w <= 3 && st == 0; w++) {
        /* an earlier choice's params file and run folder (a resumed or extended run chooses
         * again; the folder is simulated anew only if the individual is chosen now) */
        snprintf(path, sizeof path, "%s/individual%d", dir, w);
        hw_remove_tree(path);
        snprintf(path, sizeof path, "%s/individual%d.yaml", dir, w);
        remove(path);
        if (best < 0)
            continue;
        const int cR = hw_study_col_aux(s, 13), cC = hw_study_col_aux(s, 8), cv = hw_study_col_cv(s),
                  cS = hw_study_col_aux(s, 1);
        const double *o = rows->row[best].v;
        int pick = -1;
        for (int i = 0; i < k; i++) {
            double x[HW_STUDY_MAX_VARS];
            hw_study_denormalise(s, pop->x + (size_t)idx[i] * s->nvar, x);
            int r = find_row(s, rows, x);
            if (r < 0 || r == best)
                continue;
            const double *v = rows->row[r].v;
            if (rows->row[r].outcome != HW_WALKER_COMPLETED || v[cS] == 0.0 || v[cv] != 0.0 ||
                !isfinite(v[cR]) || !isfinite(v[cC]))
                continue;
            const double *b = pick >= 0 ? rows->row[pick].v : NULL;
            if (w == 2 && v[cC] > o[cC] && (!b || v[cR] > b[cR]))
                pick = r;
            if (w == 3 && (!b || v[cC] < b[cC] || (v[cC] == b[cC] && v[cR] > b[cR])))
                pick = r;
        }
        if (pick < 0)
            continue;
        *(w == 2 ? &res->have_ind2 : &res->have_ind3) = 1;
        st = write_optimal_yaml(path, s, &rows->row[pick], duration, 0,
                                w == 2 ? "individual 2 (high R, higher COT than the optimum) of the final front"
                                       : "individual 3 (the lowest COT) of the final front", NULL,
                                err, n);
    }
done:
    if (fp && fclose(fp) != 0 && st == 0)
        st = hw_errorf(err, n, HW_ERR_IO, "%s/front.csv: write error", dir);
    free(ff);
    free(idx);
    return st;
}
