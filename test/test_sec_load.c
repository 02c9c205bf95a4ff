/* The model-file sections of muscle/sec.h read by muscle/sec_load.c (secs, achilles, ligaments,
 * joint_limits): a valid file read into the numbers it states, every kind of bad entry refused with a
 * file:line message, and the links between clutches, junctions and muscles (the laws themselves:
 * test_sec). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "muscle/muscle.h"
#include "muscle/sec.h"
#include "test/util.h"

static hw_skeleton skel;

static int load_skel(void **state)
{
    (void)state;
    return hwt_load_skeleton7(&skel);
}

static int parse_secs(const char *text, hw_sec_set *set, const hw_muscle_set *ms, char *err, size_t n)
{
    hw_doc *doc = hw_doc_parse(text, strlen(text), "m.yaml", err, n);
    if (!doc)
        fail_msg("YAML: %s", err);
    int st = hw_secs_from_doc(set, doc, &skel, ms, err, n);
    hw_doc_destroy(&doc);
    return st;
}

static void test_sec_doc_valid(void **state)
{
    (void)state;
    static const char *text = "secs:\n"
                              "  - {name: kext_r, joint: knee_r, sign: 1, stiffness_per_deg: 2}\n"
                              "  - name: gas_r\n"
                              "    arms: {ankle_r: 0.05, knee_r: -0.04}\n"
                              "    stiffness: 20000\n"
                              "achilles:\n"
                              "  - {name: ach_r, ankle: ankle_r, arm: 0.05, participant: {mass: 71.3, "
                              "height: 1.67},\n"
                              "     muscle_mode: ce, k_se: 1e5, l_slack: 0.1, path_ref: 0.35, sec: gas_r}\n"
                              "ligaments:\n"
                              "  - {name: hiplig_r, joint: hip_r, angle_deg: -10, side: below, stiffness: 50}\n"
                              "joint_limits:\n"
                              "  list:\n"
                              "    - {joint: ankle_r, min_deg: -40, max_deg: 20}\n"
                              "    - {joint: knee_r, min_deg: 5, stiffness: 10, relax_speed_deg: 2}\n";
    hw_sec_set set;
    char err[512] = "";
    int st = parse_secs(text, &set, NULL, err, sizeof err);
    if (st)
        fail_msg("%s", err);
    assert_int_equal(set.n, 2);
    assert_true(fabs(set.sec[0].k - 2.0 / HW_DEG) < 1e-9);
    assert_int_equal(set.sec[0].body[0], hw_skeleton_q_index(&skel, "knee_r") - 2);
    assert_int_equal(set.sec[1].nj, 2);
    assert_true(set.sec[1].R[1] == -0.04 && set.sec[1].junction == 0);
    assert_int_equal(set.nj, 1);
    assert_true(fabs(set.junction[0].k_achilles - 276000.0) < 1e-6);
    assert_true(fabs(set.junction[0].l_achilles - 0.2) < 1e-15 && set.junction[0].sec == 1);
    assert_int_equal(set.ns, 4);
    assert_int_equal(hw_spring_index(&set, "ankle_r_min"), 1);
    assert_int_equal(hw_spring_index(&set, "ankle_r_max"), 2);
    const hw_spring_def *kl = &set.spring[hw_spring_index(&set, "knee_r_min")];
    assert_true(kl->k == 10.0 && fabs(kl->v_relax - 2.0 * HW_DEG) < 1e-15 && kl->side == -1);
    const hw_spring_def *al = &set.spring[1];
    assert_true(fabs(al->k - HW_GH2010_LIMIT_K) < 1e-12 && fabs(al->bound + 40.0 * HW_DEG) < 1e-15);
    assert_true(set.spring[0].kind == HW_SPRING_LIGAMENT && set.spring[0].v_relax == 0.0);
    /* the shipped GH2010 fragment reproduces hw_spring_gh2010_limits */
    hw_doc *doc = hw_doc_load("data/models/gh2010_limits.yaml", err, sizeof err);
    if (!doc)
        fail_msg("%s", err);
    st = hw_secs_from_doc(&set, doc, &skel, NULL, err, sizeof err);
    hw_doc_destroy(&doc);
    if (st)
        fail_msg("%s", err);
    assert_int_equal(set.ns, 8);
    hw_spring_def ref[4];
    hw_spring_gh2010_limits(ref, hw_skeleton_q_index(&skel, "ankle_l") - 2,
                            hw_skeleton_q_index(&skel, "knee_l") - 2, hw_skeleton_q_index(&skel, "hip_l") - 2,
                            "_l");
    const char *nm[4] = {"ankle_l_max", "ankle_l_min", "knee_l_min", "hip_l_min"};
    for (int i = 0; i < 4; i++) {
        const hw_spring_def *d = &set.spring[hw_spring_index(&set, nm[i])];
        assert_true(fabs(d->bound - ref[i].bound) < 1e-12 && d->side == ref[i].side && d->body == ref[i].body);
        assert_true(fabs(d->k - ref[i].k) < 1e-9 && fabs(d->v_relax - ref[i].v_relax) < 1e-15);
    }
}

