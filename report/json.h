/* hillwalk — a small streaming JSON writer for the result files (summary.json, indicators.json).
 *
 * The caller opens containers and writes members in order; the writer puts the commas, the quotes,
 * the key/value separator and the layout.  A container is written either one member per line
 * (multiline = 1, indented two spaces per level) or on one line ("a": 1, "b": 2).  Keys are given
 * for members of objects and must be NULL for array elements and for the top-level value.
 *
 * Numbers: hw_json_num writes "%.17g" (round trip: strtod gives back the same double);
 * hw_json_fixed / hw_json_sig write a documented fixed precision ("%.*f" decimals / "%.*g"
 * significant digits) for values whose noise digits would only clutter the file.  A non-finite
 * number (NaN, ±inf) is written as null, never "nan"/"inf" (invalid JSON).  Strings are escaped
 * (" \ and control characters as \uXXXX; other bytes, UTF-8 included, are copied).
 *
 * Ownership: hw_json is caller storage wrapping a caller-owned open stream; nothing is allocated,
 * there is no global state.  Misuse (a key where none belongs, a missing key, too deep nesting,
 * unbalanced ends) sets a sticky error that hw_json_finish reports. */
#ifndef HW_REPORT_JSON_H
#define HW_REPORT_JSON_H

#include <stdio.h>

#define HW_JSON_MAX_DEPTH 16

typedef struct hw_json {
    FILE *f;
    int depth;                                 /* open containers */
    int count[HW_JSON_MAX_DEPTH];              /* members written so far at each level */
    unsigned char multiline[HW_JSON_MAX_DEPTH];
    unsigned char is_object[HW_JSON_MAX_DEPTH];
    int top_written;                           /* the top-level value is complete */
    int status;                                /* 0 or the first HW_ERR_* of a misuse */
} hw_json;

/* Start a document on an open stream (f is not closed by the writer). */
void hw_json_init(hw_json *j, FILE *f);

/* Open an object / array as the next member (key: its name in an object, NULL otherwise). */
void hw_json_object(hw_json *j, const char *key, int multiline);
void hw_json_array(hw_json *j, const char *key, int multiline);
/* Close the innermost open object or array. */
void hw_json_end(hw_json *j);

/* Members.  Numbers: see the header comment; non-finite → null. */
void hw_json_num(hw_json *j, const char *key, double v);
void hw_json_fixed(hw_json *j, const char *key, double v, int decimals);
void hw_json_sig(hw_json *j, const char *key, double v, int digits);
void hw_json_int(hw_json *j, const char *key, long long v);
void hw_json_uint(hw_json *j, const char *key, unsigned long long v);
void hw_json_str(hw_json *j, const char *key, const char *s); /* NULL → null */
void hw_json_bool(hw_json *j, const char *key, int b);
void hw_json_null(hw_json *j, const char *key);

/* End the document (a final newline).  Returns 0, HW_ERR_INVALID (misuse: unbalanced containers,
 * a missing or extra key, nesting deeper than HW_JSON_MAX_DEPTH) or HW_ERR_IO (a write error on
 * the stream). */
int hw_json_finish(hw_json *j);

/* The reproducibility stamp every summary file carries: an object "build" {version, git_rev,
 * compiler, cflags, sundials, suitesparse, cpu, os} (core/build.h). */
void hw_json_build(hw_json *j);

/* Write s as a quoted, escaped JSON string (NULL writes null). */
void hw_json_write_string(FILE *f, const char *s);

#endif
