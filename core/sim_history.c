/* hillwalk — the integrator's history of accepted steps, read by right-hand sides at t − delay.
 *
 * A ring of (t, y, ẏ) at every accepted step (ẏ from the interpolant, CVodeGetDky(·, 1)), plus a
 * pre- and a post-event point at each event (the post-event ẏ is one extra RHS call), so cubic
 * Hermite interpolation never straddles a discontinuity; the driver (sim.c) pushes the points.
 * Points older than t − keep are dropped.  The ring is sized at build from keep / max step and grows
 * geometrically in the driver loop (never inside a callback) up to a hard cap of 64 MiB; past the
 * cap the oldest point is dropped even if still inside `keep` (counted in history_dropped;
 * hw_sim_history_eval then reports HW_ERR_INVALID for times older than the window).  The driver caps
 * the step at the minimum delay (hw_sim_enable_history), so t − delay never passes the last
 * accepted point.
 *
 * A file of its own: hw_sim_history_eval runs inside the user's RHS (delayed feedback reads it at
 * every call), so its lookup and the helpers it inlines stay together here. */
#include "core/sim_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int hw_sim_enable_history(hw_sim *sim, double keep, double min_delay)
{
    if (sim == NULL || sim->built || !(keep > 0.0) || !isfinite(keep) || !(min_delay >= 0.0) ||
        min_delay > keep)
        return HW_ERR_INVALID;
    sim->hist_on = 1;
    sim->hist_keep = keep;
    sim->hist_min_delay = min_delay;
    return 0;
}

int hw_sim_history_alloc(hw_sim *sim, double hmax)
{
    if (!sim->hist_on)
        return 0;
    const size_t n = (size_t)sim->n, per = (2 * n + 1) * sizeof(double);
    long cap = 256;
    if (hmax > 0.0) {
        double want = 2.0 * ceil(sim->hist_keep / hmax) + 64.0;
        cap = want > 65536.0 ? 65536 : (long)want;
    }
    sim->h_max = HW_SIM_HISTORY_MAX_BYTES / (long)per;
    if (sim->h_max < 1024)
        sim->h_max = 1024;
    if (cap > sim->h_max)
        cap = sim->h_max;
    sim->h_cap = cap;
    sim->h_t = malloc((size_t)cap * sizeof(double));
    sim->h_y = malloc((size_t)cap * n * sizeof(double));
    sim->h_f = malloc((size_t)cap * n * sizeof(double));
    return sim->h_t && sim->h_y && sim->h_f ? 0 : HW_ERR_NOMEM;
}

void hw_sim_history_free(hw_sim *sim)
{
    free(sim->h_t);
    free(sim->h_y);
    free(sim->h_f);
    sim->h_t = sim->h_y = sim->h_f = NULL;
}

static void hist_drop_oldest(hw_sim *sim)
{
    sim->h_head = (sim->h_head + 1) % sim->h_cap;
    sim->h_count--;
}

/* Grow the ring (called from the driver loop only, never from a callback); 0 or HW_ERR_NOMEM. */
static int hist_grow(hw_sim *sim)
{
    long nc = sim->h_cap * 2;
    if (nc > sim->h_max)
        nc = sim->h_max;
    if (nc <= sim->h_cap)
        return HW_ERR_LIMIT;
    const size_t n = (size_t)sim->n;
    double *t = malloc((size_t)nc * sizeof *t), *y = malloc((size_t)nc * n * sizeof *y),
           *f = malloc((size_t)nc * n * sizeof *f);
    if (!t || !y || !f) {
        free(t);
        free(y);
        free(f);
        return HW_ERR_NOMEM;
    }
    for (long i = 0; i < sim->h_count; i++) {
        long k = hw_sim_hidx(sim, i);
        t[i] = sim->h_t[k];
        memcpy(y + (size_t)i * n, sim->h_y + (size_t)k * n, n * sizeof *y);
        memcpy(f + (size_t)i * n, sim->h_f + (size_t)k * n, n * sizeof *f);
    }
    free(sim->h_t);
    free(sim->h_y);
    free(sim->h_f);
    sim->h_t = t;
    sim->h_y = y;
    sim->h_f = f;
    sim->h_cap = nc;
    sim->h_head = 0;
    return 0;
}

