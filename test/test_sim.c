/* The integrator driver (core/sim.h): convergence order, events, sampling, failure paths and
 * configuration (the Jacobian and the static elimination: test_sim_jac; the history:
 * test_sim_history; the vector and dense kernels: test_sim_kernels; event-located pendulum periods:
 * test_pendulum).  Every system here is a small ODE with a known answer (this file or
 * test/util_sim.c). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/sim.h"
#include "test/util_sim.h"

static hw_sim *make(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n)
{
    hw_sim *sim = hwt_sim_new(cfg, rhs, user, n);
    assert_non_null(sim);
    return sim;
}

static hw_sim *chain_sim(hw_solver solver, int correct)
{
    hw_sim *sim = hwt_chain_sim(solver, correct, 0);
    assert_non_null(sim);
    return sim;
}

/* ---- order of convergence ----------------------------------------------------------------------- */

typedef struct maxerr {
    double err;
} maxerr;

static int osc_out(double t, const double *y, void *u)
{
    maxerr *m = u;
    double e = fabs(y[0] - hwt_osc_exact(t));
    if (e > m->err)
        m->err = e;
    return 0;
}

/* hw_sim_weighted_errors from the step callback: CVODE accepts a step only if the WRMS norm of the
 * weighted local error (CVODE scales its estimate by the error constant) is ≤ 1, so every accepted
 * step must give ≤ 1; and the step-size controller aims at ~1/6 (CVODE's bias 6), so the steps are
 * not all far below 1 (> 0.05 somewhere: an unweighted estimate, ~1e-9 here, would fail).
 * hw_sim_largest_error names the larger of the two at every step (each of them at some steps). */
typedef struct werr {
    hw_sim *sim;
    double max, min;
    int steps, bad, largest[2];
} werr;

static int werr_step(double t, const double *y, void *u)
{
    (void)t;
    (void)y;
    werr *w = u;
    double e[2];
    int imax = -2;
    if (hw_sim_weighted_errors(w->sim, e) != 0 || !(e[0] >= 0.0 && e[1] >= 0.0) ||
        hw_sim_largest_error(w->sim, &imax) != 0 ||
        imax != (e[0] == 0.0 && e[1] == 0.0 ? -1 : e[1] > e[0] ? 1 : 0)) {
        w->bad++;
        return 0;
    }
    if (imax >= 0)
        w->largest[imax]++;
    double r = sqrt(0.5 * (e[0] * e[0] + e[1] * e[1]));
    if (r > w->max)
        w->max = r;
    if (r < w->min)
        w->min = r;
    w->steps++;
    return 0;
}

static void test_weighted_errors(void **state)
{
    (void)state;
    hw_sim_config c = hwt_sim_tight(1e-6);
    hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
    werr w = {sim, 0.0, INFINITY, 0, 0, {0, 0}};
    double e[2];
    int imax = 7;
    assert_int_equal(hw_sim_weighted_errors(sim, e), HW_ERR_INVALID); /* not started */
    assert_int_equal(hw_sim_largest_error(sim, &imax), HW_ERR_INVALID);
    assert_int_equal(imax, 7);
    assert_int_equal(hw_sim_set_step_callback(sim, werr_step, &w), 0);
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_weighted_errors(sim, NULL), HW_ERR_INVALID);
    assert_int_equal(hw_sim_largest_error(sim, NULL), HW_ERR_INVALID);
    assert_int_equal(hw_sim_run(sim, 10.0), HW_SIM_REACHED_END);
    print_message("weighted local error WRMS over %d steps: %.3g ... %.3g\n", w.steps, w.min, w.max);
    assert_int_equal(w.bad, 0);
    assert_true(w.steps > 50);
    assert_true(w.max <= 1.0);
    assert_true(w.max > 0.05);
    assert_true(w.largest[0] > 0 && w.largest[1] > 0 && w.largest[0] + w.largest[1] == w.steps);
    hw_sim_destroy(&sim);
}

