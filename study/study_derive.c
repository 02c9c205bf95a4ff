/* hillwalk — a study file derived from another study file: a variant written as its differences.
 *
 *   base: endo2012_ch3.yaml         # the study it varies: relative to this file, or absolute
 *   name: endo2012_ch3_pd           # the variant's own name (not the base's: default this file's
 *                                   # name without folder and extension, as for any study file)
 *   remove_parameters: [controllers.terms.hat_pd.kd]   # parameters of the base, removed by name
 *   parameters:                     # amended by name, in the order written:
 *     - {name: "muscles.list.HE_$leg.k_se", upper: 20000.0}   # names a parameter of the base:
 *                                   # the fields it writes (lower, upper, start, per_kg) replace
 *                                   # the base's, in the base entry's place; the others stay
 *     - {name: controllers.terms.ankle_pd.kp, lower: -60, upper: -10}   # names none: appended
 *   seeding: {fraction: 0.3, spread: 0.02}   # every other top-level entry (model, params,
 *                                   # reference, objectives, population, robust, ...) replaces the
 *                                   # base's entry whole (a map is not merged key by key)
 *   params: ~                       # null (~, null or nothing): the base's entry removed, the
 *                                   # default applies (here: no base params)
 *
 * The removes run first, then the amendments, so a removed name written in parameters: is
 * appended at the end (a way to move a parameter).  A base that is itself derived is derived
 * first (a chain, up to HW_STUDY_MAX_FILES files); a cycle, a missing base, a name that is not a
 * parameter of the base in remove_parameters:, a name written twice in parameters: or
 * remove_parameters:, and a derivation left without parameters are refused with "file:line: what
 * is wrong, what was expected".  No entry is checked here beyond what the derivation needs: the
 * derived document is then read as any study file (study_load.c), and each of its nodes keeps the
 * file and line it was written at, so a bad value is reported in the file that wrote it and a path
 * (model, params, reference, seeding.starts) is resolved relative to that file.  Nothing here knows
 * a value of the base: a variant stays a variant of whatever its base says. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/doc.h"
#include "core/hw.h"
#include "study/internal.h"

int hw_study_file_index(char (*file)[HW_STUDY_PATH], int nfile, const char *path)
{
    int i = 0;
    while (i + 1 < nfile && strcmp(file[i], path) != 0)
        i++;
    return i;
}

int hw_study_resolve(char *out, size_t n, const char *from, const char *path)
{
    const char *slash = strrchr(from, '/');
    int len;
    if (path[0] == '/' || slash == NULL)
        len = snprintf(out, n, "%s", path);
    else
        len = snprintf(out, n, "%.*s%s", (int)(slash - from + 1), from, path);
    return len >= 0 && (size_t)len < n ? 0 : -1;
}

/* The files being derived, outermost first: a base that is one of them is a cycle. */
typedef struct chain {
    int n;
    unsigned long long dev[HW_STUDY_MAX_FILES], ino[HW_STUDY_MAX_FILES];
} chain;

/* The files read (the study file, then its bases), as hw_study.file. */
typedef struct files {
    char (*path)[HW_STUDY_PATH];
    int *n;
} files;

static int key_index(const hw_node *map, const char *key)
{
    for (int i = 0; i < hw_node_size(map); i++)
        if (strcmp(hw_node_key_at(map, i), key) == 0)
            return i;
    return -1;
}

/* The name of a parameter entry (a map with a text `name:`), as study_load.c requires it. */
static int entry_name(const hw_node *e, const char **name, char *err, size_t n)
{
    int st = hw_node_expect(e, HW_NODE_MAP, "a parameter entry", err, n);
    return st ? st : hw_node_string(e, "name", name, err, n);
}

/* Index of the entry of seq named name, or -1 (entries that are not named maps are skipped: the
 * loader reports them). */
