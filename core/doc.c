/* hillwalk — model-file documents: YAML (libyaml event API) into a read-only node tree.
 *
 * This is the only file of the project that includes <yaml.h>.  The event API (not libyaml's
 * document loader) is used so that anchors and aliases can be refused where they appear, duplicate
 * keys can be caught with the line of the second key, and nesting depth can be bounded (the tree is
 * built and freed recursively, so garbage like "[[[[[[..." must not overflow the C stack).
 *
 * Rules enforced while building the tree:
 *   - exactly one document (an empty stream and a second "---" document are errors);
 *   - no anchors (&a) and no aliases (*a): a model file says every value where it is used;
 *   - map keys are scalars and unique within their map;
 *   - nesting at most HW_DOC_MAX_DEPTH levels.
 * Lines are 1-based in every message (libyaml marks are 0-based). */
#include "core/doc.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "core/doc_internal.h"
#include "core/hw.h"

#define HW_DOC_MAX_DEPTH 64

/* ---- small helpers ------------------------------------------------------------------------------ */

char *hw_doc_dup_str(const char *s, size_t len)
{
    char *d = malloc(len + 1);
    if (d != NULL) {
        memcpy(d, s, len);
        d[len] = '\0';
    }
    return d;
}

void hw_doc_node_free(hw_node *node)
{
    if (node == NULL)
        return;
    for (int i = 0; i < node->n; i++) {
        hw_doc_node_free(node->items[i]);
        if (node->keys != NULL)
            free(node->keys[i]);
    }
    free(node->items);
    free(node->keys);
    free(node->key_lines);
    free(node->key_files);
    free(node->text);
    free(node);
}

hw_node *hw_doc_node_new(hw_node_kind kind, int line, const char *file)
{
    hw_node *node = calloc(1, sizeof *node);
    if (node != NULL) {
        node->kind = kind;
        node->line = line;
        node->file = file;
    }
    return node;
}

/* Append a value (and for maps its key, which the node takes over, written in key_file). */
int hw_doc_node_push(hw_node *parent, char *key, const char *key_file, int key_line, hw_node *value)
{
    if (parent->n == parent->cap) {
        int cap = parent->cap ? 2 * parent->cap : 4;
        hw_node **items = realloc(parent->items, (size_t)cap * sizeof *items);
        if (items == NULL)
            return HW_ERR_NOMEM;
        parent->items = items;
        if (parent->kind == HW_NODE_MAP) {
            char **keys = realloc(parent->keys, (size_t)cap * sizeof *keys);
            if (keys == NULL)
                return HW_ERR_NOMEM;
            parent->keys = keys;
            int *lines = realloc(parent->key_lines, (size_t)cap * sizeof *lines);
            if (lines == NULL)
                return HW_ERR_NOMEM;
            parent->key_lines = lines;
            const char **files = realloc(parent->key_files, (size_t)cap * sizeof *files);
            if (files == NULL)
                return HW_ERR_NOMEM;
            parent->key_files = files;
        }
        parent->cap = cap;
    }
    if (parent->kind == HW_NODE_MAP) {
        parent->keys[parent->n] = key;
        parent->key_lines[parent->n] = key_line;
        parent->key_files[parent->n] = key_file;
    }
    parent->items[parent->n++] = value;
    return HW_OK;
}

/* ---- parser ------------------------------------------------------------------------------------- */

typedef struct parse_ctx {
    yaml_parser_t parser;
    const char *name;       /* document name for messages */
    int last_line;          /* 1-based number of the last line of the text */
    char *err;
    size_t n;
} parse_ctx;

static int mark_line(yaml_mark_t m) { return (int)m.line + 1; }

/* libyaml puts end-of-input one line past a last line without a newline; report the last line. */
static int error_line(const parse_ctx *c, yaml_mark_t m)
{
    int line = mark_line(m);
    return line > c->last_line ? c->last_line : line;
}

