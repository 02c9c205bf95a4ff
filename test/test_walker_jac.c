/* The walker's analytic Jacobian columns (model/walker_jac.c, muscle/hill_jac.c) against finite
 * differences, block by block, and the GH2010 walk with them against the finite-difference walk:
 *  - hw_hill_jacobian (∂ȧ/∂a, ∂l̇_CE/∂a, ∂l̇_CE/∂l_CE, ∂l̇_CE/∂l_MTU, ∂F_SE/∂l_CE, ∂F_SE/∂l_MTU) of
 *    every GH2010 muscle at random (l_MTU, a, l_CE) over every branch of the laws, against central
 *    differences of hw_hill_derivs;
 *  - the walker's a and l_CE columns (including ∂q̈/∂l_CE = M⁻¹ r ∂F_SE/∂l_CE) at random states
 *    around a walking state, against central differences of the whole right-hand side
 *    (hw_sim_jacobian), and the other columns left to finite differences;
 *  - the 20 s GH2010 walk with integrator.jacobian: analytic against the default (fd): speed, step
 *    length and COT inside the convergence error docs/RESULTS.md states, fewer colours;
 *  - bad input: an unknown integrator.jacobian, and the key from a parameter file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "model/walker_internal.h"
#include "test/util.h"

static const char *MODEL = "data/models/gh2010.yaml";
static const char *REF = "data/reference/winter1991_normal.csv";
static hw_walker_model M; /* large: static storage */

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static void load(void)
{
    char err[1024] = "";
    int st = hw_walker_model_load(&M, MODEL, NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
}

/* Central difference of component k of (ȧ, l̇_CE, F_SE) in input x (0 l_MTU, 1 a, 2 l_CE) with step
 * h; also the two one-sided quotients (a kink inside [x − h, x + h] shows as their disagreement). */
static void hill_cd(const hw_hill_params *p, const double in[3], int x, double h, double out_c[3],
                    double out_f[3], double out_b[3])
{
    double u[3] = {in[0], in[1], in[2]}, d[3] = {in[0], in[1], in[2]};
    u[x] += h;
    d[x] -= h;
    hw_hill_out o0, ou, od;
    hw_hill_derivs(p, in[0], 0.3, in[1], in[2], &o0);
    hw_hill_derivs(p, u[0], 0.3, u[1], u[2], &ou);
    hw_hill_derivs(p, d[0], 0.3, d[1], d[2], &od);
    const double hu = u[x] - in[x], hd = in[x] - d[x];
    const double vu[3] = {ou.da, ou.dl_ce, ou.F_se}, vd[3] = {od.da, od.dl_ce, od.F_se},
                 v0[3] = {o0.da, o0.dl_ce, o0.F_se};
    for (int k = 0; k < 3; k++) {
        out_c[k] = (vu[k] - vd[k]) / (hu + hd);
        out_f[k] = (vu[k] - v0[k]) / hu;
        out_b[k] = (v0[k] - vd[k]) / hd;
    }
}

/* Central differences with step h = 1e-5 of the input's scale (l_opt for lengths, 1 for a) have a
 * truncation error h²/6·|∂³|, ≈ 2e-11 relative for laws whose derivatives vary on the input's scale
 * but up to 1e-5 on the steep continuation of the inverse force-velocity relation above v_max; so the
 * reference is the Richardson extrapolant of the steps h and h/2, allowed the measured h² term
 * |c(h) − c(h/2)| on top, and the rounding error ≈ uround·|value|/h ≈ 1e-11 of the value over the
 * scale is covered by the bound 1e-6 of (|derivative| + |value|/scale).  Samples whose one-sided
 * quotients disagree by more than 1e-3 (a breakpoint of the piecewise laws within the step, or a
 * curvature the h² term cannot follow) are not compared; at least 90 % must be. */
static void test_hill_jacobian_vs_fd(void **state)
{
    (void)state;
    load();
    uint64_t seed = 20261221;
    int compared = 0, skipped = 0;
    double worst = 0.0;
    for (int i = 0; i < M.mus.n; i++) {
        const hw_hill_params *p = &M.mus.m[i].p;
        for (int s = 0; s < 400; s++) {
            /* l_CE over BE, f_l, PE regions; l_SE from slack to 1.5 ε_ref strain; a from 0 to 1 */
            double lce = p->l_opt * (0.3 + 1.2 * urand(&seed));
            double lse = p->l_slack * (1.0 - 0.01 + (1.5 * p->eps_ref + 0.01) * urand(&seed));
            double a = s % 10 == 0 ? 0.0 : urand(&seed);
            const double in[3] = {lce + lse, a, lce};
            hw_hill_out o;
            assert_int_equal(hw_hill_derivs(p, in[0], 0.3, a, lce, &o), 0);
            hw_hill_jac d;
            assert_int_equal(hw_hill_jacobian(p, in[0], a, lce, &o, &d), 0);
            const double an[3][3] = {{0.0, d.dv_dlm, d.dF_dlm},   /* by l_MTU: ȧ, l̇_CE, F_SE */
                                     {d.da_da, d.dv_da, 0.0},     /* by a */
                                     {0.0, d.dv_dl, d.dF_dl}};    /* by l_CE */
            const double scale[3] = {p->l_opt, 1.0, p->l_opt};
            const double val[3] = {fabs(o.da), fabs(o.dl_ce), fabs(o.F_se)};
            for (int x = 0; x < 3; x++) {
                if (x == 1 && a < 1e-4)
                    continue; /* a⁺ = max(a, 0): kink at 0 */
                double c[3], fw[3], bw[3], c2[3], fw2[3], bw2[3];
                hill_cd(p, in, x, 1e-5 * scale[x], c, fw, bw);
                hill_cd(p, in, x, 0.5e-5 * scale[x], c2, fw2, bw2);
                for (int k = 0; k < 3; k++) {
                    double ref = fabs(c[k]) + val[k] / scale[x] + 1e-300;
                    if (fabs(fw[k] - bw[k]) > 1e-3 * ref) {
                        skipped++;
                        continue;
                    }
                    /* Richardson: (4 c(h/2) − c(h))/3 removes the h² term; what remains is below
                     * |c(h) − c(h/2)| (the h² term's own size) where the laws are smooth */
                    double rich = (4.0 * c2[k] - c[k]) / 3.0, trunc = fabs(c[k] - c2[k]);
                    double e = (fabs(an[x][k] - rich) - trunc) / ref;
                    if (e > worst)
                        worst = e;
                    if (e > 1e-6)
                        fprintf(stderr, "muscle %s input %d output %d: analytic %.9g, FD %.9g (l_ce %g "
                                "l_se %g a %g)\n", M.mus.m[i].name, x, k, an[x][k], c[k], lce, lse, a);
                    assert_true(e <= 1e-6);
                    compared++;
                }
            }
        }
    }
    fprintf(stderr, "hill: %d compared, %d at a breakpoint, worst relative error %.2e\n", compared,
            skipped, worst);
    assert_true(skipped * 10 < compared);
}

/* The walker's analytic columns against hw_sim_jacobian's extrapolated central differences (steps
 * s and s/2, s = cbrt(uround)·max(|y_j|, 1) ≈ 6e-6: truncation O(s⁴·|∂⁵f|), ≈ 1e-7 relative even on
 * the steep continuation of the inverse force-velocity relation where the plain central difference
 * is off by 3e-5; rounding ≈ 2e-11·|f|/s-scale; both below the bound 1e-6 of the column's largest
 * entry) at 20 random states around the state after
 * 1 s of walking: activations uniform in [0.01, 1], CE lengths within ±10 % of l_opt, joint angles
 * within ±0.02 rad.  A column whose one-sided derivative is not smooth there (a breakpoint within the
 * step) would show; none is expected at random states. */
static void test_walker_columns_vs_fd(void **state)
{
    (void)state;
    load();
    M.jacobian = HW_WALKER_JAC_ANALYTIC;
    M.duration = 1.0;
    static hw_walker w;
    char err[512] = "";
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    hw_sim_stats st;
    hw_sim_get_stats(w.sim, &st);
    assert_true(st.jac_colors == 2 * w.nq); /* the q and q̇ columns (energy columns share theirs) */
    const int n = w.ny;
    double *Ja = malloc(sizeof(double) * (size_t)n * (size_t)n),
           *Jf = malloc(sizeof(double) * (size_t)n * (size_t)n), y[HW_WALKER_MAX_Y];
    assert_non_null(Ja);
    assert_non_null(Jf);
    const double t = hw_sim_time(w.sim);
    uint64_t seed = 7;
    double worst = 0.0;
    int zero_cols = 0;
    for (int s = 0; s < 20; s++) {
        memcpy(y, hw_sim_state(w.sim), sizeof(double) * (size_t)n);
        for (int i = 0; i < w.nm; i++) {
            const double lopt = M.mus.m[i].p.l_opt;
            y[w.off_a + i] = 0.01 + 0.99 * urand(&seed);
            y[w.off_l + i] += lopt * 0.2 * (urand(&seed) - 0.5);
        }
        for (int k = 3; k < w.nq; k++)
            y[w.off_q + k] += 0.04 * (urand(&seed) - 0.5);
        assert_int_equal(hw_sim_jacobian(w.sim, t, y, 1, Ja), 0);
        assert_int_equal(hw_sim_jacobian(w.sim, t, y, 0, Jf), 0);
        for (int i = 0; i < w.nm; i++)
            for (int c = 0; c < 2; c++) {
                const int j = (c == 0 ? w.off_a : w.off_l) + i;
                /* a slack tendon (F_SE = 0, l̇_CE = −v_max) makes a whole l_CE column 0 */
                double cmax = 0.0;
                for (int r = 0; r < n; r++)
                    cmax = fmax(cmax, fmax(fabs(Jf[(size_t)r * n + j]), fabs(Ja[(size_t)r * n + j])));
                if (cmax == 0.0) {
                    zero_cols++;
                    continue;
                }
                for (int r = 0; r < n; r++) {
                    double e = fabs(Ja[(size_t)r * n + j] - Jf[(size_t)r * n + j]) / cmax;
                    worst = fmax(worst, e);
                    if (e > 1e-6)
                        fprintf(stderr, "state %d: J(%d, %d) analytic %.9g, FD %.9g (column max %g)\n", s, r,
                                j, Ja[(size_t)r * n + j], Jf[(size_t)r * n + j], cmax);
                    assert_true(e <= 1e-6);
                }
            }
        /* the other columns are the same central differences in both */
        for (int r = 0; r < n; r++)
            for (int j = 0; j < w.off_a; j++)
                assert_true(Ja[(size_t)r * n + j] == Jf[(size_t)r * n + j]);
    }
    fprintf(stderr, "walker columns: worst error %.2e of the column's largest entry (%d columns 0 "
            "both ways)\n", worst, zero_cols);
    assert_true(zero_cols < 20 * w.nm);
    free(Ja);
    free(Jf);
    hw_walker_deinit(&w);
}

/* The 20 s walk both ways.  The Jacobian enters only the Newton iteration, so the two walks differ
 * by the integration error, and at the default tolerances that error scatters beyond the figures
 * the README states (speed 0.2 %, step length 0.02 %, COT 0.015 %) whenever anything changes at
 * rounding level: over 41 starts 3e-9 rad apart against a 10× tighter ensemble (docs/RESULTS.md) the
 * default's error reaches speed 5.0e-3, step length 8.9e-4, COT 1.2e-3 with either Jacobian (same
 * rms).  The bounds here are that measured scatter, not the stated figures: this pair agrees far
 * inside the stated figures, but a rounding-level change of the analytic columns can move it
 * anywhere in the scatter.  What a wrong Jacobian shows is a slower Newton iteration: the analytic
 * walk must need no more than 10 % more Newton iterations and 20 % more convergence failures than
 * the finite-difference walk, and fewer RHS calls for Jacobians. */
static void test_walk_analytic_vs_fd(void **state)
{
    (void)state;
    static hw_gait_summary g[2];
    long colours[2], fd_rhs[2], newton[2], ncf[2];
    for (int k = 0; k < 2; k++) {
        load();
        M.jacobian = k ? HW_WALKER_JAC_ANALYTIC : HW_WALKER_JAC_FD;
        static hw_walker w;
        char err[512] = "";
        assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
        assert_int_equal(hw_walker_run(&w), 0);
        assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
        assert_int_equal(hw_gait_summarise(&w, REF, &g[k], err, sizeof err), 0);
        assert_int_equal(g[k].sequence_ok, g[k].strides);
        colours[k] = w.stats.jac_colors;
        fd_rhs[k] = w.stats.rhs_evals_jac;
        newton[k] = w.stats.lin_solves;
        ncf[k] = w.stats.conv_fails;
        hw_walker_deinit(&w);
    }
    double ds = fabs(g[1].speed / g[0].speed - 1.0), dl = fabs(g[1].step_length / g[0].step_length - 1.0),
           dc = fabs(g[1].cot_metab / g[0].cot_metab - 1.0);
    fprintf(stderr, "fd: speed %.9g step %.9g COT %.9g colours %ld FD RHS %ld\n", g[0].speed,
            g[0].step_length, g[0].cot_metab, colours[0], fd_rhs[0]);
    fprintf(stderr, "analytic: speed %.9g step %.9g COT %.9g colours %ld FD RHS %ld\n", g[1].speed,
            g[1].step_length, g[1].cot_metab, colours[1], fd_rhs[1]);
    fprintf(stderr, "relative differences: speed %.2e step length %.2e COT %.2e\n", ds, dl, dc);
    fprintf(stderr, "Newton iterations %ld / %ld, convergence failures %ld / %ld (fd / analytic)\n",
            newton[0], newton[1], ncf[0], ncf[1]);
    assert_true(ds <= 5e-3);
    assert_true(dl <= 9e-4);
    assert_true(dc <= 1.2e-3);
    assert_true(newton[1] <= 1.1 * (double)newton[0]);
    assert_true(ncf[1] <= 1.2 * (double)ncf[0]);
    assert_true(g[0].strides == g[1].strides);
    assert_true(colours[1] < colours[0] && fd_rhs[1] < fd_rhs[0]);
}

static void test_bad_jacobian_key(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "wjac"), 0);
    char cwd[512];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(path, sizeof path, "%s/m.yaml", dir);
    /* a model file that differs only in integrator.jacobian */
    char *base = hwt_read_file(MODEL, NULL);
    assert_non_null(base);
    char *at = strstr(base, "max_order: 3}");
    assert_non_null(at);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    char *inc = strstr(base, "include: [skeleton7.yaml, gh2010_muscles.yaml]");
    assert_non_null(inc);
    fwrite(base, 1, (size_t)(inc - base), f);
    fprintf(f, "include: [%s/data/models/skeleton7.yaml, %s/data/models/gh2010_muscles.yaml]", cwd, cwd);
    const char *after_inc = inc + strlen("include: [skeleton7.yaml, gh2010_muscles.yaml]");
    fwrite(after_inc, 1, (size_t)(at - after_inc), f);
    fprintf(f, "max_order: 3, jacobian: exact}");
    fputs(at + strlen("max_order: 3}"), f);
    fclose(f);
    free(base);
    assert_true(hw_walker_model_load(&M, path, NULL, err, sizeof err) < 0);
    fprintf(stderr, "%s\n", err);
    assert_non_null(strstr(err, "m.yaml:"));
    assert_non_null(strstr(err, "integrator.jacobian: expected fd or analytic, got 'exact'"));
    load();
    assert_true(hw_walker_set_param(&M, "integrator.jacobian", 1.0, err, sizeof err) < 0);
    assert_non_null(strstr(err, "not settable"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hill_jacobian_vs_fd),
        cmocka_unit_test(test_walker_columns_vs_fd),
        cmocka_unit_test(test_walk_analytic_vs_fd),
        cmocka_unit_test(test_bad_jacobian_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
