/* hillwalk prosthesis — the fixed-step ankle-prosthesis and artificial-gastrocnemius controller
 * (prosthesis.h describes the machines and conventions).
 *
 * The virtual AP's laws are the walker's (muscle/hill.c, written again here because this folder
 * depends on nothing of hillwalk; test_prosthesis holds them against it): the force balance
 * F_SE + F_BE = (a·f_l·Fmax + F_PE)·f_v solved for f_v with the denominator floored at 1e-6·Fmax,
 * f_v inverted on the Hill branch (f < 1), the thesis's eccentric branch (1 <= f <= N), and above N
 * the C¹ continuation v = v_max(1 + 9·tanh((f − N)/(9·s))) with s the law's slope at v_max.  The
 * CE length is advanced by backward Euler, whose one equation g(l) = l − l_prev − dt·v(l) = 0 is
 * bracketed by the bounds of v (−v_max .. 10·v_max) and solved by the Illinois method: stable at 1
 * kHz however stiff the muscle is (at a = 0.01 on a taut tendon the CE's rate constant is ~5000/s),
 * with a bounded number of iterations.  The activation is exact under the held stimulation:
 * a ← S + (a − S)·exp(−dt/τ). */
#include "prosthesis/prosthesis.h"

#include <math.h>
#include <stddef.h>

#define PROS_VSAT 9.0     /* v_CE saturates below (1 + PROS_VSAT)·v_max (muscle/muscle.h's) */
#define PROS_DEN_MIN 1e-6 /* force-balance denominator floor, fraction of Fmax */
#define PROS_ITER 60      /* Illinois iterations at most per sample */

#define F(name) offsetof(hw_pros_params, name)
static const struct {
    hw_pros_param_info info;
    size_t off;
} table[] = {
    {{"dt", "s", 1e-5, 0.02, 1, 0.001, "sample period"}, F(dt)},
    {{"fmax", "N", 0, 1e5, 1, 4000, "virtual AP maximum isometric force"}, F(fmax)},
    {{"l_opt", "m", 0, 1, 1, 0.04, "virtual AP CE optimal length"}, F(l_opt)},
    {{"v_max", "l_opt/s", 0, 100, 1, 6, "virtual AP maximum shortening speed"}, F(v_max)},
    {{"w", "1", 0, 1, 1, 0.56, "f_l width"}, F(w)},
    {{"fl_c", "1", -20, 0, 0, -2.995732273553991, "f_l shape, ln 0.05 (must be < 0)"}, F(fl_c)},
    {{"n_ecc", "1", 1, 3, 1, 1.8, "eccentric force enhancement N (> 1)"}, F(n_ecc)},
    {{"k_hill", "1", 0, 50, 1, 5, "Hill curvature K"}, F(k_hill)},
    {{"tau", "s", 0, 1, 1, 0.01, "excitation-contraction time constant"}, F(tau)},
    {{"k_se", "N/m", 0, 1e8, 1, 251120, "series element stiffness"}, F(k_se)},
    {{"l_slack", "m", 0, 2, 0, 0.0337, "series element rest length"}, F(l_slack)},
    {{"k_tendon", "N/m", 0, 1e8, 0, 283428, "Achilles stiffness in series (0 = rigid)"}, F(k_tendon)},
    {{"l_tendon", "m", 0, 2, 0, 0.2237, "Achilles rest length"}, F(l_tendon)},
    {{"arm", "m", 0, 0.5, 1, 0.0495, "AP moment arm at the ankle"}, F(arm)},
    {{"theta_ref", "rad", -1.5, 1.5, 0, -0.17453292519943295,
      "ankle angle with the CE at l_opt and the springs slack"}, F(theta_ref)},
    {{"s0", "1", 0, 1, 0, 0.01, "pre-stimulation (within [s_min, s_max])"}, F(s0)},
    {{"s_min", "1", 0, 1, 0, 0.01, "stimulation floor"}, F(s_min)},
    {{"s_max", "1", 0, 1, 1, 1.0, "stimulation ceiling (>= s_min)"}, F(s_max)},
    {{"g_f", "1", 0, 100, 0, 1.2, "reflex force gain"}, F(g_f)},
    {{"f0", "1", -10, 10, 0, 0.05, "reflex force threshold (F/Fmax)"}, F(f0)},
    {{"g_l", "1", 0, 100, 0, 0.5, "reflex length gain"}, F(g_l)},
    {{"l0", "1", -10, 10, 0, 1.0, "reflex length threshold (l_CE/l_opt)"}, F(l0)},
    {{"g_v", "1", 0, 100, 0, 0.5, "reflex velocity gain"}, F(g_v)},
    {{"v0", "1", -10, 10, 0, 0.0, "reflex velocity threshold (shortening speed/v_max)"}, F(v0)},
    {{"delay", "s", 0, 1, 0, 0.020, "reflex delay (below (HW_PROS_DELAY_MAX - 1)·dt)"}, F(delay)},
    {{"k_ad", "N*m/rad", 0, 1e4, 0, 38.91, "dorsiflexor spring emulated from heel strike"}, F(k_ad)},
    {{"kp", "N*m/rad", 0, 1e4, 0, 5.0, "swing PD stiffness"}, F(kp)},
    {{"kd", "N*m*s/rad", 0, 1e3, 0, 0.3, "swing PD damping"}, F(kd)},
    {{"theta_pd", "rad", -1.5, 1.5, 0, 0.0, "swing PD equilibrium ankle angle"}, F(theta_pd)},
    {{"k_ag", "N*m/rad", 0, 1e4, 0, 120, "artificial gastrocnemius spring"}, F(k_ag)},
    {{"ag_on", "1", 0, 1, 0, 1, "1: AG clutch commanded, 0: AG off (0 or 1)"}, F(ag_on)},
    {{"flex_arm", "rad/s", 0, 100, 0, 0.0, "knee flexion velocity arming the max-flexion detector"},
     F(flex_arm)},
    {{"flex_hyst", "rad", 0, 1.5, 0, 0.0,
      "knee extension past the stance peak before the max-flexion detector fires (0: at the pause)"},
     F(flex_hyst)},
    {{"flex_t_min", "s", 0, 2, 0, 0.0, "time from heel strike before the max-flexion detector fires"},
     F(flex_t_min)},
    {{"t_bounce", "s", 0, 1, 0, 0.01, "contact changes this soon after a contact event are ignored"},
     F(t_bounce)},
};
#undef F
#define NPARAM ((int)(sizeof table / sizeof table[0]))

