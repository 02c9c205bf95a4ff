/* hillwalk — report.html of a run folder (see report/report.h, hw_report_build).  A small JSON reader
 * (RFC 8259 subset: objects, arrays, strings with escapes, numbers, true/false/null) flattens
 * summary.json into key/value rows; numbers are shown exactly as written in the file. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/plot.h"
#include "report/report.h"

/* ---- JSON → HTML rows ----------------------------------------------------------------------------- */

typedef struct jp {
    const char *s, *p;
    FILE *o;            /* NULL: validate only */
    char *err;
    size_t n;
    int status;
    int depth;
    const char *name;   /* the file, for messages */
} jp;

static int jline(const jp *j)
{
    int l = 1;
    for (const char *q = j->s; q < j->p; q++) l += *q == '\n';
    return l;
}

static int jfail(jp *j, const char *what)
{
    if (!j->status) j->status = hw_errorf(j->err, j->n, HW_ERR_PARSE, "%s:%d: %s", j->name, jline(j), what);
    return j->status;
}

static void ws(jp *j)
{
    while (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r') j->p++;
}

/* A string at j->p; its (unescaped, UTF-8 \u kept as is) text written escaped to o if o. */
static int jstring(jp *j, FILE *o)
{
    if (*j->p != '"') return jfail(j, "expected a string");
    j->p++;
    while (*j->p && *j->p != '"') {
        char c = *j->p++;
        if ((unsigned char)c < 0x20) return jfail(j, "control character in a string");
        if (c == '\\') {
            char e = *j->p++;
            const char *map = strchr("\"\\/bfnrtu", e ? e : 'x');
            if (!e || !map) return jfail(j, "bad escape in a string");
            if (e == 'u') {
                for (int k = 0; k < 4; k++)
                    if (!strchr("0123456789abcdefABCDEF", j->p[k] ? j->p[k] : 'x')) return jfail(j, "bad \\u escape");
                if (o) fprintf(o, "\\u%.4s", j->p);
                j->p += 4;
                continue;
            }
            c = e == 'n' || e == 'r' || e == 't' || e == 'b' || e == 'f' ? ' ' : e;
        }
        if (o) {
            char b[2] = {c, 0};
            hw_plot_xml_escape(o, b);
        }
    }
    if (*j->p != '"') return jfail(j, "unterminated string");
    j->p++;
    return 0;
}

static int jscalar(jp *j, FILE *o)
{
    ws(j);
    if (*j->p == '"') return jstring(j, o);
    static const char *const lit[3] = {"true", "false", "null"};
    for (int k = 0; k < 3; k++)
        if (strncmp(j->p, lit[k], strlen(lit[k])) == 0) {
            if (o) fputs(lit[k], o);
            j->p += strlen(lit[k]);
            return 0;
        }
    const char *a = j->p;
    if (*j->p == '-') j->p++;
    if (!(*j->p >= '0' && *j->p <= '9')) return jfail(j, "expected a value (string, number, true, false, null, "
                                                          "object or array)");
    while (strchr("0123456789.eE+-", *j->p) && *j->p) j->p++;
    if (o) fprintf(o, "%.*s", (int)(j->p - a), a);
    return 0;
}

static int jvalue(jp *j, const char *key, int top);

/* Is the array at j->p made of scalars only? (peek without output) */
static int scalar_array(const jp *j)
{
    jp t = *j;
    t.o = NULL;
    t.p++;
    ws(&t);
    if (*t.p == ']') return 1;
    for (;;) {
        ws(&t);
        if (*t.p == '{' || *t.p == '[') return 0;
        if (jscalar(&t, NULL)) return 1; /* the real pass reports the error */
        ws(&t);
        if (*t.p == ',') t.p++;
        else return 1;
    }
}

static void row_open(jp *j, const char *key)
{
    if (!j->o) return;
    fputs("<tr><th>", j->o);
    hw_plot_xml_escape(j->o, key);
    fputs("</th><td>", j->o);
}

static void row_close(jp *j)
{
    if (j->o) fputs("</td></tr>\n", j->o);
}

static int jvalue(jp *j, const char *key, int top)
{
    ws(j);
    if (++j->depth > 64) return jfail(j, "nesting deeper than 64");
    char sub[512];
    if (*j->p == '{') {
        j->p++;
        ws(j);
        if (*j->p == '}') {
            j->p++;
            j->depth--;
            return 0;
        }
        for (;;) {
            ws(j);
            /* read the key into sub (prefix "key.") */
            if (*j->p != '"') return jfail(j, "expected a key string");
            const char *k0 = j->p + 1;
            if (jstring(j, NULL)) return j->status;
            int kl = (int)(j->p - 1 - k0);
            if (key && *key) snprintf(sub, sizeof sub, "%s.%.*s", key, kl, k0);
            else snprintf(sub, sizeof sub, "%.*s", kl, k0);
            ws(j);
            if (*j->p != ':') return jfail(j, "expected ':' after a key");
            j->p++;
            ws(j);
            if (top && *j->p == '{' && j->o) {
                /* a top-level object: a table of its own */
                fputs("</table>\n<h3>", j->o);
                hw_plot_xml_escape(j->o, sub);
                fputs("</h3>\n<table>\n", j->o);
            }
            int was_obj = top && *j->p == '{';
            if (jvalue(j, sub, 0)) return j->status;
            if (was_obj && j->o) fputs("</table>\n<table>\n", j->o); /* later scalars: a plain table */
            ws(j);
            if (*j->p == ',') {
                j->p++;
                continue;
            }
            if (*j->p == '}') {
                j->p++;
                break;
            }
            return jfail(j, "expected ',' or '}' in an object");
        }
    } else if (*j->p == '[') {
        if (scalar_array(j)) {
            row_open(j, key);
            j->p++;
            ws(j);
            int first = 1;
            while (*j->p != ']') {
                if (!first && j->o) fputs(", ", j->o);
                first = 0;
                if (jscalar(j, j->o)) return j->status;
                ws(j);
                if (*j->p == ',') j->p++;
                else if (*j->p != ']') return jfail(j, "expected ',' or ']' in an array");
                ws(j);
            }
            j->p++;
            row_close(j);
        } else {
            j->p++;
            for (int i = 0;; i++) {
                snprintf(sub, sizeof sub, "%s[%d]", key ? key : "", i);
                if (jvalue(j, sub, 0)) return j->status;
                ws(j);
                if (*j->p == ',') {
                    j->p++;
                    continue;
                }
                if (*j->p == ']') {
                    j->p++;
                    break;
                }
                return jfail(j, "expected ',' or ']' in an array");
            }
        }
    } else {
        row_open(j, key && *key ? key : "value");
        if (jscalar(j, j->o)) return j->status;
        row_close(j);
    }
    j->depth--;
    return 0;
}

/* ---- folder listing ------------------------------------------------------------------------------- */

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

static void href(FILE *o, const char *name)
{
    /* relative link; characters outside a safe set percent-encoded */
    for (const unsigned char *c = (const unsigned char *)name; *c; c++) {
        if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || strchr("-_.~", *c))
            fputc(*c, o);
        else fprintf(o, "%%%02X", *c);
    }
}

