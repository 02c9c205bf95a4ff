/* MTU geometry (muscle/geometry.c) on the GH2010 muscles: lengths at the reference angles, the GH2010
 * sign conventions in clinical terms, virtual work, the length law and its moment arms against the
 * straightforward formulas, and the Jacobian pattern. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/body.h"
#include "core/doc.h"
#include "muscle/muscle.h"
#include "test/util.h"

static hw_skeleton g_skel;
static hw_muscle_set g_set;

static int load_gh2010(void **state)
{
    (void)state;
    return hwt_load_gh2010_muscles(&g_skel, &g_set) ? -1 : 0;
}

/* q with the given clinical angles (deg) for the left leg. */
static void clinical_q(double *q, double hip, double knee, double ankle)
{
    memset(q, 0, sizeof(double) * HW_MAX_Q);
    const char *nm[3] = {"hip_l", "knee_l", "ankle_l"};
    const double v[3] = {hip, knee, ankle};
    for (int k = 0; k < 3; k++) {
        int qi = hw_skeleton_q_index(&g_skel, nm[k]);
        int b = qi - 2;
        q[qi] = (v[k] * HW_DEG - g_skel.body[b].joint_offset) / g_skel.body[b].joint_sign;
    }
}

static double length(const hw_mtu_geom *g, const double *q)
{
    return hw_geom_length(g, q, NULL, NULL);
}

/* At φ = φ_ref for every spanned joint, l_MTU = l_opt + l_slack (exact up to rounding). */
static void test_length_at_reference(void **state)
{
    (void)state;
    double q[HW_MAX_Q];
    /* SOL: φ_ref = 80° → dorsiflexion 10° */
    clinical_q(q, 0, 0, 10);
    const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, "SOL_l")];
    assert_true(fabs(length(&m->g, q) - 0.30) < 1e-12);
    /* GAS: ankle 80° (dorsi 10°), knee 165° (flexion 15°) */
    clinical_q(q, 0, 15, 10);
    m = &g_set.m[hw_muscle_index(&g_set, "GAS_l")];
    assert_true(fabs(length(&m->g, q) - (0.05 + 0.40)) < 1e-12);
    /* HAM: knee 180° (straight), hip 155° (flexion 25°) */
    clinical_q(q, 25, 0, 0);
    m = &g_set.m[hw_muscle_index(&g_set, "HAM_l")];
    assert_true(fabs(length(&m->g, q) - (0.10 + 0.31)) < 1e-12);
}

/* Sign conventions in clinical terms: each muscle lengthens when the joint moves against its action,
 * and its torque points along its action. */
static void test_signs_clinical(void **state)
{
    (void)state;
    struct {
        const char *m;
        int joint; /* 0 hip, 1 knee, 2 ankle */
        double s;  /* +1: the muscle produces + clinical motion (hip flex, knee flex, dorsiflex) */
    } c[] = {{"SOL_l", 2, -1}, {"TA_l", 2, +1}, {"GAS_l", 2, -1}, {"GAS_l", 1, +1}, {"VAS_l", 1, -1},
             {"HAM_l", 1, +1}, {"HAM_l", 0, -1}, {"GLU_l", 0, -1}, {"HFL_l", 0, +1}};
    const char *jn[3] = {"hip_l", "knee_l", "ankle_l"};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, c[k].m)];
        double q0[HW_MAX_Q], q1[HW_MAX_Q];
        double ang[3] = {10, 10, 0}, ang1[3] = {10, 10, 0};
        ang1[c[k].joint] += 1.0; /* +1° of clinical motion */
        clinical_q(q0, ang[0], ang[1], ang[2]);
        clinical_q(q1, ang1[0], ang1[1], ang1[2]);
        double dl = length(&m->g, q1) - length(&m->g, q0);
        /* moving along the action shortens the muscle */
        assert_true(dl * c[k].s < 0);
        /* torque on q, converted to clinical: τ_clin = τ_q·dq/dθ = τ_q·sign */
        double Q[HW_MAX_Q] = {0};
        hw_geom_add_torques(&m->g, q0, 1000.0, Q);
        int qi = hw_skeleton_q_index(&g_skel, jn[c[k].joint]);
        double tclin = Q[qi] * g_skel.body[qi - 2].joint_sign;
        assert_true(tclin * c[k].s > 0);
    }
}

/* Virtual work τ·δq = −F·δl for the consistent torque arm (central differences: error O(δ²) ≈ 1e-10
 * of the arm at δ = 1e-5 rad; tolerance 1e-8 m relative), and GH2010's arm r·cos(φ − φ_max) without ρ. */
