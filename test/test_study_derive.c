/* study/study_derive.c: a study file derived from another (`base:`).
 *  - a derived study loads as the flat study file that writes its result out (every field of the
 *    loaded study the same, bit for bit, but the files and lines it was read from): the base's
 *    entries, the derived file's over them whole, parameters amended by name in place (the
 *    fields the entry writes), appended, removed (remove_parameters:), a removed name re-added at
 *    the end; the base's paths (model, reference, seeding.starts) resolved relative to the base,
 *    in another folder; the name is the derived file's; a chain of two bases likewise, where a
 *    null entry (`reference: ~`, `duration:`) removes the base's;
 *  - each error — a missing base, a cycle (direct or through a base), an unknown or repeated name
 *    in remove_parameters:, a name written twice in parameters:, remove_parameters: without
 *    base:, a derivation left without parameters, a chain too long, a YAML error in the base, and
 *    the loader's own checks on what the base or the derived file wrote (bounds, a start outside
 *    bounds moved there by a derived entry, a bad setting, an unknown key, a missing objective, an
 *    unknown parameter) — is "file:line: ..." naming the file that wrote the bad line, and
 *    `optimize` exits 1 with it;
 *  - `hillwalk robust --perturb` of a derived study perturbs its derived parameters;
 *  - the run's identity covers the bases: after an edit of the base, `optimize --resume` of the
 *    derived study is refused; an edit of the base's robust: entry, or of its generations: with
 *    --extend, is not a change of the run (the rules of a study file, for each file). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "study/robust.h"
#include "study/study.h"
#include "test/util.h"
#include "test/util_proc.h"

static hw_study A, B; /* large: static storage */

typedef struct fixture {
    char dir[256];
} fixture;

static int fixture_up(void **state)
{
    static fixture f;
    if (hwt_mkdtemp(f.dir, sizeof f.dir, "study_derive") != 0)
        return -1;
    *state = &f;
    return 0;
}

static int fixture_down(void **state)
{
    const fixture *f = *state;
    return hwt_rmtree(f->dir);
}

/* dir/rel with text; its path into out[on]. */
static const char *put(const char *dir, const char *rel, const char *text, char *out, size_t on)
{
    snprintf(out, on, "%s/%s", dir, rel);
    assert_int_equal(hwt_write_file(out, text), 0);
    return out;
}

static void load(hw_study *s, const char *path)
{
    char err[1024] = "";
    if (hw_study_load(s, path, err, sizeof err) != 0)
        fail_msg("%s: %s", path, err);
}

/* a and b are the same study, field by field and bit for bit, but where they were read from. */
static void assert_same_study(hw_study *a, const hw_study *b)
{
    memcpy(a->path, b->path, sizeof a->path);
    memcpy(a->file, b->file, sizeof a->file);
    a->nfile = b->nfile;
    assert_int_equal(a->nvar, b->nvar);
    for (int i = 0; i < a->nvar; i++) {
        a->var[i].line = b->var[i].line;
        a->var[i].file = b->var[i].file;
    }
    assert_memory_equal(a, b, sizeof *a);
}

#define BASE_BODY                                                                                  \
    "name: the_base\n"                                                                             \
    "model: ../models/gh2010.yaml\n"                                                               \
    "reference: ../models/ref.csv\n"                                                               \
    "duration: 3\n"                                                                                \
    "parameters:\n"                                                                                \
    "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"              \
    "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"              \
    "  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"              \
    "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6, start: 0.5}\n"                \
    "objectives: [cot_metab, one_minus_mean_R]\n"                                                  \
    "population: 8\n"                                                                              \
    "generations: 2\n"                                                                             \
    "seed: 3\n"                                                                                    \
    "seeding: {fraction: 0.25, spread: 0.05, starts: st.yaml}\n"                                   \
    "robust: {trials: 2, scale: 1.0e-9}\n"

