/* hillwalk — penalty ground contact laws (GH2010 with stick/slip events; Hunt–Crossley with smooth
 * Stribeck-like friction).  See contact/contact.h for the laws and the event design. */
#include "contact/contact.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TAU_G 1.0 /* s: time scale that makes the two terms of the contact measure g0 comparable */

hw_gh2010_ground hw_gh2010_ground_default(double mass, double g)
{
    hw_gh2010_ground p;
    p.k_y = mass * g / 0.01;
    p.v_y = 0.03;
    p.k_x = mass * g / 0.1;
    p.v_x = 0.03;
    p.mu_stick = 0.9;
    p.mu_slide = 0.8;
    p.v_stick = 0.01;
    return p;
}

hw_gh2010_ground hw_pressure_sheet_default(double m_hat, double g)
{
    hw_gh2010_ground p = hw_gh2010_ground_default(m_hat, g);
    p.k_y = m_hat * g / 0.005;
    p.v_y = 0.5;
    return p;
}

hw_hunt_crossley hw_hunt_crossley_default(double mass, double g)
{
    hw_hunt_crossley p;
    p.n = 1.5;
    p.k = mass * g / pow(0.01, p.n);
    p.c = 1.0;
    p.mu_s = 0.9;
    p.mu_d = 0.8;
    p.v_t = 0.01;
    p.v_s = 0.05;
    return p;
}

void hw_contact_model_init(hw_contact_model *m)
{
    memset(m, 0, sizeof *m);
    hw_terrain_init(&m->terrain);
}

int hw_contact_foot(hw_contact_model *m, const char *name)
{
    for (int i = 0; i < m->nfoot; i++)
        if (strcmp(m->foot_name[i], name) == 0)
            return i;
    if (m->nfoot >= HW_CONTACT_MAX_FEET)
        return HW_ERR_LIMIT;
    snprintf(m->foot_name[m->nfoot], HW_NAME_MAX, "%s", name);
    return m->nfoot++;
}

int hw_contact_add_point(hw_contact_model *m, const char *name, int point, int body, const double r[2],
                         int foot, hw_contact_law law, const hw_gh2010_ground *gh,
                         const hw_hunt_crossley *hc)
{
    if (m->n >= HW_CONTACT_MAX)
        return HW_ERR_LIMIT;
    hw_contact_point *p = &m->pt[m->n];
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name ? name : "");
    p->point = point;
    p->body = body;
    p->r[0] = r ? r[0] : 0.0;
    p->r[1] = r ? r[1] : 0.0;
    p->foot = foot;
    p->law = law;
    p->gh = gh ? *gh : hw_gh2010_ground_default(80.0, 9.81);
    p->hc = hc ? *hc : hw_hunt_crossley_default(80.0, 9.81);
    return m->n++;
}