/* Each bad input gives a nonzero status and "m.yaml:<line>: <message>". */
static void test_sec_doc_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text, *expect;
    } cases[] = {
        {"secs:\n  - {name: a, joint: knee_r, sign: 1, stiffness: 5, colour: red}\n",
         "m.yaml:2: unknown key 'colour'"},
        {"secs:\n  - {name: a, joint: knee_x, sign: 1, stiffness: 5}\n", "m.yaml:2: unknown joint 'knee_x'"},
        {"secs:\n  - name: a\n    joint: knee_r\n    sign: 1\n    stiffness: -5\n",
         "m.yaml:5: 'stiffness' must be > 0"},
        {"secs:\n  - {name: a, joint: knee_r, sign: 2, stiffness: 5}\n", "expected +1 or -1"},
        {"secs:\n  - {name: a, arms: {ankle_r: 0.05, knee_q: 0.02}, stiffness: 5}\n",
         "m.yaml:2: unknown joint 'knee_q'"},
        {"secs:\n  - {name: a, arms: {ankle_r: 0.05}, joint: knee_r, stiffness: 5}\n",
         "expected exactly one of 'joint'"},
        {"secs:\n  - {name: a, joint: knee_r, sign: 1, stiffness: 5}\n  - {name: a, joint: hip_r, "
         "sign: 1, stiffness: 5}\n",
         "m.yaml:3: duplicate SEC name 'a'"},
        {"secs:\n  - {name: g, arms: {ankle_r: 0.04, knee_r: -0.04}, stiffness: 5}\nachilles:\n"
         "  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 1e5, rest_length: 0.2, sec: g}\n",
         "with arm 0.05 m"},
        {"achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 1e5, rest_length: 0.2, sec: zz}\n",
         "unknown SEC 'zz'"},
        {"achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, rest_length: 0.2}\n", "expected exactly one of"},
        {"achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 0, rest_length: 0.2}\n",
         "'stiffness' must be > 0"},
        {"achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 1e5, rest_length: 0.2, "
         "muscle_mode: ce}\n",
         "needs the AP series element"},
        {"ligaments:\n  - {name: L, joint: hip_r, angle_deg: -10, side: left, stiffness: 5}\n",
         "m.yaml:2: unknown side 'left'"},
        {"ligaments:\n  - {name: L, joint: hip_r, side: below, stiffness: 5}\n", "engagement angle"},
        {"joint_limits:\n  list:\n    - {joint: knee_r, min_deg: 10, max_deg: 5}\n",
         "m.yaml:3: joint limit on 'knee_r': min 10 deg >= max 5 deg"},
        {"joint_limits:\n  list:\n    - {joint: knee_r}\n", "expected 'min'/'min_deg'"},
        {"joint_limits:\n  defaults: {relax_speed_deg: 0}\n  list: []\n", "relaxation speed must be > 0"},
        {"joint_limits:\n  list:\n    - {joint: elbow, max_deg: 3}\n", "unknown joint 'elbow'"},
        {"secs: {a: 1}\n", "m.yaml:1:"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hw_sec_set set;
        char err[512] = "";
        int st = parse_secs(cases[i].text, &set, NULL, err, sizeof err);
        if (st == 0 || strstr(err, cases[i].expect) == NULL)
            fail_msg("case %zu: status %d, message '%s', expected '%s'", i, st, err, cases[i].expect);
    }
}

/* With a muscle set: the AP branch takes k_se / l_slack from a linear-series muscle and refuses a
 * quadratic one. */
static void test_sec_doc_muscle_link(void **state)
{
    (void)state;
    static hw_muscle_set ms;
    memset(&ms, 0, sizeof ms);
    ms.n = 2;
    snprintf(ms.m[0].name, HW_NAME_MAX, "AP_r");
    ms.m[0].p = hw_hill_default_params();
    ms.m[0].p.se_kind = HW_SE_LINEAR;
    ms.m[0].p.k_se = 1.5e5;
    ms.m[0].p.l_slack = 0.12;
    ms.m[0].p.l_opt = 0.05;
    snprintf(ms.m[1].name, HW_NAME_MAX, "SOL_r");
    ms.m[1].p = hw_hill_default_params();
    hw_sec_set set;
    char err[512] = "";
    const char *ok = "achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 2e5, "
                     "rest_length: 0.2, muscle: AP_r}\n";
    if (parse_secs(ok, &set, &ms, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(set.junction[0].muscle, 0);
    assert_int_equal(set.junction[0].muscle_kind, HW_JUNCTION_MUSCLE_CE);
    assert_true(set.junction[0].k_se == 1.5e5 && set.junction[0].l_slack == 0.12);
    assert_true(fabs(set.junction[0].path_ref - (0.2 + 0.05 + 0.12)) < 1e-15);
    const char *quad = "achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 2e5, "
                       "rest_length: 0.2, muscle: SOL_r}\n";
    assert_true(parse_secs(quad, &set, &ms, err, sizeof err) != 0);
    assert_non_null(strstr(err, "quadratic series element"));
    const char *unk = "achilles:\n  - {name: A, ankle: ankle_r, arm: 0.05, stiffness: 2e5, "
                      "rest_length: 0.2, muscle: XX}\n";
    assert_true(parse_secs(unk, &set, &ms, err, sizeof err) != 0);
    assert_non_null(strstr(err, "m.yaml:2: achilles 'A': unknown muscle 'XX'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sec_doc_valid),
        cmocka_unit_test(test_sec_doc_errors),
        cmocka_unit_test(test_sec_doc_muscle_link),
    };
    return cmocka_run_group_tests_name("sec_load", tests, load_skel, NULL);
}