static void test_virtual_work(void **state)
{
    (void)state;
    for (int i = 0; i < g_set.n; i++) {
        hw_mtu_geom g = g_set.m[i].g;
        double q[HW_MAX_Q];
        clinical_q(q, 20, 30, -5);
        /* right-leg muscles span right joints: set them too */
        const char *rn[3] = {"hip_r", "knee_r", "ankle_r"};
        for (int k = 0; k < 3; k++) q[hw_skeleton_q_index(&g_skel, rn[k])] = 0.2 - 0.15 * k;
        double dl[HW_MTU_MAX_JOINTS];
        hw_geom_length(&g, q, NULL, dl);
        const double F = 1234.0, h = 1e-5;
        g.torque_arm = HW_TORQUE_CONSISTENT;
        hw_geom_finalize(&g);
        for (int j = 0; j < g.nj; j++) {
            double qp[HW_MAX_Q], qm[HW_MAX_Q];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            qp[g.j[j].q] += h;
            qm[g.j[j].q] -= h;
            double dldq = (length(&g, qp) - length(&g, qm)) / (2 * h);
            double Q[HW_MAX_Q] = {0};
            hw_geom_add_torques(&g, q, F, Q);
            assert_true(fabs(Q[g.j[j].q] + F * dldq) < 1e-8 * F);
            assert_true(fabs(dl[j] - dldq) < 1e-9);
            /* GH2010 arm: |τ| = r·|cos(φ − φ_max)|·F for cos joints, r·F for constant ones */
            hw_mtu_geom g2 = g;
            g2.torque_arm = HW_TORQUE_GH2010;
            hw_geom_finalize(&g2);
            double phi = hw_geom_phi(&g2, j, q);
            double arm = g.j[j].kind == HW_ARM_COS ? g.j[j].r * fabs(cos(phi - g.j[j].phi_max)) : g.j[j].r;
            assert_true(fabs(fabs(hw_geom_moment_arm(&g2, j, q)) - arm) < 1e-15);
        }
    }
}

/* The length law written out (muscle/geometry.c's header): l = l_ref + Σ −d·ρ·r·[sin(φ − φ_max) −
 * sin(φ_ref − φ_max)] (cos joints) or −d·ρ·r·(φ − φ_ref), ∂l/∂q = −d·ρ·r·cos(φ − φ_max)·dφ/dq (or
 * −d·ρ·r·dφ/dq); moment arm −∂l/∂q, divided by ρ for the GH2010 torque arm. */
static double ref_length(const hw_mtu_geom *g, const double *q, double *dl_dq, double *arm)
{
    double l = g->l_ref;
    for (int i = 0; i < g->nj; i++) {
        const hw_mtu_joint *j = &g->j[i];
        const double phi = j->phi_q0 + j->dphi_dq * q[j->q];
        if (j->kind == HW_ARM_COS) {
            l += -j->d * j->rho * j->r * (sin(phi - j->phi_max) - sin(j->phi_ref - j->phi_max));
            dl_dq[i] = -j->d * j->rho * j->r * cos(phi - j->phi_max) * j->dphi_dq;
        } else {
            l += -j->d * j->rho * j->r * (phi - j->phi_ref);
            dl_dq[i] = -j->d * j->rho * j->r * j->dphi_dq;
        }
        arm[i] = g->torque_arm == HW_TORQUE_GH2010 ? -dl_dq[i] / j->rho : -dl_dq[i];
    }
    return l;
}

/* hw_geom_length (sin/cos of φ − φ_max by angle addition from those of the coordinate, given or
 * computed), hw_geom_arms_from_dl, hw_geom_moment_arm and hw_geom_add_torques against ref_length for
 * every GH2010 muscle, both torque-arm modes, over a grid of joint angles (−90..90° at every spanned
 * joint, both legs) and at the reference angles (Δl = 0).  Tolerances: the identity's sin/cos carry a
 * few 1e-16 absolute error, times |d ρ r| <= 0.06 m, plus the rounding of the length sum (ulp(0.3 m)
 * = 5.6e-17 m): 1e-15 m on l and on each ∂l/∂q (~10x the expected worst case); an arm adds 1/ρ of
 * that and the rounding of −1/ρ (2 eps relative).  With the cosine and sine swapped, or with the
 * constants of another muscle (not finalized again), the comparison fails: it can fail. */
