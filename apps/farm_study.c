/* hillwalk CLI — the farm content of kind "study" (apps/farm_kinds.h): an optimisation study's
 * files, so that a worker on another machine evaluates exactly what `optimize` evaluates locally.
 *
 * Content (text header, then the files verbatim):
 *   hillwalk-study 1
 *   study <rel>            the study file among the files below
 *   ref <rel>              the reference curves the evaluations use (--ref or the default included)
 *   duration <g>           s per walk as the master runs it (0: the study's or the model's)
 *   participant <id> <kg> <m>   only for a study scaled to a participant (hw_study_load_as)
 *   file <rel> <bytes>     then exactly <bytes> bytes and a newline; one block per file: the study
 *   ...                    file, the model file and every file it includes, the base params file
 * <rel> is the file's path relative to the deepest folder holding all of them (after realpath), so
 * the study's relative paths (model:, params:, a model's include:) resolve among them on the
 * worker.  The worker writes the files into a private temporary folder, reads the study with
 * hw_study_load, checks that its model, params and includes came from that folder (a study naming
 * its model by an absolute path would read the worker's own copy: refused), loads the evaluation
 * context (hw_study_eval_init reads every file into memory) and removes the folder. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apps/farm_kinds.h"
#include "core/doc.h"
#include "core/hw.h"
#include "model/sections.h"
#include "study/study.h"

#define MAX_FILES (HW_MODEL_MAX_DOCS + 3)
#define FILE_MAX (16u << 20)

typedef struct bundle_file {
    char path[PATH_MAX]; /* absolute, after realpath */
    const char *rel;     /* into path */
} bundle_file;

typedef struct study_ctx {
    hw_study_eval e; /* first: the evaluation's ctx is the whole */
    hw_study s;
} study_ctx;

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
        return hw_errorf(err, n, HW_ERR_LIMIT, "more than %d files in the study", MAX_FILES);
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

/* The shortest %g form of v that reads back to v exactly, into b[32]. */
static const char *exact(double v, char *b)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(b, 32, "%.*g", prec, v);
        if (strtod(b, NULL) == v)
            break;
    }
    return b;
}

int hw_farm_study_content(const hw_study *s, char **out, size_t *len, char *err, size_t n)
{
    *out = NULL;
    *len = 0;
    bundle_file *f = calloc(MAX_FILES, sizeof *f);
    if (!f)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    int nf = 0, st = 0;
    hw_model_docs d;
    memset(&d, 0, sizeof d);
    if ((st = add_file(f, &nf, s->path, err, n)) || (st = add_file(f, &nf, s->ref, err, n)) ||
        (s->params[0] && (st = add_file(f, &nf, s->params, err, n))) ||
        (st = hw_model_docs_load(&d, s->model, err, n)))
        goto done;
    for (int i = 0; i < d.n && st == 0; i++)
        st = add_file(f, &nf, hw_doc_name(d.doc[i]), err, n);
    hw_model_docs_free(&d);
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
            int e = hw_errorf(err, n, HW_ERR_INVALID, "%s: a file name with a line break cannot travel "
                              "to the workers", f[i].path);
            free(f);
            return e;
        }
    }
    buf b = {0};
    char line[3 * PATH_MAX];
    const char *rs = rel_of(f, nf, s->path), *rr = rel_of(f, nf, s->ref);
    char du[32], pm[32], pl[32];
    int k = snprintf(line, sizeof line, "hillwalk-study 1\nstudy %s\nref %s\nduration %s\n",
                     rs ? rs : "", rr ? rr : "", exact(s->duration, du));
    if (k > 0 && (size_t)k < sizeof line && s->participant > 0)
        k += snprintf(line + k, sizeof line - (size_t)k, "participant %d %s %s\n", s->participant,
                      exact(s->p_mass, pm), exact(s->p_leg, pl));
    if (!rs || !rr || k < 0 || (size_t)k >= sizeof line)
        st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot name the study's files", s->path);
    else if (put(&b, line, (size_t)k) != 0)
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    for (int i = 0; i < nf && st == 0; i++) {
        char *text = NULL;
        size_t tl = 0;
        if ((st = hw_input_read(f[i].path, FILE_MAX, "study file", &text, &tl, err, n)))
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

/* A relative path without "..", "." or empty components. */
static int safe_rel(const char *r)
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

/* Remove dir with the files and folders unpacked into it (no symbolic links are made there). */
static void remove_tree(const char *dir, int depth)
{
    DIR *d = depth < 64 ? opendir(dir) : NULL;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char p[2 * PATH_MAX];
        struct stat sb;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode))
            remove_tree(p, depth + 1);
        else
            unlink(p);
    }
    if (d)
        closedir(d);
    rmdir(dir);
}

/* Under dir (a realpath) or not. */
static int inside(const char *dir, const char *path)
{
    char real[PATH_MAX];
    size_t l = strlen(dir);
    return realpath(path, real) && strncmp(real, dir, l) == 0 && real[l] == '/';
}

