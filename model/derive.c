/* hillwalk — a model file derived from a base model file: a variant written as its differences.
 *
 *   name: endo2012_amputee_walker         # the variant's own name (default: the base's)
 *   base: endo2012_walker.yaml            # the model it varies: relative to this file, or absolute
 *   remove: [muscles.list.AP_r, secs.AD_r]                   # entries of the base, removed
 *   replace: {secs.AKP_r: {name: AG_r, joint: knee_r, sign: -1, stiffness: 120}}   # in place
 *   set: {controllers.terms.ap_f.leg: l, run.duration: 10}   # scalar entries, overridden or added
 *   add: {secs: [{name: X_l, ...}], prosthesis: {...}}       # appended to a list of the base, or
 *                                                            # a key its map does not have yet
 *
 * A path is the model file's keys joined by '.', as a parameter path (model/walker_params.c): a map
 * entry by its key, a list entry by its `name:` (an entry of a list of names, such as a machine's
 * `states:`, by the name itself).  Entries without a name, or sharing one, are picked by what they
 * hold: `state_machines.ankle.entry[engage=AD_$leg]`, `controllers.terms.s0_hip[muscle=HF_$leg]`
 * (after a list's key or an entry's name; up to four conditions key=value joined by ',', each
 * comparing a scalar of the entry).  Names are compared as written; a name with `$leg` that no
 * entry is written with names every leg's copy (`secs.KE_$leg.stiffness`: KE_l and KE_r, the legs
 * of the model's `legs:`, as in parameter paths; conditions are compared as written).  A path
 * may name several entries (the two terms called hat_pd): remove and set act on each, replace and
 * an add to a list need exactly one.
 *
 * The operations run in the order remove, replace, set, add (each in the order written), each on
 * the base as the earlier ones left it, and the variant's `name:` last.  A section is edited where
 * the loaders read it (model/sections.h: the first file that has it; secs, ligaments, springs and
 * achilles together, gravity and points with bodies), so a section the base takes from an include
 * is edited in that include's document, and a new section joins the ones it is read with.
 *
 * Every path names something of the base, else "file:line: remove: 'secs.AD_x' not found in base
 * B.yaml (secs has no entry 'AD_x'); expected ...".  add names a list of the base or a key new to an
 * existing map of it (an existing key is replace's or set's); set's value is a scalar and what it
 * overrides must be one (a structure is replace's).  Nothing here knows a value of the base: a
 * variant stays a variant of whatever its base says. */
#include "model/derive_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/hw.h"

#define MAX_SEGS 16
#define MAX_CONDS 4
#define SEG_MAX 128
#define MAX_MATCH 256

typedef struct seg {
    char key[SEG_MAX];
    int nc;
    char ck[MAX_CONDS][SEG_MAX], cv[MAX_CONDS][SEG_MAX];
} seg;

typedef struct dpath {
    seg s[MAX_SEGS];
    int n;
} dpath;

/* An entry found by a path: the i-th entry of parent. */
typedef struct match {
    const hw_node *parent;
    int i;
} match;

/* Where an operation was written: its key's file and line. */
typedef struct where {
    const char *file;
    int line;
} where;

typedef struct ctx {
    hw_model_docs *d;
    const char *base;     /* the base file, for messages */
    char *err;
    size_t n;
} ctx;

/* ---- paths ------------------------------------------------------------------------------------ */

static int copy_part(char *dst, const char *src, size_t len)
{
    if (len == 0 || len >= SEG_MAX)
        return -1;
    memcpy(dst, src, len);
    dst[len] = '\0';
    return 0;
}

