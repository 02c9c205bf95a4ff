/* The clamped fit's search (study/clamped_fit.c, clamped_lsq.c, clamped_family.c) and the cohort
 * outputs of `hillwalk fit --participant all`:
 *   - the inner bounded least-squares problem against its optimality (KKT) conditions;
 *   - nesting: the full model's objective is never worse than a reduced model's (Table 2.2), with no
 *     cross-seeding needed, on Winter's data and on a synthetic reference from known parameters
 *     (where the fit must reach a near-zero residual);
 *   - more budget never gives a worse result; seeds 1–5 agree;
 *   - Appendix C's amputee model (12 parameters) and the cohort CLI (same files with 1 or 2 jobs).
 * Tolerances: the SEC steps' stiffnesses are solved exactly, so their objectives compare to
 * HW_CLAMPED_NEST_RTOL (1e-9, relative); the hip step (GA + Subplex over SEA and ligament springs,
 * a kinked objective) to 1e-3 relative, 2 mJ of the hip motors' ~1.7 J positive work. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/refdata.h"
#include "nsga2/nsga2.h"
#include "study/clamped.h"
#include "study/clamped_internal.h"
#include "test/util.h"

#define HIP_RTOL 1e-3

static hw_refdata REF;
static hw_clamped_model MODEL;
static hw_participant PP[HW_MAX_PARTICIPANTS];
static hw_clamped_input IN;

static int setup(void **state)
{
    (void)state;
    char err[512];
    int n = 0;
    if (hw_refdata_load(&REF, "data/reference/winter1991_normal.csv", err, sizeof err) ||
        hw_clamped_load(&MODEL, "data/models/endo2012_clamped.yaml", err, sizeof err) ||
        hw_refdata_participants_load("data/participants.csv", PP, HW_MAX_PARTICIPANTS, &n, err,
                                     sizeof err)) {
        print_error("%s\n", err);
        return -1;
    }
    return hw_clamped_input_from_ref(&IN, &REF, &PP[0], err, sizeof err);
}

static hw_clamped_model budget(const hw_clamped_model *base, int pop, int gens, int evals)
{
    hw_clamped_model m = *base;
    m.fit.ga_pop = pop;
    m.fit.ga_gens = gens;
    m.fit.local_starts = 2;
    m.fit.local_evals = evals;
    return m;
}

/* ---- the inner problem ------------------------------------------------------------------------ */

static double lsq_f(const hw_clamped_lsq *p, const double *x)
{
    double e = 0;
    for (int i = 0; i < p->m; i++) {
        double r = p->b[i], s = p->C ? -p->d[i] : 0;
        for (int j = 0; j < p->n; j++) {
            r -= p->A[j * p->m + i] * x[j];
            if (p->C)
                s += p->C[j * p->m + i] * x[j];
        }
        e += r * r + (s > 0 ? p->w * s * s : 0);
    }
    return e;
}

/* Random problems, some columns nearly collinear, one zero, a penalty: the solution satisfies the
 * KKT conditions (gradient by central differences: 0 on free variables, pointing into the box at
 * active bounds) and no random feasible point is better. */
