/* report/json: the streaming JSON writer.  Exact layout of a small document, non-finite numbers as
 * null, %.17g round trip, string escaping, misuse errors, I/O errors, and the project's own strict
 * reader (hw_report_build) accepting what the writer produces. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/hw.h"
#include "report/json.h"
#include "report/report.h"
#include "test/util.h"

/* A writer on a memory stream; *buf gets the text after fclose. */
typedef struct mem {
    char *buf;
    size_t len;
    FILE *f;
} mem;

static void mem_open(mem *m)
{
    m->buf = NULL;
    m->len = 0;
    m->f = open_memstream(&m->buf, &m->len);
    assert_non_null(m->f);
}

static void mem_close(mem *m) { assert_int_equal(fclose(m->f), 0); }

static void test_layout(void **state)
{
    (void)state;
    mem m;
    mem_open(&m);
    hw_json j;
    hw_json_init(&j, m.f);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "name", "x");
    hw_json_object(&j, "inner", 0);
    hw_json_int(&j, "a", -3);
    hw_json_fixed(&j, "b", 1.0 / 3.0, 4);
    hw_json_sig(&j, "c", 123456.789, 4);
    hw_json_end(&j);
    hw_json_array(&j, "list", 1);
    hw_json_bool(&j, NULL, 1);
    hw_json_null(&j, NULL);
    hw_json_object(&j, NULL, 0);
    hw_json_end(&j);
    hw_json_end(&j);
    hw_json_array(&j, "empty", 1);
    hw_json_end(&j);
    hw_json_uint(&j, "seed", 18446744073709551615ull);
    hw_json_end(&j);
    assert_int_equal(hw_json_finish(&j), 0);
    mem_close(&m);
    const char *expect = "{\n"
                         "  \"name\": \"x\",\n"
                         "  \"inner\": {\"a\": -3, \"b\": 0.3333, \"c\": 1.235e+05},\n"
                         "  \"list\": [\n"
                         "    true,\n"
                         "    null,\n"
                         "    {}\n"
                         "  ],\n"
                         "  \"empty\": [],\n"
                         "  \"seed\": 18446744073709551615\n"
                         "}\n";
    assert_string_equal(m.buf, expect);
    free(m.buf);
}

static void test_numbers_nonfinite_and_round_trip(void **state)
{
    (void)state;
    const double v[] = {0.1, 1.0 / 3.0, -2.5e-300, DBL_MAX, DBL_MIN, 4.9e-324, -0.0, 1e22, 123.0};
    const int nv = (int)(sizeof v / sizeof v[0]);
    mem m;
    mem_open(&m);
    hw_json j;
    hw_json_init(&j, m.f);
    hw_json_array(&j, NULL, 0);
    for (int i = 0; i < nv; i++)
        hw_json_num(&j, NULL, v[i]);
    hw_json_num(&j, NULL, (double)NAN);
    hw_json_num(&j, NULL, (double)INFINITY);
    hw_json_fixed(&j, NULL, -(double)INFINITY, 3);
    hw_json_sig(&j, NULL, (double)NAN, 6);
    hw_json_end(&j);
    assert_int_equal(hw_json_finish(&j), 0);
    mem_close(&m);
    /* invalid JSON tokens must never appear */
    assert_null(strstr(m.buf, "nan"));
    assert_null(strstr(m.buf, "inf"));
    /* parse back: every finite value exactly (%.17g is enough digits for any double), then 4 nulls */
    const char *p = m.buf;
    assert_int_equal(*p++, '[');
    for (int i = 0; i < nv; i++) {
        char *e = NULL;
        double x = strtod(p, &e);
        assert_true(e != p);
        assert_memory_equal(&x, &v[i], sizeof x); /* bit-exact, sign of -0 included */
        p = e;
        assert_true(strncmp(p, ", ", 2) == 0);
        p += 2;
    }
    assert_string_equal(p, "null, null, null, null]\n");
    free(m.buf);
}

