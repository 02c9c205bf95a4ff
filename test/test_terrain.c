/* contact/terrain.c and the contact laws on uneven ground: the profile's features against their
 * closed forms (step, slope, blended kink; the random profile's RMS height, smoothness and
 * determinism per seed); a point mass on a slope under the GH2010 law (at rest: normal penetration
 * m g cos α / k_y and stiction stretch m g sin α / k_x; sliding: a = g (sin α − μ_slide cos α);
 * frictionless: a = g sin α), a mass running over a rounded step at two tolerances; the model
 * file's terrain section and its errors; and the GH2010 walk over a 0 cm step and a 0° slope (and a
 * real step far ahead) equal to the level walk bit for bit, a step within reach not. */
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
#include "contact/terrain.h"
#include "core/sim.h"
#include "model/walker.h"
#include "test/util.h"

#define M 80.0
#define G 9.81
#define DEG (3.14159265358979323846 / 180.0)

/* |a − b| <= tol, with both values in the message. */
#define assert_double_equal(a, b, tol)                                                               \
    do {                                                                                           \
        double a_ = (a), b_ = (b);                                                                 \
        if (!(fabs(a_ - b_) <= (tol)))                                                             \
            fail_msg("%s = %.12g, expected %.12g (tolerance %g)", #a, a_, b_, (double)(tol));      \
    } while (0)

/* ---- the profile -------------------------------------------------------------------------------- */

static void test_level_is_exactly_zero(void **state)
{
    (void)state;
    hw_terrain t;
    hw_terrain_init(&t);
    assert_false(hw_terrain_active(&t));
    for (double x = -20.0; x < 80.0; x += 0.37) {
        double dh = 1.0;
        assert_true(hw_terrain_height(&t, x, &dh) == 0.0);
        assert_true(dh == 0.0);
    }
}

/* dh against a central difference of h, relative to the feature's scale. */
static void check_slope(const hw_terrain *t, double x0, double x1, double tol)
{
    for (double x = x0; x <= x1; x += (x1 - x0) / 997.0) {
        double dh, e = 1e-7;
        hw_terrain_height(t, x, &dh);
        double fd = (hw_terrain_height(t, x + e, NULL) - hw_terrain_height(t, x - e, NULL)) / (2 * e);
        if (fabs(fd - dh) > tol)
            fail_msg("x = %.6f: dh %.9g, central difference %.9g", x, dh, fd);
    }
}

static void test_step_and_slope_closed_forms(void **state)
{
    (void)state;
    char err[256];
    hw_terrain t;
    hw_terrain_init(&t);
    assert_int_equal(hw_terrain_set(&t, "step.x", 2.0, "step.x", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "step.height", -0.04, "step.height", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "step.width", 0.02, "step.width", err, sizeof err), 0);
    assert_true(hw_terrain_height(&t, 1.99, NULL) == 0.0);
    assert_true(hw_terrain_height(&t, 2.01, NULL) == -0.04);
    assert_double_equal(hw_terrain_height(&t, 2.0, NULL), -0.02, 1e-15);
    double dh;
    hw_terrain_height(&t, 2.0, &dh);
    assert_double_equal(dh, 1.875 * -0.04 / 0.02, 1e-12); /* steepest: S'(½) = 15/8 */
    check_slope(&t, 1.98, 2.02, 1e-5);

    hw_terrain_init(&t);
    assert_int_equal(hw_terrain_set(&t, "slope.x", 1.0, "s", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "slope.angle_deg", 8.0, "s", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "slope.blend", 0.5, "s", err, sizeof err), 0);
    assert_true(hw_terrain_height(&t, 0.75, NULL) == 0.0);
    for (double x = 1.25; x < 9.0; x += 0.5) {
        assert_double_equal(hw_terrain_height(&t, x, &dh), tan(8 * DEG) * (x - 1.0), 1e-12);
        assert_double_equal(dh, tan(8 * DEG), 1e-15);
    }
    /* the blend: C¹ (value and slope continuous at both ends), h(x_s) = tan α · b·P(½) */
    const double p_half = 1.0 / 64 - 3.0 / 32 + 2.5 / 16; /* P(½) */
    assert_double_equal(hw_terrain_height(&t, 1.0, NULL), tan(8 * DEG) * 0.5 * p_half, 1e-15);
    check_slope(&t, 0.6, 1.4, 1e-7);
}

static void test_random_profile(void **state)
{
    (void)state;
    char err[256];
    hw_terrain t, u;
    hw_terrain_init(&t);
    assert_int_equal(hw_terrain_set(&t, "random.x", 0.0, "r", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "random.length", 2000.0, "r", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "random.roughness", 0.01, "r", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "random.correlation", 0.25, "r", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&t, "random.seed", 7, "r", err, sizeof err), 0);
    /* RMS over 2 km (8000 correlation lengths: the estimate's scatter ~ 1/√8000 ≈ 1 %) */
    double s2 = 0.0, s1 = 0.0;
    int cnt = 0;
    for (double x = 1.0; x < 1999.0; x += 0.0173, cnt++) {
        double h = hw_terrain_height(&t, x, NULL);
        s1 += h;
        s2 += h * h;
    }
    double rms = sqrt(s2 / cnt), mean = s1 / cnt;
    assert_true(fabs(rms - 0.01) < 0.0005);
    assert_true(fabs(mean) < 0.0005);
    check_slope(&t, 10.0, 12.0, 1e-6);     /* C¹ across knots */
    assert_true(hw_terrain_height(&t, -0.1, NULL) == 0.0 && hw_terrain_height(&t, 2000.1, NULL) == 0.0);
    /* deterministic per seed, in any order of evaluation; another seed another profile */
    u = t;
    double a = hw_terrain_height(&t, 37.3, NULL);
    for (double x = 500.0; x > 0.0; x -= 3.1)
        (void)hw_terrain_height(&u, x, NULL);
    assert_true(hw_terrain_height(&u, 37.3, NULL) == a);
    assert_true(hw_terrain_normal(7, 12345) == hw_terrain_normal(7, 12345));
    assert_int_equal(hw_terrain_set(&u, "random.seed", 8, "r", err, sizeof err), 0);
    assert_true(hw_terrain_height(&u, 37.3, NULL) != a);
    /* bad values are refused with the path and the expected range */
    assert_int_equal(hw_terrain_set(&u, "random.seed", 1.5, "ground.terrain.random.seed", err, sizeof err),
                     HW_ERR_INVALID);
    assert_non_null(strstr(err, "ground.terrain.random.seed: expected an integer seed"));
    assert_int_equal(hw_terrain_set(&u, "slope.angle_deg", 60, "p", err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hw_terrain_set(&u, "step.depth", 1, "p", err, sizeof err), HW_ERR_NOTFOUND);
}

/* ---- a point mass on a slope -------------------------------------------------------------------- */

typedef struct pm {
    hw_contact_model cm;
    hw_contact_point_state st;
} pm;

static int pm_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    pm *u = user;
    double f[2];
    hw_ground_at g = hw_contact_ground_at(&u->cm, y[0]);
    if (hw_contact_point_force_on(&u->cm.pt[0], &u->st, &g, y, y + 2, f))
        return 1;
    yd[0] = y[2];
    yd[1] = y[3];
    yd[2] = f[0] / M;
    yd[3] = f[1] / M - G;
    return 0;
}

static int pm_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    pm *u = user;
    hw_ground_at gr = hw_contact_ground_at(&u->cm, y[0]);
    hw_contact_point_roots_on(&u->cm.pt[0], &u->st, &gr, y, y + 2, g);
    return 0;
}