static void test_lsq_kkt(void **state)
{
    (void)state;
    enum { M = 40, N = 5 };
    hw_nsga2_rng rng;
    hw_nsga2_rng_seed(&rng, 11);
    for (int trial = 0; trial < 40; trial++) {
        double A[N * M], C[N * M], b[M], d[M], lo[N], hi[N], x[N];
        for (int j = 0; j < N; j++) {
            lo[j] = 0;
            hi[j] = 0.5 + 2 * hw_nsga2_rng_uniform(&rng);
            for (int i = 0; i < M; i++) {
                A[j * M + i] = (j == 3 && trial % 4 == 0) ? 0.0 : hw_nsga2_rng_uniform(&rng) - 0.3;
                C[j * M + i] = j == 1 ? hw_nsga2_rng_uniform(&rng) : 0.0;
            }
        }
        for (int i = 0; i < M; i++) {
            if (trial % 3 == 0) /* nearly collinear columns 2 and 4 */
                A[4 * M + i] = A[2 * M + i] * (1 + 1e-6 * hw_nsga2_rng_uniform(&rng));
            b[i] = 3 * (hw_nsga2_rng_uniform(&rng) - 0.2);
            d[i] = 0.3 * hw_nsga2_rng_uniform(&rng);
        }
        hw_clamped_lsq p = {.n = N, .m = M, .A = A, .b = b, .C = trial % 2 ? C : NULL, .d = d,
                            .w = 50.0, .lo = lo, .hi = hi};
        for (int j = 0; j < N; j++)
            x[j] = 0;
        double f = hw_clamped_lsq_solve(&p, x);
        assert_true(fabs(f - lsq_f(&p, x)) <= 1e-12 * (1 + f));
        for (int j = 0; j < N; j++) {
            assert_true(x[j] >= lo[j] && x[j] <= hi[j]);
            double h = 1e-6, xp[N], xm[N];
            memcpy(xp, x, sizeof xp);
            memcpy(xm, x, sizeof xm);
            xp[j] += h;
            xm[j] -= h;
            double g = (lsq_f(&p, xp) - lsq_f(&p, xm)) / (2 * h);
            double gs = 1e-5 * (1 + f);
            if (x[j] > lo[j] + 1e-9 && x[j] < hi[j] - 1e-9)
                assert_true(fabs(g) < gs);
            else if (x[j] <= lo[j] + 1e-9)
                assert_true(g > -gs);
            else
                assert_true(g < gs);
        }
        for (int k = 0; k < 200; k++) {
            double y[N];
            for (int j = 0; j < N; j++)
                y[j] = lo[j] + (hi[j] - lo[j]) * hw_nsga2_rng_uniform(&rng);
            assert_true(lsq_f(&p, y) >= f - 1e-12 * (1 + f));
        }
    }
}

/* ---- nesting ---------------------------------------------------------------------------------- */

/* Row r's objective at its unit's step is no better than the full model's, the earlier steps being
 * equal (the procedure's order). */
static void assert_nested(const hw_clamped_family *f)
{
    for (int r = 1; r < f->nrow; r++) {
        int s = f->step[r];
        for (int q = 2; q < s; q++) /* the earlier steps fit the same units */
            assert_true(fabs(f->info[r].objective[q] - f->info[0].objective[q]) <=
                        HW_CLAMPED_NEST_RTOL * fabs(f->info[0].objective[q]) + 1e-12);
        double tol = (s >= 4 ? HIP_RTOL : HW_CLAMPED_NEST_RTOL) * fabs(f->info[r].objective[s]);
        if (f->info[0].objective[s] > f->info[r].objective[s] + tol)
            print_error("removed %s: full %.9g, reduced %.9g at step %d\n", f->removed[r],
                        f->info[0].objective[s], f->info[r].objective[s], s);
        assert_true(f->info[0].objective[s] <= f->info[r].objective[s] + tol);
    }
}

/* Winter's data, participant 1: the cold fits are already nested (no warm start changes a variant
 * by more than the tolerance, no full re-fit is needed), and the knee R² follow. */
static void test_nesting_winter(void **state)
{
    (void)state;
    hw_clamped_model m = budget(&MODEL, 40, 40, 3000);
    hw_clamped_family *f = calloc(1, sizeof *f);
    char err[512];
    assert_non_null(f);
    assert_int_equal(hw_clamped_family_fit(f, &m, &IN, 2, 1, err, sizeof err), 0);
    assert_int_equal(f->nrow, 8);
    assert_nested(f);
    assert_int_equal(f->full_changed, 0);
    assert_int_equal(f->variants_changed, 0);
    assert_int_equal(f->nest_violations, 0);
    for (int r = 1; r < f->nrow; r++)
        if (f->step[r] == 3)
            assert_true(f->res[0].r2_knee >= f->res[r].r2_knee - 1e-9);
    free(f);
}

/* A synthetic knee moment from known parameters of all five knee units: the full fit reaches a
 * near-zero residual, and every reduced model is no better. */