/* Next event; a libyaml error becomes "file:line: YAML syntax error: ...". */
static int next_event(parse_ctx *c, yaml_event_t *ev)
{
    if (yaml_parser_parse(&c->parser, ev))
        return HW_OK;
    const yaml_parser_t *p = &c->parser;
    const char *problem = p->problem ? p->problem : "unreadable input";
    int line = error_line(c, p->problem_mark);
    if (p->error == YAML_MEMORY_ERROR)
        return hw_errorf(c->err, c->n, HW_ERR_NOMEM, "%s: out of memory while parsing", c->name);
    if (p->error == YAML_READER_ERROR)
        return hw_errorf(c->err, c->n, HW_ERR_PARSE,
                         "%s:%d: unreadable text: %s (expected UTF-8 YAML text)", c->name, line,
                         problem);
    if (p->context != NULL)
        return hw_errorf(c->err, c->n, HW_ERR_PARSE,
                         "%s:%d: YAML syntax error: %s %s (opened on line %d); expected valid YAML",
                         c->name, line, problem, p->context, error_line(c, p->context_mark));
    return hw_errorf(c->err, c->n, HW_ERR_PARSE, "%s:%d: YAML syntax error: %s; expected valid YAML",
                     c->name, line, problem);
}

static int refuse_anchor(parse_ctx *c, const yaml_char_t *anchor, yaml_mark_t m)
{
    if (anchor == NULL)
        return HW_OK;
    return hw_errorf(c->err, c->n, HW_ERR_PARSE,
                     "%s:%d: anchor '&%s' is not allowed in model files; expected the value written "
                     "out in full",
                     c->name, mark_line(m), (const char *)anchor);
}