static void test_length_law(void **state)
{
    (void)state;
    const double eps = 2.220446049250313e-16;
    double worst = 0.0;
    long swapped_fail = 0, stale_fail = 0, n = 0;
    for (int i = 0; i < g_set.n; i++)
        for (int mode = 0; mode < 2; mode++) {
            hw_mtu_geom g = g_set.m[i].g;
            g.torque_arm = mode ? HW_TORQUE_CONSISTENT : HW_TORQUE_GH2010;
            hw_geom_finalize(&g);
            hw_mtu_geom stale = g; /* another muscle's derived constants */
            for (int j = 0; j < g.nj && j < g_set.m[(i + 1) % g_set.n].g.nj; j++) {
                const hw_mtu_joint *o = &g_set.m[(i + 1) % g_set.n].g.j[j];
                stale.j[j].c = o->c, stale.j[j].s_ref = o->s_ref, stale.j[j].c0 = o->c0;
                stale.j[j].s0 = o->s0;
            }
            int has_cos = 0;
            for (int j = 0; j < g.nj; j++) has_cos |= g.j[j].kind == HW_ARM_COS;
            for (int k = 0; k <= 400; k++) {
                double q[HW_MAX_Q] = {0}, cs[HW_MAX_Q][2], sw[HW_MAX_Q][2];
                for (int c = 3; c < g_skel.nq; c++) q[c] = HW_PI / 2 * sin(0.37 * k * c + 0.1 * c);
                if (k == 400) /* every spanned joint at φ_ref */
                    for (int j = 0; j < g.nj; j++)
                        q[g.j[j].q] = (g.j[j].phi_ref - g.j[j].phi_q0) / g.j[j].dphi_dq;
                for (int c = 0; c < g_skel.nq; c++) {
                    cs[c][0] = sw[c][1] = cos(q[c]);
                    cs[c][1] = sw[c][0] = sin(q[c]);
                }
                double dr[HW_MTU_MAX_JOINTS], ar[HW_MTU_MAX_JOINTS], d0[HW_MTU_MAX_JOINTS],
                    d1[HW_MTU_MAX_JOINTS], a0[HW_MTU_MAX_JOINTS], Q[HW_MAX_Q] = {0};
                const double lr = ref_length(&g, q, dr, ar);
                const double l0 = hw_geom_length(&g, q, NULL, d0);
                const double l1 = hw_geom_length(&g, q, (const double (*)[2])cs, d1);
                assert_memory_equal(&l0, &l1, sizeof l0); /* csq = the cos, sin it computes */
                assert_memory_equal(d0, d1, sizeof(double) * (size_t)g.nj);
                worst = fmax(worst, fabs(l0 - lr));
                assert_true(fabs(l0 - lr) < 1e-15);
                if (k == 400) assert_true(fabs(l0 - g.l_ref) < 1e-15);
                hw_geom_arms_from_dl(&g, d0, a0);
                hw_geom_add_torques(&g, q, 1.0, Q);
                for (int j = 0; j < g.nj; j++) {
                    const double tol_a = 1e-15 / g.j[j].rho + 2 * eps * fabs(ar[j]);
                    worst = fmax(worst, fabs(d0[j] - dr[j]));
                    assert_true(fabs(d0[j] - dr[j]) < 1e-15);
                    assert_true(fabs(a0[j] - ar[j]) < tol_a);
                    assert_true(hw_geom_moment_arm(&g, j, q) == a0[j]);
                    assert_true(Q[g.j[j].q] == a0[j]); /* the joints are distinct */
                }
                if (has_cos) {
                    const double ls = hw_geom_length(&g, q, (const double (*)[2])sw, NULL);
                    swapped_fail += fabs(ls - lr) >= 1e-15;
                    stale_fail += fabs(hw_geom_length(&stale, q, NULL, NULL) - lr) >= 1e-15;
                    n++;
                }
            }
        }
    fprintf(stderr, "largest |difference| %.3g m\n", worst);
    assert_true(swapped_fail > n / 2 && stale_fail > n / 2);
}

static void test_pattern(void **state)
{
    (void)state;
    const hw_muscle_def *m = &g_set.m[hw_muscle_index(&g_set, "GAS_l")];
    int cols[8];
    int n = hw_muscle_pattern(&m->g, 20, 21, 0, cols, 8);
    assert_int_equal(n, 4);
    assert_int_equal(cols[0], 20);
    assert_int_equal(cols[1], 21);
    assert_int_equal(cols[2], hw_skeleton_q_index(&g_skel, "ankle_l"));
    assert_int_equal(cols[3], hw_skeleton_q_index(&g_skel, "knee_l"));
    assert_int_equal(hw_muscle_pattern(&m->g, 20, 21, 0, cols, 3), 3); /* capacity respected */
}

int main(void)
{
    const struct CMUnitTest geom[] = {
        cmocka_unit_test(test_length_at_reference), cmocka_unit_test(test_signs_clinical),
        cmocka_unit_test(test_virtual_work),        cmocka_unit_test(test_length_law),
        cmocka_unit_test(test_pattern),
    };
    return cmocka_run_group_tests_name("muscle_geometry", geom, load_gh2010, NULL);
}