int hw_pros_param_count(void) { return NPARAM; }

const hw_pros_param_info *hw_pros_param_info_at(int i)
{
    return i >= 0 && i < NPARAM ? &table[i].info : NULL;
}

double *hw_pros_param_field(hw_pros_params *p, int i)
{
    if (!p || i < 0 || i >= NPARAM)
        return NULL;
    return (double *)(void *)((char *)p + table[i].off);
}

static int index_of(size_t off)
{
    for (int i = 0; i < NPARAM; i++)
        if (table[i].off == off)
            return i;
    return 0;
}

hw_pros_params hw_pros_default_params(void)
{
    hw_pros_params p;
    for (int i = 0; i < NPARAM; i++)
        *hw_pros_param_field(&p, i) = table[i].info.def;
    return p;
}

int hw_pros_check(const hw_pros_params *p)
{
    if (!p)
        return 1;
    for (int i = 0; i < NPARAM; i++) {
        const hw_pros_param_info *t = &table[i].info;
        const double v = *(const double *)(const void *)((const char *)p + table[i].off);
        if (!isfinite(v) || v > t->hi || v < t->lo || (t->lo_open && v == t->lo))
            return 1 + i;
    }
    if (!(p->s_max >= p->s_min))
        return 1 + index_of(offsetof(hw_pros_params, s_max));
    if (!(p->s0 >= p->s_min && p->s0 <= p->s_max))
        return 1 + index_of(offsetof(hw_pros_params, s0));
    if (!(p->fl_c < 0))
        return 1 + index_of(offsetof(hw_pros_params, fl_c));
    if (!(p->delay / p->dt <= (double)(HW_PROS_DELAY_MAX - 2)))
        return 1 + index_of(offsetof(hw_pros_params, delay));
    if (!(p->ag_on == 0.0 || p->ag_on == 1.0))
        return 1 + index_of(offsetof(hw_pros_params, ag_on));
    return 0;
}

/* ---- the virtual AP ------------------------------------------------------------------------- */

double hw_pros_mtu_length(const hw_pros_state *st, const hw_pros_params *p, double ankle)
{
    /* dorsiflexion stretches the plantar flexor */
    return p->l_opt + st->l_s0 + p->arm * (ankle - p->theta_ref);
}

