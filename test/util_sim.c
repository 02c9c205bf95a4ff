/* hillwalk test helpers for the integrator: the small systems of test/util_sim.h. */
#include <math.h>
#include <stdio.h>

#include "test/util_sim.h"

hw_sim *hwt_sim_new(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n)
{
    char err[256] = "";
    hw_sim *sim = hw_sim_create(cfg, rhs, user, err, sizeof err);
    if (sim == NULL) {
        fprintf(stderr, "hw_sim_create: %s\n", err);
        return NULL;
    }
    if (hw_sim_add_part(sim, "y", n) != 0) {
        fprintf(stderr, "hw_sim_add_part(\"y\", %d) failed\n", n);
        hw_sim_destroy(&sim);
    }
    return sim;
}

hw_sim_config hwt_sim_tight(double tol)
{
    hw_sim_config c = hw_sim_default_config();
    c.rtol = tol;
    c.atol = tol * 1e-2;
    return c;
}

unsigned hwt_lcg(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (*s >> 8) & 0xffffffu;
}

int hwt_osc_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    yd[0] = y[1];
    yd[1] = -2.0 * HWT_OSC_Z * HWT_OSC_W * y[1] - HWT_OSC_W * HWT_OSC_W * y[0];
    return 0;
}

double hwt_osc_exact(double t)
{
    double wd = HWT_OSC_W * sqrt(1.0 - HWT_OSC_Z * HWT_OSC_Z);
    return exp(-HWT_OSC_Z * HWT_OSC_W * t) * (cos(wd * t) + HWT_OSC_Z * HWT_OSC_W / wd * sin(wd * t));
}

int hwt_ball_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    const hwt_ball *b = u;
    yd[0] = y[1];
    yd[1] = -HWT_G * b->gsign;
    return 0;
}

int hwt_ball_roots(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = y[0];
    return 0;
}

int hwt_ball_bounce(double t, double *y, const int *fired, void *u)
{
    hwt_ball *b = u;
    if (b->n < 32)
        b->t[b->n] = t;
    b->n++;
    if (fired[0] != -1)
        b->wrong_dir++;
    y[1] = -b->e * y[1];
    return b->stop_at && b->n >= b->stop_at ? HW_SIM_STOP : HW_SIM_CONTINUE;
}

int hwt_chain_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    const double *x = y, *v = y + HWT_CHAIN;
    for (int i = 0; i < HWT_CHAIN; i++) {
        double kl = (i % 2) ? 400.0 : 1.0, kr = (i % 2) ? 1.0 : 400.0;
        double xl = i > 0 ? x[i - 1] : 0.0, xr = i < HWT_CHAIN - 1 ? x[i + 1] : 0.0;
        double vl = i > 0 ? v[i - 1] : 0.0, vr = i < HWT_CHAIN - 1 ? v[i + 1] : 0.0;
        yd[i] = v[i];
        yd[HWT_CHAIN + i] = kl * (xl - x[i]) + kr * (xr - x[i]) + 0.3 * (vl - v[i]) + 0.3 * (vr - v[i]);
    }
    return 0;
}

hw_sim *hwt_chain_sim(hw_solver solver, int correct, int plain)
{
    hw_sim_config c = hwt_sim_tight(1e-8);
    c.solver = solver;
    c.static_elim = !plain;
    char err[256] = "";
    hw_sim *sim = hw_sim_create(&c, hwt_chain_rhs, NULL, err, sizeof err);
    if (sim == NULL) {
        fprintf(stderr, "hw_sim_create: %s\n", err);
        return NULL;
    }
    int xo = hw_sim_add_part(sim, "x", HWT_CHAIN), vo = hw_sim_add_part(sim, "v", HWT_CHAIN);
    int bad = xo != 0 || vo != HWT_CHAIN;
    for (int i = 0; i < HWT_CHAIN && !bad; i++) {
        int lo = correct && i > 0 ? i - 1 : i, hi = correct && i < HWT_CHAIN - 1 ? i + 1 : i;
        bad = hw_sim_depends(sim, xo + i, 1, vo + i, 1) != 0 ||
              hw_sim_depends(sim, vo + i, 1, xo + lo, hi - lo + 1) != 0 ||
              hw_sim_depends(sim, vo + i, 1, vo + lo, hi - lo + 1) != 0;
    }
    double y0[2 * HWT_CHAIN];
    for (int i = 0; i < HWT_CHAIN; i++) {
        y0[i] = 0.1 * sin(1.0 + i);
        y0[HWT_CHAIN + i] = 0.0;
    }
    if (bad || hw_sim_start(sim, 0.0, y0) != 0) {
        fprintf(stderr, "hwt_chain_sim: set-up failed: %s\n", hw_sim_message(sim));
        hw_sim_destroy(&sim);
    }
    return sim;
}
