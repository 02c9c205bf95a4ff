/* Rigid-body tree (core/body.c): every quantity is checked against something computed another way —
 * a hand-derived closed-form mass matrix and gravity vector of a double pendulum hanging from the
 * floating base, finite differences of positions and energies, the Lagrangian identity for the
 * velocity terms, conservation of momentum along an RK4 integration, virtual work, and
 * forward/inverse round trips on the 7-segment body at random states (the shipped skeleton's
 * posture, the scaled Dempster body and the builder's refusals: test_body_build). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/body.h"
#include "core/hw.h"

#define MODEL "data/models/skeleton7.yaml"
#define NQ_MAX HW_MAX_Q

/* ---- helpers ------------------------------------------------------------------------------------ */

/* xorshift64 in [-1, 1): the test owns its seed. */
static double urand(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return (double)(*x >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static void load7(hw_skeleton *s)
{
    char err[512] = "";
    if (hw_skeleton_load(s, MODEL, err, sizeof err) != 0)
        fail_msg("%s", err);
}

/* A branched tree with every geometric offset non-zero (skeleton7 has joints on the body axes and
 * both hips at the base origin, which would hide reference-point mistakes). */
static void build_random_tree(hw_skeleton *s, uint64_t seed);

/* Models the generic tests run on: cmocka prestate 0 = skeleton7.yaml, 1 = a random tree. */
static void get_model(void **state, hw_skeleton *s)
{
    if (*state == NULL || *(const int *)*state == 0)
        load7(s);
    else
        build_random_tree(s, 77);
}

static double total_mass(const hw_skeleton *s)
{
    double m = 0;
    for (int i = 0; i < s->nb; i++)
        m += s->body[i].mass;
    return m;
}

/* Random state: positions a few metres, angles ±π, rates ±3. */
static void random_state(const hw_skeleton *s, uint64_t *rng, double *q, double *qd)
{
    for (int i = 0; i < s->nq; i++) {
        q[i] = (i < 2 ? 3.0 : HW_PI) * urand(rng);
        qd[i] = 3.0 * urand(rng);
    }
}

static void build_random_tree(hw_skeleton *s, uint64_t seed)
{
    uint64_t rng = seed;
    hw_skeleton_init(s);
    for (int i = 0; i < 8; i++) {
        hw_body_def d;
        memset(&d, 0, sizeof d);
        snprintf(d.name, sizeof d.name, "b%d", i);
        snprintf(d.joint_name, sizeof d.joint_name, "j%d", i);
        d.parent = i == 0 ? -1 : (int)((urand(&rng) + 1.0) * 0.5 * i) % i;
        d.joint[0] = 0.5 * urand(&rng);
        d.joint[1] = 0.5 * urand(&rng);
        d.com[0] = 0.3 * urand(&rng);
        d.com[1] = 0.3 * urand(&rng);
        d.mass = 5.5 + 4.5 * urand(&rng);
        d.inertia = 0.51 + 0.49 * urand(&rng);
        d.joint_sign = urand(&rng) < 0 ? -1.0 : 1.0;
        assert_int_equal(hw_skeleton_add_body(s, &d), i);
        for (int p = 0; p < 2; p++) {
            char name[HW_NAME_MAX];
            snprintf(name, sizeof name, "p%d_%d", i, p);
            assert_true(hw_skeleton_add_point(s, name, i, 0.4 * urand(&rng), 0.4 * urand(&rng)) >= 0);
        }
    }
}

static double maxabs(const double *x, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(x[i]));
    return m;
}

static void mass_matrix_at(const hw_skeleton *s, const double *q, double *M)
{
    double z[NQ_MAX] = {0};
    hw_kin k;
    hw_kin_update(s, q, z, &k);
    hw_dyn_mass_matrix(s, &k, M);
}

/* ---- double pendulum hanging from the floating base: closed forms -------------------------------- */

/* Base (m0, COM c0 = (c0x, c0y), I0); link 1 (m1, COM a1 below its joint at the base origin, I1);
 * link 2 (m2, COM a2 below its joint, which is l1 below joint 1, I2). */
typedef struct dp {
    double m0, c0x, c0y, I0, m1, a1, l1, I1, m2, a2, I2;
} dp;

static const dp DP = {.m0 = 2.0, .c0x = 0.1, .c0y = 0.3, .I0 = 0.4, .m1 = 1.5, .a1 = 0.35, .l1 = 0.8,
                      .I1 = 0.07, .m2 = 0.9, .a2 = 0.45, .I2 = 0.05};

static void build_dp(hw_skeleton *s, double g)
{
    hw_skeleton_init(s);
    s->gravity = g;
    hw_body_def b0 = {.name = "base", .parent = -1, .mass = DP.m0, .com = {DP.c0x, DP.c0y}, .inertia = DP.I0};
    hw_body_def b1 = {.name = "l1", .parent = 0, .joint = {0, 0}, .mass = DP.m1, .com = {0, -DP.a1},
                      .inertia = DP.I1, .joint_name = "j1", .joint_sign = 1};
    hw_body_def b2 = {.name = "l2", .parent = 1, .joint = {0, -DP.l1}, .mass = DP.m2, .com = {0, -DP.a2},
                      .inertia = DP.I2, .joint_name = "j2", .joint_sign = 1};
    assert_int_equal(hw_skeleton_add_body(s, &b0), 0);
    assert_int_equal(hw_skeleton_add_body(s, &b1), 1);
    assert_int_equal(hw_skeleton_add_body(s, &b2), 2);
    assert_int_equal(s->nq, 5);
}

/* M(q) by hand.  COM positions: p0 = X + R(θ) c0, p1 = X + a1 (sin φ1, −cos φ1),
 * p2 = X + l1 (sin φ1, −cos φ1) + a2 (sin φ2, −cos φ2), φ1 = θ + q1, φ2 = φ1 + q2; ω0 = θ̇, ω1 = θ̇ + q̇1,
 * ω2 = ω1 + q̇2.  T = Σ ½ m |ṗ|² + ½ I ω²  ⇒  the entries below. */
static void dp_mass_matrix(const double *q, double M[5][5])
{
    const double th = q[2], f1 = q[2] + q[3], f2 = q[2] + q[3] + q[4], c2 = cos(q[4]);
    const double mt = DP.m0 + DP.m1 + DP.m2;
    const double u0x = -DP.c0x * sin(th) - DP.c0y * cos(th), u0y = DP.c0x * cos(th) - DP.c0y * sin(th);
    const double x1 = DP.m1 * DP.a1 * cos(f1) + DP.m2 * (DP.l1 * cos(f1) + DP.a2 * cos(f2));
    const double y1 = DP.m1 * DP.a1 * sin(f1) + DP.m2 * (DP.l1 * sin(f1) + DP.a2 * sin(f2));
    const double x2 = DP.m2 * DP.a2 * cos(f2), y2 = DP.m2 * DP.a2 * sin(f2);
    const double A22 = DP.m2 * DP.a2 * DP.a2 + DP.I2;
    const double A12 = DP.m2 * (DP.a2 * DP.a2 + DP.l1 * DP.a2 * c2) + DP.I2;
    const double A11 = DP.m1 * DP.a1 * DP.a1 + DP.I1 +
                       DP.m2 * (DP.l1 * DP.l1 + DP.a2 * DP.a2 + 2 * DP.l1 * DP.a2 * c2) + DP.I2;
    const double A00 = DP.m0 * (DP.c0x * DP.c0x + DP.c0y * DP.c0y) + DP.I0 + A11;
    const double T[5][5] = {
        {mt, 0, DP.m0 * u0x + x1, x1, x2},
        {0, mt, DP.m0 * u0y + y1, y1, y2},
        {DP.m0 * u0x + x1, DP.m0 * u0y + y1, A00, A11, A12},
        {x1, y1, A11, A11, A12},
        {x2, y2, A12, A12, A22},
    };
    memcpy(M, T, sizeof T);
}

/* Gravity generalised force ∂V/∂q with V = g Σ m y_COM. */
static void dp_gravity(const double *q, double g, double G[5])
{
    const double th = q[2], f1 = q[2] + q[3], f2 = q[2] + q[3] + q[4];
    const double g2 = g * DP.m2 * DP.a2 * sin(f2);
    const double g1 = g * (DP.m1 * DP.a1 * sin(f1) + DP.m2 * DP.l1 * sin(f1)) + g2;
    G[0] = 0;
    G[1] = g * (DP.m0 + DP.m1 + DP.m2);
    G[2] = g * DP.m0 * (DP.c0x * cos(th) - DP.c0y * sin(th)) + g1;
    G[3] = g1;
    G[4] = g2;
}

static void test_double_pendulum_mass_matrix_closed_form(void **state)
{
    (void)state;
    hw_skeleton s;
    build_dp(&s, 9.81);
    uint64_t rng = 11;
    for (int trial = 0; trial < 50; trial++) {
        double q[5], qd[5], M[25], C[5][5];
        random_state(&s, &rng, q, qd);
        mass_matrix_at(&s, q, M);
        dp_mass_matrix(q, C);
        /* both are sums of a few O(1) products: agreement to 1e-13 absolute is rounding only
         * (entries are at most ~5; a wrong term would be off by ≥ 1e-2) */
        for (int i = 0; i < 5; i++)
            for (int j = 0; j < 5; j++)
                if (fabs(M[i * 5 + j] - C[i][j]) > 1e-13)
                    fail_msg("M[%d][%d] = %.17g, closed form %.17g", i, j, M[i * 5 + j], C[i][j]);
    }
}

static void test_double_pendulum_gravity_closed_form(void **state)
{
    (void)state;
    hw_skeleton s;
    build_dp(&s, 9.81);
    uint64_t rng = 12;
    for (int trial = 0; trial < 50; trial++) {
        double q[5], qd[5] = {0}, h[5], G[5], dummy[5];
        random_state(&s, &rng, q, dummy);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        hw_dyn_bias(&s, &k, h);
        dp_gravity(q, 9.81, G);
        /* entries up to ~45 N: 1e-12 absolute is rounding */
        for (int i = 0; i < 5; i++)
            if (fabs(h[i] - G[i]) > 1e-12)
                fail_msg("h[%d] = %.17g, closed form %.17g", i, h[i], G[i]);
        /* the bias at rest is the gradient of the potential energy too */
        assert_true(fabs(hw_kin_potential_energy(&s, &k) -
                         9.81 * (DP.m0 * (q[1] + DP.c0x * sin(q[2]) + DP.c0y * cos(q[2])) +
                                 DP.m1 * (q[1] - DP.a1 * cos(q[2] + q[3])) +
                                 DP.m2 * (q[1] - DP.l1 * cos(q[2] + q[3]) -
                                          DP.a2 * cos(q[2] + q[3] + q[4])))) < 1e-11);
    }
}

/* A single pendulum hanging from a base held still: q̈ of the joint from FD with the base
 * accelerations prescribed zero is −m g d sin φ / (I + m d²).  Checked via inverse dynamics: the
 * joint torque needed for that q̈ with the base at rest is zero. */
static void test_single_pendulum_equation(void **state)
{
    (void)state;
    hw_skeleton s;
    hw_skeleton_init(&s);
    hw_body_def b0 = {.name = "base", .parent = -1, .mass = 5, .com = {0, 0}, .inertia = 1};
    hw_body_def b1 = {.name = "bob", .parent = 0, .mass = 2, .com = {0, -0.6}, .inertia = 0.03,
                      .joint_name = "j", .joint_sign = 1};
    hw_skeleton_add_body(&s, &b0);
    hw_skeleton_add_body(&s, &b1);
    const double m = 2, d = 0.6, I = 0.03, g = 9.81;
    for (double phi = -2.5; phi <= 2.5; phi += 0.5) {
        double q[4] = {0.3, -1.2, 0, phi}, qd[4] = {0, 0, 0, 1.7}, qdd[4] = {0}, Q[4];
        qdd[3] = -m * g * d * sin(phi) / (I + m * d * d);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        hw_dyn_inverse(&s, &k, qdd, Q);
        /* joint torque zero to rounding (terms ~12 N·m) */
        assert_true(fabs(Q[3]) < 1e-12);
        /* base force = what holds the pivot: m (a_COM) + m g up; a_COM from circular motion */
        const double w = 1.7, al = qdd[3];
        const double ax = m * d * (al * cos(phi) - w * w * sin(phi));
        const double ay = m * d * (al * sin(phi) + w * w * cos(phi));
        assert_true(fabs(Q[0] - ax) < 1e-12);
        assert_true(fabs(Q[1] - (ay + (5 + m) * g)) < 1e-12);
    }
}

/* ---- the 7-segment body at random states -------------------------------------------------------- */

static void test_forward_inverse_round_trip(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    uint64_t rng = 1;
    double work[NQ_MAX * NQ_MAX + 2 * NQ_MAX];
    for (int trial = 0; trial < 200; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], tau[NQ_MAX], qdd[NQ_MAX], Q[NQ_MAX];
        random_state(&s, &rng, q, qd);
        for (int i = 0; i < s.nq; i++)
            tau[i] = 200.0 * urand(&rng);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        assert_int_equal(hw_dyn_forward(&s, &k, tau, qdd, work), 0);
        hw_dyn_inverse(&s, &k, qdd, Q);
        /* 1e-9 relative to the size of τ (the solve loses ~cond(M)·ε ≈ 1e4·1e-16) */
        const double scale = maxabs(tau, s.nq);
        for (int i = 0; i < s.nq; i++)
            if (fabs(Q[i] - tau[i]) > 1e-9 * scale)
                fail_msg("trial %d: Q[%d] = %.17g vs tau %.17g", trial, i, Q[i], tau[i]);
    }
}

