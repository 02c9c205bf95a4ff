/* Model-file documents (core/doc.c) and the skeleton loader (core/body_load.c): bad input gives
 * "file:LINE: ..." with the right line and a nonzero status, never a crash (also truncated at every
 * byte and random garbage; `make asan` runs this under ASan+UBSan); the shipped skeleton7.yaml loads. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/hw.h"
#include "test/util.h"

#define MODEL "data/models/skeleton7.yaml"

/* Assert that err starts with "<name>:<line>:". */
static void assert_prefix(const char *err, const char *name, int line)
{
    char want[256];
    snprintf(want, sizeof want, "%s:%d:", name, line);
    if (strncmp(err, want, strlen(want)) != 0)
        fail_msg("expected message starting with '%s', got '%s'", want, err);
}

/* Parse text as a document and read the skeleton; returns the status, message in err. */
static int load_text(const char *text, char *err, size_t n)
{
    hw_doc *doc = hw_doc_parse(text, strlen(text), "t.yaml", err, n);
    if (doc == NULL)
        return HW_ERR_PARSE;
    hw_skeleton s;
    int st = hw_skeleton_from_doc(&s, doc, err, n);
    hw_doc_destroy(&doc);
    assert_null(doc);
    return st;
}

/* Expect failure with "t.yaml:<line>:" and a message containing `what`. */
static void expect_error(const char *text, int line, const char *what)
{
    char err[1024] = "";
    int st = load_text(text, err, sizeof err);
    assert_true(st < 0);
    assert_prefix(err, "t.yaml", line);
    if (what != NULL && strstr(err, what) == NULL)
        fail_msg("expected '%s' in '%s'", what, err);
}

/* A small valid two-body model; tests modify one line of it. */
#define BASE_BODY "bodies:\n  - name: hat\n    mass: 50\n    com: [0, 0.3]\n    inertia: 3\n"

static void test_valid_small_model(void **state)
{
    (void)state;
    char err[512] = "";
    const char *text = BASE_BODY "  - name: leg\n    parent: hat\n    joint: [0, 0]\n"
                                 "    joint_name: hip\n    mass: 10\n    com: [0, -0.4]\n    inertia: 0.2\n"
                                 "points:\n  - {name: toe, body: leg, r: [0, -0.9]}\n"
                                 "initial:\n  q: {y: 1.0, hip_deg: 30}\n  qd: {x: 1.5, theta: 0.1}\n"
                                 "muscles: {whatever: [1, 2, 3], nested: {a: b}}\n";
    assert_int_equal(load_text(text, err, sizeof err), 0);
    hw_doc *doc = hw_doc_parse(text, strlen(text), "t.yaml", err, sizeof err);
    assert_non_null(doc);
    hw_skeleton s;
    assert_int_equal(hw_skeleton_from_doc(&s, doc, err, sizeof err), 0);
    assert_int_equal(s.nb, 2);
    assert_int_equal(s.nq, 4);
    assert_int_equal(s.np, 1);
    /* 30 degrees converted to rad: exact up to rounding of one multiplication */
    assert_true(fabs(s.q0[3] - 30.0 * HW_PI / 180.0) < 1e-15);
    assert_true(s.qd0[0] == 1.5 && s.qd0[2] == 0.1 && s.q0[1] == 1.0);
    /* node API: lines are 1-based; 'muscles' is on line 18 */
    const hw_node *root = hw_doc_root(doc);
    const hw_node *mus = hw_node_get(root, "muscles");
    assert_int_equal(hw_node_line(mus), 18);
    assert_int_equal(hw_node_kind_of(mus), HW_NODE_MAP);
    assert_int_equal(hw_node_size(hw_node_get(mus, "whatever")), 3);
    assert_string_equal(hw_node_scalar(hw_node_get(hw_node_get(mus, "nested"), "a")), "b");
    assert_string_equal(hw_node_key_at(mus, 1), "nested");
    assert_int_equal(hw_node_key_line(root, 0), 1);
    assert_string_equal(hw_doc_name(doc), "t.yaml");
    hw_doc_destroy(&doc);
}

static void test_yaml_syntax_error_line(void **state)
{
    (void)state;
    /* unterminated flow sequence opened on line 4; libyaml reports where it gave up */
    expect_error("a: 1\nb: 2\nc: 3\nd: [1, 2\ne: 5\n", 5, "YAML syntax error");
    /* bad indentation on line 3 */
    expect_error("bodies:\n  - name: a\n   mass: 1\n", 3, NULL);
    /* tab indentation, line 2 */
    expect_error("a:\n\tb: 1\n", 2, NULL);
}

