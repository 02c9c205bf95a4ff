/* hillwalk CLI — a bundle of input files that travels as farm content (apps/farm_kinds.h): a text
 * header, then the files verbatim, so a worker without a shared filesystem reads exactly the
 * master's files.  Used by the kinds "study" (apps/farm_study.c) and "sweep" (apps/farm_sweep.c).
 *
 * Format:
 *   <magic>                first line, e.g. "hillwalk-study 1"
 *   <key> <rel>            one line per named file (the kind's keys: study, model, ref ...)
 *   <extra lines>          the kind's other "key value" lines, verbatim
 *   file <rel> <bytes>     then exactly <bytes> bytes and a newline; one block per file: the named
 *   ...                    ones, a model file and every file it is read from (includes, bases)
 * <rel> is the file's path relative to the deepest folder holding all of them (after realpath), so
 * relative paths between them (a study's model:, a model's include: and base:) resolve among them on the
 * worker.  The worker unpacks the files into a private temporary folder, loads from there, checks
 * that what it read came from that folder (hw_farm_bundle_check_model), and removes the folder
 * (hw_farm_bundle_load). */
#ifndef HW_APPS_FARM_BUNDLE_H
#define HW_APPS_FARM_BUNDLE_H

#include <stddef.h>

#include "dds/farm.h"

/* A file of the bundle named in the header: "key rel" (key NULL: the file travels unnamed). */
typedef struct hw_farm_named {
    const char *key;
    const char *path; /* NULL or "": none */
} hw_farm_named;

/* Pack the named files, the model file `model` (NULL: none) with every file it is read from (its
 * includes and bases: hw_model_docs.file), under the header magic, named lines and extra (NULL or
 * complete lines) into *out (malloc'd, NUL-terminated) and *len.  0 or a negative status with the
 * reason. */
int hw_farm_bundle_pack(const char *magic, const hw_farm_named *named, int nnamed, const char *model,
                        const char *extra, char **out, size_t *len, char *err, size_t n);

/* A header line of the kind other than "file": 0 taken, 1 not a key (or a bad value) of the kind,
 * negative: an error written into err. */
typedef int (*hw_farm_header_fn)(void *ctx, int line, const char *key, const char *val, char *err,
                                 size_t n);

/* A kind's loader: the evaluation into *out from the files unpacked into dir (a realpath) and the
 * header its header lines filled.  0, or nonzero with the reason (nothing left allocated). */
typedef int (*hw_farm_bundle_load_fn)(const void *header, const char *dir, hw_farm_loaded *out,
                                      char *err, size_t n);

/* A kind of bundle as the worker reads it. */
typedef struct hw_farm_bundle_kind {
    const char *magic;           /* the first line */
    hw_farm_header_fn on_header; /* each header line, into the header */
    const char *expected;        /* the kind's keys, for the message on a line on_header refuses */
    size_t header_size;          /* the header's size: it starts zeroed */
    hw_farm_bundle_load_fn load;
} hw_farm_bundle_kind;

/* The worker's side: unpack text[len] into a new private folder under $TMPDIR (or /tmp), the
 * header lines into a new header of kind k, load from the folder (k->load), remove the folder.
 * 0 and *out, or nonzero with the reason. */
int hw_farm_bundle_load(const hw_farm_bundle_kind *k, const char *text, size_t len,
                        hw_farm_loaded *out, char *err, size_t n);
/* A relative path without "..", "." or empty components (a header path a worker accepts). */
int hw_farm_bundle_safe_rel(const char *rel);
/* A header line's path: val copied into dst[PATH_MAX] if it is such a path (0), else 1 (the
 * return of a hw_farm_header_fn). */
int hw_farm_bundle_path(const char *val, char *dst);
/* path lies under dir (a realpath): 1, else 0. */
int hw_farm_bundle_inside(const char *dir, const char *path);
/* The model file (and params, NULL or "": none) and every file the model is read from lie under dir:
 * 0, or HW_ERR_INVALID saying which is named by an absolute path. */
int hw_farm_bundle_check_model(const char *dir, const char *model, const char *params, char *err,
                               size_t n);
/* The shortest %g form of v that reads back to v exactly, into b[32]; returns b. */
const char *hw_farm_exact(double v, char *b);

#endif