/* hw_dyn_factor / hw_dyn_solve as the walker reuses them: one factor at q serves solves for several
 * Q and, with the bias recomputed by hw_dyn_bias, a new q̇ at the same q; each q̈ is hw_dyn_forward's
 * at that state bit for bit (so the solve does not clobber the factor, and the factor's bias is
 * hw_dyn_bias's).  A factor kept across a change of q gives a different q̈ (the check can fail). */
static void test_factor_reuse_bitwise(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    uint64_t rng = 5;
    double work[NQ_MAX * NQ_MAX + 2 * NQ_MAX], H[NQ_MAX * NQ_MAX], h[NQ_MAX], hb[NQ_MAX], x[NQ_MAX];
    int stale_differs = 0;
    for (int trial = 0; trial < 50; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], qd2[NQ_MAX], Q[NQ_MAX], a[NQ_MAX], b[NQ_MAX];
        random_state(&s, &rng, q, qd);
        random_state(&s, &rng, Q, qd2); /* Q: any values; qd2: a second rate vector */
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        assert_int_equal(hw_dyn_factor(&s, &k, H, h), 0);
        hw_dyn_bias(&s, &k, hb);
        assert_memory_equal(h, hb, sizeof(double) * (size_t)s.nq);
        for (int rep = 0; rep < 3; rep++) {
            for (int i = 0; i < s.nq; i++)
                Q[i] = 100.0 * urand(&rng);
            assert_int_equal(hw_dyn_solve(&s, H, h, Q, a, x), 0);
            assert_int_equal(hw_dyn_forward(&s, &k, Q, b, work), 0);
            assert_memory_equal(a, b, sizeof(double) * (size_t)s.nq);
        }
        hw_kin_update_velocities(&s, qd2, &k);
        hw_dyn_bias(&s, &k, h);
        assert_int_equal(hw_dyn_solve(&s, H, h, Q, a, x), 0);
        assert_int_equal(hw_dyn_forward(&s, &k, Q, b, work), 0);
        assert_memory_equal(a, b, sizeof(double) * (size_t)s.nq);
        q[s.nq - 1] += 0.3; /* new q, stale factor */
        hw_kin_update(&s, q, qd2, &k);
        hw_dyn_bias(&s, &k, h);
        assert_int_equal(hw_dyn_solve(&s, H, h, Q, a, x), 0);
        assert_int_equal(hw_dyn_forward(&s, &k, Q, b, work), 0);
        stale_differs += memcmp(a, b, sizeof(double) * (size_t)s.nq) != 0;
    }
    assert_true(stale_differs > 0);
}