static void test_error_shrinks_with_tolerance(void **state)
{
    (void)state;
    enum { NT = 6 };
    double lt[NT], le[NT];
    for (int i = 0; i < NT; i++) {
        double tol = pow(10.0, -4.0 - (double)i);
        hw_sim_config c = hw_sim_default_config();
        c.rtol = tol;
        c.atol = tol;
        maxerr m = {0.0};
        hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
        assert_int_equal(hw_sim_set_output(sim, 0.05, osc_out, &m), 0);
        double y0[2] = {1.0, 0.0};
        assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
        assert_int_equal(hw_sim_run(sim, 10.0), HW_SIM_REACHED_END);
        hw_sim_destroy(&sim);
        lt[i] = log10(tol);
        le[i] = log10(m.err);
    }
    /* Least-squares slope of log(error) vs log(tol).  Tolerance proportionality of CVODE's BDF is
     * roughly linear; observed slope 0.87.  Bound 0.8: a driver that ignored
     * the tolerance (slope 0) or sampled wrongly (error floor) fails. */
    double mx = 0, my = 0;
    for (int i = 0; i < NT; i++) {
        mx += lt[i] / NT;
        my += le[i] / NT;
    }
    double sxy = 0, sxx = 0;
    for (int i = 0; i < NT; i++) {
        sxy += (lt[i] - mx) * (le[i] - my);
        sxx += (lt[i] - mx) * (lt[i] - mx);
    }
    double slope = sxy / sxx;
    print_message("order test: error(tol) slope %.3f, error at tol 1e-9: %.3g\n", slope, pow(10.0, le[NT - 1]));
    assert_true(slope > 0.8);
    /* and the error is of the order of the tolerance (global error over ~5 periods: ≤ 100·tol) */
    assert_true(pow(10.0, le[NT - 1]) < 100.0 * 1e-9);
}

/* ---- events -------------------------------------------------------------------------------------- */

static void test_falling_mass_hits_ground(void **state)
{
    (void)state;
    hwt_ball b = {.e = 0.0, .gsign = 1.0, .dir = -1, .stop_at = 1};
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, hwt_ball_roots, hwt_ball_bounce, &b) >= 0);
    double h = 2.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 5.0), HW_SIM_STOPPED);
    double ts = sqrt(2.0 * h / HWT_G);
    /* Error budget: position error ≈ rtol·h + atol = 2e-10 over impact speed 6.3 m/s ≈ 3e-11 s, plus
     * CVODE's root tolerance 100·uround·(t + h) ≈ 2e-14.  Bound 1e-9 (30×). */
    assert_int_equal(b.n, 1);
    assert_int_equal(b.wrong_dir, 0);
    print_message("falling mass: impact time error %.2e s\n", b.t[0] - ts);
    assert_true(fabs(b.t[0] - ts) < 1e-9);
    assert_true(fabs(hw_sim_time(sim) - ts) < 1e-9);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    assert_int_equal(st.events, 1);
    assert_int_equal(st.reinits, 1);
    hw_sim_destroy(&sim);
}

/* Bounce times t_1 = √(2h/g), t_{n+1} = t_n + 2 e^n v_1 / g. */
static void bounce_series(int dir, int expect_ignored, int stop_at)
{
    hwt_ball b = {.e = 0.8, .gsign = 1.0, .dir = dir, .stop_at = stop_at};
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, hwt_ball_roots, hwt_ball_bounce, &b) >= 0);
    double h = 1.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double t1 = sqrt(2.0 * h / HWT_G), v1 = HWT_G * t1;
    int nb = 8;
    double tend = t1;
    for (int k = 1; k < nb; k++)
        tend += 2.0 * pow(b.e, k) * v1 / HWT_G;
    double T = tend + 0.5 * pow(b.e, nb) * v1 / HWT_G;
    if (stop_at) {
        /* a handler asking to stop ends the run at that event; calling run again continues */
        assert_int_equal(hw_sim_run(sim, T), HW_SIM_STOPPED);
        assert_int_equal(b.n, stop_at);
        b.stop_at = 0;
    }
    assert_int_equal(hw_sim_run(sim, T), HW_SIM_REACHED_END);
    assert_int_equal(b.n, nb);
    assert_int_equal(b.wrong_dir, 0); /* only falling crossings are real bounces */
    double tk = t1, worst = 0.0;
    for (int k = 0; k < nb; k++) {
        worst = fmax(worst, fabs(b.t[k] - tk));
        /* each bounce time inherits the earlier ones' errors (≈ 3e-11 s each, see the falling mass);
         * 1e-8 s bounds 8 of them with margin */
        assert_true(fabs(b.t[k] - tk) < 1e-8);
        tk += 2.0 * pow(b.e, k + 1) * v1 / HWT_G;
    }
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    print_message("bouncing ball (direction %d): worst bounce-time error %.2e s, %ld roots ignored\n", dir, worst,
                  st.roots_ignored);
    assert_int_equal(st.events, nb);
    if (expect_ignored)
        assert_true(st.roots_ignored > 0);
    else
        assert_int_equal(st.roots_ignored, 0);
    hw_sim_destroy(&sim);
}

