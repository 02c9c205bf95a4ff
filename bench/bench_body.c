/* Cost of the rigid-body calls the walking RHS makes, for data/models/skeleton7.yaml (9 DOF):
 * hw_kin_update, CRBA mass matrix, RNEA bias, forward dynamics (CRBA + RNEA + Cholesky), and a naive
 * baseline in the same process: M assembled from nq RNEA calls (unit q̈, g = 0, q̇ = 0) + bias + the
 * same Cholesky.  Prints ns per call and the ratio.  Run from the repository root:
 *   make build/bench/bench_body && build/bench/bench_body [iterations] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/body.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define NSTATES 64

/* Naive forward dynamics: M column by column from RNEA, then Cholesky. */
static int naive_forward(const hw_skeleton *s, const hw_skeleton *s0, const hw_kin *k, const hw_kin *k0,
                         const double *Q, double *qdd, double *M)
{
    const int n = s->nq;
    double h[HW_MAX_Q], col[HW_MAX_Q], e[HW_MAX_Q] = {0}, y[HW_MAX_Q];
    for (int j = 0; j < n; j++) {
        e[j] = 1.0;
        hw_dyn_inverse(s0, k0, e, col);
        e[j] = 0.0;
        for (int i = 0; i < n; i++)
            M[i * n + j] = col[i];
    }
    hw_dyn_bias(s, k, h);
    for (int j = 0; j < n; j++) {
        double d = M[j * n + j];
        for (int p = 0; p < j; p++)
            d -= M[j * n + p] * M[j * n + p];
        if (!(d > 0))
            return -1;
        d = sqrt(d);
        M[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double x = M[i * n + j];
            for (int p = 0; p < j; p++)
                x -= M[i * n + p] * M[j * n + p];
            M[i * n + j] = x / d;
        }
    }
    for (int i = 0; i < n; i++) {
        double x = Q[i] - h[i];
        for (int p = 0; p < i; p++)
            x -= M[i * n + p] * y[p];
        y[i] = x / M[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double x = y[i];
        for (int p = i + 1; p < n; p++)
            x -= M[p * n + i] * qdd[p];
        qdd[i] = x / M[i * n + i];
    }
    return 0;
}

int main(int argc, char **argv)
{
    long iters = argc > 1 ? atol(argv[1]) : 400000;
    if (iters < NSTATES)
        iters = NSTATES;
    hw_skeleton s, s0;
    char err[512];
    if (hw_skeleton_load(&s, "data/models/skeleton7.yaml", err, sizeof err) != 0) {
        fprintf(stderr, "bench_body: %s\n", err);
        return 1;
    }
    s0 = s;
    s0.gravity = 0;
    const int n = s.nq;
    static double q[NSTATES][HW_MAX_Q], qd[NSTATES][HW_MAX_Q], Q[NSTATES][HW_MAX_Q];
    unsigned long long x = 88172645463325252ull;
    for (int j = 0; j < NSTATES; j++)
        for (int i = 0; i < n; i++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            q[j][i] = ((double)(x >> 11) / 9007199254740992.0 - 0.5) * 2.0;
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            qd[j][i] = ((double)(x >> 11) / 9007199254740992.0 - 0.5) * 4.0;
            Q[j][i] = 10.0 * qd[j][i];
        }
    hw_kin k, k0;
    double M[HW_MAX_Q * HW_MAX_Q], h[HW_MAX_Q], qdd[HW_MAX_Q], work[HW_MAX_Q * HW_MAX_Q + 2 * HW_MAX_Q];
    double sink = 0, t0, t_kin, t_mass, t_bias, t_fd, t_fd_full, t_naive;
    const double zero[HW_MAX_Q] = {0};

    t0 = now();
    for (long it = 0; it < iters; it++) {
        hw_kin_update(&s, q[it % NSTATES], qd[it % NSTATES], &k);
        sink += k.origin[3][1];
    }
    t_kin = now() - t0;

    hw_kin kk[NSTATES];
    for (int j = 0; j < NSTATES; j++)
        hw_kin_update(&s, q[j], qd[j], &kk[j]);
    t0 = now();
    for (long it = 0; it < iters; it++) {
        hw_dyn_mass_matrix(&s, &kk[it % NSTATES], M);
        sink += M[n + 5];
    }
    t_mass = now() - t0;
    t0 = now();
    for (long it = 0; it < iters; it++) {
        hw_dyn_bias(&s, &kk[it % NSTATES], h);
        sink += h[4];
    }
    t_bias = now() - t0;
    int bad = 0;
    t0 = now();
    for (long it = 0; it < iters; it++) {
        bad |= hw_dyn_forward(&s, &kk[it % NSTATES], Q[it % NSTATES], qdd, work);
        sink += qdd[6];
    }
    t_fd = now() - t0;
    /* its two parts as the walker's cache uses them: factor (CRBA + RNEA + LTDL) and solve alone */
    double Hf[HW_MAX_Q * HW_MAX_Q], hf[HW_MAX_Q], xs[HW_MAX_Q];
    t0 = now();
    for (long it = 0; it < iters; it++) {
        bad |= hw_dyn_factor(&s, &kk[it % NSTATES], Hf, hf);
        sink += Hf[n + 1];
    }
    double t_factor = now() - t0;
    t0 = now();
    for (long it = 0; it < iters; it++) {
        bad |= hw_dyn_solve(&s, Hf, hf, Q[it % NSTATES], qdd, xs);
        sink += qdd[6];
    }
    double t_solve = now() - t0;
    /* what the RHS does: kinematics + forward dynamics */
    t0 = now();
    for (long it = 0; it < iters; it++) {
        hw_kin_update(&s, q[it % NSTATES], qd[it % NSTATES], &k);
        bad |= hw_dyn_forward(&s, &k, Q[it % NSTATES], qdd, work);
        sink += qdd[6];
    }
    t_fd_full = now() - t0;
    /* naive baseline: kinematics + M from nq RNEA columns + bias + Cholesky */
    double maxdiff = 0;
    t0 = now();
    for (long it = 0; it < iters; it++) {
        hw_kin_update(&s, q[it % NSTATES], qd[it % NSTATES], &k);
        hw_kin_update(&s0, q[it % NSTATES], zero, &k0);
        bad |= naive_forward(&s, &s0, &k, &k0, Q[it % NSTATES], qdd, M);
        sink += qdd[6];
    }
    t_naive = now() - t0;
    /* same answer? (guards against benchmarking a wrong baseline) */
    for (int j = 0; j < NSTATES; j++) {
        double a[HW_MAX_Q], b[HW_MAX_Q];
        hw_kin_update(&s, q[j], qd[j], &k);
        hw_kin_update(&s0, q[j], zero, &k0);
        hw_dyn_forward(&s, &k, Q[j], a, work);
        naive_forward(&s, &s0, &k, &k0, Q[j], b, M);
        for (int i = 0; i < n; i++)
            maxdiff = fmax(maxdiff, fabs(a[i] - b[i]) / (1.0 + fabs(a[i])));
    }
    if (bad) {
        fprintf(stderr, "bench_body: forward dynamics failed\n");
        return 1;
    }
    const double ns = 1e9 / (double)iters;
    printf("bench_body: skeleton7 (nq = %d), %ld iterations each, %d distinct states\n", n, iters, NSTATES);
    printf("  hw_kin_update                        %8.1f ns/call\n", t_kin * ns);
    printf("  hw_dyn_mass_matrix (CRBA)            %8.1f ns/call\n", t_mass * ns);
    printf("  hw_dyn_bias (RNEA)                   %8.1f ns/call\n", t_bias * ns);
    printf("  hw_dyn_forward (CRBA+RNEA+Cholesky)  %8.1f ns/call\n", t_fd * ns);
    printf("  hw_dyn_factor (CRBA+RNEA+LTDL)       %8.1f ns/call\n", t_factor * ns);
    printf("  hw_dyn_solve (factor reused)         %8.1f ns/call\n", t_solve * ns);
    printf("  kin_update + forward (RHS mechanics) %8.1f ns/call\n", t_fd_full * ns);
    printf("  baseline: kin + M by %d RNEA columns + bias + Cholesky %8.1f ns/call\n", n, t_naive * ns);
    printf("  speed-up of CRBA path over baseline  %8.2f x   (max rel. difference of q̈ %.1e)\n",
           t_naive / t_fd_full, maxdiff);
    printf("  (checksum %.6g)\n", sink);
    return 0;
}