/* Build the node that starts with event *ev (already read; this function owns and deletes it). */
static int build_node(parse_ctx *c, yaml_event_t *ev, int depth, hw_node **out)
{
    int st = HW_OK;
    int line = mark_line(ev->start_mark);
    *out = NULL;
    if (depth > HW_DOC_MAX_DEPTH) {
        yaml_event_delete(ev);
        return hw_errorf(c->err, c->n, HW_ERR_PARSE,
                         "%s:%d: nesting deeper than %d levels; expected a shallow model file",
                         c->name, line, HW_DOC_MAX_DEPTH);
    }
    switch (ev->type) {
    case YAML_ALIAS_EVENT:
        st = hw_errorf(c->err, c->n, HW_ERR_PARSE,
                       "%s:%d: alias '*%s' is not allowed in model files; expected the value written "
                       "out in full",
                       c->name, line, (const char *)ev->data.alias.anchor);
        yaml_event_delete(ev);
        return st;
    case YAML_SCALAR_EVENT: {
        st = refuse_anchor(c, ev->data.scalar.anchor, ev->start_mark);
        if (st == HW_OK) {
            hw_node *node = hw_doc_node_new(HW_NODE_SCALAR, line, c->name);
            char *text = node ? hw_doc_dup_str((const char *)ev->data.scalar.value, ev->data.scalar.length)
                              : NULL;
            if (text == NULL) {
                free(node);
                st = hw_errorf(c->err, c->n, HW_ERR_NOMEM, "%s: out of memory", c->name);
            } else {
                node->text = text;
                *out = node;
            }
        }
        yaml_event_delete(ev);
        return st;
    }
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        int is_map = ev->type == YAML_MAPPING_START_EVENT;
        st = refuse_anchor(c, is_map ? ev->data.mapping_start.anchor : ev->data.sequence_start.anchor,
                           ev->start_mark);
        yaml_event_delete(ev);
        if (st != HW_OK)
            return st;
        hw_node *node = hw_doc_node_new(is_map ? HW_NODE_MAP : HW_NODE_SEQ, line, c->name);
        if (node == NULL)
            return hw_errorf(c->err, c->n, HW_ERR_NOMEM, "%s: out of memory", c->name);
        for (;;) {
            yaml_event_t e;
            st = next_event(c, &e);
            if (st != HW_OK)
                break;
            if (e.type == (is_map ? YAML_MAPPING_END_EVENT : YAML_SEQUENCE_END_EVENT)) {
                yaml_event_delete(&e);
                break;
            }
            char *key = NULL;
            int key_line = 0;
            if (is_map) {
                key_line = mark_line(e.start_mark);
                if (e.type != YAML_SCALAR_EVENT) {
                    st = hw_errorf(c->err, c->n, HW_ERR_PARSE,
                                   "%s:%d: map key is not a plain name; expected a scalar key",
                                   c->name, key_line);
                    yaml_event_delete(&e);
                    break;
                }
                st = refuse_anchor(c, e.data.scalar.anchor, e.start_mark);
                if (st == HW_OK) {
                    key = hw_doc_dup_str((const char *)e.data.scalar.value, e.data.scalar.length);
                    if (key == NULL)
                        st = hw_errorf(c->err, c->n, HW_ERR_NOMEM, "%s: out of memory", c->name);
                }
                yaml_event_delete(&e);
                if (st != HW_OK)
                    break;
                for (int i = 0; i < node->n; i++)
                    if (strcmp(node->keys[i], key) == 0) {
                        st = hw_errorf(c->err, c->n, HW_ERR_PARSE,
                                       "%s:%d: duplicate key '%s' (first on line %d); expected each "
                                       "key once per map",
                                       c->name, key_line, key, node->key_lines[i]);
                        break;
                    }
                if (st == HW_OK)
                    st = next_event(c, &e);
                if (st != HW_OK) {
                    free(key);
                    break;
                }
            }
            hw_node *child = NULL;
            st = build_node(c, &e, depth + 1, &child);
            if (st == HW_OK) {
                st = hw_doc_node_push(node, key, c->name, key_line, child);
                if (st != HW_OK) {
                    hw_doc_node_free(child);
                    free(key);
                    hw_errorf(c->err, c->n, st, "%s: out of memory", c->name);
                }
            } else {
                free(key);
            }
            if (st != HW_OK)
                break;
        }
        if (st != HW_OK) {
            hw_doc_node_free(node);
            return st;
        }
        *out = node;
        return HW_OK;
    }
    default:
        st = hw_errorf(c->err, c->n, HW_ERR_PARSE, "%s:%d: unexpected YAML event; expected a value",
                       c->name, line);
        yaml_event_delete(ev);
        return st;
    }
}

/* Parse the whole stream: STREAM-START DOCUMENT-START node DOCUMENT-END STREAM-END. */
static int parse_stream(parse_ctx *c, hw_node **root)
{
    yaml_event_t ev;
    int st;
    *root = NULL;
    if ((st = next_event(c, &ev)) != HW_OK)
        return st;
    yaml_event_delete(&ev); /* STREAM-START */
    if ((st = next_event(c, &ev)) != HW_OK)
        return st;
    if (ev.type == YAML_STREAM_END_EVENT) {
        yaml_event_delete(&ev);
        return hw_errorf(c->err, c->n, HW_ERR_PARSE, "%s:1: empty document; expected a YAML mapping",
                         c->name);
    }
    yaml_event_delete(&ev); /* DOCUMENT-START */
    if ((st = next_event(c, &ev)) != HW_OK)
        return st;
    if ((st = build_node(c, &ev, 1, root)) != HW_OK)
        return st;
    if ((st = next_event(c, &ev)) != HW_OK)
        goto fail;
    yaml_event_delete(&ev); /* DOCUMENT-END */
    if ((st = next_event(c, &ev)) != HW_OK)
        goto fail;
    if (ev.type != YAML_STREAM_END_EVENT) {
        st = hw_errorf(c->err, c->n, HW_ERR_PARSE,
                       "%s:%d: a second YAML document; expected exactly one document per file",
                       c->name, mark_line(ev.start_mark));
        yaml_event_delete(&ev);
        goto fail;
    }
    yaml_event_delete(&ev);
    return HW_OK;
fail:
    hw_doc_node_free(*root);
    *root = NULL;
    return st;
}

