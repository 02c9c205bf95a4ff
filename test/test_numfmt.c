/* hw_fmt_g17 (core/numfmt.c) against snprintf("%.17g") byte for byte: random bit patterns over every
 * exponent, log-uniform magnitudes over and around the exact path's range, decimal boundaries
 * (powers of ten and their neighbours, values whose 17th digit rounds a carry through), exact
 * halves (small integers + 0.5 scaled by powers of two, where the round-to-even tie decides),
 * integers, and the special values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_printf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
