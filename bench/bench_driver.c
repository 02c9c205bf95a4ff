/* bench_driver — the integrator driver's share of a GH2010 walk, and a bit-identity check.
 *   build/bench/bench_driver [model] [rounds]          (default data/models/gh2010.yaml, 5 rounds)
 * Runs the walk `rounds` times unprofiled (KLU) and once profiled, and prints the minimum wall
 * time, the solver counts, and two FNV-1a hashes: of the whole 1 ms record (every byte of every
 * hw_walker_sample) and of the final state (every bit).  Two builds that print the same hashes
 * computed the same walk bit for bit; the test suite's pinned hash only covers 9-digit summary
 * figures.  BENCH_DRIVER_DENSE=1 adds the dense solver (same figures); BENCH_DRIVER_PROFILED=N
 * takes N profiled walks and prints the minimum of each part too; BENCH_DRIVER_JACOBIAN=analytic (or
 * fd) overrides the model file's integrator.jacobian; BENCH_DRIVER_PARAMS=FILE applies a parameter file;
 * BENCH_DRIVER_UNPROFILED=1 skips the profiled walk (rounds = 1: one walk, for callgrind).  Prints figures; no pass/fail. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/hw.h"
#include "model/walker.h"


/* hw_walker_run called through a pointer, so that it stays a function of its own in every build
 * (link-time or profile-guided optimisation would inline it here) and
 * `valgrind --tool=callgrind --toggle-collect=hw_walker_run` counts the walk alone. */
static int (*volatile run_walk)(hw_walker *) = hw_walker_run;

