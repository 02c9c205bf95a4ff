/* The passive demo (model/passive.h, `hillwalk passive`): the 7-segment skeleton of
 * data/models/skeleton7.yaml on the demo penalty ground.  Checks that only need physics every such
 * system must obey (a passive system never gains energy), the two linear solvers against each other on
 * the real skeleton, the declared Jacobian pattern, and the command line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/passive.h"
#include "test/util.h"

#define MODEL "data/models/skeleton7.yaml"
#define T_END 5.0
#define DT 0.01
#define NOUT 501

typedef struct rec {
    hw_passive *pm;
    double y[NOUT][2 * HW_MAX_Q];
    double e[NOUT];
    int n;
} rec;

static int on_out(double t, const double *y, void *u)
{
    (void)t;
    rec *r = u;
    if (r->n < NOUT) {
        memcpy(r->y[r->n], y, (size_t)(2 * r->pm->s.nq) * sizeof *y);
        r->e[r->n] = hw_passive_energy(r->pm, y, NULL, NULL, NULL, NULL);
        r->n++;
    }
    return 0;
}

static hw_passive *load(void)
{
    char err[1024];
    hw_skeleton *s = malloc(sizeof *s);
    hw_passive *pm = malloc(sizeof *pm);
    assert_non_null(s);
    assert_non_null(pm);
    if (hw_skeleton_load(s, MODEL, err, sizeof err) != 0)
        fail_msg("%s", err);
    hw_passive_params p;
    hw_passive_default_params(&p);
    assert_int_equal(hw_passive_init(pm, s, &p, err, sizeof err), 0);
    free(s);
    return pm;
}

static void run(hw_passive *pm, hw_solver solver, rec *r, hw_sim_stats *st)
{
    hw_sim_config c = hw_sim_default_config();
    c.solver = solver;
    char err[1024];
    hw_sim *sim = hw_passive_sim(pm, &c, err, sizeof err);
    if (sim == NULL)
        fail_msg("%s", err);
    r->pm = pm;
    r->n = 0;
    assert_int_equal(hw_sim_set_output(sim, DT, on_out, r), 0);
    assert_int_equal(hw_sim_run(sim, T_END), HW_SIM_REACHED_END);
    hw_sim_get_stats(sim, st);
    hw_sim_destroy(&sim);
    assert_int_equal(r->n, NOUT);
}

static void test_energy_never_rises_and_settles(void **state)
{
    (void)state;
    hw_passive *pm = load();
    rec *r = malloc(sizeof *r);
    hw_sim_stats st;
    run(pm, HW_SOLVER_KLU, r, &st);
    double rise = 0.0;
    for (int k = 1; k < NOUT; k++)
        rise = fmax(rise, r->e[k] - r->e[k - 1]);
    double e0 = r->e[0], e1 = r->e[NOUT - 1];
    print_message("passive: E %.3f -> %.3f J, largest rise %.3g J, %ld steps\n", e0, e1, rise, st.steps);
    /* Every non-conservative force of the model dissipates (model/passive.h), so E is non-increasing;
     * the integrator may add ~rtol·E = 1e-6 · 900 J ≈ 1e-3 J of error per sample.  Observed rise ≈ 1e-13 J.
     * A sign error in a damper, or a ground that pulls, shows as a rise of joules. */
    assert_true(rise < 1e-3);
    assert_true(e0 - e1 > 100.0); /* the fall (and the impact) dissipates */
    /* settled: kinetic energy below 0.01 J at the end */
    double ke;
    hw_passive_energy(pm, r->y[NOUT - 1], &ke, NULL, NULL, NULL);
    assert_true(ke < 0.01);
    free(r);
    free(pm);
}

