/* Hill-type MTU laws and state derivatives (thesis Eq. 3.1–3.4, Geyer & Herr 2010).
 *
 * Regularisation of the force-velocity inversion (ARCHITECTURE.md asks for it to be documented):
 *  1. The force balance F_SE + F_BE = (a·f_l·Fmax + F_PE)·f_v is solved for f_v with the denominator
 *     D = a·f_l·Fmax + F_PE floored at D_min = HW_HILL_DEN_MIN·Fmax (a continuous max()).  With the
 *     stimulation clamp S ≥ 0.01 the activation stays ≥ 0.01, so D < D_min needs f_l < 1e-4, i.e.
 *     |l_CE/l_opt − 1| > 0.80: the floor is never active in normal operation, and at a = 0 it keeps
 *     f_v finite.
 *  2. f_v < 0 cannot occur (F_SE, F_BE ≥ 0); f_v = 0 (slack tendon) gives v_CE = −v_max exactly.
 *  3. Beyond f_v = N (lengthening faster than v_max, where the thesis law would need f_v up to its
 *     asymptote N + (N−1)/(7.56K) and v_CE → ∞) the inverse is continued C¹ by
 *        v_CE = v_max + Δ·tanh((f_v − N)/(s·Δ)),  s = (N−1)/(v_max(1 + 7.56K)) (the law's slope at
 *        v_max),  Δ = HW_HILL_VSAT·v_max,
 *     so v_CE saturates smoothly below 10·v_max whatever the force (a→0, f_l→0 or a hard eccentric
 *     load).  hw_hill_fv uses the matching atanh continuation above v_max, so forward and inverse are
 *     exact inverses everywhere (the round-trip test relies on it).  For v ≤ v_max the laws are
 *     exactly the thesis's. */
#include <math.h>
#include <stdio.h>

#include "muscle/muscle.h"

hw_hill_params hw_hill_default_params(void)
{
    hw_hill_params p = {0};
    p.w = 0.56;
    p.c = log(0.05);
    p.N = 1.5;
    p.K = 5.0;
    p.se_kind = HW_SE_QUADRATIC;
    p.k_se = 0.0;
    p.eps_ref = 0.04;
    p.use_pe = 1;
    p.use_be = 1;
    p.tau = 0.01;
    p.s_min = 0.01;
    p.s_max = 1.0;
    p.a_pre = 0.01;
    p.slow_twitch = 0.5;
    p.mass = 0.0;
    return p;
}

int hw_hill_check(const hw_hill_params *p, char *err, size_t n)
{
    const double v[] = {p->Fmax, p->l_opt, p->v_max, p->l_slack, p->w, p->c, p->N, p->K, p->k_se,
                        p->eps_ref, p->tau, p->s_min, p->s_max, p->a_pre, p->slow_twitch, p->mass};
    if (!hw_all_finite(v, (int)(sizeof v / sizeof v[0])))
        return hw_errorf(err, n, HW_ERR_INVALID, "muscle parameter is not finite");
    if (p->Fmax <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "Fmax must be > 0 (N)");
    if (p->l_opt <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "l_opt must be > 0 (m)");
    if (p->v_max <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "v_max must be > 0 (m/s)");
    if (p->l_slack <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "l_slack must be > 0 (m)");
    if (p->w <= 0 || p->w >= 1) return hw_errorf(err, n, HW_ERR_INVALID, "w must be in (0, 1)");
    if (p->c >= 0) return hw_errorf(err, n, HW_ERR_INVALID, "c must be < 0 (ln 0.05)");
    if (p->N <= 1) return hw_errorf(err, n, HW_ERR_INVALID, "N must be > 1");
    if (p->K <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "K must be > 0");
    if (p->se_kind == HW_SE_LINEAR && p->k_se <= 0)
        return hw_errorf(err, n, HW_ERR_INVALID, "linear series elasticity needs k_se > 0 (N/m)");
    if (p->se_kind == HW_SE_QUADRATIC && p->eps_ref <= 0)
        return hw_errorf(err, n, HW_ERR_INVALID, "eps_ref must be > 0");
    if (p->se_kind != HW_SE_LINEAR && p->se_kind != HW_SE_QUADRATIC)
        return hw_errorf(err, n, HW_ERR_INVALID, "unknown series elasticity kind");
    if (p->tau <= 0) return hw_errorf(err, n, HW_ERR_INVALID, "tau must be > 0 (s)");
    if (p->s_min < 0 || p->s_max > 1 || p->s_min > p->s_max)
        return hw_errorf(err, n, HW_ERR_INVALID, "stimulation clamp must satisfy 0 <= s_min <= s_max <= 1");
    if (p->slow_twitch < 0 || p->slow_twitch > 1)
        return hw_errorf(err, n, HW_ERR_INVALID, "slow_twitch must be a fraction in [0, 1]");
    if (p->mass < 0) return hw_errorf(err, n, HW_ERR_INVALID, "mass must be >= 0 (kg, 0 = derived)");
    return HW_OK;
}