/* headline.csv (report/walker_headline.h) as the first table: "# reference: NAME", the header
 * measure,unit,model,reference,note, rows of five cells (no quoting).  0, or HW_ERR_PARSE naming the
 * line; o NULL: validate only. */
/* The model cell of headline.csv's row `measure` into out[n] ("" if the file or row is missing). */
static void headline_value(const char *path, const char *measure, char *out, size_t n)
{
    out[0] = 0;
    FILE *f = fopen(path, "r");
    if (!f) return;
    char line[1024];
    size_t lm = strlen(measure);
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] == '#' || strncmp(line, measure, lm) != 0 || line[lm] != ',') continue;
        char *unit_end = strchr(line + lm + 1, ',');
        if (!unit_end) break;
        char *model = unit_end + 1, *end = strchr(model, ',');
        if (end) *end = 0;
        snprintf(out, n, "%s", model);
        break;
    }
    fclose(f);
}

static int headline(const char *path, const char *beside, const char *beside_name, FILE *o, char *err,
                    size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0; /* optional */
    char line[1024], ref[256] = "the reference";
    int lineno = 0, st = 0, header = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] == '#') {
            if (strncmp(line, "# reference: ", 13) == 0) snprintf(ref, sizeof ref, "%.200s", line + 13);
            continue;
        }
        if (!header) {
            if (strcmp(line, "measure,unit,model,reference,note") != 0) {
                st = hw_errorf(err, n, HW_ERR_PARSE, "headline.csv:%d: expected the header "
                               "measure,unit,model,reference,note", lineno);
                break;
            }
            header = 1;
            if (o) {
                fputs("<h2>Headline</h2>\n<table class=\"headline\">\n<tr><th>measure</th><th>model</th>", o);
                if (beside) {
                    fputs("<th>", o);
                    hw_plot_xml_escape(o, beside_name);
                    fputs("</th>", o);
                }
                fputs("<th>human reference (", o);
                hw_plot_xml_escape(o, ref);
                fputs(")</th><th>unit</th><th>note</th></tr>\n", o);
            }
            continue;
        }
        char *cell[5];
        int nc = 0;
        for (char *p = line; p && nc < 5; nc++) {
            cell[nc] = p;
            char *c = strchr(p, ',');
            if (c) *c = 0;
            p = c ? c + 1 : NULL;
            if (nc == 4 && p) nc = 99; /* a sixth cell */
        }
        if (nc != 5) {
            st = hw_errorf(err, n, HW_ERR_PARSE, "headline.csv:%d: expected 5 cells (measure,unit,model,reference,"
                           "note)", lineno);
            break;
        }
        if (o) {
            static const int order[4] = {0, 2, 3, 1};
            fputs("<tr><th>", o);
            hw_plot_xml_escape(o, cell[0]);
            fputs("</th>", o);
            for (int k = 1; k < 4; k++) {
                fputs("<td>", o);
                hw_plot_xml_escape(o, *cell[order[k]] ? cell[order[k]] : "–");
                fputs("</td>", o);
                if (k == 1 && beside) {
                    char v[256];
                    headline_value(beside, cell[0], v, sizeof v);
                    fputs("<td>", o);
                    hw_plot_xml_escape(o, *v ? v : "–");
                    fputs("</td>", o);
                }
            }
            fputs("<td>", o);
            hw_plot_xml_escape(o, cell[4]);
            fputs("</td></tr>\n", o);
        }
    }
    fclose(f);
    if (!st && !header) st = hw_errorf(err, n, HW_ERR_PARSE, "headline.csv: no header line");
    if (!st && o) fputs("</table>\n", o);
    return st;
}

