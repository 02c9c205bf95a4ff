/* hillwalk — planar rigid-body tree: kinematics and dynamics (model-file loader: core/body_load.c).
 *
 * Planar spatial algebra (Featherstone, "Rigid Body Dynamics Algorithms", 2008, §2.16 planar
 * vectors).  A motion vector is (ω, vx, vy): angular velocity and the velocity of the body-fixed point
 * that is at the reference point O at this instant; a force vector is (n, fx, fy): moment about O and
 * force.  All vectors are in world coordinates about one reference point O, chosen at each call as the
 * base origin's current position (a fixed point of space that coincides with it now; the results M,
 * h, Q do not depend on the choice, but small coordinates keep round-off small far from the world
 * origin).  In these coordinates:
 *   - revolute joint at world point p (relative to O): S = (1, p_y, −p_x);
 *   - base: S_x = (0, 1, 0), S_y = (0, 0, 1), S_θ = (1, 0, 0) (the base origin is O);
 *   - spatial inertia of a body (mass m, COM c relative to O, inertia I_c about the COM) is fixed by
 *     4 numbers (I_O = I_c + m|c|², m, h = m c):  I·v = (I_O ω − h_y v_x + h_x v_y, m v_x − h_y ω,
 *     m v_y + h_x ω);
 *   - v ×m u = (0, v_y u_ω − ω u_y, −v_x u_ω + ω u_x);  v ×f f = (−v_y f_x + v_x f_y, −ω f_y, ω f_x).
 * Gravity enters RNEA as a fictitious upward base acceleration (0, 0, g).
 *
 * Coordinates: q = (x, y, θ_0, q_1 .. q_{nb−1}); body i > 0 uses coordinate i + 2. */
#include "core/body.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- building ----------------------------------------------------------------------------------- */

void hw_skeleton_init(hw_skeleton *s)
{
    HW_ASSERT(s != NULL);
    memset(s, 0, sizeof *s);
    s->nq = 2;
    s->gravity = 9.81;
}

static int finite2(const double v[2]) { return isfinite(v[0]) && isfinite(v[1]); }

static int name_ok(const char *name)
{
    return name != NULL && name[0] != '\0' && strlen(name) < HW_NAME_MAX;
}

int hw_skeleton_add_body(hw_skeleton *s, const hw_body_def *def)
{
    HW_ASSERT(s != NULL && def != NULL);
    if (s->nb >= HW_MAX_BODIES)
        return HW_ERR_LIMIT;
    if (!name_ok(def->name) || hw_skeleton_body_index(s, def->name) >= 0)
        return HW_ERR_INVALID;
    if (s->nb == 0 ? def->parent != -1 : (def->parent < 0 || def->parent >= s->nb))
        return HW_ERR_INVALID;
    if (s->nb > 0 && (!name_ok(def->joint_name) || hw_skeleton_q_index(s, def->joint_name) >= 0))
        return HW_ERR_INVALID;
    if (!(def->mass > 0) || !isfinite(def->mass) || !(def->inertia > 0) || !isfinite(def->inertia) ||
        !finite2(def->com) || !finite2(def->joint) || !isfinite(def->joint_offset))
        return HW_ERR_INVALID;
    if (s->nb > 0 && def->joint_sign != 1.0 && def->joint_sign != -1.0)
        return HW_ERR_INVALID;
    int i = s->nb++;
    s->body[i] = *def;
    if (i == 0) {
        s->body[0].joint[0] = s->body[0].joint[1] = 0.0;
        s->body[0].joint_sign = 1.0;
        s->body[0].joint_offset = 0.0;
        s->body[0].joint_name[0] = '\0';
    }
    s->nq = s->nb + 2;
    return i;
}

int hw_skeleton_add_point(hw_skeleton *s, const char *name, int body, double rx, double ry)
{
    HW_ASSERT(s != NULL);
    if (s->np >= HW_MAX_POINTS)
        return HW_ERR_LIMIT;
    if (!name_ok(name) || hw_skeleton_point_index(s, name) >= 0 || body < 0 || body >= s->nb ||
        !isfinite(rx) || !isfinite(ry))
        return HW_ERR_INVALID;
    hw_point_def *p = &s->point[s->np];
    memset(p, 0, sizeof *p);
    strcpy(p->name, name);
    p->body = body;
    p->r[0] = rx;
    p->r[1] = ry;
    return s->np++;
}

