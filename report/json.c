/* hillwalk — streaming JSON writer (see report/json.h). */
#include "report/json.h"

#include <math.h>

#include "core/build.h"
#include "core/hw.h"

void hw_json_init(hw_json *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    j->top_written = 0;
    j->status = f ? 0 : HW_ERR_INVALID;
}

void hw_json_write_string(FILE *f, const char *s)
{
    if (!s) {
        fputs("null", f);
        return;
    }
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\t': fputs("\\t", f); break;
        case '\r': fputs("\\r", f); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(f, "\\u%04x", (unsigned)*p);
            else
                fputc(*p, f);
        }
    }
    fputc('"', f);
}

static void indent(hw_json *j, int level)
{
    for (int i = 0; i < level; i++)
        fputs("  ", j->f);
}

/* Separator, indentation and key before a member; 0 if the member may be written. */
static int member(hw_json *j, const char *key)
{
    if (j->status)
        return -1;
    if (j->depth == 0) {
        if (key || j->top_written) {
            j->status = HW_ERR_INVALID;
            return -1;
        }
        return 0;
    }
    int d = j->depth - 1;
    if ((j->is_object[d] != 0) != (key != NULL)) {
        j->status = HW_ERR_INVALID; /* objects need keys, arrays take none */
        return -1;
    }
    if (j->count[d] > 0)
        fputs(j->multiline[d] ? ",\n" : ", ", j->f);
    else if (j->multiline[d])
        fputc('\n', j->f);
    if (j->multiline[d])
        indent(j, j->depth);
    if (key) {
        hw_json_write_string(j->f, key);
        fputs(": ", j->f);
    }
    j->count[d]++;
    return 0;
}

/* After a scalar: the top-level value is complete. */
static void done(hw_json *j)
{
    if (j->depth == 0)
        j->top_written = 1;
}

static void open_container(hw_json *j, const char *key, int multiline, int object)
{
    if (member(j, key))
        return;
    if (j->depth >= HW_JSON_MAX_DEPTH) {
        j->status = HW_ERR_INVALID;
        return;
    }
    fputc(object ? '{' : '[', j->f);
    j->count[j->depth] = 0;
    j->multiline[j->depth] = multiline != 0;
    j->is_object[j->depth] = object != 0;
    j->depth++;
}

void hw_json_object(hw_json *j, const char *key, int multiline) { open_container(j, key, multiline, 1); }
void hw_json_array(hw_json *j, const char *key, int multiline) { open_container(j, key, multiline, 0); }

void hw_json_end(hw_json *j)
{
    if (j->status)
        return;
    if (j->depth == 0) {
        j->status = HW_ERR_INVALID;
        return;
    }
    int d = --j->depth;
    if (j->multiline[d] && j->count[d] > 0) {
        fputc('\n', j->f);
        indent(j, d);
    }
    fputc(j->is_object[d] ? '}' : ']', j->f);
    done(j);
}

static void number(hw_json *j, const char *key, double v, char conv, int prec)
{
    if (member(j, key))
        return;
    if (!isfinite(v))
        fputs("null", j->f);
    else if (conv == 'f')
        fprintf(j->f, "%.*f", prec, v);
    else
        fprintf(j->f, "%.*g", prec, v);
    done(j);
}

void hw_json_num(hw_json *j, const char *key, double v) { number(j, key, v, 'g', 17); }

void hw_json_fixed(hw_json *j, const char *key, double v, int decimals)
{
    number(j, key, v, 'f', decimals < 0 ? 0 : decimals > 30 ? 30 : decimals);
}

void hw_json_sig(hw_json *j, const char *key, double v, int digits)
{
    number(j, key, v, 'g', digits < 1 ? 1 : digits > 17 ? 17 : digits);
}

void hw_json_int(hw_json *j, const char *key, long long v)
{
    if (member(j, key))
        return;
    fprintf(j->f, "%lld", v);
    done(j);
}

void hw_json_uint(hw_json *j, const char *key, unsigned long long v)
{
    if (member(j, key))
        return;
    fprintf(j->f, "%llu", v);
    done(j);
}

void hw_json_str(hw_json *j, const char *key, const char *s)
{
    if (member(j, key))
        return;
    hw_json_write_string(j->f, s);
    done(j);
}

void hw_json_bool(hw_json *j, const char *key, int b)
{
    if (member(j, key))
        return;
    fputs(b ? "true" : "false", j->f);
    done(j);
}

void hw_json_null(hw_json *j, const char *key)
{
    if (member(j, key))
        return;
    fputs("null", j->f);
    done(j);
}

int hw_json_finish(hw_json *j)
{
    if (!j->status && (j->depth != 0 || !j->top_written))
        j->status = HW_ERR_INVALID;
    if (j->f) {
        fputc('\n', j->f);
        if (ferror(j->f) && !j->status)
            j->status = HW_ERR_IO;
    }
    return j->status;
}

void hw_json_build(hw_json *j)
{
    hw_build_info b;
    hw_build_info_get(&b);
    hw_json_object(j, "build", 1);
    hw_json_str(j, "version", b.version);
    hw_json_str(j, "git_rev", b.git_rev);
    hw_json_str(j, "compiler", b.compiler);
    hw_json_str(j, "cflags", b.cflags);
    hw_json_str(j, "sundials", b.sundials);
    hw_json_str(j, "suitesparse", b.suitesparse);
    hw_json_str(j, "cpu", b.cpu);
    hw_json_str(j, "os", b.os);
    hw_json_end(j);
}
