/* Thesis Appendix B (single Hill MTU, enforced force and length): closed forms, the two local minima
 * around k/k' = 1, a symmetry of the study, and the `hillwalk energetics` command. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "muscle/muscle.h"
#include "study/appendix_b.h"
#include "test/util.h"

/* x(0) = 0, x(t_p) = amp, x(T) = 0 and mean x = amp/2 for each input (midpoint sum of half cosines:
 * the cosine terms cancel exactly when the grid is aligned with t_p; 1e-12 is rounding). */
static void test_inputs(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    for (int s = 0; s < 3; s++) {
        double x, xd, tp = 0.25 * (s + 1);
        hw_appendix_b_input(&c, s, 0.0, &x, &xd);
        assert_true(fabs(x) < 1e-15 && fabs(xd) < 1e-15);
        hw_appendix_b_input(&c, s, tp, &x, &xd);
        assert_true(fabs(x - c.amp) < 1e-15 && fabs(xd) < 1e-12);
        hw_appendix_b_input(&c, s, c.T, &x, &xd);
        assert_true(fabs(x) < 1e-15 && fabs(xd) < 1e-12);
        double sum = 0;
        for (int i = 0; i < 4000; i++) {
            hw_appendix_b_input(&c, s, (i + 0.5) / 4000.0, &x, &xd);
            sum += x / 4000.0;
        }
        assert_true(fabs(sum - c.amp / 2) < 1e-12);
    }
}

/* At k = k' the CE is isometric at l_opt and a = F/Fmax, so the Minetti cost is P(0)·force·T/2 for
 * all inputs (the thesis's "all inputs result in the same value"); rounding-level tolerance. */
static void test_cost_at_k_equal(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    for (int s = 0; s < 3; s++) {
        hw_appendix_b_result r;
        assert_int_equal(hw_appendix_b_cost(&c, s, 1.0, &r), 0);
        assert_true(fabs(r.cost - 0.054 * c.force * c.T / 2) < 1e-12 * r.cost);
        assert_true(fabs(r.l_ce_min - c.p.l_opt) < 1e-15 && fabs(r.l_ce_max - c.p.l_opt) < 1e-15);
        assert_true(fabs(r.a_max - c.force) < 1e-6); /* peak sampled within 1/4000 of a cycle */
    }
    /* the cost is linear in the enforced force (no parallel element) */
    hw_appendix_b_result r1, r2;
    assert_int_equal(hw_appendix_b_cost(&c, 1, 0.9, &r1), 0);
    c.force *= 3;
    assert_int_equal(hw_appendix_b_cost(&c, 1, 0.9, &r2), 0);
    assert_true(fabs(r2.cost - 3 * r1.cost) < 1e-12 * r2.cost);
}

/* l_CE = l_opt + (1 − k'/k)·x: at k/k' = 0.8 the CE shortens by 0.25·amp at the peak (sampled within
 * 1/4000 of a cycle of it: 1e-6 m), and v_CE = (1 − k'/k)·ẋ has the peak speed 0.25·amp·π/(2·t_p). */
static void test_ce_kinematics(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    hw_appendix_b_result r;
    assert_int_equal(hw_appendix_b_cost(&c, 1, 0.8, &r), 0);
    assert_true(fabs(r.l_ce_min - (c.p.l_opt - 0.25 * c.amp)) < 1e-6);
    assert_true(fabs(r.l_ce_max - c.p.l_opt) < 1e-6);
    const double vpk = 0.25 * c.amp * HW_PI / (2 * 0.5);
    assert_true(fabs(r.v_ce_min + vpk) < 1e-5 && fabs(r.v_ce_max - vpk) < 1e-5);
    assert_int_equal(hw_appendix_b_cost(&c, 1, 0.0, &r), HW_ERR_INVALID);
    assert_int_equal(hw_appendix_b_cost(&c, 3, 1.0, &r), HW_ERR_INVALID);
}

/* f_l is symmetric about l_opt, and time reversal maps input T/4 onto 3T/4 with ẋ → −ẋ; so the cost
 * of input 0 at 1 − k'/k = g equals that of input 2 at −g (k*: 1/k* = 2 − 1/k).  An independent
 * consistency check of the whole chain (f_l, f_v, P, quadrature); 1e-12 relative (the two sums add
 * the same terms in reverse order). */
