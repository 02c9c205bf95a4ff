/* bench_steps — where a walk's integration steps go, at fixed tolerances.
 *   build/bench/bench_steps [model] [params]        (default data/models/gh2010.yaml, no params)
 * One walk with a diagnostic hook after every accepted step and event (hw_walker.step_hook), which
 * reads the integrator's counters and weighted local errors, and prints:
 * - the events by cause (contact mode changes, controller transitions) and how many re-initialised
 *   CVODE;
 * - the ramp after each re-initialisation: steps, RHS calls (the integrator's and the Jacobians')
 *   and time until the BDF order is back at max_order and the step back at half the step before
 *   the event, the steps in excess of the rate outside the ramps, and the profile by steps since
 *   the restart (step / step before the event, order, failures);
 * - which part of the state (q, q̇, activation, l_CE, energy) has the largest weighted local error
 *   at each accepted step (in the ramps and outside them, and at the steps after an error-test or
 *   a convergence failure), and the components most often so;
 * - where the error-test and convergence failures are: steps since the restart, time since the
 *   last and to the next re-initialisation, legs on the ground, and how often a CE velocity
 *   reverses there (the Hill force-velocity law has a kink at v_CE = 0, so l_CE's second
 *   derivative jumps) against how often it does at any step.
 * Failures are attributed to the accepted step that follows them.  Prints figures; no pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/util_walker.h"
#include "model/walker.h"

#define KMAX 40   /* profile rows: steps 1..KMAX after a restart */
#define NCAUSE 8

static const char *const cause_name[NCAUSE] = {
    "touch-down (air>stick)", "stick>slip", "slip>stick", "lift-off (>air)", "other contact change",
    "controller transition only", "no change (handlers unchanged)", "contact + controller"};

typedef struct fail_at {
    double t;
    long k;      /* steps since the restart */
    int legs;    /* legs with a point on the ground */
    int etf, ncf;
} fail_at;

typedef struct diag {
    const hw_walker *w;
    int max_order;
    hw_sim_stats prev;
    double h_before; /* last accepted step's size before the current segment's event */
    double h_last;
    int started;
    /* current segment (since the last re-initialisation) */
    long k, seg_steps0;
    long seg_rhs0;
    double seg_t0, seg_hpre;
    int k_order, k_h, recovered, seg_cause;
    /* discrete state at the last call */
    hw_contact_mode mode[HW_CONTACT_MAX];
    int cstate[HW_CTRL_MAX_MACHINES][HW_CTRL_MAX_LEGS];
    /* totals */
    long events_by_cause[NCAUSE], reinits_by_cause[NCAUSE];
    long segs, segs_order, segs_h, segs_rec;
    long ramp_steps, ramp_rhs, ramp_etf, ramp_ncf;
    double ramp_time;
    long ramp_steps_c[NCAUSE], segs_c[NCAUSE];
    double ramp_time_c[NCAUSE];
    long sum_k_order, sum_k_h;
    long steady_steps;
    double steady_time;
    long steady_rhs;
    /* profile by k */
    long pk_n[KMAX + 1], pk_etf[KMAX + 1], pk_ncf[KMAX + 1], pk_order[KMAX + 1];
    double pk_logh[KMAX + 1];
    /* error argmax: [ramp?][part] */
    long dom_part[2][5];
    long dom_fail[2][5]; /* the same at steps after an error-test / a convergence failure */
    long *dom;
    /* failures and re-initialisation times (for the distance to the next one) */
    fail_at *fails;
    long nfails, capfails;
    double *reinit_t;
    long nreinit, capreinit;
    long orders[6];
    /* CE velocity reversals: per accepted step, 1 if some muscle's l_CE changed direction (sign of
     * the step's Δl_CE against the previous step's; activation > 0.05 for the "loaded" flag 2) */
    double lprev[HW_MAX_MUSCLES];
    int vsgn[HW_MAX_MUSCLES], have_l;
    double rmin, rmax; /* range of l_CE / l_opt over the accepted steps, all muscles */
    unsigned char (*acc)[2]; /* per accepted step: reversal flags, failures (1 etf, 2 ncf) */
    long nacc, capacc;
} diag;

static int part_of(const hw_walker *w, int i)
{
    return i >= w->off_e ? 4 : i >= w->off_l ? 3 : i >= w->off_a ? 2 : i >= w->off_qd ? 1 : 0;
}

static int legs_down(const hw_walker *w)
{
    int n = 0;
    for (int l = 0; l < w->m->ctrl.nlegs; l++)
        n += w->cd.down[l][0] || w->cd.down[l][1];
    return n > 2 ? 2 : n;
}

