/* nsga2 checkpoints: a save/load round trip continues bit-identically; the identity a checkpoint
 * records (problem name, content hash, program, sizes, settings, operators, bounds, the caller's
 * fields) refuses a checkpoint of another run naming each entry that differs with both values, and an
 * old format-1 checkpoint with a message saying what to do; hw_nsga2_checkpoint_begin refuses to
 * overwrite an existing checkpoint unless forced; the budget: a resume keeps it, an extension raises
 * it to the state of a fresh run of the larger budget, neither may cut it; checkpoint_every / checkpoint_seconds; the hex-float
 * writer against printf's %a; the FNV-1a hash against its published test vectors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "nsga2/internal.h"
#include "nsga2/nsga2.h"
#include "test/util.h"

/* Checkpoint: save after 10 generations, load into a fresh run, continue to 25: bit-identical to an
 * uninterrupted 25-generation run; a save of the loaded state is byte-identical to the file. */
static void test_checkpoint_roundtrip(void **state)
{
    (void)state;
    hw_nsga2_bench b;
    char err[512], path[] = "/tmp/hw_nsga2_ckptXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    hw_nsga2_bench_init(&b, "BNH", 0, 0, err, sizeof err);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 24;
    c.max_evals = 0;
    c.generations = 25;
    c.seed = 99;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2_pop full;
    assert_int_equal(hw_nsga2_run(&c, &b.prob, &ev, &full, err, sizeof err), 0);
    hw_nsga2 *r1, *r2;
    assert_int_equal(hw_nsga2_create(&r1, &c, &b.prob, err, sizeof err), 0);
    for (int k = 0; k <= 10; k++)
        assert_int_equal(hw_nsga2_step(r1, &ev, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_generation(r1), 10);
    assert_int_equal(hw_nsga2_save_checkpoint(r1, path, err, sizeof err), 0);
    hw_nsga2_destroy(&r1);
    assert_null(r1);
    assert_int_equal(hw_nsga2_create(&r2, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_load_checkpoint(r2, path, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_generation(r2), 10);
    assert_int_equal(hw_nsga2_evals(r2), 11 * 24);
    char path2[600];
    snprintf(path2, sizeof path2, "%s.again", path);
    assert_int_equal(hw_nsga2_save_checkpoint(r2, path2, err, sizeof err), 0);
    size_t len1 = 0, len2 = 0;
    char *t1 = hwt_read_file(path, &len1), *t2 = hwt_read_file(path2, &len2);
    assert_non_null(t1);
    assert_non_null(t2);
    assert_int_equal(len1, len2);
    assert_memory_equal(t1, t2, len1); /* byte-identical */
    free(t1);
    free(t2);
    assert_int_equal(hw_nsga2_solve(r2, &ev, err, sizeof err), 0);
    const hw_nsga2_pop *p = hw_nsga2_population(r2);
    assert_int_equal(p->n, full.n);
    assert_memory_equal(p->x, full.x, sizeof(double) * (size_t)(p->n * p->nvar));
    assert_memory_equal(p->f, full.f, sizeof(double) * (size_t)(p->n * p->nobj));
    assert_memory_equal(p->g, full.g, sizeof(double) * (size_t)(p->n * p->ncon));
    assert_memory_equal(p->crowd, full.crowd, sizeof(double) * (size_t)p->n);
    /* a checkpoint of other settings or a damaged one is refused, and the run is left untouched */
    hw_nsga2 *r3;
    c.seed = 100;
    assert_int_equal(hw_nsga2_create(&r3, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_load_checkpoint(r3, path, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "belongs to another run: seed: checkpoint '99', this run '100'"));
    assert_int_equal(hw_nsga2_generation(r3), -1);
    FILE *fp = fopen(path, "r+");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    long size = ftell(fp);
    fclose(fp);
    assert_int_equal(truncate(path, size / 2), 0);
    c.seed = 99;
    hw_nsga2_destroy(&r3);
    assert_int_equal(hw_nsga2_create(&r3, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_load_checkpoint(r3, path, err, sizeof err), HW_ERR_PARSE);
    assert_true(strncmp(err, path, strlen(path)) == 0 && err[strlen(path)] == ':');
    assert_int_equal(hw_nsga2_generation(r3), -1);
    unlink(path);
    unlink(path2);
    assert_int_equal(hw_nsga2_load_checkpoint(r3, path, err, sizeof err), HW_ERR_IO);
    hw_nsga2_destroy(&r3);
    hw_nsga2_destroy(&r2);
    hw_nsga2_pop_deinit(&full);
}


/* A ZDT1 run of 4 generations checkpointed to path, with the given identity. */
static void zdt_checkpoint(const char *problem, const hw_nsga2_identity *id, const char *path)
{
    hw_nsga2_bench b;
    char err[512];
    assert_int_equal(hw_nsga2_bench_init(&b, problem, 0, 0, err, sizeof err), 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.max_evals = 0;
    c.generations = 4;
    c.identity = *id;
    c.checkpoint_path = path;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_solve(r, &ev, err, sizeof err), 0);
    hw_nsga2_destroy(&r);
}

/* Load path into a fresh run of problem/id: the status, message in err; the run stays untouched. */
static int try_load(const char *problem, const hw_nsga2_identity *id, const char *path, char *err, size_t errn)
{
    hw_nsga2_bench b;
    assert_int_equal(hw_nsga2_bench_init(&b, problem, 0, 0, err, errn), 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.max_evals = 0;
    c.generations = 4;
    c.identity = *id;
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, errn), 0);
    int st = hw_nsga2_load_checkpoint(r, path, err, errn);
    if (st != 0)
        assert_int_equal(hw_nsga2_generation(r), -1);
    else
        assert_int_equal(hw_nsga2_generation(r), 4);
    hw_nsga2_destroy(&r);
    return st;
}

static void expect_refusal(const char *problem, const hw_nsga2_identity *id, const char *path, const char *want)
{
    char err[1024];
    int st = try_load(problem, id, path, err, sizeof err);
    if (st != HW_ERR_INVALID || strstr(err, want) == NULL)
        fail_msg("status %d, message '%s', expected '%s'", st, err, want);
    assert_true(strncmp(err, path, strlen(path)) == 0);
}

/* ZDT1 and ZDT2 have the same sizes and bounds: only the identity tells their checkpoints apart. */
static void test_identity_mismatch(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_ident"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    const hw_nsga2_id_field f[2] = {{"model.file", "walker.yaml"}, {"duration", "20"}};
    hw_nsga2_identity id = {"ZDT1", UINT64_C(0x0123456789abcdef), "prog 1.0", f, 2, 0};
    zdt_checkpoint("ZDT1", &id, path);
    assert_int_equal(try_load("ZDT1", &id, path, err, sizeof err), 0);
    hw_nsga2_identity o = id;
    o.name = "ZDT2";
    expect_refusal("ZDT2", &o, path, "another run: name: checkpoint 'ZDT1', this run 'ZDT2'");
    o = id;
    o.hash = 0;
    expect_refusal("ZDT1", &o, path, "hash: checkpoint '0123456789abcdef', this run 'none'");
    o = id; /* an alternative hash accepts a checkpoint of the definition hashed the earlier way */
    o.hash = UINT64_C(0xfedcba9876543210);
    o.hash_alt = id.hash;
    assert_int_equal(try_load("ZDT1", &o, path, err, sizeof err), 0);
    o.hash_alt = UINT64_C(0x1111);
    expect_refusal("ZDT1", &o, path, "hash: checkpoint '0123456789abcdef', this run 'fedcba9876543210'");
    o = id;
    o.program = "prog 1.1";
    expect_refusal("ZDT1", &o, path, "program: checkpoint 'prog 1.0', this run 'prog 1.1'");
    /* a caller field changed, one missing on either side; several differences are all listed */
    const hw_nsga2_id_field g[2] = {{"model.file", "walker.yaml"}, {"duration", "10"}};
    o.program = id.program;
    o.fields = g;
    expect_refusal("ZDT1", &o, path, "duration: checkpoint '20', this run '10'");
    o.nfields = 1;
    expect_refusal("ZDT1", &o, path, "duration: checkpoint '20', not in this run");
    const hw_nsga2_id_field h[3] = {{"model.file", "walker.yaml"}, {"duration", "20"}, {"params", "p.yaml"}};
    o.fields = h;
    o.nfields = 3;
    o.name = "ZDT2";
    expect_refusal("ZDT2", &o, path, "name: checkpoint 'ZDT1', this run 'ZDT2'; params: not in the checkpoint, this run 'p.yaml'");
    /* long lists (30 bounds): the first item that differs, or the counts */
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    b.upper[17] = 2.0;
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.identity = id;
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_load_checkpoint(r, path, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "another run: upper item 18: checkpoint '1', this run '2'"));
    hw_nsga2_destroy(&r);
    hw_nsga2_bench_init(&b, "ZDT1", 0, 10, NULL, 0);
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_load_checkpoint(r, path, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "nvar: checkpoint '30', this run '10'; lower: checkpoint 30 items, this run 10"));
    hw_nsga2_destroy(&r);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* Settings the run records itself: sizes, operators, bounds (the first differing item is named). */
static void test_identity_run_entries(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_ident"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    hw_nsga2_identity id = {"p", 0, "t", NULL, 0, 0};
    double lo[3] = {0, -1, 0}, hi[3] = {1, 1, 2};
    hw_nsga2_problem prob = {3, 2, 0, lo, hi};
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 8;
    c.max_evals = 0;
    c.generations = 1;
    c.identity = id;
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_save_checkpoint(r, path, err, sizeof err), 0);
    hw_nsga2_destroy(&r);
    char *text = hwt_read_file(path, NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, "\nid lower 0 -1 0\nid upper 1 1 2\n"));
    assert_non_null(strstr(text, "\nid pc 0.9\nid eta_c 20\nid pm -1\nid eta_m 20\n"));
    free(text);
    struct {
        double hi1, pm;
        int pop, rank_select;
        const char *want;
    } cases[] = {
        {0.5, -1, 8, 0, "upper: checkpoint '1 1 2', this run '1 0.5 2'"},
        {1, 0.1, 8, 0, "pm: checkpoint '-1', this run '0.1'"},
        {1, -1, 10, 0, "population: checkpoint '8', this run '10'"},
        {1, -1, 8, 1, "select: checkpoint 'tournament', this run 'rank-tournament'"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        hi[1] = cases[k].hi1;
        c.pm = cases[k].pm;
        c.pop_size = cases[k].pop;
        c.ops.select = cases[k].rank_select ? hw_nsga2_select_rank_tournament : NULL;
        assert_int_equal(hw_nsga2_create(&r, &c, &prob, err, sizeof err), 0);
        int st = hw_nsga2_load_checkpoint(r, path, err, sizeof err);
        if (st != HW_ERR_INVALID || strstr(err, cases[k].want) == NULL)
            fail_msg("case %zu: status %d, '%s'", k, st, err);
        hw_nsga2_destroy(&r);
    }
    /* invalid identities are refused at creation */
    c = hw_nsga2_default_config();
    const hw_nsga2_id_field bad[3][1] = {{{"has space", "v"}}, {{"seed", "1"}}, {{"k", "line\nbreak"}}};
    const char *why[3] = {"must be", "records this entry itself", "control characters"};
    for (int k = 0; k < 3; k++) {
        c.identity.fields = bad[k];
        c.identity.nfields = 1;
        assert_int_equal(hw_nsga2_create(&r, &c, &prob, err, sizeof err), HW_ERR_INVALID);
        assert_null(r);
        assert_non_null(strstr(err, why[k]));
    }
    const hw_nsga2_id_field twice[2] = {{"k", "1"}, {"k", "2"}};
    c.identity.fields = twice;
    c.identity.nfields = 2;
    assert_int_equal(hw_nsga2_create(&r, &c, &prob, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "given twice"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* A format-1 checkpoint (no identity) is refused with what to do; a foreign file is a parse error. */
static void test_old_format_and_foreign_files(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_ident"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    hw_nsga2_identity id = {"ZDT1", 0, "", NULL, 0, 0};
    assert_int_equal(hwt_write_file(path, "hillwalk-nsga2-checkpoint 1\nsizes 12 30 2 0\nsettings 1 0x1.ccccccccccccdp-1 "
                                          "0x1.4p+4 -0x1p+0 0x1.4p+4\n"), 0);
    assert_int_equal(try_load("ZDT1", &id, path, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "format 1"));
    assert_non_null(strstr(err, "start the run again"));
    assert_int_equal(hwt_write_file(path, "hillwalk-nsga2-checkpoint 3\n"), 0);
    assert_int_equal(try_load("ZDT1", &id, path, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "format '3', this program reads format 2"));
    assert_int_equal(hwt_write_file(path, "generation 4\n"), 0);
    assert_int_equal(try_load("ZDT1", &id, path, err, sizeof err), HW_ERR_PARSE);
    assert_non_null(strstr(err, ":1: not an nsga2 checkpoint"));
    assert_int_equal(hwt_write_file(path, "hillwalk-nsga2-checkpoint 2\nid name\n"), 0);
    assert_int_equal(try_load("ZDT1", &id, path, err, sizeof err), HW_ERR_PARSE);
    assert_non_null(strstr(err, ":2: expected 'id <key> <value>'"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* A new run does not overwrite an existing checkpoint unless forced; resume needs one. */
static void test_checkpoint_begin(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_ident"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    hw_nsga2_identity id = {"ZDT1", 0, "", NULL, 0, 0};
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.max_evals = 0;
    c.generations = 4; /* zdt_checkpoint's budget */
    c.identity = id;
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_checkpoint_begin(r, path, 1, 0, err, sizeof err), HW_ERR_IO);
    assert_int_equal(hw_nsga2_checkpoint_begin(r, path, 0, 0, err, sizeof err), 0); /* nothing there */
    hw_nsga2_destroy(&r);
    zdt_checkpoint("ZDT1", &id, path);
    char *before = hwt_read_file(path, NULL);
    assert_non_null(before);
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_checkpoint_begin(r, path, 0, 0, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "already holds a checkpoint (run of 'ZDT1', generation 4)"));
    char *after = hwt_read_file(path, NULL);
    assert_string_equal(before, after); /* untouched */
    free(after);
    assert_int_equal(hw_nsga2_checkpoint_begin(r, path, 1, 0, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_generation(r), 4);
    hw_nsga2_destroy(&r);
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_checkpoint_begin(r, path, 0, 1, err, sizeof err), 0);
    assert_int_equal(access(path, F_OK), -1); /* forced: removed */
    assert_int_equal(hw_nsga2_generation(r), -1);
    hw_nsga2_destroy(&r);
    free(before);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* A ZDT1 run (population 12) of budget gens/evals: created, begun on path in mode; the status, the
 * message in err; the run in *out (NULL if it failed). */
static int begin_zdt(int gens, long evals, const char *path, int mode, hw_nsga2 **out, char *err, size_t errn)
{
    hw_nsga2_bench b;
    assert_int_equal(hw_nsga2_bench_init(&b, "ZDT1", 0, 0, err, errn), 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.generations = gens;
    c.max_evals = evals;
    c.identity = (hw_nsga2_identity){"ZDT1", 0, "t", NULL, 0, 0};
    assert_int_equal(hw_nsga2_create(out, &c, &b.prob, err, errn), 0);
    int st = hw_nsga2_checkpoint_begin(*out, path, mode, 0, err, errn);
    if (st != 0)
        hw_nsga2_destroy(out);
    return st;
}

static void expect_budget(int gens, long evals, const char *path, int mode, int want_st, const char *want)
{
    char err[1024];
    hw_nsga2 *r;
    int st = begin_zdt(gens, evals, path, mode, &r, err, sizeof err);
    if (st != want_st || (want && strstr(err, want) == NULL))
        fail_msg("budget %d/%ld mode %d: status %d '%s', expected %d '%s'", gens, evals, mode, st, st ? err : "",
                 want_st, want ? want : "");
    hw_nsga2_destroy(&r);
}

/* The budget in the checkpoint: a resume needs the same (by the last generation it allows: 4
 * generations or 60 evaluations of 12), an extension a larger one, which continues to the state of a
 * fresh run of that budget bit for bit; a budget below the checkpoint's, or below the generation it
 * has reached, is refused naming both; a checkpoint recording no budget takes any that covers it;
 * budget.csv notes an extension once. */
static void test_budget(void **state)
{
    (void)state;
    char dir[256], path[512], note[512], err[1024];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_budget"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    snprintf(note, sizeof note, "%s/budget.csv", dir);
    hw_nsga2_identity id = {"ZDT1", 0, "t", NULL, 0, 0};
    zdt_checkpoint("ZDT1", &id, path); /* 4 generations, population 12 */
    char *text = hwt_read_file(path, NULL);
    assert_non_null(strstr(text, "\nid generations 4\nid max_evals 0\n"));
    free(text);
    expect_budget(4, 0, path, HW_NSGA2_BEGIN_RESUME, 0, NULL);
    expect_budget(0, 60, path, HW_NSGA2_BEGIN_RESUME, 0, NULL); /* the same last generation */
    expect_budget(6, 0, path, HW_NSGA2_BEGIN_RESUME, HW_ERR_LIMIT,
                  "the checkpoint's budget is 4 generations, this run's 6 generations: a resume keeps the budget");
    expect_budget(3, 0, path, HW_NSGA2_BEGIN_EXTEND, HW_ERR_INVALID,
                  "the run has reached generation 4, beyond this run's budget of 3 generations");
    expect_budget(0, 59, path, HW_NSGA2_BEGIN_RESUME, HW_ERR_INVALID,
                  "beyond this run's budget of 59 evaluations (to generation 3)");
    /* the extension continues to the fresh run's state */
    hw_nsga2 *r;
    assert_int_equal(begin_zdt(7, 0, path, HW_NSGA2_BEGIN_EXTEND, &r, err, sizeof err), 0);
    int g0, g;
    long e0;
    assert_int_equal(hw_nsga2_extended_from(r, &g0, &e0, &g), 1);
    assert_true(g0 == 4 && e0 == 0 && g == 4);
    assert_int_equal(hw_nsga2_budget_note(r, note, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_budget_note(r, note, err, sizeof err), 0); /* begun again: no second row */
    text = hwt_read_file(note, NULL);
    assert_string_equal(text, "from_generation,generations,max_evals\n0,4,0\n4,7,0\n");
    free(text);
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_serial ser = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
    assert_int_equal(hw_nsga2_solve(r, &ev, err, sizeof err), 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = 12;
    c.generations = 7;
    c.max_evals = 0;
    hw_nsga2_pop full;
    assert_int_equal(hw_nsga2_run(&c, &b.prob, &ev, &full, err, sizeof err), 0);
    const hw_nsga2_pop *p = hw_nsga2_population(r);
    assert_int_equal(hw_nsga2_generation(r), 7);
    assert_memory_equal(p->x, full.x, sizeof(double) * (size_t)(p->n * p->nvar));
    assert_memory_equal(p->f, full.f, sizeof(double) * (size_t)(p->n * p->nobj));
    assert_memory_equal(p->crowd, full.crowd, sizeof(double) * (size_t)p->n);
    hw_nsga2_pop_deinit(&full);
    /* an unfinished run (budget 7 at generation 5): not cut to 6, a resume to 7 is no extension */
    hw_nsga2_destroy(&r);
    assert_int_equal(begin_zdt(7, 0, path, HW_NSGA2_BEGIN_EXTEND, &r, err, sizeof err), 0);
    for (int k = 0; k < 1; k++)
        assert_int_equal(hw_nsga2_step(r, &ev, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_save_checkpoint(r, path, err, sizeof err), 0);
    hw_nsga2_destroy(&r);
    expect_budget(6, 0, path, HW_NSGA2_BEGIN_EXTEND, HW_ERR_INVALID,
                  "the checkpoint's budget is 7 generations, this run's 6 generations: a budget can be extended");
    assert_int_equal(begin_zdt(7, 0, path, HW_NSGA2_BEGIN_EXTEND, &r, err, sizeof err), 0);
    assert_int_equal(hw_nsga2_extended_from(r, &g0, &e0, &g), 0);
    hw_nsga2_destroy(&r);
    /* a checkpoint without the budget entries (the nsga2 command's before they were recorded) */
    text = hwt_read_file(path, NULL);
    char *a = strstr(text, "id generations "), *z = strstr(text, "id name ");
    assert_true(a != NULL && z != NULL);
    char *after = strchr(strstr(a, "id max_evals "), '\n') + 1;
    memmove(a, after, strlen(after) + 1);
    assert_int_equal(hwt_write_file(path, text), 0);
    free(text);
    expect_budget(50, 0, path, HW_NSGA2_BEGIN_RESUME, 0, NULL);
    expect_budget(4, 0, path, HW_NSGA2_BEGIN_EXTEND, HW_ERR_INVALID, "reached generation 5");
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* FNV-1a 64 test vectors (Fowler, Noll, Vo: the reference test suite); a file hashes as its bytes. */
static void test_hash(void **state)
{
    (void)state;
    assert_true(hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, "", 0) == UINT64_C(0xcbf29ce484222325));
    assert_true(hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, "a", 1) == UINT64_C(0xaf63dc4c8601ec8c));
    assert_true(hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, "foobar", 6) == UINT64_C(0x85944171f73967e8));
    char dir[256], path[512], err[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_hash"), 0);
    snprintf(path, sizeof path, "%s/f", dir);
    assert_int_equal(hwt_write_file(path, "foobar"), 0);
    uint64_t h = HW_NSGA2_HASH_INIT;
    assert_int_equal(hw_nsga2_hash_file(path, &h, err, sizeof err), 0);
    assert_true(h == UINT64_C(0x85944171f73967e8));
    /* chaining: "foo" then "bar" is "foobar" */
    h = hw_nsga2_hash_bytes(hw_nsga2_hash_bytes(HW_NSGA2_HASH_INIT, "foo", 3), "bar", 3);
    assert_true(h == UINT64_C(0x85944171f73967e8));
    assert_int_equal(hw_nsga2_hash_file(dir, &h, err, sizeof err), HW_ERR_IO);
    assert_non_null(strstr(err, "not a regular file"));
    snprintf(path, sizeof path, "%s/missing", dir);
    assert_int_equal(hw_nsga2_hash_file(path, &h, err, sizeof err), HW_ERR_IO);
    assert_true(strncmp(err, path, strlen(path)) == 0);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* The checkpoint's own %a writer prints exactly what glibc's printf prints, for special values and
 * a million random bit patterns (every exponent, subnormals included). */
static void test_hex_format(void **state)
{
    (void)state;
    const double special[] = {0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 0.1, 1e300, -2.5e-300, 4.9406564584124654e-324,
                              2.2250738585072009e-308, 2.2250738585072014e-308, 1.7976931348623157e308,
                              (double)INFINITY, -(double)INFINITY, (double)NAN, -(double)NAN, HW_NSGA2_FAIL_F};
    char a[64], b[64];
    hw_nsga2_rng g;
    hw_nsga2_rng_seed(&g, 42);
    const int n = 1000000, ns = (int)(sizeof special / sizeof special[0]);
    for (int i = 0; i < ns + n; i++) {
        double v;
        if (i < ns)
            v = special[i];
        else {
            uint64_t u = hw_nsga2_rng_next(&g);
            if (i % 4 == 0)
                u &= ~(UINT64_C(0x7ff) << 52); /* subnormal or zero */
            else if (i % 4 == 1)
                u &= ~((UINT64_C(1) << 40) - 1); /* short mantissa: trailing zeros stripped */
            memcpy(&v, &u, sizeof v);
        }
        int k = hw_nsga2_fmt_hex(a, v);
        assert_true(k > 0 && k <= HW_NSGA2_HEX_MAX);
        a[k] = '\0';
        snprintf(b, sizeof b, "%a", v);
        if (strcmp(a, b) != 0)
            fail_msg("%d: wrote '%s', printf '%s'", i, a, b);
    }
}

/* checkpoint_every 3 over 10 generations writes after 0, 3, 6, 9 and 10 (the last); checkpoint_seconds
 * far in the future writes after the last only (not after generation 0: the run started less than
 * that ago); checkpoint_seconds of 1 ns after every generation, 0 included. */
static void test_checkpoint_schedule(void **state)
{
    (void)state;
    char dir[256], path[512], err[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "nsga2_sched"), 0);
    snprintf(path, sizeof path, "%s/ck.txt", dir);
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    for (int mode = 0; mode < 3; mode++) {
        hw_nsga2_config c = hw_nsga2_default_config();
        c.pop_size = 12;
        c.max_evals = 0;
        c.generations = 10;
        c.checkpoint_path = path;
        if (mode == 0)
            c.checkpoint_every = 3;
        else
            c.checkpoint_seconds = mode == 1 ? 1e6 : 1e-9;
        hw_nsga2 *r;
        assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), 0);
        unlink(path);
        int seen[11];
        for (int gen = 0; gen <= 10; gen++) {
            assert_int_equal(hw_nsga2_step(r, &ev, err, sizeof err), 0);
            seen[gen] = hwt_checkpoint_generation(path);
        }
        assert_true(hw_nsga2_done(r));
        const int want[3][11] = {{0, 0, 0, 3, 3, 3, 6, 6, 6, 9, 10},
                                 {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 10},
                                 {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
        for (int gen = 0; gen <= 10; gen++)
            if (seen[gen] != want[mode][gen])
                fail_msg("mode %d: after generation %d the checkpoint is of %d, expected %d", mode, gen, seen[gen],
                         want[mode][gen]);
        hw_nsga2_destroy(&r);
    }
    hw_nsga2_config c = hw_nsga2_default_config();
    c.checkpoint_seconds = NAN;
    hw_nsga2 *r;
    assert_int_equal(hw_nsga2_create(&r, &c, &b.prob, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "checkpoint_seconds"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_checkpoint_roundtrip),
        cmocka_unit_test(test_identity_mismatch),
        cmocka_unit_test(test_identity_run_entries),
        cmocka_unit_test(test_old_format_and_foreign_files),
        cmocka_unit_test(test_checkpoint_begin),
        cmocka_unit_test(test_budget),
        cmocka_unit_test(test_hex_format),
        cmocka_unit_test(test_checkpoint_schedule),
        cmocka_unit_test(test_hash),
    };
    return cmocka_run_group_tests_name("nsga2_ckpt", tests, NULL, NULL);
}
