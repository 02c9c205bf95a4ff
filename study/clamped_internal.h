/* hillwalk — internals shared by study/clamped.c (evaluation) and study/clamped_fit.c (fitting). */
#ifndef HW_STUDY_CLAMPED_INTERNAL_H
#define HW_STUDY_CLAMPED_INTERNAL_H

#include "study/clamped.h"

/* A unit's length components over the cycle (samples 0..99): comp[j] = R_j·θ_j for the three joints,
 * comp[3] = −x_A (junction units), lam = Σ comp (the generalised length λ of sec.h). */
typedef struct hw_clamped_geom {
    double comp[4][HW_CLAMPED_M];
    double lam[HW_CLAMPED_M];
} hw_clamped_geom;

/* t mod 100 in [0, 100). */
double hw_clamped_wrap(double t);
/* Length components of unit u with scaled arms arm[] over the cycle of `in`; x_ach (≥ 100 samples,
 * m) is read only for a junction unit. */
void hw_clamped_geom_build(const hw_clamped_unit *u, const double arm[HW_CLAMPED_NJ],
                           const hw_clamped_input *in, const double *x_ach, hw_clamped_geom *g);
/* SEC with stiffness k engaged at t0 (%), sampling interval dt (s). */
void hw_clamped_sec_eval(const hw_clamped_geom *g, double k, double t0, double dt,
                         const double arm[HW_CLAMPED_NJ], int junction, hw_clamped_unit_out *o);
/* One-sided rotary spring (hip ligament) engaging at clinical angle `angle` (rad). */
void hw_clamped_ligament_eval(const hw_clamped_geom *g, double k, double angle, double dt,
                              const double arm[HW_CLAMPED_NJ], hw_clamped_unit_out *o);
/* SEA producing force F[0..100) (N or N·m) through a series spring k. */
void hw_clamped_sea_eval(const hw_clamped_geom *g, const double *F, double k, double dt,
                         const double arm[HW_CLAMPED_NJ], int junction, hw_clamped_unit_out *o);
/* Step 1: Achilles force (plantarflexor part of the moment / r_A), length and energy (101 points). */
void hw_clamped_achilles(const hw_clamped_input *in, const hw_clamped_params *p, double *F,
                         double *x, double *E);
/* Hip moment minus the hip moments of enabled non-SEA units (skip_sea) already in r. */
void hw_clamped_hip_residual(const hw_clamped_model *m, const hw_clamped_input *in,
                             const hw_clamped_result *r, int skip_sea, double *R);

/* The SEC steps' inner problem (study/clamped_lsq.c): min over lo ≤ x ≤ hi of
 * Σ_i (b_i − (A x)_i)² + w Σ_i ((C x)_i − d_i)₊²; A and C column-major m×n (C may be NULL). */
#define HW_CLAMPED_LSQ_MAX HW_CLAMPED_MAX_UNITS
typedef struct hw_clamped_lsq {
    int n, m;
    const double *A, *b;
    const double *C, *d;
    double w;
    const double *lo, *hi;
} hw_clamped_lsq;
/* Global minimiser (the problem is convex): x holds the start on entry (clipped to the box) and the
 * minimiser on return; returns the objective there.  Never allocates. */
double hw_clamped_lsq_solve(const hw_clamped_lsq *p, double *x);

#endif
