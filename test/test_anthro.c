/* Anthropometric scaling (model/anthro.c): the Dempster leg scaling against Winter's fractions, and
 * the scaled 7-segment body against skeleton7.yaml's names and its standing geometry (hip at leg
 * length, heel and ball on the ground). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/body.h"
#include "model/anthro.h"

#define NQ_MAX HW_MAX_Q

static void load7(hw_skeleton *s)
{
    char err[512] = "";
    if (hw_skeleton_load(s, "data/models/skeleton7.yaml", err, sizeof err) != 0)
        fail_msg("%s", err);
}

static void test_anthropometry(void **state)
{
    (void)state;
    hw_anthro_leg a;
    hw_anthro_leg_scaled(81.9, 0.99, &a);
    /* H = L_leg / 0.530 */
    assert_true(fabs(a.height - 0.99 / 0.53) < 1e-12);
    /* masses add up to the body mass; thigh is 10 % of it (Dempster) */
    assert_true(fabs(a.hat_mass + 2 * (a.mass[0] + a.mass[1] + a.mass[2]) - 81.9) < 1e-9);
    assert_true(fabs(a.mass[0] - 8.19) < 1e-12);
    /* thigh + shank (0.491 H) is close to the leg length minus the ankle height (0.039 H): the
       height fractions are consistent to 1 % of the leg */
    assert_true(fabs((a.length[0] + a.length[1] + 0.039 * a.height) - 0.99) < 0.01);
}

/* Scaled Dempster body: masses add to the participant's, the standing hip height is the leg length,
 * every name of skeleton7 exists. */
static void test_scaled_dempster(void **state)
{
    (void)state;
    hw_skeleton s, ref;
    char err[256];
    load7(&ref);
    const double cases[][2] = {{81.9, 0.99}, {50.1, 0.75}, {80.0, 1.0}};
    for (size_t c = 0; c < 3; c++) {
        const double mass = cases[c][0], leg = cases[c][1];
        assert_int_equal(hw_anthro_skeleton_scaled(&s, mass, leg, err, sizeof err), 0);
        assert_int_equal(s.nq, 9);
        double m = 0;
        for (int i = 0; i < s.nb; i++) {
            m += s.body[i].mass;
            assert_string_equal(s.body[i].name, ref.body[i].name);
            assert_string_equal(s.body[i].joint_name, ref.body[i].joint_name);
            assert_true(s.body[i].joint_sign == ref.body[i].joint_sign);
        }
        assert_true(fabs(m - mass) < 1e-12 * mass); /* fractions sum to 1.000 (Winter Table 4.1) */
        for (int p = 0; p < ref.np; p++)
            assert_true(hw_skeleton_point_index(&s, ref.point[p].name) >= 0);
        /* standing straight with the hip at y = leg length: heel and ball on the ground */
        double q[NQ_MAX] = {0, leg}, z[NQ_MAX] = {0}, pos[2];
        hw_kin k;
        hw_kin_update(&s, q, z, &k);
        const char *pts[] = {"heel_l", "ball_r"};
        for (int i = 0; i < 2; i++) {
            const hw_point_def *p = &s.point[hw_skeleton_point_index(&s, pts[i])];
            hw_kin_point(&s, &k, p->body, p->r, pos, NULL);
            assert_true(fabs(pos[1]) < 1e-12);
        }
        /* thigh mass 10 % of body mass (Dempster via Winter) */
        assert_true(fabs(s.body[1].mass - 0.1 * mass) < 1e-12);
        /* initial state: left foot flat on the ground */
        hw_kin_update(&s, s.q0, s.qd0, &k);
        const hw_point_def *b = &s.point[hw_skeleton_point_index(&s, "ball_l")];
        hw_kin_point(&s, &k, b->body, b->r, pos, NULL);
        assert_true(fabs(pos[1]) < 1e-12);
    }
    assert_true(hw_anthro_skeleton_scaled(&s, -1, 1, err, sizeof err) < 0);
    assert_true(hw_anthro_skeleton_scaled(&s, 70, NAN, err, sizeof err) < 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_anthropometry),
        cmocka_unit_test(test_scaled_dempster),
    };
    return cmocka_run_group_tests_name("anthro", tests, NULL, NULL);
}