static void *grow(void *p, long *cap, long need, size_t sz)
{
    if (need <= *cap)
        return p;
    long nc = *cap ? 2 * *cap : 1024;
    void *q = realloc(p, (size_t)nc * sz);
    if (!q) {
        fprintf(stderr, "bench_steps: out of memory\n");
        exit(1);
    }
    *cap = nc;
    return q;
}

/* The cause of the event just handled, from the discrete state before and after. */
static int event_cause(diag *d, const hw_walker *w)
{
    int td = 0, ss = 0, st = 0, lo = 0, oth = 0, ctl = 0;
    for (int i = 0; i < w->m->contact.n; i++) {
        hw_contact_mode a = d->mode[i], b = w->cst.pt[i].mode;
        if (a == b)
            continue;
        if (a == HW_CONTACT_AIR && b == HW_CONTACT_STICK)
            td = 1;
        else if (a == HW_CONTACT_STICK && b == HW_CONTACT_SLIP)
            ss = 1;
        else if (a == HW_CONTACT_SLIP && b == HW_CONTACT_STICK)
            st = 1;
        else if (b == HW_CONTACT_AIR)
            lo = 1;
        else
            oth = 1;
    }
    const hw_ctrl *c = &w->m->ctrl;
    for (int mi = 0; mi < c->nmachines; mi++)
        for (int l = 0; l < c->nlegs; l++)
            ctl |= d->cstate[mi][l] != w->cd.state[mi][l];
    int contact = td + ss + st + lo + oth;
    if (contact && ctl)
        return 7;
    if (ctl)
        return 5;
    if (!contact)
        return 6;
    return td ? 0 : ss ? 1 : st ? 2 : lo ? 3 : 4;
}

static void save_discrete(diag *d, const hw_walker *w)
{
    for (int i = 0; i < w->m->contact.n; i++)
        d->mode[i] = w->cst.pt[i].mode;
    memcpy(d->cstate, w->cd.state, sizeof d->cstate);
}

/* Close the current segment's ramp if it never recovered (counted up to its end). */
static void end_segment(diag *d, double t)
{
    if (!d->started || d->recovered)
        return;
    d->ramp_time += t - d->seg_t0;
    d->ramp_time_c[d->seg_cause] += t - d->seg_t0;
}