static int pm_handler(double t, double *y, const int *fired, void *user)
{
    (void)t;
    pm *u = user;
    hw_ground_at g = hw_contact_ground_at(&u->cm, y[0]);
    hw_contact_point_handle_on(&u->cm.pt[0], &u->st, &g, y, y + 2, fired);
    return HW_SIM_CONTINUE;
}

/* A mass on a plane of angle alpha_deg (the slope starts at x = 0; the mass at x = 5 m), placed on
 * the surface at rest. */
static hw_sim *pm_sim(pm *u, hw_contact_law law, double alpha_deg, double mu_stick, double mu_slide,
                      double rtol, const double *y0_or_null)
{
    char err[256] = "";
    memset(u, 0, sizeof *u);
    hw_contact_model_init(&u->cm);
    hw_gh2010_ground gh = hw_gh2010_ground_default(M, G);
    gh.mu_stick = mu_stick;
    gh.mu_slide = mu_slide;
    double r[2] = {0, 0};
    hw_contact_add_point(&u->cm, "p", -1, 0, r, -1, law, &gh, NULL);
    assert_int_equal(hw_terrain_set(&u->cm.terrain, "slope.x", 0.0, "s", err, sizeof err), 0);
    assert_int_equal(hw_terrain_set(&u->cm.terrain, "slope.angle_deg", alpha_deg, "s", err, sizeof err),
                     0);
    /* at the static penetration m g cos α / k_y along the normal: the normal law's settling is
     * slow (rate v_y / d ≈ 3 /s), the tangential motion is what is measured */
    hw_ground_at g0 = hw_contact_ground_at(&u->cm, 5.0);
    double y0[4] = {5.0, g0.h - M * G / gh.k_y, 0.0, 0.0};
    if (y0_or_null)
        memcpy(y0, y0_or_null, sizeof y0);
    hw_sim_config c = hw_sim_default_config();
    c.rtol = rtol;
    c.atol = rtol * 1e-3;
    hw_sim *sim = hw_sim_create(&c, pm_rhs, u, err, sizeof err);
    if (!sim)
        fail_msg("%s", err);
    assert_true(hw_sim_add_part(sim, "pm", 4) >= 0);
    int dir[3] = {0, 0, 0};
    assert_true(hw_sim_add_events(sim, 3, dir, pm_roots, pm_handler, u) >= 0);
    g0 = hw_contact_ground_at(&u->cm, y0[0]);
    hw_contact_point_state_init_on(&u->cm.pt[0], &u->st, &g0, y0, y0 + 2);
    assert_int_equal(hw_sim_start(sim, 0.0, y0), 0);
    return sim;
}