hw_doc *hw_doc_parse(const char *text, size_t len, const char *name, char *err, size_t n)
{
    if (name == NULL)
        name = "<text>";
    if (err != NULL && n > 0)
        err[0] = '\0';
    if (text == NULL) {
        hw_errorf(err, n, HW_ERR_INVALID, "%s: no text", name);
        return NULL;
    }
    hw_doc *doc = calloc(1, sizeof *doc);
    if (doc == NULL || (doc->name = hw_doc_dup_str(name, strlen(name))) == NULL) {
        free(doc);
        hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", name);
        return NULL;
    }
    /* libyaml reads NUL bytes as end of input in some paths and as errors in others; a model file
     * never contains one, so refuse it up front with its line. */
    const char *nul = memchr(text, '\0', len);
    if (nul != NULL) {
        int line = 1;
        for (const char *p = text; p < nul; p++)
            line += *p == '\n';
        hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: NUL byte in text; expected a UTF-8 text file", name,
                  line);
        hw_doc_destroy(&doc);
        return NULL;
    }
    parse_ctx c;
    memset(&c, 0, sizeof c);
    c.name = doc->name;
    c.last_line = 1;
    for (size_t i = 0; i < len; i++)
        c.last_line += text[i] == '\n' && i + 1 < len;
    c.err = err;
    c.n = n;
    if (!yaml_parser_initialize(&c.parser)) {
        hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", name);
        hw_doc_destroy(&doc);
        return NULL;
    }
    yaml_parser_set_input_string(&c.parser, (const unsigned char *)text, len);
    int st = parse_stream(&c, &doc->root);
    yaml_parser_delete(&c.parser);
    if (st != HW_OK) {
        hw_doc_destroy(&doc);
        return NULL;
    }
    return doc;
}

hw_doc *hw_doc_load(const char *path, char *err, size_t n)
{
    char *buf = NULL;
    size_t len = 0;
    if (hw_input_read(path, 0, "YAML file", &buf, &len, err, n) != HW_OK)
        return NULL;
    hw_doc *doc = hw_doc_parse(buf, len, path, err, n);
    free(buf);
    return doc;
}

void hw_doc_destroy(hw_doc **doc)
{
    if (doc == NULL || *doc == NULL)
        return;
    hw_doc_node_free((*doc)->root);
    for (int i = 0; i < (*doc)->nfiles; i++)
        free((*doc)->files[i]);
    free((*doc)->files);
    free((*doc)->name);
    free(*doc);
    *doc = NULL;
}

const hw_node *hw_doc_root(const hw_doc *doc) { return doc ? doc->root : NULL; }
const char *hw_doc_name(const hw_doc *doc) { return doc ? doc->name : NULL; }

/* ---- node access -------------------------------------------------------------------------------- */

hw_node_kind hw_node_kind_of(const hw_node *node) { return node ? node->kind : HW_NODE_SCALAR; }
int hw_node_line(const hw_node *node) { return node ? node->line : 0; }
const char *hw_node_file(const hw_node *node) { return node ? node->file : "?"; }
const char *hw_node_scalar(const hw_node *node)
{
    return node && node->kind == HW_NODE_SCALAR ? node->text : NULL;
}
int hw_node_size(const hw_node *node)
{
    return node && node->kind != HW_NODE_SCALAR ? node->n : 0;
}
const hw_node *hw_node_at(const hw_node *node, int i)
{
    if (node == NULL || node->kind == HW_NODE_SCALAR || i < 0 || i >= node->n)
        return NULL;
    return node->items[i];
}
const char *hw_node_key_at(const hw_node *node, int i)
{
    if (node == NULL || node->kind != HW_NODE_MAP || i < 0 || i >= node->n)
        return NULL;
    return node->keys[i];
}
int hw_node_key_line(const hw_node *map, int i)
{
    if (map == NULL || map->kind != HW_NODE_MAP || i < 0 || i >= map->n)
        return 0;
    return map->key_lines[i];
}
const char *hw_node_key_file(const hw_node *map, int i)
{
    if (map == NULL || map->kind != HW_NODE_MAP || i < 0 || i >= map->n)
        return "?";
    return map->key_files[i];
}
const hw_node *hw_node_get(const hw_node *map, const char *key)
{
    if (map == NULL || map->kind != HW_NODE_MAP || key == NULL)
        return NULL;
    for (int i = 0; i < map->n; i++)
        if (strcmp(map->keys[i], key) == 0)
            return map->items[i];
    return NULL;
}