static int find_param(const hw_node *seq, const char *name)
{
    for (int i = 0; i < hw_node_size(seq); i++) {
        const hw_node *e = hw_node_at(seq, i);
        const char *t = hw_node_kind_of(e) == HW_NODE_MAP ? hw_node_scalar(hw_node_get(e, "name"))
                                                           : NULL;
        if (t && strcmp(t, name) == 0)
            return i;
    }
    return -1;
}

static int nomem(char *err, size_t n)
{
    return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
}

/* remove_parameters: each name removed from t (the base's parameters, copied into m). */
static int remove_params(hw_doc *m, const hw_node *t, const hw_node *rm, const char *base, char *err,
                         size_t n)
{
    int st = hw_node_expect(rm, HW_NODE_SEQ, "remove_parameters", err, n);
    for (int i = 0; st == 0 && i < hw_node_size(rm); i++) {
        const hw_node *e = hw_node_at(rm, i);
        const char *name = hw_node_scalar(e);
        if (!name)
            return hw_node_errorf(e, err, n, HW_ERR_PARSE, "remove_parameters: expected a "
                                  "parameter name");
        for (int j = 0; j < i; j++)
            if (strcmp(hw_node_scalar(hw_node_at(rm, j)), name) == 0)
                return hw_node_errorf(e, err, n, HW_ERR_INVALID, "remove_parameters: '%s' given "
                                      "twice (line %d); expected each name once", name,
                                      hw_node_line(hw_node_at(rm, j)));
        int k = t ? find_param(t, name) : -1;
        if (k < 0) {
            const char *first = t && hw_node_size(t) > 0
                                    ? hw_node_scalar(hw_node_get(hw_node_at(t, 0), "name"))
                                    : NULL;
            return hw_node_errorf(e, err, n, HW_ERR_NOTFOUND, "remove_parameters: '%s' is not a "
                                  "parameter of the base %s (expected the name of one of its "
                                  "parameters as it writes it%s%s%s)", name, base,
                                  first ? ", e.g. '" : "", first ? first : "", first ? "'" : "");
        }
        if (hw_doc_remove(m, t, k) != HW_OK)
            return nomem(err, n);
    }
    return st;
}

/* Entry e (of the derived file) amends entry k of t: e's fields with the base entry's others, in
 * the base entry's place.  The entry is e's (its file and line), so a message about the entry as
 * a whole names the file that amended it. */
static int amend(hw_doc *m, const hw_node *t, int k, const hw_node *e, char *err, size_t n)
{
    if (hw_doc_seq_add(m, t, e) != HW_OK)
        return nomem(err, n);
    int last = hw_node_size(t) - 1;
    const hw_node *b = hw_node_at(t, k), *a = hw_node_at(t, last);
    for (int i = 0; i < hw_node_size(b); i++) {
        const char *key = hw_node_key_at(b, i);
        if (!hw_node_get(a, key) &&
            hw_doc_map_add(m, a, key, hw_node_key_file(b, i), hw_node_key_line(b, i),
                           hw_node_at(b, i)) != HW_OK)
            return nomem(err, n);
    }
    if (hw_doc_replace(m, t, k, hw_node_at(t, last)) != HW_OK || hw_doc_remove(m, t, last) != HW_OK)
        return nomem(err, n);
    return 0;
}

/* m (a copy of raw, the derived file) gets the base's parameters (the document based) with
 * raw's remove_parameters: and parameters: applied. */