static void test_bouncing_ball_geometric_series(void **state)
{
    (void)state;
    bounce_series(-1, 0, 3);
}

/* With direction 0 the located root lies just below the ground (CVODE returns the point past the
 * crossing), so after the velocity reversal g rises through 0 within ~1e-16 s: without the re-fire
 * guard a spurious rising event would fire at every bounce (counted in wrong_dir, asserted 0). */
static void test_refire_guard(void **state)
{
    (void)state;
    bounce_series(0, 1, 0);
}

static int gswitch_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = y[0] - 1.0;
    return 0;
}

static int gswitch_handler(double t, double *y, const int *fired, void *u)
{
    (void)y;
    (void)fired;
    hwt_ball *b = u;
    b->t[b->n++] = t;
    b->gsign = -b->gsign; /* discrete state: gravity now points up */
    return HW_SIM_CONTINUE;
}

static void test_handler_changes_dynamics(void **state)
{
    (void)state;
    hwt_ball b = {.gsign = 1.0, .dir = -1};
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, gswitch_roots, gswitch_handler, &b) >= 0);
    double y0[2] = {2.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double ts = sqrt(2.0 / HWT_G), vs = -HWT_G * ts, T = ts + 1.5;
    assert_int_equal(hw_sim_run(sim, T), HW_SIM_REACHED_END);
    assert_int_equal(b.n, 1);
    const double *y = hw_sim_state(sim);
    double tau = T - ts;
    /* after the switch: y = 1 + vs τ + g τ²/2 (returns above 1 m: the event direction −1 ignores the
     * rising crossing).  Errors ~1e-9 (rtol 1e-10 on O(10) values); had the switch been ignored, y
     * would be ≈ −17 m. */
    assert_true(fabs(y[0] - (1.0 + vs * tau + 0.5 * HWT_G * tau * tau)) < 1e-7);
    assert_true(fabs(y[1] - (vs + HWT_G * tau)) < 1e-7);
    hw_sim_destroy(&sim);
}

/* Two groups whose roots fall on the same instant: one event, one re-initialisation, both handlers. */
typedef struct simul {
    int calls[2], fired[2];
} simul;

static int clock_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)y;
    (void)u;
    yd[0] = 1.0;
    return 0;
}
static int sim_roots_a(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = y[0] - 1.0;
    return 0;
}
static int sim_roots_b(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = 1.0 - y[0];
    return 0;
}
static int sim_handler_a(double t, double *y, const int *fired, void *u)
{
    (void)t;
    (void)y;
    simul *s = u;
    s->calls[0]++;
    s->fired[0] = fired[0];
    return HW_SIM_CONTINUE;
}
static int sim_handler_b(double t, double *y, const int *fired, void *u)
{
    (void)t;
    (void)y;
    simul *s = u;
    s->calls[1]++;
    s->fired[1] = fired[0];
    return HW_SIM_CONTINUE;
}

static void test_simultaneous_roots(void **state)
{
    (void)state;
    simul s = {{0, 0}, {0, 0}};
    hw_sim *sim = make(NULL, clock_rhs, NULL, 1);
    int d0 = 0;
    assert_true(hw_sim_add_events(sim, 1, &d0, sim_roots_a, sim_handler_a, &s) >= 0);
    assert_true(hw_sim_add_events(sim, 1, &d0, sim_roots_b, sim_handler_b, &s) >= 0);
    double y0 = 0.0;
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_REACHED_END);
    assert_int_equal(s.calls[0], 1);
    assert_int_equal(s.calls[1], 1);
    assert_int_equal(s.fired[0], 1);
    assert_int_equal(s.fired[1], -1);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    assert_int_equal(st.events, 1);
    assert_int_equal(st.reinits, 1);
    hw_sim_destroy(&sim);
}