static double sgn(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

static int finite4(const double pos[2], const double vel[2])
{
    return isfinite(pos[0]) && isfinite(pos[1]) && isfinite(vel[0]) && isfinite(vel[1]);
}

/* GH2010 vertical force (≥ 0). */
static double gh_fy(const hw_gh2010_ground *p, double d, double ydot)
{
    if (d <= 0.0)
        return 0.0;
    double f = 1.0 - ydot / p->v_y;
    return f > 0.0 ? p->k_y * d * f : 0.0;
}

/* GH2010 stiction spring force (relaxation form, never pulling away from the anchor). */
static double gh_fx_stick(const hw_gh2010_ground *p, double dx, double xdot)
{
    double f = 1.0 + sgn(dx) * xdot / p->v_x;
    return f > 0.0 ? -p->k_x * dx * f : 0.0;
}

static double hc_fy(const hw_hunt_crossley *p, double d, double ydot)
{
    if (d <= 0.0)
        return 0.0;
    /* d^1.5 (Hertz) without pow(): 5× cheaper, same value to rounding */
    const double dn = p->n == 1.5 ? d * sqrt(d) : pow(d, p->n);
    double f = p->k * dn * (1.0 - 1.5 * p->c * ydot); /* ḋ = −ẏ */
    return f > 0.0 ? f : 0.0;
}

static double hc_mu(const hw_hunt_crossley *p, double v)
{
    double r = v / p->v_s;
    return (p->mu_d + (p->mu_s - p->mu_d) * exp(-r * r)) * tanh(v / p->v_t);
}

hw_ground_at hw_contact_ground_at(const hw_contact_model *m, double x)
{
    hw_ground_at g = {m->ground_y, 1.0, 0.0};
    if (!hw_terrain_active(&m->terrain))
        return g;
    double dh;
    g.h = m->ground_y + hw_terrain_height(&m->terrain, x, &dh);
    if (dh != 0.0) {
        g.c = 1.0 / sqrt(1.0 + dh * dh);
        g.s = dh * g.c;
    }
    return g;
}

double hw_contact_height_above(const hw_contact_model *m, const double pos[2])
{
    return pos[1] - hw_contact_ground_at(m, pos[0]).h;
}

/* The point in the surface's local frame: penetration d along the normal, normal speed vn
 * (outward +) and tangential speed vt.  Level ground: the world's components, unrotated. */
static void to_local(const hw_ground_at *g, const double pos[2], const double vel[2], double *d,
                     double *vn, double *vt)
{
    if (g->s == 0.0) {
        *d = g->h - pos[1];
        *vn = vel[1];
        *vt = vel[0];
        return;
    }
    *d = (g->h - pos[1]) * g->c;
    *vn = g->c * vel[1] - g->s * vel[0];
    *vt = g->c * vel[0] + g->s * vel[1];
}

/* Stretch of the stiction spring along the tangent. */
static double stick_stretch(const hw_ground_at *g, const hw_contact_point_state *st,
                            const double pos[2])
{
    if (g->s == 0.0)
        return pos[0] - st->anchor;
    return (pos[0] - st->anchor) * g->c + (pos[1] - st->anchor_y) * g->s;
}

/* World force of the tangential and normal components. */
static void to_world(const hw_ground_at *g, double ft, double fn, double f[2])
{
    if (g->s == 0.0) {
        f[0] = ft;
        f[1] = fn;
        return;
    }
    f[0] = ft * g->c - fn * g->s;
    f[1] = ft * g->s + fn * g->c;
}

static hw_ground_at level(double ground_y)
{
    hw_ground_at g = {ground_y, 1.0, 0.0};
    return g;
}

int hw_contact_point_force_on(const hw_contact_point *p, const hw_contact_point_state *st,
                              const hw_ground_at *g, const double pos[2], const double vel[2],
                              double f[2])
{
    f[0] = f[1] = 0.0;
    if (!finite4(pos, vel))
        return 1;
    double d, vn, vt, ft = 0.0, fn;
    to_local(g, pos, vel, &d, &vn, &vt);
    if (p->law == HW_CONTACT_HUNT_CROSSLEY) {
        fn = hc_fy(&p->hc, d, vn);
        if (fn > 0.0)
            ft = -hc_mu(&p->hc, vt) * fn;
        else
            return 0;
        to_world(g, ft, fn, f);
        return 0;
    }
    if (st->mode == HW_CONTACT_AIR)
        return 0;
    fn = gh_fy(&p->gh, d, vn);
    if (p->law == HW_CONTACT_SHEET)
        ft = 0.0;
    else if (st->mode == HW_CONTACT_STICK)
        ft = gh_fx_stick(&p->gh, stick_stretch(g, st, pos), vt);
    else
        ft = -p->gh.mu_slide * fn * (double)st->dir;
    to_world(g, ft, fn, f);
    return 0;
}

int hw_contact_point_force(const hw_contact_point *p, const hw_contact_point_state *st, double ground_y,
                           const double pos[2], const double vel[2], double f[2])
{
    hw_ground_at g = level(ground_y);
    return hw_contact_point_force_on(p, st, &g, pos, vel, f);
}

double hw_contact_point_normal_force_on(const hw_contact_point *p, const hw_ground_at *g,
                                        const double pos[2], const double vel[2])
{
    if (!finite4(pos, vel))
        return 0.0;
    double d, vn, vt;
    to_local(g, pos, vel, &d, &vn, &vt);
    return p->law == HW_CONTACT_HUNT_CROSSLEY ? hc_fy(&p->hc, d, vn) : gh_fy(&p->gh, d, vn);
}

double hw_contact_point_normal_force(const hw_contact_point *p, double ground_y, const double pos[2],
                                     const double vel[2])
{
    hw_ground_at g = level(ground_y);
    return hw_contact_point_normal_force_on(p, &g, pos, vel);
}

void hw_contact_point_roots_on(const hw_contact_point *p, const hw_contact_point_state *st,
                               const hw_ground_at *gr, const double pos[2], const double vel[2],
                               double g[3])
{
    g[0] = g[1] = g[2] = 1.0;
    if (!finite4(pos, vel))
        return;
    double d, vn, vt;
    to_local(gr, pos, vel, &d, &vn, &vt);
    if (p->law == HW_CONTACT_HUNT_CROSSLEY) {
        g[0] = d; /* reporting only: AIR/CONTACT flag */
        return;
    }
    const double v2 = TAU_G * (p->gh.v_y - vn);
    g[0] = d < v2 ? d : v2;
    if (p->law == HW_CONTACT_SHEET)
        return;
    if (st->mode == HW_CONTACT_STICK) {
        double fy = gh_fy(&p->gh, d, vn);
        double fx = gh_fx_stick(&p->gh, stick_stretch(gr, st, pos), vt);
        g[1] = fabs(fx) - p->gh.mu_stick * fy - HW_CONTACT_EPS_F;
    } else if (st->mode == HW_CONTACT_SLIP) {
        g[1] = (double)st->dir * vt - p->gh.v_stick;
        g[2] = (double)st->dir * vt + HW_CONTACT_EPS_V;
    }
}

void hw_contact_point_roots(const hw_contact_point *p, const hw_contact_point_state *st,
                            double ground_y, const double pos[2], const double vel[2], double g[3])
{
    hw_ground_at gr = level(ground_y);
    hw_contact_point_roots_on(p, st, &gr, pos, vel, g);
}

/* Touch-down rule: slide if already moving at least v_stick along the surface, else stick here. */
static void touch_down(const hw_contact_point *p, hw_contact_point_state *st, const hw_ground_at *g,
                       const double pos[2], const double vel[2])
{
    double d, vn, vt;
    to_local(g, pos, vel, &d, &vn, &vt);
    if (fabs(vt) >= p->gh.v_stick) {
        st->mode = HW_CONTACT_SLIP;
        st->dir = vt > 0.0 ? 1 : -1;
    } else {
        st->mode = HW_CONTACT_STICK;
        st->anchor = pos[0];
        st->anchor_y = g->h;
        st->dir = 0;
    }
}

int hw_contact_point_handle_on(const hw_contact_point *p, hw_contact_point_state *st,
                               const hw_ground_at *g, const double pos[2], const double vel[2],
                               const int fired[3])
{
    const hw_contact_mode before = st->mode;
    if (p->law != HW_CONTACT_GH2010) { /* Hunt–Crossley, sheet: in contact or not */
        if (fired[0] > 0 && st->mode == HW_CONTACT_AIR) {
            st->mode = HW_CONTACT_STICK;
            st->n_touch++;
        } else if (fired[0] < 0 && st->mode != HW_CONTACT_AIR) {
            st->mode = HW_CONTACT_AIR;
            st->n_lift++;
        }
        return st->mode != before;
    }
    if (st->mode == HW_CONTACT_AIR) {
        if (fired[0] > 0) {
            touch_down(p, st, g, pos, vel);
            st->n_touch++;
        }
        return st->mode != before;
    }
    /* in contact: lift-off has priority over friction transitions */
    if (fired[0] < 0) {
        st->mode = HW_CONTACT_AIR;
        st->dir = 0;
        st->n_lift++;
        return 1;
    }
    if (st->mode == HW_CONTACT_STICK && fired[1] > 0) {
        double d, vn, vt;
        to_local(g, pos, vel, &d, &vn, &vt);
        double dx = stick_stretch(g, st, pos);
        st->mode = HW_CONTACT_SLIP;
        st->dir = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : (vt >= 0.0 ? 1 : -1));
        st->n_slip++;
    } else if (st->mode == HW_CONTACT_SLIP && (fired[1] < 0 || fired[2] < 0)) {
        st->mode = HW_CONTACT_STICK;
        st->anchor = pos[0];
        st->anchor_y = g->h;
        st->dir = 0;
        st->n_stick++;
    }
    return st->mode != before;
}

