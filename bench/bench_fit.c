/* bench_fit — seconds per clamped-model fit (thesis Chapter 2, steps 1–5) on Winter (1991) data with
 * participant-1 scaling, with the shipped model file's GA/local budgets.  Prints the fit's headline
 * numbers so a speed change that also changes the answer is visible.
 * Usage: build/bench/bench_fit [repeats (default 3)] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "gait/refdata.h"
#include "study/clamped.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 3;
    if (reps < 1)
        reps = 1;
    char err[512];
    hw_refdata ref;
    hw_clamped_model m;
    hw_participant p[HW_MAX_PARTICIPANTS];
    int np = 0;
    if (hw_refdata_load(&ref, "data/reference/winter1991_normal.csv", err, sizeof err) ||
        hw_clamped_load(&m, "data/models/endo2012_clamped.yaml", err, sizeof err) ||
        hw_refdata_participants_load("data/participants.csv", p, HW_MAX_PARTICIPANTS, &np, err,
                                     sizeof err)) {
        fprintf(stderr, "bench_fit: %s (run from the repository root)\n", err);
        return 1;
    }
    hw_clamped_input in;
    if (hw_clamped_input_from_ref(&in, &ref, &p[0], err, sizeof err)) {
        fprintf(stderr, "bench_fit: %s\n", err);
        return 1;
    }
    static hw_clamped_result r;
    hw_clamped_fit_info info;
    double best = 1e30, total = 0;
    for (int k = 0; k < reps; k++) {
        double t = now();
        if (hw_clamped_fit(&m, &in, 1, &r, &info, err, sizeof err)) {
            fprintf(stderr, "bench_fit: %s\n", err);
            return 1;
        }
        t = now() - t;
        total += t;
        if (t < best)
            best = t;
    }
    long ev = 0;
    for (int s = 1; s <= 5; s++)
        ev += info.evals[s];
    printf("bench_fit: %d fit(s), %.3f s per fit (best %.3f s), %ld objective evaluations per fit "
           "(%.2f us each)\n",
           reps, total / reps, best, ev, 1e6 * best / (double)ev);
    printf("bench_fit: GA pop %d x %d generations, %d local starts x %d evals\n", m.fit.ga_pop,
           m.fit.ga_gens, m.fit.local_starts, m.fit.local_evals);
    printf("bench_fit: knee R2 %.4f, cmt %.4f, %%REC %.1f, ET k->h %.4f, ActPos %.4f\n", r.r2_knee,
           r.cmt, r.rec_pct, r.et_k_h, r.act_pos);
    /* one evaluation (no fitting) */
    int n_eval = 2000;
    double t = now();
    for (int k = 0; k < n_eval; k++)
        hw_clamped_evaluate(&m, &in, &r.par, &r);
    t = now() - t;
    printf("bench_fit: full model evaluation (all units + measures) %.1f us\n", 1e6 * t / n_eval);
    return 0;
}