/* y = sin t: g = y is exactly 0 at t0 (not an event), falls through 0 at π (an event). */
typedef struct count {
    int n;
    double t;
} count;
static int sin_rhs(double t, const double *y, double *yd, void *u)
{
    (void)y;
    (void)u;
    yd[0] = cos(t);
    return 0;
}
static int count_handler(double t, double *y, const int *fired, void *u)
{
    (void)y;
    (void)fired;
    count *c = u;
    c->n++;
    c->t = t;
    return HW_SIM_CONTINUE;
}

static void test_root_at_initial_time(void **state)
{
    (void)state;
    count cnt = {0, 0.0};
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim *sim = make(&c, sin_rhs, NULL, 1);
    int d0 = 0;
    assert_true(hw_sim_add_events(sim, 1, &d0, hwt_ball_roots, count_handler, &cnt) >= 0);
    double y0 = 0.0;
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 4.0), HW_SIM_REACHED_END);
    assert_int_equal(cnt.n, 1);
    assert_true(fabs(cnt.t - HW_PI) < 1e-8); /* error ≈ (rtol·1 + atol)/|cos π| = 1e-10 */
    hw_sim_destroy(&sim);
}

/* ---- sampling does not disturb the step sequence ---------------------------------------------------- */

static int count_out(double t, const double *y, void *u)
{
    (void)t;
    (void)y;
    (*(long *)u)++;
    return 0;
}

static void test_sampling_does_not_disturb(void **state)
{
    (void)state;
    hw_sim_stats st[2];
    double yend[2][2 * HWT_CHAIN];
    long nout = 0;
    for (int k = 0; k < 2; k++) {
        hw_sim *sim = chain_sim(HW_SOLVER_KLU, 1);
        if (k == 1)
            assert_int_equal(hw_sim_set_output(sim, 0.001, count_out, &nout), 0);
        assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_REACHED_END);
        hw_sim_get_stats(sim, &st[k]);
        memcpy(yend[k], hw_sim_state(sim), sizeof yend[k]);
        hw_sim_destroy(&sim);
    }
    assert_int_equal(nout, 2001); /* t = 0, 0.001, ..., 2.0 */
    assert_int_equal(st[1].outputs, 2001);
    assert_int_equal(st[0].steps, st[1].steps);
    assert_int_equal(st[0].rhs_evals, st[1].rhs_evals);
    assert_int_equal(st[0].jac_evals, st[1].jac_evals);
    assert_int_equal(st[0].lin_setups, st[1].lin_setups);
    assert_int_equal(st[0].lin_solves, st[1].lin_solves);
    assert_int_equal(st[0].err_test_fails, st[1].err_test_fails);
    assert_memory_equal(yend[0], yend[1], sizeof yend[0]); /* bit for bit */
}

/* A handler that only counts (HW_SIM_UNCHANGED) must leave the integration untouched: no
 * re-initialisation, so steps, RHS calls, Jacobians and the final state equal those of the same
 * system without the event group, bit for bit.  The same handler returning HW_SIM_CONTINUE makes
 * the driver restart CVODE at every crossing, which changes the step sequence: the comparison can
 * fail (it does if the driver re-initialised on HW_SIM_UNCHANGED). */
typedef struct xcount {
    int n, ret;
} xcount;
static int x0_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = y[HWT_CHAIN]; /* velocity of mass 0: its turning points */
    return 0;
}
static int x0_handler(double t, double *y, const int *fired, void *u)
{
    (void)t;
    (void)y;
    (void)fired;
    xcount *c = u;
    c->n++;
    return c->ret;
}