static void test_nesting_synthetic(void **state)
{
    (void)state;
    hw_clamped_model m = budget(&MODEL, 30, 30, 2000);
    hw_clamped_params truth;
    hw_clamped_params_default(&m, &IN, &truth);
    static const struct {
        const char *name;
        double k_per_kg, t0;
    } set[] = {{"knee_extensor", 3.0, 4.0},        {"knee_flexor", 1.5, 70.0},
               {"ankle_knee_posterior", 250.0, 15.0}, {"knee_hip_anterior", 600.0, 52.0},
               {"knee_hip_posterior", 300.0, 88.0}};
    for (size_t a = 0; a < sizeof set / sizeof set[0]; a++) {
        int u = hw_clamped_unit_index(&m, set[a].name);
        truth.k[u] = set[a].k_per_kg * IN.mass;
        truth.t0[u] = set[a].t0;
    }
    static hw_clamped_result R;
    static hw_clamped_input syn;
    hw_clamped_evaluate(&m, &IN, &truth, &R);
    assert_true(R.sea_push < 1e-9); /* the generating parameters incur no penalty */
    syn = IN;
    for (int i = 0; i < HW_REF_N; i++)
        syn.moment[HW_CLAMPED_KNEE][i] = R.M_model[HW_CLAMPED_KNEE][i];
    hw_clamped_family *f = calloc(1, sizeof *f);
    char err[512];
    assert_non_null(f);
    assert_int_equal(hw_clamped_family_fit(f, &m, &syn, 3, 1, err, sizeof err), 0);
    if (f->res[0].r2_knee < 1 - 1e-6)
        print_error("synthetic: R2 %.9f\n", f->res[0].r2_knee);
    assert_true(f->res[0].r2_knee > 1 - 1e-6);
    assert_nested(f);
    assert_int_equal(f->nest_violations, 0);
    free(f);
}

/* ---- budget and seeds ------------------------------------------------------------------------- */

static void test_budget_monotone_and_seeds(void **state)
{
    (void)state;
    static hw_clamped_result R;
    hw_clamped_fit_info info[3];
    char err[512];
    const int b[3][3] = {{20, 10, 500}, {40, 40, 3000}, {60, 60, 3000}};
    for (int k = 0; k < 3; k++) {
        hw_clamped_model m = budget(&MODEL, b[k][0], b[k][1], b[k][2]);
        assert_int_equal(hw_clamped_fit(&m, &IN, 1, &R, &info[k], err, sizeof err), 0);
        if (k == 0)
            continue;
        /* step by step in the procedure's order: a later step is compared only while the
           earlier ones are equal (a better earlier step sets a different later problem) */
        for (int s = 2; s <= 5; s++) {
            double tol = (s >= 4 ? HIP_RTOL : HW_CLAMPED_NEST_RTOL) * info[k - 1].objective[s];
            if (info[k].objective[s] > info[k - 1].objective[s] + tol)
                print_error("budget %d, step %d: %.9g > %.9g\n", k, s, info[k].objective[s],
                            info[k - 1].objective[s]);
            assert_true(info[k].objective[s] <= info[k - 1].objective[s] + tol);
            if (info[k].objective[s] < info[k - 1].objective[s] - tol)
                break;
        }
    }
    /* seeds 1..5 at the middle budget (40 × 40, 3000 local evaluations; at 30 × 30 the cold
       search can miss the optimum that a warm start finds): the same optimum (knee objective within 1e-9, hip within
       HIP_RTOL, knee R² within 1e-6, cmt within 1e-3 relative) */
    hw_clamped_model m = budget(&MODEL, 40, 40, 3000);
    double r2[5], cmt[5];
    hw_clamped_fit_info si[5];
    for (int s = 0; s < 5; s++) {
        assert_int_equal(hw_clamped_fit(&m, &IN, (uint64_t)(s + 1), &R, &si[s], err, sizeof err), 0);
        r2[s] = R.r2_knee;
        cmt[s] = R.cmt;
    }
    for (int s = 1; s < 5; s++) {
        assert_true(fabs(si[s].objective[3] - si[0].objective[3]) <= 1e-9 * si[0].objective[3]);
        assert_true(fabs(si[s].objective[4] - si[0].objective[4]) <= HIP_RTOL * si[0].objective[4]);
        assert_true(fabs(r2[s] - r2[0]) < 1e-6);
        assert_true(fabs(cmt[s] - cmt[0]) < 1e-3 * cmt[0]);
    }
}

