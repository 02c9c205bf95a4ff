/* hillwalk — hw_fmt_g17: printf's "%.17g" of a double, byte for byte, without printf's
 * multiple-precision path for the common magnitudes (core/hw.h).
 *
 * |v| = m·2^e exactly (m < 2^53).  Seventeen significant digits are D = round(|v|·10^k) with
 * k = 16 − X and X the decimal exponent (10^16 <= D < 10^17).  For 0 <= k <= 27, |v|·10^k =
 * m·5^k·2^(k+e), and m·5^k < 2^53·2^63 fits 128 bits: D is its integer part after the shift by
 * k + e and the bits shifted out decide the rounding exactly — up above a half, down below, to the
 * even D at a half (round-to-nearest on the exact value, as printf in the default rounding mode).
 * X starts from the binary exponent b (2^b <= |v| < 2^(b+1)) as floor(b·log10 2), the true
 * exponent or one below, and is corrected until the unrounded digits have 17 places (10^X <= |v| <
 * 10^(X+1)); a rounding that carries to 10^17 moves X up by one (printf's exponent is that of the
 * rounded value).  Then %g's layout: fixed notation for −4 <= X < 17, else d.ddd…e±XX, trailing
 * zeros and a bare point removed; the digits are written two at a time.  Zeros and non-finite
 * values are spelled out as printf spells them ("-0", "-nan": the sign bit is printed); everything
 * else (|v| < 1e-11 or >= 1e17, and a compiler without 128-bit integers) goes to snprintf. */
#include "core/hw.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 hw_u128;

static const uint64_t pow5[28] = {
    1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull, 1953125ull, 9765625ull,
    48828125ull, 244140625ull, 1220703125ull, 6103515625ull, 30517578125ull, 152587890625ull,
    762939453125ull, 3814697265625ull, 19073486328125ull, 95367431640625ull, 476837158203125ull,
    2384185791015625ull, 11920928955078125ull, 59604644775390625ull, 298023223876953125ull,
    1490116119384765625ull, 7450580596923828125ull};