static void test_unchanged_event_no_restart(void **state)
{
    (void)state;
    hw_sim_stats st[3];
    double yend[3][2 * HWT_CHAIN];
    xcount cnt[3] = {{0, HW_SIM_UNCHANGED}, {0, HW_SIM_UNCHANGED}, {0, HW_SIM_CONTINUE}};
    for (int k = 0; k < 3; k++) {
        hw_sim_config c = hwt_sim_tight(1e-8);
        char err[256];
        hw_sim *sim = hw_sim_create(&c, hwt_chain_rhs, NULL, err, sizeof err);
        assert_non_null(sim);
        int xo = hw_sim_add_part(sim, "x", HWT_CHAIN), vo = hw_sim_add_part(sim, "v", HWT_CHAIN);
        for (int i = 0; i < HWT_CHAIN; i++) {
            int lo = i > 0 ? i - 1 : i, hi = i < HWT_CHAIN - 1 ? i + 1 : i;
            assert_int_equal(hw_sim_depends(sim, xo + i, 1, vo + i, 1), 0);
            assert_int_equal(hw_sim_depends(sim, vo + i, 1, xo + lo, hi - lo + 1), 0);
            assert_int_equal(hw_sim_depends(sim, vo + i, 1, vo + lo, hi - lo + 1), 0);
        }
        int d0 = 0;
        if (k > 0)
            assert_true(hw_sim_add_events(sim, 1, &d0, x0_roots, x0_handler, &cnt[k]) >= 0);
        double y0[2 * HWT_CHAIN];
        for (int i = 0; i < HWT_CHAIN; i++) {
            y0[i] = 0.1 * sin(1.0 + i);
            y0[HWT_CHAIN + i] = 0.0;
        }
        assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
        assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_REACHED_END);
        hw_sim_get_stats(sim, &st[k]);
        memcpy(yend[k], hw_sim_state(sim), sizeof yend[k]);
        hw_sim_destroy(&sim);
    }
    fprintf(stderr, "turning points %d; steps %ld (no events), %ld (unchanged), %ld (restart at each)\n",
            cnt[1].n, st[0].steps, st[1].steps, st[2].steps);
    assert_true(cnt[1].n >= 3); /* mass 0 oscillates: several turning points in 2 s */
    assert_int_equal(cnt[2].n, cnt[1].n);
    assert_int_equal(st[1].events, cnt[1].n);
    assert_int_equal(st[1].reinits, 0);
    assert_int_equal(st[2].reinits, cnt[2].n);
    assert_int_equal(st[0].steps, st[1].steps);
    assert_int_equal(st[0].rhs_evals, st[1].rhs_evals);
    assert_int_equal(st[0].jac_evals, st[1].jac_evals);
    assert_memory_equal(yend[0], yend[1], sizeof yend[0]); /* bit for bit */
    assert_true(st[2].steps != st[0].steps); /* restarts do change the integration */
}

/* ---- failures ------------------------------------------------------------------------------------- */

static void test_max_steps_fails_cleanly(void **state)
{
    (void)state;
    hw_sim_config c = hwt_sim_tight(1e-10);
    c.max_steps = 25;
    hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 1000.0), HW_SIM_FAILED);
    assert_non_null(strstr(hw_sim_message(sim), "max_steps"));
    assert_int_equal(hw_sim_failure_kind(sim), HW_SIM_FAIL_OTHER);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    assert_int_equal(st.steps, 25);
    double tfail = hw_sim_time(sim);
    assert_true(tfail > 0.0 && tfail < 1000.0);
    /* failure is sticky until restarted; the restarted run repeats the same steps, so half-way to
     * where the limit struck is within reach */
    assert_int_equal(hw_sim_run(sim, 1000.0), HW_SIM_FAILED);
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_string_equal(hw_sim_message(sim), "");
    assert_int_equal(hw_sim_failure_kind(sim), HW_SIM_FAIL_NONE); /* cleared by the restart */
    assert_int_equal(hw_sim_run(sim, 0.5 * tfail), HW_SIM_REACHED_END);
    hw_sim_destroy(&sim);
}

static int nan_rhs(double t, const double *y, double *yd, void *u)
{
    (void)u;
    yd[0] = t > 0.5 ? (double)NAN : -y[0];
    return 0;
}

static int fatal_rhs(double t, const double *y, double *yd, void *u)
{
    (void)u;
    yd[0] = -y[0];
    return t > 0.5 ? -3 : 0;
}

static int fatal_handler(double t, double *y, const int *fired, void *u)
{
    (void)t;
    (void)y;
    (void)fired;
    (void)u;
    return HW_ERR_NUMERIC;
}

