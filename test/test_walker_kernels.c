/* Small kernels of the walker's right-hand side against their straightforward forms:
 * hw_walker_all_finite (branch-free) against hw_all_finite. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "core/hw.h"
#include "model/walker.h"

/* Random bit patterns (every exponent, so NaNs, infinities and subnormals occur) and the special
 * values, at every position of arrays of length 0..70: the answers must agree exactly.  One
 * non-finite element anywhere must make both 0, so the check can fail. */
static void test_all_finite_matches(void **state)
{
    (void)state;
    uint64_t r = 2024;
    const double special[] = {0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 2.2250738585072014e-308,
                              1.7976931348623157e308, -1.7976931348623157e308, INFINITY, -INFINITY, NAN,
                              -NAN};
    const int nsp = (int)(sizeof special / sizeof special[0]);
    long zeros = 0, ones = 0;
    for (int it = 0; it < 20000; it++) {
        double x[70];
        const int n = it % 71;
        for (int i = 0; i < n; i++) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            if (it % 3 == 0) { /* mostly finite arrays with one special value */
                x[i] = (double)(r >> 11) * 0x1.0p-53 - 0.5;
            } else {
                uint64_t b = r ^ (r >> 29);
                if ((it % 3) == 1) b &= ~0x4000000000000000ull; /* exponents < 1024: finite */
                memcpy(&x[i], &b, sizeof b);
            }
        }
        if (n > 0 && it % 3 == 0) x[(it / 3) % n] = special[(it / 7) % nsp];
        const int want = hw_all_finite(x, n), got = hw_walker_all_finite(x, n);
        assert_int_equal(got, want);
        zeros += want == 0;
        ones += want == 1;
    }
    assert_true(zeros > 1000 && ones > 1000);
    for (int k = 0; k < nsp; k++)
        for (int pos = 0; pos < 48; pos++) {
            double x[48];
            for (int i = 0; i < 48; i++) x[i] = 0.25 * i;
            x[pos] = special[k];
            assert_int_equal(hw_walker_all_finite(x, 48), isfinite(special[k]) ? 1 : 0);
            assert_int_equal(hw_walker_all_finite(x, 48), hw_all_finite(x, 48));
        }
    assert_int_equal(hw_walker_all_finite(special, 0), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_finite_matches),
    };
    return cmocka_run_group_tests_name("walker_kernels", tests, NULL, NULL);
}
