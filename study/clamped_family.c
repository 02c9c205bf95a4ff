/* hillwalk — thesis Table 2.2 for one participant: the full clamped model and one re-fit per removed
 * unit, cross-seeded.  A removed unit is the full model with that spring at zero, so the full fit
 * must do at least as well as every variant at the step the unit belongs to; each variant starts also
 * from the full optimum, and the full model is re-fitted from every variant's optimum while some
 * variant beats it, so the nesting holds by construction and the rounds say how often the warm starts
 * changed an answer. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "study/clamped.h"

/* The fit step whose objective unit u's removal bears on: 2 (ankle-only SEC), 3 (a SEC spanning the
 * knee), 4 (a hip ligament or hip SEA), 5 (the ankle SEA). */
static int unit_step(const hw_clamped_unit *u)
{
    if (u->kind == HW_CLAMPED_SEC)
        return u->arm[HW_CLAMPED_KNEE] != 0 ? 3 : 2;
    if (u->kind == HW_CLAMPED_SEA && u->junction)
        return 5;
    return 4;
}

/* Whether row a's fit is better than row b's over steps 2..smax, compared in the order the procedure
 * runs them (an earlier step sets the problem of the later ones): 1 if a is lower at the first step
 * where the two differ by more than the tolerance. */
static int lex_better(const hw_clamped_family *f, const hw_clamped_fit_info *a,
                      const hw_clamped_fit_info *b, int smax)
{
    (void)f;
    for (int s = 2; s <= smax; s++) {
        double oa = a->objective[s], ob = b->objective[s];
        double tol = HW_CLAMPED_NEST_RTOL * fmax(fabs(oa), fabs(ob));
        if (oa < ob - tol)
            return 1;
        if (oa > ob + tol)
            return 0;
    }
    return 0;
}

int hw_clamped_family_fit(hw_clamped_family *f, const hw_clamped_model *base,
                          const hw_clamped_input *in, uint64_t seed, int with_variants, char *err,
                          size_t n)
{
    HW_ASSERT(f != NULL && base != NULL && in != NULL);
    memset(f, 0, sizeof *f);
    f->nrow = 1;
    snprintf(f->removed[0], sizeof f->removed[0], "none");
    f->model[0] = *base;
    f->step[0] = 5;
    for (int k = 0; with_variants && hw_clamped_table22_unit(k); k++) {
        const char *name = hw_clamped_table22_unit(k);
        int u = hw_clamped_unit_index(base, name);
        if (u < 0 || !base->u[u].enabled || f->nrow >= HW_CLAMPED_MAX_ROWS)
            continue; /* a unit this model does not have: no row */
        int r = f->nrow++;
        f->model[r] = *base;
        if (hw_clamped_remove(&f->model[r], name, err, n))
            return HW_ERR_INVALID;
        snprintf(f->removed[r], sizeof f->removed[r], "%s", name);
        f->step[r] = unit_step(&base->u[u]);
    }
    int st = hw_clamped_fit(&f->model[0], in, seed, &f->res[0], &f->info[0], err, n);
    if (st)
        return st;
    hw_clamped_params warm[HW_CLAMPED_MAX_WARM];
    hw_clamped_fit_info info;
    /* every variant also from the full optimum */
    for (int r = 1; r < f->nrow; r++) {
        warm[0] = f->res[0].par;
        if ((st = hw_clamped_fit_from(&f->model[r], in, seed, warm, 1, &f->res[r], &f->info[r],
                                      err, n)))
            return st;
        const hw_clamped_search_stats *ss = &f->info[r].search[f->step[r]];
        if (ss->won_by_warm && ss->warm_gain > HW_CLAMPED_NEST_RTOL * fabs(f->info[r].objective[f->step[r]]))
            f->variants_changed++;
    }
    /* then the full model from every variant that beats it, and the variants again from the new
       full optimum, until no variant beats it */
    for (int round = 0; round < 3; round++) {
        int nw = 0;
        warm[nw++] = f->res[0].par;
        for (int r = 1; r < f->nrow && nw < HW_CLAMPED_MAX_WARM; r++)
            if (lex_better(f, &f->info[r], &f->info[0], f->step[r]))
                warm[nw++] = f->res[r].par;
        if (nw == 1)
            break;
        f->rounds++;
        if ((st = hw_clamped_fit_from(&f->model[0], in, seed, warm, nw, &f->scratch, &info, err,
                                      n)))
            return st;
        if (!lex_better(f, &info, &f->info[0], 5))
            break;
        f->res[0] = f->scratch;
        f->info[0] = info;
        f->full_changed++;
        for (int r = 1; r < f->nrow; r++) {
            warm[0] = f->res[0].par;
            warm[1] = f->res[r].par;
            if ((st = hw_clamped_fit_from(&f->model[r], in, seed, warm, 2, &f->scratch, &info, err,
                                          n)))
                return st;
            if (lex_better(f, &info, &f->info[r], 5)) {
                f->res[r] = f->scratch;
                f->info[r] = info;
                f->variants_changed++;
            }
        }
    }
    for (int r = 1; r < f->nrow; r++)
        if (lex_better(f, &f->info[r], &f->info[0], f->step[r]))
            f->nest_violations++;
    return 0;
}
