/* Muscle metabolic power (thesis Eq. 3.13 and two published alternatives).
 *
 * Minetti & Alexander 1997 (J. theor. Biol. 186:467–476), ARCHITECTURE.md default:
 *   Ė = P(u)·a·Fmax·v_max,   u = v_CE/v_max(thesis) = −v_CE/V (shortening positive), clamped to [−1, 1],
 *   P(u) = (0.054 + 0.506u + 2.46u²)/(1 − 1.13u + 12.8u² − 1.64u³)  for u ≥ 0 (their fit, shortening).
 *   Lengthening branch (u < 0; the fit is for shortening only and the thesis's P is unpublished): the
 *   same rational function is continued into u < 0 down to its minimum at u* = −0.12191 (P = 0.021694,
 *   0.40·P(0)) and held constant beyond.  This keeps P continuous and C¹ (P′(u*) = 0), positive,
 *   never above P(0) while lengthening, and cheaper eccentric than isometric force as Ma & Zahalak
 *   1991 report (thesis Appendix B; lengthening heat of roughly a third to a half of isometric).
 *   Basal and resting terms are not included (Eq. 3.13 is a net cost).
 *
 * Umberger, Gerritsen & Martin 2003 (CMBBE 6:99–111), per unit muscle mass (W/kg):
 *   A = u if u > a else (u + a)/2;  %FT = 100·(1 − slow_twitch);  S = 1.5 (aerobic);
 *   ḣ_AM = (1.28·%FT + 25)·A^0.6·S, × (0.4 + 0.6·f_l) when l_CE > l_opt;
 *   ṽ = v_CE/l_opt (l_opt/s), ṽ_max,FT = v_max/l_opt, ṽ_max,ST = ṽ_max,FT/2.5;
 *   α_S,ST = 4·25/ṽ_max,ST, α_S,FT = 153/ṽ_max,FT, α_L = 4·α_S,ST;
 *   shortening: ḣ_SL = −(α_S,ST·ṽ·%ST/100 + α_S,FT·ṽ·%FT/100)·A²·S; lengthening: ḣ_SL = α_L·ṽ·A·S;
 *   ḣ_SL × f_l when l_CE > l_opt;  total heat ḣ_AM + ḣ_SL ≥ 1 W/kg;  ẇ = −F_CE·v_CE/m (negative work
 *   included, as in the 2003 paper).  Ė = m·(max(ḣ, 1) + ẇ).
 *
 * Bhargava, Pandy & Anderson 2004 (J. Biomech. 37:81–88), W:
 *   r = slow_twitch, u = excitation;  Ȧ = m·[40·r·sin(πu/2) + 133·(1−r)·(1 − cos(πu/2))] (decay factor
 *   1, as in Anderson & Pandy 1999);  Ṁ = m·g(l_CE/l_opt)·[74·r·sin(πu/2) + 111·(1−r)(1 − cos(πu/2))],
 *   g piecewise linear through (0, 0.5), (0.5, 0.5), (1, 1), (1.5, 0), 0 beyond;
 *   Ṡ = −α·v_CE with α = 0.16·F_iso + 0.18·F_CE shortening (F_iso = a·f_l·Fmax), 0.157·F_CE lengthening;
 *   Ẇ = −F_CE·v_CE.  Ė = Ȧ + Ṁ + Ṡ + Ẇ (no clamp, no basal term).
 *
 * Muscle mass for both (unless given): m = ρ·(Fmax/σ)·l_opt, σ = 0.25 MPa, ρ = 1059.7 kg/m³
 * (Umberger 2003, p. 104).  The constants were checked against the paper summaries in the OpenSim
 * metabolics probes' documentation. */
#include <math.h>
#include <string.h>

#include "muscle/muscle.h"

/* Minimum of the rational function on u < 0 (found by ternary search, 1e-16 bracket). */
#define HW_MINETTI_U_STAR (-0.12191203558926104)

static double minetti_rational(double u)
{
    return (0.054 + 0.506 * u + 2.46 * u * u) / (1.0 - 1.13 * u + 12.8 * u * u - 1.64 * u * u * u);
}

double hw_metab_minetti_P(double u)
{
    if (!(u == u)) return minetti_rational(0.0); /* NaN → isometric value (finite) */
    if (u > 1.0) u = 1.0;
    if (u < HW_MINETTI_U_STAR) u = HW_MINETTI_U_STAR; /* covers the clamp at −1 too */
    /* denominator on [u*, 1] has its minimum 0.975 at u ≈ 0.045: never near zero */
    return minetti_rational(u);
}