static void test_time_reversal_symmetry(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    const double ks[] = {0.75, 0.9, 0.97, 1.05, 1.2};
    for (int i = 0; i < 5; i++) {
        double kstar = 1.0 / (2.0 - 1.0 / ks[i]);
        hw_appendix_b_result a, b;
        assert_int_equal(hw_appendix_b_cost(&c, 0, ks[i], &a), 0);
        assert_int_equal(hw_appendix_b_cost(&c, 2, kstar, &b), 0);
        assert_true(fabs(a.cost - b.cost) < 1e-12 * a.cost);
    }
}

/* Thesis B.2: each input shows two local minima, one slightly below and one slightly above k/k' = 1,
 * and k = k' itself is not the minimum but close to it (the thesis: at most 4 % above).  With the
 * Minetti P (not the thesis's unpublished P) the minima lie within 0.97..1.03 and the largest
 * reduction is 4.6 %: asserted to lie in (0.5 %, 6 %) and the minima within 0.95..1.05. */
static void test_two_minima_around_one(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    c.nt = 2000; /* keeps the test fast; minima move by < 1e-4 */
    double worst = 0;
    for (int s = 0; s < 3; s++) {
        double k[4], cm[4];
        int n = hw_appendix_b_minima(&c, s, 0.7, 1.3, 61, k, cm, 4);
        assert_int_equal(n, 2);
        assert_true(k[0] > 0.95 && k[0] < 1.0);
        assert_true(k[1] > 1.0 && k[1] < 1.05);
        hw_appendix_b_result r1;
        assert_int_equal(hw_appendix_b_cost(&c, s, 1.0, &r1), 0);
        for (int m = 0; m < 2; m++) {
            double d = 1 - cm[m] / r1.cost;
            assert_true(d > 0.005 && d < 0.06);
            if (d > worst) worst = d;
        }
        /* k = k' is a local maximum (a kink: shortening costs more than lengthening saves) */
        hw_appendix_b_result lo, hi;
        assert_int_equal(hw_appendix_b_cost(&c, s, 0.999, &lo), 0);
        assert_int_equal(hw_appendix_b_cost(&c, s, 1.001, &hi), 0);
        assert_true(lo.cost < r1.cost && hi.cost < r1.cost);
        /* far from 1 the cost rises well above k = k' (both ends of the sweep) */
        assert_int_equal(hw_appendix_b_cost(&c, s, 0.7, &lo), 0);
        assert_int_equal(hw_appendix_b_cost(&c, s, 1.3, &hi), 0);
        assert_true(lo.cost > 1.5 * r1.cost && hi.cost > 1.5 * r1.cost);
    }
    assert_true(worst > 0.03);
}

/* ---- the procedure on a sampled trajectory (Table 3.10) --------------------------------------- */

#define NTR 4000

/* The sampled procedure on the three Appendix B inputs (x and F = k'·x sampled, derivatives by
 * differences) against the closed-form one (analytic ẋ): the cost at several k/k' to 1e-5 (the
 * O(h²) of the differences and the two quadratures), and the stiffness of least cost above k' equal
 * to the upper local minimum hw_appendix_b_minima finds, to 1e-4. */
static void test_traj_matches_closed_form(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    c.nt = NTR;
    static double x[NTR], F[NTR];
    const double kp = c.force * c.p.Fmax / c.amp;
    for (int in = 0; in < 3; in++) {
        for (int i = 0; i < NTR; i++) {
            double xd;
            hw_appendix_b_input(&c, in, c.T * i / NTR, &x[i], &xd);
            F[i] = kp * x[i];
        }
        hw_appendix_b_traj tr = {NTR, c.T, x, F};
        const double ks[] = {0.9, 1.0, 1.02, 1.2};
        for (int j = 0; j < 4; j++) {
            hw_appendix_b_result a, b;
            assert_int_equal(hw_appendix_b_cost(&c, in, ks[j], &a), 0);
            assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, ks[j] * kp, &b), 0);
            assert_true(b.feasible);
            assert_true(fabs(b.cost - a.cost) < 1e-5 * a.cost);
            assert_true(fabs(b.energy - a.cost * c.p.Fmax * c.p.v_max) < 1e-5 * b.energy);
        }
        double km[4], cm[4], kb;
        hw_appendix_b_config c2 = c;
        c2.nt = 2000;
        int nm = hw_appendix_b_minima(&c2, in, 0.7, 1.3, 61, km, cm, 4);
        assert_int_equal(nm, 2);
        hw_appendix_b_result rb;
        assert_int_equal(hw_appendix_b_traj_best(&c, &tr, kp, 1.3 * kp, 31, &kb, &rb), 0);
        assert_true(fabs(kb / kp - km[1]) < 1e-4);
        hw_appendix_b_result r1;
        assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, kp, &r1), 0);
        assert_true(rb.energy < r1.energy);
    }
}