static void test_nan_and_fatal_fail_cleanly(void **state)
{
    (void)state;
    double y0 = 1.0;
    hw_sim *sim = make(NULL, nan_rhs, NULL, 1);
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_FAILED);
    print_message("NaN message: %s\n", hw_sim_message(sim));
    /* NaN beyond t = 0.5: every step across it fails recoverably, the steps pile up against 0.5 and
     * the stall guard ends the run with the RHS problem in the message */
    assert_non_null(strstr(hw_sim_message(sim), "non-finite derivative"));
    assert_true(hw_sim_time(sim) <= 0.5 + 1e-12);
    assert_int_equal(hw_sim_failure_kind(sim), HW_SIM_FAIL_OTHER); /* the stall guard, not CVODE */
    hw_sim_destroy(&sim);

    /* NaN from the first call: CVODE's own failure, named */
    sim = make(NULL, nan_rhs, NULL, 1);
    assert_int_equal(hw_sim_start(sim, 1.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_FAILED);
    print_message("NaN message: %s\n", hw_sim_message(sim));
    assert_non_null(strstr(hw_sim_message(sim), "CV_FIRST_RHSFUNC_ERR"));
    assert_int_equal(hw_sim_failure_kind(sim), HW_SIM_FAIL_RHS);
    assert_non_null(strstr(hw_sim_message(sim), "non-finite derivative"));
    hw_sim_destroy(&sim);

    sim = make(NULL, fatal_rhs, NULL, 1);
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_FAILED);
    assert_non_null(strstr(hw_sim_message(sim), "fatal"));
    assert_int_equal(hw_sim_failure_kind(sim), HW_SIM_FAIL_RHS); /* unrecoverable RHS failure */
    hw_sim_destroy(&sim);

    sim = make(NULL, sin_rhs, NULL, 1);
    int d0 = 0;
    assert_true(hw_sim_add_events(sim, 1, &d0, hwt_ball_roots, fatal_handler, NULL) >= 0);
    y0 = 0.0;
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 4.0), HW_SIM_FAILED);
    assert_non_null(strstr(hw_sim_message(sim), "event handler"));
    hw_sim_destroy(&sim);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    char err[256] = "";
    assert_null(hw_sim_create(NULL, NULL, NULL, err, sizeof err));
    assert_non_null(strstr(err, "right-hand side"));
    hw_sim_config c = hw_sim_default_config();
    c.rtol = -1.0;
    assert_null(hw_sim_create(&c, hwt_osc_rhs, NULL, err, sizeof err));
    assert_non_null(strstr(err, "rtol"));
    c = hw_sim_default_config();
    c.max_order = 9;
    assert_null(hw_sim_create(&c, hwt_osc_rhs, NULL, err, sizeof err));

    hw_sim *sim = hw_sim_create(NULL, hwt_osc_rhs, NULL, err, sizeof err);
    assert_non_null(sim);
    double y0[2] = {NAN, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), HW_ERR_INVALID); /* no parts */
    assert_int_equal(hw_sim_run(sim, 1.0), HW_SIM_FAILED);
    assert_non_null(strstr(hw_sim_message(sim), "hw_sim_start"));
    assert_true(hw_sim_add_part(sim, "q", 0) < 0);
    assert_int_equal(hw_sim_add_part(sim, "q", 1), 0);
    assert_true(hw_sim_add_part(sim, "q", 1) < 0); /* duplicate name */
    assert_int_equal(hw_sim_add_part(sim, "qd", 1), 1);
    assert_int_equal(hw_sim_part_offset(sim, "qd"), 1);
    assert_int_equal(hw_sim_part_offset(sim, "nope"), -1);
    assert_int_equal(hw_sim_size(sim), 2);
    assert_true(hw_sim_depends(sim, 1, 2, 0, 1) < 0);
    assert_true(hw_sim_set_atol(sim, 0, 3, 1e-9) < 0);
    assert_true(hw_sim_set_output(sim, 0.0, count_out, NULL) < 0);
    assert_int_equal(hw_sim_start(sim, 0.0, y0), HW_ERR_NONFINITE);
    assert_non_null(strstr(hw_sim_message(sim), "non-finite"));
    y0[0] = 1.0;
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_true(hw_sim_add_part(sim, "late", 1) < 0); /* layout is fixed once started */
    assert_int_equal(hw_sim_run(sim, (double)INFINITY), HW_SIM_FAILED);
    hw_sim_destroy(&sim);
    hw_sim_destroy(&sim); /* NULL-safe */
}

