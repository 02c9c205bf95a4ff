/* hillwalk — the order of preference of a study's walkers and the robust choice of its optimum
 * (study/study.h, "robust"; study/robust.h for the perturbation).
 *
 * Candidates are taken one at a time in the order of preference; a candidate's perturbed copies at
 * each scale are one batch of the run's own evaluator (the pool or the farm, on the run's enlarged
 * problem), so the choice is the same whatever evaluates them.  The scales are walked in turn and
 * a candidate stops at the first scale where a copy falls: its verdict is then settled, and the
 * fragile walkers a search's best R tends to be cost one scale's copies, not every scale's.  A
 * candidate whose parameters equal an earlier candidate's (a clone NSGA-II evaluated again) takes
 * that one's verdict without walking.
 * Every tried candidate is a row of robust.csv. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/internal.h"
#include "study/robust.h"

typedef struct cand {
    int in, row;
    double R, cot;
} cand;

static int cmp_cand(const void *pa, const void *pb)
{
    const cand *a = pa, *b = pb;
    if (a->in != b->in)
        return a->in > b->in ? -1 : 1;
    if (a->R != b->R)
        return a->R > b->R ? -1 : 1;
    if (a->cot != b->cot)
        return a->cot < b->cot ? -1 : 1;
    return (a->row > b->row) - (a->row < b->row);
}

int hw_study_candidates(const hw_study *s, const hw_study_rows *rows, int **order)
{
    const int cv = hw_study_col_cv(s), cR = hw_study_col_aux(s, 13), cC = hw_study_col_aux(s, 8),
              cS = hw_study_col_aux(s, 1);
    *order = NULL;
    cand *c = malloc(sizeof *c * (size_t)(rows->n > 0 ? rows->n : 1));
    if (!c)
        return -1;
    int k = 0;
    for (int i = 0; i < rows->n; i++) {
        const hw_study_row *r = &rows->row[i];
        if (!r->ok || r->outcome != HW_WALKER_COMPLETED || r->v[cS] == 0.0 || r->v[cv] != 0.0 ||
            !isfinite(r->v[cR]) || !isfinite(r->v[cC]))
            continue;
        c[k++] = (cand){r->v[cC] >= s->cot_lo && r->v[cC] <= s->cot_hi, i, r->v[cR], r->v[cC]};
    }
    qsort(c, (size_t)k, sizeof *c, cmp_cand);
    int *o = malloc(sizeof *o * (size_t)(k > 0 ? k : 1));
    if (!o) {
        free(c);
        return -1;
    }
    for (int i = 0; i < k; i++)
        o[i] = c[i].row;
    free(c);
    *order = o;
    return k;
}

/* Verdicts of a tried candidate. */
enum { V_ROBUST = 0, V_FELL, V_WINDOW };
static const char *const vname[] = {"robust", "fell", "window"};