static void test_string_escaping(void **state)
{
    (void)state;
    mem m;
    mem_open(&m);
    hw_json j;
    hw_json_init(&j, m.f);
    hw_json_object(&j, NULL, 0);
    hw_json_str(&j, "k\"ey", "a\"b\\c\nd\te\x01" "f\x7f" "g \xc2\xb2");
    hw_json_str(&j, "none", NULL);
    hw_json_end(&j);
    assert_int_equal(hw_json_finish(&j), 0);
    mem_close(&m);
    assert_string_equal(m.buf, "{\"k\\\"ey\": \"a\\\"b\\\\c\\nd\\te\\u0001f\\u007fg \xc2\xb2\", \"none\": null}\n");
    free(m.buf);
}

/* Each misuse must be reported by hw_json_finish as HW_ERR_INVALID. */
static void test_misuse(void **state)
{
    (void)state;
    for (int c = 0; c < 7; c++) {
        mem m;
        mem_open(&m);
        hw_json j;
        hw_json_init(&j, m.f);
        switch (c) {
        case 0: /* key inside an array */
            hw_json_array(&j, NULL, 0);
            hw_json_int(&j, "k", 1);
            hw_json_end(&j);
            break;
        case 1: /* member of an object without a key */
            hw_json_object(&j, NULL, 0);
            hw_json_int(&j, NULL, 1);
            hw_json_end(&j);
            break;
        case 2: /* unclosed */
            hw_json_object(&j, NULL, 0);
            break;
        case 3: /* one end too many */
            hw_json_object(&j, NULL, 0);
            hw_json_end(&j);
            hw_json_end(&j);
            break;
        case 4: /* two top-level values */
            hw_json_int(&j, NULL, 1);
            hw_json_int(&j, NULL, 2);
            break;
        case 5: /* nothing written */
            break;
        case 6: /* nesting deeper than HW_JSON_MAX_DEPTH */
            for (int d = 0; d <= HW_JSON_MAX_DEPTH; d++)
                hw_json_array(&j, NULL, 0);
            for (int d = 0; d <= HW_JSON_MAX_DEPTH; d++)
                hw_json_end(&j);
            break;
        }
        assert_int_equal(hw_json_finish(&j), HW_ERR_INVALID);
        mem_close(&m);
        free(m.buf);
    }
}

static void test_io_error(void **state)
{
    (void)state;
    FILE *f = fopen("Makefile", "r"); /* writing to a read-only stream fails at once */
    assert_non_null(f);
    hw_json j;
    hw_json_init(&j, f);
    hw_json_object(&j, NULL, 1);
    hw_json_int(&j, "a", 1);
    hw_json_end(&j);
    assert_int_equal(hw_json_finish(&j), HW_ERR_IO);
    fclose(f);
}

/* The strict reader of report/report.c (rejects nan, needs balanced, well-formed JSON) accepts a
 * summary written by the writer, nulls and escaped strings included. */
static void test_report_reads_it(void **state)
{
    (void)state;
    char dir[256], path[320], err[512] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "json"), 0);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    hw_json j;
    hw_json_init(&j, f);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "message", "quote \" backslash \\ tab \t <tag> & more");
    hw_json_num(&j, "nan_value", (double)NAN);
    hw_json_object(&j, "nested", 0);
    hw_json_fixed(&j, "x", 1.5, 2);
    hw_json_array(&j, "v", 0);
    hw_json_num(&j, NULL, 1);
    hw_json_num(&j, NULL, (double)INFINITY);
    hw_json_end(&j);
    hw_json_end(&j);
    hw_json_end(&j);
    assert_int_equal(hw_json_finish(&j), 0);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(hw_report_build(dir, NULL, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/report.html", dir);
    assert_true(hwt_count_in_file(path, "nested.x", NULL) >= 1);
    assert_true(hwt_count_in_file(path, "&lt;tag&gt;", NULL) >= 1);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_numbers_nonfinite_and_round_trip),
        cmocka_unit_test(test_string_escaping),
        cmocka_unit_test(test_misuse),
        cmocka_unit_test(test_io_error),
        cmocka_unit_test(test_report_reads_it),
    };
    return cmocka_run_group_tests_name("json", tests, NULL, NULL);
}