static void test_derived_is_the_flat_study(void **state)
{
    const fixture *f = *state;
    char root[400], b[600], d[600], d2[600], flat[600], flat2[600], sub[600];
    snprintf(root, sizeof root, "%s/r", f->dir);
    assert_int_equal(hwt_farm_model_tree(root, "studies", "models/ref.csv"), 0);
    snprintf(sub, sizeof sub, "%s/studies/variants", root);
    assert_int_equal(mkdir(sub, 0700), 0);
    put(root, "studies/st.yaml", "set: {controllers.terms.sol_kf.kp: 1.25}\n", b, sizeof b);
    put(root, "studies/b.yaml", BASE_BODY, b, sizeof b);
    put(root, "studies/variants/d.yaml",
        "base: ../b.yaml\n"
        "remove_parameters: [controllers.terms.gas_kf.kp]\n"
        "parameters:\n"
        "  - {name: controllers.terms.vas_kf.kp, upper: 1.5}\n"
        "  - {name: controllers.terms.ta_kl.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
        "  - {name: controllers.terms.gas_kf.kp, lower: 0.9, upper: 1.3}\n"
        "population: 10\n", d, sizeof d);
    /* what it says, written out, beside the base (so that its paths are the same strings) */
    put(root, "studies/flat.yaml",
        "name: d\n"
        "model: ../models/gh2010.yaml\n"
        "reference: ../models/ref.csv\n"
        "duration: 3\n"
        "parameters:\n"
        "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
        "  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.5, start: 1.2}\n"
        "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6, start: 0.5}\n"
        "  - {name: controllers.terms.ta_kl.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
        "  - {name: controllers.terms.gas_kf.kp, lower: 0.9, upper: 1.3}\n"
        "objectives: [cot_metab, one_minus_mean_R]\n"
        "population: 10\n"
        "generations: 2\n"
        "seed: 3\n"
        "seeding: {fraction: 0.25, spread: 0.05, starts: st.yaml}\n"
        "robust: {trials: 2, scale: 1.0e-9}\n", flat, sizeof flat);
    load(&A, d);
    load(&B, flat);
    /* where it was read from: the derived file, then its base; each entry's own file and line */
    assert_string_equal(A.name, "d");
    assert_int_equal(A.nfile, 2);
    assert_string_equal(A.file[0], d);
    assert_non_null(strstr(A.file[1], "/studies/variants/../b.yaml"));
    assert_string_equal(A.var[0].key, "controllers.terms.sol_kf.kp");
    assert_true(A.var[0].file == 1 && A.var[0].line == 6);  /* the base's entry */
    assert_true(A.var[1].file == 0 && A.var[1].line == 4);  /* amended: the derived entry */
    assert_true(A.var[4].file == 0 && A.var[4].line == 6);  /* removed, then appended */
    char want[700];
    snprintf(want, sizeof want, "%s/studies/variants/../b.yaml", root);
    assert_string_equal(A.file[1], want);
    /* the base's paths relative to the base */
    snprintf(want, sizeof want, "%s/studies/variants/../../models/gh2010.yaml", root);
    assert_string_equal(A.model, want);
    snprintf(want, sizeof want, "%s/studies/variants/../st.yaml", root);
    assert_string_equal(A.seed_starts, want);
    assert_true(A.var[0].x0 == 1.25 && A.robust_trials == 2 && A.pop == 10);
    /* the paths differ as strings (one more folder and ..), the files are the same */
    memcpy(A.model, B.model, sizeof A.model);
    memcpy(A.ref, B.ref, sizeof A.ref);
    memcpy(A.seed_starts, B.seed_starts, sizeof A.seed_starts);
    memcpy(A.starts, B.starts, sizeof A.starts);
    assert_same_study(&A, &B);

    /* a chain: d2 of d of b; a whole top-level entry replaces the base's (seeding without starts),
     * a null one removes it */
    put(root, "studies/variants/d2.yaml",
        "base: d.yaml\nname: second\nreference: ~\nduration:\n"
        "parameters:\n  - {name: controllers.terms.hfl_kl.kp, start: 0.45}\n"
        "seeding: {fraction: 0.5, spread: 0.1}\n", d2, sizeof d2);
    put(root, "studies/flat2.yaml",
        "name: second\n"
        "model: ../models/gh2010.yaml\n"
        "parameters:\n"
        "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
        "  - {name: controllers.terms.vas_kf.kp, lower: 0.96, upper: 1.5, start: 1.2}\n"
        "  - {name: controllers.terms.hfl_kl.kp, lower: 0.4, upper: 0.6, start: 0.45}\n"
        "  - {name: controllers.terms.ta_kl.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
        "  - {name: controllers.terms.gas_kf.kp, lower: 0.9, upper: 1.3}\n"
        "objectives: [cot_metab, one_minus_mean_R]\n"
        "population: 10\n"
        "generations: 2\n"
        "seed: 3\n"
        "seeding: {fraction: 0.5, spread: 0.1}\n"
        "robust: {trials: 2, scale: 1.0e-9}\n", flat2, sizeof flat2);
    load(&A, d2);
    load(&B, flat2);
    assert_int_equal(A.nfile, 3);
    assert_string_equal(A.seed_starts, "");
    assert_true(A.var[0].x0 == 1.2 && A.var[2].x0 == 0.45);
    /* a null entry (reference: ~, duration:) removed the base's: the defaults */
    assert_string_equal(A.ref, "data/reference/winter1991_normal.csv");
    assert_true(A.duration == 0.0 && !A.ref_given);
    memcpy(A.model, B.model, sizeof A.model);
    assert_same_study(&A, &B);

    /* `hillwalk robust --perturb` reads the derived parameters, each at its own file and line */
    static hw_robust_keys k;
    char err[1024];
    assert_int_equal(hw_robust_keys_load(&k, d2, err, sizeof err), 0);
    assert_int_equal(k.n, 5);
    assert_string_equal(k.key[2], "controllers.terms.hfl_kl.kp");
    assert_true(k.file[2] == 0 && k.line[2] == 6);
    assert_true(k.file[0] == 2 && k.line[0] == 6 && k.file[4] == 1);
    assert_non_null(strstr(k.files[k.file[0]], "/studies/variants/../b.yaml"));
}

