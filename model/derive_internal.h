/* hillwalk — private: a model file derived from a base model file (the rules: model/sections.h; the
 * operations: model/derive.c's header comment; the recipe: docs/HOWTO.md, "Derive a variant"). */
#ifndef HW_MODEL_DERIVE_INTERNAL_H
#define HW_MODEL_DERIVE_INTERNAL_H

#include <stddef.h>

#include "core/doc.h"
#include "model/sections.h"

/* The derived files being loaded, outermost first: a base that is one of them is a cycle. */
typedef struct hw_derive_chain {
    int n;
    unsigned long long dev[HW_MODEL_MAX_DEPTH + 1], ino[HW_MODEL_MAX_DEPTH + 1];
    const char *path[HW_MODEL_MAX_DEPTH + 1];
} hw_derive_chain;

/* hw_model_docs_load within a chain of derived files (chain is empty for the model file itself). */
int hw_model_docs_load_chain(hw_model_docs *d, const char *path, const hw_derive_chain *chain,
                             char *err, size_t n);

/* Fill d (zeroed) with the documents of raw, a model file with `base:` read from `path` (dev, ino
 * its identity): its base's documents edited by its operations.  Takes raw over (destroys it).
 * 0, or a negative status with "file:line: ..." in err (d then holds what was loaded so far, for
 * hw_model_docs_free). */
int hw_model_derive(hw_model_docs *d, hw_doc *raw, unsigned long long dev, unsigned long long ino,
                    const hw_derive_chain *chain, char *err, size_t n);

#endif
