/* model/walker_push.c: a push on the HAT.  On a free body (the GH2010 walker high above its ground,
 * muscles and joint limits acting, all internal) the change of the total linear momentum equals
 * the push's impulse plus gravity's, F·T·(cos a, sin a) + (0, −m g t); without the push the
 * horizontal momentum stays; a push of 0 N is the unpushed walk bit for bit; a push at a gait phase
 * starts at t_event + phase·(t_event − t_previous event); the model file's section and the
 * command line's form refuse bad values with a message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/walker.h"
#include "test/util.h"

#define MODEL "data/models/gh2010.yaml"

static hw_walker_model M0;

static int setup(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&M0, MODEL, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static void momentum(const hw_walker *w, const double *y, double p[2])
{
    const hw_skeleton *s = &w->m->skel;
    static hw_kin k;
    hw_kin_update(s, y + w->off_q, y + w->off_qd, &k);
    double L;
    hw_kin_momentum(s, &k, p, &L);
}

/* The walker in the air: the ground 10 m below, no fall height; T_END s of flight. */
#define T_END 0.4
static void flight(hw_walker_model *m, const char *push, double dp[2], double p0[2])
{
    char err[1024];
    *m = M0;
    m->contact.ground_y = -10.0;
    assert_int_equal(hw_walker_set_param(m, "run.fall_height", 0.0, err, sizeof err), 0);
    if (push && hw_walker_set_push(m, push, err, sizeof err) != 0)
        fail_msg("%s", err);
    m->duration = T_END;
    m->atol_q = 1e-8; /* the balance is checked to 1e-4 N·s: coordinates tighter than the model's 1e-6 */
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, m, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    assert_true(w.nrec > 2);
    /* the state at t = 0 from the first sample */
    static double y0[256];
    assert_true(w.ny <= 256);
    memcpy(y0, hw_walker_state(&w), sizeof(double) * (size_t)w.ny);
    memcpy(y0 + w.off_q, w.rec[0].q, sizeof(double) * (size_t)w.nq);
    memcpy(y0 + w.off_qd, w.rec[0].qd, sizeof(double) * (size_t)w.nq);
    double p1[2];
    momentum(&w, y0, p0);
    momentum(&w, hw_walker_state(&w), p1);
    assert_true(w.rec[0].t == 0.0 && fabs(w.t_end - T_END) < 1e-12);
    dp[0] = p1[0] - p0[0];
    dp[1] = p1[1] - p0[1];
    hw_walker_deinit(&w);
}

static void test_momentum_equals_impulse(void **state)
{
    (void)state;
    static hw_walker_model m;
    double dp[2], p0[2];
    const double mg = M0.mass * M0.skel.gravity;
    /* no push: only gravity's impulse (the horizontal momentum is conserved to the integrator's
     * accuracy: the muscles, limits and joints are internal) */
    flight(&m, NULL, dp, p0);
    assert_true(fabs(p0[0]) > 50.0); /* 1.3 m/s forward: a real momentum to keep */
    assert_true(fabs(dp[0]) < 1e-4);
    assert_true(fabs(dp[1] + mg * T_END) < 1e-4);
    /* 300 N at 30° for 0.1 s from t = 0.1 s: 30 N·s */
    const double F = 300.0, a = 30.0 * 3.14159265358979323846 / 180.0, T = 0.1;
    flight(&m, "force=300,angle_deg=30,duration=0.1,t=0.1", dp, p0);
    double ix = F * T * cos(a), iy = F * T * sin(a) - mg * T_END;
    if (fabs(dp[0] - ix) > 1e-4 || fabs(dp[1] - iy) > 1e-4)
        fail_msg("momentum change (%.8f, %.8f), impulse (%.8f, %.8f) N s", dp[0], dp[1], ix, iy);
    /* backwards, from t = 0 */
    flight(&m, "force=-200,angle_deg=0,duration=0.05,t=0", dp, p0);
    assert_true(fabs(dp[0] - (-200.0 * 0.05)) < 1e-4);
}

