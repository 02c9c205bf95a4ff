/* The `muscles:` section of a model file (muscle/muscle_doc.c): the GH2010 muscles as loaded, and
 * the error messages (file:line, what is wrong, what was expected). */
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

static void test_gh2010_fragment_loaded(void **state)
{
    (void)state;
    assert_int_equal(g_set.n, 14);
    int i = hw_muscle_index(&g_set, "SOL_l");
    assert_true(i >= 0);
    const hw_muscle_def *m = &g_set.m[i];
    assert_true(fabs(m->p.Fmax - 4000) < 1e-12 && fabs(m->p.v_max - 0.24) < 1e-12);
    assert_true(fabs(m->p.N - 1.5) < 1e-15 && fabs(m->p.slow_twitch - 0.89) < 1e-15);
    assert_true(fabs(m->g.l_ref - 0.30) < 1e-12);
    assert_int_equal(m->g.nj, 1);
    assert_int_equal(m->g.j[0].q, hw_skeleton_q_index(&g_skel, "ankle_l"));
    i = hw_muscle_index(&g_set, "HAM_r");
    assert_int_equal(g_set.m[i].g.nj, 2);
    assert_int_equal(g_set.m[i].g.j[1].kind, HW_ARM_CONST);
    assert_int_equal(hw_muscle_index(&g_set, "nope"), -1);
}

/* ---- `muscles:` error paths --------------------------------------------------------------------- */

static const char *const good_muscle =
    "muscles:\n"
    "  list:\n"
    "    - name: M\n"
    "      Fmax: 1000\n"
    "      l_opt: 0.1\n"
    "      v_max: 10\n"
    "      l_slack: 0.2\n"
    "      joints:\n"
    "        - {joint: knee_l, r: 0.05, phi_ref: 0, action: 1}\n";

/* Parse text as "bad.yaml" and expect status st with "bad.yaml:<line>:" and `what` in the message. */
static void expect_error(const char *text, int line, const char *what)
{
    char err[512] = "";
    hw_doc *doc = hw_doc_parse(text, strlen(text), "bad.yaml", err, sizeof err);
    assert_non_null(doc);
    hw_muscle_set set;
    int st = hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err);
    hw_doc_destroy(&doc);
    if (st >= 0 || !strstr(err, what)) fprintf(stderr, "got %d: %s\n", st, err);
    assert_true(st < 0);
    char loc[32];
    snprintf(loc, sizeof loc, "bad.yaml:%d:", line);
    if (!strstr(err, loc)) fprintf(stderr, "expected %s in: %s\n", loc, err);
    assert_non_null(strstr(err, loc));
    assert_non_null(strstr(err, what));
    assert_int_equal(set.n, 0);
}

static char *replace(const char *src, const char *from, const char *to)
{
    static char buf[4096];
    const char *p = strstr(src, from);
    assert_non_null(p);
    snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - src), src, to, p + strlen(from));
    return buf;
}

static void test_yaml_good_and_errors(void **state)
{
    (void)state;
    char err[512];
    hw_doc *doc = hw_doc_parse(good_muscle, strlen(good_muscle), "good.yaml", err, sizeof err);
    assert_non_null(doc);
    hw_muscle_set set;
    assert_int_equal(hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err), 0);
    hw_doc_destroy(&doc);
    assert_int_equal(set.n, 1);
    assert_true(fabs(set.m[0].p.v_max - 1.0) < 1e-15);
    assert_int_equal(set.m[0].g.j[0].kind, HW_ARM_CONST);

    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: 0"), 4, "Fmax");
    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: -3"), 4, "> 0");
    expect_error(replace(good_muscle, "l_opt: 0.1", "l_opt: 0"), 5, "l_opt");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: -0.2"), 7, "l_slack");
    expect_error(replace(good_muscle, "Fmax: 1000", "Fmax: 1000\n      colour: red"), 5, "colour");
    expect_error(replace(good_muscle, "knee_l", "elbow_l"), 9,
                 "unknown joint 'elbow_l' (expected one of: hip_l, knee_l, ankle_l, hip_r");
    expect_error(replace(good_muscle, "action: 1", "action: 2"), 9, "action");
    expect_error(replace(good_muscle, "r: 0.05", "r: 0"), 9, "moment arm");
    expect_error(replace(good_muscle, "r: 0.05", "r: 0.05, wobble: 1"), 9, "wobble");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: linear"), 3, "k_se");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: linear\n      k_se: -5"), 9,
                 "k_se");
    expect_error(replace(good_muscle, "l_slack: 0.2", "l_slack: 0.2\n      series: cubic"), 8, "cubic");
    expect_error(replace(good_muscle, "      Fmax: 1000\n", ""), 3, "Fmax");
    expect_error(replace(good_muscle, "  list:", "  metabolics: guess\n  list:"), 2, "guess");
    expect_error(replace(good_muscle, "  list:", "  extra: 1\n  list:"), 2, "extra");
    expect_error(replace(good_muscle, "{joint: knee_l, r: 0.05, phi_ref: 0, action: 1}",
                         "{joint: knee_l, arm: cos, r: 0.05, phi_ref: 0, action: 1}"),
                 9, "phi_max");
    /* duplicate names */
    char dup[2048];
    snprintf(dup, sizeof dup, "%s%s", good_muscle, strstr(good_muscle, "    - name: M"));
    expect_error(dup, 10, "duplicate");
    /* no muscles section: zero muscles, not an error */
    doc = hw_doc_parse("other: 1\n", 9, "none.yaml", err, sizeof err);
    assert_non_null(doc);
    assert_int_equal(hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err), 0);
    assert_int_equal(set.n, 0);
    hw_doc_destroy(&doc);
}