/* Parse "a.b[k=v,k2=v2].c" into p; -1 with the reason in why. */
static int parse_path(const char *text, dpath *p, char *why, size_t wn)
{
    memset(p, 0, sizeof *p);
    const char *c = text;
    for (;;) {
        if (p->n == MAX_SEGS) {
            snprintf(why, wn, "more than %d parts", MAX_SEGS);
            return -1;
        }
        seg *s = &p->s[p->n++];
        size_t k = strcspn(c, ".[]=,");
        if (copy_part(s->key, c, k)) {
            snprintf(why, wn, "an empty or overlong name at '%.40s'", c);
            return -1;
        }
        c += k;
        if (*c == '[') {
            c++;
            for (;;) {
                if (s->nc == MAX_CONDS) {
                    snprintf(why, wn, "more than %d conditions in [...]", MAX_CONDS);
                    return -1;
                }
                size_t a = strcspn(c, ".[]=,");
                if (c[a] != '=' || copy_part(s->ck[s->nc], c, a)) {
                    snprintf(why, wn, "a condition that is not key=value at '%.40s'", c);
                    return -1;
                }
                c += a + 1;
                size_t b = strcspn(c, "[]=,");
                if ((c[b] != ',' && c[b] != ']') || copy_part(s->cv[s->nc], c, b)) {
                    snprintf(why, wn, "a condition that is not key=value at '%.40s'", c);
                    return -1;
                }
                s->nc++;
                c += b + 1;
                if (c[-1] == ']')
                    break;
            }
        }
        if (*c == '\0')
            return 0;
        if (*c != '.') {
            snprintf(why, wn, "unexpected '%c' at '%.40s'", *c, c);
            return -1;
        }
        c++;
    }
}

/* "a.b[k=v]" of parts s[0, n) (the top level for none). */
static void path_text(const seg *segs, int n, char *b, size_t bn)
{
    size_t used = 0;
    b[0] = '\0';
    if (n == 0)
        snprintf(b, bn, "the top level");
    for (int i = 0; i < n && used < bn; i++) {
        const seg *s = &segs[i];
        used += (size_t)snprintf(b + used, bn - used, "%s%s", i ? "." : "", s->key);
        for (int c = 0; c < s->nc && used < bn; c++)
            used += (size_t)snprintf(b + used, bn - used, "%s%s=%s%s", c ? "," : "[", s->ck[c],
                                     s->cv[c], c + 1 == s->nc ? "]" : "");
    }
}

static int scalar_is(const hw_node *map, const char *key, const char *want)
{
    const char *v = hw_node_scalar(hw_node_get(map, key));
    return v && strcmp(v, want) == 0;
}

static int conds_hold(const seg *s, const hw_node *item)
{
    for (int c = 0; c < s->nc; c++)
        if (hw_node_kind_of(item) != HW_NODE_MAP || !scalar_is(item, s->ck[c], s->cv[c]))
            return 0;
    return 1;
}

/* The document that holds top-level section `key` for the loaders (model/sections.h): secs,
 * ligaments, springs, achilles in the first file with any of them; gravity and points in the file
 * with the bodies; the others in the first file that has them; else (and for the sections only the
 * model file itself holds) the model file. */
static int home_doc(const hw_model_docs *d, const char *key)
{
    static const char *const secs[] = {"secs", "ligaments", "springs", "achilles", NULL};
    int group = 0;
    for (int k = 0; secs[k]; k++)
        group |= strcmp(key, secs[k]) == 0;
    for (int i = 0; i < d->n; i++) {
        const hw_node *r = hw_doc_root(d->doc[i]);
        if (group) {
            for (int k = 0; secs[k]; k++)
                if (hw_node_get(r, secs[k]))
                    return i;
        } else if (strcmp(key, "gravity") == 0 || strcmp(key, "points") == 0) {
            if (hw_node_get(r, "bodies"))
                return i;
        } else if (hw_node_get(r, key)) {
            return i;
        }
    }
    return 0;
}

/* The entries of the nodes pos[0, nat) that part s names, appended to out[*nm]: a key of a map
 * (with [...]: the entries of the list under it that hold the conditions), an entry of a list by
 * its name.  *sel_not_list: [...] after a key that is not a list; *over: more than MAX_MATCH. */
