/* bench_endo_walk — the thesis's Chapter 3 walker (Endo 2012) beside GH2010, measured in the same
 * process.
 *   build/bench/bench_endo_walk [rounds] [model params]
 *   (default 3 rounds; data/models/endo2012_walker.yaml with data/params/endo2012_p1_optimal.yaml)
 * Walks GH2010 (data/models/gh2010.yaml) and the Endo walker `rounds` times each, alternately (so
 * both see the same machine load), and prints for each the minimum wall time, the real-time factor,
 * the solver counts and the outcome, then the Endo walker's cost per simulated second relative to
 * GH2010's.  Instruction counts: `valgrind --tool=callgrind build/bench/bench_endo_walk 1` (the
 * callgrind.out's per-function totals split the two walks by hw_walker_run's callers).  Prints
 * figures; no pass/fail. */
#include <stdio.h>
#include <stdlib.h>

#include "model/walker.h"

typedef struct one {
    const char *label;
    hw_walker_model m;
    double best;
    hw_sim_stats st;
    hw_walker_outcome outcome;
    double t_end;
} one;

/* One walk of o->m; 0, or 1 on a set-up failure (message on stderr). */
static int walk(one *o)
{
    hw_walker w;
    char err[512];
    if (hw_walker_init(&w, &o->m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_endo_walk: %s: %s\n", o->label, err);
        return 1;
    }
    if (hw_walker_run(&w) != 0) {
        fprintf(stderr, "bench_endo_walk: %s: %s\n", o->label, w.message);
        hw_walker_deinit(&w);
        return 1;
    }
    if (w.wall < o->best) {
        o->best = w.wall;
        o->st = w.stats;
    }
    o->outcome = w.outcome;
    o->t_end = w.t_end;
    hw_walker_deinit(&w);
    return 0;
}

static one G, E;

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 3;
    if (rounds < 1)
        rounds = 1;
    const char *model = argc > 3 ? argv[2] : "data/models/endo2012_walker.yaml";
    const char *params = argc > 3 ? argv[3] : "data/params/endo2012_p1_optimal.yaml";
    char err[1024];
    G.label = "gh2010";
    E.label = "endo2012";
    if (hw_walker_model_load(&G.m, "data/models/gh2010.yaml", NULL, err, sizeof err) != 0 ||
        hw_walker_model_load(&E.m, model, params, err, sizeof err) != 0) {
        fprintf(stderr, "bench_endo_walk: %s\n", err);
        return 1;
    }
    G.best = E.best = 1e300;
    for (int r = 0; r < rounds; r++)
        if (walk(&G) || walk(&E))
            return 1;
    printf("bench_endo_walk: %d rounds each, alternating; %s + %s\n", rounds, model, params);
    const one *o[2] = {&G, &E};
    for (int k = 0; k < 2; k++) {
        const hw_sim_stats *s = &o[k]->st;
        printf("%-9s %s at %.3f s; wall min %.3f s (%.1fx real time) | steps %ld rhs %ld+%ld jac %ld "
               "events %ld reinits %ld\n",
               o[k]->label, hw_walker_outcome_name(o[k]->outcome), o[k]->t_end, o[k]->best,
               o[k]->t_end / o[k]->best, s->steps, s->rhs_evals, s->rhs_evals_jac, s->jac_evals,
               s->events, s->reinits);
    }
    printf("endo2012 / gh2010 per simulated second: wall %.2f, steps %.2f, rhs %.2f\n",
           (E.best / E.t_end) / (G.best / G.t_end),
           ((double)E.st.steps / E.t_end) / ((double)G.st.steps / G.t_end),
           ((double)(E.st.rhs_evals + E.st.rhs_evals_jac) / E.t_end) /
               ((double)(G.st.rhs_evals + G.st.rhs_evals_jac) / G.t_end));
    return 0;
}