static int derive_params(hw_doc *m, const hw_doc *raw, const hw_doc *based, const char *base,
                         char *err, size_t n)
{
    const hw_node *mr = hw_doc_root(m), *rr = hw_doc_root(raw), *br = hw_doc_root(based);
    const hw_node *bps = hw_node_get(br, "parameters"), *dps = hw_node_get(rr, "parameters");
    const hw_node *rm = hw_node_get(rr, "remove_parameters");
    int st;
    if ((bps && (st = hw_node_expect(bps, HW_NODE_SEQ, "parameters", err, n))) ||
        (dps && (st = hw_node_expect(dps, HW_NODE_SEQ, "parameters", err, n))))
        return st;
    /* each name once among the amendments (the loader checks the derived list again) */
    for (int i = 0; dps && i < hw_node_size(dps); i++) {
        const char *name = NULL, *other = NULL;
        if ((st = entry_name(hw_node_at(dps, i), &name, err, n)))
            return st;
        for (int j = 0; j < i; j++)
            if (entry_name(hw_node_at(dps, j), &other, err, n) == 0 && strcmp(name, other) == 0)
                return hw_node_errorf(hw_node_at(dps, i), err, n, HW_ERR_INVALID,
                                      "parameter '%s' is written twice (line %d); expected each "
                                      "name once", name, hw_node_line(hw_node_at(dps, j)));
    }
    if (!bps) {
        if (rm)
            return remove_params(m, NULL, rm, base, err, n);
        return 0; /* the derived file's own list, if any, as written */
    }
    int ik = key_index(mr, "parameters"), bk = key_index(br, "parameters");
    st = ik >= 0 ? hw_doc_replace(m, mr, ik, bps)
                 : hw_doc_map_add(m, mr, "parameters", hw_node_key_file(br, bk),
                                  hw_node_key_line(br, bk), bps);
    if (st != HW_OK)
        return nomem(err, n);
    const hw_node *t = hw_node_get(mr, "parameters");
    if (rm && (st = remove_params(m, t, rm, base, err, n)))
        return st;
    for (int i = 0; dps && i < hw_node_size(dps); i++) {
        const hw_node *e = hw_node_at(dps, i);
        const char *name = hw_node_scalar(hw_node_get(e, "name"));
        int k = find_param(t, name);
        if (k >= 0 && (st = amend(m, t, k, e, err, n)))
            return st;
        if (k < 0 && hw_doc_seq_add(m, t, e) != HW_OK)
            return nomem(err, n);
    }
    if (hw_node_size(t) == 0)
        return hw_node_errorf(rm ? rm : hw_node_get(rr, "base"), err, n, HW_ERR_INVALID,
                              "remove_parameters: removes every parameter of the base %s and "
                              "parameters: adds none (expected at least one free parameter)",
                              base);
    return 0;
}

/* The derived document of raw (the file at path, with base: base) into *out: raw's entries over
 * those of based (the base's document, derived itself). */
static int merge(hw_doc **out, const char *path, hw_doc *raw, const hw_doc *based, const char *base,
                 char *err, size_t n)
{
    hw_doc *m = hw_doc_copy(raw, path, err, n);
    if (!m)
        return HW_ERR_NOMEM;
    const hw_node *mr = hw_doc_root(m), *rr = hw_doc_root(raw), *br = hw_doc_root(based);
    int st = 0;
    static const char *const own[] = {"base", "remove_parameters"};
    for (int q = 0; q < 2 && st == 0; q++) {
        int i = key_index(mr, own[q]);
        if (i >= 0 && hw_doc_remove(m, mr, i) != HW_OK)
            st = nomem(err, n);
    }
    if (st == 0)
        st = derive_params(m, raw, based, base, err, n);
    /* the base's other entries this file does not write (its name is its own) */
    for (int i = 0; st == 0 && i < hw_node_size(br); i++) {
        const char *key = hw_node_key_at(br, i);
        if (strcmp(key, "name") == 0 || strcmp(key, "parameters") == 0 || hw_node_get(rr, key))
            continue;
        if (hw_doc_map_add(m, mr, key, hw_node_key_file(br, i), hw_node_key_line(br, i),
                           hw_node_at(br, i)) != HW_OK)
            st = nomem(err, n);
    }
    /* an entry this file writes as null (`params: ~`) removes the base's: the default applies */
    for (int i = 0; st == 0 && i < hw_node_size(mr);) {
        const char *key = hw_node_key_at(mr, i), *v = hw_node_scalar(hw_node_at(mr, i));
        int null = v && (!v[0] || strcmp(v, "~") == 0 || strcmp(v, "null") == 0 ||
                         strcmp(v, "Null") == 0 || strcmp(v, "NULL") == 0);
        if (!null || strcmp(key, "parameters") == 0 || !hw_node_get(rr, key))
            i++;
        else if (hw_doc_remove(m, mr, i) != HW_OK)
            st = nomem(err, n);
    }
    if (st) {
        hw_doc_destroy(&m);
        return st;
    }
    *out = m;
    return 0;
}

