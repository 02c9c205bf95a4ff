/* hillwalk CLI — the farm content of kind "sweep" (apps/farm_kinds.h): a robustness map's model and
 * axes, so that a worker on another machine walks each point exactly as `hillwalk sweep` walks it
 * locally (study/sweep.h, hw_sweep_eval_fn).
 *
 * Content (a bundle of files, apps/farm_bundle.h):
 *   hillwalk-sweep 1
 *   model <rel>            the model file (its includes and bases travel with it)
 *   params <rel>           the --params overrides (only if given)
 *   ref <rel>              the reference curves for R
 *   duration <g>           s per walk, the model's after --duration
 *   push <spec>            the --push spec as given (only if given)
 *   axis <from> <to> <steps> <name>   one line per varied quantity, in order
 *   file <rel> <bytes> ... the files
 * The worker unpacks the files into a private temporary folder, loads the model with its params as
 * the master did (hw_walker_model_load, then the duration and the push), checks that the model and
 * its includes and bases came from that folder, sets up the axes against that model (hw_sweep_axis_init, so
 * an axis the model refuses is refused there too), reads the reference and removes the folder.
 * The points' grid values come with the tasks. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/farm_bundle.h"
#include "apps/farm_kinds.h"
#include "core/hw.h"
#include "gait/refdata.h"

#define MAGIC "hillwalk-sweep 1"
#define PUSH_MAX 512

typedef struct sweep_ctx {
    hw_sweep_eval e; /* first: the evaluation's ctx is the whole */
    hw_walker_model m;
    hw_refdata ref;
    hw_sweep_axis axes[HW_SWEEP_MAX_AXES];
} sweep_ctx;

int hw_farm_sweep_content(const hw_farm_sweep_def *d, char **out, size_t *len, char *err, size_t n)
{
    if (d->naxes < 1 || d->naxes > HW_SWEEP_MAX_AXES)
        return hw_errorf(err, n, HW_ERR_INVALID, "sweep: expected 1..%d axes", HW_SWEEP_MAX_AXES);
    if (d->push && (strlen(d->push) >= PUSH_MAX || strchr(d->push, '\n')))
        return hw_errorf(err, n, HW_ERR_INVALID, "--push: a spec of more than %d characters or with a "
                         "line break cannot travel to the workers", PUSH_MAX - 1);
    char extra[HW_SWEEP_MAX_AXES * (HW_SWEEP_NAME_MAX + 96) + PUSH_MAX + 64], a[32], b[32];
    size_t k = (size_t)snprintf(extra, sizeof extra, "duration %s\n", hw_farm_exact(d->duration, a));
    if (d->push && d->push[0])
        k += (size_t)snprintf(extra + k, sizeof extra - k, "push %s\n", d->push);
    for (int i = 0; i < d->naxes; i++) {
        const hw_sweep_axis *x = &d->axes[i];
        if (strchr(x->name, '\n'))
            return hw_errorf(err, n, HW_ERR_INVALID, "sweep axis with a line break in its name");
        k += (size_t)snprintf(extra + k, sizeof extra - k, "axis %s %s %d %s\n",
                              hw_farm_exact(x->from, a), hw_farm_exact(x->to, b), x->steps, x->name);
    }
    const hw_farm_named named[3] = {{"model", d->model}, {"params", d->params}, {"ref", d->ref}};
    return hw_farm_bundle_pack(MAGIC, named, 3, d->model, extra, out, len, err, n);
}

typedef struct header {
    char model[PATH_MAX], params[PATH_MAX], ref[PATH_MAX], push[PUSH_MAX];
    double duration;
    int naxes;
    char name[HW_SWEEP_MAX_AXES][HW_SWEEP_NAME_MAX];
    double from[HW_SWEEP_MAX_AXES], to[HW_SWEEP_MAX_AXES];
    int steps[HW_SWEEP_MAX_AXES];
} header;

static int on_header(void *ctx, int line, const char *key, const char *val, char *err, size_t n)
{
    header *h = ctx;
    char c;
    int used = 0;
    if (strcmp(key, "model") == 0)
        return hw_farm_bundle_path(val, h->model);
    if (strcmp(key, "params") == 0)
        return hw_farm_bundle_path(val, h->params);
    if (strcmp(key, "ref") == 0)
        return hw_farm_bundle_path(val, h->ref);
    if (strcmp(key, "duration") == 0)
        return !(sscanf(val, "%lf %c", &h->duration, &c) == 1 && h->duration > 0);
    if (strcmp(key, "push") == 0) {
        if (strlen(val) >= sizeof h->push)
            return 1;
        memcpy(h->push, val, strlen(val) + 1);
        return 0;
    }
    if (strcmp(key, "axis") != 0)
        return 1;
    int i = h->naxes;
    if (i == HW_SWEEP_MAX_AXES)
        return hw_errorf(err, n, HW_ERR_PARSE, "content:%d: more than %d axes", line, HW_SWEEP_MAX_AXES);
    if (sscanf(val, "%lf %lf %d %n", &h->from[i], &h->to[i], &h->steps[i], &used) != 3 || used == 0 ||
        !val[used] || strlen(val + used) >= sizeof h->name[i])
        return 1;
    memcpy(h->name[i], val + used, strlen(val + used) + 1);
    h->naxes++;
    return 0;
}

static void release_sweep(void *ctx)
{
    sweep_ctx *c = ctx;
    hw_sweep_eval_deinit(&c->e);
    free(c);
}

static int load_sweep(const void *hp, const char *dir, hw_farm_loaded *out, char *err, size_t n)
{
    const header *h = hp;
    char pm[2 * PATH_MAX], pp[2 * PATH_MAX], pr[2 * PATH_MAX];
    if (!h->model[0] || !h->ref[0] || !(h->duration > 0) || h->naxes == 0)
        return hw_errorf(err, n, HW_ERR_PARSE, "content: expected model, ref, duration, an axis and files");
    sweep_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    snprintf(pm, sizeof pm, "%s/%s", dir, h->model);
    snprintf(pp, sizeof pp, "%s/%s", dir, h->params);
    snprintf(pr, sizeof pr, "%s/%s", dir, h->ref);
    const char *params = h->params[0] ? pp : NULL;
    int st = hw_farm_bundle_check_model(dir, pm, params, err, n);
    if (st == 0 && (st = hw_walker_model_load(&c->m, pm, params, err, n)) == 0) {
        c->m.duration = h->duration;
        if (h->push[0])
            st = hw_walker_set_push(&c->m, h->push, err, n);
    }
    for (int i = 0; i < h->naxes && st == 0; i++)
        st = hw_sweep_axis_init(&c->axes[i], &c->m, h->name[i], h->from[i], h->to[i], h->steps[i],
                                err, n);
    if (st == 0)
        st = hw_refdata_load(&c->ref, pr, err, n);
    if (st == 0)
        st = hw_sweep_eval_init(&c->e, &c->m, &c->ref, c->axes, h->naxes, err, n);
    if (st != 0) {
        free(c);
        return st;
    }
    *out = (hw_farm_loaded){hw_sweep_eval_fn, &c->e, release_sweep, h->naxes, HW_SWEEP_NRES, 0};
    return 0;
}

static const hw_farm_bundle_kind kind = {
    MAGIC, on_header,
    "model, params, ref, duration, push, axis FROM TO STEPS NAME or file with a relative path "
    "without '..'",
    sizeof(header), load_sweep};

int hw_farm_load_sweep(const char *text, size_t len, hw_farm_loaded *out, char *err, size_t n)
{
    return hw_farm_bundle_load(&kind, text, len, out, err, n);
}