static void test_mass_matrix_spd(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const double mtot = total_mass(&s);
    uint64_t rng = 2;
    for (int trial = 0; trial < 200; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], M[NQ_MAX * NQ_MAX];
        random_state(&s, &rng, q, qd);
        mass_matrix_at(&s, q, M);
        const int n = s.nq;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                assert_true(M[i * n + j] == M[j * n + i]); /* written symmetric by construction */
        /* positive definite: Cholesky pivots (an independent copy of the algorithm) stay > 0 */
        double L[NQ_MAX * NQ_MAX];
        memcpy(L, M, sizeof(double) * (size_t)(n * n));
        for (int j = 0; j < n; j++) {
            double d = L[j * n + j];
            for (int p = 0; p < j; p++)
                d -= L[j * n + p] * L[j * n + p];
            assert_true(d > 0);
            L[j * n + j] = sqrt(d);
            for (int i = j + 1; i < n; i++) {
                double x = L[i * n + j];
                for (int p = 0; p < j; p++)
                    x -= L[i * n + p] * L[j * n + p];
                L[i * n + j] = x / L[j * n + j];
            }
        }
        /* base block: total mass on the translation diagonal */
        assert_true(fabs(M[0] - mtot) < 1e-12 && fabs(M[n + 1] - mtot) < 1e-12 && M[1] == 0.0);
    }
}