int hw_node_errorf(const hw_node *node, char *err, size_t n, int status, const char *fmt, ...)
{
    if (err == NULL || n == 0)
        return status;
    int used = snprintf(err, n, "%s:%d: ", hw_node_file(node), hw_node_line(node));
    if (used < 0 || (size_t)used >= n)
        return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + used, n - (size_t)used, fmt, ap);
    va_end(ap);
    hw_text_sanitize(err);
    return status;
}

static const char *kind_name(hw_node_kind k)
{
    return k == HW_NODE_MAP ? "a mapping" : k == HW_NODE_SEQ ? "a sequence" : "a scalar";
}

int hw_node_expect(const hw_node *node, hw_node_kind kind, const char *what, char *err, size_t n)
{
    if (node != NULL && node->kind == kind)
        return HW_OK;
    if (node == NULL)
        return hw_errorf(err, n, HW_ERR_PARSE, "?:0: %s is missing; expected %s", what,
                         kind_name(kind));
    return hw_node_errorf(node, err, n, HW_ERR_PARSE, "%s is %s; expected %s", what,
                          kind_name(node->kind), kind_name(kind));
}

int hw_node_check_keys(const hw_node *map, const char *const *allowed, const char *what, char *err,
                       size_t n)
{
    int st = hw_node_expect(map, HW_NODE_MAP, what, err, n);
    if (st != HW_OK)
        return st;
    for (int i = 0; i < map->n; i++) {
        int ok = 0;
        for (const char *const *a = allowed; *a != NULL; a++)
            if (strcmp(*a, map->keys[i]) == 0) {
                ok = 1;
                break;
            }
        if (ok)
            continue;
        char list[512];
        size_t used = 0;
        list[0] = '\0';
        for (const char *const *a = allowed; *a != NULL && used < sizeof list; a++) {
            int w = snprintf(list + used, sizeof list - used, "%s%s", a == allowed ? "" : ", ", *a);
            if (w < 0)
                break;
            used += (size_t)w;
        }
        if (err != NULL && n > 0)
            snprintf(err, n, "%s:%d: unknown key '%s' in %s (expected one of: %s)",
                     map->key_files[i], map->key_lines[i], map->keys[i], what, list);
        return HW_ERR_PARSE;
    }
    return HW_OK;
}

/* Strict decimal number: optional sign, digits with optional point, optional exponent.  Refuses
 * nan/inf spellings, hex floats, YAML's .inf/.nan, empty text and trailing garbage. */
static int parse_number(const char *s, double *out)
{
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (*p >= '0' && *p <= '9') {
        p++;
        digits++;
    }
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9') {
            p++;
            digits++;
        }
    }
    if (digits == 0)
        return -1;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!(*p >= '0' && *p <= '9'))
            return -1;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (*p != '\0')
        return -1;
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == NULL || *end != '\0')
        return -1;
    if (!isfinite(v))
        return -2;
    *out = v;
    return 0;
}

