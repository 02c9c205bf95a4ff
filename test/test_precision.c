/* Work-precision study (study/precision.c, report/precision_out.c, `hillwalk precision`): settings
 * parse with the model's own checks and bad ones are refused naming what is wrong; on a short GH2010
 * walk the errors against the 100x tighter reference fall as the tolerance tightens (trajectory,
 * event times, speed), the reference matches every event of the tighter runs, and a run repeats bit
 * for bit; the CLI writes its three files with one row per run and exits 2 on usage errors, 1 on a
 * setting the model refuses. */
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
#include "report/precision_out.h"
#include "study/precision.h"
#include "test/util.h"

#define MODEL "data/models/gh2010.yaml"

static hw_walker_model BASE;

static int setup(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&BASE, MODEL, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    BASE.duration = 1.5; /* two touch-downs: events to match, a stride's worth of trajectory */
    /* the coordinates' atol the convergence check was set for, 1e-8 (with the model's 1e-6 =
     * rtol × 1 rad the 1.5 s walk's event times converge by 7× per two decades, not 10×) */
    BASE.atol_q = 1e-8;
    return 0;
}

static void test_settings(void **state)
{
    (void)state;
    hw_prec_setting s;
    char err[512];
    assert_int_equal(hw_prec_setting_parse(&s, &BASE, "klu", err, sizeof err), 0);
    assert_int_equal(s.solver, HW_SOLVER_KLU);
    assert_int_equal(s.nkeys, 0);
    assert_int_equal(s.jacobian, -1);
    assert_int_equal(hw_prec_setting_parse(&s, &BASE, "dense+max_order=5", err, sizeof err), 0);
    assert_int_equal(s.solver, HW_SOLVER_DENSE);
    assert_int_equal(s.nkeys, 1);
    assert_string_equal(s.key[0], "max_order");
    assert_true(s.value[0] == 5.0);
    assert_int_equal(hw_prec_setting_parse(&s, &BASE, "klu+jacobian=analytic+jac_keep=1+static_elim=0", err,
                                           sizeof err), 0);
    assert_int_equal(s.jacobian, HW_WALKER_JAC_ANALYTIC);
    assert_int_equal(s.nkeys, 2);
    struct {
        const char *spec, *want;
    } bad[] = {
        {"", "expected klu or dense"},
        {"cvode", "expected klu or dense"},
        {"klu+max_order=9", "max_order"},
        {"klu+max_order", "expected KEY=VALUE"},
        {"klu+rtol=1e-8", "the tolerances are the ladder's"},
        {"klu+jacobian=exact", "expected fd or analytic"},
        {"klu+jac_keep=2", "jac_keep"},
        {"klu+init_step=abc", "expected a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        int st = hw_prec_setting_parse(&s, &BASE, bad[i].spec, err, sizeof err);
        if (st >= 0 || strstr(err, bad[i].want) == NULL)
            fail_msg("setting '%s': status %d, message '%s'", bad[i].spec, st, err);
    }
}

static void test_errors_fall(void **state)
{
    (void)state;
    hw_prec_setting s[2];
    char err[1024];
    assert_int_equal(hw_prec_setting_parse(&s[0], &BASE, "klu", err, sizeof err), 0);
    assert_int_equal(hw_prec_setting_parse(&s[1], &BASE, "dense", err, sizeof err), 0);
    const double rtol[3] = {1e-4, 1e-6, 1e-8};
    hw_precision p;
    if (hw_precision_run(&p, &BASE, s, 2, rtol, 3, 1, NULL, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(fabs(p.ref_rtol - 1e-10) < 1e-25);
    assert_int_equal(p.ref[0].outcome, HW_WALKER_COMPLETED);
    for (int k = 0; k < 2; k++) {
        const hw_prec_run *a = hw_precision_at(&p, k, 0, 0), *b = hw_precision_at(&p, k, 1, 0),
                          *c = hw_precision_at(&p, k, 2, 0);
        assert_int_equal(c->outcome, HW_WALKER_COMPLETED);
        /* each two decades tighter: the trajectory and event errors at least 10x smaller */
        if (!(b->e_traj < 0.1 * a->e_traj && c->e_traj < 0.1 * b->e_traj))
            fail_msg("%s: trajectory errors %g %g %g", s[k].spec, a->e_traj, b->e_traj, c->e_traj);
        if (!(c->e_events < 0.1 * b->e_events))
            fail_msg("%s: event-time errors %g %g", s[k].spec, b->e_events, c->e_events);
        assert_true(c->e_speed < b->e_speed && c->e_speed < 1e-5);
        assert_int_equal(c->events_matched, c->events_ref);
        assert_true(c->events_ref >= 2);
    }
    /* the same study again: the same figures bit for bit (wall time aside) */
    hw_precision q;
    assert_int_equal(hw_precision_run(&q, &BASE, s, 2, rtol, 3, 1, NULL, NULL, err, sizeof err), 0);
    for (int i = 0; i < 6; i++) {
        hw_prec_run x = p.run[i], y = q.run[i];
        x.wall = y.wall = 0.0;
        assert_memory_equal(&x, &y, sizeof x);
    }
    hw_prec_agg ag;
    hw_precision_aggregate(&p, 0, 2, &ag);
    assert_int_equal(ag.completed, 1);
    assert_true(ag.rms_speed == hw_precision_at(&p, 0, 2, 0)->e_speed);
    hw_precision_free(&p);
    hw_precision_free(&q);
}

static void test_cli(void **state)
{
    (void)state;
    char dir[256], args[1024], out[8192];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "precision"), 0);
    snprintf(args, sizeof args, "precision --duration 0.6 --rtol 1e-4,1e-6 --solver klu,klu+jac_keep=1 "
             "--starts 2 --quiet --out %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/precision_runs.csv", dir);
    char *runs = hwt_read_file(path, NULL);
    assert_non_null(runs);
    int lines = 0;
    for (char *c = runs; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 1 + 2 + 2 * 2 * 2); /* header, 2 references, 2 settings x 2 rungs x 2 starts */
    free(runs);
    snprintf(path, sizeof path, "%s/precision.csv", dir);
    char *agg = hwt_read_file(path, NULL);
    assert_non_null(strstr(agg, "\nklu+jac_keep=1,1e-06,2,2,"));
    free(agg);
    snprintf(path, sizeof path, "%s/precision.svg", dir);
    char *svg = hwt_read_file(path, NULL);
    assert_non_null(svg);
    assert_non_null(strstr(svg, "klu+jac_keep=1"));
    free(svg);
    const char *usage[] = {"precision", "precision --out", "precision --rtol 0 --out /tmp/x",
                           "precision --rtol 1e-6,abc --out /tmp/x", "precision --starts 0 --out /tmp/x",
                           "precision --duration -1 --out /tmp/x", "precision --frob --out /tmp/x"};
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        int st = hwt_run(usage[i], out, sizeof out);
        if (st != 2 || strstr(out, "usage:") == NULL)
            fail_msg("'%s': exit %d, output '%s'", usage[i], st, out);
    }
    snprintf(args, sizeof args, "precision --solver klu+max_order=7 --out %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    assert_non_null(strstr(out, "setting 'klu+max_order=7'"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_settings),
        cmocka_unit_test(test_errors_fall),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