/* Below the friction cone (tan 20° = 0.36 < μ_stick 0.9) the mass comes to rest held by the
 * stiction spring: normal penetration m g cos α / k_y (1 cm · cos α), spring stretch
 * m g sin α / k_x down the slope (10 cm · sin α), and no creep. */
static void test_rest_on_slope(void **state)
{
    (void)state;
    static pm u;
    const double a = 20.0 * DEG;
    hw_sim *sim = pm_sim(&u, HW_CONTACT_GH2010, 20.0, 0.9, 0.8, 1e-8, NULL);
    assert_int_equal(hw_sim_run(sim, 30.0), HW_SIM_REACHED_END);
    const double *y = hw_sim_state(sim);
    assert_int_equal(u.st.mode, HW_CONTACT_STICK);
    hw_ground_at g = hw_contact_ground_at(&u.cm, y[0]);
    double d = (g.h - y[1]) * g.c;
    const hw_gh2010_ground *gh = &u.cm.pt[0].gh;
    assert_double_equal(d, M * G * cos(a) / gh->k_y, 1e-3 * M * G / gh->k_y);
    double stretch = (y[0] - u.st.anchor) * g.c + (y[1] - u.st.anchor_y) * g.s;
    assert_double_equal(stretch, -M * G * sin(a) / gh->k_x, 1e-3 * M * G / gh->k_x);
    assert_true(fabs(y[2]) < 1e-6 && fabs(y[3]) < 1e-6);
    double x = y[0];
    assert_int_equal(hw_sim_run(sim, 40.0), HW_SIM_REACHED_END);
    assert_true(fabs(hw_sim_state(sim)[0] - x) < 1e-7);
    hw_sim_destroy(&sim);
}

/* Tangential speed of the state. */
static double vt_of(const pm *u, const double *y)
{
    hw_ground_at g = hw_contact_ground_at(&u->cm, y[0]);
    return g.c * y[2] + g.s * y[3];
}

/* Steady sliding down the slope: dv_t/dt = −g (sin α − μ_slide cos α) (downhill is −t); and
 * frictionless (the sheet law: the same normal law without friction): −g sin α. */