/* Each bad chain of files is refused with "file:line: what" naming the file that wrote it. */
static void test_derived_errors(void **state)
{
    const fixture *f = *state;
    /* b.yaml, b2.yaml...: bases (with the model named absolutely on a line 1 added here); d.yaml
     * the study loaded */
    static const struct {
        const char *base, *d, *e; /* the base b.yaml's body (NULL: VALID), d.yaml, e.yaml */
        const char *at;           /* the file of the message: "d.yaml", "b.yaml", "e.yaml" */
        int line;
        const char *want;
    } bad[] = {
#define VALID                                                                                      \
    "parameters:\n"                                                                                \
    "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"              \
    "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"              \
    "objectives: [cot_metab]\n"
        {NULL, "base: nowhere.yaml\n", NULL, "d.yaml", 1, "base: nowhere.yaml: cannot read"},
        {NULL, "base: [b.yaml]\n", NULL, "d.yaml", 1, "base: '(not a file name)' (expected a study file"},
        {NULL, "base: d.yaml\n", NULL, "d.yaml", 1, "base: d.yaml: a cycle of bases"},
        {NULL, "base: e.yaml\n", "base: d.yaml\n", "e.yaml", 1, "base: d.yaml: a cycle of bases"},
        {NULL, "base: b.yaml\nremove_parameters: [controllers.terms.nope.kp]\n", NULL, "d.yaml", 2,
         "remove_parameters: 'controllers.terms.nope.kp' is not a parameter of the base"},
        {NULL, "base: b.yaml\nremove_parameters: [controllers.terms.nope.kp]\n", NULL, "d.yaml", 2,
         "e.g. 'controllers.terms.sol_kf.kp'"},
        {NULL, "base: b.yaml\nremove_parameters:\n  - controllers.terms.sol_kf.kp\n"
               "  - controllers.terms.sol_kf.kp\n", NULL, "d.yaml", 4,
         "remove_parameters: 'controllers.terms.sol_kf.kp' given twice (line 3)"},
        {NULL, "remove_parameters: [controllers.terms.sol_kf.kp]\n", NULL, "d.yaml", 1,
         "remove_parameters: without base:"},
        {NULL, "base: b.yaml\nremove_parameters: [controllers.terms.sol_kf.kp, "
               "controllers.terms.gas_kf.kp]\n", NULL, "d.yaml", 2,
         "removes every parameter of the base"},
        {NULL, "base: b.yaml\nparameters:\n  - {name: controllers.terms.sol_kf.kp, upper: 1.3}\n"
               "  - {name: controllers.terms.sol_kf.kp, lower: 1.0}\n", NULL, "d.yaml", 4,
         "parameter 'controllers.terms.sol_kf.kp' is written twice (line 3)"},
        {NULL, "base: b.yaml\nparameters:\n  - [controllers.terms.sol_kf.kp]\n", NULL, "d.yaml", 3,
         "a parameter entry is a sequence; expected a mapping"},
        {NULL, "base: b.yaml\nparameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 2}\n",
         NULL, "d.yaml", 3, "lower 2 > upper 1.44"},
        {NULL, "base: b.yaml\nparameters:\n  - {name: controllers.terms.sol_kf.kp, upper: 1.1}\n",
         NULL, "d.yaml", 3, "start 1.2 (the start of "},
        {NULL, "base: b.yaml\nparameters:\n  - {name: controllers.terms.sol_kf.kp, uper: 1.1}\n",
         NULL, "d.yaml", 3, "unknown key 'uper'"},
        {NULL, "base: b.yaml\nparameters:\n  - {name: controllers.terms.nope.kp, lower: 1, upper: 2}\n",
         NULL, "d.yaml", 3, "unknown parameter 'controllers.terms.nope.kp'"},
        {NULL, "base: b.yaml\npopulation: 7\n", NULL, "d.yaml", 2, "population 7"},
        {VALID "population: 7\n", "base: b.yaml\n", NULL, "b.yaml", 6, "population 7"},
        {VALID "generashuns: 3\n", "base: b.yaml\n", NULL, "b.yaml", 6, "unknown key 'generashuns'"},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2, start: 3}\n"
         "objectives: [cot_metab]\n", "base: b.yaml\n", NULL, "b.yaml", 3,
         "start 3 outside its bounds [1, 2]"},
        {"parameters:\n  - {name: controllers.terms.nope.kp, lower: 1, upper: 2}\n"
         "objectives: [cot_metab]\n", "base: b.yaml\n", NULL, "b.yaml", 3,
         "unknown parameter 'controllers.terms.nope.kp'"},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\n"
         "  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\n"
         "objectives: [cot_metab]\n", "base: b.yaml\n", NULL, "b.yaml", 4, "already free (line 3)"},
        {"parameters:\n  - {name: controllers.terms.sol_kf.kp, lower: 1, upper: 2}\n",
         "base: b.yaml\n", NULL, "d.yaml", 1, "missing 'objectives'"},
        {"parameters: [\n", "base: b.yaml\n", NULL, "b.yaml", 0, ""},
        {NULL, "base: e.yaml\n", "base: b.yaml\nparameters: {a: 1}\n", "e.yaml", 2,
         "parameters is a mapping; expected a sequence"},