int hw_study_robust_choose(const char *dir, const hw_study *s, const hw_study_rows *rows,
                           const int *order, int nc, const hw_nsga2_evaluator *ev,
                           const hw_nsga2_problem *prob, hw_study_run_result *res, int *pick,
                           char *err, size_t n)
{
    const int NT = s->robust_trials, NS = s->robust_nscales, N = NT * NS, nv = s->nvar,
              ng = prob->ncon;
    const int cR = hw_study_col_aux(s, 13), cC = hw_study_col_aux(s, 8), cV = hw_study_col_aux(s, 7);
    const int M = nc < s->robust_candidates ? nc : s->robust_candidates;
    char path[HW_STUDY_PATH + 32];
    snprintf(path, sizeof path, "%s/robust.csv", dir);
    /* one scale's copies at a time */
    double *u = malloc(sizeof *u * (size_t)NT * (size_t)nv);
    double *f = malloc(sizeof *f * (size_t)NT * (size_t)s->nobj);
    double *g = malloc(sizeof *g * (size_t)NT * (size_t)ng);
    int *status = malloc(sizeof *status * (size_t)NT);
    int *verdict = malloc(sizeof *verdict * (size_t)(M + 1));
    FILE *fp = fopen(path, "w");
    int st = 0;
    *pick = order[0];
    res->robust_tried = res->robust_rej_fell = res->robust_rej_window = res->robust_found = 0;
    res->robust_repeats = 0;
    if (!fp) {
        st = hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
        goto done;
    }
    if (!u || !f || !g || !status || !verdict) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "robust choice: out of memory");
        goto done;
    }
    fprintf(fp, "rank,generation,index,cot_in_band,R_mean,cot,speed,copies,scales,walked,in_window,"
                "verdict,same_as_rank\n");
    for (int c = 0; c < M && !res->robust_found; c++) {
        const hw_study_row *r = &rows->row[order[c]];
        int same = -1;
        for (int p = 0; p < c && same < 0; p++) {
            const double *a = rows->row[order[p]].v;
            int j = 0;
            while (j < nv && a[j] == r->v[j])
                j++;
            if (j == nv)
                same = p;
        }
        int walked = 0, inwin = 0, copies = 0;
        if (same >= 0)
            verdict[c] = verdict[same];
        else {
            /* one batch per scale, in the entry's order; a copy that falls settles the verdict,
             * so the later scales are not walked (a copy that only leaves the window does not:
             * a fall at a later scale still makes the verdict "fell") */
            for (int sc = 0; sc < NS && walked == copies; sc++) {
                for (int t = 0; t < NT; t++)
                    for (int j = 0; j < nv; j++) {
                        const hw_study_var *v = &s->var[j];
                        double x = r->v[j] * hw_robust_factor(v->key, t + 1, s->robust_scale[sc]);
                        u[(size_t)t * nv + j] = v->hi > v->lo ? (x - v->lo) / (v->hi - v->lo) : 0.0;
                    }
                if ((st = ev->eval_batch(ev->ctx, prob, NT, u, f, g, status)) != 0) {
                    hw_errorf(err, n, st, "robust choice: the evaluator failed (status %d)", st);
                    goto done;
                }
                copies += NT;
                for (int k = 0; k < NT; k++) {
                    const double *gk = g + (size_t)k * ng;
                    if (status[k] != HW_NSGA2_EVAL_OK || gk[0] != 0.0)
                        continue;
                    walked++;
                    inwin += gk[1] == 0.0;
                }
            }
            verdict[c] = walked < copies ? V_FELL : inwin < N ? V_WINDOW : V_ROBUST;
        }
        res->robust_tried++;
        res->robust_rej_fell += verdict[c] == V_FELL;
        res->robust_rej_window += verdict[c] == V_WINDOW;
        res->robust_repeats += same >= 0;
        if (verdict[c] == V_ROBUST) {
            res->robust_found = 1;
            *pick = order[c];
        }
        const double cot = r->v[cC];
        fprintf(fp, "%d,%d,%d,%d,%.17g,%.17g,%.17g,%d,", c + 1, r->gen, r->idx,
                cot >= s->cot_lo && cot <= s->cot_hi, r->v[cR], cot, r->v[cV],
                same >= 0 ? N : copies);
        for (int q = 0; q < NS; q++)
            fprintf(fp, "%s%g", q ? " " : "", s->robust_scale[q]);
        fputc(',', fp);
        if (same >= 0)
            fprintf(fp, ",,%s,%d\n", vname[verdict[c]], same + 1);
        else
            fprintf(fp, "%d,%d,%s,\n", walked, inwin, vname[verdict[c]]);
    }
done:
    if (fp && fclose(fp) != 0 && st == 0)
        st = hw_errorf(err, n, HW_ERR_IO, "%s: write error", path);
    free(u);
    free(f);
    free(g);
    free(status);
    free(verdict);
    return st;
}