static double se_force(const hw_pros_state *st, double l_mtu, double l_ce)
{
    const double dl = l_mtu - l_ce - st->l_s0;
    return dl > 0 ? st->k_s * dl : 0.0;
}

/* f_l, F_PE and F_BE at CE length l_ce. */
static void balance(const hw_pros_params *p, double l_ce, double *fl, double *fpe, double *fbe)
{
    const double x = (l_ce - p->l_opt) / (p->l_opt * p->w);
    const double ax = fabs(x);
    *fl = exp(p->fl_c * ax * ax * ax);
    *fpe = l_ce > p->l_opt ? p->fmax * x * x : 0.0;
    const double l_min = p->l_opt * (1.0 - p->w);
    if (l_ce < l_min) {
        const double xb = (l_ce - l_min) / (p->l_opt * p->w * 0.5);
        *fbe = p->fmax * xb * xb;
    } else {
        *fbe = 0.0;
    }
}

/* f_v⁻¹(f)/v_max (lengthening +). */
static double fv_inverse_n(const hw_pros_params *p, double f)
{
    if (!(f > 0))
        return -1.0;
    if (f < 1.0)
        return (f - 1.0) / (1.0 + p->k_hill * f);
    const double N = p->n_ecc, k756 = 7.56 * p->k_hill;
    if (f <= N) {
        const double g = (f - N) / (N - 1.0);
        return (1.0 + g) / (1.0 - k756 * g);
    }
    const double s_n = (N - 1.0) / (1.0 + k756); /* df/d(v/v_max) at v = v_max */
    const double v = 1.0 + PROS_VSAT * tanh((f - N) / (s_n * PROS_VSAT));
    return v < 1.0 + PROS_VSAT ? v : 1.0 + PROS_VSAT;
}

double hw_pros_ce_velocity(const hw_pros_state *st, const hw_pros_params *p, double l_mtu, double a,
                           double l_ce, double *f_se)
{
    double fl, fpe, fbe;
    balance(p, l_ce, &fl, &fpe, &fbe);
    const double Fse = se_force(st, l_mtu, l_ce);
    if (f_se)
        *f_se = Fse;
    const double ae = a > 0 ? a : 0.0;
    double den = ae * fl * p->fmax + fpe;
    if (den < PROS_DEN_MIN * p->fmax)
        den = PROS_DEN_MIN * p->fmax;
    return st->vmax * fv_inverse_n(p, (Fse + fbe) / den);
}

/* Backward Euler for l_CE over one sample at MTU length l_mtu and activation a. */
static double ce_step(const hw_pros_state *st, const hw_pros_params *p, double l_mtu, double a)
{
    const double l0 = st->l_ce, h = p->dt;
    double lo = l0 - h * st->vmax, hi = l0 + h * (1.0 + PROS_VSAT) * st->vmax;
    const double floor_l = 1e-6 * p->l_opt;
    if (lo < floor_l)
        lo = floor_l;
    if (hi <= lo)
        hi = lo + h * st->vmax;
#define G(l) ((l) - l0 - h * hw_pros_ce_velocity(st, p, l_mtu, a, (l), NULL))
    double glo = G(lo), ghi = G(hi);
    if (!(glo < 0))
        return lo;
    if (!(ghi > 0))
        return hi;
    double x = lo;
    int side = 0;
    const double tol = 1e-13 * p->l_opt;
    for (int it = 0; it < PROS_ITER; it++) {
        x = (lo * ghi - hi * glo) / (ghi - glo);
        if (!(x > lo && x < hi))
            x = 0.5 * (lo + hi);
        const double gx = G(x);
        if (gx == 0 || hi - lo < tol)
            break;
        if (gx < 0) {
            lo = x;
            glo = gx;
            if (side == -1)
                ghi *= 0.5;
            side = -1;
        } else {
            hi = x;
            ghi = gx;
            if (side == 1)
                glo *= 0.5;
            side = 1;
        }
        if (fabs(gx) < tol)
            break;
    }
#undef G
    return x;
}