static void test_slide_on_slope(void **state)
{
    (void)state;
    static pm u;
    for (int frictionless = 0; frictionless < 2; frictionless++) {
        const double a = 30.0 * DEG, mu = 0.2;
        hw_sim *sim = pm_sim(&u, frictionless ? HW_CONTACT_SHEET : HW_CONTACT_GH2010, 30.0, 0.3, mu,
                             1e-8, NULL);
        assert_int_equal(hw_sim_run(sim, 0.5), HW_SIM_REACHED_END);
        double v1 = vt_of(&u, hw_sim_state(sim));
        assert_int_equal(hw_sim_run(sim, 1.0), HW_SIM_REACHED_END);
        double v2 = vt_of(&u, hw_sim_state(sim));
        if (!frictionless)
            assert_int_equal(u.st.mode, HW_CONTACT_SLIP);
        double acc = (v2 - v1) / 0.5;
        double want = -G * (sin(a) - (frictionless ? 0.0 : mu * cos(a)));
        if (fabs(acc - want) > 1e-4 * fabs(want))
            fail_msg("frictionless %d: a %.8f, expected %.8f", frictionless, acc, want);
        hw_sim_destroy(&sim);
    }
}

/* A frictionless mass running at 1 m/s into a 2 cm step up (rounded over 1 cm): it climbs it and
 * carries on below the speed energy allows, and the trajectory agrees at rtol 1e-6 and 1e-9 to
 * 1e-4 m and m/s (measured: 4e-6; the C² edge needs no event). */
static void test_run_over_step(void **state)
{
    (void)state;
    static pm u;
    double xe[2], ve[2];
    for (int k = 0; k < 2; k++) {
        const double y0[4] = {4.0, -M * G / hw_gh2010_ground_default(M, G).k_y, 1.0, 0.0};
        hw_sim *sim = pm_sim(&u, HW_CONTACT_SHEET, 0.0, 0.9, 0.8, k ? 1e-9 : 1e-6, y0);
        char err[128];
        assert_int_equal(hw_terrain_set(&u.cm.terrain, "step.x", 4.5, "s", err, sizeof err), 0);
        assert_int_equal(hw_terrain_set(&u.cm.terrain, "step.height", 0.02, "s", err, sizeof err), 0);
        assert_int_equal(hw_sim_run(sim, 2.0), HW_SIM_REACHED_END);
        xe[k] = hw_sim_state(sim)[0];
        ve[k] = hw_sim_state(sim)[2];
        assert_true(hw_sim_state(sim)[1] > 0.0); /* on the upper level */
        hw_sim_destroy(&sim);
    }
    /* the steep edge (75°) takes most of the speed: the normal law is strongly damped */
    assert_true(ve[1] > 0.0 && ve[1] < sqrt(1.0 - 2.0 * G * 0.02));
    if (fabs(xe[0] - xe[1]) > 1e-4 || fabs(ve[0] - ve[1]) > 1e-4)
        fail_msg("rtol 1e-6 vs 1e-9: x %.9f / %.9f, v %.9f / %.9f", xe[0], xe[1], ve[0], ve[1]);
}

/* ---- the walker ----------------------------------------------------------------------------------- */

static int walk_variant(const char *ground, hw_walker *w, hw_walker_model *m)
{
    char dir[256], path[512], err[1024];
    if (hwt_mkdtemp(dir, sizeof dir, "terrain") != 0)
        return -1;
    snprintf(path, sizeof path, "%s/m.yaml", dir);
    int st = hwt_write_model_variant("data/models/gh2010.yaml", path, "ground: {law: gh2010, y: 0.0}",
                                     ground);
    if (st == 0 && (st = hw_walker_model_load(m, path, NULL, err, sizeof err)) != 0)
        fprintf(stderr, "%s\n", err);
    hwt_rmtree(dir);
    if (st)
        return st;
    if ((st = hw_walker_init(w, m, err, sizeof err)) != 0 || (st = hw_walker_run(w)) != 0)
        fprintf(stderr, "%s\n", err);
    return st;
}

