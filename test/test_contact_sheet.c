/* contact/: GH2010's thigh pressure sheet (law sheet).  Checked against its closed form
 * F_y = k·d·max(0, 1 − ẏ/v_max), F_x = 0 with k = m_HAT·g/0.005, v_max = 0.5 m/s (NMS_Model_MechInit.m
 * §1.5): the HAT's weight compresses one sheet 5 mm at rest; its roots and modes (touch-down,
 * lift-off, no friction roots); the `contact:` and `ground: {thigh_sheet: 1}` loaders (point at 4/5
 * of the thigh from the knee, no foot, refused bad values); and the GH2010 walk, which the sheets
 * never touch, bit for bit equal with them on. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact/contact.h"
#include "core/doc.h"
#include "model/walker.h"
#include "test/util.h"

#define M_HAT 53.5
#define G 9.81

static hw_contact_point sheet_point(void)
{
    hw_contact_model m;
    hw_contact_model_init(&m);
    hw_gh2010_ground sh = hw_pressure_sheet_default(M_HAT, G);
    hw_contact_add_point(&m, "s", -1, 0, NULL, -1, HW_CONTACT_SHEET, &sh, NULL);
    return m.pt[0];
}

static void test_force_law_closed_form(void **state)
{
    (void)state;
    hw_contact_point p = sheet_point();
    assert_true(p.gh.k_y == M_HAT * G / 0.005 && p.gh.v_y == 0.5);
    hw_contact_point_state st = {.mode = HW_CONTACT_STICK, .anchor = 1.0};
    const double k = M_HAT * G / 0.005;
    static const double d[] = {0.0, 1e-4, 0.005, 0.02};
    static const double vy[] = {-1.0, -0.1, 0.0, 0.2, 0.5, 0.7};
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
        for (size_t j = 0; j < sizeof vy / sizeof vy[0]; j++) {
            /* a horizontal offset from the "anchor" and a horizontal velocity: no friction force */
            double pos[2] = {0.3, -d[i]}, vel[2] = {2.0, vy[j]}, f[2];
            assert_int_equal(hw_contact_point_force(&p, &st, 0.0, pos, vel, f), 0);
            double r = 1.0 - vy[j] / 0.5;
            double expect = d[i] > 0.0 && r > 0.0 ? k * d[i] * r : 0.0;
            assert_true(fabs(f[1] - expect) <= 1e-12 * (1.0 + expect));
            assert_true(f[0] == 0.0);
            assert_true(hw_contact_point_normal_force(&p, 0.0, pos, vel) == f[1]);
        }
    /* at rest under the HAT's weight: 5 mm */
    double pos[2] = {0.0, -0.005}, vel[2] = {0.0, 0.0}, f[2];
    hw_contact_point_force(&p, &st, 0.0, pos, vel, f);
    assert_true(fabs(f[1] - M_HAT * G) < 1e-9);
    /* in the air: no force even below the line (the mode decides, as for GH2010) */
    hw_contact_point_state air = {.mode = HW_CONTACT_AIR};
    hw_contact_point_force(&p, &air, 0.0, pos, vel, f);
    assert_true(f[0] == 0.0 && f[1] == 0.0);
}

static void test_roots_and_modes(void **state)
{
    (void)state;
    hw_contact_point p = sheet_point();
    hw_contact_point_state st;
    double pos[2] = {0.0, -0.001}, vel[2] = {0.1, 0.0}, g[3];
    hw_contact_point_state_init(&p, &st, 0.0, pos, vel);
    assert_int_equal(st.mode, HW_CONTACT_STICK); /* in contact; moving sideways never slips */
    hw_contact_point_roots(&p, &st, 0.0, pos, vel, g);
    assert_true(fabs(g[0] - 0.001) < 1e-15 && g[1] == 1.0 && g[2] == 1.0);
    /* relaxing faster than v_max: g0 = v_max − ẏ < 0 */
    double fast[2] = {0.0, 0.6};
    hw_contact_point_roots(&p, &st, 0.0, pos, fast, g);
    assert_true(g[0] < 0.0);
    int lift[3] = {-1, 0, 0}, touch[3] = {1, 0, 0}, fric[3] = {0, 1, -1};
    assert_int_equal(hw_contact_point_handle(&p, &st, 0.0, pos, vel, fric), 0);
    assert_int_equal(hw_contact_point_handle(&p, &st, 0.0, pos, vel, lift), 1);
    assert_int_equal(st.mode, HW_CONTACT_AIR);
    assert_int_equal(hw_contact_point_handle(&p, &st, 0.0, pos, vel, touch), 1);
    assert_int_equal(st.mode, HW_CONTACT_STICK);
    double above[2] = {0.0, 0.01};
    hw_contact_point_state_init(&p, &st, 0.0, above, vel);
    assert_int_equal(st.mode, HW_CONTACT_AIR);
    hw_contact_law law;
    assert_int_equal(hw_contact_law_parse("sheet", &law), 0);
    assert_int_equal(law, HW_CONTACT_SHEET);
    assert_string_equal(hw_contact_law_name(HW_CONTACT_SHEET), "sheet");
}

/* gh2010.yaml with `ground:` replaced (includes made absolute) in dir/m.yaml. */
static int ground_variant(const char *dir, const char *ground, char *path, size_t n)
{
    snprintf(path, n, "%s/m.yaml", dir);
    return hwt_write_model_variant("data/models/gh2010.yaml", path, "ground: {law: gh2010, y: 0.0}",
                                   ground);
}