/* F = F0 sin²(πt/T), x = F/k': at k = k' the CE is isometric at l_opt, a = F/Fmax and the Minetti
 * cost is P(0)·v_max·∫F dt = 0.054·v_max·F0·T/2 exactly (the rectangle rule is exact for sin² on a
 * periodic grid).  With F above Fmax the trajectory is infeasible, and bad input is refused. */
static void test_traj_isometric_closed_form(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    enum { N = 500 };
    double x[N], F[N];
    const double F0 = 300.0, kp = 2.0e4, T = 0.8;
    for (int i = 0; i < N; i++) {
        const double s = sin(HW_PI * i / N);
        F[i] = F0 * s * s;
        x[i] = F[i] / kp;
    }
    hw_appendix_b_traj tr = {N, T, x, F};
    hw_appendix_b_result r;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, kp, &r), 0);
    assert_true(r.feasible);
    assert_true(fabs(r.energy - 0.054 * c.p.v_max * F0 * T / 2) < 1e-12 * r.energy);
    assert_true(fabs(r.l_ce_min - c.p.l_opt) < 1e-15 && fabs(r.l_ce_max - c.p.l_opt) < 1e-15);
    assert_true(fabs(r.v_ce_min) < 1e-12 && fabs(r.v_ce_max) < 1e-12);
    assert_true(fabs(r.a_max - F0 / c.p.Fmax) < 1e-12);
    /* 4 Fmax: a > 1 everywhere near the peak, at every stiffness */
    for (int i = 0; i < N; i++)
        F[i] *= 4 * c.p.Fmax / F0, x[i] = F[i] / kp;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, kp, &r), 0);
    assert_false(r.feasible);
    assert_true(r.a_max > 3.9);
    double kb;
    assert_int_equal(hw_appendix_b_traj_best(&c, &tr, kp, 2 * kp, 11, &kb, &r), HW_ERR_NOTFOUND);
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, 0.0, &r), HW_ERR_INVALID);
    F[3] = -1.0;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, kp, &r), HW_ERR_INVALID);
    tr.n = 2;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, kp, &r), HW_ERR_INVALID);
}

/* Round trip: a CE trajectory l_CE(t) = l_opt + A sin(2πt/T) under the force F(t) = F1 + F0 sin²(πt/T)
 * with a series spring k0 gives the MTU length change x = l_CE − l_opt + F/k0.  The procedure at k0
 * recovers l_CE (its extremes l_opt ± A), v_CE (extremes ±2πA/T, to the O(h²) of the differences)
 * and the cost summed from the analytic CE state; at another k the CE it infers is shifted by
 * F·(1/k0 − 1/k), which the extremes of l_CE show. */