typedef struct participant {
    int id;
    double mass, leg;
} participant;

static int unpack(const char *text, size_t len, const char *dir, char *study_rel, char *ref_rel,
                  double *duration, participant *pt, char *err, size_t n)
{
    size_t i = 0;
    int ln = 0, files = 0;
    study_rel[0] = ref_rel[0] = '\0';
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
            if (strcmp(line, "hillwalk-study 1") != 0)
                return hw_errorf(err, n, HW_ERR_PARSE, "content:1: '%.40s' (expected 'hillwalk-study 1')",
                                 line);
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
        if (strcmp(key, "study") == 0 && safe_rel(val))
            memcpy(study_rel, val, strlen(val) + 1); /* safe_rel: shorter than PATH_MAX - 64 */
        else if (strcmp(key, "ref") == 0 && safe_rel(val))
            memcpy(ref_rel, val, strlen(val) + 1);
        else if (strcmp(key, "duration") == 0 && sscanf(val, "%lf %c", duration, &extra) == 1 &&
                 *duration >= 0)
            continue;
        else if (strcmp(key, "participant") == 0 &&
                 sscanf(val, "%d %lf %lf %c", &pt->id, &pt->mass, &pt->leg, &extra) == 3 && pt->id > 0)
            continue;
        else if (strcmp(key, "file") == 0 && last && sscanf(last + 1, "%zu %c", &size, &extra) == 1 &&
                 (*last = '\0', safe_rel(val))) {
            if (size > len - i || (size < len - i && text[i + size] != '\n'))
                return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: file %s: %zu bytes, the "
                                 "content holds fewer", ln, val, size);
            int st = write_rel(dir, val, text + i, size, err, n);
            if (st)
                return st;
            i += size + 1;
            files++;
        } else
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: '%.60s' (expected study, ref, "
                             "duration, participant or file with a relative path without '..')", ln,
                             line);
    }
    if (!study_rel[0] || !ref_rel[0] || files == 0)
        return hw_errorf(err, n, HW_ERR_PARSE, "content: expected study, ref and files");
    return 0;
}

static void release_study(void *ctx)
{
    study_ctx *c = ctx;
    hw_study_eval_deinit(&c->e);
    free(c);
}

int hw_farm_load_study(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n)
{
    const char *tmp = getenv("TMPDIR");
    char dir[PATH_MAX], real[PATH_MAX], srel[PATH_MAX], rrel[PATH_MAX], p[2 * PATH_MAX];
    snprintf(dir, sizeof dir, "%s/hillwalk-worker-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(dir) || !realpath(dir, real))
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", dir, strerror(errno));
    study_ctx *c = calloc(1, sizeof *c);
    double duration = 0.0;
    participant pt = {0, 0.0, 0.0};
    int st = c ? unpack(text, len, real, srel, rrel, &duration, &pt, err, n)
               : hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    if (st == 0) {
        snprintf(p, sizeof p, "%s/%s", real, srel);
        st = pt.id > 0 ? hw_study_load_as(&c->s, p, pt.id, pt.mass, pt.leg, err, n)
                       : hw_study_load(&c->s, p, err, n);
    }
    if (st == 0) {
        int k = snprintf(c->s.ref, sizeof c->s.ref, "%s/%s", real, rrel);
        if (k < 0 || (size_t)k >= sizeof c->s.ref)
            st = hw_errorf(err, n, HW_ERR_INVALID, "%s/%s: reference path too long", real, rrel);
        if (duration > 0)
            c->s.duration = duration;
        hw_model_docs d;
        memset(&d, 0, sizeof d);
        if (st == 0 && (!inside(real, c->s.model) || (c->s.params[0] && !inside(real, c->s.params))))
            st = hw_errorf(err, n, HW_ERR_INVALID, "the study names its model or params file by an "
                           "absolute path (a farm needs paths relative to the study file)");
        else if (st == 0 && (st = hw_model_docs_load(&d, c->s.model, err, n)) == 0) {
            for (int i = 0; i < d.n && st == 0; i++)
                if (!inside(real, hw_doc_name(d.doc[i])))
                    st = hw_errorf(err, n, HW_ERR_INVALID, "the model includes %s by an absolute "
                                   "path (a farm needs relative includes)", hw_doc_name(d.doc[i]));
            hw_model_docs_free(&d);
        }
    }
    if (st == 0)
        st = hw_study_eval_init(&c->e, &c->s, err, n);
    remove_tree(real, 0);
    if (st != 0) {
        free(c);
        return st;
    }
    out->fn = hw_study_eval_fn;
    out->ctx = &c->e;
    out->release = release_study;
    out->nvar = c->s.nvar;
    out->nobj = c->s.nobj;
    out->ncon = HW_STUDY_NCON_EVAL;
    return 0;
}