/* CRBA against M assembled column by column from RNEA with g = 0 and q̇ = 0. */
static void test_crba_equals_rnea_columns(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    s.gravity = 0;
    uint64_t rng = 3;
    for (int trial = 0; trial < 100; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], z[NQ_MAX] = {0}, M[NQ_MAX * NQ_MAX];
        random_state(&s, &rng, q, qd);
        const int n = s.nq;
        hw_kin k;
        hw_kin_update(&s, q, z, &k);
        hw_dyn_mass_matrix(&s, &k, M);
        for (int j = 0; j < n; j++) {
            double e[NQ_MAX] = {0}, col[NQ_MAX];
            e[j] = 1.0;
            hw_dyn_inverse(&s, &k, e, col);
            /* entries up to ~100 kg·m²: 1e-12 absolute is a few ulps of the largest */
            for (int i = 0; i < n; i++)
                if (fabs(col[i] - M[i * n + j]) > 1e-12)
                    fail_msg("M[%d][%d]: CRBA %.17g, RNEA %.17g", i, j, M[i * n + j], col[i]);
        }
    }
}

/* Kinetic energy from body velocities equals ½ q̇ᵀ M q̇. */
static void test_kinetic_energy_quadratic_form(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    uint64_t rng = 4;
    for (int trial = 0; trial < 100; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], M[NQ_MAX * NQ_MAX];
        random_state(&s, &rng, q, qd);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        hw_dyn_mass_matrix(&s, &k, M);
        double T = 0;
        for (int i = 0; i < s.nq; i++)
            for (int j = 0; j < s.nq; j++)
                T += 0.5 * qd[i] * M[i * s.nq + j] * qd[j];
        const double T2 = hw_kin_kinetic_energy(&s, &k);
        /* relative 1e-12: sums of ~100 terms of similar size */
        assert_true(fabs(T - T2) <= 1e-12 * fabs(T2));
        assert_true(T2 > 0);
    }
}

