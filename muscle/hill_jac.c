/* hillwalk — the partial derivatives of the Hill MTU's rates (hw_hill_jacobian, muscle/muscle.h):
 * the local block of the walker's analytic Jacobian.  Differentiates hw_hill_derivs' expressions
 * branch by branch (muscle/hill.c), from the parameters alone:
 *   ȧ = (S − a)/τ;  f = (F_SE(l_MTU − l_CE) + F_BE(l_CE)) / max(a⁺·Fmax·f_l(l_CE) + F_PE(l_CE), den_min);
 *   l̇_CE = v_max·g(f), g the inverse force-velocity relation (three branches and a cap). */
#include "muscle/muscle.h"

#include <math.h>
#include <string.h>

/* dg/df of the inverse force-velocity relation in units of v_max (hw_hill_fv_inverse / v_max) on
 * the branch its tests select. */
static double dfv_inverse_n(const hw_hill_params *p, double f)
{
    if (!(f > 0))
        return 0.0;
    if (f < 1.0) {
        double d = 1.0 + p->K * f; /* g = (f − 1)/(1 + K f) */
        return (1.0 + p->K) / (d * d);
    }
    const double k = 7.56 * p->K, inv_n1 = 1.0 / (p->N - 1.0);
    if (f <= p->N) {
        double g = (f - p->N) * inv_n1, d = 1.0 - k * g; /* (1 + g)/(1 − k g) */
        return (1.0 + k) / (d * d) * inv_n1;
    }
    /* continuation: 1 + VSAT·tanh((f − N)/(s·Δ)), s = (N − 1)/(v_max(1 + k)), Δ = VSAT·v_max */
    const double inv_sd = (1.0 + k) / ((p->N - 1.0) * HW_HILL_VSAT);
    double th = tanh((f - p->N) * inv_sd);
    if (!(1.0 + HW_HILL_VSAT * th < 1.0 + HW_HILL_VSAT))
        return 0.0; /* capped */
    return HW_HILL_VSAT * (1.0 - th * th) * inv_sd;
}

int hw_hill_jacobian(const hw_hill_params *p, double l_mtu, double a, double l_ce, const hw_hill_out *o,
                     hw_hill_jac *d)
{
    memset(d, 0, sizeof *d);
    if (!(isfinite(l_mtu) && isfinite(a) && isfinite(l_ce)) || !(l_ce > 0))
        return 1;
    /* the laws' constants, formed here from the parameters (a Jacobian needs no bit-exactness) */
    const double inv_lw = 1.0 / (p->l_opt * p->w), inv_lw_half = 2.0 * inv_lw;
    const double l_min = p->l_opt * (1.0 - p->w), den_min = HW_HILL_DEN_MIN * p->Fmax;
    const double inv_se = p->se_kind == HW_SE_QUADRATIC ? 1.0 / (p->l_slack * p->eps_ref) : 0.0;
    d->da_da = -1.0 / p->tau;
    const double ae = a > 0 ? a : 0.0, dae = a > 0 ? 1.0 : 0.0;
    /* F_SE(l_SE), l_SE = l_MTU − l_CE */
    double dl = o->l_se - p->l_slack, dFse = 0.0;
    if (dl > 0)
        dFse = p->se_kind == HW_SE_LINEAR ? p->k_se : 2.0 * p->Fmax * dl * inv_se * inv_se;
    const double x = (l_ce - p->l_opt) * inv_lw;
    double dFpe = (p->use_pe && l_ce > p->l_opt) ? 2.0 * p->Fmax * x * inv_lw : 0.0;
    double dFbe = 0.0;
    if (p->use_be && l_ce < l_min)
        dFbe = 2.0 * p->Fmax * (l_ce - l_min) * inv_lw_half * inv_lw_half;
    const double dfl = o->f_l * p->c * 3.0 * x * fabs(x) * inv_lw; /* f_l = exp(c|x|³) */
    double den = ae * o->f_l * p->Fmax + o->F_pe, dden_dl = 0.0, dden_da = 0.0;
    if (den < den_min) {
        den = den_min;
    } else {
        dden_dl = ae * p->Fmax * dfl + dFpe;
        dden_da = dae * o->f_l * p->Fmax;
    }
    const double f = (o->F_se + o->F_be) / den;
    const double dg = p->v_max * dfv_inverse_n(p, f);
    const double df_dl = ((-dFse + dFbe) - f * dden_dl) / den;
    const double df_da = -f * dden_da / den;
    const double df_dlm = dFse / den;
    d->dv_dl = dg * df_dl;
    d->dv_da = dg * df_da;
    d->dv_dlm = dg * df_dlm;
    d->dF_dl = -dFse;
    d->dF_dlm = dFse;
    return 0;
}