#undef VALID
    };
    char cwd[2048], text[8192], path[700], want[800], err[1536];
    assert_non_null(getcwd(cwd, sizeof cwd));
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *body = bad[i].base ? bad[i].base : "parameters:\n"
            "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
            "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
            "objectives: [cot_metab]\n";
        snprintf(text, sizeof text, "model: %s/data/models/gh2010.yaml\n%s", cwd, body);
        put(f->dir, "b.yaml", text, path, sizeof path);
        put(f->dir, "e.yaml", bad[i].e ? bad[i].e : "# none\n", path, sizeof path);
        put(f->dir, "d.yaml", bad[i].d, path, sizeof path);
        err[0] = '\0';
        int st = hw_study_load(&A, path, err, sizeof err);
        if (st == 0 || strstr(err, bad[i].want) == NULL)
            fail_msg("case %zu: status %d, message '%s' (expected '%s')", i, st, err, bad[i].want);
        if (bad[i].line)
            snprintf(want, sizeof want, "%s/%s:%d: ", f->dir, bad[i].at, bad[i].line);
        else
            snprintf(want, sizeof want, "%s/%s:", f->dir, bad[i].at);
        if (strncmp(err, want, strlen(want)) != 0)
            fail_msg("case %zu: '%s' does not start with '%s'", i, err, want);
    }
    /* a chain longer than HW_STUDY_MAX_FILES files */
    for (int k = 1; k <= HW_STUDY_MAX_FILES + 1; k++) {
        char rel[32], t[64];
        snprintf(rel, sizeof rel, "l%d.yaml", k);
        snprintf(t, sizeof t, "base: l%d.yaml\n", k + 1);
        put(f->dir, rel, t, path, sizeof path);
    }
    snprintf(path, sizeof path, "%s/l1.yaml", f->dir);
    assert_int_not_equal(hw_study_load(&A, path, err, sizeof err), 0);
    snprintf(want, sizeof want, "%s/l%d.yaml:1: base: l%d.yaml: more than %d study files", f->dir,
             HW_STUDY_MAX_FILES, HW_STUDY_MAX_FILES + 1, HW_STUDY_MAX_FILES);
    if (strncmp(err, want, strlen(want)) != 0)
        fail_msg("'%s' does not start with '%s'", err, want);
    /* the command's exit status and message */
    snprintf(text, sizeof text, "model: %s/data/models/gh2010.yaml\nparameters:\n"
             "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44}\n"
             "objectives: [cot_metab]\n", cwd);
    put(f->dir, "b.yaml", text, path, sizeof path);
    put(f->dir, "d.yaml", "base: b.yaml\nremove_parameters: [controllers.terms.gas_kf.kp]\n", path,
        sizeof path);
    char args[2048], out[4096];
    snprintf(args, sizeof args, "optimize --study %s --quiet --out %s/out", path, f->dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    snprintf(want, sizeof want, "%s:2: remove_parameters: 'controllers.terms.gas_kf.kp' is not a "
             "parameter of the base", path);
    if (!strstr(out, want))
        fail_msg("'%s' does not hold '%s'", out, want);
}