static void test_traj_round_trip(void **state)
{
    (void)state;
    hw_appendix_b_config c = hw_appendix_b_default();
    enum { N = 2000 };
    static double x[N], F[N];
    const double A = 0.01, F0 = 40.0, F1 = 10.0, k0 = 5.0e3, T = 1.1, w2 = 2 * HW_PI / T;
    hw_hill_params p = c.p;
    assert_int_equal(hw_hill_finalize(&p, NULL, 0), 0);
    double e_true = 0;
    for (int i = 0; i < N; i++) {
        const double t = T * i / N, s = sin(HW_PI * t / T);
        F[i] = F1 + F0 * s * s;
        const double l = p.l_opt + A * sin(w2 * t), v = A * w2 * cos(w2 * t);
        x[i] = l - p.l_opt + F[i] / k0;
        const double fl = hw_hill_fl(&p, l), fv = hw_hill_fv(&p, v), a = F[i] / (p.Fmax * fl * fv);
        hw_metab_in in = {a, a, l, v / p.v_max, F[i], fl};
        e_true += hw_metab_rate(HW_METAB_MINETTI, &p, &in) * T / N;
    }
    hw_appendix_b_traj tr = {N, T, x, F};
    hw_appendix_b_result r;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, k0, &r), 0);
    assert_true(r.feasible);
    assert_true(fabs(r.l_ce_max - (p.l_opt + A)) < 1e-7 && fabs(r.l_ce_min - (p.l_opt - A)) < 1e-7);
    const double vp = A * w2, dv = vp * (w2 * T / N) * (w2 * T / N); /* O(h²) bound */
    assert_true(fabs(r.v_ce_max - vp) < dv && fabs(r.v_ce_min + vp) < dv);
    assert_true(fabs(r.energy - e_true) < 1e-4 * e_true);
    /* a stiffer spring: the CE is longer by F·(1/k0 − 1/k) */
    const double k = 2 * k0;
    assert_int_equal(hw_appendix_b_traj_cost(&c, &tr, k, &r), 0);
    double lmax = -HUGE_VAL;
    for (int i = 0; i < N; i++) {
        const double l = p.l_opt + A * sin(w2 * T * i / N) + F[i] * (1 / k0 - 1 / k);
        lmax = l > lmax ? l : lmax;
    }
    assert_true(fabs(r.l_ce_max - lmax) < 1e-12);
}

/* ---- the command ---------------------------------------------------------------------------- */

static void test_cli(void **state)
{
    (void)state;
    char dir[64];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "energetics"), 0);
    char args[512], out[16384], path[600];
    snprintf(args, sizeof args, "energetics --out %s/run --points 31 --samples 1000", dir);
    int st = hwt_run(args, out, sizeof out);
    if (st) fprintf(stderr, "%s\n", out);
    assert_int_equal(st, 0);
    assert_non_null(strstr(out, "local minima"));
    int lines;
    snprintf(path, sizeof path, "%s/run/energetics.csv", dir);
    assert_int_equal(hwt_count_in_file(path, "\n", &lines), 2 + 1 + 31); /* 2 comments, header, rows */
    snprintf(path, sizeof path, "%s/run/energetics.svg", dir);
    assert_int_equal(hwt_count_in_file(path, "<polyline", &lines), 3);
    assert_true(hwt_count_in_file(path, "</svg>", &lines) == 1);
    snprintf(path, sizeof path, "%s/run/energetics_minima.csv", dir);
    assert_int_equal(hwt_count_in_file(path, "peak_", &lines), 6);

    assert_int_equal(hwt_run("energetics --help", out, sizeof out), 0);
    assert_non_null(strstr(out, "usage:"));
    assert_int_equal(hwt_run("energetics --points 2", out, sizeof out), 2);
    assert_non_null(strstr(out, "--points"));
    assert_null(strstr(out, "usage: usage:")); /* the prefix was printed twice */
    assert_non_null(strstr(out, "\nusage: hillwalk energetics ["));
    assert_int_equal(hwt_run("energetics --points abc", out, sizeof out), 2);
    assert_int_equal(hwt_run("energetics --bogus 1", out, sizeof out), 2);
    assert_int_equal(hwt_run("energetics --metabolics nope", out, sizeof out), 2);
    assert_int_equal(hwt_run("energetics --out", out, sizeof out), 2);
    assert_int_equal(hwt_run("energetics --force -1", out, sizeof out), 2);
    /* runtime failure: output folder cannot be created */
    assert_int_equal(hwt_run("energetics --out /proc/no/such/dir --points 3 --samples 100", out, sizeof out), 1);
    assert_non_null(strstr(out, "cannot"));

    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inputs),
        cmocka_unit_test(test_cost_at_k_equal),
        cmocka_unit_test(test_ce_kinematics),
        cmocka_unit_test(test_time_reversal_symmetry),
        cmocka_unit_test(test_two_minima_around_one),
        cmocka_unit_test(test_traj_matches_closed_form),
        cmocka_unit_test(test_traj_isometric_closed_form),
        cmocka_unit_test(test_traj_round_trip),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests_name("energetics", tests, NULL, NULL);
}