static void step(const hw_node *const *pos, int nat, const seg *s, match *out, int *nm,
                 int *sel_not_list, int *over)
{
    for (int a = 0; a < nat; a++) {
        const hw_node *node = pos[a];
        if (hw_node_kind_of(node) == HW_NODE_MAP) {
            int i = 0;
            while (i < hw_node_size(node) && strcmp(hw_node_key_at(node, i), s->key) != 0)
                i++;
            if (i == hw_node_size(node))
                continue;
            if (s->nc == 0) {
                if (*nm < MAX_MATCH)
                    out[(*nm)++] = (match){node, i};
                else
                    *over = 1;
                continue;
            }
            const hw_node *list = hw_node_at(node, i);
            if (hw_node_kind_of(list) != HW_NODE_SEQ) {
                *sel_not_list = 1;
                continue;
            }
            for (int j = 0; j < hw_node_size(list); j++)
                if (conds_hold(s, hw_node_at(list, j))) {
                    if (*nm < MAX_MATCH)
                        out[(*nm)++] = (match){list, j};
                    else
                        *over = 1;
                }
        } else if (hw_node_kind_of(node) == HW_NODE_SEQ) {
            for (int j = 0; j < hw_node_size(node); j++) {
                const hw_node *item = hw_node_at(node, j);
                const char *name = hw_node_kind_of(item) == HW_NODE_MAP
                                       ? hw_node_scalar(hw_node_get(item, "name"))
                                       : hw_node_scalar(item);
                if (name && strcmp(name, s->key) == 0 && conds_hold(s, item)) {
                    if (*nm < MAX_MATCH)
                        out[(*nm)++] = (match){node, j};
                    else
                        *over = 1;
                }
            }
        }
    }
}

/* The entries the first np parts of p name, from the top level down; 0 with them in out[*nout], or
 * -1 with what is missing in why.  A part whose name holds "$leg" and that names nothing as written
 * names each leg's copy (the legs: of the model file, as in parameter paths). */
static int resolve(const ctx *c, const dpath *p, int np, match *out, int *nout, char *why, size_t wn)
{
    const hw_node *pos[MAX_MATCH];
    int nat = 1;
    pos[0] = hw_doc_root(c->d->doc[home_doc(c->d, p->s[0].key)]);
    *nout = 0;
    const hw_node *legs = hw_node_get(hw_doc_root(c->d->doc[0]), "legs");
    for (int k = 0; k < np; k++) {
        const seg *s = &p->s[k];
        int nm = 0, sel_not_list = 0, over = 0;
        step(pos, nat, s, out, &nm, &sel_not_list, &over);
        const char *tag = strstr(s->key, "$leg");
        if (nm == 0 && tag) /* no entry written with $leg: every leg's copy */
            for (int l = 0; l < hw_node_size(legs); l++) {
                const char *leg = hw_node_scalar(hw_node_get(hw_node_at(legs, l), "name"));
                seg t = *s;
                int w = leg ? snprintf(t.key, sizeof t.key, "%.*s%s%s", (int)(tag - s->key),
                                       s->key, leg, tag + 4)
                            : -1;
                if (w > 0 && (size_t)w < sizeof t.key)
                    step(pos, nat, &t, out, &nm, &sel_not_list, &over);
            }
        char pre[512], here[512];
        path_text(p->s, k, pre, sizeof pre);
        path_text(s, 1, here, sizeof here);
        if (over) {
            snprintf(why, wn, "%.200s%s%.200s names more than %d entries", k ? pre : "",
                     k ? "." : "", here, MAX_MATCH);
            return -1;
        }
        if (nm == 0) {
            const hw_node *last = pos[0];
            if (sel_not_list)
                snprintf(why, wn, "%.200s%s%.100s is not a list: [...] picks list entries",
                         k ? pre : "", k ? "." : "", s->key);
            else if (hw_node_kind_of(last) == HW_NODE_SCALAR)
                snprintf(why, wn, "%.200s is a value, not a mapping or list", pre);
            else
                snprintf(why, wn, "%.200s has no %s '%.200s'", pre,
                         hw_node_kind_of(last) == HW_NODE_MAP ? "key" : "entry", here);
            return -1;
        }
        *nout = nm;
        nat = 0;
        for (int m = 0; m < nm; m++)
            pos[nat++] = hw_node_at(out[m].parent, out[m].i);
    }
    return 0;
}

/* ---- operations ------------------------------------------------------------------------------- */

static int werr(const ctx *c, const where *w, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static int werr(const ctx *c, const where *w, int status, const char *fmt, ...)
{
    if (c->err == NULL || c->n == 0)
        return status;
    int used = snprintf(c->err, c->n, "%s:%d: ", w->file, w->line);
    if (used < 0 || (size_t)used >= c->n)
        return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + used, c->n - (size_t)used, fmt, ap);
    va_end(ap);
    hw_text_sanitize(c->err);
    return status;
}

