/* nsga2 run identity: what a checkpoint belongs to (see hw_nsga2_identity in nsga2.h), as an ordered
 * list of key/value text entries, and the content hash callers use to identify their problem files.
 *
 * Doubles are written in a short decimal form that reads back to the same bits (%.{6..17}g), so
 * entries compare exactly as text and stay readable in a mismatch message. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "nsga2/internal.h"

#define HASH_FILE_MAX (1L << 30)

uint64_t hw_nsga2_hash_bytes(uint64_t h, const void *data, size_t n) { return hw_fnv1a(h, data, n); }

int hw_nsga2_hash_file(const char *path, uint64_t *h, char *err, size_t errn)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        fclose(fp);
        return hw_errorf(err, errn, HW_ERR_IO, "%s: not a regular file", path);
    }
    unsigned char buf[16384]; /* not larger: each fresh stack page costs a fault */
    size_t k;
    long total = 0;
    uint64_t v = *h;
    while ((k = fread(buf, 1, sizeof buf, fp)) > 0) {
        total += (long)k;
        if (total > HASH_FILE_MAX) {
            fclose(fp);
            return hw_errorf(err, errn, HW_ERR_LIMIT, "%s: larger than %ld bytes", path, HASH_FILE_MAX);
        }
        v = hw_fnv1a(v, buf, k);
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: read error", path);
    *h = v;
    return 0;
}

/* The first of %.6g .. %.17g that reads back to v exactly (%g drops trailing zeros: 20, 0.9). */
static void fmt_double(char *buf, size_t n, double v)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

static int valid_key(const char *k)
{
    size_t n = strlen(k);
    if (n == 0 || n >= HW_NAME_MAX)
        return 0;
    for (const char *c = k; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_' ||
              *c == '.' || *c == '-'))
            return 0;
    return 1;
}

static int valid_value(const char *v)
{
    for (const unsigned char *c = (const unsigned char *)v; *c; c++)
        if (*c < 0x20 || *c == 0x7f)
            return 0;
    return 1;
}

/* Growable text buffer for one value. */
typedef struct sbuf {
    char *s;
    size_t len, cap;
    int nomem;
} sbuf;

