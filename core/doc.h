/* hillwalk — model-file documents.
 *
 * A model or parameter file (YAML) is parsed once into a read-only tree of nodes that remember their
 * file and line.  Each module reads its own section from the tree (core: bodies/joints/points/initial;
 * muscle: muscles/secs/springs; contact: contact; control: controllers/state machines), so adding a
 * section never touches the parser.  Every accessor that fails writes "file:line: what is wrong,
 * what was expected" into err and returns a negative status.  libyaml is used only in core/doc.c. */
#ifndef HW_DOC_H
#define HW_DOC_H

#include <stddef.h>

typedef enum hw_node_kind { HW_NODE_SCALAR, HW_NODE_MAP, HW_NODE_SEQ } hw_node_kind;

typedef struct hw_node hw_node;
typedef struct hw_doc hw_doc;

/* Parse a YAML file / an in-memory YAML text (name is used in messages).  Returns NULL and fills err
 * on failure (unreadable file, YAML syntax error, anchors/aliases, duplicate keys, empty document).
 * A file is read through hw_input_read (core/hw.h): a directory, device or FIFO, or more than
 * HW_INPUT_MAX bytes, is refused before reading; a UTF-8 byte order mark and CRLF line ends are
 * accepted.
 * The document owns every node; free with hw_doc_destroy(&doc). */
hw_doc *hw_doc_load(const char *path, char *err, size_t n);
hw_doc *hw_doc_parse(const char *text, size_t len, const char *name, char *err, size_t n);
void hw_doc_destroy(hw_doc **doc);

const hw_node *hw_doc_root(const hw_doc *doc);
const char *hw_doc_name(const hw_doc *doc);        /* file name used in messages */

hw_node_kind hw_node_kind_of(const hw_node *node);
int hw_node_line(const hw_node *node);             /* 1-based line of the node in its file */
const char *hw_node_file(const hw_node *node);
const char *hw_node_scalar(const hw_node *node);   /* scalar text, NULL if not a scalar */
int hw_node_size(const hw_node *node);             /* entries of a map or sequence, 0 for a scalar */
const hw_node *hw_node_at(const hw_node *node, int i);      /* i-th entry (map: value) or NULL */
const char *hw_node_key_at(const hw_node *node, int i);     /* i-th key of a map or NULL */
const hw_node *hw_node_get(const hw_node *map, const char *key); /* NULL if absent / not a map */
/* 1-based line and file of the i-th key of a map (0 and "?" if out of range): for messages about
 * the key itself (a key added by hw_doc_map_add may come from another file than its map). */
int hw_node_key_line(const hw_node *map, int i);
const char *hw_node_key_file(const hw_node *map, int i);

/* Typed reads of map[key].  *_opt variants leave *out unchanged and return 0 if key is absent.
 * Numbers must be finite ("nan", "inf", ".nan" are errors naming the line); integers must be
 * integral; "deg" suffix is not accepted — units are documented per field. */
int hw_node_double(const hw_node *map, const char *key, double *out, char *err, size_t n);
int hw_node_double_opt(const hw_node *map, const char *key, double *out, char *err, size_t n);
int hw_node_int(const hw_node *map, const char *key, int *out, char *err, size_t n);
int hw_node_int_opt(const hw_node *map, const char *key, int *out, char *err, size_t n);
int hw_node_string(const hw_node *map, const char *key, const char **out, char *err, size_t n);
int hw_node_string_opt(const hw_node *map, const char *key, const char **out, char *err, size_t n);
/* An angle stored under `key` (radians) or `key`_deg (degrees), e.g. "offset" / "offset_deg"; both
 * present is an error.  Leaves *out unchanged and returns 0 if neither is present. */
int hw_node_angle_opt(const hw_node *map, const char *key, double *out, char *err, size_t n);
/* A sequence of exactly `count` numbers (count < 0: any length up to max; *got receives it). */
int hw_node_doubles(const hw_node *map, const char *key, double *out, int count, int max, int *got,
                    char *err, size_t n);
/* Scalar node itself as a number. */
int hw_node_as_double(const hw_node *node, double *out, char *err, size_t n);

/* Require map and sequence kinds: error "file:line: <what> must be a mapping/sequence". */
int hw_node_expect(const hw_node *node, hw_node_kind kind, const char *what, char *err, size_t n);
/* Reject keys not in the NULL-terminated list allowed[]: "file:line: unknown key 'x' in <what>
 * (expected one of: a, b, c)". */
int hw_node_check_keys(const hw_node *map, const char *const *allowed, const char *what, char *err,
                       size_t n);
/* Format "file:line: " + message for a node into err; returns status. */
int hw_node_errorf(const hw_node *node, char *err, size_t n, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* ---- editing ------------------------------------------------------------------------------------
 * A model file derived from a base (model/derive.c) is the base's tree, copied and edited.  Copied
 * nodes keep the file and line they were read from (the document keeps a copy of each file name it
 * holds nodes of), so a message about a value names the file that wrote it.  The node arguments
 * must be nodes of doc (as its accessors return them); values are deep-copied from any document.
 * Each returns HW_OK, HW_ERR_NOMEM, or HW_ERR_INVALID for an index out of range, a node of the
 * wrong kind or (hw_doc_map_add) a key the map already has. */
/* A deep copy of src named `name` (hw_doc_name; its nodes keep their files). */
hw_doc *hw_doc_copy(const hw_doc *src, const char *name, char *err, size_t n);
/* Remove the i-th entry of a map or sequence (later entries move up). */
int hw_doc_remove(hw_doc *doc, const hw_node *parent, int i);
/* Replace the value of the i-th entry of a map or sequence (a map keeps the key). */
int hw_doc_replace(hw_doc *doc, const hw_node *parent, int i, const hw_node *value);
/* Append value to a sequence. */
int hw_doc_seq_add(hw_doc *doc, const hw_node *seq, const hw_node *value);
/* Append key: value to a map, the key written at key_file:key_line. */
int hw_doc_map_add(hw_doc *doc, const hw_node *map, const char *key, const char *key_file,
                   int key_line, const hw_node *value);

#endif