static int not_found(const ctx *c, const where *at, const char *op, const char *text, const char *why,
                     const char *expected)
{
    return werr(c, at, HW_ERR_NOTFOUND, "%s: '%s' not found in base %s (%s); expected %s", op, text,
                c->base, why, expected);
}

static int bad_path(const ctx *c, const where *at, const char *op, const char *text, const char *why)
{
    return werr(c, at, HW_ERR_PARSE,
                "%s: path '%s': %s; expected keys and names joined by '.', e.g. muscles.list.AP_r "
                "or state_machines.ankle.entry[engage=AD_$leg]", op, text, why);
}

static int nomem(const ctx *c) { return hw_errorf(c->err, c->n, HW_ERR_NOMEM, "out of memory"); }

/* The doc that owns a node found by resolve (the edit functions take it). */
static hw_doc *owner(const ctx *c, const dpath *p) { return c->d->doc[home_doc(c->d, p->s[0].key)]; }

/* Operation op's path text parsed into *p: 0, or bad_path's error. */
static int op_path(const ctx *c, const where *at, const char *op, const char *text, dpath *p)
{
    char why[512];
    return parse_path(text, p, why, sizeof why) ? bad_path(c, at, op, text, why) : 0;
}

/* The entries that operation op's path text names (parsed into *p) into m[*nm]: 0, or the error
 * (bad_path's, or not_found's with `expected`). */
static int op_entries(const ctx *c, const where *at, const char *op, const char *text,
                      const char *expected, dpath *p, match *m, int *nm)
{
    char why[512];
    int st = op_path(c, at, op, text, p);
    if (st == 0 && resolve(c, p, p->n, m, nm, why, sizeof why))
        st = not_found(c, at, op, text, why, expected);
    return st;
}

static int op_remove(const ctx *c, const where *at, const char *text)
{
    if (!text)
        return werr(c, at, HW_ERR_PARSE,
                    "remove: an entry that is not a path; expected a list of paths");
    dpath p;
    match m[MAX_MATCH];
    int nm, st;
    if ((st = op_entries(c, at, "remove", text, "an entry the base has", &p, m, &nm)))
        return st;
    hw_doc *doc = owner(c, &p);
    /* later entries first, so the indices of the others stay valid */
    for (int a = 0; a < nm; a++)
        for (int b = a + 1; b < nm; b++)
            if (m[b].parent == m[a].parent && m[b].i > m[a].i) {
                match t = m[a];
                m[a] = m[b];
                m[b] = t;
            }
    for (int a = 0; a < nm; a++)
        if (hw_doc_remove(doc, m[a].parent, m[a].i))
            return nomem(c);
    return 0;
}

static int op_replace(const ctx *c, const where *at, const char *text, const hw_node *value)
{
    dpath p;
    match m[MAX_MATCH];
    int nm, st;
    if ((st = op_entries(c, at, "replace", text, "an entry the base has (a new one is add's)", &p, m,
                         &nm)))
        return st;
    if (nm > 1)
        return werr(c, at, HW_ERR_PARSE,
                    "replace: '%s' names %d entries of base %s; expected one (pick it with "
                    "[key=value])", text, nm, c->base);
    return hw_doc_replace(owner(c, &p), m[0].parent, m[0].i, value) ? nomem(c) : 0;
}

/* The maps that parts [0, n-1) of p name (the top level for n == 1); -1 after an error. */
static int parent_maps(const ctx *c, const where *at, const char *op, const char *text, const dpath *p,
                       match *m, int *nm, const hw_node **maps)
{
    char why[512];
    if (p->s[p->n - 1].nc)
        return bad_path(c, at, op, text, "its last part names a key, without [...]");
    if (p->n == 1) {
        maps[0] = hw_doc_root(owner(c, p));
        *nm = 1;
        return 0;
    }
    if (resolve(c, p, p->n - 1, m, nm, why, sizeof why))
        return not_found(c, at, op, text, why, "a mapping the base has");
    for (int a = 0; a < *nm; a++) {
        maps[a] = hw_node_at(m[a].parent, m[a].i);
        if (hw_node_kind_of(maps[a]) != HW_NODE_MAP) {
            char pre[512];
            path_text(p->s, p->n - 1, pre, sizeof pre);
            return werr(c, at, HW_ERR_PARSE,
                        "%s: '%s': %s in base %s is not a mapping; expected a path to a "
                        "key of a mapping%s", op, text, pre, c->base,
                        strcmp(op, "set") == 0 ? " (an entry of a list is replace's)" : "");
        }
    }
    return 0;
}

