/* hillwalk — the top-level sections of a model file (see model/sections.h). */
#include "model/sections.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/hw.h"
#include "model/derive_internal.h"

/* Every section some loader of the walker assembly reads (model/walker_load.c's header lists what
 * each one means).  Add a section here when a module starts reading it. */
static const char *const known[] = {
    "name",    "include",       "gravity",     "bodies",         "points",  "initial",
    "muscles", "secs",          "ligaments",   "springs",        "contact", "ground",
    "legs",    "state_machines", "controllers", "joint_limits",  "run",     "integrator",
    "muscle_initial",
    "achilles", "anthropometry", "push", "prosthesis",
    "base",    "remove",        "replace",     "set",            "add",
    NULL};

const char *const *hw_sections_known(void) { return known; }

int hw_sections_check(const hw_doc *doc, char *err, size_t n)
{
    const hw_node *root = hw_doc_root(doc);
    if (!root || hw_node_kind_of(root) != HW_NODE_MAP)
        return 0;
    for (int i = 0; i < hw_node_size(root); i++) {
        const char *key = hw_node_key_at(root, i);
        int ok = 0;
        for (const char *const *k = known; *k && !ok; k++)
            ok = strcmp(*k, key) == 0;
        if (ok)
            continue;
        char list[512];
        size_t used = 0;
        list[0] = '\0';
        for (const char *const *k = known; *k; k++) {
            int w = snprintf(list + used, sizeof list - used, "%s%s", k == known ? "" : ", ", *k);
            if (w < 0 || (size_t)w >= sizeof list - used)
                break;
            used += (size_t)w;
        }
        return hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: unknown section '%s' (expected one of: %s)",
                         hw_doc_name(doc), hw_node_key_line(root, i), key, list);
    }
    return 0;
}

/* ---- a model file and its includes ------------------------------------------------------------- */

int hw_model_docs_includes(const hw_model_docs *d, int a, int b)
{
    for (int p = d->parent[b]; p >= 0; p = d->parent[p])
        if (p == a)
            return 1;
    return 0;
}

static const char *section_group(const char *key)
{
    static const char *const secs[] = {"secs", "ligaments", "springs", "achilles"};
    for (int i = 0; i < 4; i++)
        if (strcmp(key, secs[i]) == 0)
            return "secs";
    return key;
}

/* A derived file's keys (model/derive.c) in a file without `base:`: refused, naming the first. */
static int check_not_derived(const hw_doc *doc, int included, char *err, size_t n)
{
    static const char *const ops[] = {"base", "remove", "replace", "set", "add", NULL};
    const hw_node *root = hw_doc_root(doc);
    for (int i = 0; i < hw_node_size(root) && hw_node_kind_of(root) == HW_NODE_MAP; i++)
        for (const char *const *k = ops; *k; k++)
            if (strcmp(*k, hw_node_key_at(root, i)) == 0 && (included || strcmp(*k, "base") != 0))
                return hw_errorf(err, n, HW_ERR_PARSE,
                                 "%s:%d: '%s' %s; expected %s", hw_doc_name(doc),
                                 hw_node_key_line(root, i), *k,
                                 included ? "in an included file (only a model file itself derives "
                                            "from a base)"
                                          : "edits a base model, and this file has no 'base:'",
                                 included ? "the variant's 'base:' in the model file"
                                          : "'base: FILE' beside it (a parameter file's 'set:' "
                                            "goes to --params)");
    return 0;
}

static int add_file(hw_model_docs *d, const char *path, char *err, size_t n)
{
    if (d->nfile >= HW_MODEL_MAX_FILES)
        return hw_errorf(err, n, HW_ERR_LIMIT, "%s: more than %d files in the model; expected "
                         "fewer includes and bases", path, HW_MODEL_MAX_FILES);
    size_t len = strlen(path);
    if ((d->file[d->nfile] = malloc(len + 1)) == NULL)
        return hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", path);
    memcpy(d->file[d->nfile++], path, len + 1);
    return 0;
}

/* Load `path` as doc d->n (included from `parent` at `line`, 0 for the model file; pre: the file
 * already read, or NULL), then its includes, recursively. */
