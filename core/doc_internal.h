/* hillwalk — private to core/doc*.c: the document tree's nodes, shared by the parser (doc.c) and
 * the editing functions (doc_edit.c). */
#ifndef HW_CORE_DOC_INTERNAL_H
#define HW_CORE_DOC_INTERNAL_H

#include <stddef.h>

#include "core/doc.h"

struct hw_node {
    hw_node_kind kind;
    int line;               /* 1-based */
    const char *file;       /* its document's name or one of its files[] */
    char *text;             /* scalar text (NUL-terminated), NULL for maps and sequences */
    int n, cap;             /* entries */
    char **keys;            /* map keys (n), NULL for sequences */
    int *key_lines;         /* 1-based line of each key (n), NULL for sequences */
    const char **key_files; /* file of each key (n), NULL for sequences: a key an edit added
                             * (hw_doc_map_add) may come from another file than its map */
    hw_node **items;        /* values (n) */
};

struct hw_doc {
    char *name;
    hw_node *root;
    char **files;           /* the other files this document holds nodes of (copied in by the
                             * editing functions); every node's file points to name or one of them */
    int nfiles;
};

/* A copy of s[0, len) with a NUL; NULL when out of memory. */
char *hw_doc_dup_str(const char *s, size_t len);
/* Free a node and everything under it (NULL: nothing). */
void hw_doc_node_free(hw_node *node);
/* A new empty node of `kind` at file:line; NULL when out of memory. */
hw_node *hw_doc_node_new(hw_node_kind kind, int line, const char *file);
/* Append a value (and for maps its key, which the node takes over, written in key_file). */
int hw_doc_node_push(hw_node *parent, char *key, const char *key_file, int key_line, hw_node *value);

#endif