static int op_set(const ctx *c, const where *at, const char *text, const hw_node *value)
{
    dpath p;
    int st;
    if ((st = op_path(c, at, "set", text, &p)))
        return st;
    if (hw_node_kind_of(value) != HW_NODE_SCALAR)
        return hw_node_errorf(value, c->err, c->n, HW_ERR_PARSE,
                              "set: the value of '%s' is %s; expected a scalar (a structure is "
                              "replace's)", text,
                              hw_node_kind_of(value) == HW_NODE_MAP ? "a mapping" : "a list");
    match m[MAX_MATCH];
    const hw_node *maps[MAX_MATCH];
    int nm;
    if ((st = parent_maps(c, at, "set", text, &p, m, &nm, maps)))
        return st;
    const char *key = p.s[p.n - 1].key;
    if (p.n == 1 && !hw_node_get(maps[0], key))
        return not_found(c, at, "set", text, "no such top-level entry",
                         "an entry the base has (a new section is add's)");
    hw_doc *doc = owner(c, &p);
    for (int a = 0; a < nm; a++) {
        const hw_node *old = hw_node_get(maps[a], key);
        if (old && hw_node_kind_of(old) != HW_NODE_SCALAR)
            return werr(c, at, HW_ERR_PARSE,
                        "set: '%s' is %s in base %s (%s:%d); expected a scalar entry (a "
                        "structure is replace's)", text,
                        hw_node_kind_of(old) == HW_NODE_MAP ? "a mapping" : "a list",
                        c->base, hw_node_file(old), hw_node_line(old));
        int i = 0;
        while (old && hw_node_at(maps[a], i) != old)
            i++;
        st = old ? hw_doc_replace(doc, maps[a], i, value)
                 : hw_doc_map_add(doc, maps[a], key, at->file, at->line, value);
        if (st)
            return nomem(c);
    }
    return 0;
}

/* An existing list gets the entries appended; a path the base does not have (its parent there) gets
 * the new key: so a failed look-up is not add's error, unlike replace's and remove's. */
static int op_add(const ctx *c, const where *at, const char *text, const hw_node *value)
{
    dpath p;
    char why[512];
    int st;
    if ((st = op_path(c, at, "add", text, &p)))
        return st;
    match m[MAX_MATCH];
    int nm;
    hw_doc *doc = owner(c, &p);
    if (resolve(c, &p, p.n, m, &nm, why, sizeof why) == 0) {
        const hw_node *list = hw_node_at(m[0].parent, m[0].i);
        if (nm > 1 || hw_node_kind_of(list) != HW_NODE_SEQ)
            return werr(c, at, HW_ERR_PARSE,
                        "add: '%s' is already in base %s (%s:%d)%s; expected a list to "
                        "append to or a new key (an existing entry is replace's or set's)",
                        text, c->base, hw_node_file(list), hw_node_line(list),
                        nm > 1 ? " more than once" : "");
        if (hw_node_kind_of(value) != HW_NODE_SEQ)
            return hw_node_errorf(value, c->err, c->n, HW_ERR_PARSE,
                                  "add: '%s' is a list in base %s; expected a list of the entries to "
                                  "append", text, c->base);
        for (int i = 0; i < hw_node_size(value); i++)
            if (hw_doc_seq_add(doc, list, hw_node_at(value, i)))
                return nomem(c);
        return 0;
    }
    const hw_node *maps[MAX_MATCH];
    if ((st = parent_maps(c, at, "add", text, &p, m, &nm, maps)))
        return st;
    if (p.n == 1) {
        const char *const *known = hw_sections_known();
        while (*known && strcmp(*known, p.s[0].key) != 0)
            known++;
        if (!*known)
            return werr(c, at, HW_ERR_PARSE,
                        "add: '%s' is not a section of a model file; expected one of the "
                        "sections of model/sections.c", text);
    }
    for (int a = 0; a < nm; a++)
        if (hw_doc_map_add(doc, maps[a], p.s[p.n - 1].key, at->file, at->line, value))
            return nomem(c);
    return 0;
}

