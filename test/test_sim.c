/* The integrator driver (core/sim.h): convergence order, events, solvers, history, sampling, failure
 * paths (event-located pendulum periods: test_pendulum).  Every system here is a small ODE written
 * in this file with a known answer. */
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

#define G 9.81

static hw_sim *make(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n)
{
    char err[256] = "";
    hw_sim *sim = hw_sim_create(cfg, rhs, user, err, sizeof err);
    if (sim == NULL)
        fail_msg("hw_sim_create: %s", err);
    assert_int_equal(hw_sim_add_part(sim, "y", n), 0);
    return sim;
}

static hw_sim_config tight(double tol)
{
    hw_sim_config c = hw_sim_default_config();
    c.rtol = tol;
    c.atol = tol * 1e-2;
    return c;
}

/* ---- order of convergence ----------------------------------------------------------------------- */

/* x'' + 2ζω x' + ω² x = 0, x(0) = 1, x'(0) = 0. */
#define OSC_Z 0.1
#define OSC_W 3.0

static int osc_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    yd[0] = y[1];
    yd[1] = -2.0 * OSC_Z * OSC_W * y[1] - OSC_W * OSC_W * y[0];
    return 0;
}

static double osc_exact(double t)
{
    double wd = OSC_W * sqrt(1.0 - OSC_Z * OSC_Z);
    return exp(-OSC_Z * OSC_W * t) * (cos(wd * t) + OSC_Z * OSC_W / wd * sin(wd * t));
}

typedef struct maxerr {
    double err;
} maxerr;

static int osc_out(double t, const double *y, void *u)
{
    maxerr *m = u;
    double e = fabs(y[0] - osc_exact(t));
    if (e > m->err)
        m->err = e;
    return 0;
}

/* hw_sim_weighted_errors from the step callback: CVODE accepts a step only if the WRMS norm of the
 * weighted local error (CVODE scales its estimate by the error constant) is ≤ 1, so every accepted
 * step must give ≤ 1; and the step-size controller aims at ~1/6 (CVODE's bias 6), so the steps are
 * not all far below 1 (> 0.05 somewhere: an unweighted estimate, ~1e-9 here, would fail). */
typedef struct werr {
    hw_sim *sim;
    double max, min;
    int steps, bad;
} werr;

static int werr_step(double t, const double *y, void *u)
{
    (void)t;
    (void)y;
    werr *w = u;
    double e[2];
    if (hw_sim_weighted_errors(w->sim, e) != 0 || !(e[0] >= 0.0 && e[1] >= 0.0)) {
        w->bad++;
        return 0;
    }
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
    hw_sim_config c = tight(1e-6);
    hw_sim *sim = make(&c, osc_rhs, NULL, 2);
    werr w = {sim, 0.0, INFINITY, 0, 0};
    double e[2];
    assert_int_equal(hw_sim_weighted_errors(sim, e), HW_ERR_INVALID); /* not started */
    assert_int_equal(hw_sim_set_step_callback(sim, werr_step, &w), 0);
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_weighted_errors(sim, NULL), HW_ERR_INVALID);
    assert_int_equal(hw_sim_run(sim, 10.0), HW_SIM_REACHED_END);
    print_message("weighted local error WRMS over %d steps: %.3g ... %.3g\n", w.steps, w.min, w.max);
    assert_int_equal(w.bad, 0);
    assert_true(w.steps > 50);
    assert_true(w.max <= 1.0);
    assert_true(w.max > 0.05);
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
        hw_sim *sim = make(&c, osc_rhs, NULL, 2);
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

typedef struct ball {
    double e;      /* restitution */
    double gsign;  /* +1: gravity down */
    int dir;       /* event direction */
    double t[32];
    int n;
    int stop_at;   /* stop after this many events (0: never) */
} ball;

static int ball_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    const ball *b = u;
    yd[0] = y[1];
    yd[1] = -G * b->gsign;
    return 0;
}

static int ball_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = y[0];
    return 0;
}

static int ball_bounce(double t, double *y, const int *fired, void *u)
{
    ball *b = u;
    if (b->n < 32)
        b->t[b->n] = t;
    b->n++;
    assert_true(fired[0] == -1); /* only falling crossings are real bounces */
    y[1] = -b->e * y[1];
    return b->stop_at && b->n >= b->stop_at ? HW_SIM_STOP : HW_SIM_CONTINUE;
}

