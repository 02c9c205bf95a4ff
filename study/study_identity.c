/* hillwalk — the study file's part of a run's identity (study/internal.h): its bytes but its
 * top-level `robust:` entry and, in the identity's hash (not in its legacy one), its
 * `generations:` entry.
 *
 * The robust choice changes which walker is chosen, not the search, so a finished run can be
 * chosen again (--resume) under another robust entry, or under one added to a file that had none.
 * The generations are the budget, which the checkpoint records by itself and an extension raises
 * (--extend with the study file's new generations).  Runs begun before the budget was left out have
 * the legacy hash, which a resume also accepts (hw_nsga2_identity.hash_alt).
 * The text is hashed, not the parsed study: the identities of existing runs are hashes of their
 * files' bytes, and a hash of the parsed values would change every one of them.
 *
 * Which bytes are the entry is found by the parser (core/doc.h), so that every way YAML can write
 * it is found and nothing else is: a block map over several lines (with blank and comment lines
 * among them), a flow map on one line or continued over lines (at any indentation), a quoted key,
 * a space before the colon, `? robust`, a root map at any indentation, CRLF or CR line ends; and
 * not a key that merely contains the word, nor `robust:` in a comment or a quoted string.  The
 * entry is whole lines: from the key's line to the entry's last line of content, then the blank
 * and comment lines after it that are indented (as a block's would be).  Lines are split where
 * libyaml splits them (LF, CRLF, CR, NEL, LS, PS).  Where the entry shares a line with something
 * else (a flow-style root map) nothing is left out: the entry is then part of the identity, and a
 * resume under another robust entry is refused rather than a wrong run resumed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc.h"
#include "core/hw.h"
#include "study/internal.h"

/* Length of the line break at t[i..len) (0: none). */
static size_t break_len(const char *t, size_t i, size_t len)
{
    const unsigned char *u = (const unsigned char *)t + i;
    size_t left = len - i;
    if (u[0] == '\n')
        return 1;
    if (u[0] == '\r')
        return left > 1 && u[1] == '\n' ? 2 : 1;
    if (left > 1 && u[0] == 0xC2 && u[1] == 0x85)
        return 2;
    if (left > 2 && u[0] == 0xE2 && u[1] == 0x80 && (u[2] == 0xA8 || u[2] == 0xA9))
        return 3;
    return 0;
}

/* The lines of t[0..len): line l (1-based) is t[start[l] .. start[l + 1]), its break included;
 * start[*nline + 1] = len.  Malloc'd; NULL if out of memory.  A break at the end of the text does
 * not begin another line. */
static size_t *line_starts(const char *t, size_t len, int *nline)
{
    size_t *start = malloc(3 * sizeof *start), cap = 3; /* a one-line text: start[1], start[2] */
    int n = 1;
    if (!start)
        return NULL;
    start[1] = 0;
    for (size_t i = 0; i < len;) {
        size_t b = break_len(t, i, len);
        i += b ? b : 1;
        if (b && i < len) {
            if ((size_t)n + 2 >= cap) {
                size_t *ns = realloc(start, 2 * cap * sizeof *start);
                if (!ns) {
                    free(start);
                    return NULL;
                }
                start = ns;
                cap *= 2;
            }
            start[++n] = i;
        }
    }
    start[n + 1] = len;
    *nline = n;
    return start;
}

/* The first byte of the line t[a..b) that is not a space or tab (b if none). */
static size_t first_char(const char *t, size_t a, size_t b)
{
    while (a < b && (t[a] == ' ' || t[a] == '\t'))
        a++;
    return a;
}

/* 1 if the line t[a..b) holds nothing YAML reads: blank, or a comment. */
static int is_void(const char *t, size_t a, size_t b)
{
    a = first_char(t, a, b);
    return a == b || break_len(t, a, b) != 0 || t[a] == '#';
}

/* 1 if the line t[a..b) is a document end marker ("..." then a blank, a break or nothing). */
static int is_doc_end(const char *t, size_t a, size_t b)
{
    return b - a >= 3 && memcmp(t + a, "...", 3) == 0 &&
           (a + 3 == b || t[a + 3] == ' ' || t[a + 3] == '\t' || break_len(t, a + 3, b) != 0);
}

/* The end of the key (robust, generations) written at t[a..b) as key, "key" or 'key': past its
 * colon (then a blank or the line's end), or where nothing but a comment follows it; 0 if it is
 * not written so there. */
