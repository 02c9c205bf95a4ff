/* Cost of the muscle calls the walking RHS makes: one hw_hill_derivs call (states spread over the
 * working range, so every branch of the force-velocity inversion is taken), geometry + derivatives +
 * torques + Minetti rate for GH2010's 14 MTUs (data/models/gh2010_muscles.yaml on
 * data/models/skeleton7.yaml), and the same with Umberger / Bhargava metabolics.  Prints ns per call.
 * Run from the repository root:
 *   make build/bench/bench_muscle && build/bench/bench_muscle [iterations] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "core/body.h"
#include "core/doc.h"
#include "muscle/muscle.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define NSTATES 256

int main(int argc, char **argv)
{
    long iters = argc > 1 ? atol(argv[1]) : 2000000;
    if (iters < 1000) iters = 1000;
    char err[512];
    hw_skeleton s;
    if (hw_skeleton_load(&s, "data/models/skeleton7.yaml", err, sizeof err)) {
        fprintf(stderr, "bench_muscle: %s\n", err);
        return 1;
    }
    hw_doc *doc = hw_doc_load("data/models/gh2010_muscles.yaml", err, sizeof err);
    static hw_muscle_set set;
    if (!doc || hw_muscles_from_doc(&set, doc, &s, err, sizeof err)) {
        fprintf(stderr, "bench_muscle: %s\n", err);
        hw_doc_destroy(&doc);
        return 1;
    }
    hw_doc_destroy(&doc);

    /* a spread of states: activation 0.01..1, CE 0.6..1.4 l_opt, tendon force 0..1.5 Fmax */
    const hw_hill_params *p = &set.m[0].p;
    double lm[NSTATES], a[NSTATES], lc[NSTATES];
    unsigned r = 12345;
    for (int i = 0; i < NSTATES; i++) {
        r = r * 1103515245u + 12345u;
        double u1 = (double)(r >> 8) / 16777216.0;
        r = r * 1103515245u + 12345u;
        double u2 = (double)(r >> 8) / 16777216.0;
        r = r * 1103515245u + 12345u;
        double u3 = (double)(r >> 8) / 16777216.0;
        a[i] = 0.01 + 0.99 * u1;
        lc[i] = p->l_opt * (0.6 + 0.8 * u2);
        lm[i] = lc[i] + hw_hill_se_length(p, 1.5 * p->Fmax * u3);
    }
    double sink = 0;
    hw_hill_out o;
    double t0 = now();
    for (long it = 0; it < iters; it++) {
        int i = (int)(it & (NSTATES - 1));
        hw_hill_derivs(p, lm[i], 0.5, a[i], lc[i], &o);
        sink += o.dl_ce;
    }
    double t1 = now();
    printf("hw_hill_derivs (SOL, spread states):          %7.1f ns/call\n", 1e9 * (t1 - t0) / iters);
    t0 = now();
    for (long it = 0; it < iters; it++) {
        int i = (int)(it & (NSTATES - 1));
        hw_hill_derivs(p, lm[i], 0.5, a[i], lc[i], &o);
        hw_metab_in in = hw_metab_in_from(&o, a[i], lc[i]);
        sink += hw_metab_rate(HW_METAB_MINETTI, p, &in);
    }
    t1 = now();
    printf("hw_hill_derivs + hw_metab_rate:               %7.1f ns/call\n", 1e9 * (t1 - t0) / iters);

    /* 14 MTUs: geometry from q, derivatives, torques, metabolic rate */
    double q[NSTATES / 16][HW_MAX_Q];
    for (int k = 0; k < NSTATES / 16; k++)
        for (int j = 0; j < HW_MAX_Q; j++) q[k][j] = 0.2 * sin(1.7 * j + 0.3 * k);
    const char *names[3] = {"minetti", "umberger", "bhargava"};
    long it14 = iters / 14;
    for (int mk = 0; mk < 3; mk++) {
        double Q[HW_MAX_Q] = {0};
        t0 = now();
        for (long it = 0; it < it14; it++) {
            const double *qq = q[it & (NSTATES / 16 - 1)];
            for (int m = 0; m < set.n; m++) {
                const hw_muscle_def *md = &set.m[m];
                double l = hw_geom_length(&md->g, qq, NULL, NULL);
                double lce = md->p.l_opt * (0.9 + 0.01 * m);
                hw_hill_derivs(&md->p, l, 0.3, 0.3, lce, &o);
                hw_geom_add_torques(&md->g, qq, o.F_se, Q);
                hw_metab_in in = hw_metab_in_from(&o, 0.3, lce);
                sink += hw_metab_rate((hw_metab_kind)mk, &md->p, &in);
            }
        }
        t1 = now();
        sink += Q[3];
        printf("14 MTUs (geometry+derivs+torques+%-8s):   %7.1f ns per RHS (%.1f ns per MTU)\n", names[mk],
               1e9 * (t1 - t0) / it14, 1e9 * (t1 - t0) / it14 / set.n);
    }
    printf("(checksum %.6g, %ld iterations)\n", sink, iters);
    return 0;
}
