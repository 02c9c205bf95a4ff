/* nsga2 checkpoints: the complete state of a run after a generation, in a line-oriented text format
 * with every double of the state as a C99 hex float (%a), so a resumed run continues bit-identically.
 *
 *   hillwalk-nsga2-checkpoint 2
 *   id <key> <value>                               (the run's identity, one entry a line, see
 *   ...                                             hw_nsga2_identity: library, name, hash, program,
 *                                                   population, nvar, nobj, ncon, seed, pc, eta_c, pm,
 *                                                   eta_m, init, select, crossover, mutate, lower,
 *                                                   upper, generations, max_evals, then the
 *                                                   caller's fields)
 *   generation <g>
 *   evals <e>
 *   failures <total> <by kind 0..5>
 *   rng <s0> <s1> <s2> <s3>                        (16 hex digits each)
 *   ind <x (nvar)> <f (nobj)> <g (ncon)> <cv> <status> <rank> <crowd>     (N lines, doubles %a)
 *   end
 *
 * A load compares the identity entry by entry before it reads the state and refuses a checkpoint of
 * another run (or of format 1, which had no identity); the budget entries (generations, max_evals)
 * are the budget in force, compared by the last generation they allow (an extension raises them).  Written to <path>.tmp, fsync'ed and renamed
 * over <path>, so a reader (or a run killed at any instant, or a power loss) sees either the previous
 * or the new checkpoint, complete.  There is no archive: the population is the whole state. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "nsga2/internal.h"

#define MAGIC_PREFIX "hillwalk-nsga2-checkpoint "
#define MAGIC MAGIC_PREFIX "2"
#define MAX_ID_ENTRIES 4096

/* Trailing zero bits of m != 0. */
static inline int trailing_zero_bits(uint64_t m)
{
#if defined(__GNUC__)
    return __builtin_ctzll(m);
#else
    int n = 0;
    while (!(m & 1)) {
        m >>= 1;
        n++;
    }
    return n;
#endif
}

/* C99 %a of v, as glibc prints it ("0x1.8p+1", "0x0p+0", "0x0.0000000000001p-1022" for subnormals,
 * "inf", "-nan"), into out (at least HW_NSGA2_HEX_MAX bytes, not terminated); returns the length.
 * Hand-written because a checkpoint holds every double of the population and printf's %a is slow. */
int hw_nsga2_fmt_hex(char *out, double v)
{
    static const char hex[] = "0123456789abcdef";
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    char *o = out;
    int neg = (int)(u >> 63), e = (int)((u >> 52) & 0x7ff);
    uint64_t m = u & ((UINT64_C(1) << 52) - 1);
    if (neg)
        *o++ = '-';
    if (e == 0x7ff) {
        memcpy(o, m ? "nan" : "inf", 3);
        return (int)(o + 3 - out);
    }
    *o++ = '0';
    *o++ = 'x';
    *o++ = e == 0 ? '0' : '1';
    int exp = e == 0 ? (m ? -1022 : 0) : e - 1023;
    if (m != 0) {
        /* the 13 digits of the fraction, then cut after the last nonzero one (trailing zero digits
         * are the trailing zero bits of m, four to a digit) */
        *o++ = '.';
        const int nd = 13 - trailing_zero_bits(m) / 4;
        for (int k = 12; k >= 0; k--) {
            o[k] = hex[m & 0xf];
            m >>= 4;
        }
        o += nd;
    }
    *o++ = 'p';
    *o++ = exp < 0 ? '-' : '+';
    unsigned ax = (unsigned)(exp < 0 ? -exp : exp);
    if (ax >= 1000)
        *o++ = (char)('0' + ax / 1000);
    if (ax >= 100)
        *o++ = (char)('0' + ax / 100 % 10);
    if (ax >= 10)
        *o++ = (char)('0' + ax / 10 % 10);
    *o++ = (char)('0' + ax % 10);
    return (int)(o - out);
}

/* " %a" of each of v (n) at o; returns the end. */
static char *put_doubles(char *o, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        *o++ = ' ';
        o += hw_nsga2_fmt_hex(o, v[i]);
    }
    return o;
}

/* The whole checkpoint is formatted into one buffer and written with one write(), one fsync() of the
 * file (so the renamed file is complete on disk even after a power loss) and an atomic rename().  The
 * directory is not fsync'ed: if a power loss undoes the rename, the previous checkpoint (itself
 * complete and fsync'ed) is found, and a resume from it reaches the same result. */