static void test_anchor_alias_duplicate_multidoc(void **state)
{
    (void)state;
    expect_error("a: &x 1\nb: *x\n", 1, "anchor");
    expect_error("a: 1\nb: *x\n", 2, NULL); /* undefined alias: libyaml or our alias check */
    expect_error("a: 1\nb: 2\na: 3\n", 3, "duplicate key 'a' (first on line 1)");
    expect_error("a: 1\n---\nb: 2\n", 2, "second YAML document");
    expect_error("", 1, "empty document");
    expect_error("# only a comment\n", 1, "empty document");
    expect_error("? [a, b]\n: 1\n", 1, "map key");
}

static void test_deep_nesting_refused(void **state)
{
    (void)state;
    char text[2048];
    size_t k = 0;
    for (int i = 0; i < 500; i++)
        text[k++] = '[';
    text[k] = '\0';
    char err[512] = "";
    hw_doc *doc = hw_doc_parse(text, k, "deep.yaml", err, sizeof err);
    assert_null(doc);
    assert_prefix(err, "deep.yaml", 1);
}

static void test_missing_mass(void **state)
{
    (void)state;
    /* the body map starts on line 2 (its first key) */
    expect_error("bodies:\n  - name: hat\n    com: [0, 0.3]\n    inertia: 3\n", 2, "body 'hat' has no 'mass'");
}

static void test_negative_inertia(void **state)
{
    (void)state;
    expect_error("bodies:\n  - name: hat\n    mass: 50\n    com: [0, 0.3]\n    inertia: -3\n", 5,
                 "inertia");
    expect_error("bodies:\n  - name: hat\n    mass: 0\n    com: [0, 0.3]\n    inertia: 3\n", 3, "mass");
}

static void test_unknown_parent(void **state)
{
    (void)state;
    expect_error(BASE_BODY "  - name: leg\n    parent: pelvis\n    joint: [0, 0]\n    joint_name: hip\n"
                           "    mass: 10\n    com: [0, -0.4]\n    inertia: 0.2\n",
                 7, "unknown body 'pelvis' (expected one of: hat)");
    /* a parent that comes later in the list is unknown too (parents precede children) */
    expect_error(BASE_BODY "  - name: leg\n    parent: leg\n    joint: [0, 0]\n    joint_name: hip\n"
                           "    mass: 10\n    com: [0, -0.4]\n    inertia: 0.2\n",
                 7, "unknown body 'leg'");
}

static void test_unknown_key(void **state)
{
    (void)state;
    expect_error("bodies:\n  - name: hat\n    mass: 50\n    colour: red\n    com: [0, 0.3]\n    inertia: 3\n",
                 4, "unknown key 'colour'");
    expect_error(BASE_BODY "points:\n  - {name: p, body: hat, r: [0, 0], side: l}\n", 7,
                 "unknown key 'side'");
    expect_error(BASE_BODY "initial:\n  q: {x: 1}\n  qdd: {x: 2}\n", 8, "unknown key 'qdd'");
    expect_error(BASE_BODY "initial:\n  q:\n    x: 1\n    knee_deg: 2\n", 9, "unknown coordinate 'knee_deg'");
    expect_error(BASE_BODY "initial:\n  q:\n    theta: 1\n    theta_deg: 2\n", 9, "given twice");
    expect_error(BASE_BODY "initial:\n  q:\n    x_deg: 1\n", 8, "position");
    /* the base carries no joint keys */
    expect_error("bodies:\n  - name: hat\n    joint: [0, 0]\n    mass: 50\n    com: [0, 0.3]\n    inertia: 3\n",
                 3, "unknown key 'joint'");
}

static void test_nonfinite_and_bad_numbers(void **state)
{
    (void)state;
    const char *bad[] = {"nan", ".nan", "NaN", "inf", "-.inf", "+Inf", "1e999", "0x10", "1,5", "abc", "~",
                         "''"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[512];
        snprintf(text, sizeof text, "bodies:\n  - name: hat\n    mass: 50\n    com: [0, %s]\n    inertia: 3\n",
                 bad[i]);
        expect_error(text, 4, NULL);
    }
    expect_error("bodies:\n  - name: hat\n    mass: nan\n    com: [0, 0.3]\n    inertia: 3\n", 3,
                 "non-finite");
    expect_error("gravity: .inf\n" BASE_BODY, 1, "non-finite");
    expect_error("bodies:\n  - name: hat\n    mass: 50\n    com: [0, 0.3, 1]\n    inertia: 3\n", 4,
                 "expected 2 numbers");
    expect_error("bodies:\n  - name: hat\n    mass: [50]\n    com: [0, 0.3]\n    inertia: 3\n", 3,
                 "expected a number");
    /* accepted spellings */
    char err[256];
    assert_int_equal(load_text("bodies:\n  - name: hat\n    mass: 5e1\n    com: [-.5, +0.3]\n    inertia: 3.\n",
                               err, sizeof err),
                     0);
}

