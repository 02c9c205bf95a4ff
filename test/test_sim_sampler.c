/* The integrator's periodic sampler (hw_sim_set_sampler): a zero-order-hold digital controller
 * u_k = −c·x(t_k) on ẋ = u.  Between samples ẋ is constant, so x(t_{k+1}) = (1 − c·dt)·x(t_k) exactly:
 * the integrated samples must follow that geometric sequence (a sampler at guessed or interpolated
 * times would not), the sampler must be called at exactly t0 + k·dt (bit for bit), an unchanged
 * command must not restart the integrator, and it must coexist with a root event (a bouncing ball
 * whose gravity is switched by a sampler). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "core/sim.h"
#include "test/util_sim.h"

typedef struct zoh {
    double u, c, dt, t0;
    double tk[2048], xk[2048];
    int n, bad_time;
    int hold; /* return UNCHANGED on every other sample, keeping u */
} zoh;

static int zoh_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    (void)y;
    yd[0] = ((const zoh *)user)->u;
    return 0;
}

static int zoh_sample(double t, double *y, void *user)
{
    zoh *z = user;
    if (z->n < 2048) {
        z->tk[z->n] = t;
        z->xk[z->n] = y[0];
    }
    z->n++;
    if (t != z->t0 + (double)z->n * z->dt)
        z->bad_time++;
    if (z->hold && (z->n & 1))
        return HW_SIM_UNCHANGED;
    z->u = -z->c * y[0];
    return HW_SIM_CONTINUE;
}

static void test_zoh_exact(void **state)
{
    (void)state;
    hw_sim_config cfg = hwt_sim_tight(1e-10);
    for (int hold = 0; hold < 2; hold++) {
        zoh z = {.c = 20.0, .dt = 0.01, .t0 = 0.25, .hold = hold};
        hw_sim *sim = hwt_sim_new(&cfg, zoh_rhs, &z, 1);
        assert_non_null(sim);
        assert_int_equal(hw_sim_set_sampler(sim, z.dt, zoh_sample, &z), 0);
        const double x0 = 1.0;
        z.u = -z.c * x0; /* the module's own sample at t0 */
        assert_int_equal(hw_sim_start(sim, z.t0, &x0), 0);
        assert_int_equal(hw_sim_run(sim, z.t0 + 1.0), HW_SIM_REACHED_END);
        assert_int_equal(z.bad_time, 0);
        assert_true(z.n >= 99 && z.n <= 100); /* t0 + 100·dt may round past t_end */
        double x = x0, u = -z.c * x0, maxerr = 0;
        for (int k = 0; k < z.n; k++) {
            x += z.dt * u; /* exact between samples */
            maxerr = fmax(maxerr, fabs(z.xk[k] - x));
            if (!(hold && ((k + 1) & 1)))
                u = -z.c * x;
        }
        assert_true(maxerr < 1e-12);
        hw_sim_stats st;
        hw_sim_get_stats(sim, &st);
        assert_int_equal(st.samples, z.n);
        /* a held command does not restart the integrator */
        assert_int_equal(st.reinits, hold ? z.n / 2 : z.n);
        hw_sim_destroy(&sim);
    }
}

/* A bouncing ball with a 10 ms sampler that restarts the integrator every 50 samples: the bounces
 * (root events) are still found where the analytic flight puts them, and the samples keep their
 * exact times. */
typedef struct flip {
    hwt_ball b;
    int n, bad_time;
} flip;

static int flip_rhs(double t, const double *y, double *yd, void *u) { return hwt_ball_rhs(t, y, yd, &((flip *)u)->b); }
static int flip_bounce(double t, double *y, const int *fired, void *u)
{
    return hwt_ball_bounce(t, y, fired, &((flip *)u)->b);
}
static int flip_sample(double t, double *y, void *user)
{
    (void)y;
    flip *f = user;
    f->n++;
    if (t != 0.01 * f->n)
        f->bad_time++;
    if (f->n % 50)
        return HW_SIM_UNCHANGED;
    return HW_SIM_CONTINUE; /* a restart without any change: the ball's flight is unchanged */
}

static void test_with_roots(void **state)
{
    (void)state;
    hw_sim_config cfg = hwt_sim_tight(1e-9);
    flip f = {.b = {.e = 0.8, .gsign = 1.0, .dir = -1}};
    hw_sim *sim = hwt_sim_new(&cfg, flip_rhs, &f, 2);
    assert_non_null(sim);
    int dir = -1;
    assert_true(hw_sim_add_events(sim, 1, &dir, hwt_ball_roots, flip_bounce, &f) >= 0);
    assert_int_equal(hw_sim_set_sampler(sim, 0.01, flip_sample, &f), 0);
    const double y0[2] = {1.0, 0.0};
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_REACHED_END);
    assert_int_equal(f.bad_time, 0);
    /* first bounce at sqrt(2/g), the next after 2·e·v/g */
    const double t1 = sqrt(2.0 / HWT_G), t2 = t1 + 2.0 * 0.8 * HWT_G * t1 / HWT_G;
    assert_true(f.b.n >= 2);
    assert_true(fabs(f.b.t[0] - t1) < 1e-6 && fabs(f.b.t[1] - t2) < 1e-5);
    assert_int_equal(hw_sim_set_sampler(sim, 0.0, flip_sample, &f), HW_ERR_INVALID);
    hw_sim_destroy(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zoh_exact),
        cmocka_unit_test(test_with_roots),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