/* The checkpoint's text goes to the file a buffer at a time (a whole one in memory would be about
 * 9 MB at N = 10 000: that many fresh pages to fault in), of 16 KiB or two rows: a larger buffer
 * saves write calls but faults in more fresh pages, which cost more. */
typedef struct ck_out {
    int fd, bad, err; /* err: errno of the failed write */
    char *buf;
    size_t n, cap, room; /* room: what one step may add before the buffer is written */
} ck_out;

static void ck_flush(ck_out *w)
{
    if (w->n > 0 && !w->bad && hw_write_full(w->fd, w->buf, w->n) != 0)
        w->bad = 1, w->err = errno;
    w->n = 0;
}

/* Room for the next step (at most w->room characters). */
static char *ck_reserve(ck_out *w)
{
    if (w->n + w->room > w->cap)
        ck_flush(w);
    return w->buf + w->n;
}

int hw_nsga2_save_checkpoint(const hw_nsga2 *r, const char *path, char *err, size_t errn)
{
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
        return hw_errorf(err, errn, HW_ERR_INVALID, "%s: path too long", path);
    const hw_nsga2_pop *p = &r->pop;
    size_t head = 256 + (size_t)HW_NSGA2_NKIND * 24;
    for (int i = 0; i < r->nid; i++)
        head += strlen(r->id_key[i]) + strlen(r->id_val[i]) + 5;
    const size_t row = ((size_t)p->nvar + (size_t)p->nobj + (size_t)p->ncon + 2) * (HW_NSGA2_HEX_MAX + 1) + 32;
    ck_out w = {-1, 0, 0, NULL, 0, 0, row > head ? row : head};
    w.cap = w.room * 2 > 16384 ? w.room * 2 : 16384;
    if ((w.buf = malloc(w.cap)) == NULL)
        return hw_errorf(err, errn, HW_ERR_NOMEM, "%s: out of memory for the checkpoint", path);
    w.fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (w.fd < 0) {
        int e = errno;
        free(w.buf);
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot write: %s", tmp, strerror(e));
    }
    char *o = ck_reserve(&w), *const h0 = o;
    size_t hc = w.room;
    o += snprintf(o, hc, "%s\n", MAGIC);
    for (int i = 0; i < r->nid; i++)
        o += snprintf(o, hc - (size_t)(o - h0), "id %s %s\n", r->id_key[i], r->id_val[i]);
    o += snprintf(o, hc - (size_t)(o - h0), "generation %d\nevals %ld\nfailures %ld", r->generation, r->evals,
                  r->failures);
    for (int k = 0; k < HW_NSGA2_NKIND; k++)
        o += snprintf(o, hc - (size_t)(o - h0), " %ld", r->fail_kind[k]);
    o += snprintf(o, hc - (size_t)(o - h0), "\nrng");
    for (int k = 0; k < 4; k++)
        o += snprintf(o, hc - (size_t)(o - h0), " %016" PRIx64, r->rng.s[k]);
    *o++ = '\n';
    HW_ASSERT((size_t)(o - h0) <= hc);
    w.n += (size_t)(o - h0);
    for (int i = 0; i < p->n; i++) {
        char *const r0 = o = ck_reserve(&w);
        memcpy(o, "ind", 3);
        o = put_doubles(o + 3, p->x + (size_t)i * p->nvar, p->nvar);
        o = put_doubles(o, p->f + (size_t)i * p->nobj, p->nobj);
        if (p->ncon > 0)
            o = put_doubles(o, p->g + (size_t)i * p->ncon, p->ncon);
        o = put_doubles(o, &p->cv[i], 1);
        *o++ = ' ';
        o += hw_fmt_long(o, p->status[i]);
        *o++ = ' ';
        o += hw_fmt_long(o, p->rank[i]);
        o = put_doubles(o, &p->crowd[i], 1);
        *o++ = '\n';
        HW_ASSERT((size_t)(o - r0) <= row);
        w.n += (size_t)(o - r0);
    }
    o = ck_reserve(&w);
    memcpy(o, "end\n", 4);
    w.n += 4;
    ck_flush(&w);
    int bad = w.bad, e = w.err;
    if (!bad && fsync(w.fd) != 0)
        bad = 1, e = errno;
    if (close(w.fd) != 0 && !bad)
        bad = 1, e = errno;
    free(w.buf);
    if (bad || rename(tmp, path) != 0) {
        e = bad ? e : errno;
        remove(tmp);
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot write checkpoint: %s", path, strerror(e));
    }
    return 0;
}

