/* Model files derived from a base (model/derive.c): `base:` with remove, replace, set and add by
 * model-file path, on small model files.
 *  - each operation edits the base's tree as documented (entries gone, replaced in place, scalars
 *    overridden or added, entries appended, a new section), the variant's own name, and every
 *    copied node still names the file and line it was written at;
 *  - a variant of gh2010.yaml that sets numbers (one of them in a section gh2010.yaml takes from
 *    an include) loads to the model the same numbers set by hw_walker_set_param give, bit for bit;
 *    a chain of two bases likewise; a loader error about the base's content names the base's line;
 *  - every operation on something the base does not have fails with "file:line: ... not found in
 *    base FILE", and malformed operations, sections a variant cannot have, operations without a
 *    base, a base in an include, cycles of bases and too deep chains are refused with messages;
 *  - the model's file list, a farm bundle and a study's checkpoint identity cover the base. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/farm_bundle.h"
#include "core/doc.h"
#include "core/hw.h"
#include "model/sections.h"
#include "model/walker.h"
#include "test/util.h"

static char dir[256];

static void put(const char *name, const char *text)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    assert_int_equal(hwt_write_file(p, text), 0);
}

static const char *at(const char *name)
{
    static char p[4][512];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

static int setup(void **state)
{
    (void)state;
    return hwt_mkdtemp(dir, sizeof dir, "derive");
}

static int teardown(void **state)
{
    (void)state;
    return hwt_rmtree(dir);
}

static const char *const BASE =
    "name: base\n"                                                         /* 1 */
    "run: {duration: 20.0, fall_height: 0.5}\n"                            /* 2 */
    "secs:\n"                                                              /* 3 */
    "  - {name: A_l, joint: ankle_l, sign: -1, stiffness: 1}\n"            /* 4 */
    "  - {name: A_r, joint: ankle_r, sign: -1, stiffness: 1}\n"            /* 5 */
    "  - {name: K_l, joint: knee_l, sign: 1, stiffness: 2}\n"              /* 6 */
    "state_machines:\n"                                                    /* 7 */
    "  - name: ankle\n"                                                    /* 8 */
    "    states: [a1, a2, a3]\n"                                           /* 9 */
    "    entry:\n"                                                         /* 10 */
    "      - {state: a1, engage: A_$leg}\n"                                /* 11 */
    "      - {state: a2, engage: K_$leg}\n"                                /* 12 */
    "controllers:\n"                                                       /* 13 */
    "  terms:\n"                                                           /* 14 */
    "    - {name: t, muscle: M_$leg, const: 0.01}\n"                       /* 15 */
    "    - {name: hp, muscle: HE_$leg, kp: 1}\n"                           /* 16 */
    "    - {name: hp, muscle: HF_$leg, kp: 1}\n"                           /* 17 */
    "legs: [{name: l}, {name: r}]\n";                                     /* 18 */

static const char *names(const hw_node *list, char *b, size_t n)
{
    size_t used = 0;
    b[0] = '\0';
    for (int i = 0; i < hw_node_size(list) && used < n; i++) {
        const hw_node *e = hw_node_at(list, i);
        const char *s = hw_node_kind_of(e) == HW_NODE_MAP ? hw_node_scalar(hw_node_get(e, "name"))
                                                        : hw_node_scalar(e);
        used += (size_t)snprintf(b + used, n - used, "%s%s", i ? "," : "", s ? s : "?");
    }
    return b;
}

static const char *text_of(const hw_node *map, const char *key)
{
    const char *s = hw_node_scalar(hw_node_get(map, key));
    return s ? s : "(none)";
}