int hw_skeleton_body_index(const hw_skeleton *s, const char *name)
{
    for (int i = 0; name != NULL && i < s->nb; i++)
        if (strcmp(s->body[i].name, name) == 0)
            return i;
    return -1;
}

int hw_skeleton_point_index(const hw_skeleton *s, const char *name)
{
    for (int i = 0; name != NULL && i < s->np; i++)
        if (strcmp(s->point[i].name, name) == 0)
            return i;
    return -1;
}

int hw_skeleton_q_index(const hw_skeleton *s, const char *joint_name)
{
    if (joint_name == NULL)
        return -1;
    if (strcmp(joint_name, "x") == 0)
        return 0;
    if (strcmp(joint_name, "y") == 0)
        return 1;
    if (strcmp(joint_name, "theta") == 0)
        return 2;
    for (int i = 1; i < s->nb; i++)
        if (strcmp(s->body[i].joint_name, joint_name) == 0)
            return i + 2;
    return -1;
}

int hw_skeleton_coord_index(const hw_skeleton *s, const char *key, char *name, int *deg)
{
    char buf[HW_NAME_MAX + 8];
    if (name == NULL)
        name = buf;
    snprintf(name, HW_NAME_MAX + 8, "%s", key);
    size_t L = strlen(name);
    *deg = L > 4 && strcmp(name + L - 4, "_deg") == 0;
    if (*deg)
        name[L - 4] = '\0';
    return hw_skeleton_q_index(s, name);
}

int hw_skeleton_validate(const hw_skeleton *s, char *err, size_t n)
{
    if (s == NULL || s->nb < 1)
        return hw_errorf(err, n, HW_ERR_INVALID, "skeleton has no bodies; expected at least a base");
    if (s->nb > HW_MAX_BODIES || s->np < 0 || s->np > HW_MAX_POINTS)
        return hw_errorf(err, n, HW_ERR_LIMIT, "skeleton exceeds %d bodies or %d points",
                         HW_MAX_BODIES, HW_MAX_POINTS);
    if (s->nq != s->nb + 2)
        return hw_errorf(err, n, HW_ERR_INVALID, "nq = %d but %d bodies; expected nq = nb + 2", s->nq,
                         s->nb);
    if (!isfinite(s->gravity))
        return hw_errorf(err, n, HW_ERR_NONFINITE, "gravity is not finite");
    for (int i = 0; i < s->nb; i++) {
        const hw_body_def *b = &s->body[i];
        if (i == 0 ? b->parent != -1 : (b->parent < 0 || b->parent >= i))
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "body '%s': parent %d; expected -1 for body 0, an earlier body otherwise",
                             b->name, b->parent);
        if (!(b->mass > 0) || !isfinite(b->mass))
            return hw_errorf(err, n, HW_ERR_INVALID, "body '%s': mass %g; expected a finite mass > 0",
                             b->name, b->mass);
        if (!(b->inertia > 0) || !isfinite(b->inertia))
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "body '%s': inertia %g; expected a finite inertia > 0", b->name,
                             b->inertia);
        if (!finite2(b->com) || !finite2(b->joint) || !isfinite(b->joint_offset))
            return hw_errorf(err, n, HW_ERR_NONFINITE, "body '%s': non-finite geometry", b->name);
        if (i > 0 && b->joint_sign != 1.0 && b->joint_sign != -1.0)
            return hw_errorf(err, n, HW_ERR_INVALID, "body '%s': joint sign %g; expected +1 or -1",
                             b->name, b->joint_sign);
    }
    for (int i = 0; i < s->np; i++) {
        const hw_point_def *p = &s->point[i];
        if (p->body < 0 || p->body >= s->nb)
            return hw_errorf(err, n, HW_ERR_INVALID, "point '%s': body %d; expected 0..%d", p->name,
                             p->body, s->nb - 1);
        if (!finite2(p->r))
            return hw_errorf(err, n, HW_ERR_NONFINITE, "point '%s': non-finite position", p->name);
    }
    if (!hw_all_finite(s->q0, s->nq) || !hw_all_finite(s->qd0, s->nq))
        return hw_errorf(err, n, HW_ERR_NONFINITE, "initial state is not finite");
    return HW_OK;
}

/* ---- kinematics --------------------------------------------------------------------------------- */

