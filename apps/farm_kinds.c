/* hillwalk CLI — the kinds of farm content (apps/farm_kinds.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "apps/farm_kinds.h"
#include "core/build.h"
#include "core/hw.h"

const char *hw_farm_program(char *buf, size_t n)
{
    hw_build_info b;
    hw_build_info_get(&b);
    snprintf(buf, n, "%s, hillwalk %.20s %.40s", HW_FARM_PROGRAM, b.version, b.git_rev);
    return buf;
}

int hw_nsga2_cli_eval_fn(void *ctx, const double *x, double *f, double *g)
{
    hw_nsga2_cli_eval *c = ctx;
    if (c->delay_ms > 0) {
        struct timespec t = {c->delay_ms / 1000, (long)(c->delay_ms % 1000) * 1000000L};
        while (nanosleep(&t, &t) != 0 && errno == EINTR)
            ;
    }
    return hw_nsga2_bench_eval(&c->b, x, f, g);
}

int hw_farm_nsga2_content(const hw_nsga2_cli_eval *e, char *buf, size_t n)
{
    int k = snprintf(buf, n, "problem %s\nnobj %d\nnvar %d\neval_delay_ms %d\n", e->b.name,
                     e->b.prob.nobj, e->b.prob.nvar, e->delay_ms);
    return k >= 0 && (size_t)k < n ? k : -1;
}

/* "nsga2" content: the lines of hw_farm_nsga2_content, each "key value", all four present. */
static int load_nsga2(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n)
{
    char name[64] = "", line[128];
    long nobj = -1, nvar = -1, delay = -1;
    size_t i = 0;
    for (int ln = 1; i < len; ln++) {
        size_t j = i;
        while (j < len && text[j] != '\n')
            j++;
        if (j - i >= sizeof line)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: line too long", ln);
        memcpy(line, text + i, j - i);
        line[j - i] = '\0';
        i = j + 1;
        char key[32], val[64], extra;
        if (sscanf(line, "%31s %63s %c", key, val, &extra) != 2)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: '%s': expected 'key value'", ln, line);
        char *end;
        long v = strtol(val, &end, 10);
        if (strcmp(key, "problem") == 0)
            snprintf(name, sizeof name, "%s", val);
        else if (*end != '\0' || v < 0 || v > 100000)
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: %s '%s': expected an integer 0..100000",
                             ln, key, val);
        else if (strcmp(key, "nobj") == 0)
            nobj = v;
        else if (strcmp(key, "nvar") == 0)
            nvar = v;
        else if (strcmp(key, "eval_delay_ms") == 0)
            delay = v;
        else
            return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: unknown key '%s' (expected problem, "
                             "nobj, nvar, eval_delay_ms)", ln, key);
    }
    if (!name[0] || nobj < 0 || nvar < 0 || delay < 0)
        return hw_errorf(err, n, HW_ERR_PARSE, "content: expected problem, nobj, nvar and eval_delay_ms");
    hw_nsga2_cli_eval *e = calloc(1, sizeof *e);
    if (!e)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    int st = hw_nsga2_bench_init(&e->b, name, (int)nobj, (int)nvar, err, n);
    if (st == 0 && (e->b.prob.nobj != nobj || e->b.prob.nvar != nvar))
        st = hw_errorf(err, n, HW_ERR_INVALID, "problem %s has %d objectives and %d variables here, "
                       "the content says %ld and %ld", e->b.name, e->b.prob.nobj, e->b.prob.nvar, nobj, nvar);
    if (st != 0) {
        free(e);
        return st;
    }
    e->delay_ms = (int)delay;
    out->fn = hw_nsga2_cli_eval_fn;
    out->ctx = e;
    out->release = free;
    out->nvar = e->b.prob.nvar;
    out->nobj = e->b.prob.nobj;
    out->ncon = e->b.prob.ncon;
    return 0;
}

int hw_farm_load(void *ctx, const char *kind, const void *content, size_t len, hw_farm_loaded *out,
                 char *err, size_t n)
{
    (void)ctx;
    if (strcmp(kind, "nsga2") == 0)
        return load_nsga2(content, len, out, err, n);
    if (strcmp(kind, "study") == 0)
        return hw_farm_load_study(content, len, out, err, n);
    if (strcmp(kind, "sweep") == 0)
        return hw_farm_load_sweep(content, len, out, err, n);
    return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown kind of study '%s' (this worker knows: nsga2, "
                     "study, sweep)",
                     kind);
}