/* Velocity terms: C(q, q̇) q̇ = Ṁ q̇ − ∂T/∂q (Lagrange), Ṁ and ∂T/∂q by central differences of CRBA's
 * M and of the body-velocity kinetic energy — a route that never uses RNEA's velocity recursion. */
static void test_velocity_terms_lagrange(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    s.gravity = 0;
    const int n = s.nq;
    uint64_t rng = 5;
    const double eps = 1e-5;
    for (int trial = 0; trial < 30; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], h[NQ_MAX], ref[NQ_MAX] = {0};
        random_state(&s, &rng, q, qd);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        hw_dyn_bias(&s, &k, h);
        double qp[NQ_MAX], qm[NQ_MAX], Mp[NQ_MAX * NQ_MAX], Mm[NQ_MAX * NQ_MAX];
        for (int i = 0; i < n; i++) {
            qp[i] = q[i] + eps * qd[i];
            qm[i] = q[i] - eps * qd[i];
        }
        mass_matrix_at(&s, qp, Mp);
        mass_matrix_at(&s, qm, Mm);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                ref[i] += (Mp[i * n + j] - Mm[i * n + j]) / (2 * eps) * qd[j];
        for (int i = 0; i < n; i++) {
            double q1[NQ_MAX], q2[NQ_MAX];
            memcpy(q1, q, sizeof q1);
            memcpy(q2, q, sizeof q2);
            q1[i] += eps;
            q2[i] -= eps;
            hw_kin k1, k2;
            hw_kin_update(&s, q1, qd, &k1);
            hw_kin_update(&s, q2, qd, &k2);
            ref[i] -= (hw_kin_kinetic_energy(&s, &k1) - hw_kin_kinetic_energy(&s, &k2)) / (2 * eps);
        }
        /* central differences: truncation ~eps²·(third derivative) ~1e-10·|h|, round-off
         * ~1e-16·|T|/eps ~1e-9 absolute on |h| ~ 10..1000: 1e-6 relative to max|h| has margin; a
         * wrong Coriolis term is O(1) relative */
        const double scale = fmax(maxabs(h, n), 1.0);
        for (int i = 0; i < n; i++)
            if (fabs(h[i] - ref[i]) > 1e-6 * scale)
                fail_msg("trial %d: h[%d] = %.12g, Lagrange %.12g", trial, i, h[i], ref[i]);
    }
}

/* Gravity terms: h(q, 0) = ∂V/∂q by central differences of the potential energy. */
static void test_gravity_is_potential_gradient(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const int n = s.nq;
    uint64_t rng = 6;
    const double eps = 1e-6;
    for (int trial = 0; trial < 30; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], z[NQ_MAX] = {0}, h[NQ_MAX];
        random_state(&s, &rng, q, qd);
        hw_kin k;
        hw_kin_update(&s, q, z, &k);
        hw_dyn_bias(&s, &k, h);
        for (int i = 0; i < n; i++) {
            double q1[NQ_MAX], q2[NQ_MAX];
            memcpy(q1, q, sizeof q1);
            memcpy(q2, q, sizeof q2);
            q1[i] += eps;
            q2[i] -= eps;
            hw_kin k1, k2;
            hw_kin_update(&s, q1, z, &k1);
            hw_kin_update(&s, q2, z, &k2);
            const double g = (hw_kin_potential_energy(&s, &k1) - hw_kin_potential_energy(&s, &k2)) / (2 * eps);
            /* V ~ 2000 J: round-off 2000·1e-16/1e-6 ≈ 2e-7, truncation ~1e-12·|V'''|: 1e-5 N absolute */
            if (fabs(h[i] - g) > 1e-5)
                fail_msg("trial %d: h[%d] = %.12g, dV/dq %.12g", trial, i, h[i], g);
        }
    }
}

