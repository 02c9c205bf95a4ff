/* Thesis Appendix B: metabolic cost of a single Hill MTU versus its series-elastic stiffness.
 *
 * Method (B.1): MTU length change x(t) and force F(t) = k'·x(t) (Eq. B.1) are enforced; for a linear
 * SEE of stiffness k, l_SE = l_slack + F/k, so l_CE = l_opt + x − F/k = l_opt + (1 − k'/k)·x and
 * v_CE = (1 − k'/k)·ẋ (differentiated analytically, not numerically).  The activation follows from
 * Eq. 3.1, a = (F/f_v − F_PE)/(Fmax·f_l), and the cost is ∫ Ė dt / (Fmax·v_max) with Ė from Eq. 3.13
 * (or another hw_metab_kind).  At k = k' the CE is isometric at l_opt, a = F/Fmax, and the Minetti
 * cost is exactly P(0)·force·T/2 for every input.
 *
 * The thesis does not give x(t) in closed form ("combinations of simple sinusoidal waves with peaks at
 * T/4, T/2 and 3T/4 ... stretch at first to l_opt, contract and then return", Fig. B-2) nor k'; we use
 * half cosines joined at the peak (C¹) and a peak force `force`·Fmax. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/appendix_b.h"

hw_appendix_b_config hw_appendix_b_default(void)
{
    hw_appendix_b_config c;
    c.p = hw_hill_default_params();
    c.p.N = 1.8; /* Table B.1 */
    c.p.K = 5.0;
    c.p.w = 0.56;
    c.p.c = log(0.05);
    c.p.l_opt = 0.1;
    c.p.v_max = 6.0 * 0.1;
    c.p.Fmax = 1000.0;
    c.p.l_slack = 0.2; /* irrelevant: only length changes enter */
    c.p.se_kind = HW_SE_LINEAR;
    c.p.k_se = 1.0; /* replaced per evaluation */
    c.p.use_pe = 0;
    c.p.use_be = 0;
    c.T = 1.0;
    c.amp = 0.1;
    c.force = 0.1;
    c.nt = 4000;
    c.metab = HW_METAB_MINETTI;
    (void)hw_hill_finalize(&c.p, NULL, 0); /* valid by construction */
    return c;
}

void hw_appendix_b_input(const hw_appendix_b_config *c, int input, double t, double *x, double *xd)
{
    const double tp = c->T * 0.25 * (double)(input + 1), A = c->amp;
    if (t < tp) {
        *x = 0.5 * A * (1.0 - cos(HW_PI * t / tp));
        *xd = 0.5 * A * HW_PI / tp * sin(HW_PI * t / tp);
    } else {
        const double d = c->T - tp, s = (t - tp) / d;
        *x = 0.5 * A * (1.0 + cos(HW_PI * s));
        *xd = -0.5 * A * HW_PI / d * sin(HW_PI * s);
    }
}

int hw_appendix_b_cost(const hw_appendix_b_config *c, int input, double k_ratio,
                       hw_appendix_b_result *r)
{
    if (!(k_ratio > 0) || input < 0 || input > 2 || c->nt < 1 || !(c->T > 0) || !(c->amp > 0))
        return HW_ERR_INVALID;
    hw_hill_params pf = c->p; /* the caller sets c->p's fields: its derived constants from here */
    if (hw_hill_finalize(&pf, NULL, 0)) return HW_ERR_INVALID;
    const hw_hill_params *p = &pf;
    const double kprime = c->force * p->Fmax / c->amp; /* N/m */
    const double g = 1.0 - 1.0 / k_ratio;               /* 1 − k'/k */
    const double h = c->T / c->nt;
    double sum = 0.0;
    r->a_max = 0.0;
    r->l_ce_min = r->v_ce_min = HUGE_VAL;
    r->l_ce_max = r->v_ce_max = -HUGE_VAL;
    for (int i = 0; i < c->nt; i++) {
        double t = (i + 0.5) * h, x, xd;
        hw_appendix_b_input(c, input, t, &x, &xd);
        const double F = kprime * x;
        const double l = p->l_opt + g * x, v = g * xd;
        const double fl = hw_hill_fl(p, l), fv = hw_hill_fv(p, v);
        /* Eq. 3.1 solved for a; fv > 0 since |v| < v_max here (checked below) */
        double a = 0.0;
        if (fv > 0) a = (F / fv - hw_hill_pe_force(p, l)) / (p->Fmax * fl);
        if (a < 0) a = 0.0;
        if (fv <= 0) return HW_ERR_INVALID; /* CE would have to shorten at v_max or faster */
        hw_metab_in in = {a, a, l, v / p->v_max, F - hw_hill_pe_force(p, l) * fv, fl};
        if (in.F_ce < 0) in.F_ce = 0.0;
        sum += hw_metab_rate(c->metab, p, &in) * h;
        if (a > r->a_max) r->a_max = a;
        if (l < r->l_ce_min) r->l_ce_min = l;
        if (l > r->l_ce_max) r->l_ce_max = l;
        if (v < r->v_ce_min) r->v_ce_min = v;
        if (v > r->v_ce_max) r->v_ce_max = v;
    }
    r->energy = sum;
    r->cost = sum / (p->Fmax * p->v_max);
    r->feasible = r->a_max <= 1.0;
    return HW_OK;
}