static void test_falling_mass_hits_ground(void **state)
{
    (void)state;
    ball b = {.e = 0.0, .gsign = 1.0, .dir = -1, .stop_at = 1};
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, ball_roots, ball_bounce, &b) >= 0);
    double h = 2.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 5.0), HW_SIM_STOPPED);
    double ts = sqrt(2.0 * h / G);
    /* Error budget: position error ≈ rtol·h + atol = 2e-10 over impact speed 6.3 m/s ≈ 3e-11 s, plus
     * CVODE's root tolerance 100·uround·(t + h) ≈ 2e-14.  Bound 1e-9 (30×). */
    assert_int_equal(b.n, 1);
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
    ball b = {.e = 0.8, .gsign = 1.0, .dir = dir, .stop_at = stop_at};
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, ball_roots, ball_bounce, &b) >= 0);
    double h = 1.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double t1 = sqrt(2.0 * h / G), v1 = G * t1;
    int nb = 8;
    double tend = t1;
    for (int k = 1; k < nb; k++)
        tend += 2.0 * pow(b.e, k) * v1 / G;
    double T = tend + 0.5 * pow(b.e, nb) * v1 / G;
    if (stop_at) {
        /* a handler asking to stop ends the run at that event; calling run again continues */
        assert_int_equal(hw_sim_run(sim, T), HW_SIM_STOPPED);
        assert_int_equal(b.n, stop_at);
        b.stop_at = 0;
    }
    assert_int_equal(hw_sim_run(sim, T), HW_SIM_REACHED_END);
    assert_int_equal(b.n, nb);
    double tk = t1, worst = 0.0;
    for (int k = 0; k < nb; k++) {
        worst = fmax(worst, fabs(b.t[k] - tk));
        /* each bounce time inherits the earlier ones' errors (≈ 3e-11 s each, see the falling mass);
         * 1e-8 s bounds 8 of them with margin */
        assert_true(fabs(b.t[k] - tk) < 1e-8);
        tk += 2.0 * pow(b.e, k + 1) * v1 / G;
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
 * guard a spurious rising event would fire at every bounce (ball_bounce asserts fired == −1). */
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
    ball *b = u;
    b->t[b->n++] = t;
    b->gsign = -b->gsign; /* discrete state: gravity now points up */
    return HW_SIM_CONTINUE;
}

static void test_handler_changes_dynamics(void **state)
{
    (void)state;
    ball b = {.gsign = 1.0, .dir = -1};
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, gswitch_roots, gswitch_handler, &b) >= 0);
    double y0[2] = {2.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double ts = sqrt(2.0 / G), vs = -G * ts, T = ts + 1.5;
    assert_int_equal(hw_sim_run(sim, T), HW_SIM_REACHED_END);
    assert_int_equal(b.n, 1);
    const double *y = hw_sim_state(sim);
    double tau = T - ts;
    /* after the switch: y = 1 + vs τ + g τ²/2 (returns above 1 m: the event direction −1 ignores the
     * rising crossing).  Errors ~1e-9 (rtol 1e-10 on O(10) values); had the switch been ignored, y
     * would be ≈ −17 m. */
    assert_true(fabs(y[0] - (1.0 + vs * tau + 0.5 * G * tau * tau)) < 1e-7);
    assert_true(fabs(y[1] - (vs + G * tau)) < 1e-7);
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
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, sin_rhs, NULL, 1);
    int d0 = 0;
    assert_true(hw_sim_add_events(sim, 1, &d0, ball_roots, count_handler, &cnt) >= 0);
    double y0 = 0.0;
    assert_int_equal(hw_sim_start(sim, 0.0, &y0), 0);
    assert_int_equal(hw_sim_run(sim, 4.0), HW_SIM_REACHED_END);
    assert_int_equal(cnt.n, 1);
    assert_true(fabs(cnt.t - HW_PI) < 1e-8); /* error ≈ (rtol·1 + atol)/|cos π| = 1e-10 */
    hw_sim_destroy(&sim);
}

/* ---- KLU vs dense on a sparse system --------------------------------------------------------------- */

#define CHAIN 30

/* A chain of CHAIN masses (1 kg) between two walls, springs alternating 1 and 400 N/m (stiff), dampers
 * 0.3 N·s/m on the relative velocity.  y = (x[CHAIN], v[CHAIN]). */