/* Point Jacobian vs finite differences of the point position; J q̇ vs the point velocity. */
static void test_point_jacobian_and_velocity(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const int n = s.nq;
    uint64_t rng = 7;
    const double eps = 1e-6;
    for (int trial = 0; trial < 20; trial++) {
        double q[NQ_MAX], qd[NQ_MAX];
        random_state(&s, &rng, q, qd);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        for (int p = 0; p < s.np; p++) {
            const hw_point_def *pt = &s.point[p];
            double J[2 * NQ_MAX], pos[2], vel[2];
            hw_kin_point_jacobian(&s, &k, pt->body, pt->r, J);
            hw_kin_point(&s, &k, pt->body, pt->r, pos, vel);
            for (int i = 0; i < n; i++) {
                double q1[NQ_MAX], q2[NQ_MAX], p1[2], p2[2];
                memcpy(q1, q, sizeof q1);
                memcpy(q2, q, sizeof q2);
                q1[i] += eps;
                q2[i] -= eps;
                hw_kin k1, k2;
                hw_kin_update(&s, q1, qd, &k1);
                hw_kin_update(&s, q2, qd, &k2);
                hw_kin_point(&s, &k1, pt->body, pt->r, p1, NULL);
                hw_kin_point(&s, &k2, pt->body, pt->r, p2, NULL);
                /* lengths ~1 m: truncation eps²/6 ≈ 2e-13, round-off ~1e-16/1e-6 = 1e-10 */
                for (int c = 0; c < 2; c++)
                    if (fabs(J[c * n + i] - (p1[c] - p2[c]) / (2 * eps)) > 1e-8)
                        fail_msg("point %s: J[%d][%d] = %.12g vs FD %.12g", pt->name, c, i, J[c * n + i],
                                 (p1[c] - p2[c]) / (2 * eps));
            }
            for (int c = 0; c < 2; c++) {
                double v = 0;
                for (int i = 0; i < n; i++)
                    v += J[c * n + i] * qd[i];
                /* same products summed in another order: 1e-12 absolute on ~10 m/s */
                assert_true(fabs(v - vel[c]) < 1e-12);
            }
        }
    }
}

/* COM velocity vs the derivative of the COM position along q̇; total mass. */
static void test_com_velocity(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const double mtot = total_mass(&s);
    uint64_t rng = 8;
    const double eps = 1e-6;
    for (int trial = 0; trial < 20; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], q1[NQ_MAX], q2[NQ_MAX], c[2], v[2], c1[2], c2[2];
        random_state(&s, &rng, q, qd);
        for (int i = 0; i < s.nq; i++) {
            q1[i] = q[i] + eps * qd[i];
            q2[i] = q[i] - eps * qd[i];
        }
        hw_kin k, k1, k2;
        hw_kin_update(&s, q, qd, &k);
        hw_kin_update(&s, q1, qd, &k1);
        hw_kin_update(&s, q2, qd, &k2);
        assert_true(fabs(hw_kin_com(&s, &k, c, v) - mtot) < 1e-12);
        hw_kin_com(&s, &k1, c1, NULL);
        hw_kin_com(&s, &k2, c2, NULL);
        for (int i = 0; i < 2; i++)
            assert_true(fabs(v[i] - (c1[i] - c2[i]) / (2 * eps)) < 1e-7); /* as above, |v| ~ 10 */
        double p[2], L;
        hw_kin_momentum(&s, &k, p, &L);
        assert_true(fabs(p[0] - mtot * v[0]) < 1e-10 && fabs(p[1] - mtot * v[1]) < 1e-10);
    }
}

/* Explicit RK4 of the free body (g = 0, no external force): linear momentum, angular momentum about
 * the COM and kinetic energy are invariants. */
typedef struct rk_state {
    double q[NQ_MAX], qd[NQ_MAX];
} rk_state;

static void rhs(const hw_skeleton *s, const rk_state *x, const double *Q, rk_state *dx)
{
    double work[NQ_MAX * NQ_MAX + 2 * NQ_MAX];
    hw_kin k;
    hw_kin_update(s, x->q, x->qd, &k);
    memcpy(dx->q, x->qd, sizeof dx->q);
    assert_int_equal(hw_dyn_forward(s, &k, Q, dx->qd, work), 0);
}

static void rk4_step(const hw_skeleton *s, rk_state *x, const double *Q, double h)
{
    rk_state k1, k2, k3, k4, t;
    const int n = s->nq;
    rhs(s, x, Q, &k1);
    for (int i = 0; i < n; i++) {
        t.q[i] = x->q[i] + 0.5 * h * k1.q[i];
        t.qd[i] = x->qd[i] + 0.5 * h * k1.qd[i];
    }
    rhs(s, &t, Q, &k2);
    for (int i = 0; i < n; i++) {
        t.q[i] = x->q[i] + 0.5 * h * k2.q[i];
        t.qd[i] = x->qd[i] + 0.5 * h * k2.qd[i];
    }
    rhs(s, &t, Q, &k3);
    for (int i = 0; i < n; i++) {
        t.q[i] = x->q[i] + h * k3.q[i];
        t.qd[i] = x->qd[i] + h * k3.qd[i];
    }
    rhs(s, &t, Q, &k4);
    for (int i = 0; i < n; i++) {
        x->q[i] += h / 6 * (k1.q[i] + 2 * k2.q[i] + 2 * k3.q[i] + k4.q[i]);
        x->qd[i] += h / 6 * (k1.qd[i] + 2 * k2.qd[i] + 2 * k3.qd[i] + k4.qd[i]);
    }
}

