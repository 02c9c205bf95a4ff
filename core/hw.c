/* hillwalk — status strings, assertion handler, error formatting. */
#define _XOPEN_SOURCE 700 /* nftw */
#include "core/hw.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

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
        hw_text_sanitize(err);
    }
    return status;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("tree-loop-vectorize", "vect-cost-model=dynamic")
#endif
/* (x86-64 with GCC: a copy for AVX2 too, chosen at load time by the processor; integer operations
 * only, so both copies answer alike) */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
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

FILE *hw_input_open(const char *path, size_t max, const char *what, char *err, size_t n)
{
    if (max == 0)
        max = HW_INPUT_MAX;
    if (what == NULL)
        what = "input file";
    if (path == NULL || path[0] == '\0') {
        hw_errorf(err, n, HW_ERR_INVALID, "no %s name given", what);
        return NULL;
    }
    /* O_NONBLOCK: opening a FIFO without a writer must not wait; a regular file ignores the flag */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        hw_errorf(err, n, HW_ERR_IO, "%s: cannot read %s: %s", path, what, strerror(errno));
        return NULL;
    }
    struct stat sb;
    const char *why = NULL;
    char size_msg[160];
    if (fstat(fd, &sb) != 0)
        why = strerror(errno);
    else if (S_ISDIR(sb.st_mode))
        why = "is a directory";
    else if (!S_ISREG(sb.st_mode))
        why = S_ISFIFO(sb.st_mode) ? "is a FIFO" : S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) ? "is a device" : "is not a regular file";
    else if ((unsigned long long)sb.st_size > (unsigned long long)max) {
        snprintf(size_msg, sizeof size_msg, "%lld bytes, more than the limit of %zu bytes",
                 (long long)sb.st_size, max);
        why = size_msg;
    }
    if (why != NULL) {
        close(fd);
        hw_errorf(err, n, HW_ERR_IO, "%s: %s %s; expected a regular file of at most %zu bytes", path,
                  what, why, max);
        return NULL;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "rb");
    if (f == NULL) {
        close(fd);
        hw_errorf(err, n, HW_ERR_NOMEM, "%s: cannot open %s: %s", path, what, strerror(errno));
    }
    return f;
}

int hw_input_read(const char *path, size_t max, const char *what, char **buf, size_t *len, char *err,
                  size_t n)
{
    *buf = NULL;
    *len = 0;
    if (max == 0)
        max = HW_INPUT_MAX;
    FILE *f = hw_input_open(path, max, what, err, n);
    if (f == NULL)
        return HW_ERR_IO;
    size_t cap = 1 << 14, used = 0;
    char *b = malloc(cap);
    int st = b ? HW_OK : HW_ERR_NOMEM;
    while (st == HW_OK) {
        if (used + 1 >= cap) {
            char *nb = realloc(b, cap * 2);
            if (nb == NULL) {
                st = HW_ERR_NOMEM;
                break;
            }
            b = nb;
            cap *= 2;
        }
        size_t got = fread(b + used, 1, cap - used - 1, f);
        used += got;
        if (used > max) /* grew after the check: still bounded */
            st = HW_ERR_LIMIT;
        if (got == 0)
            break;
    }
    if (st == HW_OK && ferror(f))
        st = HW_ERR_IO;
    fclose(f);
    if (st != HW_OK) {
        free(b);
        if (st == HW_ERR_NOMEM)
            return hw_errorf(err, n, st, "%s: out of memory reading %s", path, what ? what : "it");
        if (st == HW_ERR_LIMIT)
            return hw_errorf(err, n, st, "%s: more than %zu bytes; expected a smaller file", path, max);
        return hw_errorf(err, n, st, "%s: read error", path);
    }
    if (used >= 3 && memcmp(b, "\xEF\xBB\xBF", 3) == 0) {
        memmove(b, b + 3, used - 3);
        used -= 3;
    }
    b[used] = '\0';
    *buf = b;
    *len = used;
    return HW_OK;
}

/* Length of the valid UTF-8 sequence at s (2..4), or 0. */
static int utf8_len(const unsigned char *s)
{
    int k = s[0] >= 0xF0 && s[0] <= 0xF4 ? 4 : s[0] >= 0xE0 ? 3 : s[0] >= 0xC2 && s[0] <= 0xDF ? 2 : 0;
    if (s[0] >= 0xF5)
        k = 0;
    for (int i = 1; i < k; i++)
        if ((s[i] & 0xC0) != 0x80)
            return 0;
    return k;
}

