/* The integrator's step and Newton settings (hw_sim_config event_step, nl_coef, nl_iters, eta_cf,
 * eta_fixed) reach CVODE and do what they say; see test_step_and_newton_settings. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/sim.h"
#include "test/util_sim.h"

static hw_sim *make(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n)
{
    hw_sim *sim = hwt_sim_new(cfg, rhs, user, n);
    assert_non_null(sim);
    return sim;
}

/* The step and Newton settings reach CVODE: event_step sets the first step after a
 * re-initialisation to that multiple of the step before it (two small multiples, whose first
 * steps pass the error test, give first steps in their ratio, the walk up to the first bounce
 * being the same); on a nonlinear stiff problem (Van
 * der Pol, mu = 100) one Newton iteration per attempt (nl_iters = 1) fails to converge more often
 * than CVODE's three (and takes fewer steps when each failure halves the step, eta_cf = 0.5,
 * instead of quartering it), a step that may grow only by 3x at once (eta_fixed = 3) takes more
 * steps than CVODE's 1.5x, and a looser (tighter) convergence coefficient nl_coef takes fewer
 * (more) Newton iterations; out-of-range values are refused. */
static int vdp_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    yd[0] = y[1];
    yd[1] = 100.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
    return 0;
}

typedef struct first_steps {
    const hwt_ball *b;
    int seen;      /* bounces seen so far */
    double t_ev;   /* time of the last bounce */
    double h1;     /* first step after the first bounce */
} first_steps;

static int on_step_after_bounce(double t, const double *y, void *u)
{
    (void)y;
    first_steps *f = u;
    if (f->b->n > f->seen) {
        f->seen = f->b->n;
        f->t_ev = t;
    } else if (f->seen == 1 && f->h1 == 0.0) {
        f->h1 = t - f->t_ev;
    }
    return 0;
}

static double first_step_after_bounce(double event_step)
{
    hw_sim_config c = hwt_sim_tight(1e-8);
    c.event_step = event_step;
    hwt_ball b = {.e = 0.8, .gsign = 1.0, .dir = -1, .stop_at = 0};
    first_steps f = {.b = &b};
    hw_sim *sim = make(&c, hwt_ball_rhs, &b, 2);
    assert_true(hw_sim_add_events(sim, 1, &b.dir, hwt_ball_roots, hwt_ball_bounce, &b) >= 0);
    assert_int_equal(hw_sim_set_step_callback(sim, on_step_after_bounce, &f), 0);
    double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 1.5), HW_SIM_REACHED_END);
    assert_true(b.n >= 2);
    hw_sim_destroy(&sim);
    return f.h1;
}

static void vdp_stats(const hw_sim_config *c, hw_sim_stats *st)
{
    hw_sim *sim = make(c, vdp_rhs, NULL, 2);
    double y0[2] = {2.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    int r = hw_sim_run(sim, 50.0);
    if (r != HW_SIM_REACHED_END)
        print_message("van der Pol: %s\n", hw_sim_message(sim));
    assert_int_equal(r, HW_SIM_REACHED_END);
    hw_sim_get_stats(sim, st);
    hw_sim_destroy(&sim);
}

static void test_step_and_newton_settings(void **state)
{
    (void)state;
    double h0 = first_step_after_bounce(0.0), h1 = first_step_after_bounce(1e-6),
           h2 = first_step_after_bounce(2e-6);
    print_message("first step after the first bounce: %.3g (CVODE), %.3g (1e-6), %.3g (2e-6)\n", h0, h1, h2);
    assert_true(h1 > 0.0 && fabs(h2 / h1 - 2.0) < 1e-6);
    assert_true(fabs(h1 - h0) > 1e-3 * h0);

    hw_sim_config c = hwt_sim_tight(1e-6);
    hw_sim_stats s0, s1, scf, s10, sloose, stight;
    vdp_stats(&c, &s0);
    c.nl_iters = 1;
    vdp_stats(&c, &s1);
    c.eta_cf = 0.5;
    vdp_stats(&c, &scf);
    c.nl_iters = 0;
    c.eta_cf = 0.0;
    c.eta_fixed = 3.0;
    vdp_stats(&c, &s10);
    c.eta_fixed = 0.0;
    c.nl_coef = 1.0;
    vdp_stats(&c, &sloose);
    c.nl_coef = 1e-3;
    vdp_stats(&c, &stight);
    print_message("van der Pol: %ld steps, %ld convergence failures, %ld Newton iterations; nl_iters 1: %ld "
                  "failures, %ld steps (eta_cf 0.5: %ld); eta_fixed 3: %ld steps; nl_coef 1 and 1e-3: %ld and %ld "
                  "iterations\n", s0.steps, s0.conv_fails, s0.lin_solves, s1.conv_fails, s1.steps, scf.steps,
                  s10.steps, sloose.lin_solves, stight.lin_solves);
    assert_true(s1.conv_fails > s0.conv_fails);
    assert_true(scf.steps < s1.steps); /* a milder cut after each failure */
    assert_true(s10.steps > 1.3 * (double)s0.steps);
    assert_true(sloose.lin_solves < s0.lin_solves && s0.lin_solves < stight.lin_solves);

    char err[256];
    const hw_sim_config d = hw_sim_default_config();
    hw_sim_config b = d;
    b.event_step = -1.0;
    assert_null(hw_sim_create(&b, vdp_rhs, NULL, err, sizeof err));
    assert_non_null(strstr(err, "event_step"));
    b = d;
    b.eta_cf = 1.0;
    assert_null(hw_sim_create(&b, vdp_rhs, NULL, err, sizeof err));
    b = d;
    b.eta_fixed = 0.5;
    assert_null(hw_sim_create(&b, vdp_rhs, NULL, err, sizeof err));
    b = d;
    b.nl_iters = -1;
    assert_null(hw_sim_create(&b, vdp_rhs, NULL, err, sizeof err));
    b = d;
    b.nl_coef = 2.0;
    assert_null(hw_sim_create(&b, vdp_rhs, NULL, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_and_newton_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
