/* hillwalk — common definitions shared by every module: status codes, assertions, small helpers.
 * Library code returns an int status (0 = ok, negative = one of HW_STATUS_LIST) and writes a
 * human-readable message into a caller buffer where there is more to say. */
#ifndef HW_HW_H
#define HW_HW_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* One list, both the enum and the strings (SUNDIALS style). */
#define HW_STATUS_LIST(X)                                                      \
    X(HW_OK, 0, "ok")                                                          \
    X(HW_ERR_NOMEM, -1, "out of memory")                                       \
    X(HW_ERR_IO, -2, "cannot read or write a file")                            \
    X(HW_ERR_PARSE, -3, "malformed input")                                     \
    X(HW_ERR_INVALID, -4, "invalid value or argument")                         \
    X(HW_ERR_NOTFOUND, -5, "name not found")                                   \
    X(HW_ERR_NONFINITE, -6, "non-finite value")                                \
    X(HW_ERR_SOLVER, -7, "integrator failure")                                 \
    X(HW_ERR_LIMIT, -8, "capacity exceeded")                                   \
    X(HW_ERR_NUMERIC, -9, "numerical failure (matrix not positive definite)")  \
    X(HW_ERR_CHILD, -10, "worker process failed")                              \
    X(HW_ERR_TIMEOUT, -11, "timed out")                                        \
    X(HW_ERR_CANCELLED, -12, "cancelled")

enum hw_status {
#define HW_STATUS_ENUM(name, value, text) name = value,
    HW_STATUS_LIST(HW_STATUS_ENUM)
#undef HW_STATUS_ENUM
};

/* Static text for a status code; never NULL. */
const char *hw_status_string(int status);

/* Programmer-error assertion, safe inside if/else; active unless HW_NDEBUG. */
void hw_assert_fail(const char *expr, const char *file, int line);
#ifdef HW_NDEBUG
#define HW_ASSERT(e) ((void)0)
#else
#define HW_ASSERT(e) ((e) ? (void)0 : hw_assert_fail(#e, __FILE__, __LINE__))
#endif

#define HW_PI 3.14159265358979323846
#define HW_DEG (HW_PI / 180.0)
#define HW_NAME_MAX 48

/* snprintf into err (if err != NULL and n > 0); returns `status` so callers can
 * `return hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: ...", ...)`. */
int hw_errorf(char *err, size_t n, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ---- bounded input files ----------------------------------------------------------------------
 * Every model, parameter and data file is opened through these, so a directory, a device, a FIFO or
 * a socket is refused at once with its name (without blocking on a FIFO), and so is a file larger
 * than HW_INPUT_MAX bytes (16 MiB: the largest shipped input is under 100 kB). */
#define HW_INPUT_MAX ((size_t)16 << 20)

/* Open dir/name for writing ("w"): the stream, or NULL with "cannot write dir/name (reason)" in
 * err (HW_ERR_IO).  For the writers of a run folder. */
FILE *hw_open_in_dir(const char *dir, const char *name, char *err, size_t n);
/* Open `path` for reading if it is a regular file of at most `max` bytes (0: HW_INPUT_MAX); `what`
 * names the file's role in messages ("model file", "reference data file").  NULL and a message
 * "<path>: <what>: is a directory|not a regular file|N bytes, more than the limit" on refusal. */
FILE *hw_input_open(const char *path, size_t max, const char *what, char *err, size_t n);
/* Read such a file whole into a NUL-terminated malloc'd buffer (*len excludes the NUL); a UTF-8 byte
 * order mark at the start is dropped.  0 or a negative status with the message in err. */
int hw_input_read(const char *path, size_t max, const char *what, char **buf, size_t *len, char *err,
                  size_t n);

/* Cut the log at path (a header line, then one row per generation, the generation its first
 * comma-separated field) back to the header and the rows of generations <= gen, for a resumed run
 * that logs the later ones again; a partial last line (of a run killed while writing it) is
 * dropped.  In the row of generation gen the fields whose bit is set in blank are emptied (bit k:
 * the k-th field from the end, 0 the last; the first field is never emptied).  0, or -1 with errno
 * set (the file is then as it was, but for a failed rewrite). */
int hw_log_truncate(const char *path, long gen, unsigned blank);

/* Remove dir with every file and folder below it, deepest first (symbolic links are removed, not
 * followed).  0, or -1 with errno set at the first entry that could not be removed (the walk stops
 * there); -1 too if dir does not exist. */
int hw_remove_tree(const char *dir);

/* ---- whole reads and writes of a descriptor --------------------------------------------------
 * read(2) / write(2) of exactly len bytes, retried after EINTR and after short transfers: 0, or -1
 * on an error, a write of 0 bytes, or (hw_read_full) the end of the file before len bytes (errno
 * as the failing call left it).  For pipes between forked processes and whole-file writes. */
int hw_read_full(int fd, void *buf, size_t len);
int hw_write_full(int fd, const void *buf, size_t len);

/* Make a message safe for a terminal, in place: control bytes (below 0x20 but newline and tab, and 0x7f) and bytes that are
 * not part of valid UTF-8 become '?', so quoting a token of a binary file never sends escape
 * sequences to the terminal.  hw_errorf and hw_node_errorf apply it to every message. */
void hw_text_sanitize(char *s);

/* 1 if every x[0..n) is finite. */
int hw_all_finite(const double *x, int n);

/* 64-bit FNV-1a: n bytes of data folded into h (start from HW_FNV1A_INIT; folding a text in pieces
 * gives the hash of the whole).  The content hashes of run identities (nsga2), the walk's record
 * and final-state hashes (hillwalk verify, bench_driver), the signs of robustness copies. */
#define HW_FNV1A_INIT UINT64_C(0xcbf29ce484222325)
uint64_t hw_fnv1a(uint64_t h, const void *data, size_t n);

/* printf's "%.17g" of v (the exact round trip of a double), byte for byte, into buf[HW_FMT_G17_MAX];
 * returns the length.  The magnitudes 1e-11 <= |v| < 1e17 take an exact integer path several times
 * quicker than printf (core/numfmt.c), the others printf itself. */
#define HW_FMT_G17_MAX 32
int hw_fmt_g17(char *buf, double v);

/* printf's "%.2f" of v, byte for byte, into buf[HW_FMT_F2_MAX]; returns the length.  |v| < 1e13
 * takes an exact path (the figures' coordinates), the others printf itself. */
#define HW_FMT_F2_MAX 320
int hw_fmt_f2(char *buf, double v);

/* printf's "%ld" of v into buf[HW_FMT_LONG_MAX] (no terminating NUL); returns the length (core/hw.c,
 * which the nsga2 library may use). */
#define HW_FMT_LONG_MAX 21
int hw_fmt_long(char *buf, long v);

#endif
