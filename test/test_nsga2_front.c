/* The feasible first front a run computes from its ranks equals hw_nsga2_front_indices's, and
 * hw_nsga2_front_load reads every number as strtod does, bit for bit: its quick path for plain
 * decimals (up to 19 digits, exponents within ±22) and strtod for the rest.  Random decimals of 1
 * to 25 digits with and without exponents, signs and leading zeros; integers about 2^53, the
 * limits of the quick path, hex and other spellings; written with blanks, tabs and CRLF.  The
 * progress hypervolume comes at the generations hv_every names (the last only when negative). */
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

#include "nsga2/nsga2.h"

/* One run of cfg on the benchmark b, evaluated in this process. */
static void run_serial(const hw_nsga2_config *cfg, hw_nsga2_bench *b)
{
    char err[256];
    hw_nsga2_serial ser = {hw_nsga2_bench_eval, b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
    hw_nsga2_pop pop;
    memset(&pop, 0, sizeof pop);
    if (hw_nsga2_run(cfg, &b->prob, &ev, &pop, err, sizeof err) != 0)
        fail_msg("hw_nsga2_run: %s", err);
    hw_nsga2_pop_deinit(&pop);
}

static uint64_t rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* one random number's text into b */
static void random_number(uint64_t *s, char *b, size_t n)
{
    char digits[32];
    int nd = 1 + (int)(rng(s) % 25), point = (int)(rng(s) % (unsigned)(nd + 1));
    for (int i = 0; i < nd; i++)
        digits[i] = (char)('0' + rng(s) % 10);
    if (rng(s) % 4 == 0)
        digits[0] = '0'; /* leading zeros */
    int len = snprintf(b, n, "%s%.*s%s%.*s", rng(s) % 3 == 0 ? "-" : (rng(s) % 5 == 0 ? "+" : ""), point, digits,
                       point < nd || rng(s) % 2 ? "." : "", nd - point, digits + point);
    if (rng(s) % 2)
        snprintf(b + len, n - (size_t)len, "e%s%d", rng(s) % 2 ? "-" : (rng(s) % 2 ? "+" : ""),
                 (int)(rng(s) % 40));
}

static void test_numbers_as_strtod(void **state)
{
    (void)state;
    static const char *fixed[] = {"0", "-0", "0.5", "9007199254740993", "9007199254740992", "1e22", "1e23",
                                  "1.5e-22", "2.2250738585072014e-308",
                                  "1.7976931348623157e308", "0x1.8p1", "0.1", "0.968377", "1e-5", ".5", "5.",
                                  "123456789012345678", "1234567890123456789", "12345678901234567890",
                                  "0.30000000000000004", "2.675", "1.00000000000000011102230246251565"};
    const int nfixed = (int)(sizeof fixed / sizeof *fixed), nrand = 40000, total = nfixed + nrand;
    char path[] = "/tmp/test_nsga2_front.XXXXXX", (*text)[64] = malloc(sizeof *text * (size_t)total);
    assert_non_null(text);
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    uint64_t s = 0x853c49e6748fea9bull;
    for (int i = 0; i < total; i++) {
        if (i < nfixed)
            snprintf(text[i], sizeof text[i], "%s", fixed[i]);
        else
            random_number(&s, text[i], sizeof text[i]);
        if (i % 2 == 1) /* two numbers a line, separated and ended variously */
            fprintf(fp, "%s%s%s%s", text[i - 1], i % 6 == 1 ? "\t" : " ", text[i], i % 10 == 3 ? " \r\n" : "\n");
    }
    fclose(fp);
    double *f = NULL;
    int n = 0;
    char err[512];
    int st = hw_nsga2_front_load(path, 2, &f, &n, err, sizeof err);
    if (st != 0)
        print_message("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(n, total / 2);
    int bad = 0;
    for (int i = 0; i < 2 * n; i++) {
        double want = strtod(text[i], NULL);
        if (memcmp(&want, &f[i], sizeof want) != 0 && bad++ < 5)
            print_message("'%s': read %a, strtod %a\n", text[i], f[i], want);
    }
    unlink(path);
    free(f);
    free(text);
    assert_int_equal(bad, 0);
}

typedef struct front_check {
    int gens, fronts;
} front_check;

/* The front the run hands on_generation (from its survival's ranks) against
 * hw_nsga2_front_indices (a new sort of the feasible members). */
static int check_front(void *ctx, const hw_nsga2_progress *p)
{
    front_check *c = ctx;
    int *idx = NULL, k = hw_nsga2_front_indices(p->pop, &idx);
    assert_non_null(p->front);
    assert_int_equal(p->nfront_distinct, k);
    if (k > 0)
        assert_memory_equal(p->front, idx, sizeof *idx * (size_t)k);
    free(idx);
    c->gens++;
    c->fronts += k;
    return 0;
}

/* Every generation of unconstrained and constrained problems, two and three objectives, small
 * populations with many ties and larger ones, the front from the ranks is the sorted one. */
static void test_front_from_ranks(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        int nobj, pop, gens;
    } cases[] = {{"ZDT1", 0, 100, 40}, {"ZDT3", 0, 40, 60}, {"ZDT4", 0, 24, 40}, {"TNK", 0, 60, 40},
                 {"OSY", 0, 100, 40},  {"CONSTR", 0, 20, 50}, {"DTLZ2", 3, 60, 30}, {"DTLZ7", 0, 400, 10}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        hw_nsga2_bench b;
        char err[256];
        assert_int_equal(hw_nsga2_bench_init(&b, cases[i].name, cases[i].nobj, 0, err, sizeof err), 0);
        double ref[3] = {1e9, 1e9, 1e9};
        hw_nsga2_config cfg = hw_nsga2_default_config();
        cfg.pop_size = cases[i].pop;
        cfg.generations = cases[i].gens;
        cfg.max_evals = 0;
        cfg.seed = 3 + i;
        cfg.hv_ref = ref;
        cfg.hv_every = 1;
        front_check c = {0, 0};
        cfg.on_generation = check_front;
        cfg.on_generation_ctx = &c;
        run_serial(&cfg, &b);
        assert_int_equal(c.gens, cases[i].gens + 1);
        assert_true(c.fronts > 0);
    }
}

/* hv_every: which generations the callback sees a hypervolume (and its front) at */
typedef struct hv_seen {
    int n;
    int gen[64];
} hv_seen;

static int record_hv(void *ctx, const hw_nsga2_progress *p)
{
    hv_seen *s = ctx;
    assert_int_equal(isnan(p->hv), p->front == NULL);
    if (!isnan(p->hv) && s->n < 64)
        s->gen[s->n++] = p->generation;
    return 0;
}

/* 3: generations 0, 3, 6, 9 and the last (10); 0 and 1: every generation; < 0: the last only */
static void test_hv_every(void **state)
{
    (void)state;
    static const struct {
        int every, n, gens[11];
    } cases[] = {{3, 5, {0, 3, 6, 9, 10}}, {0, 11, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
                 {1, 11, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}}, {-1, 1, {10}}, {20, 2, {0, 10}}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        hw_nsga2_bench b;
        char err[256];
        assert_int_equal(hw_nsga2_bench_init(&b, "ZDT1", 0, 0, err, sizeof err), 0);
        double ref[2] = {1.0, 1.0};
        hw_nsga2_config cfg = hw_nsga2_default_config();
        cfg.pop_size = 20;
        cfg.generations = 10;
        cfg.max_evals = 0;
        cfg.hv_ref = ref;
        cfg.hv_every = cases[i].every;
        hv_seen s = {0, {0}};
        cfg.on_generation = record_hv;
        cfg.on_generation_ctx = &s;
        run_serial(&cfg, &b);
        assert_int_equal(s.n, cases[i].n);
        assert_memory_equal(s.gen, cases[i].gens, sizeof(int) * (size_t)s.n);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers_as_strtod),
        cmocka_unit_test(test_front_from_ranks),
        cmocka_unit_test(test_hv_every),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