/* One walk; returns 0 and fills wall, stats and hashes, or 1 on failure (message on stderr). */
static int walk(const hw_walker_model *m0, hw_solver solver, int profile, double *wall, hw_sim_stats *st,
                uint64_t *h_rec, uint64_t *h_end)
{
    static hw_walker_model m;
    m = *m0;
    m.cfg.solver = solver;
    m.cfg.profile = profile;
    hw_walker w;
    char err[512];
    if (hw_walker_init(&w, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_driver: %s\n", err);
        return 1;
    }
    if (run_walk(&w) != 0 || w.outcome != HW_WALKER_COMPLETED) {
        fprintf(stderr, "bench_driver: run did not complete: %s\n", w.message);
        hw_walker_deinit(&w);
        return 1;
    }
    *wall = w.wall;
    *st = w.stats;
    *h_rec = hw_fnv1a(HW_FNV1A_INIT, w.rec, (size_t)w.nrec * sizeof *w.rec);
    *h_end = hw_fnv1a(HW_FNV1A_INIT, hw_sim_state(w.sim), (size_t)w.ny * sizeof(double));
    hw_walker_deinit(&w);
    return 0;
}

static int bench(const hw_walker_model *m, hw_solver solver, int rounds)
{
    double best = 1e300, wall = 0.0;
    hw_sim_stats st, sp;
    uint64_t hr = 0, he = 0, hr1 = 0, he1 = 0;
    for (int r = 0; r < rounds; r++) {
        if (walk(m, solver, 0, &wall, &st, &hr1, &he1))
            return 1;
        if (r > 0 && (hr1 != hr || he1 != he)) {
            fprintf(stderr, "bench_driver: round %d gave a different walk (not deterministic)\n", r);
            return 1;
        }
        hr = hr1;
        he = he1;
        if (wall < best)
            best = wall;
    }
    if (getenv("BENCH_DRIVER_UNPROFILED")) { /* the rounds only (one walk per round under callgrind) */
        printf("%-5s wall min %.3f s of %d (%.0fx real time)\n", solver == HW_SOLVER_KLU ? "klu" : "dense",
               best, rounds, m->duration / best);
        printf("      steps %ld rhs %ld+%ld jac %ld (colours %d) setups %ld newton %ld etf %ld ncf %ld events %ld "
               "reinits %ld\n", st.steps, st.rhs_evals, st.rhs_evals_jac, st.jac_evals, st.jac_colors,
               st.lin_setups, st.lin_solves, st.err_test_fails, st.conv_fails, st.events, st.reinits);
        printf("      record hash %016llx final-state hash %016llx\n", (unsigned long long)hr,
               (unsigned long long)he);
        return 0;
    }
    if (walk(m, solver, 1, &wall, &sp, &hr1, &he1))
        return 1;
    /* BENCH_DRIVER_PROFILED=N: N profiled walks, the minimum of each part (finer A/B of one part) */
    const char *pe = getenv("BENCH_DRIVER_PROFILED");
    int np = pe ? atoi(pe) : 1;
    hw_sim_stats pm = sp;
    double pw = wall;
    for (int r = 1; r < np; r++) {
        hw_sim_stats s2;
        uint64_t a, b;
        if (walk(m, solver, 1, &wall, &s2, &a, &b))
            return 1;
        pw = wall < pw ? wall : pw;
        pm.time_rhs = s2.time_rhs < pm.time_rhs ? s2.time_rhs : pm.time_rhs;
        pm.time_jac = s2.time_jac < pm.time_jac ? s2.time_jac : pm.time_jac;
        pm.time_lin = s2.time_lin < pm.time_lin ? s2.time_lin : pm.time_lin;
        pm.time_events = s2.time_events < pm.time_events ? s2.time_events : pm.time_events;
    }
    const char *name = solver == HW_SOLVER_KLU ? "klu" : "dense";
    printf("%-5s wall min %.3f s of %d (%.0fx real time) | profiled %.3f s: rhs %.3f jac %.3f lin %.3f "
           "ev %.3f\n",
           name, best, rounds, m->duration / best, wall, sp.time_rhs, sp.time_jac, sp.time_lin,
           sp.time_events);
    printf("      steps %ld rhs %ld+%ld jac %ld (colours %d) setups %ld newton %ld etf %ld ncf %ld "
           "events %ld reinits %ld outputs %ld\n",
           st.steps, st.rhs_evals, st.rhs_evals_jac, st.jac_evals, st.jac_colors, st.lin_setups,
           st.lin_solves, st.err_test_fails, st.conv_fails, st.events, st.reinits, st.outputs);
    if (np > 1)
        printf("      profiled min of %d: wall %.4f rhs %.4f jac %.4f lin %.4f ev %.4f\n", np, pw, pm.time_rhs,
               pm.time_jac, pm.time_lin, pm.time_events);
    if (st.lin_core > 0)
        printf("      static elimination: %d variables, dense core %d, %ld set-ups handed to KLU\n", st.lin_peeled,
               st.lin_core, st.lin_fallbacks);
    printf("      record hash %016llx final-state hash %016llx%s\n", (unsigned long long)hr,
           (unsigned long long)he, (hr1 == hr && he1 == he) ? "" : " (profiled run differs!)");
    return 0;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    int rounds = argc > 2 ? atoi(argv[2]) : 5;
    if (rounds < 1)
        rounds = 1;
    static hw_walker_model m;
    char err[1024];
    if (hw_walker_model_load(&m, model, getenv("BENCH_DRIVER_PARAMS"), err, sizeof err) != 0) {
        fprintf(stderr, "bench_driver: %s\n", err);
        return 1;
    }
    const char *jac = getenv("BENCH_DRIVER_JACOBIAN");
    if (jac && strcmp(jac, "analytic") == 0) {
        m.jacobian = HW_WALKER_JAC_ANALYTIC;
    } else if (jac && strcmp(jac, "fd") == 0) {
        m.jacobian = HW_WALKER_JAC_FD;
    } else if (jac) {
        fprintf(stderr, "bench_driver: BENCH_DRIVER_JACOBIAN: expected fd or analytic, got '%s'\n", jac);
        return 1;
    }
    printf("bench_driver: %s, %.1f s walk, %d rounds, jacobian %s\n", model, m.duration, rounds,
           m.jacobian == HW_WALKER_JAC_ANALYTIC ? "analytic" : "fd");
    if (bench(&m, HW_SOLVER_KLU, rounds))
        return 1;
    if (getenv("BENCH_DRIVER_DENSE") && bench(&m, HW_SOLVER_DENSE, rounds))
        return 1;
    return 0;
}