static void test_zero_push_and_phase(void **state)
{
    (void)state;
    static hw_walker_model m;
    char err[1024];
    hw_walker w0, w1;
    m = M0;
    m.duration = 3.0;
    assert_int_equal(hw_walker_init(&w0, &m, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w0), 0);
    static hw_walker_model m1;
    m1 = m;
    assert_int_equal(hw_walker_set_push(&m1, "force=0,t=1", err, sizeof err), 0);
    assert_int_equal(hw_walker_init(&w1, &m1, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w1), 0);
    assert_true(w0.nrec == w1.nrec && memcmp(w0.rec, w1.rec, sizeof *w0.rec * (size_t)w0.nrec) == 0);
    hw_walker_deinit(&w1);
    /* at half the gait cycle after the 2nd touchdown of the right leg: the touchdowns from the
     * unpushed walk's log (the same walk up to the push) */
    double td[3];
    int ntd = 0;
    for (int i = 0; i < w0.cd.nlog && ntd < 3; i++)
        if (w0.cd.log[i].event == HW_EV_TOUCHDOWN && w0.cd.log[i].leg == 1)
            td[ntd++] = w0.cd.log[i].t;
    assert_int_equal(ntd, 3);
    assert_int_equal(w0.cd.events[1][HW_EV_TOUCHDOWN], 3); /* every touchdown is in the log */
    m1 = m;
    assert_int_equal(hw_walker_set_push(&m1, "force=50,duration=0.05,event=touchdown,leg=r,count=2,phase=0.5",
                                        err, sizeof err),
                     0);
    assert_int_equal(hw_walker_init(&w1, &m1, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w1), 0);
    const double want = td[1] + 0.5 * (td[1] - td[0]);
    assert_true(want + 0.05 < m.duration);
    if (!(fabs(w1.push_on - want) <= 1e-9 && fabs(w1.push_off - want - 0.05) <= 1e-9))
        fail_msg("push on %.9f off %.9f, expected %.9f", w1.push_on, w1.push_off, want);
    /* the walk is the unpushed one until the push starts, different after */
    int k = 0;
    while (k < w0.nrec && w0.rec[k].t < want)
        k++;
    assert_true(k > 10 && memcmp(w0.rec, w1.rec, sizeof *w0.rec * (size_t)(k - 1)) == 0);
    assert_true(memcmp(hw_walker_state(&w0), hw_walker_state(&w1), sizeof(double) * (size_t)w0.ny) != 0);
    hw_walker_deinit(&w1);
    hw_walker_deinit(&w0);
}

static void test_bad_push(void **state)
{
    (void)state;
    static hw_walker_model m;
    static const struct {
        const char *spec, *msg;
    } bad[] = {
        {"force=abc", "push force=abc: expected a number"},
        {"force=10,colour=3", "unknown key 'colour'"},
        {"force", "expected KEY=VALUE"},
        {"duration=0", "push.duration: expected 0 < duration <= 10 s"},
        {"event=jump", "push event 'jump'"},
        {"leg=x", "push leg 'x'"},
        {"phase=0.3,event=touchdown,count=1", "a phase needs an event and count >= 2"},
        {"phase=1.0", "push.phase: expected 0 <= phase < 1"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char err[1024] = "";
        m = M0;
        assert_true(hw_walker_set_push(&m, bad[i].spec, err, sizeof err) != 0);
        if (!strstr(err, bad[i].msg))
            fail_msg("'%s': message '%s', expected '%s'", bad[i].spec, err, bad[i].msg);
        assert_true(m.push.force == 0.0); /* unchanged */
    }
    /* parameter paths and the model file's section */
    char err[1024];
    m = M0;
    assert_int_equal(hw_walker_set_param(&m, "push.force", -120, err, sizeof err), 0);
    assert_true(m.push.force == -120.0);
    assert_true(hw_walker_set_param(&m, "push.phase", 0.5, err, sizeof err) != 0);
    assert_non_null(strstr(err, "a phase needs an event"));
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "push"), 0);
    snprintf(path, sizeof path, "%s/m.yaml", dir);
    assert_int_equal(hwt_write_model_variant(MODEL, path, "muscle_initial: {a: 0.01}",
                                             "muscle_initial: {a: 0.01}\npush: {force: 80, event: "
                                             "liftoff, leg: r, count: 2, phase: 0.25}"),
                     0);
    assert_int_equal(hw_walker_model_load(&m, path, NULL, err, sizeof err), 0);
    assert_true(m.push.force == 80.0 && m.push.leg == 1 && m.push.count == 2 && m.push.phase == 0.25 &&
                m.push.event == HW_EV_LIFTOFF);
    assert_int_equal(hwt_write_model_variant(MODEL, path, "muscle_initial: {a: 0.01}",
                                             "muscle_initial: {a: 0.01}\npush: {force: 80, when: 3}"),
                     0);
    assert_true(hw_walker_model_load(&m, path, NULL, err, sizeof err) != 0);
    assert_non_null(strstr(err, "m.yaml:"));
    assert_non_null(strstr(err, "unknown key 'when'"));
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_momentum_equals_impulse),
        cmocka_unit_test(test_zero_push_and_phase),
        cmocka_unit_test(test_bad_push),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