int hw_contact_point_handle(const hw_contact_point *p, hw_contact_point_state *st, double ground_y,
                            const double pos[2], const double vel[2], const int fired[3])
{
    hw_ground_at g = level(ground_y);
    return hw_contact_point_handle_on(p, st, &g, pos, vel, fired);
}

void hw_contact_point_state_init_on(const hw_contact_point *p, hw_contact_point_state *st,
                                    const hw_ground_at *gr, const double pos[2], const double vel[2])
{
    memset(st, 0, sizeof *st);
    double g[3];
    hw_contact_point_state air;
    memset(&air, 0, sizeof air);
    hw_contact_point_roots_on(p, &air, gr, pos, vel, g);
    if (g[0] <= 0.0)
        return;
    if (p->law != HW_CONTACT_GH2010)
        st->mode = HW_CONTACT_STICK;
    else
        touch_down(p, st, gr, pos, vel);
}

void hw_contact_point_state_init(const hw_contact_point *p, hw_contact_point_state *st,
                                 double ground_y, const double pos[2], const double vel[2])
{
    hw_ground_at g = level(ground_y);
    hw_contact_point_state_init_on(p, st, &g, pos, vel);
}

/* ---- all points ------------------------------------------------------------------------------ */

int hw_contact_num_roots(const hw_contact_model *m)
{
    return HW_CONTACT_ROOTS_PER_POINT * m->n;
}