void hw_kin_update(const hw_skeleton *s, const double *q, const double *qd, hw_kin *k)
{
    const int nb = s->nb, nq = s->nq;
    memcpy(k->q, q, (size_t)nq * sizeof *q);
    k->angle[0] = q[2];
    k->origin[0][0] = q[0];
    k->origin[0][1] = q[1];
    const double th = q[2]; /* one load: the stores below may alias q, which kept GCC from
                                 pairing cos and sin into one sincos (same values, glibc) */
    k->cs[0][0] = cos(th);
    k->cs[0][1] = sin(th);
    for (int i = 1; i < nb; i++) {
        const int p = s->body[i].parent;
        const double c = k->cs[p][0], sn = k->cs[p][1];
        const double *j = s->body[i].joint;
        const double rx = c * j[0] - sn * j[1], ry = sn * j[0] + c * j[1];
        k->origin[i][0] = k->origin[p][0] + rx;
        k->origin[i][1] = k->origin[p][1] + ry;
        k->angle[i] = k->angle[p] + q[i + 2];
        k->cs[i][0] = cos(k->angle[i]);
        k->cs[i][1] = sin(k->angle[i]);
    }
    hw_kin_update_velocities(s, qd, k);
}

void hw_kin_update_velocities(const hw_skeleton *s, const double *qd, hw_kin *k)
{
    const int nb = s->nb;
    memcpy(k->qd, qd, (size_t)s->nq * sizeof *qd);
    k->omega[0] = qd[2];
    k->vorigin[0][0] = qd[0];
    k->vorigin[0][1] = qd[1];
    for (int i = 1; i < nb; i++) {
        const int p = s->body[i].parent;
        const double c = k->cs[p][0], sn = k->cs[p][1], w = k->omega[p];
        const double *j = s->body[i].joint;
        const double rx = c * j[0] - sn * j[1], ry = sn * j[0] + c * j[1];
        k->vorigin[i][0] = k->vorigin[p][0] - w * ry;
        k->vorigin[i][1] = k->vorigin[p][1] + w * rx;
        k->omega[i] = w + qd[i + 2];
    }
}

/* World offset R_b·r of a body-frame vector. */
static void rotate(const hw_kin *k, int b, const double r[2], double out[2])
{
    const double c = k->cs[b][0], sn = k->cs[b][1];
    out[0] = c * r[0] - sn * r[1];
    out[1] = sn * r[0] + c * r[1];
}

void hw_kin_point(const hw_skeleton *s, const hw_kin *k, int b, const double r[2], double pos[2],
                  double vel[2])
{
    HW_ASSERT(b >= 0 && b < s->nb);
    (void)s;
    double d[2];
    rotate(k, b, r, d);
    const double w = k->omega[b];
    if (pos != NULL) {
        pos[0] = k->origin[b][0] + d[0];
        pos[1] = k->origin[b][1] + d[1];
    }
    if (vel != NULL) {
        vel[0] = k->vorigin[b][0] - w * d[1];
        vel[1] = k->vorigin[b][1] + w * d[0];
    }
}

void hw_kin_point_jacobian(const hw_skeleton *s, const hw_kin *k, int b, const double r[2], double *J)
{
    HW_ASSERT(b >= 0 && b < s->nb);
    const int nq = s->nq;
    double p[2];
    hw_kin_point(s, k, b, r, p, NULL);
    memset(J, 0, 2 * (size_t)nq * sizeof *J);
    J[0] = 1.0;
    J[nq + 1] = 1.0;
    /* a rotation about the pivot o moves p by ẑ × (p − o) per radian */
    for (int j = b; j >= 0; j = s->body[j].parent) {
        const int col = j == 0 ? 2 : j + 2;
        J[col] = -(p[1] - k->origin[j][1]);
        J[nq + col] = p[0] - k->origin[j][0];
    }
}

/* World COM position and velocity of body i. */
static void body_com(const hw_skeleton *s, const hw_kin *k, int i, double c[2], double v[2])
{
    hw_kin_point(s, k, i, s->body[i].com, c, v);
}

double hw_kin_com(const hw_skeleton *s, const hw_kin *k, double com[2], double vcom[2])
{
    double m = 0, cx = 0, cy = 0, vx = 0, vy = 0;
    for (int i = 0; i < s->nb; i++) {
        double c[2], v[2];
        const double mi = s->body[i].mass;
        body_com(s, k, i, c, v);
        m += mi;
        cx += mi * c[0];
        cy += mi * c[1];
        vx += mi * v[0];
        vy += mi * v[1];
    }
    if (com != NULL) {
        com[0] = cx / m;
        com[1] = cy / m;
    }
    if (vcom != NULL) {
        vcom[0] = vx / m;
        vcom[1] = vy / m;
    }
    return m;
}