int hw_node_as_double(const hw_node *node, double *out, char *err, size_t n)
{
    if (node == NULL)
        return hw_errorf(err, n, HW_ERR_PARSE, "?:0: missing number");
    if (node->kind != HW_NODE_SCALAR)
        return hw_node_errorf(node, err, n, HW_ERR_PARSE, "found %s; expected a number",
                              kind_name(node->kind));
    double v;
    int r = parse_number(node->text, &v);
    if (r == -2)
        return hw_node_errorf(node, err, n, HW_ERR_NONFINITE,
                              "number '%.40s' is out of range; expected a finite number", node->text);
    if (r != 0) {
        const char *t = node->text;
        const char *q = t[0] == '+' || t[0] == '-' ? t + 1 : t;
        if (q[0] == '.')
            q++;
        if (strncmp(q, "nan", 3) == 0 || strncmp(q, "NaN", 3) == 0 || strncmp(q, "NAN", 3) == 0 ||
            strncmp(q, "inf", 3) == 0 || strncmp(q, "Inf", 3) == 0 || strncmp(q, "INF", 3) == 0)
            return hw_node_errorf(node, err, n, HW_ERR_NONFINITE,
                                  "non-finite number '%.40s'; expected a finite number", t);
        return hw_node_errorf(node, err, n, HW_ERR_PARSE, "'%.40s' is not a number; expected a "
                              "decimal number", t);
    }
    *out = v;
    return HW_OK;
}

static int need_map(const hw_node *map, char *err, size_t n)
{
    if (map != NULL && map->kind == HW_NODE_MAP)
        return HW_OK;
    if (map == NULL)
        return hw_errorf(err, n, HW_ERR_INVALID, "?:0: no mapping given");
    return hw_node_errorf(map, err, n, HW_ERR_PARSE, "found %s; expected a mapping",
                          kind_name(map->kind));
}

static int missing(const hw_node *map, const char *key, const char *what, char *err, size_t n)
{
    return hw_node_errorf(map, err, n, HW_ERR_PARSE, "missing key '%s'; expected %s", key, what);
}

/* *v = map[key], NULL if absent (the start of every _opt typed read); HW_OK or need_map's message
 * (*v NULL). */
static int lookup(const hw_node *map, const char *key, const hw_node **v, char *err, size_t n)
{
    *v = NULL;
    int st = need_map(map, err, n);
    if (st == HW_OK)
        *v = hw_node_get(map, key);
    return st;
}

/* HW_OK if map is a mapping holding key; else need_map's message or "missing key ..., expected
 * what": the check of every required typed read before its _opt form reads the value. */
static int need_key(const hw_node *map, const char *key, const char *what, char *err, size_t n)
{
    int st = need_map(map, err, n);
    if (st == HW_OK && hw_node_get(map, key) == NULL)
        st = missing(map, key, what, err, n);
    return st;
}

int hw_node_double_opt(const hw_node *map, const char *key, double *out, char *err, size_t n)
{
    const hw_node *v;
    int st = lookup(map, key, &v, err, n);
    if (st != HW_OK || v == NULL)
        return st;
    double x;
    st = hw_node_as_double(v, &x, err, n);
    if (st == HW_OK)
        *out = x;
    return st;
}

int hw_node_double(const hw_node *map, const char *key, double *out, char *err, size_t n)
{
    int st = need_key(map, key, "a number", err, n);
    return st != HW_OK ? st : hw_node_double_opt(map, key, out, err, n);
}