/* Each operation on the documents: what it leaves, in which order, and where each node came from. */
static void test_operations(void **state)
{
    (void)state;
    put("b.yaml", BASE);
    put("d.yaml",
        "name: variant\n"                                                          /* 1 */
        "base: b.yaml\n"                                                           /* 2 */
        "remove: [secs.A_r, state_machines.ankle.states.a3,\n"                     /* 3 */
        "         'controllers.terms.hp[muscle=HF_$leg]']\n"                       /* 4 */
        "replace:\n"                                                               /* 5 */
        "  secs.K_l: {name: G_l, joint: knee_l, sign: -1, stiffness: 5}\n"        /* 6 */
        "set:\n"                                                                   /* 7 */
        "  run.duration: 3\n"                                                      /* 8 */
        "  controllers.terms.hp.kp: 2\n"                                           /* 9 */
        "  state_machines.ankle.entry[engage=A_$leg].leg: l\n"                     /* 10 */
        "  controllers.terms.t.leg: l\n"                                           /* 11 */
        "add:\n"                                                                   /* 12 */
        "  secs: [{name: N_l, joint: hip_l, sign: 1, stiffness: 7}]\n"             /* 13 */
        "  state_machines.ankle.states: [a4]\n"                                    /* 14 */
        "  push: {force: 10}\n");                                                  /* 15 */
    hw_model_docs d;
    char err[1024] = "", b[512];
    int st = hw_model_docs_load(&d, at("d.yaml"), err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(d.n, 1);
    assert_string_equal(hw_doc_name(d.doc[0]), at("d.yaml"));
    assert_int_equal(d.nfile, 2);
    assert_string_equal(d.file[0], at("d.yaml"));
    assert_string_equal(d.file[1], at("b.yaml"));
    const hw_node *r = hw_doc_root(d.doc[0]);
    assert_string_equal(text_of(r, "name"), "variant");
    assert_null(hw_node_get(r, "base"));
    assert_null(hw_node_get(r, "set"));
    const hw_node *secs = hw_node_get(r, "secs");
    assert_string_equal(names(secs, b, sizeof b), "A_l,G_l,N_l"); /* replaced in place, appended */
    /* untouched entries are the base's, with its lines; edited ones the variant's */
    assert_string_equal(hw_node_file(hw_node_at(secs, 0)), at("b.yaml"));
    assert_int_equal(hw_node_line(hw_node_at(secs, 0)), 4);
    assert_string_equal(hw_node_file(hw_node_at(secs, 1)), at("d.yaml"));
    assert_int_equal(hw_node_line(hw_node_at(secs, 1)), 6);
    assert_string_equal(text_of(hw_node_at(secs, 1), "stiffness"), "5");
    assert_int_equal(hw_node_line(hw_node_at(secs, 2)), 13);
    const hw_node *m = hw_node_at(hw_node_get(r, "state_machines"), 0);
    assert_string_equal(names(hw_node_get(m, "states"), b, sizeof b), "a1,a2,a4");
    const hw_node *e0 = hw_node_at(hw_node_get(m, "entry"), 0), *e1 = hw_node_at(hw_node_get(m, "entry"), 1);
    assert_string_equal(text_of(e0, "leg"), "l");
    assert_string_equal(text_of(e0, "engage"), "A_$leg");
    assert_string_equal(text_of(e1, "leg"), "(none)");
    /* a key set into a base entry: the key's file and line are the variant's, the map's the base's */
    int k = hw_node_size(e0) - 1;
    assert_string_equal(hw_node_key_at(e0, k), "leg");
    assert_string_equal(hw_node_key_file(e0, k), at("d.yaml"));
    assert_int_equal(hw_node_key_line(e0, k), 10);
    assert_string_equal(hw_node_file(e0), at("b.yaml"));
    const hw_node *terms = hw_node_get(hw_node_get(r, "controllers"), "terms");
    assert_int_equal(hw_node_size(terms), 2);
    assert_string_equal(text_of(hw_node_at(terms, 0), "leg"), "l");
    assert_string_equal(text_of(hw_node_at(terms, 1), "muscle"), "HE_$leg");
    assert_string_equal(text_of(hw_node_at(terms, 1), "kp"), "2");
    const hw_node *run = hw_node_get(r, "run");
    assert_string_equal(text_of(run, "duration"), "3");
    assert_string_equal(hw_node_file(hw_node_get(run, "duration")), at("d.yaml"));
    assert_string_equal(text_of(run, "fall_height"), "0.5");
    assert_string_equal(text_of(hw_node_get(r, "push"), "force"), "10");
    hw_model_docs_free(&d);

    /* without name: the base's; remove of a whole section */
    put("d2.yaml", "base: b.yaml\nremove: [controllers]\n");
    assert_int_equal(hw_model_docs_load(&d, at("d2.yaml"), err, sizeof err), 0);
    assert_string_equal(text_of(hw_doc_root(d.doc[0]), "name"), "base");
    assert_null(hw_node_get(hw_doc_root(d.doc[0]), "controllers"));
    hw_model_docs_free(&d);

    /* a condition's value may hold '.': the entries are picked by what they hold */
    put("d3.yaml", "base: b.yaml\nremove: ['controllers.terms[const=0.01]']\n");
    assert_int_equal(hw_model_docs_load(&d, at("d3.yaml"), err, sizeof err), 0);
    terms = hw_node_get(hw_node_get(hw_doc_root(d.doc[0]), "controllers"), "terms");
    assert_string_equal(names(terms, b, sizeof b), "hp,hp");
    hw_model_docs_free(&d);

    /* $leg in a name no entry is written with: every leg's copy; in a condition: as written */
    put("d4.yaml", "base: b.yaml\nremove: [secs.K_$leg, 'controllers.terms[muscle=HF_$leg]']\n"
                   "set: {secs.A_$leg.stiffness: 9}\n");
    assert_int_equal(hw_model_docs_load(&d, at("d4.yaml"), err, sizeof err), 0);
    secs = hw_node_get(hw_doc_root(d.doc[0]), "secs");
    assert_string_equal(names(secs, b, sizeof b), "A_l,A_r");
    assert_string_equal(text_of(hw_node_at(secs, 0), "stiffness"), "9");
    assert_string_equal(text_of(hw_node_at(secs, 1), "stiffness"), "9");
    terms = hw_node_get(hw_node_get(hw_doc_root(d.doc[0]), "controllers"), "terms");
    assert_int_equal(hw_node_size(terms), 2);
    hw_model_docs_free(&d);
}

/* A variant of gh2010.yaml (includes skeleton7.yaml and gh2010_muscles.yaml) is the model the same
 * numbers set as parameters give, bit for bit: the muscle set is edited in the include it lives in. */
static void test_walker_variant(void **state)
{
    (void)state;
    static hw_walker_model want, got;
    char err[1024] = "", abs[PATH_MAX], text[8192];
    assert_non_null(realpath("data/models/gh2010.yaml", abs));
    assert_int_equal(hw_walker_model_load(&want, abs, NULL, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&want, "run.duration", 3.5, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&want, "muscles.list.SOL_l.l_opt", 0.041, err, sizeof err), 0);
    assert_int_equal(hw_walker_set_param(&want, "controllers.terms.sol_kf.kp", 1.3, err, sizeof err), 0);
    snprintf(text, sizeof text,
             "base: %s\nset: {run.duration: 3.5, muscles.list.SOL_l.l_opt: 0.041}\n", abs);
    put("g1.yaml", text);
    put("g2.yaml", "base: g1.yaml\nset: {controllers.terms.sol_kf.kp: 1.3}\n"); /* a chain */
    int st = hw_walker_model_load(&got, at("g2.yaml"), NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_memory_equal(&got, &want, sizeof got);
    hw_model_docs d;
    assert_int_equal(hw_model_docs_load(&d, at("g2.yaml"), err, sizeof err), 0);
    assert_int_equal(d.n, 3);
    assert_int_equal(d.nfile, 5); /* g2, g1, gh2010.yaml and its two includes */
    assert_non_null(strstr(d.file[4], "gh2010_muscles.yaml"));
    hw_model_docs_free(&d);

    /* the loader's messages about the base's content name the base's lines: SOL_l is gone, the
     * controller term that reads it is the base's */
    snprintf(text, sizeof text, "base: %s\nremove: [muscles.list.SOL_l]\n", abs);
    put("g3.yaml", text);
    assert_true(hw_walker_model_load(&got, at("g3.yaml"), NULL, err, sizeof err) < 0);
    if (!strstr(err, "gh2010.yaml:"))
        fprintf(stderr, "%s\n", err);
    assert_non_null(strstr(err, "gh2010.yaml:"));
    assert_non_null(strstr(err, "SOL_l"));
}

typedef struct bad_case {
    const char *text;   /* the variant d.yaml, base b.yaml (BASE) */
    const char *want1, *want2;
} bad_case;

static void test_refused(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"base: b.yaml\nremove: [secs.A_x]\n",
         "d.yaml:2: remove: 'secs.A_x' not found in base", "(secs has no entry 'A_x')"},
        {"base: b.yaml\nreplace: {secs.A_$leg: {name: A}}\n", "d.yaml:2: replace: 'secs.A_$leg' names 2",
         NULL},
        {"base: b.yaml\nremove: [secs.H_$leg]\n", "d.yaml:2: remove: 'secs.H_$leg' not found in base",
         "(secs has no entry 'H_$leg')"},
        {"base: b.yaml\nremove:\n  - controllers.terms.hp[muscle=X]\n",
         "d.yaml:3: remove: 'controllers.terms.hp[muscle=X]' not found in base", "b.yaml"},
        {"base: b.yaml\nreplace: {secs.Z_l: {name: Z_l}}\n",
         "d.yaml:2: replace: 'secs.Z_l' not found in base", "a new one is add's"},
        {"base: b.yaml\nset: {controlers.terms.t.leg: l}\n",
         "d.yaml:2: set: 'controlers.terms.t.leg' not found in base",
         "the top level has no key 'controlers'"},
        {"base: b.yaml\nset:\n  state_machines.knee.entry[engage=A_$leg].leg: l\n",
         "not found in base", "state_machines has no entry 'knee'"},
        {"base: b.yaml\nset:\n  newkey: 1\n", "d.yaml:3: set: 'newkey' not found in base",
         "a new section is add's"},
        {"base: b.yaml\nadd: {state_machines.hip.states: [h1]}\n",
         "d.yaml:2: add: 'state_machines.hip.states' not found in base", "no entry 'hip'"},
        /* malformed operations */
        {"base: b.yaml\nset: {secs.A_l: 1}\n", "d.yaml:2: set: 'secs.A_l'",
         "expected a path to a key of a mapping (an entry of a list is replace's)"},
        {"base: b.yaml\nset: {run: 3}\n", "d.yaml:2: set: 'run' is a mapping in base",
         "b.yaml:2); expected a scalar entry"},
        {"base: b.yaml\nset: {run.duration: [1, 2]}\n",
         "d.yaml:2: set: the value of 'run.duration' is a list; expected a scalar", NULL},
        {"base: b.yaml\nreplace: {controllers.terms.hp: {name: hp}}\n",
         "d.yaml:2: replace: 'controllers.terms.hp' names 2 entries", "[key=value]"},
        {"base: b.yaml\nadd: {run: {duration: 1}}\n", "d.yaml:2: add: 'run' is already in base",
         "an existing entry is replace's or set's"},
        {"base: b.yaml\nadd: {secs: {name: X}}\n", "d.yaml:2: add: 'secs' is a list in base",
         "a list of the entries to append"},
        {"base: b.yaml\nadd: {pushes: {force: 1}}\n",
         "d.yaml:2: add: 'pushes' is not a section of a model file", NULL},
        {"base: b.yaml\nremove: secs.A_l\n", "d.yaml:2: remove (a list of paths) is a scalar",
         "expected a sequence"},
        {"base: b.yaml\nremove: [{secs: A_l}]\n", "d.yaml:2: remove: an entry that is not a path",
         NULL},
        {"base: b.yaml\nset: {'secs..A_l.stiffness': 1}\n", "d.yaml:2: set: path 'secs..A_l.stiffness'",
         "an empty or overlong name"},
        {"base: b.yaml\nremove: ['secs[name]']\n", "d.yaml:2: remove: path 'secs[name]'",
         "not key=value"},
        {"base: b.yaml\nremove: ['run[duration=20.0]']\n", "not found in base",
         "(run is not a list: [...] picks list entries)"},
        {"base: b.yaml\nset: {'controllers.terms[muscle=HE_$leg]': 1}\n",
         "its last part names a key, without [...]", NULL},
        /* what a variant cannot hold */
        {"base: b.yaml\nsecs: []\n", "d.yaml:2: section 'secs' in a derived file",
         "as an operation (remove:, replace:, set:, add:)"},
        {"base: b.yaml\ninclude: [c.yaml]\n", "d.yaml:2: section 'include' in a derived file",
         "a derived file has its base's includes"},
        {"base: [b.yaml]\n", "d.yaml:1: base: expected the file name of a model file", NULL},
        {"base: nothere.yaml\n", "d.yaml:1: base nothere.yaml: cannot read", NULL},
        {"set: {run.duration: 3}\nrun: {duration: 1}\n",
         "d.yaml:1: 'set' edits a base model, and this file has no 'base:'", NULL},
        {"include: [inc.yaml]\n", "inc.yaml:1: 'base' in an included file", NULL},
        /* cycles and chains */
        {"base: d.yaml\n", "d.yaml:1: base d.yaml: a cycle of bases", "d.yaml -> "},
        {"base: c1.yaml\n", "c2.yaml:1: base c1.yaml: a cycle of bases",
         "c1.yaml -> " /* c1 -> c2 -> c1 */},
        {"base: l1.yaml\n", "bases nested deeper than 8 levels", NULL},
    };
    put("b.yaml", BASE);
    put("inc.yaml", "base: b.yaml\n");
    put("c1.yaml", "base: c2.yaml\n");
    put("c2.yaml", "base: c1.yaml\n");
    for (int i = 1; i <= 9; i++) {
        char name[32], text[64];
        snprintf(name, sizeof name, "l%d.yaml", i);
        snprintf(text, sizeof text, "base: l%d.yaml\n", i + 1);
        put(name, text);
    }
    put("l10.yaml", BASE);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        put("d.yaml", cases[c].text);
        hw_model_docs d;
        char err[2048] = "";
        int st = hw_model_docs_load(&d, at("d.yaml"), err, sizeof err);
        int ok = st < 0 && strstr(err, cases[c].want1) && (!cases[c].want2 || strstr(err, cases[c].want2));
        if (!ok)
            fprintf(stderr, "case %zu: status %d: %s\n", c, st, err);
        assert_true(ok);
        assert_int_equal(d.n, 0);
        assert_int_equal(d.nfile, 0);
        /* and through the walker's loader, the same message */
        static hw_walker_model m;
        char err2[2048] = "";
        assert_true(hw_walker_model_load(&m, at("d.yaml"), NULL, err2, sizeof err2) < 0);
        assert_string_equal(err, err2);
    }
}