/* Static equilibrium CE length at MTU length l_mtu and activation a (bisection). */
static double ce_equilibrium(const hw_pros_state *st, const hw_pros_params *p, double l_mtu, double a)
{
    double lo = 1e-6 * p->l_opt, hi = l_mtu - st->l_s0;
    if (!(hi > lo))
        return p->l_opt; /* the tendon is slack at every CE length */
    for (int it = 0; it < 200 && hi - lo > 1e-15 * p->l_opt; it++) {
        const double mid = 0.5 * (lo + hi);
        double fl, fpe, fbe;
        balance(p, mid, &fl, &fpe, &fbe);
        const double g = se_force(st, l_mtu, mid) + fbe - a * p->fmax * fl - fpe;
        if (g > 0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static void push_signals(hw_pros_state *st, const hw_pros_params *p, double f_se)
{
    st->head = (st->head + 1) % HW_PROS_DELAY_MAX;
    st->hist[st->head][0] = f_se / p->fmax;
    st->hist[st->head][1] = st->l_ce / p->l_opt;
    st->hist[st->head][2] = -st->v_ce / st->vmax; /* shortening + */
    if (st->filled < HW_PROS_DELAY_MAX)
        st->filled++;
}

/* Signal j at delay d_steps samples, linear between samples. */
static double delayed(const hw_pros_state *st, int j)
{
    const double d = st->d_steps;
    const int i0 = (int)floor(d);
    const double fr = d - (double)i0;
    const int a = (st->head - i0 + 2 * HW_PROS_DELAY_MAX) % HW_PROS_DELAY_MAX;
    const int b = (a - 1 + HW_PROS_DELAY_MAX) % HW_PROS_DELAY_MAX;
    const double xa = st->hist[a][j];
    return fr > 0 ? xa + fr * (st->hist[b][j] - xa) : xa;
}

/* ---- the controller ------------------------------------------------------------------------- */

int hw_pros_init(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in0)
{
    const int bad = hw_pros_check(p);
    if (bad || !st || !in0)
        return bad ? bad : 1;
    *st = (hw_pros_state){0};
    st->e_act = exp(-p->dt / p->tau);
    st->vmax = p->v_max * p->l_opt;
    st->k_s = p->k_tendon > 0 ? 1.0 / (1.0 / p->k_se + 1.0 / p->k_tendon) : p->k_se;
    st->l_s0 = p->l_slack + p->l_tendon;
    st->d_steps = p->delay / p->dt;
    st->a = st->stim = p->s0;
    st->l_ce = ce_equilibrium(st, p, hw_pros_mtu_length(st, p, in0->ankle), st->a);
    st->v_ce = 0.0;
    const double f = se_force(st, hw_pros_mtu_length(st, p, in0->ankle), st->l_ce);
    st->head = HW_PROS_DELAY_MAX - 1;
    for (int i = 0; i < HW_PROS_DELAY_MAX; i++)
        push_signals(st, p, f);
    st->on_ground = in0->heel || in0->toe;
    st->k_contact = -(long)(p->t_bounce / p->dt) - 1;
    st->k_hs = -(long)(p->flex_t_min / p->dt) - 1; /* a start in stance: heel strike long past */
    if (st->on_ground) {
        st->ankle_state = in0->heel && in0->toe ? HW_PROS_A2 : HW_PROS_A1;
        st->ag_state = HW_PROS_K1;
        st->ad_on = st->ankle_state == HW_PROS_A1;
        st->ad_theta0 = in0->ankle;
    } else {
        st->ankle_state = HW_PROS_A3;
        st->ag_state = HW_PROS_K3;
    }
    return 0;
}

void hw_pros_step(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in, hw_pros_out *out)
{
    int ev = 0;
    const long k = st->k;
    /* 1. the virtual AP at this sample */
    const double l_mtu = hw_pros_mtu_length(st, p, in->ankle);
    if (k > 0) {
        st->a = st->stim + (st->a - st->stim) * st->e_act;
        const double l_new = ce_step(st, p, l_mtu, st->a);
        st->v_ce = (l_new - st->l_ce) / p->dt;
        st->l_ce = l_new;
    }
    const double f_se = se_force(st, l_mtu, st->l_ce);
    if (k > 0)
        push_signals(st, p, f_se);

    /* 2. contact events, with the bounce rule */
    const int raw = in->heel || in->toe;
    if (raw != st->on_ground && (double)(k - st->k_contact) * p->dt >= p->t_bounce) {
        st->on_ground = raw;
        st->k_contact = k;
        ev |= raw ? HW_PROS_EV_HS : HW_PROS_EV_TO;
    }
    /* 3. the ankle machine (HS and FF may fall in one sample: A3 → A1 → A2) */
    if ((ev & HW_PROS_EV_HS) && st->ankle_state == HW_PROS_A3) {
        st->ankle_state = HW_PROS_A1;
        st->ad_on = 1;
        st->ad_stretched = 0;
        st->ad_theta0 = in->ankle;
        st->ag_state = HW_PROS_K1;
        st->ag_armed = 0;
        st->k_hs = k;
    }
    if (st->ankle_state == HW_PROS_A1 && st->on_ground && in->heel && in->toe) {
        st->ankle_state = HW_PROS_A2;
        ev |= HW_PROS_EV_FF;
    }
    if (ev & HW_PROS_EV_TO) {
        st->ankle_state = HW_PROS_A3;
        if (st->ag_state != HW_PROS_K3) {
            if (st->ag_state == HW_PROS_K2)
                ev |= HW_PROS_EV_AG_OFF;
            st->ag_state = HW_PROS_K3;
        }
    }
    /* 4. the dorsiflexor spring: pull-only, released when its stretch falls back to zero */
    double tau_ad = 0.0;
    if (st->ad_on) {
        const double s = st->ad_theta0 - in->ankle; /* plantarflexion stretches it */
        if (s > 0) {
            st->ad_stretched = 1;
            tau_ad = -p->k_ad * s;
        } else if (st->ad_stretched) {
            st->ad_on = 0;
            ev |= HW_PROS_EV_AD_OFF;
        }
    }
    /* 5. the AG machine */
    double tau_ag = 0.0; /* the spring's torque were the clutch engaged (0 with the AG off) */
    if (st->ag_state == HW_PROS_K1 && st->on_ground) {
        if (in->knee_vel > p->flex_arm) {
            if (!st->ag_armed)
                st->ag_peak = in->knee;
            st->ag_armed = 1;
        }
        if (st->ag_armed && in->knee > st->ag_peak)
            st->ag_peak = in->knee;
        if (st->ag_armed && in->knee_vel <= 0 && in->knee <= st->ag_peak - p->flex_hyst &&
            (double)(k - st->k_hs) * p->dt >= p->flex_t_min) {
            st->ag_state = HW_PROS_K2;
            st->ag_theta0 = in->knee;
            st->ag_stretched = 0;
            ev |= HW_PROS_EV_MAXFLEX;
        }
    }
    if (st->ag_state == HW_PROS_K2) {
        const double s = st->ag_theta0 - in->knee; /* knee extension stretches it */
        if (s > 0) {
            st->ag_stretched = 1;
            tau_ag = p->ag_on != 0.0 ? p->k_ag * s : 0.0;
        } else if (st->ag_stretched) {
            st->ag_state = HW_PROS_K3;
            ev |= HW_PROS_EV_AG_OFF;
        }
    }
    /* 6. the stimulation held until the next sample: Eq. 3.5 in A2, s0 otherwise */
    double S = p->s0;
    if (st->ankle_state == HW_PROS_A2) {
        const double fd = delayed(st, 0), ld = delayed(st, 1), vd = delayed(st, 2);
        if (fd > p->f0)
            S += p->g_f * fd;
        if (ld > p->l0)
            S += p->g_l * ld;
        if (vd > p->v0)
            S += p->g_v * vd;
    }
    if (!(S >= p->s_min))
        S = p->s_min;
    if (S > p->s_max)
        S = p->s_max;
    st->stim = S;
    /* 7. the commands */
    const double tau_ap = p->arm * f_se;
    const double tau_pd =
        st->ankle_state == HW_PROS_A3 ? p->kp * (in->ankle - p->theta_pd) + p->kd * in->ankle_vel : 0.0;
    out->tau_ap = tau_ap;
    out->tau_ad = tau_ad;
    out->tau_pd = tau_pd;
    out->tau_ag = tau_ag;
    out->torque = tau_ap + tau_ad + tau_pd;
    out->clutch = st->ag_state == HW_PROS_K2 && p->ag_on != 0.0;
    out->ankle_state = st->ankle_state;
    out->ag_state = st->ag_state;
    out->events = ev;
    out->stim = S;
    out->act = st->a;
    out->f_ap = f_se;
    out->l_ce = st->l_ce;
    out->v_ce = st->v_ce;
    st->k = k + 1;
}

void hw_pros_run(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in, hw_pros_out *out,
                 int n)
{
    for (int i = 0; i < n; i++)
        hw_pros_step(st, p, &in[i], &out[i]);
}