void hw_text_sanitize(char *s)
{
    if (s == NULL)
        return;
    unsigned char *p = (unsigned char *)s;
    while (*p) {
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f) {
            *p++ = '?';
        } else if (*p < 0x80) {
            p++;
        } else {
            int k = utf8_len(p);
            if (k == 0)
                *p++ = '?';
            else
                p += k;
        }
    }
}

FILE *hw_open_in_dir(const char *dir, const char *name, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        hw_errorf(err, n, HW_ERR_IO, "cannot write %s (%s)", path, strerror(errno));
    return f;
}

int hw_read_full(int fd, void *buf, size_t len)
{
    char *p = buf;
    while (len > 0) {
        ssize_t k = read(fd, p, len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        len -= (size_t)k;
    }
    return 0;
}

int hw_write_full(int fd, const void *buf, size_t len)
{
    const char *p = buf;
    while (len > 0) {
        ssize_t k = write(fd, p, len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        len -= (size_t)k;
    }
    return 0;
}

uint64_t hw_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

int hw_fmt_long(char *out, long v)
{
    char d[24];
    int nd = 0, n = 0;
    unsigned long a = v < 0 ? 0UL - (unsigned long)v : (unsigned long)v;
    do {
        d[nd++] = (char)('0' + a % 10);
        a /= 10;
    } while (a > 0);
    if (v < 0)
        out[n++] = '-';
    while (nd > 0)
        out[n++] = d[--nd];
    return n;
}

/* One line of a log: [a, a + len), its '\n' included. */
static int log_keep(char **keep, size_t *nkeep, const char *a, size_t len)
{
    char *nk = realloc(*keep, *nkeep + len + 1);
    if (!nk)
        return -1;
    memcpy(nk + *nkeep, a, len);
    *keep = nk;
    *nkeep += len;
    return 0;
}

int hw_log_truncate(const char *path, long gen, unsigned blank)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    char *keep = NULL, *line = NULL;
    size_t nkeep = 0, cap = 0;
    ssize_t len;
    int first = 1, ok = 1;
    while (ok && (len = getline(&line, &cap, fp)) > 0) {
        if (line[len - 1] != '\n') /* the partial last line of a run killed while writing it */
            break;
        long g = first ? 0 : strtol(line, NULL, 10);
        if (!first && g > gen)
            continue;
        if (!first && g == gen && blank != 0) {
            int nf = 1;
            for (ssize_t i = 0; i < len - 1; i++)
                nf += line[i] == ',';
            char *row = malloc((size_t)len + 1);
            size_t out = 0;
            for (ssize_t i = 0, f = 0; row && i < len - 1; f++) {
                ssize_t e = i;
                while (e < len - 1 && line[e] != ',')
                    e++;
                int k = nf - 1 - (int)f; /* this field's place from the end */
                if (f > 0)
                    row[out++] = ',';
                if (f == 0 || k >= 32 || !(blank >> k & 1u)) {
                    memcpy(row + out, line + i, (size_t)(e - i));
                    out += (size_t)(e - i);
                }
                i = e + 1;
                if (e < len - 1 && i == len - 1) /* a trailing comma: an empty last field */
                    row[out++] = ',';
            }
            if (row)
                row[out++] = '\n';
            ok = row && log_keep(&keep, &nkeep, row, out) == 0;
            free(row);
        } else
            ok = log_keep(&keep, &nkeep, line, (size_t)len) == 0;
        first = 0;
    }
    int rerr = ferror(fp);
    fclose(fp);
    free(line);
    if (!ok || rerr) {
        errno = ok ? EIO : ENOMEM;
        ok = 0;
    } else if ((fp = fopen(path, "w")) == NULL)
        ok = 0;
    else {
        ok = nkeep == 0 || fwrite(keep, 1, nkeep, fp) == nkeep;
        ok &= fclose(fp) == 0;
    }
    free(keep);
    return ok ? 0 : -1;
}

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

int hw_remove_tree(const char *dir)
{
    return nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS) == 0 ? 0 : -1;
}
