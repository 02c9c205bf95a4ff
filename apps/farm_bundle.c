/* hillwalk CLI — farm content bundles of input files (apps/farm_bundle.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apps/farm_bundle.h"
#include "core/doc.h"
#include "core/hw.h"
#include "model/sections.h"

#define MAX_FILES (HW_MODEL_MAX_FILES + 8)
#define FILE_MAX (16u << 20)

typedef struct bundle_file {
    char path[PATH_MAX]; /* absolute, after realpath */
    const char *rel;     /* into path */
} bundle_file;

/* Append text or bytes to the growing buffer; -1 when out of memory. */
typedef struct buf {
    char *p;
    size_t len, cap;
} buf;

static int put(buf *b, const void *data, size_t len)
{
    if (b->len + len + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + len + 1)
            cap *= 2;
        char *p = realloc(b->p, cap);
        if (!p)
            return -1;
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->len, data, len);
    b->len += len;
    b->p[b->len] = '\0';
    return 0;
}

static int add_file(bundle_file *f, int *nf, const char *path, char *err, size_t n)
{
    char real[PATH_MAX];
    if (!realpath(path, real))
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    for (int i = 0; i < *nf; i++)
        if (strcmp(f[i].path, real) == 0)
            return 0;
    if (*nf == MAX_FILES)
        return hw_errorf(err, n, HW_ERR_LIMIT, "more than %d files in the bundle", MAX_FILES);
    snprintf(f[(*nf)++].path, sizeof f[0].path, "%s", real);
    return 0;
}

static const char *rel_of(const bundle_file *f, int nf, const char *path)
{
    char real[PATH_MAX];
    if (!realpath(path, real))
        return NULL;
    for (int i = 0; i < nf; i++)
        if (strcmp(f[i].path, real) == 0)
            return f[i].rel;
    return NULL;
}

const char *hw_farm_exact(double v, char *b)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(b, 32, "%.*g", prec, v);
        if (strtod(b, NULL) == v)
            break;
    }
    return b;
}

static int named_set(const hw_farm_named *x) { return x->path && x->path[0]; }

int hw_farm_bundle_pack(const char *magic, const hw_farm_named *named, int nnamed, const char *model,
                        const char *extra, char **out, size_t *len, char *err, size_t n)
{
    *out = NULL;
    *len = 0;
    bundle_file *f = calloc(MAX_FILES, sizeof *f);
    if (!f)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    int nf = 0, st = 0;
    for (int i = 0; i < nnamed && st == 0; i++)
        if (named_set(&named[i]))
            st = add_file(f, &nf, named[i].path, err, n);
    if (st == 0 && model) {
        hw_model_docs d;
        memset(&d, 0, sizeof d);
        if ((st = hw_model_docs_load(&d, model, err, n)) == 0) {
            for (int i = 0; i < d.nfile && st == 0; i++)
                st = add_file(f, &nf, d.file[i], err, n);
            hw_model_docs_free(&d);
        }
    }
    if (st == 0 && nf == 0)
        st = hw_errorf(err, n, HW_ERR_INVALID, "no files to bundle");
    if (st)
        goto done;
    /* the deepest folder holding every file */
    size_t common = strlen(f[0].path);
    for (int i = 1; i < nf; i++) {
        size_t k = 0;
        while (k < common && f[i].path[k] == f[0].path[k])
            k++;
        common = k;
    }
    while (common > 0 && f[0].path[common - 1] != '/')
        common--;
    for (int i = 0; i < nf; i++) {
        f[i].rel = f[i].path + common;
        if (strchr(f[i].rel, '\n')) {
            st = hw_errorf(err, n, HW_ERR_INVALID, "%s: a file name with a line break cannot travel "
                           "to the workers", f[i].path);
            goto done;
        }
    }
    buf b = {0};
    char line[3 * PATH_MAX];
    int k = snprintf(line, sizeof line, "%s\n", magic);
    if (k < 0 || (size_t)k >= sizeof line || put(&b, line, (size_t)k) != 0)
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    for (int i = 0; i < nnamed && st == 0; i++) {
        if (!named[i].key || !named_set(&named[i]))
            continue;
        const char *r = rel_of(f, nf, named[i].path);
        k = r ? snprintf(line, sizeof line, "%s %s\n", named[i].key, r) : -1;
        if (k < 0 || (size_t)k >= sizeof line)
            st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot name the file", named[i].path);
        else if (put(&b, line, (size_t)k) != 0)
            st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    }
    if (st == 0 && extra && put(&b, extra, strlen(extra)) != 0)
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    for (int i = 0; i < nf && st == 0; i++) {
        char *text = NULL;
        size_t tl = 0;
        if ((st = hw_input_read(f[i].path, FILE_MAX, "farm input file", &text, &tl, err, n)))
            break;
        k = snprintf(line, sizeof line, "file %s %zu\n", f[i].rel, tl);
        if (k < 0 || (size_t)k >= sizeof line || put(&b, line, (size_t)k) != 0 || put(&b, text, tl) != 0 || put(&b, "\n", 1) != 0)
            st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        free(text);
    }
    if (st)
        free(b.p);
    else {
        *out = b.p;
        *len = b.len;
    }
done:
    free(f);
    return st;
}

