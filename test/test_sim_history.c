/* The integrator's history of accepted steps (core/sim_history.c): a delay differential equation
 * against its method-of-steps solution, both sides of an event, a ring that grows, and the interval
 * search of hw_sim_history_eval against a bisection on the ring itself (white box: through
 * core/sim_internal.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "core/sim_internal.h"
#include "test/util_sim.h"

static hw_sim *make(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n)
{
    hw_sim *sim = hwt_sim_new(cfg, rhs, user, n);
    assert_non_null(sim);
    return sim;
}

/* ---- the interval search ------------------------------------------------------------------------- */

/* The reference: the largest logical i with t_i <= t by bisection (t_lo <= t < t_hi). */
static long find_bisect(const hw_sim *sim, double t)
{
    long lo = 0, hi = sim->h_count - 1;
    while (hi - lo > 1) {
        long mid = lo + (hi - lo) / 2;
        if (sim->h_t[hw_sim_hidx(sim, mid)] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* hw_sim_history_eval finds a query's interval by a guess and a local walk (hw_sim_history_find);
 * compare it with the bisection on the current history (after a run of at least 2 points) at
 * every point, its neighbouring doubles, the midpoint and quarter points to the next, and a NaN.
 * 0, HW_ERR_NUMERIC with the first difference in err, or HW_ERR_INVALID (no history). */
static int check_history_search(const hw_sim *sim, char *err, size_t nerr)
{
    if (sim == NULL || !sim->built || !sim->started || !sim->hist_on || sim->h_count < 2)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "check_history_search: no history of 2 points");
    const long cnt = sim->h_count;
    const double tf = sim->h_t[hw_sim_hidx(sim, 0)], tl = sim->h_t[hw_sim_hidx(sim, cnt - 1)];
    long nq = 0;
    for (long i = 0; i < cnt; i++) {
        const double ti = sim->h_t[hw_sim_hidx(sim, i)], tn = i + 1 < cnt ? sim->h_t[hw_sim_hidx(sim, i + 1)] : ti;
        const double q[6] = {ti, nextafter(ti, -INFINITY), nextafter(ti, INFINITY), 0.5 * (ti + tn),
                             ti + 0.25 * (tn - ti), ti + 0.75 * (tn - ti)};
        for (int k = 0; k < 6; k++) {
            if (!(q[k] >= tf && q[k] < tl))
                continue; /* the cases hw_sim_history_eval answers before the search */
            long a = hw_sim_history_find(sim, q[k]), b = find_bisect(sim, q[k]);
            if (a != b)
                return hw_errorf(err, nerr, HW_ERR_NUMERIC,
                                 "check_history_search: t = %.17g: interval %ld, bisection %ld (of %ld points)",
                                 q[k], a, b, cnt);
            nq++;
        }
    }
    if (hw_sim_history_find(sim, NAN) != find_bisect(sim, NAN))
        return hw_errorf(err, nerr, HW_ERR_NUMERIC, "check_history_search: a NaN query differs");
    return nq > 0 ? 0 : hw_errorf(err, nerr, HW_ERR_NUMERIC, "check_history_search: no query tested");
}

/* ---- history: a delay differential equation ------------------------------------------------------ */

typedef struct dde {
    hw_sim *sim;
    double maxerr;
    int bad;
} dde;

static int dde_rhs(double t, const double *y, double *yd, void *u)
{
    (void)y;
    dde *d = u;
    double yl;
    if (hw_sim_history_eval(d->sim, t - 1.0, &yl) != 0)
        d->bad++;
    yd[0] = -yl;
    return 0;
}

/* Method of steps for y' = −y(t − 1), y = 1 for t ≤ 0. */
static double dde_exact(double t)
{
    if (t <= 1.0)
        return 1.0 - t;
    if (t <= 2.0)
        return 1.5 - 2.0 * t + 0.5 * t * t;
    double u = t - 1.0;
    return -0.5 + u * u - u * u * u / 6.0 - 1.5 * u + 2.0 / 3.0;
}

static int dde_out(double t, const double *y, void *u)
{
    dde *d = u;
    d->maxerr = fmax(d->maxerr, fabs(y[0] - dde_exact(t)));
    return 0;
}

static void test_history_delay_equation(void **state)
{
    (void)state;
    dde d = {NULL, 0.0, 0};
    hw_sim_config c = hwt_sim_tight(1e-9);
    d.sim = make(&c, dde_rhs, &d, 1);
    assert_int_equal(hw_sim_enable_history(d.sim, 1.5, 1.0), 0);
    assert_int_equal(hw_sim_set_output(d.sim, 0.01, dde_out, &d), 0);
    double y0 = 1.0;
    assert_int_equal(hw_sim_start(d.sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(d.sim, 3.0), HW_SIM_REACHED_END);
    print_message("dde: max error on [0, 3] %.3g\n", d.maxerr);
    /* Hermite interpolation is exact for the piecewise polynomials of [0, 2] except on the interval
     * straddling the derivative jump at t = 0/1; with rtol 1e-9 the solution error is ~1e-9 per unit
     * time.  1e-7 bound; reading y(t) instead of y(t − 1) gives e^{−t} (error 0.2). */
    assert_true(d.maxerr < 1e-7);
    assert_int_equal(d.bad, 0);
    assert_true(fabs(hw_sim_state(d.sim)[0] + 1.0 / 6.0) < 1e-7);
    /* outside the window: before the start → initial state; after the last point → error */
    double yq;
    assert_int_equal(hw_sim_history_eval(d.sim, -5.0, &yq), 0);
    assert_true(yq == 1.0);
    assert_int_equal(hw_sim_history_eval(d.sim, 3.5, &yq), HW_ERR_INVALID);
    assert_int_equal(hw_sim_history_eval(d.sim, 2.5, &yq), 0);
    assert_true(fabs(yq - dde_exact(2.5)) < 1e-7);
    hw_sim_stats st;
    hw_sim_get_stats(d.sim, &st);
    /* points older than t − keep were dropped: fewer held than steps taken */
    assert_true(st.history_points > 2 && st.history_points < st.steps && st.history_dropped == 0);
    assert_true(st.last_step <= 1.0);
    /* the interval search on a ring whose oldest points were dropped: the bisection's interval */
    char err[256];
    assert_int_equal(check_history_search(d.sim, err, sizeof err), 0);
    hw_sim_destroy(&d.sim);
}

/* History with events: pre- and post-event points, interpolation on each side of the jump. */
static void test_history_across_event(void **state)
{
    (void)state;
    hwt_ball b = {.e = 0.8, .gsign = 1.0, .dir = -1};
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, hwt_ball_roots, hwt_ball_bounce, &b) >= 0);
    assert_int_equal(hw_sim_enable_history(sim, 10.0, 0.0), 0);
    double h = 1.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double t1 = sqrt(2.0 * h / HWT_G), v1 = HWT_G * t1;
    assert_int_equal(hw_sim_run(sim, t1 + 0.1), HW_SIM_REACHED_END);
    assert_int_equal(b.n, 1);
    assert_int_equal(b.wrong_dir, 0);
    double y[2];
    /* just before / after the bounce, the velocity is ∓v1 (not a blend of the two) */
    double eps = 1e-6;
    assert_int_equal(hw_sim_history_eval(sim, t1 - eps, y), 0);
    assert_true(fabs(y[1] + v1 - HWT_G * eps) < 1e-7);
    assert_int_equal(hw_sim_history_eval(sim, t1 + eps, y), 0);
    assert_true(fabs(y[1] - (b.e * v1 - HWT_G * eps)) < 1e-7);
    assert_int_equal(hw_sim_history_eval(sim, t1 + 0.05, y), 0);
    assert_true(fabs(y[0] - (b.e * v1 * 0.05 - 0.5 * HWT_G * 0.05 * 0.05)) < 1e-7);
    /* the interval search (guess and walk) picks the bisection's interval at every point, next to
     * it and between points, across the event's uneven steps */
    char err[256];
    assert_int_equal(check_history_search(sim, err, sizeof err), 0);
    hw_sim_destroy(&sim);
}

/* A long history (many more steps than the ring's initial size) grows in the driver loop and still
 * interpolates the right solution everywhere in its window. */
static void test_history_grows(void **state)
{
    (void)state;
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
    assert_int_equal(hw_sim_enable_history(sim, 10.0, 0.5), 0); /* initial ring 2·20 + 64 = 104 */
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 10.0), HW_SIM_REACHED_END);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    print_message("history: %ld points held after %ld steps\n", st.history_points, st.steps);
    assert_true(st.history_points > 104);
    double err = 0.0, y[2];
    for (int k = 0; k <= 1000; k++) {
        double t = 0.01 * k;
        assert_int_equal(hw_sim_history_eval(sim, t, y), 0);
        err = fmax(err, fabs(y[0] - hwt_osc_exact(t)));
    }
    /* global error at rtol 1e-10 plus the Hermite error h^4/384 |x^(4)| (h ~ 0.01, w^4 = 81): ~1e-9 */
    assert_true(err < 1e-7);
    /* the interval search on a grown (copied, then wrapped) ring: the bisection's interval */
    char msg[256];
    assert_int_equal(check_history_search(sim, msg, sizeof msg), 0);
    hw_sim_destroy(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_history_delay_equation),
        cmocka_unit_test(test_history_across_event),
        cmocka_unit_test(test_history_grows),
    };
    return cmocka_run_group_tests_name("sim_history", tests, NULL, NULL);
}