static int derive(hw_doc **out, const char *path, const chain *in, files *f, char *err, size_t n)
{
    *out = NULL;
    if (strlen(path) >= HW_STUDY_PATH)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: path too long", path);
    snprintf(f->path[(*f->n)++], HW_STUDY_PATH, "%s", path);
    hw_doc *raw = hw_doc_load(path, err, n);
    if (!raw)
        return HW_ERR_IO;
    /* (a top level that is not a map has neither: the loader reports it) */
    const hw_node *root = hw_doc_root(raw), *bn = hw_node_get(root, "base");
    const hw_node *rm = hw_node_get(root, "remove_parameters");
    int st = 0;
    if (!bn && rm)
        st = hw_node_errorf(rm, err, n, HW_ERR_PARSE, "remove_parameters: without base: (expected "
                            "base: OTHER.yaml, the study whose parameters it removes)");
    if (st || !bn) {
        if (st)
            hw_doc_destroy(&raw);
        *out = raw;
        return st;
    }
    const char *bf = hw_node_scalar(bn);
    char full[HW_STUDY_PATH];
    chain c = *in;
    struct stat sb, me;
    memset(&sb, 0, sizeof sb);
    memset(&me, 0, sizeof me);
    if (!bf || !bf[0] || hw_study_resolve(full, sizeof full, path, bf) != 0)
        st = hw_node_errorf(bn, err, n, HW_ERR_PARSE, "base: '%s' (expected a study file, "
                            "relative to this file, shorter than %d characters)",
                            bf ? bf : "(not a file name)", HW_STUDY_PATH);
    else if (*f->n >= HW_STUDY_MAX_FILES)
        st = hw_node_errorf(bn, err, n, HW_ERR_LIMIT, "base: %s: more than %d study files in the "
                            "chain of bases (expected a shorter chain)", bf, HW_STUDY_MAX_FILES);
    else if (stat(full, &sb) != 0)
        st = hw_node_errorf(bn, err, n, HW_ERR_IO, "base: %s: cannot read %s: %s (expected a "
                            "study file, relative to this file)", bf, full, strerror(errno));
    else if (stat(path, &me) != 0)
        st = hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    if (st == 0) {
        c.dev[c.n] = (unsigned long long)me.st_dev;
        c.ino[c.n++] = (unsigned long long)me.st_ino;
        for (int i = 0; st == 0 && i < c.n; i++)
            if (c.dev[i] == (unsigned long long)sb.st_dev && c.ino[i] == (unsigned long long)sb.st_ino)
                st = hw_node_errorf(bn, err, n, HW_ERR_PARSE, "base: %s: a cycle of bases (%s is "
                                    "%s, or a base of it); expected a chain of bases that ends in "
                                    "a study file without base:", bf, full,
                                    i + 1 == c.n ? "this file" : f->path[i]);
    }
    hw_doc *based = NULL;
    if (st == 0 && (st = derive(&based, full, &c, f, err, n)) == 0)
        st = merge(out, path, raw, based, full, err, n);
    hw_doc_destroy(&based);
    hw_doc_destroy(&raw);
    return st;
}

int hw_study_doc_load(const char *path, hw_doc **doc, char (*file)[HW_STUDY_PATH], int *nfile,
                      char *err, size_t n)
{
    chain c = {0};
    files f = {file, nfile};
    *nfile = 0;
    return derive(doc, path, &c, &f, err, n);
}