static double cost_at(const hw_appendix_b_config *c, int input, double k, int *st)
{
    hw_appendix_b_result r;
    int s = hw_appendix_b_cost(c, input, k, &r);
    if (s) *st = s;
    return s ? HUGE_VAL : r.cost;
}

int hw_appendix_b_minima(const hw_appendix_b_config *c, int input, double lo, double hi, int n,
                         double *k_min, double *cost_min, int max)
{
    if (n < 3 || !(hi > lo) || !(lo > 0)) return HW_ERR_INVALID;
    int st = 0, found = 0;
    const double dk = (hi - lo) / (n - 1);
    double cm = cost_at(c, input, lo, &st), c0 = cost_at(c, input, lo + dk, &st), cp;
    for (int i = 1; i < n - 1 && !st; i++, cm = c0, c0 = cp) {
        cp = cost_at(c, input, lo + (i + 1) * dk, &st);
        if (!(c0 < cm && c0 <= cp)) continue;
        /* golden-section on [k_{i−1}, k_{i+1}] */
        const double gr = 0.5 * (sqrt(5.0) - 1.0);
        double a = lo + (i - 1) * dk, b = lo + (i + 1) * dk;
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
        double f1 = cost_at(c, input, x1, &st), f2 = cost_at(c, input, x2, &st);
        while (b - a > 1e-6 && !st) {
            if (f1 < f2) {
                b = x2, x2 = x1, f2 = f1;
                x1 = b - gr * (b - a);
                f1 = cost_at(c, input, x1, &st);
            } else {
                a = x1, x1 = x2, f1 = f2;
                x2 = a + gr * (b - a);
                f2 = cost_at(c, input, x2, &st);
            }
        }
        if (found < max) {
            k_min[found] = 0.5 * (a + b);
            cost_min[found] = cost_at(c, input, 0.5 * (a + b), &st);
        }
        found++;
    }
    if (st) return st;
    return found < max ? found : max;
}

int hw_appendix_b_sweep_run(hw_appendix_b_sweep *s, const hw_appendix_b_config *c, double lo,
                            double hi, int n)
{
    HW_ASSERT(s != NULL && c != NULL);
    memset(s, 0, sizeof *s);
    if (n < 3 || !(lo > 0) || !(hi > lo))
        return HW_ERR_INVALID;
    s->n = n;
    s->lo = lo;
    s->hi = hi;
    s->k = malloc(sizeof(double) * (size_t)n);
    int oom = s->k == NULL;
    for (int in = 0; in < HW_APPENDIX_B_NIN; in++) {
        s->cost[in] = malloc(sizeof(double) * (size_t)n);
        s->a_max[in] = malloc(sizeof(double) * (size_t)n);
        oom |= s->cost[in] == NULL || s->a_max[in] == NULL;
    }
    if (oom)
        return HW_ERR_NOMEM;
    for (int in = 0; in < HW_APPENDIX_B_NIN; in++) {
        hw_appendix_b_result r;
        if (hw_appendix_b_cost(c, in, 1.0, &r))
            return HW_ERR_INVALID;
        s->cost_k1[in] = r.cost;
        for (int i = 0; i < n; i++) {
            s->k[i] = lo + (hi - lo) * i / (n - 1);
            if (hw_appendix_b_cost(c, in, s->k[i], &r))
                return HW_ERR_INVALID;
            s->cost[in][i] = r.cost;
            s->a_max[in][i] = r.a_max;
            if (r.a_max > s->a_worst)
                s->a_worst = r.a_max;
        }
        s->nmin[in] = hw_appendix_b_minima(c, in, lo, hi, n, s->k_min[in], s->cost_min[in],
                                           HW_APPENDIX_B_MAX_MIN);
        if (s->nmin[in] < 0)
            return s->nmin[in];
    }
    return 0;
}

void hw_appendix_b_sweep_deinit(hw_appendix_b_sweep *s)
{
    if (s == NULL)
        return;
    free(s->k);
    s->k = NULL;
    for (int in = 0; in < HW_APPENDIX_B_NIN; in++) {
        free(s->cost[in]);
        free(s->a_max[in]);
        s->cost[in] = s->a_max[in] = NULL;
    }
}

/* ---- a sampled trajectory ---------------------------------------------------------------------- */

