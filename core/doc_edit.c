/* hillwalk — model-file documents: copies and edits of a document tree (core/doc.h, "editing"),
 * for model files derived from a base (model/derive.c). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc_internal.h"
#include "core/hw.h"

/* ---- editing -------------------------------------------------------------------------------- */

/* The copy of `file` this document keeps (its own name or one of files[]), added if new; NULL when
 * out of memory. */
static const char *intern_file(hw_doc *doc, const char *file)
{
    if (strcmp(file, doc->name) == 0)
        return doc->name;
    for (int i = 0; i < doc->nfiles; i++)
        if (strcmp(file, doc->files[i]) == 0)
            return doc->files[i];
    char **files = realloc(doc->files, (size_t)(doc->nfiles + 1) * sizeof *files);
    if (files == NULL)
        return NULL;
    doc->files = files;
    char *copy = hw_doc_dup_str(file, strlen(file));
    if (copy == NULL)
        return NULL;
    doc->files[doc->nfiles++] = copy;
    return copy;
}

/* A deep copy of src owned by doc (its file names interned there); NULL when out of memory. */
static hw_node *node_copy(hw_doc *doc, const hw_node *src)
{
    const char *file = intern_file(doc, src->file);
    hw_node *node = file ? hw_doc_node_new(src->kind, src->line, file) : NULL;
    if (node == NULL)
        return NULL;
    if (src->kind == HW_NODE_SCALAR) {
        node->text = hw_doc_dup_str(src->text, strlen(src->text));
        if (node->text == NULL) {
            hw_doc_node_free(node);
            return NULL;
        }
        return node;
    }
    for (int i = 0; i < src->n; i++) {
        char *key = NULL;
        const char *kfile = NULL;
        if (src->kind == HW_NODE_MAP &&
            ((kfile = intern_file(doc, src->key_files[i])) == NULL ||
             (key = hw_doc_dup_str(src->keys[i], strlen(src->keys[i]))) == NULL)) {
            hw_doc_node_free(node);
            return NULL;
        }
        hw_node *child = node_copy(doc, src->items[i]);
        if (child == NULL || hw_doc_node_push(node, key, kfile, src->kind == HW_NODE_MAP ?
                                       src->key_lines[i] : 0, child) != HW_OK) {
            hw_doc_node_free(child);
            free(key);
            hw_doc_node_free(node);
            return NULL;
        }
    }
    return node;
}

hw_doc *hw_doc_copy(const hw_doc *src, const char *name, char *err, size_t n)
{
    hw_doc *doc = calloc(1, sizeof *doc);
    if (doc == NULL || (doc->name = hw_doc_dup_str(name, strlen(name))) == NULL ||
        (src->root != NULL && (doc->root = node_copy(doc, src->root)) == NULL)) {
        hw_doc_destroy(&doc);
        hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", name);
        return NULL;
    }
    return doc;
}

/* The editing functions take nodes of doc by their const handles (the accessors'); the nodes
 * themselves were allocated writable. */
static hw_node *writable(const hw_node *node) { return (hw_node *)(uintptr_t)node; }

int hw_doc_remove(hw_doc *doc, const hw_node *parent, int i)
{
    (void)doc;
    hw_node *p = writable(parent);
    if (p == NULL || p->kind == HW_NODE_SCALAR || i < 0 || i >= p->n)
        return HW_ERR_INVALID;
    hw_doc_node_free(p->items[i]);
    if (p->kind == HW_NODE_MAP)
        free(p->keys[i]);
    for (int k = i + 1; k < p->n; k++) {
        p->items[k - 1] = p->items[k];
        if (p->kind == HW_NODE_MAP) {
            p->keys[k - 1] = p->keys[k];
            p->key_lines[k - 1] = p->key_lines[k];
            p->key_files[k - 1] = p->key_files[k];
        }
    }
    p->n--;
    return HW_OK;
}

int hw_doc_replace(hw_doc *doc, const hw_node *parent, int i, const hw_node *value)
{
    hw_node *p = writable(parent);
    if (p == NULL || p->kind == HW_NODE_SCALAR || i < 0 || i >= p->n || value == NULL)
        return HW_ERR_INVALID;
    hw_node *copy = node_copy(doc, value);
    if (copy == NULL)
        return HW_ERR_NOMEM;
    hw_doc_node_free(p->items[i]);
    p->items[i] = copy;
    return HW_OK;
}

int hw_doc_seq_add(hw_doc *doc, const hw_node *seq, const hw_node *value)
{
    hw_node *p = writable(seq);
    if (p == NULL || p->kind != HW_NODE_SEQ || value == NULL)
        return HW_ERR_INVALID;
    hw_node *copy = node_copy(doc, value);
    if (copy == NULL)
        return HW_ERR_NOMEM;
    int st = hw_doc_node_push(p, NULL, NULL, 0, copy);
    if (st != HW_OK)
        hw_doc_node_free(copy);
    return st;
}

int hw_doc_map_add(hw_doc *doc, const hw_node *map, const char *key, const char *key_file,
                   int key_line, const hw_node *value)
{
    hw_node *p = writable(map);
    if (p == NULL || p->kind != HW_NODE_MAP || key == NULL || key_file == NULL || value == NULL ||
        hw_node_get(map, key) != NULL)
        return HW_ERR_INVALID;
    const char *kfile = intern_file(doc, key_file);
    char *k = hw_doc_dup_str(key, strlen(key));
    hw_node *copy = kfile && k ? node_copy(doc, value) : NULL;
    int st = copy ? hw_doc_node_push(p, k, kfile, key_line, copy) : HW_ERR_NOMEM;
    if (st != HW_OK) {
        hw_doc_node_free(copy);
        free(k);
    }
    return st;
}