static size_t key_end(const char *t, size_t a, size_t b, const char *key)
{
    char form[3][40];
    snprintf(form[0], sizeof form[0], "%s", key);
    snprintf(form[1], sizeof form[1], "\"%s\"", key);
    snprintf(form[2], sizeof form[2], "'%s'", key);
    for (size_t k = 0; k < sizeof form / sizeof form[0]; k++) {
        size_t m = strlen(form[k]);
        if (b - a >= m && memcmp(t + a, form[k], m) == 0) {
            size_t c = first_char(t, a + m, b);
            if (c < b && t[c] == ':' &&
                (c + 1 == b || t[c + 1] == ' ' || t[c + 1] == '\t' || break_len(t, c + 1, b)))
                return c + 1;
            if (c == b || break_len(t, c, b) || t[c] == '#')
                return c; /* `? robust` alone on its line, the value on the next */
        }
    }
    return 0;
}

/* 1 if the line t[a..b) holds nothing before the key but its indentation: `key:`, a quoted
 * form, or `? key` with nothing after it. */
static int starts_with_key(const char *t, size_t a, size_t b, const char *key)
{
    a = first_char(t, a, b);
    if (a < b && t[a] == '?') {
        size_t e = key_end(t, first_char(t, a + 1, b), b, key);
        return e && is_void(t, e, b);
    }
    size_t e = key_end(t, a, b, key);
    return e && t[e - 1] == ':';
}

/* Lines [*from, *to] of the text (1-based) are the top-level entry of key; 0 if there is none
 * that stands on lines of its own. */
static int entry_lines(const char *t, const hw_node *root, const size_t *start, int nline,
                       const char *key, int *from, int *to)
{
    int i = 0, size = hw_node_size(root);
    if (hw_node_kind_of(root) != HW_NODE_MAP)
        return 0;
    while (i < size && strcmp(hw_node_key_at(root, i), key) != 0)
        i++;
    if (i == size)
        return 0;
    int first = hw_node_key_line(root, i);
    int next = i + 1 < size ? hw_node_key_line(root, i + 1) : nline + 1;
    if (first < 1 || first > nline || next <= first ||
        !starts_with_key(t, start[first], start[first + 1], key))
        return 0;
    for (int l = first + 1; l < next; l++)
        if (is_doc_end(t, start[l], start[l + 1]))
            next = l;
    int last = next - 1;
    while (last > first && is_void(t, start[last], start[last + 1]))
        last--;
    while (last + 1 < next && (t[start[last + 1]] == ' ' || t[start[last + 1]] == '\t') &&
           is_void(t, start[last + 1], start[last + 2]))
        last++;
    *from = first;
    *to = last;
    return 1;
}

int hw_study_text_hash(const char *text, size_t len, const char *name, int skip_budget,
                       uint64_t *h, char *err, size_t n)
{
    /* a byte order mark is hashed but not parsed (hw_input_read drops it) */
    size_t bom = len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
    const char *t = text + bom;
    size_t tlen = len - bom;
    hw_doc *doc = hw_doc_parse(t, tlen, name, err, n);
    if (!doc)
        return HW_ERR_PARSE;
    int nline = 0;
    size_t *start = line_starts(t, tlen, &nline);
    if (!start) {
        hw_doc_destroy(&doc);
        return hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", name);
    }
    /* the entries left out (top-level keys: their lines do not overlap), in the text's order */
    static const char *const keys[2] = {"robust", "generations"};
    int from[2], to[2], k = 0;
    for (int q = 0; q < (skip_budget ? 2 : 1); q++)
        if (entry_lines(t, hw_doc_root(doc), start, nline, keys[q], &from[k], &to[k]))
            k++;
    if (k == 2 && from[1] < from[0]) {
        int f = from[0], l = to[0];
        from[0] = from[1], to[0] = to[1], from[1] = f, to[1] = l;
    }
    size_t at = 0; /* in t: what is hashed next */
    *h = hw_nsga2_hash_bytes(*h, text, bom);
    for (int q = 0; q < k; q++) {
        *h = hw_nsga2_hash_bytes(*h, t + at, start[from[q]] - at);
        at = start[to[q] + 1];
    }
    *h = hw_nsga2_hash_bytes(*h, t + at, tlen - at);
    free(start);
    hw_doc_destroy(&doc);
    return 0;
}

int hw_study_file_hash(const char *path, int skip_budget, uint64_t *h, char *err, size_t n)
{
    FILE *fp = hw_input_open(path, 0, "study file", err, n);
    if (!fp)
        return HW_ERR_IO;
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    int st = 0;
    do {
        if (len == cap) {
            char *nb = realloc(buf, cap = cap ? 2 * cap : 1 << 14);
            if (!nb) {
                st = hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = nb;
        }
        len += got = fread(buf + len, 1, cap - len, fp);
    } while (got > 0);
    if (!st && ferror(fp))
        st = hw_errorf(err, n, HW_ERR_IO, "%s: read error", path);
    fclose(fp);
    if (!st)
        st = hw_study_text_hash(buf ? buf : "", len, path, skip_budget, h, err, n);
    free(buf);
    return st;
}
