/* hillwalk — the top-level sections of a model file, in one place.
 *
 * Each module reads its own sections (core/body.h: gravity, bodies, points, initial; muscle/muscle.h:
 * muscles; muscle/sec.h: secs, ligaments/springs, joint_limits; contact/contact.h: contact;
 * control/control.h: legs, state_machines, controllers) and ignores the others, so a misspelt
 * section (`muscels:`) would be silently dropped.  The assemblers (model/walker_load.c for
 * `simulate`, apps/cmd_passive.c for `passive`) check every document against this list after
 * loading it. */
#ifndef HW_MODEL_SECTIONS_H
#define HW_MODEL_SECTIONS_H

#include <stddef.h>

#include "core/doc.h"

/* NULL-terminated list of the top-level keys a model file (or one of its includes) may have. */
const char *const *hw_sections_known(void);
/* 0, or HW_ERR_PARSE with "file:line: unknown section 'x' (expected one of: a, b, ...)" in err for
 * the first top-level key of doc that is not in hw_sections_known().  A document whose top level is
 * not a mapping is left to the loaders (0). */
int hw_sections_check(const hw_doc *doc, char *err, size_t n);

/* ---- a model file and its includes --------------------------------------------------------------
 * `include: [a.yaml, b.yaml]` names files relative to the including file (or absolute).  Includes
 * are followed to any depth up to HW_MODEL_MAX_DEPTH, depth first, so doc[] is in pre-order: every
 * file comes before the files it includes, and a section is taken from the first file that has it (a
 * file's own section overrides its includes').  Refused with a message naming the files:
 *   - an include cycle (a file that includes itself directly or through others);
 *   - the same section in two files of which neither includes the other (two included files
 *     defining `muscles:`): which one would win is not obvious, so neither does;
 *     `secs`, `ligaments`, `springs` and `achilles` count as one section (they are read together);
 *   - more than HW_MODEL_MAX_DOCS files, more than HW_MODEL_MAX_INCLUDES per include list;
 *   - an unknown section in any of the files (hw_sections_check).
 *
 * ---- a model file derived from a base (model/derive.c) ------------------------------------------
 * `base: other.yaml` (relative to the file, or absolute) makes the file a variant of another model
 * file: the documents are the base's (its own base resolved first: chains up to HW_MODEL_MAX_DEPTH,
 * a cycle refused), with doc[0] renamed to the derived file and edited by the file's operations
 * (`remove:`, `replace:`, `set:`, `add:`, and its own `name:`), so every loader reads the variant
 * as it would read a model file with the edits written in.  A derived file has no other sections
 * and no includes of its own (it has its base's); an include cannot have a base. */
#define HW_MODEL_MAX_DOCS 16
#define HW_MODEL_MAX_INCLUDES 8
#define HW_MODEL_MAX_DEPTH 8
#define HW_MODEL_MAX_FILES (HW_MODEL_MAX_DOCS + HW_MODEL_MAX_DEPTH)

typedef struct hw_model_docs {
    hw_doc *doc[HW_MODEL_MAX_DOCS];
    int parent[HW_MODEL_MAX_DOCS];  /* index of the including file; -1 for the model file */
    unsigned long long dev[HW_MODEL_MAX_DOCS], ino[HW_MODEL_MAX_DOCS]; /* file identity */
    int n;
    /* Every file the model was read from, in reading order: the model file, then its includes in
     * pre-order; for a derived file, the file, then its base's files.  What a content hash of the
     * model (a study's identity) and a farm bundle must cover. */
    char *file[HW_MODEL_MAX_FILES];
    int nfile;
} hw_model_docs;

/* 0, or a negative status with "file:line: ..." in err (d is then empty). */
int hw_model_docs_load(hw_model_docs *d, const char *path, char *err, size_t n);
void hw_model_docs_free(hw_model_docs *d);
/* 1 if doc a includes doc b, directly or through others. */
int hw_model_docs_includes(const hw_model_docs *d, int a, int b);

#endif
