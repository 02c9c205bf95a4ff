/* hillwalk — the partial derivatives of the Hill MTU's rates (hw_hill_jacobian, muscle/muscle.h):
 * the local block of the walker's analytic Jacobian.  Differentiates hw_hill_derivs_pre's
 * expressions branch by branch (muscle/hill.c):
 *   ȧ = (S − a)/τ;  f = (F_SE(l_MTU − l_CE) + F_BE(l_CE)) / max(a⁺·Fmax·f_l(l_CE) + F_PE(l_CE), den_min);
 *   l̇_CE = v_max·g(f), g the inverse force-velocity relation (three branches and a cap). */
#include "muscle/muscle.h"

#include <math.h>
#include <string.h>

/* dg/df of fv_inverse_n (muscle/hill.c) on the branch its tests select. */
static double dfv_inverse_n(const hw_hill_params *p, const hw_hill_pre *pre, double f)
{
    if (!(f > 0))
        return 0.0;
    if (f < 1.0) {
        double d = 1.0 + p->K * f; /* g = (f − 1)/(1 + K f) */
        return (1.0 + p->K) / (d * d);
    }
    if (f <= p->N) {
        double g = (f - p->N) * pre->inv_n1, d = 1.0 - pre->k756 * g; /* (1 + g)/(1 − k g) */
        return (1.0 + pre->k756) / (d * d) * pre->inv_n1;
    }
    double th = tanh((f - p->N) * pre->inv_sd);
    if (!(1.0 + HW_HILL_VSAT * th < pre->vcap_n))
        return 0.0; /* capped */
    return HW_HILL_VSAT * (1.0 - th * th) * pre->inv_sd;
}

int hw_hill_jacobian(const hw_hill_params *p, const hw_hill_pre *pre, double l_mtu, double a,
                     double l_ce, const hw_hill_out *o, hw_hill_jac *d)
{
    memset(d, 0, sizeof *d);
    if (!(isfinite(l_mtu) && isfinite(a) && isfinite(l_ce)) || !(l_ce > 0))
        return 1;
    d->da_da = -pre->inv_tau;
    const double ae = a > 0 ? a : 0.0, dae = a > 0 ? 1.0 : 0.0;
    /* F_SE(l_SE), l_SE = l_MTU − l_CE */
    double dl = o->l_se - p->l_slack, dFse = 0.0;
    if (dl > 0)
        dFse = p->se_kind == HW_SE_LINEAR ? p->k_se : 2.0 * p->Fmax * dl * pre->inv_se * pre->inv_se;
    const double x = (l_ce - p->l_opt) * pre->inv_lw;
    double dFpe = (p->use_pe && l_ce > p->l_opt) ? 2.0 * p->Fmax * x * pre->inv_lw : 0.0;
    double dFbe = 0.0;
    if (p->use_be && l_ce < pre->l_min)
        dFbe = 2.0 * p->Fmax * (l_ce - pre->l_min) * pre->inv_lw_half * pre->inv_lw_half;
    const double dfl = o->f_l * p->c * 3.0 * x * fabs(x) * pre->inv_lw; /* f_l = exp(c|x|³) */
    double den = ae * o->f_l * p->Fmax + o->F_pe, dden_dl = 0.0, dden_da = 0.0;
    if (den < pre->den_min) {
        den = pre->den_min;
    } else {
        dden_dl = ae * p->Fmax * dfl + dFpe;
        dden_da = dae * o->f_l * p->Fmax;
    }
    const double f = (o->F_se + o->F_be) / den;
    const double dg = p->v_max * dfv_inverse_n(p, pre, f);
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
