/* hillwalk test helpers that need the model code or model files: the shipped skeleton, model
 * file variants. */
#ifndef _XOPEN_SOURCE
#define _XOPEN_SOURCE 700 /* realpath */
#endif
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/body.h"
#include "core/doc.h"
#include "model/walker.h"
#include "muscle/muscle.h"
#include "test/util.h"

int hwt_load_skeleton7(struct hw_skeleton *s)
{
    char err[512] = "";
    int st = hw_skeleton_load(s, "data/models/skeleton7.yaml", err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    return st;
}

int hwt_load_gh2010_muscles(struct hw_skeleton *s, struct hw_muscle_set *set)
{
    int st = hwt_load_skeleton7(s);
    if (st)
        return st;
    char err[512] = "";
    hw_doc *doc = hw_doc_load("data/models/gh2010_muscles.yaml", err, sizeof err);
    st = doc ? hw_muscles_from_doc(set, doc, s, err, sizeof err) : HW_ERR_IO;
    hw_doc_destroy(&doc);
    if (st)
        fprintf(stderr, "%s\n", err);
    return st;
}

int hwt_walker_run_traced(struct hw_walker *w, const struct hw_walker_model *m)
{
    char err[1024] = "";
    int st = hw_walker_init(w, m, err, sizeof err);
    if (st) {
        fprintf(stderr, "hw_walker_init: %s\n", err);
        return st;
    }
    w->trace_units = 1;
    if ((st = hw_walker_run(w)) != 0) {
        fprintf(stderr, "hw_walker_run: status %d\n", st);
        return st;
    }
    if (w->trace.n != w->nrec) {
        fprintf(stderr, "the unit trace has %d samples, the record %d\n", w->trace.n, w->nrec);
        return -1;
    }
    return 0;
}

int hwt_write_model_variant(const char *src, const char *path, const char *from, const char *to)
{
    char *text = hwt_read_file(src, NULL);
    if (text == NULL)
        return -1;
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", src);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[1] = '\0';
    else
        dir[0] = '\0';
    char *inc = strstr(text, "include: [");
    char *end = inc ? strchr(inc, ']') : NULL;
    char *at = strstr(end ? end : text, from);
    size_t cap = strlen(text) + strlen(to) + 8 * PATH_MAX;
    char *o = malloc(cap);
    int st = -1;
    if (at == NULL || o == NULL)
        goto out;
    size_t k = 0;
    const char *p = text;
    if (inc && end) {
        /* everything up to the list, then each entry as an absolute path */
        const char *list = inc + strlen("include: [");
        k += (size_t)snprintf(o + k, cap - k, "%.*s", (int)(list - text), text);
        for (const char *e = list; e < end;) {
            while (e < end && (*e == ' ' || *e == ','))
                e++;
            const char *f = e;
            while (f < end && *f != ',')
                f++;
            const char *g = f;
            while (g > e && g[-1] == ' ')
                g--;
            if (g > e) {
                char rel[2 * PATH_MAX], abs[PATH_MAX];
                snprintf(rel, sizeof rel, "%s%.*s", *e == '/' ? "" : dir, (int)(g - e), e);
                if (realpath(rel, abs) == NULL)
                    goto out;
                k += (size_t)snprintf(o + k, cap - k, "%s%s", k && o[k - 1] != '[' ? ", " : "", abs);
            }
            e = f;
        }
        p = end;
    }
    snprintf(o + k, cap - k, "%.*s%s%s", (int)(at - p), p, to, at + strlen(from));
    st = hwt_write_file(path, o);
out:
    free(o);
    free(text);
    return st;
}