int hw_farm_bundle_safe_rel(const char *r)
{
    if (!r[0] || r[0] == '/' || strlen(r) >= PATH_MAX - 64)
        return 0;
    for (const char *c = r; *c;) {
        const char *e = strchr(c, '/');
        size_t l = e ? (size_t)(e - c) : strlen(c);
        if (l == 0 || (l == 1 && c[0] == '.') || (l == 2 && c[0] == '.' && c[1] == '.'))
            return 0;
        c += l + (e ? 1 : 0);
    }
    return 1;
}

int hw_farm_bundle_path(const char *val, char *dst)
{
    if (!hw_farm_bundle_safe_rel(val))
        return 1;
    memcpy(dst, val, strlen(val) + 1); /* safe_rel: shorter than PATH_MAX - 64 */
    return 0;
}

/* Write text[len] to dir/rel, creating the folders. */
static int write_rel(const char *dir, const char *rel, const char *text, size_t len, char *err,
                     size_t n)
{
    char p[2 * PATH_MAX];
    int k = snprintf(p, sizeof p, "%s/%s", dir, rel);
    if (k < 0 || (size_t)k >= sizeof p)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s/%s: path too long", dir, rel);
    for (char *c = p + strlen(dir) + 1; (c = strchr(c, '/')) != NULL; c++) {
        *c = '\0';
        if (mkdir(p, 0700) != 0 && errno != EEXIST) {
            int e = errno;
            *c = '/';
            return hw_errorf(err, n, HW_ERR_IO, "%s: %s", p, strerror(e));
        }
        *c = '/';
    }
    FILE *fp = fopen(p, "wb");
    if (!fp)
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", p, strerror(errno));
    int ok = fwrite(text, 1, len, fp) == len;
    ok &= fclose(fp) == 0;
    return ok ? 0 : hw_errorf(err, n, HW_ERR_IO, "%s: cannot write", p);
}

int hw_farm_bundle_inside(const char *dir, const char *path)
{
    char real[PATH_MAX];
    size_t l = strlen(dir);
    return realpath(path, real) && strncmp(real, dir, l) == 0 && real[l] == '/';
}

int hw_farm_bundle_check_model(const char *dir, const char *model, const char *params, char *err,
                               size_t n)
{
    if (!hw_farm_bundle_inside(dir, model) ||
        (params && params[0] && !hw_farm_bundle_inside(dir, params)))
        return hw_errorf(err, n, HW_ERR_INVALID, "the study names its model or params file by an "
                         "absolute path (a farm needs paths relative to the study file)");
    hw_model_docs d;
    memset(&d, 0, sizeof d);
    int st = hw_model_docs_load(&d, model, err, n);
    for (int i = 0; i < d.nfile && st == 0; i++)
        if (!hw_farm_bundle_inside(dir, d.file[i]))
            st = hw_errorf(err, n, HW_ERR_INVALID, "the model includes or derives from %s by an "
                           "absolute path (a farm needs relative includes and bases)", d.file[i]);
    hw_model_docs_free(&d);
    return st;
}