static void test_profile_and_restart(void **state)
{
    (void)state;
    hw_sim_config c = hwt_sim_tight(1e-8);
    c.profile = 1;
    hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
    double y0[2] = {1.0, 0.0};
    hw_sim_stats a, b;
    for (int k = 0; k < 2; k++) {
        assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
        assert_int_equal(hw_sim_run(sim, 5.0), HW_SIM_REACHED_END);
        hw_sim_get_stats(sim, k ? &b : &a);
    }
    /* a restart from the same state repeats the run exactly and restarts the counters */
    assert_int_equal(a.steps, b.steps);
    assert_int_equal(a.rhs_evals, b.rhs_evals);
    assert_true(b.time_total > 0.0 && b.time_rhs > 0.0 && b.time_lin > 0.0 && b.time_jac > 0.0);
    assert_true(b.time_rhs < b.time_total);
    assert_true(fabs(hw_sim_state(sim)[0] - hwt_osc_exact(5.0)) < 1e-6);
    hw_sim_destroy(&sim);
}

/* ---- configuration options are honoured ---------------------------------------------------------- */

typedef struct steps {
    double t[4096];
    int n;
} steps;

static int on_step(double t, const double *y, void *u)
{
    (void)y;
    steps *s = u;
    if (s->n < 4096)
        s->t[s->n++] = t;
    return 0;
}

static void test_config_options_honoured(void **state)
{
    (void)state;
    steps *s = calloc(1, sizeof *s);
    assert_non_null(s);
    hw_sim_config c = hwt_sim_tight(1e-4);
    c.atol = 1e-4; /* with a much smaller atol on v(0) = 0 the requested first step fails its error test */
    c.max_order = 2;
    c.max_step = 0.01;
    c.init_step = 1e-4;
    hw_sim *sim = make(&c, hwt_osc_rhs, NULL, 2);
    assert_int_equal(hw_sim_set_step_callback(sim, on_step, s), 0);
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 3.0), HW_SIM_REACHED_END);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    assert_true(st.last_order >= 1 && st.last_order <= 2);
    /* the step callback sees every accepted step, in order, ending at t_end */
    assert_int_equal(s->n, st.steps);
    assert_true(s->t[0] == 1e-4); /* the first step is the requested one (an easy ODE: accepted) */
    double hmax = 0.0;
    for (int i = 1; i < s->n; i++) {
        assert_true(s->t[i] > s->t[i - 1]);
        hmax = fmax(hmax, s->t[i] - s->t[i - 1]);
    }
    assert_true(hmax <= 0.01 * (1.0 + 1e-12));
    assert_true(hmax > 0.009); /* the cap binds: order 2 at tol 1e-4 would step ~0.016 */
    assert_true(s->t[s->n - 1] == 3.0);
    /* without the limits CVODE does go above order 2 on this problem (so the limit above was real) */
    hw_sim_config c5 = hwt_sim_tight(1e-4);
    c5.atol = 1e-4;
    hw_sim *s5 = make(&c5, hwt_osc_rhs, NULL, 2);
    assert_int_equal(hw_sim_start(s5, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(s5, 3.0), HW_SIM_REACHED_END);
    hw_sim_stats st5;
    hw_sim_get_stats(s5, &st5);
    print_message("config: order<=2 hmax 0.01: %ld steps; order<=5: %ld steps, last order %d\n", st.steps,
                  st5.steps, st5.last_order);
    assert_true(st5.last_order > 2);
    hw_sim_destroy(&s5);
    hw_sim_destroy(&sim);
    free(s);
}

/* Jacobian and Newton-matrix reuse (jac_keep, jac_every, setup_every) change only the Newton
 * matrix: eight bounces of the ball stay within 1e-8 s of the closed form, and the counters show the
 * settings were applied (fewer Jacobians with jac_keep and with a long jac_every, a set-up at every
 * step with setup_every = 1); out-of-range values are refused. */