static int same_walk(const hw_walker *a, const hw_walker *b)
{
    return a->nrec == b->nrec && memcmp(a->rec, b->rec, (size_t)a->nrec * sizeof *a->rec) == 0 &&
           memcmp(hw_walker_state(a), hw_walker_state(b), (size_t)a->ny * sizeof(double)) == 0;
}

/* The whole GH2010 walk (the model's 20 s). */
static void test_walk_level_equivalents(void **state)
{
    (void)state;
    static hw_walker_model m[2];
    static hw_walker w[2];
    assert_int_equal(walk_variant("ground: {law: gh2010, y: 0.0}", &w[0], &m[0]), 0);
    static const char *const same[] = {
        "ground: {law: gh2010, y: 0.0, terrain: {step: {x: 1.0, height: 0.0}, slope: {x: 1.0, "
        "angle_deg: 0}, random: {x: 1.0, roughness: 0}}}",
        /* a real step and slope, far beyond the walk: the terrain's code runs, level under the feet */
        "ground: {law: gh2010, y: 0.0, terrain: {step: {x: 1000, height: 0.05}, slope: {x: 1000, "
        "angle_deg: 5}}}",
    };
    for (int k = 0; k < 2; k++) {
        assert_int_equal(walk_variant(same[k], &w[1], &m[1]), 0);
        assert_true(hw_terrain_active(&m[1].contact.terrain) == (k == 1));
        if (!same_walk(&w[0], &w[1]))
            fail_msg("'%s' differs from level ground", same[k]);
        hw_walker_deinit(&w[1]);
    }
    /* a 1 cm step within the walk's reach changes it (the comparison can fail) */
    assert_int_equal(walk_variant("ground: {law: gh2010, y: 0.0, terrain: {step: {x: 1.0, height: 0.01}}}",
                                  &w[1], &m[1]),
                     0);
    assert_false(same_walk(&w[0], &w[1]));
    hw_walker_deinit(&w[1]);
    hw_walker_deinit(&w[0]);
}

static void test_model_file_errors(void **state)
{
    (void)state;
    static hw_walker_model m;
    static const struct {
        const char *ground, *msg;
    } bad[] = {
        {"ground: {law: gh2010, terrain: {stairs: {x: 1}}}", "unknown key 'stairs'"},
        {"ground: {law: gh2010, terrain: {step: {x: 1, depth: 1}}}", "unknown key 'depth'"},
        {"ground: {law: gh2010, terrain: {slope: {angle_deg: 50}}}",
         "slope.angle_deg: expected |angle_deg| <= 45"},
        {"ground: {law: gh2010, terrain: {random: {seed: -1}}}", "random.seed: expected an integer seed"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char dir[256], path[512], err[1024] = "";
        assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "terrain"), 0);
        snprintf(path, sizeof path, "%s/m.yaml", dir);
        assert_int_equal(hwt_write_model_variant("data/models/gh2010.yaml", path,
                                                 "ground: {law: gh2010, y: 0.0}", bad[i].ground),
                         0);
        assert_true(hw_walker_model_load(&m, path, NULL, err, sizeof err) != 0);
        hwt_rmtree(dir);
        if (!strstr(err, bad[i].msg) || !strstr(err, "m.yaml:"))
            fail_msg("'%s': message '%s', expected file:line and '%s'", bad[i].ground, err, bad[i].msg);
    }
    /* the parameter path */
    char err[1024];
    assert_int_equal(hw_walker_model_load(&m, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&m, "ground.terrain.step.height", 0.03, err, sizeof err), 0);
    assert_true(m.contact.terrain.step_h == 0.03);
    assert_true(hw_walker_set_param(&m, "ground.terrain.step.hieght", 0.03, err, sizeof err) != 0);
    assert_non_null(strstr(err, "ground.terrain.step.height"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_level_is_exactly_zero),
        cmocka_unit_test(test_step_and_slope_closed_forms),
        cmocka_unit_test(test_random_profile),
        cmocka_unit_test(test_rest_on_slope),
        cmocka_unit_test(test_slide_on_slope),
        cmocka_unit_test(test_run_over_step),
        cmocka_unit_test(test_walk_level_equivalents),
        cmocka_unit_test(test_model_file_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