static int chain_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    const double *x = y, *v = y + CHAIN;
    for (int i = 0; i < CHAIN; i++) {
        double kl = (i % 2) ? 400.0 : 1.0, kr = (i % 2) ? 1.0 : 400.0;
        double xl = i > 0 ? x[i - 1] : 0.0, xr = i < CHAIN - 1 ? x[i + 1] : 0.0;
        double vl = i > 0 ? v[i - 1] : 0.0, vr = i < CHAIN - 1 ? v[i + 1] : 0.0;
        yd[i] = v[i];
        yd[CHAIN + i] = kl * (xl - x[i]) + kr * (xr - x[i]) + 0.3 * (vl - v[i]) + 0.3 * (vr - v[i]);
    }
    return 0;
}

/* correct = 1: the true pattern; 0: couplings to the neighbours left out.  plain: KLU on the
 * whole matrix instead of the static elimination (cfg.static_elim). */
static hw_sim *chain_sim_plain(hw_solver solver, int correct, int plain)
{
    hw_sim_config c = tight(1e-8);
    c.solver = solver;
    c.static_elim = !plain;
    char err[256];
    hw_sim *sim = hw_sim_create(&c, chain_rhs, NULL, err, sizeof err);
    assert_non_null(sim);
    int xo = hw_sim_add_part(sim, "x", CHAIN), vo = hw_sim_add_part(sim, "v", CHAIN);
    assert_int_equal(xo, 0);
    assert_int_equal(vo, CHAIN);
    for (int i = 0; i < CHAIN; i++) {
        int lo = correct && i > 0 ? i - 1 : i, hi = correct && i < CHAIN - 1 ? i + 1 : i;
        assert_int_equal(hw_sim_depends(sim, xo + i, 1, vo + i, 1), 0);
        assert_int_equal(hw_sim_depends(sim, vo + i, 1, xo + lo, hi - lo + 1), 0);
        assert_int_equal(hw_sim_depends(sim, vo + i, 1, vo + lo, hi - lo + 1), 0);
    }
    double y0[2 * CHAIN];
    for (int i = 0; i < CHAIN; i++) {
        y0[i] = 0.1 * sin(1.0 + i);
        y0[CHAIN + i] = 0.0;
    }
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    return sim;
}

static hw_sim *chain_sim(hw_solver solver, int correct)
{
    return chain_sim_plain(solver, correct, 0);
}

static void test_klu_and_dense_agree(void **state)
{
    (void)state;
    hw_sim *sk = chain_sim(HW_SOLVER_KLU, 1), *sd = chain_sim(HW_SOLVER_DENSE, 1);
    assert_int_equal(hw_sim_run(sk, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sd, 5.0), HW_SIM_REACHED_END);
    const double *yk = hw_sim_state(sk), *yd = hw_sim_state(sd);
    double diff = 0.0;
    for (int i = 0; i < 2 * CHAIN; i++)
        diff = fmax(diff, fabs(yk[i] - yd[i]));
    hw_sim_stats a, b;
    hw_sim_get_stats(sk, &a);
    hw_sim_get_stats(sd, &b);
    print_message("chain: KLU steps %ld nli %ld jac %ld colours %d; dense steps %ld nli %ld jac %ld; "
                  "max |diff| %.3g\n", a.steps, a.lin_solves, a.jac_evals, a.jac_colors, b.steps, b.lin_solves,
                  b.jac_evals, diff);
    /* Both runs keep their local errors below rtol·|y| + atol ≈ 1e-9 per step; the Jacobian only
     * steers Newton, so the two solutions differ by at most the sum of their global errors.  1e-6
     * (1 % of the 0.1 m amplitude would be 1e-3) allows ~100 steps' accumulation. */
    assert_true(diff < 1e-6);
    /* the coloured Jacobian costs one RHS call per colour: a tridiagonal-block chain needs a handful
     * of colours, not 2·CHAIN */
    assert_true(a.jac_colors >= 3 && a.jac_colors <= 10);
    assert_int_equal(a.rhs_evals_jac, a.jac_evals * a.jac_colors);
    assert_true(b.rhs_evals_jac == b.jac_evals * 2 * CHAIN);
    /* An equally good Jacobian gives Newton the same work: iterations per step within 25 %. */
    double ik = (double)a.lin_solves / (double)a.steps, id = (double)b.lin_solves / (double)b.steps;
    assert_true(fabs(ik / id - 1.0) < 0.25);
    /* The declared pattern is complete: no entry outside it. */
    assert_int_equal(hw_sim_check_pattern(sk, 0.0, hw_sim_state(sk), 1e-6, NULL, NULL), 0);
    hw_sim_destroy(&sk);
    hw_sim_destroy(&sd);
}

