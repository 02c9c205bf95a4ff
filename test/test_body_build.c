/* Building a skeleton (core/body.c, core/body_load.c): the shipped skeleton7's initial posture and
 * standing geometry against the numbers in its file and the builder's refusals (the dynamics on built
 * skeletons: test_body; the scaled Dempster body: test_anthro). */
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

static void load7(hw_skeleton *s)
{
    char err[512] = "";
    if (hw_skeleton_load(s, MODEL, err, sizeof err) != 0)
        fail_msg("%s", err);
}

/* The shipped initial state and the clinical-angle convention. */
static void test_skeleton7_initial_posture(void **state)
{
    (void)state;
    hw_skeleton s;
    load7(&s);
    hw_kin k;
    hw_kin_update(&s, s.q0, s.qd0, &k);
    const struct {
        const char *joint;
        double deg;
    } want[] = {{"hip_l", 5}, {"knee_l", 5}, {"ankle_l", 5}, {"hip_r", 40}, {"knee_r", 5}, {"ankle_r", 0}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const int b = hw_skeleton_q_index(&s, want[i].joint) - 2;
        /* degrees given in the file, converted once: 1e-12 */
        assert_true(fabs(hw_kin_clinical_angle(&s, &k, b) / HW_DEG - want[i].deg) < 1e-12);
    }
    /* the left (stance) foot is flat on the ground: heel and ball at y = 0 within the 1e-6 m the file
     * rounds y to */
    const char *pts[] = {"heel_l", "ball_l"};
    for (int i = 0; i < 2; i++) {
        const hw_point_def *p = &s.point[hw_skeleton_point_index(&s, pts[i])];
        double pos[2];
        hw_kin_point(&s, &k, p->body, p->r, pos, NULL);
        assert_true(fabs(pos[1]) < 1e-6);
    }
    assert_true(s.qd0[0] == 1.3);
    /* standing straight (q = 0, y = 1): hip at 1 m, ankle on the ground, HAT top at 1.8 m */
    double q[NQ_MAX] = {0, 1.0}, z[NQ_MAX] = {0};
    hw_kin_update(&s, q, z, &k);
    const hw_point_def *a = &s.point[hw_skeleton_point_index(&s, "ankle_r")];
    const hw_point_def *t = &s.point[hw_skeleton_point_index(&s, "hat_top")];
    double pa[2], pt[2], c[2];
    hw_kin_point(&s, &k, a->body, a->r, pa, NULL);
    hw_kin_point(&s, &k, t->body, t->r, pt, NULL);
    assert_true(fabs(pa[1]) < 1e-15 && fabs(pt[1] - 1.8) < 1e-15);
    /* standing COM height: (53.5·1.35 + 2·(8.5·0.8 + 3.5·0.3 + 1.25·0)) / 80 */
    hw_kin_com(&s, &k, c, NULL);
    assert_true(fabs(c[1] - (53.5 * 1.35 + 2 * (8.5 * 0.8 + 3.5 * 0.3)) / 80.0) < 1e-14);
}

/* Builder errors and a non-positive-definite M. */
static void test_builder_errors(void **state)
{
    (void)state;
    hw_skeleton s;
    char err[256];
    hw_skeleton_init(&s);
    hw_body_def bad = {.name = "b", .parent = 0, .mass = 1, .inertia = 1, .joint_name = "j", .joint_sign = 1};
    assert_true(hw_skeleton_add_body(&s, &bad) < 0); /* the first body must be the base */
    hw_body_def base = {.name = "b", .parent = -1, .mass = 1, .inertia = 1};
    assert_int_equal(hw_skeleton_add_body(&s, &base), 0);
    assert_true(hw_skeleton_add_body(&s, &bad) < 0); /* duplicate body name */
    hw_body_def c = {.name = "c", .parent = 0, .mass = 1, .inertia = -1, .joint_name = "j", .joint_sign = 1};
    assert_true(hw_skeleton_add_body(&s, &c) < 0);
    c.inertia = 1;
    c.joint_sign = 0.5;
    assert_true(hw_skeleton_add_body(&s, &c) < 0);
    c.joint_sign = -1;
    memcpy(c.joint_name, "x", 2);
    assert_true(hw_skeleton_add_body(&s, &c) < 0); /* reserved coordinate name */
    memcpy(c.joint_name, "j", 2);
    assert_int_equal(hw_skeleton_add_body(&s, &c), 1);
    assert_true(hw_skeleton_add_point(&s, "p", 5, 0, 0) < 0);
    assert_int_equal(hw_skeleton_add_point(&s, "p", 1, 0, 0), 0);
    assert_true(hw_skeleton_add_point(&s, "p", 1, 0, 0) < 0);
    assert_int_equal(hw_skeleton_validate(&s, err, sizeof err), 0);
    s.body[1].mass = -2; /* corrupt after the fact: validate catches it, FD refuses */
    assert_true(hw_skeleton_validate(&s, err, sizeof err) < 0);
    assert_non_null(strstr(err, "mass"));
    double q[4] = {0}, qd[4] = {0}, Q[4] = {0}, qdd[4], work[32];
    hw_kin k;
    hw_kin_update(&s, q, qd, &k);
    assert_int_equal(hw_dyn_forward(&s, &k, Q, qdd, work), HW_ERR_NUMERIC);
    assert_int_equal(hw_dyn_factor(&s, &k, work, NULL), HW_ERR_NUMERIC);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_skeleton7_initial_posture),
        cmocka_unit_test(test_builder_errors),
    };
    return cmocka_run_group_tests_name("body_build", tests, NULL, NULL);
}