static void invariants(const hw_skeleton *s, const rk_state *x, double out[4])
{
    hw_kin k;
    hw_kin_update(s, x->q, x->qd, &k);
    hw_kin_momentum(s, &k, out, &out[2]);
    out[3] = hw_kin_kinetic_energy(s, &k);
}

/* The states x ± e·ẋ a step e along the unforced flow (for central differences of invariants). */
static void flow_neighbours(const hw_skeleton *s, const rk_state *x, double e, rk_state *xp, rk_state *xm)
{
    const double zero[NQ_MAX] = {0};
    rk_state d;
    rhs(s, x, zero, &d);
    for (int i = 0; i < s->nq; i++) {
        xp->q[i] = x->q[i] + e * d.q[i];
        xp->qd[i] = x->qd[i] + e * d.qd[i];
        xm->q[i] = x->q[i] - e * d.q[i];
        xm->qd[i] = x->qd[i] - e * d.qd[i];
    }
}

static void test_momentum_conserved_free_flight(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    s.gravity = 0;
    uint64_t rng = 9;
    const double zero[NQ_MAX] = {0};
    for (int trial = 0; trial < 3; trial++) {
        rk_state x;
        random_state(&s, &rng, x.q, x.qd);
        double a[4], b[4];
        invariants(&s, &x, a);
        /* instantaneous rates along the flow (central differences of the invariants along q̇, q̈):
         * dp/dt and dL/dt must vanish */
        {
            rk_state xp, xm;
            const double e = 1e-6;
            flow_neighbours(&s, &x, e, &xp, &xm);
            double ip[4], im[4];
            invariants(&s, &xp, ip);
            invariants(&s, &xm, im);
            /* |p| ~ 200 kg·m/s, |L| ~ 100 kg·m²/s; rates ~|q̈|·size would be ~1e3 if wrong;
             * round-off 1e-16·200/1e-6 ≈ 2e-8 */
            for (int c = 0; c < 4; c++)
                if (fabs(ip[c] - im[c]) / (2 * e) > 1e-5)
                    fail_msg("trial %d: invariant %d rate %.3g", trial, c, (ip[c] - im[c]) / (2 * e));
        }
        /* 0.2 s of RK4 at h = 1e-4 (error ~h⁴·|x⁽⁵⁾| ≪ 1e-9 for rates ~3..30 rad/s) */
        for (int step = 0; step < 2000; step++)
            rk4_step(&s, &x, zero, 1e-4);
        invariants(&s, &x, b);
        const double pscale = fmax(fabs(a[0]) + fabs(a[1]), 1.0), lscale = fmax(fabs(a[2]), 1.0);
        for (int c = 0; c < 2; c++)
            if (fabs(b[c] - a[c]) > 1e-8 * pscale)
                fail_msg("trial %d: p[%d] drifted %.3g -> %.3g", trial, c, a[c], b[c]);
        if (fabs(b[2] - a[2]) > 1e-8 * lscale)
            fail_msg("trial %d: L drifted %.15g -> %.15g", trial, a[2], b[2]);
        if (fabs(b[3] - a[3]) > 1e-8 * a[3])
            fail_msg("trial %d: T drifted %.15g -> %.15g", trial, a[3], b[3]);
    }
}

/* With gravity: dp/dt = (0, −m g), dL_com/dt = 0, d(T + V)/dt = 0. */
static void test_gravity_momentum_rates(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const double mtot = total_mass(&s);
    uint64_t rng = 10;
    for (int trial = 0; trial < 10; trial++) {
        rk_state x, xp, xm;
        random_state(&s, &rng, x.q, x.qd);
        const double e = 1e-6;
        flow_neighbours(&s, &x, e, &xp, &xm);
        double ip[4], im[4];
        invariants(&s, &xp, ip);
        invariants(&s, &xm, im);
        hw_kin kp, km;
        hw_kin_update(&s, xp.q, xp.qd, &kp);
        hw_kin_update(&s, xm.q, xm.qd, &km);
        const double Ep = ip[3] + hw_kin_potential_energy(&s, &kp), Em = im[3] + hw_kin_potential_energy(&s, &km);
        /* tolerances as in the free-flight rates */
        assert_true(fabs((ip[0] - im[0]) / (2 * e)) < 1e-5);
        assert_true(fabs((ip[1] - im[1]) / (2 * e) + mtot * 9.81) < 1e-5);
        assert_true(fabs((ip[2] - im[2]) / (2 * e)) < 1e-5);
        assert_true(fabs((Ep - Em) / (2 * e)) < 1e-4);
    }
}

