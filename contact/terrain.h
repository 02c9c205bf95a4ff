/* hillwalk — uneven ground: the profile y = ground_y + h(x) under the contact points.
 *
 * h(x) is the sum of up to three features, each off while its size is 0 (then it adds exactly 0.0,
 * so a 0 m step or a 0° slope is the level ground bit for bit):
 *   step    a rise of `height` m (negative: a step down) centred at `x`, rounded over `width` m by
 *           the quintic smootherstep S(u) = 6u⁵ − 15u⁴ + 10u³ (C², u = (x − x_s)/w + ½ in [0, 1]):
 *           h = H·S(u).  The steepest part of the edge has slope 1.875·H/w.
 *   slope   level before `x`, rising at `angle_deg` after it (negative: downhill), the kink blended
 *           over `blend` m by the integral of S (C³): h = tan α · b·P(u), P(u) = u⁶ − 3u⁵ + 2.5u⁴ on
 *           [0, 1], = u − ½ beyond (so h = tan α·(x − x_s) past the blend).
 *   random  from `x` over `length` m: a uniform cubic B-spline (C²) with knots `correlation` m apart
 *           and independent Gaussian coefficients of standard deviation σ/√(151/315), so that its
 *           RMS height is `roughness` σ (151/315 = ∫₀¹ Σ_k B_k(u)² du, the mean variance of the
 *           spline); faded in over the first and out over the last correlation length by S.  The
 *           k-th coefficient is a pure function of (seed, k) (a counter-based generator: splitmix64
 *           of seed and k, then Box–Muller), so the profile is the same for a seed wherever and in
 *           whatever order it is evaluated, and needs no table.
 *
 * Why smooth and not sharp: a penalty contact on a profile with a kink has a force that jumps in
 * the point's position (the normal turns at once), which the integrator can step over only with
 * an event at every crossing of the kink by every point; a vertical riser has no defined normal.
 * With C² features the force is as smooth in the state as on level ground (the law's own switches
 * are root-found as before), so the error control resolves the edge by itself; the step's width is
 * its physical rounding (default 1 cm), not a numerical device.
 *
 * Model file: `terrain:` in the `ground:` shorthand or the `contact:` section (terrain.c reads it):
 *   terrain:
 *     step:   {x: 5.0, height: 0.05, width: 0.01}
 *     slope:  {x: 5.0, angle_deg: 5, blend: 0.2}
 *     random: {x: 5.0, length: 50, roughness: 0.01, correlation: 0.2, seed: 1}
 * Parameter paths (model/walker_params.c): ground.terrain.<feature>.<key>, e.g.
 * ground.terrain.step.height.  Defaults: x 5 m (about four strides from the start), step width
 * 0.01 m, slope blend 0.2 m, random length 50 m, correlation 0.2 m, seed 1; every size 0. */
#ifndef HW_CONTACT_TERRAIN_H
#define HW_CONTACT_TERRAIN_H

#include <stddef.h>

#include "core/doc.h"

#define HW_TERRAIN_MAX_ANGLE_DEG 45.0
#define HW_TERRAIN_MAX_SEED 4294967295.0 /* 2^32 − 1: seeds are integers 0..this */

typedef struct hw_terrain {
    double step_x, step_h, step_w;      /* m */
    double slope_x, slope_deg, slope_b; /* m, degrees, m */
    double slope_tan;                   /* derived: tan(slope_deg) (hw_terrain_finalize) */
    double rnd_x, rnd_len, rnd_sigma, rnd_ell; /* m */
    double rnd_seed;                    /* integer 0..HW_TERRAIN_MAX_SEED */
    double rnd_scale;                   /* derived: σ/√(151/315) */
} hw_terrain;

/* Level ground (every feature off, the defaults above). */
void hw_terrain_init(hw_terrain *t);
/* Derived constants from the values as written. */
void hw_terrain_finalize(hw_terrain *t);
/* 1 if some feature is on (a size ≠ 0). */
int hw_terrain_active(const hw_terrain *t);
/* Height h(x) above ground_y (m) and its slope dh/dx into *dh (may be NULL).  Exactly 0.0 (and
 * slope 0.0) for level ground. */
double hw_terrain_height(const hw_terrain *t, double x, double *dh);
/* The k-th standard-normal coefficient of the random profile for a seed (pure). */
double hw_terrain_normal(double seed, long k);

/* Set <feature>.<key> (e.g. "step.height") to v, checked as the model file is.  0,
 * HW_ERR_NOTFOUND (no such key; err untouched) or HW_ERR_INVALID with "path: expected ..." in err
 * (path = prefix + key as given). */
int hw_terrain_set(hw_terrain *t, const char *key, double v, const char *path, char *err, size_t n);
/* The settable keys, NULL-terminated ("step.x", ...): for the nearest-path hints. */
extern const char *const hw_terrain_keys[];
/* Read a `terrain:` map (schema above) into t (t initialised first).  Errors "file:line: ...". */
int hw_terrain_from_node(hw_terrain *t, const hw_node *node, char *err, size_t n);

#endif