double hw_metab_muscle_mass(const hw_hill_params *p)
{
    if (p->mass > 0) return p->mass;
    return HW_METAB_DENSITY * (p->Fmax / HW_METAB_SIGMA) * p->l_opt;
}

static double umberger(const hw_hill_params *p, const hw_metab_in *in)
{
    const double m = hw_metab_muscle_mass(p);
    const double st = p->slow_twitch, ft = 1.0 - st;
    const double S = 1.5;
    double u = in->stim, a = in->a;
    if (u < 0) u = 0;
    if (a < 0) a = 0;
    double A = u > a ? u : 0.5 * (u + a);
    if (A > 1) A = 1;
    const int longer = in->l_ce > p->l_opt;

    double h_am = (128.0 * ft + 25.0) * pow(A, 0.6) * S;
    if (longer) h_am *= 0.4 + 0.6 * in->f_l;

    const double v_ce = p->v_max * in->v_n;
    const double vt = v_ce / p->l_opt;
    const double vmax_ft = p->v_max / p->l_opt, vmax_st = vmax_ft / 2.5;
    const double as_st = 4.0 * 25.0 / vmax_st, as_ft = 153.0 / vmax_ft, al = 4.0 * as_st;
    double h_sl;
    if (vt <= 0)
        h_sl = -(as_st * vt * st + as_ft * vt * ft) * A * A * S;
    else
        h_sl = al * vt * A * S;
    if (longer) h_sl *= in->f_l;

    double h = h_am + h_sl;
    if (h < 1.0) h = 1.0;
    const double w = -in->F_ce * v_ce / m;
    return m * (h + w);
}

static double bhargava_g(double lt)
{
    if (lt <= 0.5) return 0.5;
    if (lt <= 1.0) return 0.5 + (lt - 0.5);
    if (lt <= 1.5) return 1.0 - 2.0 * (lt - 1.0);
    return 0.0;
}

static double bhargava(const hw_hill_params *p, const hw_metab_in *in)
{
    const double m = hw_metab_muscle_mass(p);
    const double r = p->slow_twitch;
    double u = in->stim;
    if (u < 0) u = 0;
    if (u > 1) u = 1;
    const double es = r * sin(0.5 * HW_PI * u), ef = (1.0 - r) * (1.0 - cos(0.5 * HW_PI * u));
    const double Adot = m * (40.0 * es + 133.0 * ef);
    const double Mdot = m * bhargava_g(in->l_ce / p->l_opt) * (74.0 * es + 111.0 * ef);
    const double a = in->a > 0 ? in->a : 0.0;
    const double F_iso = a * in->f_l * p->Fmax;
    const double v_ce = p->v_max * in->v_n;
    const double alpha = v_ce <= 0 ? 0.16 * F_iso + 0.18 * in->F_ce : 0.157 * in->F_ce;
    const double Sdot = -alpha * v_ce;
    const double Wdot = -in->F_ce * v_ce;
    return Adot + Mdot + Sdot + Wdot;
}

double hw_metab_rate(hw_metab_kind kind, const hw_hill_params *p, const hw_metab_in *in)
{
    if (kind == HW_METAB_UMBERGER) return umberger(p, in);
    if (kind == HW_METAB_BHARGAVA) return bhargava(p, in);
    /* Minetti, the default: Eq. 3.13 integrand P(v/v_max)·a·Fmax·|v_max| */
    const double a = in->a > 0 ? in->a : 0.0;
    return hw_metab_minetti_P(-in->v_n) * a * p->fmax_vmax;
}

hw_metab_in hw_metab_in_from(const hw_hill_out *o, double a, double l_ce)
{
    hw_metab_in in;
    in.stim = o->stim;
    in.a = a;
    in.l_ce = l_ce;
    in.v_n = o->v_n;
    in.F_ce = o->F_ce;
    in.f_l = o->f_l;
    return in;
}

static const char *const metab_names[] = {"minetti", "umberger", "bhargava"};

int hw_metab_kind_parse(const char *name, hw_metab_kind *kind)
{
    for (int i = 0; i < 3; i++)
        if (name && strcmp(name, metab_names[i]) == 0) {
            *kind = (hw_metab_kind)i;
            return HW_OK;
        }
    return HW_ERR_NOTFOUND;
}

const char *hw_metab_kind_name(hw_metab_kind kind)
{
    if ((int)kind < 0 || (int)kind > 2) return "?";
    return metab_names[kind];
}