double hw_kin_kinetic_energy(const hw_skeleton *s, const hw_kin *k)
{
    double T = 0;
    for (int i = 0; i < s->nb; i++) {
        double c[2], v[2];
        body_com(s, k, i, c, v);
        T += 0.5 * s->body[i].mass * (v[0] * v[0] + v[1] * v[1]) +
             0.5 * s->body[i].inertia * k->omega[i] * k->omega[i];
    }
    return T;
}

double hw_kin_potential_energy(const hw_skeleton *s, const hw_kin *k)
{
    double V = 0;
    for (int i = 0; i < s->nb; i++) {
        double c[2];
        body_com(s, k, i, c, NULL);
        V += s->body[i].mass * s->gravity * c[1];
    }
    return V;
}

void hw_kin_momentum(const hw_skeleton *s, const hw_kin *k, double p[2], double *L_com)
{
    double C[2];
    hw_kin_com(s, k, C, NULL);
    double px = 0, py = 0, L = 0;
    for (int i = 0; i < s->nb; i++) {
        double c[2], v[2];
        const double m = s->body[i].mass;
        body_com(s, k, i, c, v);
        px += m * v[0];
        py += m * v[1];
        L += s->body[i].inertia * k->omega[i] + m * ((c[0] - C[0]) * v[1] - (c[1] - C[1]) * v[0]);
    }
    if (p != NULL) {
        p[0] = px;
        p[1] = py;
    }
    if (L_com != NULL)
        *L_com = L;
}

double hw_kin_clinical_angle(const hw_skeleton *s, const hw_kin *k, int b)
{
    HW_ASSERT(b > 0 && b < s->nb);
    return s->body[b].joint_sign * k->q[b + 2] + s->body[b].joint_offset;
}

/* ---- dynamics ----------------------------------------------------------------------------------- */

/* Planar spatial inertia about O: (I_O, m, h_x, h_y). */
typedef struct sp_inertia {
    double I, m, hx, hy;
} sp_inertia;

static void body_inertia(const hw_skeleton *s, const hw_kin *k, int i, sp_inertia *out)
{
    double d[2];
    const hw_body_def *b = &s->body[i];
    rotate(k, i, b->com, d);
    const double cx = k->origin[i][0] - k->origin[0][0] + d[0];
    const double cy = k->origin[i][1] - k->origin[0][1] + d[1];
    out->m = b->mass;
    out->hx = b->mass * cx;
    out->hy = b->mass * cy;
    out->I = b->inertia + b->mass * (cx * cx + cy * cy);
}

/* f = I·v */
static void inertia_mul(const sp_inertia *I, const double v[3], double f[3])
{
    f[0] = I->I * v[0] - I->hy * v[1] + I->hx * v[2];
    f[1] = I->m * v[1] - I->hy * v[0];
    f[2] = I->m * v[2] + I->hx * v[0];
}

