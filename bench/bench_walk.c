/* bench_walk — GH2010 walking speed and accuracy.
 *   build/bench/bench_walk [model] [params] [duration]
 * Runs the walker with KLU (static elimination + KLU fallback, the default; "klu-0": KLU alone) and
 * with the dense solver (profiled), prints the real-time factor and
 * where the time goes (RHS, Jacobian, linear solve, events), the accepted-step histogram, and a
 * tolerance convergence study (speed, step length, COT at the default tolerances vs 10x and 100x
 * tighter).  BENCH_WALK_STEPS=1 adds a run with the step diagnosis (hw_walker.diag_steps);
 * BENCH_WALK_ENSEMBLE=N the convergence study over N perturbed starts (see ensemble());
 * BENCH_WALK_ENSEMBLE_LIST=1 also lists each start's figures; BENCH_WALK_ENSEMBLE_REF="speed,step,COT"
 * measures the default runs against that reference instead of the 10x tighter ensemble's mean
 * (which it then does not run): a setting against another setting's tight reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/util_walker.h"
#include "gait/gait.h"
#include "model/walker.h"

/* BENCH_WALK_STEPS=1: which component limits the step (largest weighted local error at each
 * accepted step), steps per simulated second by contact phase and after restarts. */
static void print_diag(const hw_walker *w)
{
    long tot = 0;
    for (int i = 0; i < w->ny && i < HW_WALKER_DIAG_MAX; i++)
        tot += w->err_dom[i];
    if (tot == 0)
        return;
    long q = 0, qd = 0, a = 0, l = 0;
    for (int i = 0; i < w->ny && i < HW_WALKER_DIAG_MAX; i++) {
        long c = w->err_dom[i];
        if (i >= w->off_e)
            ;
        else if (i >= w->off_l)
            l += c;
        else if (i >= w->off_a)
            a += c;
        else if (i >= w->off_qd)
            qd += c;
        else
            q += c;
    }
    printf("  largest weighted local error at %ld accepted steps: q %.1f %%, qd %.1f %%, a %.1f %%, "
           "lce %.1f %%; top:", tot, 100.0 * q / tot, 100.0 * qd / tot, 100.0 * a / tot,
           100.0 * l / tot);
    bench_print_top(w, w->err_dom, w->ny < HW_WALKER_DIAG_MAX ? w->ny : HW_WALKER_DIAG_MAX, tot, 10);
    printf("\n  steps by legs on the ground:");
    for (int k = 0; k < 3; k++)
        if (w->phase_steps[k])
            printf(" %d: %ld steps in %.2f s (%.0f /s)", k, w->phase_steps[k], w->phase_time[k],
                   w->phase_steps[k] / w->phase_time[k]);
    printf("; within 2 ms after a restart: %ld steps in %.3f s\n", w->restart_steps, w->restart_time);
}