int hw_hill_finalize(hw_hill_params *p, char *err, size_t n)
{
    int st = hw_hill_check(p, err, n);
    if (st) return st;
    const double V = p->v_max, K = p->K, N = p->N;
    p->inv_lw = 1.0 / (p->l_opt * p->w);
    p->inv_lw_half = 1.0 / (p->l_opt * p->w * 0.5);
    p->l_min = p->l_opt * (1.0 - p->w);
    p->inv_se = p->se_kind == HW_SE_QUADRATIC ? 1.0 / (p->l_slack * p->eps_ref) : 0.0;
    p->inv_tau = 1.0 / p->tau;
    p->den_min = HW_HILL_DEN_MIN * p->Fmax;
    p->inv_n1 = 1.0 / (N - 1.0);
    p->k756 = 7.56 * K;
    const double s = (N - 1.0) / (V * (1.0 + 7.56 * K)); /* slope of f_v at v_max (see hw_hill_fv) */
    p->inv_sd = 1.0 / (s * (HW_HILL_VSAT * V));
    p->fmax_vmax = p->Fmax * V;
    return HW_OK;
}

/* Eq. 3.2 with x = (l_CE − l_opt)/(l_opt·w) (shared with F_PE). */
static double fl_of_x(const hw_hill_params *p, double x)
{
    const double ax = fabs(x);
    return exp(p->c * ax * ax * ax);
}

static double pe_of_x(const hw_hill_params *p, double l_ce, double x)
{
    return (p->use_pe && l_ce > p->l_opt) ? p->Fmax * x * x : 0.0;
}

double hw_hill_fl(const hw_hill_params *p, double l_ce)
{
    return fl_of_x(p, (l_ce - p->l_opt) * p->inv_lw);
}

/* Eq. 3.3 with V = v_max > 0 (thesis v_max = −V), plus the documented continuation above V. */
double hw_hill_fv(const hw_hill_params *p, double v)
{
    const double V = p->v_max, K = p->K, N = p->N;
    if (v <= -V) return 0.0;
    if (v < 0) return (V + v) / (V - K * v);
    if (v <= V) return N + (N - 1.0) * (v - V) / (7.56 * K * v + V);
    const double s = (N - 1.0) / (V * (1.0 + 7.56 * K));
    const double D = HW_HILL_VSAT * V;
    double x = (v - V) / D;
    if (x > 1.0 - 1e-15) x = 1.0 - 1e-15; /* pole of atanh: cap at a large finite value */
    return N + s * D * atanh(x);
}

/* hw_hill_fv_inverse(p, f)/v_max, formed without the factor v_max: Hill branch, thesis branch
 * (g ∈ [−1, 0] up to rounding: denominator ≥ 1), continuation above N. */
static double fv_inverse_n(const hw_hill_params *p, double f)
{
    if (!(f > 0)) return -1.0; /* also catches NaN → −v_max (finite) */
    if (f < 1.0) return (f - 1.0) / (1.0 + p->K * f); /* 1 + K f ≥ 1 */
    if (f <= p->N) {
        double g = (f - p->N) * p->inv_n1;
        return (1.0 + g) / (1.0 - p->k756 * g);
    }
    const double vcap_n = 1.0 + HW_HILL_VSAT; /* exact bound despite rounding */
    double v = 1.0 + HW_HILL_VSAT * tanh((f - p->N) * p->inv_sd);
    return v < vcap_n ? v : vcap_n;
}

double hw_hill_fv_inverse(const hw_hill_params *p, double f)
{
    return p->v_max * fv_inverse_n(p, f);
}

/* F_SE at SE stretch dl = l_SE − l_slack: Fmax·(ε/ε_ref)², ε/ε_ref = dl/(l_slack·ε_ref), or k_SE·dl. */
static double se_of_dl(const hw_hill_params *p, double dl)
{
    if (!(dl > 0)) return 0.0;
    if (p->se_kind == HW_SE_LINEAR) return p->k_se * dl;
    const double e = dl * p->inv_se;
    return p->Fmax * e * e;
}

double hw_hill_se_force(const hw_hill_params *p, double l_se)
{
    return se_of_dl(p, l_se - p->l_slack);
}

double hw_hill_se_length(const hw_hill_params *p, double F)
{
    if (!(F > 0)) return p->l_slack;
    if (p->se_kind == HW_SE_LINEAR) return p->l_slack + F / p->k_se;
    return p->l_slack * (1.0 + p->eps_ref * sqrt(F / p->Fmax));
}