/* ---- Appendix C and the cohort CLI ------------------------------------------------------------ */

static void test_amputee_model(void **state)
{
    (void)state;
    hw_clamped_model a;
    char err[512];
    assert_int_equal(hw_clamped_load(&a, "data/models/endo2012_amputee.yaml", err, sizeof err), 0);
    assert_int_equal(a.achilles, 0);
    int nsec = 0, nsea = 0, nk = 0, nt = 0;
    for (int u = 0; u < a.nu; u++) {
        assert_true(a.u[u].kind != HW_CLAMPED_LIGAMENT);
        assert_true(a.u[u].arm[HW_CLAMPED_ANKLE] == 0); /* nothing spans the prosthetic ankle */
        nsec += a.u[u].kind == HW_CLAMPED_SEC;
        nsea += a.u[u].kind == HW_CLAMPED_SEA;
        nk++;
        nt += a.u[u].kind == HW_CLAMPED_SEC;
    }
    assert_int_equal(nsec, 5);
    assert_int_equal(nsea, 2);
    assert_int_equal(nk + nt, 12); /* 7 stiffnesses + 5 engagement times */
    int ag = hw_clamped_unit_index(&a, "artificial_gastrocnemius");
    assert_true(ag >= 0 && a.u[ag].rotary && a.u[ag].arm[HW_CLAMPED_KNEE] == -1);
    hw_clamped_model m = budget(&a, 30, 30, 2000);
    static hw_clamped_result R;
    assert_int_equal(hw_clamped_fit(&m, &IN, 1, &R, NULL, err, sizeof err), 0);
    assert_true(R.r2_knee > 0.9);
    for (int i = 0; i < HW_REF_N; i++) { /* no Achilles: the model gives no ankle moment */
        assert_true(R.F_ach[i] == 0.0);
        assert_true(R.M_model[HW_CLAMPED_ANKLE][i] == 0.0);
    }
    assert_int_equal(hw_clamped_result_check(&m, &R, err, sizeof err), 0);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = calloc(1, (size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

/* Three participants, small budget: the cohort files exist, say where the spread comes from, and do
 * not depend on the number of processes. */
static void test_cli_cohort_jobs(void **state)
{
    (void)state;
    char dir[256], out[8192], cmd[1024], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "clsearch"), 0);
    snprintf(path, sizeof path, "%s/parts.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "participant,mass_kg,speed_m_per_s,cm_height_m,leg_length_m\n"
               "1,81.9,1.32,1.08,0.99\n2,57.2,1.40,0.92,0.90\n5,50.1,1.30,0.88,0.75\n");
    fclose(f);
    const char *files[] = {"comparison.md", "comparison.csv", "tableC_1.csv", "p5/summary.json"};
    char *first[4] = {NULL};
    for (int jobs = 1; jobs <= 2; jobs++) {
        snprintf(cmd, sizeof cmd,
                 "fit --model data/models/endo2012_amputee.yaml --participant all --participants "
                 "%s --ga-pop 20 --ga-gens 10 --local-evals 300 --jobs %d --out %s/j%d",
                 path, jobs, dir, jobs);
        assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
        for (int k = 0; k < 4; k++) {
            snprintf(cmd, sizeof cmd, "%s/j%d/%s", dir, jobs, files[k]);
            char *t = slurp(cmd);
            assert_non_null(t);
            if (k == 3) { /* the fit's wall time differs */
                char *s = strstr(t, "\"seconds\"");
                if (s)
                    *s = '\0';
            }
            if (jobs == 1)
                first[k] = t;
            else {
                assert_string_equal(first[k], t);
                free(t);
            }
        }
    }
    assert_non_null(strstr(first[0], "not public"));
    assert_non_null(strstr(first[0], "scaling alone"));
    for (int k = 0; k < 4; k++)
        free(first[k]);
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lsq_kkt),
        cmocka_unit_test(test_nesting_winter),
        cmocka_unit_test(test_nesting_synthetic),
        cmocka_unit_test(test_budget_monotone_and_seeds),
        cmocka_unit_test(test_amputee_model),
        cmocka_unit_test(test_cli_cohort_jobs),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