static void point_kin(const hw_contact_point *p, const hw_skeleton *s, const hw_kin *k, double pos[2],
                      double vel[2])
{
    hw_kin_point(s, k, p->body, p->r, pos, vel);
}

void hw_contact_state_init(const hw_contact_model *m, hw_contact_state *st, const hw_skeleton *s,
                           const hw_kin *k)
{
    memset(st, 0, sizeof *st);
    for (int i = 0; i < m->n; i++) {
        double pos[2], vel[2];
        point_kin(&m->pt[i], s, k, pos, vel);
        hw_ground_at g = hw_contact_ground_at(m, pos[0]);
        hw_contact_point_state_init_on(&m->pt[i], &st->pt[i], &g, pos, vel);
    }
}

void hw_contact_totals(const hw_contact_model *m, hw_contact_out *out)
{
    double mx[HW_CONTACT_MAX_FEET] = {0}, fy[HW_CONTACT_MAX_FEET] = {0}, xs[HW_CONTACT_MAX_FEET] = {0};
    int cnt[HW_CONTACT_MAX_FEET] = {0};
    double tmx = 0.0, txs = 0.0;
    memset(out->foot_f, 0, sizeof out->foot_f);
    out->total_f[0] = out->total_f[1] = 0.0;
    for (int i = 0; i < m->n; i++) {
        const double *f = out->f[i];
        out->total_f[0] += f[0];
        out->total_f[1] += f[1];
        tmx += out->pos[i][0] * f[1];
        txs += out->pos[i][0];
        int ft = m->pt[i].foot;
        if (ft < 0 || ft >= HW_CONTACT_MAX_FEET)
            continue;
        out->foot_f[ft][0] += f[0];
        out->foot_f[ft][1] += f[1];
        mx[ft] += out->pos[i][0] * f[1];
        fy[ft] += f[1];
        xs[ft] += out->pos[i][0];
        cnt[ft]++;
    }
    for (int ft = 0; ft < HW_CONTACT_MAX_FEET; ft++) {
        out->foot_loaded[ft] = fy[ft] >= HW_CONTACT_COP_MIN;
        if (out->foot_loaded[ft])
            out->foot_cop[ft] = mx[ft] / fy[ft];
        else
            out->foot_cop[ft] = cnt[ft] ? xs[ft] / cnt[ft] : 0.0;
    }
    if (out->total_f[1] >= HW_CONTACT_COP_MIN)
        out->total_cop = tmx / out->total_f[1];
    else
        out->total_cop = m->n ? txs / m->n : 0.0;
}