/* Reader state: one line at a time, tokens consumed left to right. */
typedef struct rd {
    FILE *fp;
    const char *path;
    char *line;
    size_t cap;
    int lineno;
    char *s;
    char *err;
    size_t errn;
} rd;

static int rd_line(rd *q, const char *key)
{
    if (getline(&q->line, &q->cap, q->fp) < 0)
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: unexpected end of file, expected '%s'",
                         q->path, q->lineno + 1, key);
    q->lineno++;
    size_t k = strlen(key);
    if (strncmp(q->line, key, k) != 0 || (q->line[k] != ' ' && q->line[k] != '\n' && q->line[k] != '\0'))
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected a '%s' line", q->path, q->lineno,
                         key);
    q->s = q->line + k;
    return 0;
}

static int rd_double(rd *q, double *v)
{
    char *end;
    *v = strtod(q->s, &end);
    if (end == q->s)
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected a number", q->path, q->lineno);
    q->s = end;
    return 0;
}

static int rd_long(rd *q, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(q->s, &end, 10);
    if (end == q->s || errno != 0)
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected an integer", q->path, q->lineno);
    q->s = end;
    return 0;
}

static int rd_u64(rd *q, uint64_t *v, int base)
{
    char *end;
    errno = 0;
    *v = (uint64_t)strtoull(q->s, &end, base);
    if (end == q->s || errno != 0)
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected an unsigned integer", q->path,
                         q->lineno);
    q->s = end;
    return 0;
}

static int rd_doubles(rd *q, double *v, int n)
{
    for (int i = 0; i < n; i++) {
        int st = rd_double(q, &v[i]);
        if (st != 0)
            return st;
    }
    return 0;
}

static int rd_end(rd *q)
{
    while (*q->s == ' ' || *q->s == '\n')
        q->s++;
    if (*q->s != '\0')
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: unexpected text '%.20s'", q->path, q->lineno,
                         q->s);
    return 0;
}

/* The identity entries of a checkpoint (lines "id <key> <value>" after the magic line). */
typedef struct idlist {
    int n;
    char **key, **val;
} idlist;

static void idlist_free(idlist *l)
{
    for (int i = 0; i < l->n; i++) {
        free(l->key[i]);
        free(l->val[i]);
    }
    free(l->key);
    free(l->val);
    memset(l, 0, sizeof *l);
}

static int load(hw_nsga2 *r, const char *path, int mode, char *err, size_t errn);

/* Check the magic line: format 2, or a message for format 1 (no identity) and for other files. */
static int rd_magic(rd *q)
{
    if (getline(&q->line, &q->cap, q->fp) < 0)
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:1: empty file, expected an nsga2 checkpoint", q->path);
    q->lineno = 1;
    q->line[strcspn(q->line, "\r\n")] = '\0';
    if (strcmp(q->line, MAGIC) == 0)
        return 0;
    if (strcmp(q->line, MAGIC_PREFIX "1") == 0)
        return hw_errorf(q->err, q->errn, HW_ERR_INVALID,
                         "%s: a checkpoint of format 1, which does not record which problem, program and "
                         "settings it belongs to, so it cannot be checked against this run and is not resumed; "
                         "start the run again from the beginning (with the same seed it gives the same result)",
                         q->path);
    if (strncmp(q->line, MAGIC_PREFIX, strlen(MAGIC_PREFIX)) == 0)
        return hw_errorf(q->err, q->errn, HW_ERR_INVALID, "%s:1: checkpoint format '%s', this program reads format 2",
                         q->path, q->line + strlen(MAGIC_PREFIX));
    return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:1: not an nsga2 checkpoint (expected '%s')", q->path, MAGIC);
}