static void hook(void *ctx, hw_walker *w, double t, const double *y)
{
    diag *d = ctx;
    hw_sim_stats st;
    hw_sim_get_stats(w->sim, &st);
    const hw_sim_stats *p = &d->prev;
    if (!d->started) {
        d->started = 1;
        d->prev = st;
        d->seg_t0 = t;
        d->seg_hpre = 0.0;
        d->seg_cause = 6;
        save_discrete(d, w);
        return;
    }
    if (st.events > p->events) {
        int cause = event_cause(d, w);
        d->events_by_cause[cause]++;
        if (st.reinits > p->reinits) {
            d->reinits_by_cause[cause]++;
            end_segment(d, t);
            d->reinit_t = grow(d->reinit_t, &d->capreinit, d->nreinit + 1, sizeof *d->reinit_t);
            d->reinit_t[d->nreinit++] = t;
            d->segs++;
            d->segs_c[cause]++;
            d->k = 0;
            d->seg_steps0 = st.steps;
            d->seg_rhs0 = st.rhs_evals + st.rhs_evals_jac;
            d->seg_t0 = t;
            d->seg_hpre = d->h_last;
            d->k_order = d->k_h = -1;
            d->recovered = 0;
            d->seg_cause = cause;
        }
        save_discrete(d, w);
        d->prev = st;
        return;
    }
    if (st.steps == p->steps) {
        d->prev = st;
        return;
    }
    /* an accepted step */
    const double h = st.last_step;
    {
        d->acc = grow(d->acc, &d->capacc, d->nacc + 1, sizeof *d->acc);
        unsigned char fl = 0;
        for (int i = 0; i < w->nm; i++) {
            const double dl = y[w->off_l + i] - d->lprev[i];
            const int sg = dl > 0.0 ? 1 : dl < 0.0 ? -1 : 0;
            if (d->have_l && sg && d->vsgn[i] && sg != d->vsgn[i])
                fl |= (unsigned char)(y[w->off_a + i] > 0.05 ? 3 : 1);
            if (sg)
                d->vsgn[i] = sg;
            d->lprev[i] = y[w->off_l + i];
            const double r = y[w->off_l + i] / w->m->mus.m[i].p.l_opt;
            if ((!d->have_l && i == 0) || r < d->rmin)
                d->rmin = r;
            if ((!d->have_l && i == 0) || r > d->rmax)
                d->rmax = r;
        }
        d->have_l = 1;
        d->acc[d->nacc][0] = fl;
        d->acc[d->nacc][1] = (unsigned char)((st.err_test_fails > p->err_test_fails) |
                                             (st.conv_fails > p->conv_fails) << 1);
        d->nacc++;
    }
    const int q = st.last_order;
    d->k += st.steps - p->steps;
    const long etf = st.err_test_fails - p->err_test_fails, ncf = st.conv_fails - p->conv_fails;
    if (q >= 1 && q <= 5)
        d->orders[q]++;
    const int in_ramp = d->segs > 0 && !d->recovered;
    if (d->segs > 0 && !d->recovered) {
        if (d->k_order < 0 && q >= d->max_order)
            d->k_order = (int)d->k;
        if (d->k_h < 0 && h >= 0.5 * d->seg_hpre)
            d->k_h = (int)d->k;
        d->ramp_steps++;
        d->ramp_steps_c[d->seg_cause]++;
        d->ramp_etf += etf;
        d->ramp_ncf += ncf;
        if (d->k_order >= 0 && d->k_h >= 0) {
            d->recovered = 1;
            d->segs_rec++;
            d->sum_k_order += d->k_order;
            d->sum_k_h += d->k_h;
            d->ramp_rhs += st.rhs_evals + st.rhs_evals_jac - d->seg_rhs0;
            d->ramp_time += t - d->seg_t0;
            d->ramp_time_c[d->seg_cause] += t - d->seg_t0;
        }
    } else {
        d->steady_steps++;
        d->steady_time += h;
        d->steady_rhs += (st.rhs_evals + st.rhs_evals_jac) - (p->rhs_evals + p->rhs_evals_jac);
    }
    if (d->segs > 0 && d->k <= KMAX && d->seg_hpre > 0.0) {
        d->pk_n[d->k]++;
        d->pk_logh[d->k] += log(h / d->seg_hpre);
        d->pk_order[d->k] += q;
        d->pk_etf[d->k] += etf;
        d->pk_ncf[d->k] += ncf;
    }
    if (etf || ncf) {
        d->fails = grow(d->fails, &d->capfails, d->nfails + 1, sizeof *d->fails);
        d->fails[d->nfails++] = (fail_at){t, d->segs > 0 ? d->k : -1, legs_down(w), (int)etf, (int)ncf};
    }
    int imax;
    if (hw_sim_largest_error(w->sim, &imax) == 0 && imax >= 0) {
        d->dom_part[in_ramp][part_of(w, imax)]++;
        if (etf)
            d->dom_fail[0][part_of(w, imax)]++;
        if (ncf)
            d->dom_fail[1][part_of(w, imax)]++;
        d->dom[imax]++;
    }
    d->h_last = h;
    d->prev = st;
}

