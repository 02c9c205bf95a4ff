/* hillwalk — status strings, assertion handler, error formatting. */
#include "core/hw.h"

#include <math.h>
#include <stdint.h>
#include <string.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

const char *hw_status_string(int status)
{
    switch (status) {
#define HW_STATUS_CASE(name, value, text) \
    case value:                           \
        return text;
        HW_STATUS_LIST(HW_STATUS_CASE)
#undef HW_STATUS_CASE
    default:
        return "unknown status";
    }
}

void hw_assert_fail(const char *expr, const char *file, int line)
{
    fprintf(stderr, "hillwalk: assertion failed: %s (%s:%d)\n", expr, file, line);
    abort();
}

int hw_errorf(char *err, size_t n, int status, const char *fmt, ...)
{
    if (err != NULL && n > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return status;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
int hw_all_finite(const double *x, int n)
{
    /* isfinite(v) <=> the exponent bits are not all ones (IEEE 754 binary64), i.e. iff
     * (bits & EXP) + 2^52 leaves bit 63 clear.  An integer OR of that over the whole array, without
     * an early exit, vectorises with SSE2 alone (and, add, or; the -O2 cost model needs the pragma):
     * the integrator calls this on every state and derivative (2 x 48 values per RHS). */
    const uint64_t EXP = UINT64_C(0x7ff0000000000000), ONE = UINT64_C(0x0010000000000000);
    uint64_t acc = 0;
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &x[i], sizeof b);
        acc |= (b & EXP) + ONE;
    }
    return (acc >> 63) == 0;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
