/* bench_gh2010_deviation — the smallest deviation from the published GH2010 gains that walks 20 s
 * from the foot-flat initial state (data/params/gh2010_foot_flat.yaml), found with the project's
 * NSGA-II (nsga2/).  Since the stance trunk PD was corrected (gh2010.yaml) the published set walks
 * from that state, so the answer is the published set itself (f2 = 0); the tool stays for variants
 * that do fall (other initial states, perturbed models).
 *   build/bench/bench_gh2010_deviation [pop] [generations] [seed]
 * Variables: u_i in [-0.5, 0.5], the natural log of a multiplier on one published gain group (below).
 * Objectives (minimised): f1 = 20 s - time walked (0 for a complete walk) + 10·(speed outside
 * [1.1, 1.5] m/s, m/s) + 0.1 per stride with an unexpected event sequence, the worse of a run at the
 * default tolerances and one 10x tighter; f2 = sum |u_i| (L1 distance from the published set in
 * log-gain space).  The initial population holds the published set and sparse deviations of it.
 * Prints the first front; the smallest f2 with f1 = 0 is the answer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "nsga2/nsga2.h"

#define NV 8
static const char *const GROUP[NV][3] = {
    {"glu_pd", "ham_pd", "hfl_pd"}, /* K_P (kp) */
    {"glu_pd", "ham_pd", "hfl_pd"}, /* K_D (kd) */
    {"sol_kf", NULL, NULL},         {"gas_kf", NULL, NULL}, {"vas_kf", NULL, NULL},
    {"hfl_kl", NULL, NULL},         {"hfl_lean", NULL, NULL}, {"ta_kl", NULL, NULL},
};
static const char *const FIELD[NV] = {"kp", "kd", "kp", "kp", "kp", "kp", "kp", "kp"};

static hw_walker_model BASE;

static int apply(hw_walker_model *m, const double *u)
{
    for (int v = 0; v < NV; v++)
        for (int k = 0; k < 3 && GROUP[v][k]; k++)
            for (int i = 0; i < m->ctrl.nterms; i++) {
                hw_ctrl_term *t = &m->ctrl.term[i];
                if (strcmp(t->name, GROUP[v][k]) != 0)
                    continue;
                if (FIELD[v][1] == 'p')
                    t->kp = BASE.ctrl.term[i].kp * exp(u[v]);
                else
                    t->kd = BASE.ctrl.term[i].kd * exp(u[v]);
            }
    return hw_ctrl_finalize(&m->ctrl, NULL, 0);
}

/* Time short of the duration (+ speed penalty) of one run at tolerance scale tol. */
static double short_of(const double *x, double tol)
{
    static hw_walker_model m;
    m = BASE;
    m.cfg.rtol *= tol;
    m.cfg.atol *= tol;
    hw_walker w;
    char err[256];
    if (apply(&m, x) != 0 || hw_walker_init(&w, &m, err, sizeof err) != 0)
        return m.duration + 100.0;
    hw_walker_run(&w);
    hw_gait_summary s;
    hw_gait_summarise(&w, NULL, &s, err, sizeof err);
    double f = m.duration - w.t_end;
    if (w.outcome == HW_WALKER_COMPLETED) {
        f = 0.0;
        if (s.speed < 1.1)
            f += 10 * (1.1 - s.speed);
        if (s.speed > 1.5)
            f += 10 * (s.speed - 1.5);
        if (!isfinite(s.speed))
            f += 10;
        if (s.sequence_ok < s.strides)
            f += 0.1 * (s.strides - s.sequence_ok);
    }
    hw_walker_deinit(&w);
    return f;
}

/* Robust walking: the worse of the default tolerances and 10x tighter ones (a gait that survives
 * only one integration error is not a gait). */
static int eval(void *ctx, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)g;
    double a = short_of(x, 1.0);
    double b = a > 0 ? a : short_of(x, 0.1);
    f[0] = a > b ? a : b;
    f[1] = 0.0;
    for (int v = 0; v < NV; v++)
        f[1] += fabs(x[v]);
    return 0;
}

/* Initial population near the published set: individual 0 is the published set itself, every other
 * one changes one (or, with probability 1/3, two) gain groups by a multiplier in [e^-0.3, e^0.3]:
 * the search starts from sparse deviations. */
static void sparse_init(void *ctx, const hw_nsga2_config *cfg, const hw_nsga2_problem *prob,
                        const hw_nsga2_rand *r, int n, double *x)
{
    (void)ctx;
    (void)cfg;
    for (int i = 0; i < n; i++) {
        double *xi = x + (size_t)i * prob->nvar;
        for (int v = 0; v < prob->nvar; v++)
            xi[v] = 0.0;
        if (i == 0)
            continue;
        int k = 1 + (r->uniform(r->ctx) < 1.0 / 3.0);
        for (int j = 0; j < k; j++)
            xi[hw_nsga2_rand_below(r, prob->nvar)] = -0.3 + 0.6 * r->uniform(r->ctx);
    }
}

int main(int argc, char **argv)
{
    char err[1024];
    if (argc < 2) {
        printf("bench_gh2010_deviation: a search of minutes; run it as\n"
               "  build/bench/bench_gh2010_deviation POP GENERATIONS [SEED]\n");
        return 0;
    }
    /* published gains, foot-flat initial trunk angle (walks since the trunk-PD correction) */
    if (hw_walker_model_load(&BASE, "data/models/gh2010.yaml", "data/params/gh2010_foot_flat.yaml",
                             err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    double lo[NV], hi[NV];
    for (int v = 0; v < NV; v++) {
        lo[v] = -0.5;
        hi[v] = 0.5;
    }
    hw_nsga2_problem prob = {NV, 2, 0, lo, hi};
    hw_nsga2_config cfg = hw_nsga2_default_config();
    cfg.pop_size = argc > 1 ? atoi(argv[1]) : 16;
    cfg.generations = argc > 2 ? atoi(argv[2]) : 8;
    cfg.seed = argc > 3 ? (uint64_t)atoll(argv[3]) : 1;
    cfg.max_evals = 0;
    cfg.progress = stderr;
    cfg.ops.init = sparse_init;
    hw_nsga2_serial s = {eval, NULL};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pop pop;
    if (hw_nsga2_run(&cfg, &prob, &ev, &pop, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    printf("first front (f1 = s short of 20 s + speed penalty, f2 = sum |ln multiplier|):\n");
    printf("f1 f2");
    for (int v = 0; v < NV; v++)
        printf(" %s.%s", GROUP[v][0], FIELD[v]);
    printf("\n");
    for (int i = 0; i < pop.n; i++) {
        if (pop.rank[i] != 1)
            continue;
        printf("%.4f %.4f", pop.f[i * 2], pop.f[i * 2 + 1]);
        for (int v = 0; v < NV; v++)
            printf(" x%.4f", exp(pop.x[i * NV + v]));
        printf("\n");
    }
    hw_nsga2_pop_deinit(&pop);
    return 0;
}