/* A farm bundle carries the base; a study's checkpoint identity changes with the base's content. */
static void test_identity(void **state)
{
    (void)state;
    char err[1024] = "", abs[PATH_MAX], text[8192], out[16384];
    assert_non_null(realpath("data/models/gh2010.yaml", abs));
    snprintf(text, sizeof text, "base: %s\nset: {run.duration: 3}\n", abs);
    put("mid.yaml", text);
    put("top.yaml", "base: mid.yaml\nset: {controllers.terms.sol_kf.kp: 1.25}\n");
    char *bundle = NULL;
    size_t len = 0;
    assert_int_equal(hw_farm_bundle_pack("hillwalk-test 1", NULL, 0, at("top.yaml"), NULL, &bundle,
                                         &len, err, sizeof err), 0);
    assert_non_null(strstr(bundle, "top.yaml "));
    assert_non_null(strstr(bundle, "mid.yaml "));
    assert_non_null(strstr(bundle, "gh2010.yaml "));
    assert_non_null(strstr(bundle, "gh2010_muscles.yaml "));
    free(bundle);
    /* the base by an absolute path: refused for a worker (its folder does not hold it) */
    assert_true(hw_farm_bundle_check_model(dir, at("top.yaml"), NULL, err, sizeof err) < 0);
    assert_non_null(strstr(err, "derives from"));

    snprintf(text, sizeof text,
             "model: top.yaml\nduration: 0.3\nspeed_window: [1.0, 1.5]\n"
             "parameters:\n  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.44}\n"
             "objectives: [cot_metab, one_minus_mean_R]\npopulation: 4\ngenerations: 1\nseed: 3\n");
    put("study.yaml", text);
    char args[2048];
    snprintf(args, sizeof args, "optimize --study %s --workers 0 --quiet --out %s",
             at("study.yaml"), at("run"));
    int st = hwt_run(args, out, sizeof out);
    if (st)
        fprintf(stderr, "%s\n", out);
    assert_int_equal(st, 0);
    /* the same files: a resume is accepted; the base edited: refused */
    snprintf(args, sizeof args, "optimize --study %s --workers 0 --quiet --resume --out %s",
             at("study.yaml"), at("run"));
    st = hwt_run(args, out, sizeof out);
    if (st)
        fprintf(stderr, "%s\n", out);
    assert_int_equal(st, 0);
    snprintf(text, sizeof text, "base: %s\nset: {run.duration: 3}\n# edited\n", abs);
    put("mid.yaml", text);
    assert_int_not_equal(hwt_run(args, out, sizeof out), 0);
    if (!strstr(out, "cannot resume"))
        fprintf(stderr, "%s\n", out);
    assert_non_null(strstr(out, "cannot resume"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_operations),
        cmocka_unit_test(test_walker_variant),
        cmocka_unit_test(test_refused),
        cmocka_unit_test(test_identity),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