static void test_walker_option(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024];
    static hw_walker_model A, B;
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "sheet"), 0);
    assert_int_equal(ground_variant(dir, "ground: {law: gh2010, y: 0.0, thigh_sheet: 1}", path,
                                    sizeof path), 0);
    assert_int_equal(hw_walker_model_load(&A, path, NULL, err, sizeof err), 0);
    assert_int_equal(hw_walker_model_load(&B, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    assert_int_equal(A.contact.n, B.contact.n + 2);
    assert_int_equal(B.contact.n, 4); /* off by default */
    for (int l = 0; l < 2; l++) {
        const hw_contact_point *p = &A.contact.pt[4 + l];
        assert_int_equal(p->law, HW_CONTACT_SHEET);
        assert_int_equal(p->foot, -1);
        assert_string_equal(p->name, l == 0 ? "thigh_sheet_l" : "thigh_sheet_r");
        assert_string_equal(A.skel.body[p->body].name, l == 0 ? "thigh_l" : "thigh_r");
        /* 4/5 of the 0.5 m thigh from the knee: 0.1 m below the hip */
        assert_true(fabs(p->r[0]) < 1e-15 && fabs(p->r[1] + 0.1) < 1e-15);
        assert_true(p->gh.k_y == 53.5 * 9.81 / 0.005 && p->gh.v_y == 0.5);
    }
    /* the sheets never touch the ground while walking: the same walk bit for bit (1.5 s) */
    A.duration = B.duration = 1.5;
    hw_walker wa, wb;
    assert_int_equal(hw_walker_init(&wa, &A, err, sizeof err), 0);
    assert_int_equal(hw_walker_init(&wb, &B, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&wa), 0);
    assert_int_equal(hw_walker_run(&wb), 0);
    assert_int_equal(wa.ny, wb.ny);
    assert_memory_equal(hw_walker_state(&wa), hw_walker_state(&wb), sizeof(double) * (size_t)wa.ny);
    assert_int_equal(wa.cst.pt[4].n_touch + wa.cst.pt[5].n_touch, 0);
    hw_walker_deinit(&wa);
    hw_walker_deinit(&wb);
    /* bad values: file:line and what was expected */
    static const struct {
        const char *ground, *expect;
    } bad[] = {
        {"ground: {law: gh2010, y: 0.0, thigh_sheet: 2}", "ground.thigh_sheet: expected 0 or 1, got 2"},
        {"ground: {law: gh2010, y: 0.0, thigh_sheet: 1, sheet_at: 1.5}", "sheet_at in [0, 1]"},
        {"ground: {law: gh2010, y: 0.0, thigh_sheet: 1, sheet_k: -1}", "expected sheet_k > 0 N/m"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(ground_variant(dir, bad[i].ground, path, sizeof path), 0);
        err[0] = '\0';
        assert_true(hw_walker_model_load(&A, path, NULL, err, sizeof err) < 0);
        if (!strstr(err, bad[i].expect) || !strstr(err, "m.yaml:"))
            fail_msg("expected '%s' with file:line, got '%s'", bad[i].expect, err);
    }
    hwt_rmtree(dir);
}

static void test_contact_section(void **state)
{
    (void)state;
    hw_skeleton s;
    assert_int_equal(hwt_load_skeleton7(&s), 0);
    assert_true(hw_skeleton_add_point(&s, "ts", 1, 0.0, -0.1) >= 0);
    char err[1024];
    hw_contact_model m;
    const char *ok = "contact:\n  sheet: {v_max: 0.4}\n  points:\n"
                     "    - {point: heel_l, foot: left}\n    - {point: ts, law: sheet}\n"
                     "    - {point: ball_l, law: sheet, sheet: {k: 1000}}\n";
    hw_doc *d = hw_doc_parse(ok, strlen(ok), "c.yaml", err, sizeof err);
    assert_non_null(d);
    assert_int_equal(hw_contact_from_doc(&m, d, &s, err, sizeof err), 0);
    assert_int_equal(m.pt[0].law, HW_CONTACT_GH2010);
    assert_int_equal(m.pt[1].law, HW_CONTACT_SHEET);
    assert_true(m.pt[1].gh.k_y == s.body[0].mass * s.gravity / 0.005 && m.pt[1].gh.v_y == 0.4);
    assert_true(m.pt[2].gh.k_y == 1000.0 && m.pt[2].gh.v_y == 0.4);
    assert_true(m.pt[0].gh.v_y == 0.03); /* the GH2010 point keeps the ground's law */
    hw_doc_destroy(&d);
    const char *bad = "contact:\n  points:\n    - {point: ts, law: sheet, sheet: {k: 0}}\n";
    d = hw_doc_parse(bad, strlen(bad), "c.yaml", err, sizeof err);
    assert_non_null(d);
    assert_true(hw_contact_from_doc(&m, d, &s, err, sizeof err) < 0);
    assert_non_null(strstr(err, "c.yaml:3:"));
    assert_non_null(strstr(err, "'k' must be > 0"));
    hw_doc_destroy(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_force_law_closed_form),
        cmocka_unit_test(test_roots_and_modes),
        cmocka_unit_test(test_walker_option),
        cmocka_unit_test(test_contact_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
