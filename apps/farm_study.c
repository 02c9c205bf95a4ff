/* hillwalk CLI — the farm content of kind "study" (apps/farm_kinds.h): an optimisation study's
 * files, so that a worker on another machine evaluates exactly what `optimize` evaluates locally.
 *
 * Content (a bundle of files, apps/farm_bundle.h):
 *   hillwalk-study 1
 *   study <rel>            the study file among the files below
 *   ref <rel>              the reference curves the evaluations use (--ref or the default included)
 *   duration <g>           s per walk as the master runs it (0: the study's or the model's)
 *   participant <id> <kg> <m>   only for a study scaled to a participant (hw_study_load_as)
 *   file <rel> <bytes>     then exactly <bytes> bytes and a newline; one block per file: the study
 *   ...                    file and its bases (a derived study's `base:` chain), the model file
 *                          and every file it is read from (includes, bases), the base params file,
 *                          the `seeding: {starts:}` file
 * The worker unpacks the files into a private temporary folder, reads the study with hw_study_load,
 * checks that its study bases, model, params, includes and model bases came from that folder (a
 * study naming its model or base by an absolute path would read the worker's own copy: refused),
 * loads the evaluation context
 * (hw_study_eval_init reads every file into memory) and removes the folder. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/farm_bundle.h"
#include "apps/farm_kinds.h"
#include "core/hw.h"
#include "study/study.h"

#define MAGIC "hillwalk-study 1"

typedef struct study_ctx {
    hw_study_eval e; /* first: the evaluation's ctx is the whole */
    hw_study s;
} study_ctx;

int hw_farm_study_content(const hw_study *s, char **out, size_t *len, char *err, size_t n)
{
    char extra[160], du[32], pm[32], pl[32];
    int k = snprintf(extra, sizeof extra, "duration %s\n", hw_farm_exact(s->duration, du));
    if (s->participant > 0)
        k += snprintf(extra + k, sizeof extra - (size_t)k, "participant %d %s %s\n", s->participant,
                      hw_farm_exact(s->p_mass, pm), hw_farm_exact(s->p_leg, pl));
    hw_farm_named named[4 + HW_STUDY_MAX_FILES] = {{"study", s->path}, {"ref", s->ref},
                                                   {NULL, s->params}, {NULL, s->seed_starts}};
    int nn = 4;
    for (int i = 1; i < s->nfile; i++) /* a derived study's bases */
        named[nn++] = (hw_farm_named){NULL, s->file[i]};
    return hw_farm_bundle_pack(MAGIC, named, nn, s->model, extra, out, len, err, n);
}

typedef struct header {
    char study[PATH_MAX], ref[PATH_MAX];
    double duration;
    int pid;
    double mass, leg;
} header;

static int on_header(void *ctx, int line, const char *key, const char *val, char *err, size_t n)
{
    (void)line, (void)err, (void)n;
    header *h = ctx;
    char extra;
    if (strcmp(key, "study") == 0)
        return hw_farm_bundle_path(val, h->study);
    if (strcmp(key, "ref") == 0)
        return hw_farm_bundle_path(val, h->ref);
    if (strcmp(key, "duration") == 0)
        return !(sscanf(val, "%lf %c", &h->duration, &extra) == 1 && h->duration >= 0);
    if (strcmp(key, "participant") == 0)
        return !(sscanf(val, "%d %lf %lf %c", &h->pid, &h->mass, &h->leg, &extra) == 3 && h->pid > 0);
    return 1;
}

static void release_study(void *ctx)
{
    study_ctx *c = ctx;
    hw_study_eval_deinit(&c->e);
    free(c);
}

static int load_study(const void *hp, const char *dir, hw_farm_loaded *out, char *err, size_t n)
{
    const header *h = hp;
    char p[2 * PATH_MAX];
    if (!h->study[0] || !h->ref[0])
        return hw_errorf(err, n, HW_ERR_PARSE, "content: expected study, ref and files");
    study_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    snprintf(p, sizeof p, "%s/%s", dir, h->study);
    int st = h->pid > 0 ? hw_study_load_as(&c->s, p, h->pid, h->mass, h->leg, err, n)
                        : hw_study_load(&c->s, p, err, n);
    if (st == 0) {
        int k = snprintf(c->s.ref, sizeof c->s.ref, "%s/%s", dir, h->ref);
        if (k < 0 || (size_t)k >= sizeof c->s.ref)
            st = hw_errorf(err, n, HW_ERR_INVALID, "%s/%s: reference path too long", dir, h->ref);
        if (h->duration > 0)
            c->s.duration = h->duration;
        for (int i = 1; st == 0 && i < c->s.nfile; i++)
            if (!hw_farm_bundle_inside(dir, c->s.file[i]))
                st = hw_errorf(err, n, HW_ERR_INVALID, "the study derives from %s by an absolute "
                               "path (a farm needs bases relative to the study file)", c->s.file[i]);
        if (st == 0)
            st = hw_farm_bundle_check_model(dir, c->s.model, c->s.params, err, n);
    }
    if (st == 0)
        st = hw_study_eval_init(&c->e, &c->s, err, n);
    if (st != 0) {
        free(c);
        return st;
    }
    *out = (hw_farm_loaded){hw_study_eval_fn, &c->e, release_study, c->s.nvar, c->s.nobj,
                            HW_STUDY_NCON_EVAL};
    return 0;
}

static const hw_farm_bundle_kind kind = {
    MAGIC, on_header, "study, ref, duration, participant or file with a relative path without '..'",
    sizeof(header), load_study};

int hw_farm_load_study(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n)
{
    return hw_farm_bundle_load(&kind, text, len, out, err, n);
}