static void test_typed_accessors(void **state)
{
    (void)state;
    const char *text = "i: 42\nbig: 99999999999\nf: 4.5\ns: hello\nlist: [1, 2, 3]\nm: {a: 1}\n"
                       "ang_deg: 90\n";
    char err[512];
    hw_doc *doc = hw_doc_parse(text, strlen(text), "acc.yaml", err, sizeof err);
    assert_non_null(doc);
    const hw_node *r = hw_doc_root(doc);
    int i = 0;
    assert_int_equal(hw_node_int(r, "i", &i, err, sizeof err), 0);
    assert_int_equal(i, 42);
    assert_true(hw_node_int(r, "f", &i, err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 3);
    assert_true(hw_node_int(r, "big", &i, err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 2);
    assert_true(hw_node_int(r, "nope", &i, err, sizeof err) < 0);
    assert_int_equal(hw_node_int_opt(r, "nope", &i, err, sizeof err), 0);
    assert_int_equal(i, 42);
    const char *s = NULL;
    assert_int_equal(hw_node_string(r, "s", &s, err, sizeof err), 0);
    assert_string_equal(s, "hello");
    assert_true(hw_node_string(r, "m", &s, err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 6);
    /* the required reads: a missing key names the map's line and what was expected; a value that is
     * not a map is refused with its line */
    double d = 0.0;
    for (int k = 0; k < 3; k++) {
        static const char *const want[3] = {"missing key 'nope'; expected a number",
                                            "missing key 'nope'; expected an integer",
                                            "missing key 'nope'; expected a text value"};
        int st = k == 0   ? hw_node_double(r, "nope", &d, err, sizeof err)
                 : k == 1 ? hw_node_int(r, "nope", &i, err, sizeof err)
                          : hw_node_string(r, "nope", &s, err, sizeof err);
        assert_int_equal(st, HW_ERR_PARSE);
        assert_prefix(err, "acc.yaml", 1);
        assert_non_null(strstr(err, want[k]));
        st = k == 0   ? hw_node_double(hw_node_get(r, "list"), "a", &d, err, sizeof err)
             : k == 1 ? hw_node_int(hw_node_get(r, "list"), "a", &i, err, sizeof err)
                      : hw_node_string(hw_node_get(r, "list"), "a", &s, err, sizeof err);
        assert_int_equal(st, HW_ERR_PARSE);
        assert_prefix(err, "acc.yaml", 5);
        assert_non_null(strstr(err, "found a sequence; expected a mapping"));
    }
    assert_true(d == 0.0 && i == 42 && strcmp(s, "hello") == 0);
    double v[5];
    int got = 0;
    assert_int_equal(hw_node_doubles(r, "list", v, -1, 5, &got, err, sizeof err), 0);
    assert_int_equal(got, 3);
    assert_true(v[2] == 3.0);
    assert_true(hw_node_doubles(r, "list", v, -1, 2, &got, err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 5);
    double a = -1;
    assert_int_equal(hw_node_angle_opt(r, "ang", &a, err, sizeof err), 0);
    assert_true(fabs(a - HW_PI / 2) < 1e-15);
    assert_true(hw_node_check_keys(r, (const char *const[]){"i", "big", "f", "s", "list", "m", NULL}, "top",
                                   err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 7);
    assert_non_null(strstr(err, "ang_deg"));
    assert_true(hw_node_expect(hw_node_get(r, "m"), HW_NODE_SEQ, "'m'", err, sizeof err) < 0);
    assert_prefix(err, "acc.yaml", 6);
    /* errors into a tiny buffer are truncated, not overrun (ASan checks) */
    char tiny[8];
    assert_true(hw_node_int(r, "f", &i, tiny, sizeof tiny) < 0);
    assert_int_equal(strlen(tiny), 7);
    hw_doc_destroy(&doc);
}

static void test_load_file_errors(void **state)
{
    (void)state;
    char err[512];
    hw_skeleton s;
    assert_true(hw_skeleton_load(&s, "no/such/file.yaml", err, sizeof err) < 0);
    assert_non_null(strstr(err, "no/such/file.yaml"));
    assert_null(hw_doc_load("no/such/file.yaml", err, sizeof err));
}

static void test_skeleton7_loads(void **state)
{
    (void)state;
    char err[512] = "";
    hw_skeleton s;
    int st = hw_skeleton_load(&s, MODEL, err, sizeof err);
    if (st != 0)
        fail_msg("%s", err);
    assert_int_equal(s.nq, 9);
    assert_int_equal(s.nb, 7);
    double m = 0;
    for (int i = 0; i < s.nb; i++)
        m += s.body[i].mass;
    /* 53.5 + 2 (8.5 + 3.5 + 1.25) = 80 exactly in binary? not quite: allow rounding of 7 additions */
    assert_true(fabs(m - 80.0) < 1e-12);
    const char *pts[] = {"hat_top", "hip_l", "knee_l", "ankle_l", "heel_l", "ball_l",
                         "hip_r",   "knee_r", "ankle_r", "heel_r", "ball_r"};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++)
        assert_true(hw_skeleton_point_index(&s, pts[i]) >= 0);
    assert_int_equal(hw_skeleton_q_index(&s, "knee_r"), 7);
    assert_true(s.body[hw_skeleton_body_index(&s, "shank_l")].joint_sign == -1.0);
}

/* Name references for other modules' sections (muscles name joints, contact names points). */
static void test_name_references(void **state)
{
    (void)state;
    char err[512] = "";
    hw_skeleton s;
    assert_int_equal(hw_skeleton_load(&s, MODEL, err, sizeof err), 0);
    const char *text = "m:\n  joint: knee_l\n  point: heel_r\n  body: foot_l\n"
                       "bad:\n  joint: elbow\n  point: toe\n  body: arm\n  base: theta\n";
    hw_doc *doc = hw_doc_parse(text, strlen(text), "ref.yaml", err, sizeof err);
    assert_non_null(doc);
    const hw_node *m = hw_node_get(hw_doc_root(doc), "m"), *bad = hw_node_get(hw_doc_root(doc), "bad");
    int b = -1, p = -1, j = -1;
    assert_int_equal(hw_skeleton_joint_ref(&s, m, "joint", &j, err, sizeof err), 0);
    assert_int_equal(j, hw_skeleton_body_index(&s, "shank_l"));
    assert_int_equal(hw_skeleton_point_ref(&s, m, "point", &p, err, sizeof err), 0);
    assert_string_equal(s.point[p].name, "heel_r");
    assert_int_equal(hw_skeleton_body_ref(&s, m, "body", &b, err, sizeof err), 0);
    assert_int_equal(b, hw_skeleton_body_index(&s, "foot_l"));
    assert_int_equal(hw_skeleton_joint_ref(&s, bad, "joint", &j, err, sizeof err), HW_ERR_NOTFOUND);
    assert_prefix(err, "ref.yaml", 6);
    assert_non_null(strstr(err, "unknown joint 'elbow' (expected one of: hip_l, knee_l"));
    assert_int_equal(hw_skeleton_point_ref(&s, bad, "point", &p, err, sizeof err), HW_ERR_NOTFOUND);
    assert_prefix(err, "ref.yaml", 7);
    assert_int_equal(hw_skeleton_body_ref(&s, bad, "body", &b, err, sizeof err), HW_ERR_NOTFOUND);
    assert_prefix(err, "ref.yaml", 8);
    /* base coordinates are not joints */
    assert_true(hw_skeleton_joint_ref(&s, bad, "base", &j, err, sizeof err) < 0);
    assert_prefix(err, "ref.yaml", 9);
    /* a missing key names the map's line */
    assert_true(hw_skeleton_body_ref(&s, m, "nothing", &b, err, sizeof err) < 0);
    assert_prefix(err, "ref.yaml", 2);
    hw_doc_destroy(&doc);
}

/* Truncating the valid model at every byte offset must give OK or a clean "file:LINE:" error. */
static void test_truncated_every_byte(void **state)
{
    (void)state;
    size_t len = 0;
    char *text = hwt_read_file(MODEL, &len);
    assert_non_null(text);
    int ok = 0, failed = 0;
    for (size_t cut = 0; cut <= len; cut++) {
        char err[512] = "";
        hw_doc *doc = hw_doc_parse(text, cut, "cut.yaml", err, sizeof err);
        int st = HW_ERR_PARSE;
        if (doc != NULL) {
            hw_skeleton s;
            st = hw_skeleton_from_doc(&s, doc, err, sizeof err);
            hw_doc_destroy(&doc);
        }
        if (st == 0) {
            ok++;
            continue;
        }
        failed++;
        int line = 0;
        if (sscanf(err, "cut.yaml:%d:", &line) != 1 || line < 1)
            fail_msg("cut at %zu: message without file:line: '%s'", cut, err);
    }
    /* the cuts before the whole 'bodies' list is present must fail, a cut inside the trailing
     * 'initial' section's last line may succeed; both kinds must occur */
    assert_true(ok >= 1 && failed > (int)len / 2);
    free(text);
}

/* Two specific cuts of the valid model, with the line each message must name. */
static void test_truncated_specific_lines(void **state)
{
    (void)state;
    size_t len = 0;
    char *text = hwt_read_file(MODEL, &len);
    assert_non_null(text);
    const struct {
        const char *mark; /* cut right after the first occurrence of this text */
        int line_delta;   /* expected line relative to the cut's last line */
        const char *what;
    } cuts[] = {
        /* inside a flow sequence: the syntax error is on the cut line itself */
        {"    com: [0.0, -0.20", 0, "flow sequence"},
        /* after the first two keys of shank_l: the body (first key on the line above) lacks mass */
        {"  - name: shank_l\n    parent: thigh_l\n", -1, "body 'shank_l' has no 'mass'"},
    };
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
        const char *p = strstr(text, cuts[c].mark);
        assert_non_null(p);
        size_t cut = (size_t)(p - text) + strlen(cuts[c].mark);
        int last = 1;
        for (size_t i = 0; i < cut; i++)
            last += text[i] == '\n' && i + 1 < cut;
        char err[512] = "";
        hw_doc *doc = hw_doc_parse(text, cut, "cut.yaml", err, sizeof err);
        int st = HW_ERR_PARSE;
        if (doc != NULL) {
            hw_skeleton s;
            st = hw_skeleton_from_doc(&s, doc, err, sizeof err);
            hw_doc_destroy(&doc);
        }
        assert_true(st < 0);
        assert_prefix(err, "cut.yaml", last + cuts[c].line_delta);
        if (strstr(err, cuts[c].what) == NULL)
            fail_msg("expected '%s' in '%s'", cuts[c].what, err);
    }
    free(text);
}

/* Random bytes and random YAML-ish punctuation never crash the parser or the loader. */
static void test_random_garbage(void **state)
{
    (void)state;
    uint64_t x = 0x9e3779b97f4a7c15u;
    const char alphabet[] = "[]{}:,-&*!|>'\"\n #?%@`\t abc01.e+nan~";
    char buf[300];
    for (int it = 0; it < 3000; it++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        size_t len = (size_t)(x % 256);
        for (size_t i = 0; i < len; i++) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            buf[i] = it % 2 ? (char)(x & 0xff) : alphabet[x % (sizeof alphabet - 1)];
        }
        char err[512] = "";
        hw_doc *doc = hw_doc_parse(buf, len, "junk", err, sizeof err);
        if (doc == NULL) {
            assert_true(strncmp(err, "junk:", 5) == 0);
            continue;
        }
        hw_skeleton s;
        (void)hw_skeleton_from_doc(&s, doc, err, sizeof err);
        hw_doc_destroy(&doc);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_small_model),
        cmocka_unit_test(test_yaml_syntax_error_line),
        cmocka_unit_test(test_anchor_alias_duplicate_multidoc),
        cmocka_unit_test(test_deep_nesting_refused),
        cmocka_unit_test(test_missing_mass),
        cmocka_unit_test(test_negative_inertia),
        cmocka_unit_test(test_unknown_parent),
        cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_nonfinite_and_bad_numbers),
        cmocka_unit_test(test_typed_accessors),
        cmocka_unit_test(test_load_file_errors),
        cmocka_unit_test(test_skeleton7_loads),
        cmocka_unit_test(test_name_references),
        cmocka_unit_test(test_truncated_every_byte),
        cmocka_unit_test(test_truncated_specific_lines),
        cmocka_unit_test(test_random_garbage),
    };
    return cmocka_run_group_tests_name("doc", tests, NULL, NULL);
}
