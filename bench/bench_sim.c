/* bench_sim — the integrator driver on the passive fall of the 7-segment skeleton (model/passive.h):
 * simulated seconds per wall second with KLU and with the dense solver (same process, same run),
 * their ratio, the wall-clock profile of one run, and the RHS cost in ns per call.  A chain of
 * coupled oscillators shows where the sparse solver pays (larger n, banded Jacobian).
 * Usage: bench_sim [model.yaml] (default data/models/skeleton7.yaml).  Prints figures; no pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/sim.h"
#include "model/passive.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One passive fall; returns wall seconds. */
static double passive_once(hw_passive *pm, hw_solver solver, double T, hw_sim_stats *st)
{
    hw_sim_config c = hw_sim_default_config();
    c.solver = solver;
    char err[512];
    double t0 = now();
    hw_sim *sim = hw_passive_sim(pm, &c, err, sizeof err);
    if (sim == NULL) {
        fprintf(stderr, "bench_sim: %s\n", err);
        exit(1);
    }
    if (hw_sim_run(sim, T) != HW_SIM_REACHED_END) {
        fprintf(stderr, "bench_sim: run failed: %s\n", hw_sim_message(sim));
        exit(1);
    }
    hw_sim_get_stats(sim, st);
    hw_sim_destroy(&sim);
    return now() - t0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int chain_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    const int n = *(const int *)u;
    const double *x = y, *v = y + n;
    for (int i = 0; i < n; i++) {
        double kl = (i % 2) ? 400.0 : 1.0, kr = (i % 2) ? 1.0 : 400.0;
        double xl = i > 0 ? x[i - 1] : 0.0, xr = i < n - 1 ? x[i + 1] : 0.0;
        double vl = i > 0 ? v[i - 1] : 0.0, vr = i < n - 1 ? v[i + 1] : 0.0;
        yd[i] = v[i];
        yd[n + i] = kl * (xl - x[i]) + kr * (xr - x[i]) + 0.3 * (vl - v[i]) + 0.3 * (vr - v[i]);
    }
    return 0;
}

#define CHAIN_MAX 240