/* The driver's own serial vector kernels (core/sim_cvode.c, installed in every vector CVODE uses)
 * against SUNDIALS' library kernels, bit for bit: every case of N_VLinearSum / N_VScale, with z
 * aliased, on lengths that are and are not multiples of a SIMD width.  Any kernel that rounds
 * differently (e.g. a·x + a·y for a·(x + y), or a reassociated sum) makes it return
 * HW_ERR_NUMERIC, so the test fails; exactness of the walk rests on this. */
static void test_vector_ops_match_library(void **state)
{
    (void)state;
    char err[256] = "";
    const int lengths[] = {1, 2, 3, 7, 50, 257};
    for (size_t k = 0; k < sizeof lengths / sizeof lengths[0]; k++) {
        int st = hw_sim_check_vector_ops(lengths[k], 12345u + (unsigned)k, err, sizeof err);
        if (st != 0)
            fail_msg("n = %d: %s", lengths[k], err);
    }
    /* bad input: a clear message, a nonzero status */
    err[0] = '\0';
    assert_int_equal(hw_sim_check_vector_ops(0, 1u, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 0"));
}

/* The KLU path's static elimination (core/sim_cvode.c) against dense LU residuals on random
 * patterns (hw_sim_check_elimination: backward error < 1e-8, a tiny pivot refused), and on the
 * chain against plain KLU and the dense solver: the same Newton systems solved in another pivot
 * order, so the runs agree to their integration error, not bit for bit. */
static void test_static_elimination(void **state)
{
    (void)state;
    char err[256] = "";
    const int sizes[] = {2, 3, 9, 48, 128};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int st = hw_sim_check_elimination(sizes[k], 777u + (unsigned)k, err, sizeof err);
        if (st != 0)
            fail_msg("n = %d: %s", sizes[k], err);
    }
    err[0] = '\0';
    assert_int_equal(hw_sim_check_elimination(1, 1u, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 1"));

    hw_sim *se = chain_sim_plain(HW_SOLVER_KLU, 1, 0), *sp = chain_sim_plain(HW_SOLVER_KLU, 1, 1),
           *sd = chain_sim_plain(HW_SOLVER_DENSE, 1, 0);
    assert_int_equal(hw_sim_run(se, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sp, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sd, 5.0), HW_SIM_REACHED_END);
    hw_sim_stats a, b;
    hw_sim_get_stats(se, &a);
    hw_sim_get_stats(sp, &b);
    print_message("chain: static elimination %d + core %d, %ld fallbacks, %ld steps, %ld Newton; plain KLU "
                  "%ld steps, %ld Newton\n", a.lin_peeled, a.lin_core, a.lin_fallbacks, a.steps, a.lin_solves,
                  b.steps, b.lin_solves);
    /* x_i' = v_i and a tridiagonal v block: everything but a 1-variable core eliminates without
     * fill, and with pivots 1 + O(γ) no set-up needs KLU */
    assert_int_equal(a.lin_peeled + a.lin_core, 2 * CHAIN);
    assert_true(a.lin_core >= 1 && a.lin_core <= 2);
    assert_int_equal(a.lin_fallbacks, 0);
    assert_int_equal(b.lin_peeled, 0);
    assert_int_equal(b.lin_core, 0);
    /* same accuracy: as in test_klu_and_dense_agree, both keep local errors ~1e-9 */
    const double *ye = hw_sim_state(se), *yp = hw_sim_state(sp), *yd = hw_sim_state(sd);
    double dp = 0.0, dd = 0.0;
    for (int i = 0; i < 2 * CHAIN; i++) {
        dp = fmax(dp, fabs(ye[i] - yp[i]));
        dd = fmax(dd, fabs(ye[i] - yd[i]));
    }
    assert_true(dp < 1e-6 && dd < 1e-6);
    /* the same Newton matrices: the same Newton work within rounding-level path differences */
    assert_true(labs(a.steps - b.steps) <= b.steps / 20);
    assert_true(labs(a.lin_solves - b.lin_solves) <= b.lin_solves / 10);
    hw_sim_destroy(&se);
    hw_sim_destroy(&sp);
    hw_sim_destroy(&sd);
}

/* The dense path's LU and matrix operations (core/sim_cvode.c's copies of SUNDIALS' algorithms)
 * against the library's, bit for bit (hw_sim_check_dense_ops); a different operation order (e.g.
 * a·(1/p) for a/p in the solve, or a row-wise update) would fail it. */
static void test_dense_ops_match_library(void **state)
{
    (void)state;
    char err[256] = "";
    const int sizes[] = {1, 2, 5, 48, 130};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int st = hw_sim_check_dense_ops(sizes[k], 4242u + (unsigned)k, err, sizeof err);
        if (st != 0)
            fail_msg("%s", err);
    }
    err[0] = '\0';
    assert_int_equal(hw_sim_check_dense_ops(0, 1u, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 0"));
}

static void test_wrong_pattern_is_detectable(void **state)
{
    (void)state;
    hw_sim *sw = chain_sim(HW_SOLVER_KLU, 0), *sk = chain_sim(HW_SOLVER_KLU, 1);
    int row = -1, col = -1;
    /* 2 couplings (x and v) to each neighbour missing: 4·(CHAIN − 1) entries */
    assert_int_equal(hw_sim_check_pattern(sw, 0.0, hw_sim_state(sw), 1e-6, &row, &col), 4 * (CHAIN - 1));
    assert_true(row >= CHAIN && col >= 0);
    /* Running with it still converges (Newton with a poor Jacobian), but needs visibly more Newton
     * iterations per step than with the true pattern. */
    assert_int_equal(hw_sim_run(sw, 5.0), HW_SIM_REACHED_END);
    assert_int_equal(hw_sim_run(sk, 5.0), HW_SIM_REACHED_END);
    hw_sim_stats w, k;
    hw_sim_get_stats(sw, &w);
    hw_sim_get_stats(sk, &k);
    print_message("wrong pattern: steps %ld nli %ld ncf %ld jac %ld; right: steps %ld nli %ld ncf %ld jac %ld\n",
                  w.steps, w.lin_solves, w.conv_fails, w.jac_evals, k.steps, k.lin_solves, k.conv_fails,
                  k.jac_evals);
    assert_true(w.lin_solves + w.conv_fails + w.jac_evals > k.lin_solves + k.conv_fails + k.jac_evals);
    /* ... and since the Jacobian only steers Newton, the answer is still right (same bound as the
     * KLU/dense comparison) */
    double diff = 0.0;
    for (int i = 0; i < 2 * CHAIN; i++)
        diff = fmax(diff, fabs(hw_sim_state(sw)[i] - hw_sim_state(sk)[i]));
    assert_true(diff < 1e-6);
    hw_sim_destroy(&sw);
    hw_sim_destroy(&sk);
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
    hw_sim_config c = tight(1e-9);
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
    assert_int_equal(hw_sim_check_history_search(d.sim, err, sizeof err), 0);
    hw_sim_destroy(&d.sim);
}

/* History with events: pre- and post-event points, interpolation on each side of the jump. */
static void test_history_across_event(void **state)
{
    (void)state;
    ball b = {.e = 0.8, .gsign = 1.0, .dir = -1};
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, ball_roots, ball_bounce, &b) >= 0);
    assert_int_equal(hw_sim_enable_history(sim, 10.0, 0.0), 0);
    double h = 1.0, y0[2] = {h, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    double t1 = sqrt(2.0 * h / G), v1 = G * t1;
    assert_int_equal(hw_sim_run(sim, t1 + 0.1), HW_SIM_REACHED_END);
    assert_int_equal(b.n, 1);
    double y[2];
    /* just before / after the bounce, the velocity is ∓v1 (not a blend of the two) */
    double eps = 1e-6;
    assert_int_equal(hw_sim_history_eval(sim, t1 - eps, y), 0);
    assert_true(fabs(y[1] + v1 - G * eps) < 1e-7);
    assert_int_equal(hw_sim_history_eval(sim, t1 + eps, y), 0);
    assert_true(fabs(y[1] - (b.e * v1 - G * eps)) < 1e-7);
    assert_int_equal(hw_sim_history_eval(sim, t1 + 0.05, y), 0);
    assert_true(fabs(y[0] - (b.e * v1 * 0.05 - 0.5 * G * 0.05 * 0.05)) < 1e-7);
    /* the interval search (guess and walk) picks the bisection's interval at every point, next to
     * it and between points, across the event's uneven steps */
    char err[256];
    assert_int_equal(hw_sim_check_history_search(sim, err, sizeof err), 0);
    hw_sim_destroy(&sim);
}

/* A long history (many more steps than the ring's initial size) grows in the driver loop and still
 * interpolates the right solution everywhere in its window. */
static void test_history_grows(void **state)
{
    (void)state;
    hw_sim_config c = tight(1e-10);
    hw_sim *sim = make(&c, osc_rhs, NULL, 2);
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
        err = fmax(err, fabs(y[0] - osc_exact(t)));
    }
    /* global error at rtol 1e-10 plus the Hermite error h^4/384 |x^(4)| (h ~ 0.01, w^4 = 81): ~1e-9 */
    assert_true(err < 1e-7);
    /* the interval search on a grown (copied, then wrapped) ring: the bisection's interval */
    char msg[256];
    assert_int_equal(hw_sim_check_history_search(sim, msg, sizeof msg), 0);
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
    double yend[2][2 * CHAIN];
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
    g[0] = y[CHAIN]; /* velocity of mass 0: its turning points */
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
    double yend[3][2 * CHAIN];
    xcount cnt[3] = {{0, HW_SIM_UNCHANGED}, {0, HW_SIM_UNCHANGED}, {0, HW_SIM_CONTINUE}};
    for (int k = 0; k < 3; k++) {
        hw_sim_config c = tight(1e-8);
        char err[256];
        hw_sim *sim = hw_sim_create(&c, chain_rhs, NULL, err, sizeof err);
        assert_non_null(sim);
        int xo = hw_sim_add_part(sim, "x", CHAIN), vo = hw_sim_add_part(sim, "v", CHAIN);
        for (int i = 0; i < CHAIN; i++) {
            int lo = i > 0 ? i - 1 : i, hi = i < CHAIN - 1 ? i + 1 : i;
            assert_int_equal(hw_sim_depends(sim, xo + i, 1, vo + i, 1), 0);
            assert_int_equal(hw_sim_depends(sim, vo + i, 1, xo + lo, hi - lo + 1), 0);
            assert_int_equal(hw_sim_depends(sim, vo + i, 1, vo + lo, hi - lo + 1), 0);
        }
        int d0 = 0;
        if (k > 0)
            assert_true(hw_sim_add_events(sim, 1, &d0, x0_roots, x0_handler, &cnt[k]) >= 0);
        double y0[2 * CHAIN];
        for (int i = 0; i < CHAIN; i++) {
            y0[i] = 0.1 * sin(1.0 + i);
            y0[CHAIN + i] = 0.0;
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
    hw_sim_config c = tight(1e-10);
    c.max_steps = 25;
    hw_sim *sim = make(&c, osc_rhs, NULL, 2);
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
    assert_true(hw_sim_add_events(sim, 1, &d0, ball_roots, fatal_handler, NULL) >= 0);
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
    assert_null(hw_sim_create(&c, osc_rhs, NULL, err, sizeof err));
    assert_non_null(strstr(err, "rtol"));
    c = hw_sim_default_config();
    c.max_order = 9;
    assert_null(hw_sim_create(&c, osc_rhs, NULL, err, sizeof err));

    hw_sim *sim = hw_sim_create(NULL, osc_rhs, NULL, err, sizeof err);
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
    hw_sim_config c = tight(1e-8);
    c.profile = 1;
    hw_sim *sim = make(&c, osc_rhs, NULL, 2);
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
    assert_true(fabs(hw_sim_state(sim)[0] - osc_exact(5.0)) < 1e-6);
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
    hw_sim_config c = tight(1e-4);
    c.atol = 1e-4; /* with a much smaller atol on v(0) = 0 the requested first step fails its error test */
    c.max_order = 2;
    c.max_step = 0.01;
    c.init_step = 1e-4;
    hw_sim *sim = make(&c, osc_rhs, NULL, 2);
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
    hw_sim_config c5 = tight(1e-4);
    c5.atol = 1e-4;
    hw_sim *s5 = make(&c5, osc_rhs, NULL, 2);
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
        cmocka_unit_test(test_klu_and_dense_agree),
        cmocka_unit_test(test_vector_ops_match_library),
        cmocka_unit_test(test_static_elimination),
        cmocka_unit_test(test_dense_ops_match_library),
        cmocka_unit_test(test_wrong_pattern_is_detectable),
        cmocka_unit_test(test_history_delay_equation),
        cmocka_unit_test(test_history_across_event),
        cmocka_unit_test(test_history_grows),
        cmocka_unit_test(test_sampling_does_not_disturb),
        cmocka_unit_test(test_max_steps_fails_cleanly),
        cmocka_unit_test(test_nan_and_fatal_fail_cleanly),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_profile_and_restart),
        cmocka_unit_test(test_config_options_honoured),
        cmocka_unit_test(test_all_finite_bits),
    };
    return cmocka_run_group_tests_name("sim", tests, NULL, NULL);
}