/* The run's identity covers the derived study's base. */
static void test_resume_refuses_an_edited_base(void **state)
{
    const fixture *f = *state;
    char cwd[2048], base[8192], b[700], d[700], args[2048], out[8192];
    assert_non_null(getcwd(cwd, sizeof cwd));
    static const char *const body =
        "description: \"the base\"\n"
        "duration: 2\n"
        "speed_window: [1.0, 1.5]\n"
        "parameters:\n"
        "  - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}\n"
        "  - {name: controllers.terms.gas_kf.kp, lower: 0.88, upper: 1.32, start: 1.1}\n"
        "objectives: [cot_metab, one_minus_mean_R]\n"
        "seed: 3\n";
    snprintf(base, sizeof base, "model: %s/data/models/gh2010.yaml\n%sgenerations: 1\n", cwd, body);
    put(f->dir, "b.yaml", base, b, sizeof b);
    put(f->dir, "d.yaml", "base: b.yaml\npopulation: 4\n", d, sizeof d);
    char *const run = args;
#define OPT(extra) snprintf(run, sizeof args, "optimize --study %s --workers 0 --quiet %s --out %s/r", \
                            d, extra, f->dir)
    OPT("");
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    /* the base's robust: entry is not part of the run: a resume chooses again */
    snprintf(base, sizeof base, "model: %s/data/models/gh2010.yaml\n%sgenerations: 1\n"
             "robust: {trials: 1, scale: 1.0e-9, candidates: 1}\n", cwd, body);
    put(f->dir, "b.yaml", base, b, sizeof b);
    OPT("--resume");
    if (hwt_run(args, out, sizeof out) != 0)
        fail_msg("resume after the base's robust: entry changed: %s", out);
    /* nor its budget, with --extend (one more generation) */
    snprintf(base, sizeof base, "model: %s/data/models/gh2010.yaml\n%sgenerations: 2\n", cwd, body);
    put(f->dir, "b.yaml", base, b, sizeof b);
    OPT("--resume --extend");
    if (hwt_run(args, out, sizeof out) != 0)
        fail_msg("extension after the base's generations: changed: %s", out);
    char ck[800];
    snprintf(ck, sizeof ck, "%s/r/checkpoint.txt", f->dir);
    assert_int_equal(hwt_checkpoint_generation(ck), 2);
    /* any other edit of the base is another run */
    char *desc = strstr(base, "the base");
    assert_non_null(desc);
    memcpy(desc, "THE base", 8);
    put(f->dir, "b.yaml", base, b, sizeof b);
    OPT("--resume");
    assert_int_equal(hwt_run(args, out, sizeof out), 1);
    if (!strstr(out, "belongs to another run") || !strstr(out, "hash: checkpoint '"))
        fail_msg("the resume after the base changed: %s", out);
#undef OPT
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_derived_is_the_flat_study, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_derived_errors, fixture_up, fixture_down),
        cmocka_unit_test_setup_teardown(test_resume_refuses_an_edited_base, fixture_up,
                                        fixture_down),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
