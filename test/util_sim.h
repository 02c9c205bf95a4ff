/* hillwalk — small ODE systems with known answers shared by the integrator's test programs
 * (test/test_sim*.c), and their set-up.  Like test/util.h: linked into every test binary, no
 * cmocka, every helper returns a status or NULL and the test asserts on it. */
#ifndef HW_TEST_UTIL_SIM_H
#define HW_TEST_UTIL_SIM_H

#include "core/sim.h"

#define HWT_G 9.81 /* m/s², gravity of the ball */

/* hw_sim_create(cfg, rhs, user) with one part "y" of n components; NULL (message on stderr) if
 * either fails. */
hw_sim *hwt_sim_new(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, int n);
/* The default configuration with rtol = tol and atol = tol/100. */
hw_sim_config hwt_sim_tight(double tol);
/* 24 pseudo-random bits from the linear congruential generator with state *s. */
unsigned hwt_lcg(unsigned *s);

/* Damped oscillator x'' + 2ζω x' + ω² x = 0, y = (x, x'); x(0) = 1, x'(0) = 0 has the solution
 * hwt_osc_exact(t). */
#define HWT_OSC_Z 0.1
#define HWT_OSC_W 3.0
int hwt_osc_rhs(double t, const double *y, double *yd, void *u);
double hwt_osc_exact(double t);

/* A ball y = (height, velocity) under gravity ±HWT_G, bouncing on the ground (root g = y[0]). */
typedef struct hwt_ball {
    double e;      /* restitution */
    double gsign;  /* +1: gravity down */
    int dir;       /* event direction */
    double t[32];  /* bounce times (the first 32) */
    int n;         /* bounces */
    int stop_at;   /* stop after this many events (0: never) */
    int wrong_dir; /* bounces reported with fired != −1: only falling crossings are real bounces */
} hwt_ball;
int hwt_ball_rhs(double t, const double *y, double *yd, void *u);     /* u: hwt_ball */
int hwt_ball_roots(double t, const double *y, double *g, void *u);    /* g = y[0]; u unused */
int hwt_ball_bounce(double t, double *y, const int *fired, void *u);  /* v → −e·v; u: hwt_ball */

/* A chain of HWT_CHAIN masses (1 kg) between two walls, springs alternating 1 and 400 N/m (stiff),
 * dampers 0.3 N·s/m on the relative velocity; y = (x[HWT_CHAIN], v[HWT_CHAIN]). */
#define HWT_CHAIN 30
int hwt_chain_rhs(double t, const double *y, double *yd, void *u);
/* The chain at rtol 1e-8 with parts "x" and "v", started at t = 0 from x_i = 0.1·sin(1 + i),
 * v = 0.  correct = 1: the true Jacobian pattern; 0: the couplings to the neighbours left out.
 * plain: KLU on the whole matrix instead of the static elimination (cfg.static_elim).  NULL
 * (message on stderr) if a set-up call fails. */
hw_sim *hwt_chain_sim(hw_solver solver, int correct, int plain);

#endif