/* The order of a muscle's keys, and whether a key comes from the entry or from `defaults`, does not
 * matter: v_max (l_opt/s) becomes v_max·l_opt m/s and l_ref = l_opt + l_slack whichever comes
 * first, and every derived constant is the same bit for bit. */
static void test_key_order(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "muscles:\n  list:\n    - {name: M, Fmax: 1000, l_opt: 0.1, v_max: 10, l_slack: 0.2, w: 0.5,\n"
        "       joints: [{joint: knee_l, arm: cos, r: 0.05, phi_max: 100, phi_ref: 90, action: 1}]}\n",
        "muscles:\n  list:\n    - {joints: [{action: 1, phi_ref: 90, phi_max: 100, r: 0.05, arm: cos,\n"
        "       joint: knee_l}], w: 0.5, l_slack: 0.2, v_max: 10, l_opt: 0.1, Fmax: 1000, name: M}\n",
        "muscles:\n  defaults: {v_max: 10, w: 0.5}\n  list:\n    - {name: M, l_slack: 0.2, l_opt: 0.1,\n"
        "       Fmax: 1000, joints: [{joint: knee_l, arm: cos, r: 0.05, phi_max: 100, phi_ref: 90,\n"
        "       action: 1}]}\n",
        "muscles:\n  defaults: {l_opt: 0.1, l_slack: 0.2}\n  list:\n    - {v_max: 10, w: 0.5, name: M,\n"
        "       Fmax: 1000, joints: [{joint: knee_l, arm: cos, r: 0.05, phi_max: 100, phi_ref: 90,\n"
        "       action: 1}]}\n",
    };
    double first[20];
    for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++) {
        char err[512] = "";
        hw_doc *doc = hw_doc_parse(texts[k], strlen(texts[k]), "order.yaml", err, sizeof err);
        assert_non_null(doc);
        static hw_muscle_set set;
        int st = hw_muscles_from_doc(&set, doc, &g_skel, err, sizeof err);
        hw_doc_destroy(&doc);
        if (st) fprintf(stderr, "%s\n", err);
        assert_int_equal(st, 0);
        const hw_muscle_def *m = &set.m[0];
        const hw_hill_params *p = &m->p;
        const hw_mtu_joint *j = &m->g.j[0];
        const double f[20] = {m->v_max_lopt, p->Fmax,   p->l_opt,  p->v_max,  p->l_slack,
                              p->w,          p->inv_lw, p->l_min,  p->inv_se, p->inv_tau,
                              p->den_min,    p->inv_sd, p->fmax_vmax, m->g.l_ref, j->c,
                              j->s_ref,      j->c0,     j->s0,     j->arm_k,  j->phi_max};
        assert_true(p->v_max == 10 * 0.1 && m->g.l_ref == 0.1 + 0.2);
        if (k == 0) memcpy(first, f, sizeof f);
        assert_memory_equal(first, f, sizeof f);
    }
}

int main(void)
{
    const struct CMUnitTest load[] = {
        cmocka_unit_test(test_gh2010_fragment_loaded),
        cmocka_unit_test(test_yaml_good_and_errors),
        cmocka_unit_test(test_key_order),
    };
    return cmocka_run_group_tests_name("muscle_load", load, load_gh2010, NULL);
}