int hw_contact_eval(const hw_contact_model *m, const hw_contact_state *st, const hw_skeleton *s,
                    const hw_kin *k, hw_contact_out *out, double *Q)
{
    int rc = 0;
    if (out)
        memset(out, 0, sizeof *out);
    for (int i = 0; i < m->n; i++) {
        const hw_contact_point *p = &m->pt[i];
        double pos[2], vel[2], f[2];
        point_kin(p, s, k, pos, vel);
        hw_ground_at g = hw_contact_ground_at(m, pos[0]);
        if (hw_contact_point_force_on(p, &st->pt[i], &g, pos, vel, f) != 0)
            rc = 1;
        if (Q && (f[0] != 0.0 || f[1] != 0.0))
            hw_dyn_add_point_force(s, k, p->body, p->r, f, Q);
        if (out) {
            out->f[i][0] = f[0];
            out->f[i][1] = f[1];
            out->pos[i][0] = pos[0];
            out->pos[i][1] = pos[1];
            out->power[i] = f[0] * vel[0] + f[1] * vel[1];
            if (p->law != HW_CONTACT_HUNT_CROSSLEY && st->pt[i].mode != HW_CONTACT_AIR) {
                double d, vn, vt;
                to_local(&g, pos, vel, &d, &vn, &vt);
                if (d > 0.0)
                    out->energy += 0.5 * p->gh.k_y * d * d;
                if (p->law == HW_CONTACT_GH2010 && st->pt[i].mode == HW_CONTACT_STICK) {
                    double dx = stick_stretch(&g, &st->pt[i], pos);
                    out->energy += 0.5 * p->gh.k_x * dx * dx;
                }
            }
        }
    }
    if (out)
        hw_contact_totals(m, out);
    return rc;
}

void hw_contact_roots(const hw_contact_model *m, const hw_contact_state *st, const hw_skeleton *s,
                      const hw_kin *k, double *g)
{
    for (int i = 0; i < m->n; i++) {
        double pos[2], vel[2];
        point_kin(&m->pt[i], s, k, pos, vel);
        hw_ground_at gr = hw_contact_ground_at(m, pos[0]);
        hw_contact_point_roots_on(&m->pt[i], &st->pt[i], &gr, pos, vel, g + 3 * i);
    }
}

int hw_contact_handle(const hw_contact_model *m, hw_contact_state *st, const hw_skeleton *s,
                      const hw_kin *k, const int *fired)
{
    int changed = 0;
    for (int i = 0; i < m->n; i++) {
        const int *fi = fired + 3 * i;
        if (!fi[0] && !fi[1] && !fi[2])
            continue;
        double pos[2], vel[2];
        point_kin(&m->pt[i], s, k, pos, vel);
        hw_ground_at g = hw_contact_ground_at(m, pos[0]);
        changed += hw_contact_point_handle_on(&m->pt[i], &st->pt[i], &g, pos, vel, fi);
    }
    return changed;
}

int hw_contact_law_parse(const char *name, hw_contact_law *law)
{
    if (strcmp(name, "gh2010") == 0)
        *law = HW_CONTACT_GH2010;
    else if (strcmp(name, "hunt_crossley") == 0)
        *law = HW_CONTACT_HUNT_CROSSLEY;
    else if (strcmp(name, "sheet") == 0)
        *law = HW_CONTACT_SHEET;
    else
        return HW_ERR_NOTFOUND;
    return HW_OK;
}

const char *hw_contact_law_name(hw_contact_law law)
{
    return law == HW_CONTACT_HUNT_CROSSLEY ? "hunt_crossley" : law == HW_CONTACT_SHEET ? "sheet" : "gh2010";
}

const char *hw_contact_mode_name(hw_contact_mode mode)
{
    switch (mode) {
    case HW_CONTACT_STICK:
        return "stick";
    case HW_CONTACT_SLIP:
        return "slip";
    default:
        return "air";
    }
}