/* Read the "id" lines; leaves the first other line in q->line (q->s after its key is not set). */
static int rd_ids(rd *q, idlist *l)
{
    for (;;) {
        if (getline(&q->line, &q->cap, q->fp) < 0)
            return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: unexpected end of file, expected 'generation'",
                             q->path, q->lineno + 1);
        q->lineno++;
        if (strncmp(q->line, "id ", 3) != 0)
            return 0;
        char *k = q->line + 3, *sp = strchr(k, ' ');
        if (sp == NULL || sp == k)
            return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected 'id <key> <value>'", q->path, q->lineno);
        if (l->n >= MAX_ID_ENTRIES)
            return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: more than %d identity entries", q->path,
                             q->lineno, MAX_ID_ENTRIES);
        *sp = '\0';
        char *v = sp + 1;
        v[strcspn(v, "\r\n")] = '\0';
        char **nk = realloc(l->key, sizeof *nk * (size_t)(l->n + 1));
        if (nk == NULL)
            return HW_ERR_NOMEM;
        l->key = nk;
        char **nv = realloc(l->val, sizeof *nv * (size_t)(l->n + 1));
        if (nv == NULL)
            return HW_ERR_NOMEM;
        l->val = nv;
        l->key[l->n] = strdup(k);
        l->val[l->n] = strdup(v);
        l->n++;
        if (l->key[l->n - 1] == NULL || l->val[l->n - 1] == NULL)
            return HW_ERR_NOMEM;
    }
}

/* q->line (already read) must start with key. */
static int rd_this_line(rd *q, const char *key)
{
    size_t k = strlen(key);
    if (strncmp(q->line, key, k) != 0 || (q->line[k] != ' ' && q->line[k] != '\n' && q->line[k] != '\0'))
        return hw_errorf(q->err, q->errn, HW_ERR_PARSE, "%s:%d: expected a '%s' line", q->path, q->lineno, key);
    q->s = q->line + k;
    return 0;
}

/* The last generation a budget lets a run of population n reach (LONG_MAX: none): its evaluations
 * come n to a generation, the first n at generation 0 (hw_nsga2_done). */
static long last_generation(long gens, long evals, int n)
{
    long a = gens > 0 ? gens : LONG_MAX, b = evals > 0 ? evals / n - 1 : LONG_MAX;
    return a < b ? a : b;
}

static const char *budget_str(char *b, size_t n, long gens, long evals, int pop)
{
    const char *g = gens == 1 ? "generation" : "generations";
    if (gens > 0 && evals > 0)
        snprintf(b, n, "%ld %s or %ld evaluations", gens, g, evals);
    else if (gens > 0)
        snprintf(b, n, "%ld %s", gens, g);
    else
        snprintf(b, n, "%ld evaluations (to generation %ld)", evals, last_generation(0, evals, pop));
    return b;
}

/* The checkpoint's budget (its "generations" and "max_evals" entries; a checkpoint of a study
 * written before max_evals was recorded has generations only, one of the nsga2 command neither)
 * against the run's, the checkpoint having reached generation gen.  0 (*ext: 1 when the run's
 * budget is the larger, as mode HW_NSGA2_BEGIN_EXTEND allows, with the checkpoint's in *cg, *ce),
 * HW_ERR_INVALID (the run's budget ends before gen or before the checkpoint's), HW_ERR_LIMIT (a
 * larger budget without EXTEND) or HW_ERR_PARSE. */
static int check_budget(const hw_nsga2 *r, const idlist *ids, long gen, int mode, const char *path, int *ext,
                        long *cg, long *ce, char *err, size_t errn)
{
    *cg = *ce = -1;
    for (int i = 0; i < ids->n; i++)
        if (hw_nsga2_is_budget_key(ids->key[i])) {
            char *end;
            errno = 0;
            long v = strtol(ids->val[i], &end, 10);
            if (end == ids->val[i] || *end != '\0' || errno != 0 || v < 0)
                return hw_errorf(err, errn, HW_ERR_PARSE, "%s: id %s '%s': expected a whole number", path,
                                 ids->key[i], ids->val[i]);
            *(strcmp(ids->key[i], "generations") == 0 ? cg : ce) = v;
        }
    if (*cg >= 0 && *ce < 0)
        *ce = 0;
    const int N = r->cfg.pop_size;
    const long mine = last_generation(r->cfg.generations, r->cfg.max_evals, N);
    char b1[96], b2[96];
    budget_str(b2, sizeof b2, r->cfg.generations, r->cfg.max_evals, N);
    if (mine < gen)
        return hw_errorf(err, errn, HW_ERR_INVALID,
                         "%s: the run has reached generation %ld, beyond this run's budget of %s; a budget cannot be "
                         "cut below the generations already run", path, gen, b2);
    if (*cg < 0 || (*cg == 0 && *ce == 0)) /* no budget recorded: any that covers what was run */
        return 0;
    const long theirs = last_generation(*cg, *ce, N);
    budget_str(b1, sizeof b1, *cg, *ce, N);
    if (mine < theirs)
        return hw_errorf(err, errn, HW_ERR_INVALID,
                         "%s: the checkpoint's budget is %s, this run's %s: a budget can be extended, not cut", path,
                         b1, b2);
    if (mine > theirs && mode != HW_NSGA2_BEGIN_EXTEND)
        return hw_errorf(err, errn, HW_ERR_LIMIT,
                         "%s: the checkpoint's budget is %s, this run's %s: a resume keeps the budget; extend the "
                         "run to continue it to the larger one", path, b1, b2);
    *ext = mine > theirs;
    return 0;
}