static int load_rec(hw_model_docs *d, const char *path, hw_doc *pre, int parent, const hw_node *at,
                    int depth, char *err, size_t n)
{
    if (d->n >= HW_MODEL_MAX_DOCS) {
        hw_doc_destroy(&pre);
        return hw_node_errorf(at, err, n, HW_ERR_LIMIT,
                              "include '%s': more than %d files in the model; expected fewer includes",
                              path, HW_MODEL_MAX_DOCS);
    }
    if (depth > HW_MODEL_MAX_DEPTH)
        return hw_node_errorf(at, err, n, HW_ERR_LIMIT,
                              "include '%s': includes nested deeper than %d levels", path,
                              HW_MODEL_MAX_DEPTH);
    struct stat sb;
    if (stat(path, &sb) == 0) {
        for (int p = parent; p >= 0; p = d->parent[p])
            if (d->dev[p] == (unsigned long long)sb.st_dev && d->ino[p] == (unsigned long long)sb.st_ino)
                return hw_node_errorf(at, err, n, HW_ERR_PARSE,
                                      "include %s: an include cycle (that file includes this one, "
                                      "directly or through others); expected no file to include "
                                      "itself",
                                      path);
    }
    hw_doc *doc = pre ? pre : hw_doc_load(path, err, n);
    if (!doc) {
        if (at != NULL) { /* say where the file was included from */
            char inner[768];
            snprintf(inner, sizeof inner, "%s", err);
            hw_node_errorf(at, err, n, HW_ERR_IO, "include: %s", inner);
        }
        return HW_ERR_IO;
    }
    const int me = d->n++;
    d->doc[me] = doc;
    d->parent[me] = parent;
    d->dev[me] = (unsigned long long)sb.st_dev;
    d->ino[me] = (unsigned long long)sb.st_ino;
    int st = add_file(d, path, err, n);
    if (st || (st = hw_sections_check(doc, err, n)) || (st = check_not_derived(doc, parent >= 0, err, n)))
        return st;
    const hw_node *root = hw_doc_root(doc);
    const hw_node *inc = root && hw_node_kind_of(root) == HW_NODE_MAP ? hw_node_get(root, "include") : NULL;
    if (!inc)
        return 0;
    if ((st = hw_node_expect(inc, HW_NODE_SEQ, "include", err, n)))
        return st;
    if (hw_node_size(inc) > HW_MODEL_MAX_INCLUDES)
        return hw_node_errorf(inc, err, n, HW_ERR_LIMIT, "include: at most %d files; got %d",
                              HW_MODEL_MAX_INCLUDES, hw_node_size(inc));
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[1] = '\0';
    else
        dir[0] = '\0';
    for (int i = 0; i < hw_node_size(inc); i++) {
        const hw_node *e = hw_node_at(inc, i);
        const char *f = hw_node_scalar(e);
        if (!f || !*f)
            return hw_node_errorf(e, err, n, HW_ERR_PARSE, "include: expected a file name");
        char full[2048];
        int w = snprintf(full, sizeof full, "%s%s", f[0] == '/' ? "" : dir, f);
        if (w < 0 || (size_t)w >= sizeof full)
            return hw_node_errorf(e, err, n, HW_ERR_LIMIT, "include: file name too long");
        if ((st = load_rec(d, full, NULL, me, e, depth + 1, err, n)))
            return st;
    }
    return 0;
}

/* The same section in two files of which neither includes the other. */
static int check_duplicates(const hw_model_docs *d, char *err, size_t n)
{
    for (int b = 1; b < d->n; b++) {
        const hw_node *rb = hw_doc_root(d->doc[b]);
        if (!rb || hw_node_kind_of(rb) != HW_NODE_MAP)
            continue;
        for (int kb = 0; kb < hw_node_size(rb); kb++) {
            const char *key = hw_node_key_at(rb, kb);
            if (strcmp(key, "include") == 0)
                continue;
            for (int a = 0; a < b; a++) {
                if (hw_model_docs_includes(d, a, b))
                    continue;
                const hw_node *ra = hw_doc_root(d->doc[a]);
                if (!ra || hw_node_kind_of(ra) != HW_NODE_MAP)
                    continue;
                for (int ka = 0; ka < hw_node_size(ra); ka++)
                    if (strcmp(section_group(hw_node_key_at(ra, ka)), section_group(key)) == 0)
                        return hw_errorf(err, n, HW_ERR_PARSE,
                                         "%s:%d: section '%s' is also defined in %s:%d (%s '%s'); "
                                         "expected it in one included file only",
                                         hw_doc_name(d->doc[b]), hw_node_key_line(rb, kb), key,
                                         hw_doc_name(d->doc[a]), hw_node_key_line(ra, ka),
                                         "as", hw_node_key_at(ra, ka));
            }
        }
    }
    return 0;
}

int hw_model_docs_load_chain(hw_model_docs *d, const char *path, const hw_derive_chain *chain,
                             char *err, size_t n)
{
    memset(d, 0, sizeof *d);
    hw_doc *raw = hw_doc_load(path, err, n);
    if (!raw)
        return HW_ERR_IO;
    const hw_node *root = hw_doc_root(raw);
    int st;
    if (hw_node_kind_of(root) == HW_NODE_MAP && hw_node_get(root, "base")) {
        struct stat sb;
        memset(&sb, 0, sizeof sb);
        (void)stat(path, &sb);
        if ((st = hw_sections_check(raw, err, n))) {
            hw_doc_destroy(&raw);
            return st;
        }
        st = hw_model_derive(d, raw, (unsigned long long)sb.st_dev, (unsigned long long)sb.st_ino,
                             chain, err, n);
    } else {
        st = load_rec(d, path, raw, -1, NULL, 0, err, n);
        if (st == 0)
            st = check_duplicates(d, err, n);
    }
    if (st)
        hw_model_docs_free(d);
    return st;
}

int hw_model_docs_load(hw_model_docs *d, const char *path, char *err, size_t n)
{
    static const hw_derive_chain none;
    return hw_model_docs_load_chain(d, path, &none, err, n);
}

void hw_model_docs_free(hw_model_docs *d)
{
    for (int i = 0; i < d->n; i++)
        hw_doc_destroy(&d->doc[i]);
    d->n = 0;
    for (int i = 0; i < d->nfile; i++) {
        free(d->file[i]);
        d->file[i] = NULL;
    }
    d->nfile = 0;
}