/* Rank of a figure in the order a gait researcher reads a run (angles, moments, GRF, activations,
 * timeline, energy, stick figures; an NSGA-II run's front, then its progress); others after, by name. */
static int fig_rank(const char *name)
{
    static const char *const order[] = {"angles.svg", "moments.svg", "grf.svg", "activations.svg", "timeline.svg",
                                        "energy.svg", "stick_frames.svg", "stick.svg", "front.svg",
                                        "hypervolume.svg"};
    for (size_t k = 0; k < sizeof order / sizeof *order; k++)
        if (strcmp(name, order[k]) == 0) return (int)k;
    return 1000;
}

static int cmp_fig(const void *a, const void *b)
{
    const char *x = *(char *const *)a, *y = *(char *const *)b;
    int rx = fig_rank(x), ry = fig_rank(y);
    return rx != ry ? (rx < ry ? -1 : 1) : strcmp(x, y);
}

/* The path of `to` relative to the folder `from` into out[n] (both resolved with realpath), or `to`
 * itself if either cannot be resolved. */
static void relative_path(const char *from, const char *to, char *out, size_t n)
{
    char a[PATH_MAX], b[PATH_MAX];
    if (!realpath(from, a) || !realpath(to, b)) {
        snprintf(out, n, "%s", to);
        return;
    }
    size_t i = 0, common = 0;
    while (a[i] && a[i] == b[i]) {
        if (a[i] == '/') common = i;
        i++;
    }
    if (!a[i] && (b[i] == '/' || !b[i])) common = i;  /* `to` inside `from` (or equal) */
    else if (!b[i] && a[i] == '/') common = i;        /* `from` inside `to` */
    size_t len = 0;
    out[0] = 0;
    for (const char *p = a + common; *p; p++)
        if (*p == '/' && len + 4 < n) len += (size_t)snprintf(out + len, n - len, "../");
    const char *rest = b + common + (b[common] == '/');
    if (len < n) snprintf(out + len, n - len, "%s", *rest ? rest : ".");
    if (len && !*rest && len - 1 < n) out[len - 1] = 0; /* "../" -> ".." */
}