int hw_node_int_opt(const hw_node *map, const char *key, int *out, char *err, size_t n)
{
    const hw_node *v;
    int st = lookup(map, key, &v, err, n);
    if (st != HW_OK || v == NULL)
        return st;
    if (v->kind != HW_NODE_SCALAR)
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%s' is %s; expected an integer", key,
                              kind_name(v->kind));
    const char *t = v->text;
    const char *p = t[0] == '+' || t[0] == '-' ? t + 1 : t;
    int ok = *p != '\0';
    for (; *p != '\0'; p++)
        if (*p < '0' || *p > '9')
            ok = 0;
    long x = 0;
    if (ok) {
        errno = 0;
        x = strtol(t, NULL, 10);
        if (errno != 0 || x < INT_MIN || x > INT_MAX)
            return hw_node_errorf(v, err, n, HW_ERR_INVALID,
                                  "integer '%.40s' is out of range; expected a value that fits "
                                  "an int",
                                  t);
    }
    if (!ok)
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%.40s' is not an integer; expected an "
                              "integer for '%s'",
                              t, key);
    *out = (int)x;
    return HW_OK;
}

int hw_node_int(const hw_node *map, const char *key, int *out, char *err, size_t n)
{
    int st = need_key(map, key, "an integer", err, n);
    return st != HW_OK ? st : hw_node_int_opt(map, key, out, err, n);
}

int hw_node_string_opt(const hw_node *map, const char *key, const char **out, char *err, size_t n)
{
    const hw_node *v;
    int st = lookup(map, key, &v, err, n);
    if (st != HW_OK || v == NULL)
        return st;
    if (v->kind != HW_NODE_SCALAR)
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%s' is %s; expected a text value", key,
                              kind_name(v->kind));
    *out = v->text;
    return HW_OK;
}

int hw_node_string(const hw_node *map, const char *key, const char **out, char *err, size_t n)
{
    int st = need_key(map, key, "a text value", err, n);
    return st != HW_OK ? st : hw_node_string_opt(map, key, out, err, n);
}

int hw_node_doubles(const hw_node *map, const char *key, double *out, int count, int max, int *got,
                    char *err, size_t n)
{
    int st = need_map(map, err, n);
    if (st != HW_OK)
        return st;
    const hw_node *v = hw_node_get(map, key);
    if (v == NULL) {
        if (count >= 0)
            return hw_node_errorf(map, err, n, HW_ERR_PARSE,
                                  "missing key '%s'; expected a list of %d numbers", key, count);
        return hw_node_errorf(map, err, n, HW_ERR_PARSE,
                              "missing key '%s'; expected a list of numbers", key);
    }
    if (v->kind != HW_NODE_SEQ) {
        if (count >= 0)
            return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%s' is %s; expected a list of %d "
                                  "numbers like [a, b]",
                                  key, kind_name(v->kind), count);
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%s' is %s; expected a list of numbers", key,
                              kind_name(v->kind));
    }
    if (count >= 0 && v->n != count)
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "'%s' has %d entries; expected %d numbers",
                              key, v->n, count);
    if (count < 0 && v->n > max)
        return hw_node_errorf(v, err, n, HW_ERR_LIMIT, "'%s' has %d entries; expected at most %d",
                              key, v->n, max);
    for (int i = 0; i < v->n; i++) {
        st = hw_node_as_double(v->items[i], &out[i], err, n);
        if (st != HW_OK)
            return st;
    }
    if (got != NULL)
        *got = v->n;
    return HW_OK;
}

int hw_node_angle_opt(const hw_node *map, const char *key, double *out, char *err, size_t n)
{
    int st = need_map(map, err, n);
    if (st != HW_OK)
        return st;
    char dkey[128];
    snprintf(dkey, sizeof dkey, "%s_deg", key);
    const hw_node *r = hw_node_get(map, key), *d = hw_node_get(map, dkey);
    if (r != NULL && d != NULL)
        return hw_node_errorf(d, err, n, HW_ERR_PARSE,
                              "both '%s' and '%s' given; expected one of them (radians or degrees)",
                              key, dkey);
    double v;
    if (r != NULL) {
        if ((st = hw_node_as_double(r, &v, err, n)) != HW_OK)
            return st;
        *out = v;
    } else if (d != NULL) {
        if ((st = hw_node_as_double(d, &v, err, n)) != HW_OK)
            return st;
        *out = v * HW_DEG;
    }
    return HW_OK;
}