/* Run operation `op` (remove, replace, set, add) of the derived file's root. */
static int run_op(const ctx *c, const hw_node *root, const char *op)
{
    const hw_node *ops = hw_node_get(root, op);
    if (!ops)
        return 0;
    int st;
    if (strcmp(op, "remove") == 0) {
        if ((st = hw_node_expect(ops, HW_NODE_SEQ, "remove (a list of paths)", c->err, c->n)))
            return st;
        for (int i = 0; i < hw_node_size(ops); i++) {
            const hw_node *e = hw_node_at(ops, i);
            const where w = {hw_node_file(e), hw_node_line(e)};
            if ((st = op_remove(c, &w, hw_node_scalar(e))))
                return st;
        }
        return 0;
    }
    char what[64];
    snprintf(what, sizeof what, "%s (a mapping of path: value)", op);
    if ((st = hw_node_expect(ops, HW_NODE_MAP, what, c->err, c->n)))
        return st;
    for (int i = 0; i < hw_node_size(ops); i++) {
        const char *text = hw_node_key_at(ops, i);
        const hw_node *value = hw_node_at(ops, i);
        const where w = {hw_node_key_file(ops, i), hw_node_key_line(ops, i)};
        st = op[0] == 'r' ? op_replace(c, &w, text, value)
             : op[0] == 's' ? op_set(c, &w, text, value)
                            : op_add(c, &w, text, value);
        if (st)
            return st;
    }
    return 0;
}

/* ---- the derived file ---------------------------------------------------------------------------- */