int hw_nsga2_load_checkpoint(hw_nsga2 *r, const char *path, char *err, size_t errn)
{
    return load(r, path, HW_NSGA2_BEGIN_RESUME, err, errn);
}

static int load(hw_nsga2 *r, const char *path, int mode, char *err, size_t errn)
{
    rd q = {0};
    q.path = path;
    q.err = err;
    q.errn = errn;
    q.fp = fopen(path, "r");
    if (q.fp == NULL)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    hw_nsga2_pop *p = &r->pop;
    int N = r->cfg.pop_size, st;
    idlist ids = {0};
    /* a scratch copy so a failed load leaves the run untouched */
    hw_nsga2_pop np;
    if ((st = hw_nsga2_pop_init(&np, N, p->nvar, p->nobj, p->ncon)) != 0)
        goto done;
    long gen, evals, fails, kinds[HW_NSGA2_NKIND];
    uint64_t s[4];
    if ((st = rd_magic(&q)) != 0 || (st = rd_ids(&q, &ids)) != 0)
        goto done;
    char diff[1024];
    if (hw_nsga2_identity_compare(r, ids.n, ids.key, ids.val, diff, sizeof diff) > 0) {
        st = hw_errorf(err, errn, HW_ERR_INVALID, "%s: the checkpoint belongs to another run: %s", path, diff);
        goto done;
    }
    int ext = 0;
    long ckg, cke;
    if ((st = rd_this_line(&q, "generation")) != 0 || (st = rd_long(&q, &gen)) != 0 || (st = rd_end(&q)) != 0 ||
        (st = check_budget(r, &ids, gen, mode, path, &ext, &ckg, &cke, err, errn)) != 0 ||
        (st = rd_line(&q, "evals")) != 0 || (st = rd_long(&q, &evals)) != 0 || (st = rd_end(&q)) != 0 ||
        (st = rd_line(&q, "failures")) != 0 || (st = rd_long(&q, &fails)) != 0)
        goto done;
    for (int k = 0; k < HW_NSGA2_NKIND && st == 0; k++)
        st = rd_long(&q, &kinds[k]);
    if (st != 0 || (st = rd_end(&q)) != 0 || (st = rd_line(&q, "rng")) != 0)
        goto done;
    for (int k = 0; k < 4 && st == 0; k++)
        st = rd_u64(&q, &s[k], 16);
    if (st != 0 || (st = rd_end(&q)) != 0)
        goto done;
    if (gen < 0 || evals < 0 || fails < 0) {
        st = hw_errorf(err, errn, HW_ERR_PARSE, "%s: negative counters", path);
        goto done;
    }
    for (int i = 0; i < N; i++) {
        long status, rank;
        if ((st = rd_line(&q, "ind")) != 0 || (st = rd_doubles(&q, np.x + (size_t)i * p->nvar, p->nvar)) != 0 ||
            (st = rd_doubles(&q, np.f + (size_t)i * p->nobj, p->nobj)) != 0 ||
            (p->ncon > 0 && (st = rd_doubles(&q, np.g + (size_t)i * p->ncon, p->ncon)) != 0) ||
            (st = rd_double(&q, &np.cv[i])) != 0 || (st = rd_long(&q, &status)) != 0 ||
            (st = rd_long(&q, &rank)) != 0 || (st = rd_double(&q, &np.crowd[i])) != 0 || (st = rd_end(&q)) != 0)
            goto done;
        np.status[i] = (int)status;
        np.rank[i] = (int)rank;
    }
    if ((st = rd_line(&q, "end")) != 0 || (st = rd_end(&q)) != 0)
        goto done;
    /* into the run's population (a view of its arena: its rows are copied, not its arrays swapped) */
    for (int i = 0; i < N; i++)
        hw_nsga2_pop_copy_row(p, i, &np, i);
    p->n = N;
    r->generation = (int)gen;
    r->evals = evals;
    r->failures = fails;
    memcpy(r->fail_kind, kinds, sizeof kinds);
    memcpy(r->rng.s, s, sizeof s);
    r->stop = 0;
    r->ck_generations = ext ? (int)ckg : -1;
    r->ck_max_evals = ext ? cke : -1;
    r->ck_generation = ext ? (int)gen : -1;
done:
    if (st == HW_ERR_NOMEM)
        hw_errorf(err, errn, st, "%s: out of memory reading the checkpoint", path);
    idlist_free(&ids);
    hw_nsga2_pop_deinit(&np);
    free(q.line);
    fclose(q.fp);
    return st;
}