double hw_hill_pe_force(const hw_hill_params *p, double l_ce)
{
    return pe_of_x(p, l_ce, (l_ce - p->l_opt) * p->inv_lw);
}

double hw_hill_be_force(const hw_hill_params *p, double l_ce)
{
    if (!p->use_be || !(l_ce < p->l_min)) return 0.0;
    const double x = (l_ce - p->l_min) * p->inv_lw_half;
    return p->Fmax * x * x;
}

static int inputs_ok(double l_mtu, double stim, double a, double l_ce)
{
    return isfinite(l_mtu) && isfinite(stim) && isfinite(a) && isfinite(l_ce) && l_ce > 0;
}

double hw_hill_mtu_force(const hw_hill_params *p, double l_mtu, double a, double l_ce)
{
    if (!inputs_ok(l_mtu, 0.0, a, l_ce)) return 0.0;
    return se_of_dl(p, (l_mtu - l_ce) - p->l_slack); /* hw_hill_derivs: l_SE = l_mtu − l_ce */
}

int hw_hill_derivs(const hw_hill_params *p, double l_mtu, double stim, double a, double l_ce,
                   hw_hill_out *o)
{
    /* Eq. 3.4: τ ȧ = S − a, S clamped */
    double S = stim;
    if (!(S >= p->s_min)) S = p->s_min; /* NaN → s_min */
    if (S > p->s_max) S = p->s_max;
    o->stim = S;
    if (!inputs_ok(l_mtu, stim, a, l_ce)) {
        /* out of the domain: the CE at rest, no force */
        o->da = isfinite(a) ? (S - a) * p->inv_tau : 0.0;
        o->dl_ce = 0.0;
        o->l_se = p->l_slack;
        o->F_se = o->F_ce = o->F_pe = o->F_be = 0.0;
        o->v_ce = 0.0;
        o->f_l = 0.0;
        o->f_v = 1.0;
        o->regularised = 0;
        o->v_n = 0.0;
        return 1;
    }
    o->da = (S - a) * p->inv_tau;

    const double ae = a > 0 ? a : 0.0; /* a negative activation exerts no force */
    o->l_se = l_mtu - l_ce;
    const double F_se = se_of_dl(p, o->l_se - p->l_slack);
    o->F_se = F_se;
    const double x = (l_ce - p->l_opt) * p->inv_lw;
    o->F_pe = pe_of_x(p, l_ce, x);
    const double F_be = hw_hill_be_force(p, l_ce);
    o->F_be = F_be;
    o->f_l = fl_of_x(p, x);

    /* GH2010 force balance solved for f_v; see the regularisation notes at the top. */
    int reg = 0;
    double den = ae * o->f_l * p->Fmax + o->F_pe;
    if (den < p->den_min) {
        den = p->den_min;
        reg |= 1;
    }
    const double f = (F_se + F_be) / den;
    const double vn = fv_inverse_n(p, f);
    if (f > p->N) reg |= 2;
    if (f <= 0) reg |= 4;
    const double v = p->v_max * vn;
    o->v_n = vn;
    o->v_ce = v;
    o->dl_ce = v;
    o->f_v = (reg & 2) ? hw_hill_fv(p, v) : (f > 0 ? f : 0.0);
    o->F_ce = ae * p->Fmax * o->f_l * o->f_v; /* Eq. 3.1 */
    o->regularised = reg;
    return 0;
}

int hw_hill_equilibrium(const hw_hill_params *p, double l_mtu, double a, double *l_ce)
{
    double lo = 1e-6 * p->l_opt, hi = l_mtu - p->l_slack;
    if (!(hi > lo)) return HW_ERR_NUMERIC; /* tendon slack at every CE length */
#define HW_EQ_G(l)                                                                                 \
    (hw_hill_se_force(p, l_mtu - (l)) + hw_hill_be_force(p, (l)) -                                 \
     a * p->Fmax * hw_hill_fl(p, (l)) - hw_hill_pe_force(p, (l)))
    double glo = HW_EQ_G(lo), ghi = HW_EQ_G(hi);
    if (ghi == 0) {
        *l_ce = hi;
        return HW_OK;
    }
    if (!(glo > 0 && ghi < 0)) return HW_ERR_NUMERIC;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * p->l_opt; it++) {
        double mid = 0.5 * (lo + hi);
        double g = HW_EQ_G(mid);
        if (g > 0)
            lo = mid;
        else
            hi = mid;
    }
#undef HW_EQ_G
    *l_ce = 0.5 * (lo + hi);
    return HW_OK;
}