int hw_report_build(const char *dir, int *nsvg, char *err, size_t n)
{
    return hw_report_build_beside(dir, NULL, NULL, nsvg, err, n);
}

int hw_report_build_beside(const char *dir, const char *beside, const char *beside_name, int *nsvg,
                           char *err, size_t n)
{
    if (nsvg) *nsvg = 0;
    if (beside && !beside_name) beside_name = beside;
    if (!dir) return hw_errorf(err, n, HW_ERR_INVALID, "report: NULL folder");
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return hw_errorf(err, n, HW_ERR_IO, "%s: no such folder (expected a run's output folder)", dir);
    DIR *d = opendir(dir);
    if (!d) return hw_errorf(err, n, HW_ERR_IO, "%s: cannot open the folder", dir);
    char **names = NULL;
    int nn = 0, cap = 0, status = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *nmv = e->d_name;
        if (nmv[0] == '.' || strcmp(nmv, "report.html") == 0) continue;
        if (nn == cap) {
            cap = cap ? 2 * cap : 64;
            char **t = realloc(names, sizeof *names * (size_t)cap);
            if (!t) {
                status = hw_errorf(err, n, HW_ERR_NOMEM, "report: out of memory");
                break;
            }
            names = t;
        }
        names[nn] = malloc(strlen(nmv) + 1);
        if (!names[nn]) {
            status = hw_errorf(err, n, HW_ERR_NOMEM, "report: out of memory");
            break;
        }
        strcpy(names[nn++], nmv);
    }
    closedir(d);
    char *json = NULL;
    FILE *o = NULL;
    char path[4096];
    if (status) goto done;
    if (nn > 1) qsort(names, (size_t)nn, sizeof *names, cmp_str); /* names is NULL when nn == 0 (UB for qsort) */

    /* summary.json (an NSGA-II folder: indicators.json), validated before anything is written */
    const char *jname = "summary.json";
    snprintf(path, sizeof path, "%s/%s", dir, jname);
    FILE *jf = fopen(path, "rb");
    if (!jf) {
        jname = "indicators.json";
        snprintf(path, sizeof path, "%s/%s", dir, jname);
        jf = fopen(path, "rb");
    }
    if (jf) {
        long len = 0;
        if (fseek(jf, 0, SEEK_END) == 0) len = ftell(jf);
        rewind(jf);
        json = malloc((size_t)(len > 0 ? len : 0) + 1);
        if (!json) {
            fclose(jf);
            status = hw_errorf(err, n, HW_ERR_NOMEM, "report: out of memory");
            goto done;
        }
        size_t got = fread(json, 1, (size_t)(len > 0 ? len : 0), jf);
        json[got] = 0;
        fclose(jf);
        jp j = {json, json, NULL, err, n, 0, 0, jname};
        ws(&j);
        if (*j.p != '{') jfail(&j, "expected a JSON object at the top");
        else if (!jvalue(&j, "", 1)) {
            ws(&j);
            if (*j.p) jfail(&j, "text after the end of the top-level object");
        }
        if (j.status) {
            status = j.status;
            goto done;
        }
    }

    /* headline.csv, validated before anything is written */
    char hpath[4096];
    snprintf(hpath, sizeof hpath, "%s/headline.csv", dir);
    if ((status = headline(hpath, NULL, NULL, NULL, err, n)) != 0) goto done;
    char bpath[4096] = "", blink[4096] = "";
    if (beside) {
        struct stat bs;
        if (stat(beside, &bs) != 0 || !S_ISDIR(bs.st_mode)) {
            status = hw_errorf(err, n, HW_ERR_IO, "%s: no such folder (expected the run folder to show "
                               "beside %s)", beside, dir);
            goto done;
        }
        snprintf(bpath, sizeof bpath, "%s/headline.csv", beside);
        if ((status = headline(bpath, NULL, NULL, NULL, err, n)) != 0) goto done;
        relative_path(dir, beside, blink, sizeof blink);
    }
    int ns = 0;
    for (int i = 0; i < nn; i++) ns += ends_with(names[i], ".svg");
    /* a folder with neither a summary nor a figure is not a run folder: nothing is written */
    if (!json && ns == 0) {
        status = hw_errorf(err, n, HW_ERR_INVALID,
                           "'%s' holds no summary.json (or indicators.json) and no SVG figure: not a run folder",
                           dir);
        goto done;
    }

    snprintf(path, sizeof path, "%s/report.html", dir);
    o = fopen(path, "w");
    if (!o) {
        status = hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
        goto done;
    }
    const char *base = strrchr(dir, '/');
    base = base && base[1] ? base + 1 : dir;
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>hillwalk report: ", o);
    hw_plot_xml_escape(o, base);
    fputs("</title>\n<style>\nbody{font-family:sans-serif;margin:2em;max-width:1400px}\n"
          "table{border-collapse:collapse;margin-bottom:1em}\ntable.headline td{font-family:monospace}\nth,td{border:1px solid #ccc;padding:2px 8px;"
          "text-align:left;font-size:90%}\nth{background:#f4f4f4;font-weight:normal;font-family:monospace}\n"
          "figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}\nimg{max-width:100%;border:1px solid "
          "#ddd}\nfigcaption{font-family:monospace;font-size:85%}\n</style>\n</head>\n<body>\n<h1>hillwalk report: ", o);
    hw_plot_xml_escape(o, base);
    fputs("</h1>\n", o);
    if (beside) {
        fputs("<p>Beside it: <a href=\"", o);
        for (char *seg = blink, *sl; seg; seg = sl ? sl + 1 : NULL) { /* percent-encode each segment */
            sl = strchr(seg, '/');
            if (sl) *sl = 0;
            href(o, seg);
            if (sl) {
                *sl = '/';
                fputc('/', o);
            }
        }
        fputs("/report.html\">", o);
        hw_plot_xml_escape(o, beside_name);
        fputs("</a> (its report).</p>\n", o);
    }
    headline(hpath, beside ? bpath : NULL, beside_name, o, err, n);
    fprintf(o, "<h2>Figures (%d)</h2>\n", ns);
    char **figs = malloc(sizeof *figs * (size_t)(ns > 0 ? ns : 1));
    if (!figs) {
        status = hw_errorf(err, n, HW_ERR_NOMEM, "report: out of memory");
        goto done;
    }
    int nf = 0;
    for (int i = 0; i < nn; i++)
        if (ends_with(names[i], ".svg")) figs[nf++] = names[i];
    if (nf > 1) qsort(figs, (size_t)nf, sizeof *figs, cmp_fig);
    for (int i = 0; i < nf; i++) {
        fputs("<figure><a href=\"", o);
        href(o, figs[i]);
        fputs("\"><img src=\"", o);
        href(o, figs[i]);
        fputs("\" alt=\"", o);
        hw_plot_xml_escape(o, figs[i]);
        fputs("\"></a><figcaption>", o);
        hw_plot_xml_escape(o, figs[i]);
        fputs("</figcaption></figure>\n", o);
    }
    free(figs);
    fputs("<h2>Summary</h2>\n", o);
    if (json) {
        fputs("<table>\n", o);
        jp j = {json, json, o, err, n, 0, 0, jname};
        ws(&j);
        jvalue(&j, "", 1);
        fputs("</table>\n", o);
    } else {
        fputs("<p>No summary.json or indicators.json in this folder.</p>\n", o);
    }
    static const char *const ext[] = {".csv", ".sto", ".mot", ".xml", ".json", ".md", ".txt"};
    fputs("<h2>Data files</h2>\n<ul>\n", o);
    for (int i = 0; i < nn; i++) {
        int ok = 0;
        for (size_t k = 0; k < sizeof ext / sizeof *ext; k++) ok |= ends_with(names[i], ext[k]);
        if (!ok) continue;
        fputs("<li><a href=\"", o);
        href(o, names[i]);
        fputs("\">", o);
        hw_plot_xml_escape(o, names[i]);
        fputs("</a></li>\n", o);
    }
    fputs("</ul>\n<p>Written by hillwalk report. Figures are plain SVG (the stick figure animates with SMIL); "
          ".sto/.mot files open in OpenSim 4.</p>\n</body>\n</html>\n", o);
    if (fclose(o)) status = hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    o = NULL;
    if (nsvg) *nsvg = ns;
done:
    if (o) fclose(o);
    free(json);
    for (int i = 0; i < nn; i++) free(names[i]);
    free(names);
    return status;
}