static int run(const hw_walker_model *m0, hw_solver solver, double tol_scale, int hist,
               hw_gait_summary *g)
{
    static hw_walker_model m;
    m = *m0;
    m.cfg.solver = solver;
    m.cfg.rtol *= tol_scale;
    m.cfg.atol *= tol_scale;
    m.atol_q *= tol_scale;
    m.atol_qd *= tol_scale;
    m.atol_a *= tol_scale;
    m.atol_lce *= tol_scale;
    m.atol_energy *= tol_scale;
    m.atol_lce_lopt *= tol_scale;
    m.cfg.profile = 1;
    hw_walker w;
    char err[512];
    if (hw_walker_init(&w, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_walk: %s\n", err);
        return 1;
    }
    w.diag_steps = hist > 1;
    if (hw_walker_run(&w) != 0) {
        fprintf(stderr, "bench_walk: %s\n", w.message);
        return 1;
    }
    hw_gait_summarise(&w, NULL, g, err, sizeof err);
    const hw_sim_stats *s = &w.stats;
    printf("%-5s tol x%-6g %-9s t=%6.2f s  speed %.4f  step %.4f  COT %.4f | wall %.3f s (%.0fx) "
           "rhs %.3f jac %.3f lin %.3f ev %.3f | steps %ld rhs %ld+%ld jac %ld colours %d ev %ld\n",
           solver == HW_SOLVER_DENSE ? "dense" : m.cfg.static_elim ? "klu" : "klu-0", tol_scale, hw_walker_outcome_name(w.outcome),
           w.t_end, g->speed, g->step_length, g->cot_metab, w.wall, w.t_end / w.wall, s->time_rhs,
           s->time_jac, s->time_lin, s->time_events, s->steps, s->rhs_evals, s->rhs_evals_jac,
           s->jac_evals, s->jac_colors, s->events);
    if (hist) {
        printf("  newton iterations %ld, linear setups %ld, error-test fails %ld, convergence fails "
               "%ld, reinits %ld, outputs %ld, delayed snapshots %ld\n",
               s->lin_solves, s->lin_setups, s->err_test_fails, s->conv_fails, s->reinits, s->outputs,
               w.snapshot_evals);
        printf("  accepted steps by size (us):");
        for (int b = 0; b < 16; b++)
            if (w.step_hist[b])
                printf(" [%g,%g):%ld", pow(2, b), pow(2, b + 1), w.step_hist[b]);
        printf("\n");
        print_diag(&w);
    }
    hw_walker_deinit(&w);
    return 0;
}

/* One unprofiled quiet run at tolerance scale tol_scale with the HAT angle shifted by dtheta;
 * returns 0 and fills *g and *steps, or 1. */
static int quiet_run(const hw_walker_model *m0, double tol_scale, double dtheta, hw_gait_summary *g,
                     long *steps, int *completed)
{
    static hw_walker_model m;
    m = *m0;
    m.cfg.rtol *= tol_scale;
    m.cfg.atol *= tol_scale;
    m.atol_q *= tol_scale;
    m.atol_qd *= tol_scale;
    m.atol_a *= tol_scale;
    m.atol_lce *= tol_scale;
    m.atol_energy *= tol_scale;
    m.atol_lce_lopt *= tol_scale;
    m.skel.q0[2] += dtheta;
    hw_walker w;
    char err[512];
    if (hw_walker_init(&w, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_walk: %s\n", err);
        return 1;
    }
    if (hw_walker_run(&w) != 0) {
        fprintf(stderr, "bench_walk: %s\n", w.message);
        hw_walker_deinit(&w);
        return 1;
    }
    int st = hw_gait_summarise(&w, NULL, g, err, sizeof err);
    *steps = w.stats.steps;
    *completed = w.outcome == HW_WALKER_COMPLETED;
    hw_walker_deinit(&w);
    if (st != 0)
        fprintf(stderr, "bench_walk: %s\n", err);
    return st != 0;
}

#define ENS_MAX 101
static int ensemble(const hw_walker_model *m, int n)
{
    if (n < 2 || n > ENS_MAX) {
        fprintf(stderr, "bench_walk: BENCH_WALK_ENSEMBLE=%d: expected 2..%d runs\n", n, ENS_MAX);
        return 1;
    }
    static const double scale[2] = {1.0, 0.1};
    double v[2][3][ENS_MAX];
    long steps[2] = {0, 0};
    int done[2] = {0, 0};
    double given[3];
    const char *refs = getenv("BENCH_WALK_ENSEMBLE_REF");
    const int nsets = refs ? 1 : 2;
    if (refs && sscanf(refs, "%lf,%lf,%lf", &given[0], &given[1], &given[2]) != 3) {
        fprintf(stderr, "bench_walk: BENCH_WALK_ENSEMBLE_REF=%s: expected speed,step,COT\n", refs);
        return 1;
    }
    for (int s = 0; s < nsets; s++)
        for (int i = 0; i < n; i++) {
            hw_gait_summary g;
            long ns;
            int c;
            if (quiet_run(m, scale[s], (double)(i - n / 2) * 3e-9, &g, &ns, &c))
                return 1;
            v[s][0][i] = g.speed;
            v[s][1][i] = g.step_length;
            v[s][2][i] = g.cot_metab;
            steps[s] += ns;
            done[s] += c;
        }
    for (int i = 0; refs && i < n; i++)
        for (int q = 0; q < 3; q++)
            v[1][q][i] = given[q];
    static const char *name[3] = {"speed", "step length", "COT"};
    if (getenv("BENCH_WALK_ENSEMBLE_LIST")) /* per start: default and 10x tighter figures */
        for (int i = 0; i < n; i++)
            printf("  start %+3d: speed %.7f / %.7f  step %.7f / %.7f  COT %.7f / %.7f\n", i - n / 2,
                   v[0][0][i], v[1][0][i], v[0][1][i], v[1][1][i], v[0][2][i], v[1][2][i]);
    printf("ensemble of %d starts (HAT angle + k*3e-9 rad): default %d completed, %.0f steps mean; "
           "10x tighter %d completed, %.0f steps mean\n", n, done[0], (double)steps[0] / n, done[1],
           (double)steps[1] / n);
    for (int q = 0; q < 3; q++) {
        double ref = 0.0, lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < n; i++)
            ref += v[1][q][i] / n;
        double tmax = 0.0, dmax = 0.0, drms = 0.0;
        for (int i = 0; i < n; i++) {
            tmax = fmax(tmax, fabs(v[1][q][i] - ref) / ref);
            double e = fabs(v[0][q][i] - ref) / ref;
            dmax = fmax(dmax, e);
            drms += e * e / n;
            lo = fmin(lo, v[0][q][i]);
            hi = fmax(hi, v[0][q][i]);
        }
        printf("  %-11s reference %.6g (tight spread %.1e): default %.6g..%.6g, relative error max "
               "%.1e rms %.1e\n", name[q], ref, tmax, lo, hi, dmax, sqrt(drms));
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    const char *params = argc > 2 ? argv[2] : "";
    static hw_walker_model m;
    char err[1024];
    if (hw_walker_model_load(&m, model, params[0] ? params : NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bench_walk: %s\n", err);
        return 1;
    }
    if (argc > 3)
        m.duration = atof(argv[3]);
    printf("bench_walk: %s + %s, %.1f s, rtol %g atol %g\n", model, params[0] ? params : "(no params)",
           m.duration, m.cfg.rtol,
           m.cfg.atol);
    hw_gait_summary g0, g1, g2;
    /* BENCH_WALK_KLU_ONLY=1: skip the dense run (quicker A/B comparisons) */
    if (run(&m, HW_SOLVER_KLU, 1.0, 1, &g0) ||
        (!getenv("BENCH_WALK_KLU_ONLY") && run(&m, HW_SOLVER_DENSE, 1.0, 0, &g1)))
        return 1;
    /* "klu-0": KLU on the whole Newton matrix, without the static-pivot elimination (the model's
     * integrator: static_elim: 0) */
    if (!getenv("BENCH_WALK_KLU_ONLY") && m.cfg.static_elim) {
        static hw_walker_model m0;
        m0 = m;
        m0.cfg.static_elim = 0;
        if (run(&m0, HW_SOLVER_KLU, 1.0, 0, &g1))
            return 1;
    }
    /* BENCH_WALK_STEPS=1: one more KLU run (untimed for comparisons) with the step diagnosis */
    if (getenv("BENCH_WALK_STEPS") && run(&m, HW_SOLVER_KLU, 1.0, 2, &g1))
        return 1;
    if (getenv("BENCH_WALK_CONVERGENCE")) {
        if (run(&m, HW_SOLVER_KLU, 0.1, 0, &g1) || run(&m, HW_SOLVER_KLU, 0.01, 0, &g2))
            return 1;
        printf("convergence (default vs 100x tighter): speed %.2e m/s, step length %.2e m, "
               "COT %.2e (relative %.2e, %.2e, %.2e)\n",
               fabs(g0.speed - g2.speed), fabs(g0.step_length - g2.step_length),
               fabs(g0.cot_metab - g2.cot_metab), fabs(g0.speed - g2.speed) / g2.speed,
               fabs(g0.step_length - g2.step_length) / g2.step_length,
               fabs(g0.cot_metab - g2.cot_metab) / g2.cot_metab);
    }
    /* BENCH_WALK_ENSEMBLE=N: the convergence statement over N perturbed starts.  A single
     * default-vs-tight pair is one sample of the integration error: at the default tolerances the
     * discrete events (contact re-touches, gait transitions) turn an error of ~1e-6 into a path
     * that differs by a few 1e-3 in the 20 s speed, and which runs do so depends on the last bits of
     * the start.  So N starts with the HAT angle perturbed by k*3e-9 rad (k = -N/2 .. N/2, far
     * below any physical meaning) are run at the default and at 10x tighter tolerances; the
     * reference is the tight ensemble's mean (its own spread is printed: it must be far smaller). */
    if (getenv("BENCH_WALK_ENSEMBLE"))
        return ensemble(&m, atoi(getenv("BENCH_WALK_ENSEMBLE")));
    return 0;
}
