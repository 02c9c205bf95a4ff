/* hillwalk — uneven ground profiles (contact/terrain.h). */
#include "contact/terrain.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "core/hw.h"

#define DEG (3.14159265358979323846 / 180.0)
#define BSPLINE_VAR (151.0 / 315.0)

const char *const hw_terrain_keys[] = {"step.x",        "step.height",      "step.width",
                                       "slope.x",       "slope.angle_deg",  "slope.blend",
                                       "random.x",      "random.length",    "random.roughness",
                                       "random.correlation", "random.seed", NULL};

void hw_terrain_init(hw_terrain *t)
{
    memset(t, 0, sizeof *t);
    t->step_x = t->slope_x = t->rnd_x = 5.0;
    t->step_w = 0.01;
    t->slope_b = 0.2;
    t->rnd_len = 50.0;
    t->rnd_ell = 0.2;
    t->rnd_seed = 1.0;
    hw_terrain_finalize(t);
}

void hw_terrain_finalize(hw_terrain *t)
{
    t->slope_tan = tan(t->slope_deg * DEG);
    t->rnd_scale = t->rnd_sigma / sqrt(BSPLINE_VAR);
}

int hw_terrain_active(const hw_terrain *t)
{
    return t->step_h != 0.0 || t->slope_deg != 0.0 || t->rnd_sigma != 0.0;
}

/* Quintic smootherstep on [0, 1] (0 below, 1 above) and its derivative. */
static double smooth(double u, double *ds)
{
    if (u <= 0.0 || u >= 1.0) {
        *ds = 0.0;
        return u <= 0.0 ? 0.0 : 1.0;
    }
    *ds = 30.0 * u * u * (u - 1.0) * (u - 1.0);
    return u * u * u * (u * (6.0 * u - 15.0) + 10.0);
}