static void run_bounces(const hw_sim_config *c, hw_sim_stats *st, double *worst)
{
    hwt_ball b = {.e = 0.8, .gsign = 1.0, .dir = -1, .stop_at = 0};
    hw_sim *sim = make(c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, hwt_ball_roots, hwt_ball_bounce, &b) >= 0);
    double y0[2] = {1.0, 0.0}, t1 = sqrt(2.0 / HWT_G), v1 = HWT_G * t1, tk = t1, T = t1;
    for (int k = 1; k < 8; k++)
        T += 2.0 * pow(b.e, k) * v1 / HWT_G;
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, T + 0.5 * pow(b.e, 8) * v1 / HWT_G), HW_SIM_REACHED_END);
    assert_int_equal(b.n, 8);
    *worst = 0.0;
    for (int k = 0; k < 8; k++) {
        *worst = fmax(*worst, fabs(b.t[k] - tk));
        tk += 2.0 * pow(b.e, k + 1) * v1 / HWT_G;
    }
    hw_sim_get_stats(sim, st);
    hw_sim_destroy(&sim);
}

static void test_jacobian_reuse(void **state)
{
    (void)state;
    hw_sim_config c = hwt_sim_tight(1e-10);
    hw_sim_stats s0, sk, sj, ss;
    double w0, wk, wj, ws;
    run_bounces(&c, &s0, &w0);
    c.jac_keep = 1;
    run_bounces(&c, &sk, &wk);
    c.jac_keep = 0;
    c.jac_every = 100000;
    run_bounces(&c, &sj, &wj);
    c.jac_every = 0;
    c.setup_every = 1;
    run_bounces(&c, &ss, &ws);
    print_message("reuse: jacobians %ld (keep %ld, every 1e5 %ld); set-ups %ld of %ld steps with setup_every 1\n",
                  s0.jac_evals, sk.jac_evals, sj.jac_evals, ss.lin_setups, ss.steps);
    assert_true(w0 < 1e-8 && wk < 1e-8 && wj < 1e-8 && ws < 1e-8);
    assert_true(s0.reinits == 8 && sk.reinits == 8);
    assert_true(sk.jac_evals < s0.jac_evals);
    assert_true(sj.jac_evals <= s0.jac_evals);
    assert_true(ss.lin_setups >= ss.steps);
    char err[256];
    hw_sim_config b = hw_sim_default_config();
    b.jac_every = -1;
    assert_null(hw_sim_create(&b, hwt_ball_rhs, NULL, err, sizeof err));
    assert_non_null(strstr(err, "jac_every"));
    b = hw_sim_default_config();
    b.jac_keep = 2;
    assert_null(hw_sim_create(&b, hwt_ball_rhs, NULL, err, sizeof err));
}

/* hw_all_finite tests the exponent bits without an early exit (so that it vectorises): it must
 * agree with an isfinite() scan for every special value at every position and length, including
 * the lengths around the vector widths (tails). */
static void test_all_finite_bits(void **state)
{
    (void)state;
    const double special[] = {NAN, -NAN, INFINITY, -INFINITY, DBL_MAX, -DBL_MAX, DBL_MIN / 4.0, -0.0, 0.0, 1.0};
    double x[67];
    for (int n = 0; n <= 67; n++)
        for (int pos = 0; pos < (n > 0 ? n : 1); pos++)
            for (size_t k = 0; k < sizeof special / sizeof special[0]; k++) {
                for (int i = 0; i < n; i++)
                    x[i] = 0.5 + i;
                if (n > 0)
                    x[pos] = special[k];
                int want = 1;
                for (int i = 0; i < n; i++)
                    want &= isfinite(x[i]) != 0;
                assert_int_equal(hw_all_finite(x, n), want);
            }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_shrinks_with_tolerance),
        cmocka_unit_test(test_weighted_errors),
        cmocka_unit_test(test_falling_mass_hits_ground),
        cmocka_unit_test(test_bouncing_ball_geometric_series),
        cmocka_unit_test(test_refire_guard),
        cmocka_unit_test(test_handler_changes_dynamics),
        cmocka_unit_test(test_unchanged_event_no_restart),
        cmocka_unit_test(test_simultaneous_roots),
        cmocka_unit_test(test_root_at_initial_time),
        cmocka_unit_test(test_sampling_does_not_disturb),
        cmocka_unit_test(test_max_steps_fails_cleanly),
        cmocka_unit_test(test_nan_and_fatal_fail_cleanly),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_profile_and_restart),
        cmocka_unit_test(test_config_options_honoured),
        cmocka_unit_test(test_jacobian_reuse),
        cmocka_unit_test(test_all_finite_bits),
    };
    return cmocka_run_group_tests_name("sim", tests, NULL, NULL);
}
