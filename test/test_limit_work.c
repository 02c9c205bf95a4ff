/* The soft joint limits' work (model/walker_trace.c hw_walker_limit_power, gait/limit_work.c
 * hw_gait_limit_work) against independent truth:
 *   - conservation: the GH2010 body in the air with its muscles switched off (F_max 1e-6 N) and a
 *     knee swung into its limit: the loss of kinetic + potential energy equals the work the limits
 *     absorbed (nothing else acts);
 *   - the walker's power balance: at every output time, the unit trace's powers at a joint (muscles,
 *     junctions, clutches, ligament) plus the limit power equal the joint's net power (the record's
 *     moment times the rate), in GH2010 and in the Endo walker. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "test/util.h"

static hw_walker_model M;

static void load(const char *path)
{
    char err[1024];
    if (hw_walker_model_load(&M, path, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static void set(const char *key, double v)
{
    char err[512];
    if (hw_walker_set_param(&M, key, v, err, sizeof err) != 0)
        fail_msg("%s: %s", key, err);
}

static void test_airborne_knee_conserves_energy(void **state)
{
    (void)state;
    load("data/models/gh2010.yaml");
    char key[128];
    for (int i = 0; i < M.mus.n; i++) {
        snprintf(key, sizeof key, "muscles.list.%s.Fmax", M.mus.m[i].name);
        set(key, 1e-6);
    }
    set("initial.q.y", 3.0);   /* feet well above the ground for the whole run */
    set("run.fall_height", 0.0);
    set("run.duration", 0.3);
    set("run.output_dt", 1e-4);
    const int qk = hw_skeleton_q_index(&M.skel, "knee_r");
    assert_true(qk >= 3);
    /* drive the right knee towards extension (clinical flexion falling) at 10 rad/s */
    const double sg = M.skel.body[qk - 2].joint_sign;
    snprintf(key, sizeof key, "initial.qd.knee_r");
    set(key, -10.0 * sg);
    char err[1024];
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    for (int i = 0; i < w.nrec; i++)
        assert_true(w.rec[i].grf[0][1] == 0.0 && w.rec[i].grf[1][1] == 0.0);
    hw_limit_work lw;
    assert_int_equal(hw_gait_limit_work(&w, NULL, &lw), 0);
    assert_int_equal(lw.strides, 0);
    assert_true(lw.have[1][1] && lw.have[0][1]);
    double W = 0;
    for (int l = 0; l < 2; l++)
        for (int j = 0; j < 3; j++)
            W += lw.pos[l][j] + lw.neg[l][j];
    const double dE = w.rec[w.nrec - 1].energy_mech - w.rec[0].energy_mech;
    fprintf(stderr, "knee limit -%.6f J (+%.3g), all limits %.6f J, mechanical energy change %.6f J\n",
            -lw.neg[1][1], lw.pos[1][1], W, dE);
    assert_true(-lw.neg[1][1] > 5.0); /* the knee did hit its limit hard */
    assert_true(fabs(W - dE) < 2e-3 * fabs(dE));
    hw_walker_deinit(&w);
}

/* Σ unit powers + limit power = net joint power, per sample and per stride, at every joint of both
 * legs without an ideal torque (the Endo walker's ankle swing PD is one, and no unit of the trace). */
static void power_balance(const char *model, double duration)
{
    load(model);
    M.duration = duration;
    hw_walker w;
    assert_int_equal(hwt_walker_run_traced(&w, &M), 0); /* the trace as long as the record */
    const hw_walker_trace *t = &w.trace;
    int ideal[HW_MAX_Q] = {0};
    for (int i = 0; i < M.ctrl.ntorques; i++)
        ideal[M.ctrl.torque_q[i]] = 1;
    static const char *const jn[3] = {"hip", "knee", "ankle"};
    int qj[2][3];
    for (int l = 0; l < 2; l++)
        for (int j = 0; j < 3; j++) {
            char name[64];
            snprintf(name, sizeof name, "%s_%s", jn[j], M.ctrl.leg[l].name);
            qj[l][j] = hw_skeleton_q_index(&M.skel, name);
        }
    double worst = 0, lim_sum = 0;
    int checked = 0;
    for (int i = 0; i < w.nrec; i++) {
        double pl[2][3], pn[2][3];
        hw_walker_limit_power(&w, &w.rec[i], pl, pn);
        for (int l = 0; l < 2; l++)
            for (int j = 0; j < 3; j++) {
                const int q = qj[l][j];
                if (q < 3 || ideal[q])
                    continue;
                double units = 0, lim = 0, scale = fabs(pn[l][j]);
                for (int u = 0; u < t->nu; u++)
                    for (int k = 0; k < 3; k++)
                        if (t->q[u][k] == q) {
                            const double p = hw_walker_trace_row(t, i, u)[1 + k];
                            (t->kind[u] == 4 ? &lim : &units)[0] += p;
                            scale = fmax(scale, fabs(p));
                        }
                /* the trace's limit power is hw_walker_limit_power's */
                assert_true(lim == pl[l][j]);
                lim_sum += fabs(lim);
                worst = fmax(worst, fabs(units + lim - pn[l][j]) / fmax(scale, 1.0));
                checked++;
            }
    }
    fprintf(stderr, "%s: %d joint samples, worst |units + limit - net| / scale %.3g, sum |limit| %.3g W\n",
            model, checked, worst, lim_sum);
    assert_true(checked > 1000);
    assert_true(lim_sum > 0.0);
    assert_true(worst < 1e-9);
    hw_walker_deinit(&w);
}

static void test_power_balance_gh2010(void **state)
{
    (void)state;
    power_balance("data/models/gh2010.yaml", 3.0);
}

static void test_power_balance_endo(void **state)
{
    (void)state;
    power_balance("data/models/endo2012_walker.yaml", 3.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_airborne_knee_conserves_energy),
        cmocka_unit_test(test_power_balance_gh2010),
        cmocka_unit_test(test_power_balance_endo),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