static uint64_t splitmix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double hw_terrain_normal(double seed, long k)
{
    uint64_t base = splitmix64((uint64_t)seed) ^ ((uint64_t)k * 0xd1342543de82ef95ULL);
    uint64_t a = splitmix64(base), b = splitmix64(base ^ 0xa0761d6478bd642fULL);
    double u1 = ((double)(a >> 11) + 1.0) * 0x1.0p-53; /* (0, 1] */
    double u2 = (double)(b >> 11) * 0x1.0p-53;         /* [0, 1) */
    return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

/* The random feature: B-spline value and slope at x (0 outside [x0, x0 + length]). */
static double random_height(const hw_terrain *t, double x, double *dh)
{
    *dh = 0.0;
    const double s = (x - t->rnd_x) / t->rnd_ell; /* knot coordinate */
    const double span = t->rnd_len / t->rnd_ell;
    if (!(s > 0.0 && s < span))
        return 0.0;
    const double fl = floor(s);
    const long i = (long)fl;
    const double u = s - fl, v = 1.0 - u;
    const double b[4] = {v * v * v / 6.0, (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
                         (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0, u * u * u / 6.0};
    const double db[4] = {-0.5 * v * v, 1.5 * u * u - 2.0 * u, -1.5 * u * u + u + 0.5, 0.5 * u * u};
    double y = 0.0, dy = 0.0;
    for (int k = 0; k < 4; k++) {
        double c = hw_terrain_normal(t->rnd_seed, i + k);
        y += b[k] * c;
        dy += db[k] * c;
    }
    /* fade in over the first knot interval and out over the last */
    double d1, d2;
    double f1 = smooth(s, &d1), f2 = smooth(span - s, &d2);
    double f = f1 * f2, df = d1 * f2 - f1 * d2; /* per knot */
    *dh = t->rnd_scale * (df * y + f * dy) / t->rnd_ell;
    return t->rnd_scale * f * y;
}

double hw_terrain_height(const hw_terrain *t, double x, double *dh)
{
    double h = 0.0, d = 0.0, ds;
    if (t->step_h != 0.0) {
        double s = smooth((x - t->step_x) / t->step_w + 0.5, &ds);
        h += t->step_h * s;
        d += t->step_h * ds / t->step_w;
    }
    if (t->slope_deg != 0.0) {
        const double b = t->slope_b, u = (x - t->slope_x) / b + 0.5;
        double r;
        if (u <= 0.0) {
            r = 0.0;
            ds = 0.0;
        } else if (u >= 1.0) {
            r = x - t->slope_x;
            ds = 1.0;
        } else {
            r = b * u * u * u * u * (u * (u - 3.0) + 2.5);
            double dd;
            ds = smooth(u, &dd); /* dr/dx = S(u) */
        }
        h += t->slope_tan * r;
        d += t->slope_tan * ds;
    }
    if (t->rnd_sigma != 0.0) {
        double dr;
        h += random_height(t, x, &dr);
        d += dr;
    }
    if (dh)
        *dh = d;
    return h;
}

/* ---- parameters ------------------------------------------------------------------------------ */

int hw_terrain_set(hw_terrain *t, const char *key, double v, const char *path, char *err, size_t n)
{
    const char *what = NULL;
    int ok = isfinite(v);
    double *dst = NULL;
    if (strcmp(key, "step.x") == 0 || strcmp(key, "slope.x") == 0 || strcmp(key, "random.x") == 0) {
        dst = key[1] == 't' ? &t->step_x : key[1] == 'l' ? &t->slope_x : &t->rnd_x;
        what = "a finite position, m";
    } else if (strcmp(key, "step.height") == 0) {
        dst = &t->step_h;
        ok = ok && fabs(v) <= 1.0;
        what = "|height| <= 1 m";
    } else if (strcmp(key, "step.width") == 0) {
        dst = &t->step_w;
        ok = ok && v >= 1e-4 && v <= 10.0;
        what = "1e-4 <= width <= 10 m";
    } else if (strcmp(key, "slope.angle_deg") == 0) {
        dst = &t->slope_deg;
        ok = ok && fabs(v) <= HW_TERRAIN_MAX_ANGLE_DEG;
        what = "|angle_deg| <= 45";
    } else if (strcmp(key, "slope.blend") == 0) {
        dst = &t->slope_b;
        ok = ok && v >= 1e-3 && v <= 100.0;
        what = "1e-3 <= blend <= 100 m";
    } else if (strcmp(key, "random.length") == 0) {
        dst = &t->rnd_len;
        ok = ok && v > 0.0 && v <= 1e5;
        what = "0 < length <= 1e5 m";
    } else if (strcmp(key, "random.roughness") == 0) {
        dst = &t->rnd_sigma;
        ok = ok && v >= 0.0 && v <= 1.0;
        what = "0 <= roughness <= 1 m (RMS height)";
    } else if (strcmp(key, "random.correlation") == 0) {
        dst = &t->rnd_ell;
        ok = ok && v >= 1e-3 && v <= 100.0;
        what = "1e-3 <= correlation <= 100 m";
    } else if (strcmp(key, "random.seed") == 0) {
        dst = &t->rnd_seed;
        ok = ok && v >= 0.0 && v <= HW_TERRAIN_MAX_SEED && v == floor(v);
        what = "an integer seed 0..4294967295";
    } else {
        return HW_ERR_NOTFOUND;
    }
    if (!ok)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected %s, got %g", path, what, v);
    *dst = v;
    hw_terrain_finalize(t);
    return 0;
}

int hw_terrain_from_node(hw_terrain *t, const hw_node *node, char *err, size_t n)
{
    static const char *const features[] = {"step", "slope", "random", NULL};
    static const char *const keys[3][6] = {{"x", "height", "width", NULL},
                                           {"x", "angle_deg", "blend", NULL},
                                           {"x", "length", "roughness", "correlation", "seed", NULL}};
    hw_terrain_init(t);
    int st;
    if ((st = hw_node_expect(node, HW_NODE_MAP, "'terrain'", err, n)) ||
        (st = hw_node_check_keys(node, features, "'terrain' (features step, slope, random)", err, n)))
        return st;
    for (int f = 0; features[f]; f++) {
        const hw_node *m = hw_node_get(node, features[f]);
        if (!m)
            continue;
        char what[64];
        snprintf(what, sizeof what, "'terrain.%s'", features[f]);
        if ((st = hw_node_expect(m, HW_NODE_MAP, what, err, n)) ||
            (st = hw_node_check_keys(m, keys[f], what, err, n)))
            return st;
        for (int k = 0; keys[f][k]; k++) {
            const hw_node *x = hw_node_get(m, keys[f][k]);
            if (!x)
                continue;
            double v;
            if ((st = hw_node_double(m, keys[f][k], &v, err, n)))
                return st;
            char key[64], msg[256];
            snprintf(key, sizeof key, "%s.%s", features[f], keys[f][k]);
            if ((st = hw_terrain_set(t, key, v, key, msg, sizeof msg)))
                return hw_node_errorf(x, err, n, st, "terrain.%s", msg);
        }
    }
    return 0;
}