/* Index of the first v[i] > t in the ascending v[0..n) (n if none). */
static long first_after(const double *v, long n, double t)
{
    long lo = 0, hi = n;
    while (lo < hi) {
        long mid = (lo + hi) / 2;
        if (v[mid] > t)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static double nearest_after(const double *v, long n, double t)
{
    long i = first_after(v, n, t);
    return i < n ? v[i] - t : (double)INFINITY;
}

static double nearest_before(const double *v, long n, double t)
{
    long i = first_after(v, n, t);
    return i > 0 ? t - v[i - 1] : (double)INFINITY;
}

static void report(const diag *d, const hw_walker *w)
{
    const hw_sim_stats *s = &w->stats;
    printf("steps %ld rhs %ld+%ld jac %ld setups %ld newton %ld etf %ld ncf %ld events %ld reinits %ld\n",
           s->steps, s->rhs_evals, s->rhs_evals_jac, s->jac_evals, s->lin_setups, s->lin_solves,
           s->err_test_fails, s->conv_fails, s->events, s->reinits);
    printf("accepted steps by order:");
    for (int q = 1; q <= 5; q++)
        if (d->orders[q])
            printf(" %d: %ld (%.1f %%)", q, d->orders[q], 100.0 * d->orders[q] / (double)s->steps);
    printf("\n\nevents by cause (re-initialised / all):\n");
    for (int c = 0; c < NCAUSE; c++)
        if (d->events_by_cause[c])
            printf("  %-32s %4ld / %4ld\n", cause_name[c], d->reinits_by_cause[c], d->events_by_cause[c]);

    const double steady_rate = d->steady_time > 0 ? d->steady_steps / d->steady_time : 0.0;
    printf("\nramp after a re-initialisation (until order %d and step >= 1/2 the step before the event):\n",
           d->max_order);
    printf("  %ld restarts, %ld recovered before the next event; mean steps to order %d: %.1f, to the "
           "step: %.1f\n", d->segs, d->segs_rec, d->max_order,
           d->segs_rec ? (double)d->sum_k_order / d->segs_rec : 0.0,
           d->segs_rec ? (double)d->sum_k_h / d->segs_rec : 0.0);
    printf("  ramp steps %ld (%.1f %% of all) in %.3f s of simulated time, RHS calls (recovered ramps) %ld, "
           "etf %ld ncf %ld\n", d->ramp_steps, 100.0 * d->ramp_steps / (double)s->steps, d->ramp_time,
           d->ramp_rhs, d->ramp_etf, d->ramp_ncf);
    printf("  outside the ramps: %ld steps in %.3f s (%.0f steps/s, %.2f RHS calls a step)\n",
           d->steady_steps, d->steady_time, steady_rate,
           d->steady_steps ? (double)d->steady_rhs / d->steady_steps : 0.0);
    printf("  excess over that rate: %.0f steps (%.1f %% of all; %.1f a restart)\n",
           d->ramp_steps - steady_rate * d->ramp_time,
           100.0 * (d->ramp_steps - steady_rate * d->ramp_time) / (double)s->steps,
           d->segs ? (d->ramp_steps - steady_rate * d->ramp_time) / d->segs : 0.0);
    for (int c = 0; c < NCAUSE; c++)
        if (d->segs_c[c])
            printf("    %-32s %4ld restarts, %6ld ramp steps in %.3f s, excess %.1f a restart\n", cause_name[c],
                   d->segs_c[c], d->ramp_steps_c[c], d->ramp_time_c[c],
                   (d->ramp_steps_c[c] - steady_rate * d->ramp_time_c[c]) / d->segs_c[c]);
    printf("  profile by steps k since the restart (geometric mean of h / h_before, mean order, failures):\n");
    for (int k = 1; k <= KMAX; k++) {
        if (!d->pk_n[k])
            continue;
        if (k > 20 && k % 5)
            continue;
        printf("    k %2d  n %4ld  h/h_before %.3g  order %.2f  etf %ld  ncf %ld\n", k, d->pk_n[k],
               exp(d->pk_logh[k] / d->pk_n[k]), (double)d->pk_order[k] / d->pk_n[k], d->pk_etf[k],
               d->pk_ncf[k]);
    }

    static const char *const pn[5] = {"q", "qd", "activation", "lce", "energy"};
    for (int r = 0; r < 2; r++) {
        long tot = 0;
        for (int k = 0; k < 5; k++)
            tot += d->dom_part[r][k];
        if (!tot)
            continue;
        printf("%slargest weighted local error, %s (%ld steps):", r ? "" : "\n", r ? "in the ramps" : "outside the ramps",
               tot);
        for (int k = 0; k < 5; k++)
            printf(" %s %.1f %%", pn[k], 100.0 * d->dom_part[r][k] / tot);
        printf("\n");
    }
    for (int r = 0; r < 2; r++) {
        long nf = 0;
        for (int k = 0; k < 5; k++)
            nf += d->dom_fail[r][k];
        printf("  at the steps after %s (%ld):", r ? "a convergence failure" : "an error-test failure", nf);
        for (int k = 0; k < 5; k++)
            printf(" %s %.1f %%", pn[k], 100.0 * d->dom_fail[r][k] / (double)(nf ? nf : 1));
        printf("\n");
    }
    long tot = 0;
    for (int i = 0; i < w->ny; i++)
        tot += d->dom[i];
    printf("  components most often largest:");
    bench_print_top(w, d->dom, w->ny, tot, 12);
    printf("\n\nfailures (attributed to the next accepted step):\n");
    static const double edges[] = {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, INFINITY};
    const int ne = (int)(sizeof edges / sizeof edges[0]);
    long by_since[2][7] = {{0}}, by_to[2][7] = {{0}}, by_k[2][5] = {{0}}, by_legs[2][3] = {{0}};
    long tot_f[2] = {0, 0};
    for (long i = 0; i < d->nfails; i++) {
        const fail_at *f = &d->fails[i];
        double since = nearest_before(d->reinit_t, d->nreinit, f->t);
        double to = nearest_after(d->reinit_t, d->nreinit, f->t);
        int kb = f->k < 0 ? 4 : f->k <= 5 ? 0 : f->k <= 10 ? 1 : f->k <= 20 ? 2 : 3;
        for (int r = 0; r < 2; r++) {
            long c = r ? f->ncf : f->etf;
            if (!c)
                continue;
            tot_f[r] += c;
            int a = 0, b = 0;
            while (a < ne - 1 && since > edges[a])
                a++;
            while (b < ne - 1 && to > edges[b])
                b++;
            by_since[r][a] += c;
            by_to[r][b] += c;
            by_k[r][kb == 4 ? 3 : kb] += c;
            by_legs[r][f->legs] += c;
        }
    }
    for (int r = 0; r < 2; r++) {
        printf("  %s %ld: steps since the restart 1-5 %ld, 6-10 %ld, 11-20 %ld, > 20 %ld; legs down 0 %ld, 1 "
               "%ld, 2 %ld\n", r ? "convergence failures" : "error-test failures", tot_f[r], by_k[r][0],
               by_k[r][1], by_k[r][2], by_k[r][3], by_legs[r][0], by_legs[r][1], by_legs[r][2]);
        printf("    time since the last restart:");
        for (int a = 0; a < ne; a++)
            printf(" %s%g s: %ld", a == ne - 1 ? ">" : "<=", a == ne - 1 ? edges[ne - 2] : edges[a], by_since[r][a]);
        printf("\n    time to the next restart:   ");
        for (int a = 0; a < ne; a++)
            printf(" %s%g s: %ld", a == ne - 1 ? ">" : "<=", a == ne - 1 ? edges[ne - 2] : edges[a], by_to[r][a]);
        printf("\n");
    }
    /* a failure is attributed to the accepted step after it; the failed attempt reached at least
     * as far, so a reversal in that step or the next one lies inside the failed attempt's interval */
    long all[3] = {0}, fail_n[2] = {0}, fail_f[2][3] = {{0}};
    for (long k = 0; k + 1 < d->nacc; k++) {
        const unsigned char f = d->acc[k][0] | d->acc[k + 1][0];
        all[0]++;
        all[1] += (f & 1) != 0;
        all[2] += (f & 2) != 0;
        for (int r = 0; r < 2; r++)
            if (d->acc[k][1] & (1 << r)) {
                fail_n[r]++;
                fail_f[r][1] += (f & 1) != 0;
                fail_f[r][2] += (f & 2) != 0;
            }
    }
    printf("  l_CE / l_opt over the accepted steps: %.3f .. %.3f\n", d->rmin, d->rmax);
    printf("  a CE velocity reverses in the step or the next (any muscle / one with a > 0.05): at any "
           "step %.1f %% / %.1f %%; at steps with an error-test failure %.1f %% / %.1f %%, with a "
           "convergence failure %.1f %% / %.1f %%\n", 100.0 * all[1] / (double)(all[0] ? all[0] : 1),
           100.0 * all[2] / (double)(all[0] ? all[0] : 1),
           100.0 * fail_f[0][1] / (double)(fail_n[0] ? fail_n[0] : 1),
           100.0 * fail_f[0][2] / (double)(fail_n[0] ? fail_n[0] : 1),
           100.0 * fail_f[1][1] / (double)(fail_n[1] ? fail_n[1] : 1),
           100.0 * fail_f[1][2] / (double)(fail_n[1] ? fail_n[1] : 1));
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    const char *params = argc > 2 ? argv[2] : NULL;
    static hw_walker_model m;
    char err[1024];
    if (hw_walker_model_load(&m, model, params, err, sizeof err) != 0) {
        fprintf(stderr, "bench_steps: %s\n", err);
        return 1;
    }
    hw_walker w;
    if (hw_walker_init(&w, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_steps: %s\n", err);
        return 1;
    }
    static diag d;
    d.w = &w;
    d.max_order = m.cfg.max_order;
    d.dom = calloc((size_t)w.ny, sizeof *d.dom);
    if (!d.dom) {
        fprintf(stderr, "bench_steps: out of memory\n");
        return 1;
    }
    w.step_hook = hook;
    w.step_hook_ctx = &d;
    if (hw_walker_run(&w) != 0) {
        fprintf(stderr, "bench_steps: %s\n", w.message);
        return 1;
    }
    printf("bench_steps: %s%s%s, %s at t = %.3f s\n", model, params ? " + " : "", params ? params : "",
           hw_walker_outcome_name(w.outcome), w.t_end);
    end_segment(&d, w.t_end);
    report(&d, &w);
    free(d.dom);
    free(d.fails);
    free(d.reinit_t);
    free(d.acc);
    hw_walker_deinit(&w);
    return 0;
}
