/* hillwalk — the top-level sections of a model file (see model/sections.h). */
#include "model/sections.h"

#include <stdio.h>
#include <string.h>

#include "core/hw.h"

/* Every section some loader of the walker assembly reads (model/walker_load.c's header lists what
 * each one means).  Add a section here when a module starts reading it. */
static const char *const known[] = {
    "name",    "include",       "gravity",     "bodies",         "points",  "initial",
    "muscles", "secs",          "ligaments",   "springs",        "contact", "ground",
    "legs",    "state_machines", "controllers", "joint_limits",  "run",     "integrator",
    "muscle_initial",
    "achilles", "anthropometry",
    NULL};

const char *const *hw_sections_known(void) { return known; }

int hw_sections_check(const hw_doc *doc, char *err, size_t n)
{
    const hw_node *root = hw_doc_root(doc);
    if (!root || hw_node_kind_of(root) != HW_NODE_MAP)
        return 0;
    for (int i = 0; i < hw_node_size(root); i++) {
        const char *key = hw_node_key_at(root, i);
        int ok = 0;
        for (const char *const *k = known; *k && !ok; k++)
            ok = strcmp(*k, key) == 0;
        if (ok)
            continue;
        char list[512];
        size_t used = 0;
        list[0] = '\0';
        for (const char *const *k = known; *k; k++) {
            int w = snprintf(list + used, sizeof list - used, "%s%s", k == known ? "" : ", ", *k);
            if (w < 0 || (size_t)w >= sizeof list - used)
                break;
            used += (size_t)w;
        }
        return hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: unknown section '%s' (expected one of: %s)",
                         hw_doc_name(doc), hw_node_key_line(root, i), key, list);
    }
    return 0;
}