static double chain_wall(int n, hw_solver solver, hw_sim_stats *st)
{
    hw_sim_config c = hw_sim_default_config();
    c.solver = solver;
    c.rtol = 1e-8;
    c.atol = 1e-10;
    char err[256];
    double t0 = now();
    hw_sim *sim = hw_sim_create(&c, chain_rhs, &n, err, sizeof err);
    hw_sim_add_part(sim, "x", n);
    hw_sim_add_part(sim, "v", n);
    for (int i = 0; i < n; i++) {
        int lo = i > 0 ? i - 1 : i, hi = i < n - 1 ? i + 1 : i;
        hw_sim_depends(sim, i, 1, n + i, 1);
        hw_sim_depends(sim, n + i, 1, lo, hi - lo + 1);
        hw_sim_depends(sim, n + i, 1, n + lo, hi - lo + 1);
    }
    double y0[2 * CHAIN_MAX] = {0};
    for (int i = 0; i < n; i++)
        y0[i] = 0.1 * sin(1.0 + i);
    hw_sim_start(sim, 0.0, y0);
    if (hw_sim_run(sim, 2.0) != HW_SIM_REACHED_END)
        fprintf(stderr, "bench_sim: chain run failed: %s\n", hw_sim_message(sim));
    hw_sim_get_stats(sim, st);
    hw_sim_destroy(&sim);
    return now() - t0;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/skeleton7.yaml";
    char err[1024];
    hw_skeleton *s = malloc(sizeof *s);
    hw_passive *pm = malloc(sizeof *pm);
    if (s == NULL || pm == NULL || hw_skeleton_load(s, model, err, sizeof err) != 0) {
        fprintf(stderr, "bench_sim: %s\n", s && pm ? err : "out of memory");
        return 1;
    }
    hw_passive_params pp;
    hw_passive_default_params(&pp);
    if (hw_passive_init(pm, s, &pp, err, sizeof err) != 0) {
        fprintf(stderr, "bench_sim: %s\n", err);
        return 1;
    }
    const double T = 5.0;
    printf("passive fall of %s (%d states, %d contact points), %.0f s, rtol 1e-6 atol 1e-8\n", model,
           2 * pm->s.nq, pm->npts, T);
    /* KLU and dense runs interleaved (the machine is shared: load hits both alike); best and median */
    enum { REPS = 21 };
    double wk[REPS], wd[REPS];
    hw_sim_stats sk, sd;
    for (int r = 0; r < REPS; r++) {
        wk[r] = passive_once(pm, HW_SOLVER_KLU, T, &sk);
        wd[r] = passive_once(pm, HW_SOLVER_DENSE, T, &sd);
    }
    qsort(wk, REPS, sizeof wk[0], cmp_double);
    qsort(wd, REPS, sizeof wd[0], cmp_double);
    double rk = T / wk[0], rd = T / wd[0], mk = T / wk[REPS / 2], md = T / wd[REPS / 2];
    printf("  KLU  : %8.1f simulated s / wall s best, %8.1f median of %d  (steps %ld, RHS %ld + %ld for "
           "Jacobians, %ld Jacobians, %d colours)\n", rk, mk, REPS, sk.steps, sk.rhs_evals, sk.rhs_evals_jac,
           sk.jac_evals, sk.jac_colors);
    printf("  dense: %8.1f simulated s / wall s best, %8.1f median of %d  (steps %ld, RHS %ld + %ld for "
           "Jacobians, %ld Jacobians)\n", rd, md, REPS, sd.steps, sd.rhs_evals, sd.rhs_evals_jac, sd.jac_evals);
    printf("  ratio KLU / dense: %.2f (best), %.2f (median)\n", rk / rd, mk / md);

    /* profile of one run each */
    for (int k = 0; k < 2; k++) {
        hw_sim_config c = hw_sim_default_config();
        c.solver = k ? HW_SOLVER_DENSE : HW_SOLVER_KLU;
        c.profile = 1;
        hw_sim *sim = hw_passive_sim(pm, &c, err, sizeof err);
        hw_sim_run(sim, T);
        hw_sim_stats st;
        hw_sim_get_stats(sim, &st);
        printf("  profile %-5s: total %.2f ms; RHS (all calls) %.2f ms; FD Jacobian (incl. its RHS) %.2f ms; "
               "linear setup+solve %.2f ms; events %.2f ms\n", k ? "dense" : "KLU", 1e3 * st.time_total,
               1e3 * st.time_rhs, 1e3 * st.time_jac, 1e3 * st.time_lin, 1e3 * st.time_events);
        hw_sim_destroy(&sim);
    }

    /* RHS cost at the initial state (feet in the air) and standing on the ground */
    double y[2 * HW_MAX_Q], yd[2 * HW_MAX_Q];
    memcpy(y, pm->y0, sizeof y);
    for (int k = 0; k < 2; k++) {
        if (k == 1)
            y[1] -= pp.drop + 0.005; /* 5 mm into the ground: contact forces active */
        long n = 0;
        double t0 = now(), el = 0.0, sink = 0.0;
        do {
            for (int r = 0; r < 10000; r++) {
                hw_passive_rhs(0.0, y, yd, pm);
                sink += yd[2 * pm->s.nq - 1];
            }
            n += 10000;
            el = now() - t0;
        } while (el < 0.5);
        printf("  RHS (%s): %.0f ns/call  (%ld calls; checksum %.3g)\n", k ? "in contact" : "airborne",
               1e9 * el / (double)n, n, sink / (double)n);
    }

    /* a system where sparsity pays: chain of n masses (2n states, tridiagonal blocks) */
    printf("chain of coupled oscillators, 2 s, rtol 1e-8 (KLU with coloured FD Jacobian vs dense):\n");
    for (int n = 30; n <= CHAIN_MAX; n *= 2) {
        hw_sim_stats a, b;
        double ck = chain_wall(n, HW_SOLVER_KLU, &a), cd = chain_wall(n, HW_SOLVER_DENSE, &b);
        printf("  n = %3d states: KLU %.3f s (%d colours, %ld FD RHS)  dense %.3f s (%ld FD RHS)  "
               "ratio KLU speed / dense %.2f\n", 2 * n, ck, a.jac_colors, a.rhs_evals_jac, cd, b.rhs_evals_jac,
               cd / ck);
    }
    free(s);
    free(pm);
    return 0;
}