/* Virtual work: Q·δq = f·δp for a point force (δp by finite differences of the position), and
 * τ (δθ_child − δθ_parent) for a joint torque. */
static void test_virtual_work(void **state)
{
    hw_skeleton s;
    get_model(state, &s);
    const int n = s.nq;
    uint64_t rng = 13;
    const double eps = 1e-6;
    for (int trial = 0; trial < 30; trial++) {
        double q[NQ_MAX], qd[NQ_MAX], dq[NQ_MAX];
        random_state(&s, &rng, q, qd);
        for (int i = 0; i < n; i++)
            dq[i] = urand(&rng);
        hw_kin k;
        hw_kin_update(&s, q, qd, &k);
        const int p = (int)((urand(&rng) + 1.0) * 0.5 * s.np) % s.np;
        const hw_point_def *pt = &s.point[p];
        const double f[2] = {300.0 * urand(&rng), 800.0 * urand(&rng)};
        double Q[NQ_MAX] = {0};
        hw_dyn_add_point_force(&s, &k, pt->body, pt->r, f, Q);
        double q1[NQ_MAX], q2[NQ_MAX], p1[2], p2[2];
        for (int i = 0; i < n; i++) {
            q1[i] = q[i] + eps * dq[i];
            q2[i] = q[i] - eps * dq[i];
        }
        hw_kin k1, k2;
        hw_kin_update(&s, q1, qd, &k1);
        hw_kin_update(&s, q2, qd, &k2);
        hw_kin_point(&s, &k1, pt->body, pt->r, p1, NULL);
        hw_kin_point(&s, &k2, pt->body, pt->r, p2, NULL);
        double W = 0, Wp = (f[0] * (p1[0] - p2[0]) + f[1] * (p1[1] - p2[1])) / (2 * eps);
        for (int i = 0; i < n; i++)
            W += Q[i] * dq[i];
        /* |f| ~ 1e3 N, |δp| ~ 3 m: round-off 1e3·1e-16/1e-6 ≈ 1e-7 */
        if (fabs(W - Wp) > 1e-5)
            fail_msg("point %s: Q·dq = %.12g, f·dp = %.12g", pt->name, W, Wp);

        /* joint torque on body b */
        const int b = 1 + trial % (s.nb - 1);
        double Qt[NQ_MAX] = {0};
        hw_dyn_add_joint_torque(&s, b, 37.0, Qt);
        const int par = s.body[b].parent;
        const double dth = ((k1.angle[b] - k2.angle[b]) - (k1.angle[par] - k2.angle[par])) / (2 * eps);
        double Wt = 0;
        for (int i = 0; i < n; i++)
            Wt += Qt[i] * dq[i];
        assert_true(fabs(Wt - 37.0 * dth) < 1e-6);
    }
}

static const int MODEL7 = 0, TREE = 1;

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_double_pendulum_mass_matrix_closed_form),
        cmocka_unit_test(test_double_pendulum_gravity_closed_form),
        cmocka_unit_test(test_single_pendulum_equation),
        cmocka_unit_test_prestate(test_forward_inverse_round_trip, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_forward_inverse_round_trip, (void *)&TREE),
        cmocka_unit_test_prestate(test_factor_reuse_bitwise, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_factor_reuse_bitwise, (void *)&TREE),
        cmocka_unit_test_prestate(test_mass_matrix_spd, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_mass_matrix_spd, (void *)&TREE),
        cmocka_unit_test_prestate(test_crba_equals_rnea_columns, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_crba_equals_rnea_columns, (void *)&TREE),
        cmocka_unit_test_prestate(test_kinetic_energy_quadratic_form, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_kinetic_energy_quadratic_form, (void *)&TREE),
        cmocka_unit_test_prestate(test_velocity_terms_lagrange, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_velocity_terms_lagrange, (void *)&TREE),
        cmocka_unit_test_prestate(test_gravity_is_potential_gradient, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_gravity_is_potential_gradient, (void *)&TREE),
        cmocka_unit_test_prestate(test_point_jacobian_and_velocity, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_point_jacobian_and_velocity, (void *)&TREE),
        cmocka_unit_test_prestate(test_com_velocity, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_com_velocity, (void *)&TREE),
        cmocka_unit_test_prestate(test_momentum_conserved_free_flight, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_momentum_conserved_free_flight, (void *)&TREE),
        cmocka_unit_test_prestate(test_gravity_momentum_rates, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_gravity_momentum_rates, (void *)&TREE),
        cmocka_unit_test_prestate(test_virtual_work, (void *)&MODEL7),
        cmocka_unit_test_prestate(test_virtual_work, (void *)&TREE),
    };
    return cmocka_run_group_tests_name("body", tests, NULL, NULL);
}
