/* hillwalk — reading the prosthesis controller's parameters (model/prosthesis_load.h). */
#include "model/prosthesis_load.h"

#include <stdio.h>
#include <string.h>

#include "core/hw.h"

void hw_pros_check_message(const hw_pros_params *p, int bad, char *msg, size_t n)
{
    const hw_pros_param_info *t = hw_pros_param_info_at(bad - 1);
    if (!t) {
        snprintf(msg, n, "invalid parameters");
        return;
    }
    hw_pros_params c = *p;
    snprintf(msg, n, "%s = %.17g: expected a finite value in %s%g, %g] %s (%s)", t->name,
             *hw_pros_param_field(&c, bad - 1), t->lo_open ? "(" : "[", t->lo, t->hi, t->unit,
             t->what);
}

int hw_pros_params_read(const hw_node *map, const char *what, hw_pros_params *p, char *err, size_t n)
{
    int st = hw_node_expect(map, HW_NODE_MAP, what, err, n);
    if (st)
        return st;
    const int np = hw_pros_param_count();
    for (int i = 0; i < hw_node_size(map); i++) {
        const char *key = hw_node_key_at(map, i);
        int f = -1;
        for (int j = 0; j < np && f < 0; j++)
            if (strcmp(hw_pros_param_info_at(j)->name, key) == 0)
                f = j;
        if (f < 0) {
            char list[1024];
            size_t used = 0;
            list[0] = '\0';
            for (int j = 0; j < np; j++) {
                int w = snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "",
                                 hw_pros_param_info_at(j)->name);
                if (w < 0 || (size_t)w >= sizeof list - used)
                    break;
                used += (size_t)w;
            }
            return hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: unknown key '%s' in %s (expected one of: %s)",
                             hw_node_key_file(map, i), hw_node_key_line(map, i), key, what, list);
        }
        double v;
        char e2[256];
        if ((st = hw_node_as_double(hw_node_at(map, i), &v, e2, sizeof e2)))
            return hw_errorf(err, n, st, "%s.%s: %s", what, key, e2);
        *hw_pros_param_field(p, f) = v;
    }
    const int bad = hw_pros_check(p);
    if (bad) {
        char msg[384];
        hw_pros_check_message(p, bad, msg, sizeof msg);
        const char *name = hw_pros_param_info_at(bad - 1)->name;
        const hw_node *at = hw_node_get(map, name);
        return hw_errorf(err, n, HW_ERR_INVALID, "%s:%d: %s.%s", hw_node_file(at ? at : map),
                         hw_node_line(at ? at : map), what, msg);
    }
    return 0;
}

int hw_pros_params_load(const char *path, hw_pros_params *p, char *err, size_t n)
{
    hw_doc *doc = hw_doc_load(path, err, n);
    if (!doc)
        return HW_ERR_IO;
    const hw_node *root = hw_doc_root(doc);
    static const char *const keys[] = {"params", NULL};
    int st = hw_node_expect(root, HW_NODE_MAP, "a prosthesis parameter file", err, n);
    if (!st)
        st = hw_node_check_keys(root, keys, "a prosthesis parameter file", err, n);
    const hw_node *pm = st ? NULL : hw_node_get(root, "params");
    if (!st && !pm)
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: expected a 'params:' mapping", hw_doc_name(doc),
                       hw_node_line(root));
    if (!st) {
        *p = hw_pros_default_params();
        st = hw_pros_params_read(pm, "params", p, err, n);
    }
    hw_doc_destroy(&doc);
    return st;
}
