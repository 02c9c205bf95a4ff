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

int hw_all_finite(const double *x, int n)
{
    /* isfinite(v) <=> the exponent bits are not all ones (IEEE 754 binary64).  Testing the bits
     * with an integer OR over the whole array, without an early exit, lets the compiler vectorise
     * the loop: the integrator calls this on every state and derivative (2 x 48 values per RHS). */
    const uint64_t EXP = UINT64_C(0x7ff0000000000000);
    uint64_t bad = 0;
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &x[i], sizeof b);
        bad |= (uint64_t)((b & EXP) == EXP);
    }
    return bad == 0;
}