/* Joint axis of body i > 0 about O: S = (1, p_y, −p_x). */
static void joint_axis(const hw_kin *k, int i, double S[3])
{
    S[0] = 1.0;
    S[1] = k->origin[i][1] - k->origin[0][1];
    S[2] = -(k->origin[i][0] - k->origin[0][0]);
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Per-call geometry shared by CRBA and RNEA: spatial inertia of each body and each joint axis about O. */
typedef struct dyn_geom {
    sp_inertia I[HW_MAX_BODIES];
    double S[HW_MAX_BODIES][3];
} dyn_geom;

static void dyn_geom_fill(const hw_skeleton *s, const hw_kin *k, dyn_geom *g)
{
    for (int i = 0; i < s->nb; i++) {
        body_inertia(s, k, i, &g->I[i]);
        if (i > 0)
            joint_axis(k, i, g->S[i]);
    }
}

/* RNEA (Featherstone Table 5.1 in planar form): Q = M q̈ + C q̇ + g (qdd NULL means zero). */
static void rnea(const hw_skeleton *s, const hw_kin *k, const dyn_geom *g, const double *qdd, double grav,
                 double *Q)
{
    const int nb = s->nb;
    double v[HW_MAX_BODIES][3], a[HW_MAX_BODIES][3], f[HW_MAX_BODIES][3];
    const double *qd = k->qd;
    const double xdd = qdd ? qdd[0] : 0.0, ydd = qdd ? qdd[1] : 0.0, tdd = qdd ? qdd[2] : 0.0;
    /* base: v = (θ̇, ẋ, ẏ) at O = base origin; a includes Ṡ_θ θ̇ = (0, ẏ θ̇, −ẋ θ̇) and gravity */
    v[0][0] = qd[2];
    v[0][1] = qd[0];
    v[0][2] = qd[1];
    a[0][0] = tdd;
    a[0][1] = xdd + qd[1] * qd[2];
    a[0][2] = ydd - qd[0] * qd[2] + grav;
    for (int i = 1; i < nb; i++) {
        const int p = s->body[i].parent;
        const double *S = g->S[i];
        const double qdi = qd[i + 2], qddi = qdd ? qdd[i + 2] : 0.0;
        v[i][0] = v[p][0] + qdi;
        v[i][1] = v[p][1] + S[1] * qdi;
        v[i][2] = v[p][2] + S[2] * qdi;
        /* (v_i ×m S) q̇_i with S_ω = 1 */
        const double c1 = (v[i][2] - v[i][0] * S[2]) * qdi;
        const double c2 = (-v[i][1] + v[i][0] * S[1]) * qdi;
        a[i][0] = a[p][0] + qddi;
        a[i][1] = a[p][1] + S[1] * qddi + c1;
        a[i][2] = a[p][2] + S[2] * qddi + c2;
    }
    for (int i = 0; i < nb; i++) {
        double Ia[3], Iv[3];
        inertia_mul(&g->I[i], a[i], Ia);
        inertia_mul(&g->I[i], v[i], Iv);
        /* f = I a + v ×f (I v) */
        f[i][0] = Ia[0] - v[i][2] * Iv[1] + v[i][1] * Iv[2];
        f[i][1] = Ia[1] - v[i][0] * Iv[2];
        f[i][2] = Ia[2] + v[i][0] * Iv[1];
    }
    for (int i = nb - 1; i >= 1; i--) {
        const int p = s->body[i].parent;
        Q[i + 2] = dot3(g->S[i], f[i]);
        f[p][0] += f[i][0];
        f[p][1] += f[i][1];
        f[p][2] += f[i][2];
    }
    Q[0] = f[0][1];
    Q[1] = f[0][2];
    Q[2] = f[0][0];
}

/* CRBA (Featherstone Table 6.2 in planar form) into M (nq × nq, row-major, full). */
static void crba(const hw_skeleton *s, const dyn_geom *g, double *M)
{
    const int nb = s->nb, nq = s->nq;
    sp_inertia Ic[HW_MAX_BODIES];
    memcpy(Ic, g->I, (size_t)nb * sizeof *Ic);
    /* composite inertias, leaves to root (parents have lower indices) */
    for (int i = nb - 1; i >= 1; i--) {
        const int p = s->body[i].parent;
        Ic[p].I += Ic[i].I;
        Ic[p].m += Ic[i].m;
        Ic[p].hx += Ic[i].hx;
        Ic[p].hy += Ic[i].hy;
    }
    for (int i = nb - 1; i >= 1; i--) {
        double F[3];
        const double *S = g->S[i];
        inertia_mul(&Ic[i], S, F);
        const int r = i + 2;
        M[r * nq + r] = dot3(S, F);
        /* off-diagonal entries with ancestors; zero with non-ancestors */
        for (int c = 3; c < r; c++)
            M[r * nq + c] = M[c * nq + r] = 0.0;
        for (int j = s->body[i].parent; j >= 1; j = s->body[j].parent)
            M[r * nq + j + 2] = M[(j + 2) * nq + r] = dot3(g->S[j], F);
        /* base columns: S_x·F, S_y·F, S_θ·F */
        M[r * nq + 0] = M[0 * nq + r] = F[1];
        M[r * nq + 1] = M[1 * nq + r] = F[2];
        M[r * nq + 2] = M[2 * nq + r] = F[0];
    }
    const sp_inertia *B = &Ic[0];
    M[0] = B->m;
    M[1] = M[nq] = 0.0;
    M[nq + 1] = B->m;
    M[2] = M[2 * nq] = -B->hy;
    M[nq + 2] = M[2 * nq + 1] = B->hx;
    M[2 * nq + 2] = B->I;
}

void hw_dyn_bias(const hw_skeleton *s, const hw_kin *k, double *h)
{
    dyn_geom g;
    dyn_geom_fill(s, k, &g);
    rnea(s, k, &g, NULL, s->gravity, h);
}

void hw_dyn_inverse(const hw_skeleton *s, const hw_kin *k, const double *qdd, double *Q)
{
    dyn_geom g;
    dyn_geom_fill(s, k, &g);
    rnea(s, k, &g, qdd, s->gravity, Q);
}

void hw_dyn_mass_matrix(const hw_skeleton *s, const hw_kin *k, double *M)
{
    dyn_geom g;
    dyn_geom_fill(s, k, &g);
    crba(s, &g, M);
}

/* Parent of coordinate i in the coordinate tree: x ← y ← θ form a chain, joint coordinate i + 2 hangs
 * from its parent body's coordinate (θ for the base). */
static int coord_parent(const hw_skeleton *s, int i)
{
    if (i < 3)
        return i - 1;
    const int p = s->body[i - 2].parent;
    return p == 0 ? 2 : p + 2;
}

int hw_dyn_factor(const hw_skeleton *s, const hw_kin *k, double *H, double *h)
{
    const int nq = s->nq;
    int lam[HW_MAX_Q];
    dyn_geom g;
    dyn_geom_fill(s, k, &g);
    crba(s, &g, H);
    if (h != NULL)
        rnea(s, k, &g, NULL, s->gravity, h);
    for (int i = 0; i < nq; i++)
        lam[i] = coord_parent(s, i);
    /* M = Lᵀ D L exploiting branch-induced sparsity (Featherstone, RBDA §6.5, "LTDL"): M_ij = 0
     * unless one of i, j is an ancestor of the other, and the factors keep that pattern.  No square
     * roots; D > 0 checks positive definiteness.  L (unit lower) below the diagonal of H, D on it. */
    for (int kk = nq - 1; kk >= 0; kk--) {
        const double d = H[kk * nq + kk];
        if (!(d > 0) || !isfinite(d))
            return HW_ERR_NUMERIC;
        for (int i = lam[kk]; i >= 0; i = lam[i]) {
            const double a = H[kk * nq + i] / d;
            for (int j = i; j >= 0; j = lam[j])
                H[i * nq + j] -= a * H[kk * nq + j];
            H[kk * nq + i] = a;
        }
    }
    return HW_OK;
}

int hw_dyn_solve(const hw_skeleton *s, const double *H, const double *h, const double *Q, double *qdd,
                 double *x)
{
    const int nq = s->nq;
    int lam[HW_MAX_Q];
    for (int i = 0; i < nq; i++)
        lam[i] = coord_parent(s, i);
    /* Lᵀ D L q̈ = Q − h */
    for (int i = 0; i < nq; i++)
        x[i] = Q[i] - h[i];
    for (int i = nq - 1; i >= 0; i--)
        for (int j = lam[i]; j >= 0; j = lam[j])
            x[j] -= H[i * nq + j] * x[i];
    for (int i = 0; i < nq; i++)
        x[i] /= H[i * nq + i];
    for (int i = 0; i < nq; i++) {
        double v = x[i];
        for (int j = lam[i]; j >= 0; j = lam[j])
            v -= H[i * nq + j] * qdd[j];
        qdd[i] = v;
    }
    return hw_all_finite(qdd, nq) ? HW_OK : HW_ERR_NUMERIC;
}

int hw_dyn_forward(const hw_skeleton *s, const hw_kin *k, const double *Q, double *qdd, double *work)
{
    const int nq = s->nq;
    double *H = work, *h = work + nq * nq, *x = h + nq;
    int st = hw_dyn_factor(s, k, H, h);
    if (st != HW_OK)
        return st;
    return hw_dyn_solve(s, H, h, Q, qdd, x);
}

void hw_dyn_add_point_force(const hw_skeleton *s, const hw_kin *k, int b, const double r[2],
                            const double f[2], double *Q)
{
    HW_ASSERT(b >= 0 && b < s->nb);
    double p[2];
    hw_kin_point(s, k, b, r, p, NULL);
    /* Q_j = S_jᵀ F with F = (p × f, f) about O; for a revolute joint at o this is the moment of f
     * about o: (p − o) × f */
    for (int j = b; j >= 1; j = s->body[j].parent)
        Q[j + 2] += (p[0] - k->origin[j][0]) * f[1] - (p[1] - k->origin[j][1]) * f[0];
    Q[0] += f[0];
    Q[1] += f[1];
    Q[2] += (p[0] - k->origin[0][0]) * f[1] - (p[1] - k->origin[0][1]) * f[0];
}

void hw_dyn_add_joint_torque(const hw_skeleton *s, int b, double tau, double *Q)
{
    HW_ASSERT(b > 0 && b < s->nb);
    (void)s;
    /* virtual work τ (δθ_child − δθ_parent) = τ δq_b */
    Q[b + 2] += tau;
}