int hw_appendix_b_traj_cost(const hw_appendix_b_config *c, const hw_appendix_b_traj *tr, double k,
                            hw_appendix_b_result *r)
{
    HW_ASSERT(c != NULL && tr != NULL && r != NULL);
    if (tr->n < 3 || !(tr->T > 0) || !(k > 0) || !isfinite(k))
        return HW_ERR_INVALID;
    for (int i = 0; i < tr->n; i++)
        if (!isfinite(tr->x[i]) || !isfinite(tr->F[i]) || tr->F[i] < 0)
            return HW_ERR_INVALID;
    hw_hill_params pf = c->p;
    if (hw_hill_finalize(&pf, NULL, 0))
        return HW_ERR_INVALID;
    const hw_hill_params *p = &pf;
    const int n = tr->n;
    const double h = tr->T / n;
    double sum = 0.0;
    r->a_max = 0.0;
    r->feasible = 1;
    r->l_ce_min = r->v_ce_min = HUGE_VAL;
    r->l_ce_max = r->v_ce_max = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        const int ip = i + 1 < n ? i + 1 : 0, im = i > 0 ? i - 1 : n - 1;
        const double F = tr->F[i];
        const double l = p->l_opt + tr->x[i] - F / k;
        const double v = (tr->x[ip] - tr->x[im] - (tr->F[ip] - tr->F[im]) / k) / (2.0 * h);
        if (l < r->l_ce_min) r->l_ce_min = l;
        if (l > r->l_ce_max) r->l_ce_max = l;
        if (v < r->v_ce_min) r->v_ce_min = v;
        if (v > r->v_ce_max) r->v_ce_max = v;
        if (!(F > 0))
            continue; /* no force: a = 0, no cost, whatever the CE does */
        const double fl = hw_hill_fl(p, l), fv = v > -p->v_max ? hw_hill_fv(p, v) : 0.0;
        if (!(fv > 0) || !(fl > 0)) {
            r->feasible = 0;
            r->a_max = HUGE_VAL;
            continue;
        }
        double a = (F / fv - hw_hill_pe_force(p, l)) / (p->Fmax * fl);
        if (a < 0)
            a = 0.0;
        if (a > r->a_max)
            r->a_max = a;
        if (a > 1.0) {
            r->feasible = 0;
            a = 1.0;
        }
        hw_metab_in in = {a, a, l, v / p->v_max, a * p->Fmax * fl * fv, fl};
        sum += hw_metab_rate(c->metab, p, &in) * h;
    }
    r->energy = sum;
    r->cost = sum / (p->Fmax * p->v_max);
    return HW_OK;
}

/* The cost at k, +inf where infeasible; the first failing status in *st. */
static double traj_at(const hw_appendix_b_config *c, const hw_appendix_b_traj *tr, double k,
                      hw_appendix_b_result *r, int *st)
{
    int s = hw_appendix_b_traj_cost(c, tr, k, r);
    if (s && !*st)
        *st = s;
    return s || !r->feasible ? HUGE_VAL : r->energy;
}

int hw_appendix_b_traj_best(const hw_appendix_b_config *c, const hw_appendix_b_traj *tr, double lo,
                            double hi, int n, double *k_best, hw_appendix_b_result *r)
{
    if (n < 3 || !(lo > 0) || !(hi > lo))
        return HW_ERR_INVALID;
    int st = 0, best = -1;
    double fbest = HUGE_VAL;
    hw_appendix_b_result tmp;
    const double dk = (hi - lo) / (n - 1);
    for (int i = 0; i < n && !st; i++) {
        const double f = traj_at(c, tr, lo + i * dk, &tmp, &st);
        if (f < fbest)
            fbest = f, best = i;
    }
    if (st)
        return st;
    if (best < 0)
        return HW_ERR_NOTFOUND;
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double a = lo + (best > 0 ? best - 1 : 0) * dk, b = lo + (best < n - 1 ? best + 1 : n - 1) * dk;
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    double f1 = traj_at(c, tr, x1, &tmp, &st), f2 = traj_at(c, tr, x2, &tmp, &st);
    while (b - a > (hi - lo) * 1e-7 && !st) {
        if (f1 < f2) {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - gr * (b - a);
            f1 = traj_at(c, tr, x1, &tmp, &st);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + gr * (b - a);
            f2 = traj_at(c, tr, x2, &tmp, &st);
        }
    }
    if (st)
        return st;
    /* the refined point, unless it is worse than the grid's best (an infeasible pocket) */
    const double km = 0.5 * (a + b);
    const double fm = traj_at(c, tr, km, r, &st);
    if (st)
        return st;
    if (fm <= fbest) {
        *k_best = km;
        return 0;
    }
    *k_best = lo + best * dk;
    return hw_appendix_b_traj_cost(c, tr, *k_best, r);
}