void hw_sim_history_push(hw_sim *sim, double t, const double *y, const double *f)
{
    if (!sim->hist_on)
        return;
    const size_t n = (size_t)sim->n;
    /* Drop what nobody may ask for any more: keep one point at or before t − keep. */
    while (sim->h_count >= 2 && sim->h_t[hw_sim_hidx(sim, 1)] <= t - sim->hist_keep)
        hist_drop_oldest(sim);
    if (sim->h_count == sim->h_cap && hist_grow(sim) != 0) {
        hist_drop_oldest(sim);
        sim->h_dropped++;
    }
    long k = hw_sim_hidx(sim, sim->h_count);
    sim->h_t[k] = t;
    memcpy(sim->h_y + (size_t)k * n, y, n * sizeof *y);
    memcpy(sim->h_f + (size_t)k * n, f, n * sizeof *f);
    sim->h_count++;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
/* Largest logical i with t_i <= t (the post-event point at an event time): the interval [i, i+1]
 * of a query with t_0 <= t < t_{count−1} (count >= 2).  The times do not decrease, so that i is
 * unique: start at the guess of a uniform spacing (the steps between t − delay and t vary
 * little: the guess is typically off by a point or two) and walk down while t_i > t, then up
 * while t_{i+1} <= t.  (A bisection costs ~log2(count) unpredictable branches;
 * test/test_sim_history.c compares the two.)  Inside the optimize pragma of hw_sim_history_eval
 * and forced inline there: GCC does not inline an ordinary call across the option boundary. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline long hist_find(const hw_sim *sim, double t)
{
    const long cnt = sim->h_count;
    const double tf = sim->h_t[hw_sim_hidx(sim, 0)], tl = sim->h_t[hw_sim_hidx(sim, cnt - 1)];
    double g = (t - tf) / (tl - tf) * (double)(cnt - 1);
    if (!(g >= 0.0)) /* (a NaN t: then lo = 0, as the bisection gives) */
        g = 0.0;
    long lo = g < (double)(cnt - 2) ? (long)g : cnt - 2;
    while (lo > 0 && sim->h_t[hw_sim_hidx(sim, lo)] > t)
        lo--;
    while (lo < cnt - 2 && sim->h_t[hw_sim_hidx(sim, lo + 1)] <= t)
        lo++;
    return lo;
}

long hw_sim_history_find(const hw_sim *sim, double t)
{
    return hist_find(sim, t);
}

/* (x86-64 with GCC: a copy for AVX2 too, chosen at load time by the processor: the same IEEE
 * operations on four lanes instead of two, no fused multiply-add, so the same bits) */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
int hw_sim_history_eval(const hw_sim *sim, double t, double *y)
{
    if (sim == NULL || y == NULL)
        return HW_ERR_INVALID;
    const int n = sim->n;
    if (!sim->built || !sim->started)
        return HW_ERR_INVALID;
    if (t < sim->t_start) {
        memcpy(y, sim->y0, (size_t)n * sizeof *y);
        return 0;
    }
    if (!sim->hist_on || sim->h_count == 0) {
        memcpy(y, NV_DATA_S(sim->y), (size_t)n * sizeof *y);
        return HW_ERR_INVALID;
    }
    long first = hw_sim_hidx(sim, 0), last = hw_sim_hidx(sim, sim->h_count - 1);
    if (t < sim->h_t[first]) {
        memcpy(y, sim->h_y + (size_t)first * n, (size_t)n * sizeof *y);
        return HW_ERR_INVALID;
    }
    double tl = sim->h_t[last];
    if (t >= tl) {
        memcpy(y, sim->h_y + (size_t)last * n, (size_t)n * sizeof *y);
        /* A query one rounding past the last accepted point is the last point. */
        double fuzz = 100.0 * SUN_UNIT_ROUNDOFF * (fabs(tl) + 1.0);
        return t <= tl + fuzz ? 0 : HW_ERR_INVALID;
    }
    const long lo = hist_find(sim, t);
    long a = hw_sim_hidx(sim, lo), b = hw_sim_hidx(sim, lo + 1);
    double t0 = sim->h_t[a], h = sim->h_t[b] - t0;
    const double *y0 = sim->h_y + (size_t)a * n, *y1 = sim->h_y + (size_t)b * n;
    const double *f0 = sim->h_f + (size_t)a * n, *f1 = sim->h_f + (size_t)b * n;
    double s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s, h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
    for (int i = 0; i < n; i++)
        y[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    return 0;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