int hw_model_derive(hw_model_docs *d, hw_doc *raw, unsigned long long dev, unsigned long long ino,
                    const hw_derive_chain *chain, char *err, size_t n)
{
    static const char *const keys[] = {"name", "base", "remove", "replace", "set", "add", NULL};
    const char *path = hw_doc_name(raw);
    const hw_node *root = hw_doc_root(raw);
    const hw_node *bn = hw_node_get(root, "base");
    const char *bf = hw_node_scalar(bn);
    int st = 0;
    for (int i = 0; i < hw_node_size(root) && st == 0; i++) {
        const char *key = hw_node_key_at(root, i);
        int ok = 0;
        for (int k = 0; keys[k] && !ok; k++)
            ok = strcmp(keys[k], key) == 0;
        if (!ok)
            st = hw_errorf(err, n, HW_ERR_PARSE,
                           "%s:%d: section '%s' in a derived file; expected its change to the base "
                           "as an operation (remove:, replace:, set:, add:)%s",
                           path, hw_node_key_line(root, i), key,
                           strcmp(key, "include") == 0 ? " (a derived file has its base's includes)"
                                                       : "");
    }
    if (st == 0 && (!bf || !*bf))
        st = hw_node_errorf(bn, err, n, HW_ERR_PARSE, "base: expected the file name of a model file");
    if (st == 0 && hw_node_get(root, "name") && !hw_node_scalar(hw_node_get(root, "name")))
        st = hw_node_errorf(hw_node_get(root, "name"), err, n, HW_ERR_PARSE,
                            "name: expected a text value");
    char full[2048] = "";
    if (st == 0) {
        const char *slash = strrchr(path, '/');
        int w = bf[0] == '/' || !slash ? snprintf(full, sizeof full, "%s", bf)
                                       : snprintf(full, sizeof full, "%.*s%s",
                                                  (int)(slash - path + 1), path, bf);
        if (w < 0 || (size_t)w >= sizeof full)
            st = hw_node_errorf(bn, err, n, HW_ERR_LIMIT, "base: file name too long");
    }
    /* the chain of derived files with this one: a base among them is a cycle */
    hw_derive_chain in = *chain;
    if (st == 0 && in.n >= HW_MODEL_MAX_DEPTH)
        st = hw_node_errorf(bn, err, n, HW_ERR_LIMIT,
                            "base %s: bases nested deeper than %d levels; expected a shorter chain",
                            bf, HW_MODEL_MAX_DEPTH);
    struct stat sb;
    memset(&sb, 0, sizeof sb);
    if (st == 0) {
        in.dev[in.n] = dev;
        in.ino[in.n] = ino;
        in.path[in.n++] = path;
        if (stat(full, &sb) != 0)
            st = hw_node_errorf(bn, err, n, HW_ERR_IO, "base %s: cannot read %s; expected a model "
                                "file", bf, full);
    }
    for (int i = 0; st == 0 && i < in.n; i++)
        if (in.dev[i] == (unsigned long long)sb.st_dev && in.ino[i] == (unsigned long long)sb.st_ino) {
            char list[1024];
            size_t used = 0;
            for (int k = i; k < in.n && used < sizeof list; k++)
                used += (size_t)snprintf(list + used, sizeof list - used, "%.500s -> ", in.path[k]);
            if (used < sizeof list)
                snprintf(list + used, sizeof list - used, "%.500s", full);
            st = hw_node_errorf(bn, err, n, HW_ERR_PARSE,
                                "base %s: a cycle of bases (%s); expected a chain of bases that ends "
                                "in a model file without base:", bf, list);
        }
    hw_model_docs b;
    memset(&b, 0, sizeof b);
    if (st == 0)
        st = hw_model_docs_load_chain(&b, full, &in, err, n);
    /* the base's documents, the first copied under this file's name */
    hw_doc *top = st == 0 ? hw_doc_copy(b.doc[0], path, err, n) : NULL;
    if (st == 0 && !top)
        st = HW_ERR_NOMEM;
    if (st == 0) {
        d->doc[0] = top;
        d->parent[0] = -1;
        d->dev[0] = dev;
        d->ino[0] = ino;
        for (int i = 1; i < b.n; i++) {
            d->doc[i] = b.doc[i];
            b.doc[i] = NULL;
            d->parent[i] = b.parent[i];
            d->dev[i] = b.dev[i];
            d->ino[i] = b.ino[i];
        }
        d->n = b.n;
        size_t len = strlen(path);
        if ((d->file[0] = malloc(len + 1)) == NULL)
            st = HW_ERR_NOMEM;
        else
            memcpy(d->file[0], path, len + 1);
        d->nfile = 1;
        for (int i = 0; i < b.nfile; i++) {
            if (d->nfile < HW_MODEL_MAX_FILES) {
                d->file[d->nfile++] = b.file[i];
                b.file[i] = NULL;
            } else if (st == 0) {
                st = hw_errorf(err, n, HW_ERR_LIMIT, "%s: more than %d files in the model; expected "
                               "fewer includes and bases", path, HW_MODEL_MAX_FILES);
            }
        }
        if (st == HW_ERR_NOMEM)
            hw_errorf(err, n, st, "%s: out of memory", path);
    }
    hw_model_docs_free(&b);
    if (st == 0) {
        /* the base's includes are loaded already: the copy's list of them goes */
        const hw_node *troot = hw_doc_root(top);
        for (int i = 0; i < hw_node_size(troot); i++)
            if (strcmp(hw_node_key_at(troot, i), "include") == 0 && hw_doc_remove(top, troot, i))
                st = hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", path);
    }
    const ctx c = {d, full, err, n};
    static const char *const order[] = {"remove", "replace", "set", "add"};
    for (int k = 0; k < 4 && st == 0; k++)
        st = run_op(&c, root, order[k]);
    const hw_node *name = hw_node_get(root, "name");
    if (st == 0 && name) {
        const hw_node *troot = hw_doc_root(top);
        int i = 0;
        while (i < hw_node_size(troot) && strcmp(hw_node_key_at(troot, i), "name") != 0)
            i++;
        if (i < hw_node_size(troot) ? hw_doc_replace(top, troot, i, name)
                                    : hw_doc_map_add(top, troot, "name", path,
                                                     hw_node_line(name), name))
            st = hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", path);
    }
    hw_doc_destroy(&raw);
    return st;
}