static const char DIGIT_PAIRS[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                     "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                     "8081828384858687888990919293949596979899";

/* The 8 decimal digits of v < 10^8 into d[0..7]. */
static inline void digits8(char *d, uint32_t v)
{
    const uint32_t a = v / 10000u, b = v % 10000u;
    memcpy(d, DIGIT_PAIRS + 2 * (a / 100u), 2);
    memcpy(d + 2, DIGIT_PAIRS + 2 * (a % 100u), 2);
    memcpy(d + 4, DIGIT_PAIRS + 2 * (b / 100u), 2);
    memcpy(d + 6, DIGIT_PAIRS + 2 * (b % 100u), 2);
}

/* F = floor(m·5^k·2^sh) and D = F rounded to nearest (ties to even) exactly; 0 if F does not fit
 * the method. */
static int digits17(uint64_t m, int k, int sh, uint64_t *F, uint64_t *D)
{
    hw_u128 p = (hw_u128)m * pow5[k];
    if (sh >= 0) {
        if (sh >= 64 || (p >> (64 - sh)) != 0)
            return 0;
        *F = *D = (uint64_t)(p << sh);
        return 1;
    }
    int s = -sh;
    if (s >= 127)
        return 0;
    hw_u128 q = p >> s, rem = p & ((((hw_u128)1) << s) - 1), half = ((hw_u128)1) << (s - 1);
    if ((q >> 64) != 0)
        return 0;
    *F = (uint64_t)q;
    if (rem > half || (rem == half && (q & 1)))
        q++;
    *D = (uint64_t)q;
    return 1;
}
#endif

int hw_fmt_g17(char *buf, double v)
{
    if (v == 0.0 || !isfinite(v)) {
        char *o = buf;
        if (signbit(v))
            *o++ = '-';
        const char *w = v == 0.0 ? "0" : isnan(v) ? "nan" : "inf";
        const size_t len = strlen(w);
        memcpy(o, w, len + 1);
        return (int)(o - buf) + (int)len;
    }
#if defined(__SIZEOF_INT128__)
    const double a = fabs(v);
    if (isfinite(v) && a >= 1e-11 && a < 1e17) {
        /* a = m·2^e from its bits (a normal number here), 2^b <= a < 2^(b+1) */
        uint64_t bits;
        memcpy(&bits, &a, sizeof bits);
        const int b = (int)(bits >> 52) - 1023, e = b - 52;
        const uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
        /* X from b·log10(2) (78913/2^18, floored): the true exponent or one below; corrected below */
        const long t = (long)b * 78913L;
        int X = (int)(t >= 0 ? t >> 18 : -((-t + (1L << 18) - 1) >> 18));
        for (int tries = 0; tries < 4; tries++) {
            int k = 16 - X;
            if (k < 0 || k > 27)
                break;
            uint64_t F, D;
            if (!digits17(m, k, k + e, &F, &D))
                break;
            /* X is right when the unrounded digits F have 17 places: 10^X <= |v| < 10^(X+1) */
            if (F >= 100000000000000000ull) {
                X++;
                continue;
            }
            if (F < 10000000000000000ull) {
                X--;
                continue;
            }
            if (D == 100000000000000000ull) { /* rounding carried: 1.0000000000000000e(X+1) */
                D = 10000000000000000ull;
                X++;
            }
            char d[17];
            const uint32_t hi9 = (uint32_t)(D / 100000000u);
            d[0] = (char)('0' + hi9 / 100000000u);
            digits8(d + 1, hi9 % 100000000u);
            digits8(d + 9, (uint32_t)(D % 100000000u));
            int nd = 17; /* significant digits left once trailing zeros go */
            while (nd > 1 && d[nd - 1] == '0')
                nd--;
            char *o = buf;
            if (v < 0)
                *o++ = '-';
            if (X >= -4 && X < 17) {
                /* fixed-size copies of all 17 digits (buf has room for them at every position
                 * used here), then the length advanced by what is kept */
                if (X >= 0) {
                    memcpy(o, d, sizeof d);
                    o += X + 1;
                    if (nd > X + 1) {
                        *o++ = '.';
                        memcpy(o, d + X + 1, (size_t)(nd - X - 1));
                        o += nd - X - 1;
                    }
                } else { /* "0." and -X - 1 zeros */
                    memcpy(o, "0.000", 5);
                    o += 1 - X;
                    memcpy(o, d, sizeof d);
                    o += nd;
                }
            } else {
                *o++ = d[0];
                if (nd > 1) {
                    *o++ = '.';
                    memcpy(o, d + 1, (size_t)nd - 1);
                    o += nd - 1;
                }
                int ax = X < 0 ? -X : X;
                *o++ = 'e';
                *o++ = X < 0 ? '-' : '+';
                if (ax >= 100)
                    *o++ = (char)('0' + ax / 100);
                *o++ = (char)('0' + ax / 10 % 10);
                *o++ = (char)('0' + ax % 10);
            }
            *o = '\0';
            return (int)(o - buf);
        }
    }
#endif
    return snprintf(buf, HW_FMT_G17_MAX, "%.17g", v);
}

/* %.2f: t = |v|·100 is hi + lo exactly (hi the rounded product, lo = fma(|v|, 100, −hi) its exact
 * error, |lo| <= ulp(hi)/2).  For hi < 2^52 the fraction x = hi − floor(hi) is exact and a multiple
 * of ulp(hi) (or hi itself below 1), so x > 1/2 and x < 1/2 decide the rounding whatever lo is; at
 * x = 1/2 the sign of lo does, and lo = 0 is a tie, to the even integer (printf rounds the exact
 * value to nearest, ties to even).  The sign is printed for every negative v, −0 included
 * ("-0.00", as printf). */
int hw_fmt_f2(char *buf, double v)
{
    const double a = fabs(v);
    if (a < 1e13) {
        const double hi = a * 100.0, lo = fma(a, 100.0, -hi), fl = floor(hi), x = hi - fl;
        uint64_t n = (uint64_t)fl;
        if (x > 0.5 || (x == 0.5 && (lo > 0.0 || (lo == 0.0 && (n & 1)))))
            n++;
        char tmp[24], *o = buf;
        int len = 0;
        uint64_t ip = n / 100;
        do {
            tmp[len++] = (char)('0' + ip % 10);
            ip /= 10;
        } while (ip > 0);
        if (signbit(v))
            *o++ = '-';
        while (len > 0)
            *o++ = tmp[--len];
        *o++ = '.';
        *o++ = (char)('0' + n / 10 % 10);
        *o++ = (char)('0' + n % 10);
        *o = '\0';
        return (int)(o - buf);
    }
    return snprintf(buf, HW_FMT_F2_MAX, "%.2f", v);
}