static void test_klu_dense_agree_on_skeleton(void **state)
{
    (void)state;
    hw_passive *pm = load();
    rec *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    hw_sim_stats sa, sb;
    run(pm, HW_SOLVER_KLU, a, &sa);
    run(pm, HW_SOLVER_DENSE, b, &sb);
    const int nq = pm->s.nq;
    double dq = 0.0, dv = 0.0;
    for (int k = 0; k < NOUT; k++)
        for (int i = 0; i < nq; i++) {
            dq = fmax(dq, fabs(a->y[k][i] - b->y[k][i]));
            dv = fmax(dv, fabs(a->y[k][nq + i] - b->y[k][nq + i]));
        }
    print_message("skeleton: KLU vs dense max |dq| %.3g, |dqd| %.3g over the fall (steps %ld / %ld)\n", dq, dv,
                  sa.steps, sb.steps);
    /* The Jacobian only steers Newton, so both runs are within their global error of the truth at
     * every sample: a few rtol·|y| (rtol 1e-6; |q| ≲ 2, |q̇| ≲ 10 with ground stiffness 8e4 N/m at the
     * impacts amplifying velocity errors).  Observed 8e-7 (q), 1.4e-4 (q̇); bounds 1e-4 and 2e-3. */
    assert_true(dq < 1e-4);
    assert_true(dv < 2e-3);
    assert_int_equal(sa.jac_colors, 2 * pm->s.nq); /* mechanics are dense: no two columns share a colour */
    free(a);
    free(b);
    free(pm);
}

static void test_declared_pattern_is_complete(void **state)
{
    (void)state;
    hw_passive *pm = load();
    hw_sim_config c = hw_sim_default_config();
    char err[1024];
    hw_sim *sim = hw_passive_sim(pm, &c, err, sizeof err);
    assert_non_null(sim);
    /* a state in contact and moving, so that every force law contributes */
    double y[2 * HW_MAX_Q];
    memcpy(y, pm->y0, sizeof y);
    y[1] -= pm->p.drop + 0.004;
    for (int i = 0; i < pm->s.nq; i++)
        y[pm->s.nq + i] = 0.1 * (i + 1);
    int row = -1, col = -1;
    assert_int_equal(hw_sim_check_pattern(sim, 0.0, y, 1e-8, &row, &col), 0);
    hw_sim_destroy(&sim);
    free(pm);
}

static void test_cli(void **state)
{
    (void)state;
    char out[8192], dir[256];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "passive"), 0);
    char args[512];
    snprintf(args, sizeof args, "passive --duration 0.3 --out %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    char path[600];
    snprintf(path, sizeof path, "%s/q.csv", dir);
    char *q = hwt_read_file(path, NULL);
    assert_non_null(q);
    assert_int_equal(strncmp(q, "t_s,x_m,y_m,theta_rad,hip_l_rad", 31), 0);
    int lines = 0;
    for (const char *c = q; *c; c++)
        lines += *c == '\n';
    free(q);
    assert_int_equal(lines, 1 + 31); /* header + t = 0, 0.01, ..., 0.3 */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *js = hwt_read_file(path, NULL);
    assert_non_null(js);
    assert_non_null(strstr(js, "\"outcome\": \"reached_end\""));
    assert_non_null(strstr(js, "\"steps\": "));
    assert_null(strstr(js, "nan")); /* invalid JSON */
    free(js);
    assert_int_equal(hwt_rmtree(dir), 0);
    /* usage errors exit 2, runtime failures 1 */
    assert_int_equal(hwt_run("passive --solver nope", out, sizeof out), 2);
    assert_non_null(strstr(out, "usage:"));
    assert_int_equal(hwt_run("passive --duration -1", out, sizeof out), 2);
    assert_int_equal(hwt_run("passive --bogus 1", out, sizeof out), 2);
    assert_int_equal(hwt_run("passive --model /nonexistent/model.yaml --out /tmp", out, sizeof out), 1);
    assert_non_null(strstr(out, "/nonexistent/model.yaml"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_never_rises_and_settles),
        cmocka_unit_test(test_klu_dense_agree_on_skeleton),
        cmocka_unit_test(test_declared_pattern_is_complete),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests_name("passive", tests, NULL, NULL);
}
