/* hw_fmt_g17 and hw_fmt_f2 (core/numfmt.c) against snprintf byte for byte.  %.17g: random bit patterns over every
 * exponent, log-uniform magnitudes over and around the exact path's range, decimal boundaries
 * (powers of ten and their neighbours, values whose 17th digit rounds a carry through), exact
 * halves (small integers + 0.5 scaled by powers of two, where the round-to-even tie decides),
 * integers, and the special values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/hw.h"

static uint64_t rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static long mismatches;

static void check(double v)
{
    char a[HW_FMT_G17_MAX], b[64];
    int n = hw_fmt_g17(a, v);
    snprintf(b, sizeof b, "%.17g", v);
    if (strcmp(a, b) != 0 || n != (int)strlen(b)) {
        if (mismatches++ < 10)
            print_message("mismatch for %a: '%s' against printf '%s'\n", v, a, b);
    }
}

static void test_against_printf(void **state)
{
    (void)state;
    uint64_t s = 0x9e3779b97f4a7c15ull;
    for (int i = 0; i < 300000; i++) { /* every bit pattern */
        uint64_t u = rng(&s);
        double v;
        memcpy(&v, &u, sizeof v);
        check(v);
    }
    for (int i = 0; i < 1000000; i++) { /* log-uniform over 1e-14 .. 1e19, both signs */
        double x = -14.0 + 33.0 * (double)(rng(&s) >> 11) * 0x1p-53;
        double v = pow(10.0, x);
        check(rng(&s) & 1 ? -v : v);
    }
    for (int p = -13; p <= 18; p++) { /* powers of ten and their neighbours, carries at digit 17 */
        double t = pow(10.0, p);
        double w = t;
        for (int k = 0; k < 40; k++) {
            check(w);
            check(-w);
            w = nextafter(w, 0.0);
        }
        w = t;
        for (int k = 0; k < 40; k++) {
            check(w);
            w = nextafter(w, INFINITY);
        }
        check(t * 9.99999999999999999);
        check(t * 0.999999999999999944);
    }
    for (int e = -40; e <= 30; e++) /* exact halves: ties at the 17th digit for small k */
        for (int j = 0; j < 200; j++)
            check(ldexp((double)j + 0.5, e));
    for (int i = 0; i < 100000; i++) { /* integers up to 2^53 and beyond */
        check((double)(rng(&s) >> (11 + i % 40)));
        check((double)(rng(&s) >> 1));
    }
    const double special[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, 1e-11, 1e17, 0.1, 0.2, 0.3, 1.0 / 3.0,
                              2.0 / 3.0, 0.5, 1.0, 9007199254740993.0, 4.9406564584124654e-324,
                              2.2250738585072014e-308, 1.7976931348623157e308, 123456789.125, 1e-5, 1e-4};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        check(special[i]);
    assert_int_equal(mismatches, 0);
}

static void check_f2(double v)
{
    char a[HW_FMT_F2_MAX], b[HW_FMT_F2_MAX];
    int n = hw_fmt_f2(a, v);
    snprintf(b, sizeof b, "%.2f", v);
    if (strcmp(a, b) != 0 || n != (int)strlen(b)) {
        if (mismatches++ < 10)
            print_message("%%.2f mismatch for %a: '%s' against printf '%s'\n", v, a, b);
    }
}

/* hw_fmt_f2 against snprintf("%.2f"): random bit patterns, log-uniform magnitudes over and around
 * the exact path's range, the figures' coordinate range, the halves of a cent exactly representable
 * (ties, to even) and their neighbours, decimal cents (not exact in binary), and special values. */
static void test_f2_against_printf(void **state)
{
    (void)state;
    mismatches = 0;
    uint64_t s = 0x2545f4914f6cdd1dull;
    for (int i = 0; i < 300000; i++) {
        uint64_t u = rng(&s);
        double v;
        memcpy(&v, &u, sizeof v);
        check_f2(v);
    }
    for (int i = 0; i < 1000000; i++) { /* log-uniform over 1e-6 .. 1e15, both signs */
        double v = pow(10.0, -6.0 + 21.0 * (double)(rng(&s) >> 11) * 0x1p-53);
        check_f2(rng(&s) & 1 ? -v : v);
    }
    for (int i = 0; i < 300000; i++) /* SVG coordinates */
        check_f2(-100.0 + 1200.0 * (double)(rng(&s) >> 11) * 0x1p-53);
    for (int e = -12; e <= 40; e++) /* (j + 1/2) * 2^e: halves of a cent where they are exact */
        for (int j = 0; j < 400; j++) {
            double t = ldexp((double)j + 0.5, e);
            check_f2(t);
            check_f2(-t);
            check_f2(nextafter(t, 0.0));
            check_f2(nextafter(t, INFINITY));
        }
    for (int j = 0; j < 200000; j++) { /* j/1000 and j/200: the decimal halves, near ties */
        check_f2(j / 1000.0);
        check_f2(j / 200.0);
        check_f2(-j / 200.0);
    }
    const double special[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, 0.005, 0.015, 0.125, 0.375, 2.675, 1.005,
                              -0.001, -0.004999, 1e13, nextafter(1e13, 0.0), 9.995, 99.995, 4503599627370495.5};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        check_f2(special[i]);
    assert_int_equal(mismatches, 0);
}

/* hw_fmt_long against printf's "%ld": the extremes, every power of ten and its neighbours, and a
 * deterministic spread of values of every length and sign. */
static void check_long(long v)
{
    char want[32], got[HW_FMT_LONG_MAX + 1];
    int nw = snprintf(want, sizeof want, "%ld", v);
    int ng = hw_fmt_long(got, v);
    got[ng] = 0;
    if (ng != nw || strcmp(got, want) != 0)
        fail_msg("hw_fmt_long(%s) gave '%s'", want, got);
}

static void test_long_against_printf(void **state)
{
    (void)state;
    check_long(LONG_MIN);
    check_long(LONG_MAX);
    check_long(0);
    for (long p = 1; p <= LONG_MAX / 10; p *= 10)
        for (long d = -1; d <= 1; d++) {
            check_long(p + d);
            check_long(-(p + d));
        }
    uint64_t x = 0x9e3779b97f4a7c15u;
    for (int i = 0; i < 200000; i++) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        check_long((long)(x >> (1 + i % 63)) * (i % 2 ? -1 : 1)); /* |v| < 2^63 */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_printf),
        cmocka_unit_test(test_f2_against_printf),
        cmocka_unit_test(test_long_against_printf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