static int unpack(const char *text, size_t len, const char *magic, hw_farm_header_fn fn, void *ctx,
                  const char *expected, const char *dir, char *err, size_t n)
{
    size_t i = 0;
    int ln = 0, files = 0;
    while (i < len) {
        ln++;
        const char *nl = memchr(text + i, '\n', len - i);
        if (!nl)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: unterminated line", ln);
        size_t ll = (size_t)(nl - (text + i));
        char line[PATH_MAX + 64], key[16], val[PATH_MAX + 64];
        if (ll >= sizeof line)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: line too long", ln);
        memcpy(line, text + i, ll);
        line[ll] = '\0';
        i += ll + 1;
        if (ln == 1) {
            if (strcmp(line, magic) != 0)
                return hw_errorf(err, n, HW_ERR_PARSE, "content:1: '%.40s' (expected '%s')", line,
                                 magic);
            continue;
        }
        /* "key rest": a path is the rest of the line (it may hold blanks); a file's size is the
         * line's last word */
        size_t size = 0;
        char extra, *sp = strchr(line, ' ');
        if (!sp || (size_t)(sp - line) >= sizeof key)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: '%.60s' (expected 'key value')", ln, line);
        memcpy(key, line, (size_t)(sp - line));
        key[sp - line] = '\0';
        snprintf(val, sizeof val, "%s", sp + 1);
        char *last = strrchr(val, ' ');
        if (strcmp(key, "file") == 0 && last && sscanf(last + 1, "%zu %c", &size, &extra) == 1 &&
            (*last = '\0', hw_farm_bundle_safe_rel(val))) {
            if (size > len - i || (size < len - i && text[i + size] != '\n'))
                return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: file %s: %zu bytes, the "
                                 "content holds fewer", ln, val, size);
            int st = write_rel(dir, val, text + i, size, err, n);
            if (st)
                return st;
            i += size + 1;
            files++;
            continue;
        }
        int r = strcmp(key, "file") == 0 ? 1 : fn(ctx, ln, key, val, err, n);
        if (r < 0)
            return r;
        if (r > 0)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: '%.60s' (expected %s)", ln, line,
                             expected);
    }
    if (files == 0)
        return hw_errorf(err, n, HW_ERR_PARSE, "content: expected files");
    return 0;
}

/* Unpack text[len] of kind k into a new private folder under $TMPDIR (or /tmp), whose realpath is
 * written into dir[dn], the header lines into header.  0, or nonzero with the reason and the folder
 * removed. */
static int unpack_private(const hw_farm_bundle_kind *k, const char *text, size_t len, void *header,
                          char *dir, size_t dn, char *err, size_t n)
{
    const char *tmp = getenv("TMPDIR");
    char d[PATH_MAX];
    snprintf(d, sizeof d, "%s/hillwalk-worker-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(d))
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", d, strerror(errno));
    char real[PATH_MAX];
    int st = 0;
    if (!realpath(d, real) || strlen(real) >= dn)
        st = hw_errorf(err, n, HW_ERR_IO, "%s: %s", d, strerror(errno));
    else
        st = unpack(text, len, k->magic, k->on_header, header, k->expected, real, err, n);
    if (st) {
        hw_remove_tree(d);
        return st;
    }
    snprintf(dir, dn, "%s", real);
    return 0;
}

int hw_farm_bundle_load(const hw_farm_bundle_kind *k, const char *text, size_t len,
                        hw_farm_loaded *out, char *err, size_t n)
{
    char dir[PATH_MAX];
    void *header = calloc(1, k->header_size);
    if (!header)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    int st = unpack_private(k, text, len, header, dir, sizeof dir, err, n);
    if (st == 0) {
        st = k->load(header, dir, out, err, n);
        hw_remove_tree(dir);
    }
    free(header);
    return st;
}