/* "name 'ZDT1', generation 12" of the checkpoint at path, as far as it can be read. */
static void describe_existing(const char *path, char *buf, size_t n)
{
    snprintf(buf, n, "unreadable");
    FILE *fp = fopen(path, "r");
    if (fp == NULL)
        return;
    char *line = NULL, name[128] = "", gen[32] = "";
    size_t cap = 0;
    int magic = 0;
    for (int k = 0; k < MAX_ID_ENTRIES + 2 && getline(&line, &cap, fp) >= 0; k++) {
        line[strcspn(line, "\r\n")] = '\0';
        if (k == 0)
            magic = strncmp(line, MAGIC_PREFIX, strlen(MAGIC_PREFIX)) == 0;
        else if (strncmp(line, "id name ", 8) == 0)
            snprintf(name, sizeof name, "%.100s", line + 8);
        else if (strncmp(line, "generation ", 11) == 0) {
            snprintf(gen, sizeof gen, "%.20s", line + 11);
            break;
        }
    }
    free(line);
    fclose(fp);
    if (!magic)
        snprintf(buf, n, "not an nsga2 checkpoint");
    else if (name[0] != '\0')
        snprintf(buf, n, "run of '%s', generation %s", name, gen[0] ? gen : "?");
    else
        snprintf(buf, n, "generation %s", gen[0] ? gen : "?");
}

int hw_nsga2_checkpoint_begin(hw_nsga2 *r, const char *path, int mode, int force, char *err, size_t errn)
{
    if (mode != HW_NSGA2_BEGIN_NEW)
        return load(r, path, mode, err, errn);
    if (access(path, F_OK) != 0)
        return 0;
    if (!force) {
        char what[200];
        describe_existing(path, what, sizeof what);
        return hw_errorf(err, errn, HW_ERR_INVALID,
                         "%s already holds a checkpoint (%s); a new run would overwrite it: resume it instead, "
                         "or force a new run, or choose another folder",
                         path, what);
    }
    if (unlink(path) != 0)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot remove: %s", path, strerror(errno));
    return 0;
}

int hw_nsga2_extended_from(const hw_nsga2 *r, int *generations, long *max_evals, int *generation)
{
    if (r->ck_generations < 0)
        return 0;
    *generations = r->ck_generations;
    *max_evals = r->ck_max_evals;
    *generation = r->ck_generation;
    return 1;
}

int hw_nsga2_budget_note(const hw_nsga2 *r, const char *path, char *err, size_t errn)
{
    int g0, g;
    long e0;
    if (!hw_nsga2_extended_from(r, &g0, &e0, &g))
        return 0;
    char row[96], last[96] = "";
    snprintf(row, sizeof row, "%d,%d,%ld\n", g, r->cfg.generations, r->cfg.max_evals);
    FILE *fp = fopen(path, "r");
    int fresh = fp == NULL;
    if (fp != NULL) { /* an extension begun again (killed before its first checkpoint): one row */
        char *line = NULL;
        size_t cap = 0;
        while (getline(&line, &cap, fp) > 0)
            snprintf(last, sizeof last, "%s", line);
        free(line);
        fclose(fp);
        if (strcmp(last, row) == 0)
            return 0;
    }
    if ((fp = fopen(path, "a")) == NULL)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    if (fresh)
        fprintf(fp, "from_generation,generations,max_evals\n0,%d,%ld\n", g0, e0);
    fputs(row, fp);
    if (fclose(fp) != 0)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    return 0;
}