static void sb_add(sbuf *b, const char *t)
{
    size_t k = strlen(t);
    if (b->nomem)
        return;
    if (b->len + k + 1 > b->cap) {
        size_t cap = 2 * (b->len + k + 1);
        char *ns = realloc(b->s, cap);
        if (ns == NULL) {
            b->nomem = 1;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
    memcpy(b->s + b->len, t, k + 1);
    b->len += k;
}

static int add_entry(hw_nsga2 *r, const char *key, const char *val)
{
    char **nk = realloc(r->id_key, sizeof *nk * (size_t)(r->nid + 1));
    if (nk == NULL)
        return HW_ERR_NOMEM;
    r->id_key = nk;
    char **nv = realloc(r->id_val, sizeof *nv * (size_t)(r->nid + 1));
    if (nv == NULL)
        return HW_ERR_NOMEM;
    r->id_val = nv;
    char *k = malloc(strlen(key) + 1), *v = malloc(strlen(val) + 1);
    if (k == NULL || v == NULL) {
        free(k);
        free(v);
        return HW_ERR_NOMEM;
    }
    strcpy(k, key);
    strcpy(v, val);
    r->id_key[r->nid] = k;
    r->id_val[r->nid] = v;
    r->nid++;
    return 0;
}

static int add_double(hw_nsga2 *r, const char *key, double v)
{
    char buf[40];
    fmt_double(buf, sizeof buf, v);
    return add_entry(r, key, buf);
}

static int add_vector(hw_nsga2 *r, const char *key, const double *v, int n)
{
    sbuf b = {0};
    char buf[40];
    for (int i = 0; i < n; i++) {
        fmt_double(buf, sizeof buf, v[i]);
        if (i > 0)
            sb_add(&b, " ");
        sb_add(&b, buf);
    }
    int st = b.nomem ? HW_ERR_NOMEM : add_entry(r, key, b.s ? b.s : "");
    free(b.s);
    return st;
}

void hw_nsga2_identity_free(hw_nsga2 *r)
{
    for (int i = 0; i < r->nid; i++) {
        free(r->id_key[i]);
        free(r->id_val[i]);
    }
    free(r->id_key);
    free(r->id_val);
    r->id_key = r->id_val = NULL;
    r->nid = 0;
}

int hw_nsga2_identity_build(hw_nsga2 *r, char *err, size_t errn)
{
    const hw_nsga2_identity *id = &r->cfg.identity;
    const hw_nsga2_ops *o = &r->cfg.ops;
    const char *name = id->name ? id->name : "", *prog = id->program ? id->program : "";
    if (!valid_value(name) || !valid_value(prog))
        return hw_errorf(err, errn, HW_ERR_INVALID, "identity: name and program must not contain control characters");
    if (id->nfields < 0 || (id->nfields > 0 && id->fields == NULL))
        return hw_errorf(err, errn, HW_ERR_INVALID, "identity: %d fields but no array", id->nfields);
    char hash[24], num[32];
    if (id->hash != 0)
        snprintf(hash, sizeof hash, "%016llx", (unsigned long long)id->hash);
    else
        snprintf(hash, sizeof hash, "none");
    r->hash_alt[0] = '\0';
    if (id->hash_alt != 0)
        snprintf(r->hash_alt, sizeof r->hash_alt, "%016llx", (unsigned long long)id->hash_alt);
    const char *init = o->init == hw_nsga2_init_uniform ? "uniform" : "custom";
    const char *sel = o->select == hw_nsga2_select_tournament        ? "tournament"
                      : o->select == hw_nsga2_select_rank_tournament ? "rank-tournament"
                                                                     : "custom";
    const char *cx = o->crossover == hw_nsga2_crossover_sbx ? "sbx" : "custom";
    const char *mu = o->mutate == hw_nsga2_mutate_pm ? "polynomial" : "custom";
    int st = 0;
    st = st ? st : add_entry(r, "library", HW_NSGA2_VERSION);
    st = st ? st : add_entry(r, "name", name);
    st = st ? st : add_entry(r, "hash", hash);
    st = st ? st : add_entry(r, "program", prog);
    snprintf(num, sizeof num, "%d", r->cfg.pop_size);
    st = st ? st : add_entry(r, "population", num);
    snprintf(num, sizeof num, "%d", r->prob.nvar);
    st = st ? st : add_entry(r, "nvar", num);
    snprintf(num, sizeof num, "%d", r->prob.nobj);
    st = st ? st : add_entry(r, "nobj", num);
    snprintf(num, sizeof num, "%d", r->prob.ncon);
    st = st ? st : add_entry(r, "ncon", num);
    snprintf(num, sizeof num, "%llu", (unsigned long long)r->cfg.seed);
    st = st ? st : add_entry(r, "seed", num);
    st = st ? st : add_double(r, "pc", r->cfg.pc);
    st = st ? st : add_double(r, "eta_c", r->cfg.eta_c);
    st = st ? st : add_double(r, "pm", r->cfg.pm);
    st = st ? st : add_double(r, "eta_m", r->cfg.eta_m);
    st = st ? st : add_entry(r, "init", init);
    st = st ? st : add_entry(r, "select", sel);
    st = st ? st : add_entry(r, "crossover", cx);
    st = st ? st : add_entry(r, "mutate", mu);
    st = st ? st : add_vector(r, "lower", r->lower, r->prob.nvar);
    st = st ? st : add_vector(r, "upper", r->upper, r->prob.nvar);
    /* the budget: recorded with the identity, compared by the checkpoint's load (an extension may
     * raise it), not by hw_nsga2_identity_compare */
    snprintf(num, sizeof num, "%d", r->cfg.generations);
    st = st ? st : add_entry(r, "generations", num);
    snprintf(num, sizeof num, "%ld", r->cfg.max_evals);
    st = st ? st : add_entry(r, "max_evals", num);
    int nown = r->nid;
    for (int i = 0; i < id->nfields && st == 0; i++) {
        const char *k = id->fields[i].key, *v = id->fields[i].value ? id->fields[i].value : "";
        if (k == NULL || !valid_key(k))
            return hw_errorf(err, errn, HW_ERR_INVALID,
                             "identity field %d: key '%s' must be 1-%d characters of A-Z a-z 0-9 _ . -", i,
                             k ? k : "(null)", HW_NAME_MAX - 1);
        if (!valid_value(v))
            return hw_errorf(err, errn, HW_ERR_INVALID, "identity field '%s': value has control characters", k);
        for (int j = 0; j < r->nid; j++)
            if (strcmp(r->id_key[j], k) == 0)
                return hw_errorf(err, errn, HW_ERR_INVALID, "identity field '%s': %s", k,
                                 j < nown ? "the run records this entry itself" : "given twice");
        st = add_entry(r, k, v);
    }
    if (st != 0)
        return hw_errorf(err, errn, st, "identity: %s", hw_status_string(st));
    return 0;
}

/* Append to msg (of n bytes, NUL-terminated). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void cat(char *msg, size_t n, const char *fmt, ...)
{
    size_t len = strlen(msg);
    if (len + 1 >= n)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg + len, n - len, fmt, ap);
    va_end(ap);
}

/* A value for a message: at most 60 characters, "..." when cut. */
static const char *shown(const char *v, char *buf, size_t n)
{
    if (strlen(v) <= 60)
        return v;
    snprintf(buf, n, "%.57s...", v);
    return buf;
}

static int count_items(const char *s)
{
    int k = 1;
    for (; *s; s++)
        k += *s == ' ';
    return k;
}

/* Describe one differing entry; for two lists (space-separated) of which one has more than 4 items,
 * the first item that differs, or the counts. */
static void describe_diff(char *msg, size_t n, const char *key, const char *ck, const char *run)
{
    char b1[64], b2[64];
    int nck = count_items(ck), nrun = count_items(run);
    if (nck > 1 && nrun > 1 && (nck > 4 || nrun > 4)) {
        const char *a = ck, *b = run;
        for (int item = 1;; item++) {
            int la = (int)strcspn(a, " "), lb = (int)strcspn(b, " ");
            if (la != lb || strncmp(a, b, (size_t)la) != 0) {
                cat(msg, n, "%s item %d: checkpoint '%.*s', this run '%.*s'", key, item, la < 60 ? la : 60, a,
                    lb < 60 ? lb : 60, b);
                return;
            }
            if (a[la] == '\0' || b[lb] == '\0') {
                cat(msg, n, "%s: checkpoint %d items, this run %d", key, nck, nrun);
                return;
            }
            a += la + 1;
            b += lb + 1;
        }
    }
    cat(msg, n, "%s: checkpoint '%s', this run '%s'", key, shown(ck, b1, sizeof b1), shown(run, b2, sizeof b2));
}

int hw_nsga2_is_budget_key(const char *key)
{
    return strcmp(key, "generations") == 0 || strcmp(key, "max_evals") == 0;
}

int hw_nsga2_identity_compare(const hw_nsga2 *r, int n, char *const *key, char *const *val, char *msg,
                              size_t msgn)
{
    int ndiff = 0;
    char b[64];
    msg[0] = '\0';
    for (int i = 0; i < r->nid; i++) {
        if (hw_nsga2_is_budget_key(r->id_key[i]))
            continue;
        int j = 0;
        while (j < n && strcmp(key[j], r->id_key[i]) != 0)
            j++;
        if (j < n && (strcmp(val[j], r->id_val[i]) == 0 ||
                      (r->hash_alt[0] && strcmp(r->id_key[i], "hash") == 0 && strcmp(val[j], r->hash_alt) == 0)))
            continue;
        cat(msg, msgn, "%s", ndiff++ > 0 ? "; " : "");
        if (j < n)
            describe_diff(msg, msgn, r->id_key[i], val[j], r->id_val[i]);
        else
            cat(msg, msgn, "%s: not in the checkpoint, this run '%s'", r->id_key[i], shown(r->id_val[i], b, sizeof b));
    }
    for (int j = 0; j < n; j++) {
        if (hw_nsga2_is_budget_key(key[j]))
            continue;
        int i = 0;
        while (i < r->nid && strcmp(key[j], r->id_key[i]) != 0)
            i++;
        if (i < r->nid)
            continue;
        cat(msg, msgn, "%s", ndiff++ > 0 ? "; " : "");
        cat(msg, msgn, "%s: checkpoint '%s', not in this run", key[j], shown(val[j], b, sizeof b));
    }
    return ndiff;
}
