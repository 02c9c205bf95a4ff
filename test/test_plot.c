/* The output layer (report/plot.h): nice ticks for known ranges, well-formed and deterministic SVG
 * (a tiny XML checker: balanced tags, quoted attributes, no nan/inf in attribute values), NaN breaking
 * lines, error paths, the animated stick figure, report.html, the walker
 * figures of a short GH2010 run, and `hillwalk report`. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "report/anim.h"
#include "report/plot.h"
#include "report/report.h"
#include "report/walker_figures.h"
#include "test/util.h"

/* ---- a tiny XML checker --------------------------------------------------------------------------- */

/* 0 if text is well-formed enough for a browser's XML parser: every element closed in order, attribute
 * values quoted, '&' only in entities, no "nan"/"inf" inside attribute values (case-insensitive);
 * otherwise a line number > 0.  *nelem counts elements. */
static int xml_check(const char *s, int *nelem)
{
    char stack[256][40];
    int depth = 0, line = 1, ne = 0, root_closed = 0;
    for (const char *p = s; *p; p++) {
        if (*p == '\n') line++;
        if (*p == '&') {
            const char *ents[] = {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"};
            int ok = 0;
            for (int k = 0; k < 5; k++) ok |= strncmp(p, ents[k], strlen(ents[k])) == 0;
            if (!ok) return line;
        }
        if (*p == '>') return line; /* a stray '>' outside a tag is legal XML, but we never write one */
        if (*p != '<') continue;
        if (root_closed) return line;
        if (p[1] == '!' || p[1] == '?') { /* doctype, comment, declaration */
            const char *e = strchr(p, '>');
            if (!e) return line;
            p = e;
            continue;
        }
        int closing = p[1] == '/';
        const char *q = p + 1 + closing;
        char name[40];
        int nl = 0;
        while (*q && (isalnum((unsigned char)*q) || *q == ':' || *q == '-' || *q == '_') && nl < 39) name[nl++] = *q++;
        name[nl] = 0;
        if (!nl) return line;
        /* attributes */
        int self = 0;
        for (;;) {
            while (*q == ' ' || *q == '\n' || *q == '\t') {
                if (*q == '\n') line++;
                q++;
            }
            if (*q == '>') break;
            if (*q == '/' && q[1] == '>') {
                self = 1;
                q++;
                break;
            }
            if (closing || !(isalpha((unsigned char)*q))) return line;
            while (*q && *q != '=' && *q != ' ' && *q != '>') q++;
            if (*q != '=' || q[1] != '"') return line;
            q += 2;
            const char *v0 = q;
            while (*q && *q != '"') {
                if (*q == '<') return line;
                q++;
            }
            if (*q != '"') return line;
            for (const char *v = v0; v + 3 <= q; v++)
                if (strncasecmp(v, "nan", 3) == 0 || strncasecmp(v, "inf", 3) == 0) return line;
            q++;
        }
        if (closing) {
            if (depth == 0 || strcmp(stack[depth - 1], name)) return line;
            depth--;
            if (depth == 0) root_closed = 1;
        } else {
            ne++;
            if (!self) {
                if (depth == 256) return line;
                snprintf(stack[depth++], sizeof stack[0], "%s", name);
            } else if (depth == 0) {
                root_closed = 1;
            }
        }
        p = q;
    }
    if (nelem) *nelem = ne;
    return depth == 0 && root_closed ? 0 : line;
}

static int count(const char *s, const char *needle)
{
    int k = 0;
    for (const char *p = s; (p = strstr(p, needle)); p++) k++;
    return k;
}

/* The checker itself must reject what it is there to catch. */
static void test_xml_checker(void **state)
{
    (void)state;
    int ne;
    assert_int_equal(xml_check("<svg a=\"1\"><g><line x=\"2\"/></g></svg>\n", &ne), 0);
    assert_int_equal(ne, 3);
    assert_true(xml_check("<svg><g></svg>", NULL) > 0);              /* unbalanced */
    assert_true(xml_check("<svg><line x=\"nan\"/></svg>", NULL) > 0); /* nan attribute */
    assert_true(xml_check("<svg><line x=\"-inf\"/></svg>", NULL) > 0);
    assert_true(xml_check("<svg><text>a & b</text></svg>", NULL) > 0); /* raw ampersand */
    assert_true(xml_check("<svg><line x=1/></svg>", NULL) > 0);         /* unquoted */
    assert_true(xml_check("<svg></svg><svg></svg>", NULL) > 0);         /* two roots */
}

/* ---- ticks ---------------------------------------------------------------------------------------- */

static void test_ticks(void **state)
{
    (void)state;
    double f, s;
    /* exact decimal inputs: the tick values are exact multiples up to one rounding (1e-12) */
    assert_int_equal(hw_plot_nice_ticks(0, 100, 5, &f, &s), 6); /* 0, 20, .., 100 */
    assert_true(f == 0 && fabs(s - 20) < 1e-12);
    assert_int_equal(hw_plot_nice_ticks(0, 1, 5, &f, &s), 6); /* 0, 0.2, .., 1 */
    assert_true(fabs(s - 0.2) < 1e-15);
    assert_int_equal(hw_plot_nice_ticks(-3.7, 12.1, 5, &f, &s), 3); /* raw 3.16 -> 5: 0, 5, 10 */
    assert_true(fabs(s - 5) < 1e-12 && f == 0);
    assert_int_equal(hw_plot_nice_ticks(0.7, 1.3, 6, &f, &s), 7); /* 0.7 .. 1.3 by 0.1 (energetics) */
    assert_true(fabs(s - 0.1) < 1e-15 && fabs(f - 0.7) < 1e-12);
    assert_int_equal(hw_plot_nice_ticks(0.0025, 0.0049, 5, &f, &s), 5); /* 2.5e-3 .. 4.5e-3 by 5e-4 */
    assert_true(fabs(s - 5e-4) < 1e-18 && fabs(f - 0.0025) < 1e-15);
    assert_int_equal(hw_plot_nice_ticks(-130, -20, 5, &f, &s), 6); /* raw 22 -> 20: -120 .. -20 */
    assert_true(fabs(f + 120) < 1e-12 && fabs(s - 20) < 1e-12);
    assert_int_equal(hw_plot_nice_ticks(1, 1, 5, &f, &s), 0);
    assert_int_equal(hw_plot_nice_ticks(NAN, 1, 5, &f, &s), 0);
    assert_int_equal(hw_plot_nice_ticks(0, INFINITY, 5, &f, &s), 0);

    double lo = -3.7, hi = 12.1;
    assert_int_equal(hw_plot_nice_range(&lo, &hi, 5), 0);
    assert_true(lo == -5 && hi == 15);
    lo = hi = 2;
    assert_int_equal(hw_plot_nice_range(&lo, &hi, 5), 0);
    assert_true(lo < 2 && hi > 2);
    lo = NAN;
    assert_int_equal(hw_plot_nice_range(&lo, &hi, 5), HW_ERR_INVALID);

    char b[32];
    hw_plot_format_tick(-1e-17, 0.2, b, sizeof b);
    assert_string_equal(b, "0.0");
    hw_plot_format_tick(0.4, 0.2, b, sizeof b);
    assert_string_equal(b, "0.4");
    hw_plot_format_tick(1200, 200, b, sizeof b);
    assert_string_equal(b, "1200");
    hw_plot_format_tick(0.003, 0.0005, b, sizeof b);
    assert_string_equal(b, "0.0030");
    hw_plot_format_tick(2.5e-5, 5e-6, b, sizeof b);
    assert_string_equal(b, "2.5e-05");
    hw_plot_format_tick(-40, 20, b, sizeof b);
    assert_string_equal(b, "-40");
}

/* ---- figures -------------------------------------------------------------------------------------- */

#define NP 101
typedef struct fig_data {
    double x[NP], y1[NP], y2[NP], sd[NP], sx[5], sy[5];
    hw_plot_chart c[4];
    hw_plot_timeline tl;
    hw_plot_interval iv[4];
    hw_plot_figure f;
} fig_data;

/* A 2 × 2 figure using every feature: bands, a NaN gap, bars, markers, scatter, a timeline, and
 * text that needs escaping. */
static void build(fig_data *d)
{
    for (int i = 0; i < NP; i++) {
        d->x[i] = i;
        d->y1[i] = 30 * sin(2 * HW_PI * i / 100);
        d->y2[i] = i >= 40 && i < 45 ? (double)NAN : 20 * cos(2 * HW_PI * i / 100);
        d->sd[i] = 3;
    }
    d->y2[70] = INFINITY;
    for (int i = 0; i < 5; i++) d->sx[i] = 0.1 * i, d->sy[i] = 1 / (0.1 * i + 0.2);
    hw_plot_chart_init(&d->c[0], "Hip <angle> & \"R\"", "Gait cycle (%)", "Angle (deg)");
    hw_plot_series *s = hw_plot_add_series(&d->c[0], "model (mean ± SD)", NP, d->x, d->y1);
    s->sd = d->sd;
    hw_plot_add_series(&d->c[0], "ref's", NP, d->x, d->y2)->dash = "6,3";
    hw_plot_add_marker(&d->c[0], 62, "TO", NULL);
    d->c[0].zero_line = 1;
    hw_plot_chart_init(&d->c[1], "Power with EMG", "Gait cycle (%)", "Power (W)");
    hw_plot_add_series(&d->c[1], "unit", NP, d->x, d->y1);
    hw_plot_add_bar(&d->c[1], 0, "EMG", 0, 15, NULL);
    hw_plot_add_bar(&d->c[1], 0, NULL, 85, 100, NULL);
    hw_plot_add_bar(&d->c[1], 1, "SEC", 10, 40, "#1f77b4");
    hw_plot_chart_init(&d->c[2], "Pareto front", "COT", "1 - R");
    s = hw_plot_add_series(&d->c[2], "front", 5, d->sx, d->sy);
    s->style = HW_PLOT_MARKS;
    d->c[2].legend = HW_PLOT_LEGEND_RIGHT;
    memset(&d->tl, 0, sizeof d->tl);
    d->tl.nrows = 2;
    d->tl.row_label[0] = "ankle";
    d->tl.row_label[1] = "knee";
    d->tl.nstates = 2;
    d->tl.state_label[0] = "stance";
    d->tl.state_label[1] = "swing";
    d->iv[0] = (hw_plot_interval){0, 0.6, 0, 0};
    d->iv[1] = (hw_plot_interval){0.6, 1.0, 0, 1};
    d->iv[2] = (hw_plot_interval){0, 0.3, 1, 1};
    d->iv[3] = (hw_plot_interval){0.3, 1.0, 1, 0};
    d->tl.iv = d->iv;
    d->tl.niv = 4;
    hw_plot_chart_init(&d->c[3], "States", "Time (s)", NULL);
    d->c[3].timeline = &d->tl;
    hw_plot_figure_init(&d->f, "Test figure", 2, 2);
    for (int k = 0; k < 4; k++) d->f.panel[k] = &d->c[k];
}

static void test_figure_wellformed_deterministic(void **state)
{
    (void)state;
    char dir[256], p1[300], p2[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    static fig_data d;
    build(&d);
    snprintf(p1, sizeof p1, "%s/a.svg", dir);
    snprintf(p2, sizeof p2, "%s/b.svg", dir);
    int st = hw_plot_figure_write(p1, &d.f, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    build(&d); /* rebuilt from scratch: no state carried over */
    assert_int_equal(hw_plot_figure_write(p2, &d.f, err, sizeof err), 0);
    size_t n1, n2;
    char *a = hwt_read_file(p1, &n1), *b = hwt_read_file(p2, &n2);
    assert_non_null(a);
    assert_non_null(b);
    assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
    int ne = 0;
    assert_int_equal(xml_check(a, &ne), 0);
    assert_true(ne > 100);
    /* y2 has a NaN run at 40..44 and an inf at 70: three polylines; y1 twice (panels 0, 1): 5 */
    assert_int_equal(count(a, "<polyline"), 5);
    assert_int_equal(count(a, "<polygon"), 1);           /* the one SD band */
    assert_non_null(strstr(a, "Hip &lt;angle&gt; &amp; &quot;R&quot;"));
    assert_non_null(strstr(a, "ref&apos;s"));
    assert_int_equal(count(a, "clip-path=\"url(#clip3)\""), 4); /* the 4 timeline intervals */
    assert_int_equal(count(a, "stroke-dasharray=\"4,3\""), 1);  /* the TO marker */
    assert_int_equal(count(a, "height=\"9\""), 3 + 2);          /* 3 bars + 2 timeline legend boxes */
    /* the 0..100 % x axis is ticked 0, 20, .., 100 in each of the panels 0, 1 */
    assert_int_equal(count(a, ">80</text>"), 2);
    free(a);
    free(b);

    /* a single chart through hw_plot_chart_write and the FILE* variant give the same bytes */
    FILE *f = fopen(p1, "w");
    assert_non_null(f);
    hw_plot_figure one;
    hw_plot_figure_init(&one, NULL, 1, 1);
    one.panel[0] = &d.c[0];
    one.panel_w = 640;
    one.panel_h = 400;
    assert_int_equal(hw_plot_figure_fwrite(f, &one, err, sizeof err), 0);
    fclose(f);
    assert_int_equal(hw_plot_chart_write(p2, &d.c[0], 640, 400, err, sizeof err), 0);
    a = hwt_read_file(p1, &n1);
    b = hwt_read_file(p2, &n2);
    assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
    free(a);
    free(b);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_figure_errors(void **state)
{
    (void)state;
    char dir[256], p[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    snprintf(p, sizeof p, "%s/bad.svg", dir);
    double x[3] = {0, 1, 2}, y[3] = {NAN, NAN, NAN};
    hw_plot_chart c;
    hw_plot_chart_init(&c, "Knee", "x", "y");
    hw_plot_add_series(&c, "all-nan", 3, x, y);
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), HW_ERR_NONFINITE);
    assert_non_null(strstr(err, "all-nan"));
    assert_non_null(strstr(err, "Knee"));
    assert_null(fopen(p, "r")); /* no half-written file left behind */
    /* missing folder */
    y[1] = 1;
    assert_int_equal(hw_plot_chart_write("/nonexistent/dir/x.svg", &c, 0, 0, err, sizeof err), HW_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/dir/x.svg"));
    /* empty or infinite fixed range */
    c.ylim[0] = c.ylim[1] = 1;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "empty"));
    c.ylim[0] = NAN;
    c.ylim[1] = INFINITY;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), HW_ERR_INVALID);
    c.ylim[1] = NAN;
    /* NULL arrays */
    c.series[0].y = NULL;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), HW_ERR_INVALID);
    c.series[0].y = y;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), 0);
    /* one fixed end beyond all data (y = 1 < 5): still a finite, well-formed figure */
    c.ylim[0] = 5;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), 0);
    char *txt = hwt_read_file(p, NULL);
    assert_non_null(txt);
    assert_int_equal(xml_check(txt, NULL), 0);
    free(txt);
    c.ylim[0] = NAN;
    /* timeline with a row out of range */
    hw_plot_timeline tl;
    memset(&tl, 0, sizeof tl);
    tl.nrows = 1;
    tl.nstates = 1;
    hw_plot_interval iv = {0, 1, 1, 0};
    tl.iv = &iv;
    tl.niv = 1;
    c.timeline = &tl;
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "row 1"));
    /* capacities */
    hw_plot_chart_init(&c, NULL, NULL, NULL);
    for (int i = 0; i < HW_PLOT_MAX_SERIES; i++) assert_non_null(hw_plot_add_series(&c, NULL, 3, x, y));
    assert_null(hw_plot_add_series(&c, NULL, 3, x, y));
    for (int i = 0; i < HW_PLOT_MAX_MARKERS; i++) assert_int_equal(hw_plot_add_marker(&c, 1, NULL, NULL), 0);
    assert_int_equal(hw_plot_add_marker(&c, 1, NULL, NULL), HW_ERR_LIMIT);
    hw_plot_figure f;
    hw_plot_figure_init(&f, NULL, 5, 5);
    assert_int_equal(hw_plot_figure_write(p, &f, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* ---- animation ------------------------------------------------------------------------------------ */

static void test_anim(void **state)
{
    (void)state;
    char dir[256], p1[300], p2[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    enum { NF = 5 };
    double t[NF], seg[NF * 2 * 4], force[NF * 4], fx[NF];
    for (int r = 0; r < NF; r++) {
        t[r] = 0.04 * r;
        fx[r] = 0.05 * r;
        double a = 0.2 * sin(r);
        double s[8] = {fx[r], 1, fx[r] + 0.5 * sin(a), 1 - 0.5 * cos(a), fx[r], 1, fx[r] - 0.5 * sin(a), 1 - 0.5 * cos(a)};
        memcpy(seg + r * 8, s, sizeof s);
        double g[4] = {fx[r], 0, r == 2 ? 0.3 : 10, r == 2 ? 0.5 : 700}; /* |f| < 1 N at frame 2: hidden */
        memcpy(force + r * 4, g, sizeof g);
    }
    hw_anim_input in = {0};
    in.nframes = NF;
    in.t = t;
    in.nseg = 2;
    in.seg = seg;
    in.nforce = 1;
    in.force = force;
    in.follow_x = fx;
    in.title = "walk <test>";
    snprintf(p1, sizeof p1, "%s/a.svg", dir);
    snprintf(p2, sizeof p2, "%s/b.svg", dir);
    assert_int_equal(hw_anim_write(p1, &in, err, sizeof err), 0);
    assert_int_equal(hw_anim_write(p2, &in, err, sizeof err), 0);
    size_t n1, n2;
    char *a = hwt_read_file(p1, &n1), *b = hwt_read_file(p2, &n2);
    assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
    assert_int_equal(xml_check(a, NULL), 0);
    /* 2 segments × 4 + the arrow's 4 coordinates + its visibility; one sliding ground */
    assert_int_equal(count(a, "<animate "), 2 * 4 + 4 + 1);
    assert_int_equal(count(a, "<animateTransform"), 1);
    assert_int_equal(count(a, "keyTimes"), 0); /* evenly spaced frames */
    assert_non_null(strstr(a, "values=\"visible;visible;hidden;visible;visible\""));
    assert_non_null(strstr(a, "repeatCount=\"indefinite\""));
    /* every values list has NF entries */
    for (const char *v = strstr(a, "values=\""); v; v = strstr(v + 1, "values=\"")) {
        const char *e = strchr(v + 8, '"');
        int k = 1;
        for (const char *q = v + 8; q < e; q++) k += *q == ';';
        assert_int_equal(k, NF);
    }
    free(a);
    free(b);
    /* uneven frames write keyTimes */
    t[1] = 0.05;
    assert_int_equal(hw_anim_write(p1, &in, err, sizeof err), 0);
    a = hwt_read_file(p1, NULL);
    assert_true(count(a, "keyTimes") > 0);
    assert_int_equal(xml_check(a, NULL), 0);
    free(a);
    seg[9] = NAN;
    assert_int_equal(hw_anim_write(p1, &in, err, sizeof err), HW_ERR_NONFINITE);
    assert_non_null(strstr(err, "frame 1"));
    in.nframes = 1;
    assert_int_equal(hw_anim_write(p1, &in, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* Static frames (hw_anim_write_frames, thesis Fig. 2-8): a non-finite segment is skipped in its frame
 * only, every frame stays inside its own cell, text is escaped, errors are clear. */
static void test_anim_frames(void **state)
{
    (void)state;
    char dir[256], p1[300], p2[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    enum { NF = 3, NS = 2 };
    double seg[NF * NS * 4], ox[NF];
    const char *col[NF * NS];
    const char *lab[NF] = {"(1) 0%", "(2) <50%>", "(3) A&B"};
    for (int r = 0; r < NF; r++) {
        ox[r] = 10.0 * r; /* far apart in the world, side by side in the figure */
        double s[8] = {ox[r], 1, ox[r] + 0.3, 0.1, ox[r], 1, ox[r] - 0.2, 0};
        memcpy(seg + r * 8, s, sizeof s);
        col[r * 2] = "#333";
        col[r * 2 + 1] = r == 2 ? "#d62728" : NULL;
    }
    seg[1 * 8 + 4 + 2] = NAN; /* frame 1, segment 1: not drawn */
    hw_frames_input in = {.nframes = NF, .nseg = NS, .seg = seg, .color = col, .origin_x = ox, .label = lab,
                          .title = "seq <t>", .caption = "first line\nsecond & line", .width = 600, .height = 240,
                          .ground = 1};
    snprintf(p1, sizeof p1, "%s/a.svg", dir);
    snprintf(p2, sizeof p2, "%s/b.svg", dir);
    assert_int_equal(hw_anim_write_frames(p1, &in, err, sizeof err), 0);
    assert_int_equal(hw_anim_write_frames(p2, &in, err, sizeof err), 0);
    size_t n1, n2;
    char *a = hwt_read_file(p1, &n1), *b = hwt_read_file(p2, &n2);
    assert_true(n1 == n2 && memcmp(a, b, n1) == 0);
    assert_int_equal(xml_check(a, NULL), 0);
    assert_int_equal(count(a, "<line "), NF * NS - 1 + 1); /* one skipped, plus the ground */
    assert_int_equal(count(a, "<text"), 1 + NF + 2);       /* title, labels, two caption lines */
    assert_int_equal(count(a, "<animate"), 0);
    assert_non_null(strstr(a, "(2) &lt;50%&gt;"));
    assert_non_null(strstr(a, "second &amp; line"));
    assert_int_equal(count(a, "stroke=\"#d62728\""), 1);
    assert_int_equal(count(a, "stroke=\"black\""), 1); /* NULL colour = black: frame 0 (frame 1 skips it, frame 2 is red) */
    /* each segment lies inside its frame's cell: 600 / 3 = 200 px per frame, in frame order */
    int k = 0;
    for (const char *q = strstr(a, "stroke-linecap"); q; q = strstr(q + 1, "stroke-linecap")) k++;
    assert_int_equal(k, NF * NS - 1);
    const char *q = a;
    int seen = 0;
    while ((q = strstr(q, "<line x1=\"")) != NULL) {
        double x1, y1, x2, y2;
        assert_int_equal(sscanf(q, "<line x1=\"%lf\" y1=\"%lf\" x2=\"%lf\" y2=\"%lf\"", &x1, &y1, &x2, &y2), 4);
        q++;
        if (strncmp(q - 1, "<line x1=\"0\"", 12) == 0) continue; /* the ground line */
        int r = seen < 2 ? 0 : seen < 3 ? 1 : 2;             /* frame 1 has one segment */
        assert_true(x1 >= 200.0 * r && x1 <= 200.0 * (r + 1) && x2 >= 200.0 * r && x2 <= 200.0 * (r + 1));
        assert_true(y1 >= 0 && y1 <= 240 && y2 >= 0 && y2 <= 240);
        seen++;
    }
    assert_int_equal(seen, NF * NS - 1);
    free(a);
    free(b);
    /* errors */
    for (int i = 0; i < NF * NS * 4; i++) seg[i] = NAN;
    assert_int_equal(hw_anim_write_frames(p1, &in, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "no finite segment"));
    in.nframes = 0;
    assert_int_equal(hw_anim_write_frames(p1, &in, err, sizeof err), HW_ERR_INVALID);
    in.nframes = NF;
    seg[0] = seg[1] = seg[3] = 0, seg[2] = 1;
    assert_int_equal(hw_anim_write_frames("/nonexistent/dir/f.svg", &in, err, sizeof err), HW_ERR_IO);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* Marker labels are written after every marker line (and with a halo), so a neighbouring dashed
 * line never crosses a label ("TO" and "TO ref" 5 px apart). */
static void test_marker_labels_over_lines(void **state)
{
    (void)state;
    char dir[256], p[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    double x[3] = {0, 50, 100}, y[3] = {0, 1, 0};
    hw_plot_chart c;
    hw_plot_chart_init(&c, "markers", "x", "y");
    hw_plot_add_series(&c, "s", 3, x, y);
    assert_int_equal(hw_plot_add_marker(&c, 58, "TO", "#d62728"), 0);
    assert_int_equal(hw_plot_add_marker(&c, 59, "TO ref", NULL), 0);
    snprintf(p, sizeof p, "%s/m.svg", dir);
    assert_int_equal(hw_plot_chart_write(p, &c, 0, 0, err, sizeof err), 0);
    char *s = hwt_read_file(p, NULL);
    assert_non_null(s);
    assert_int_equal(xml_check(s, NULL), 0);
    const char *last_line = NULL;
    for (const char *q = strstr(s, "stroke-dasharray=\"4,3\""); q; q = strstr(q + 1, "stroke-dasharray=\"4,3\"")) last_line = q;
    const char *first_label = strstr(s, ">TO</text>");
    assert_non_null(last_line);
    assert_non_null(first_label);
    assert_true(first_label > last_line);
    assert_int_equal(count(s, "paint-order=\"stroke\""), 2);
    free(s);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* ---- report --------------------------------------------------------------------------------------- */

static void test_report(void **state)
{
    (void)state;
    char dir[256], p[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot"), 0);
    const char *files[] = {"b_fig.svg", "a fig.svg", "curves.csv", "kinematics.sto", "grf.mot", "notes.bin"};
    for (int i = 0; i < 6; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        assert_int_equal(hwt_write_file(p, "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n"), 0);
    }
    snprintf(p, sizeof p, "%s/summary.json", dir);
    assert_int_equal(hwt_write_file(p, "{\n  \"outcome\": \"completed\",\n  \"speed\": 1.25,\n  \"R\": {\"hip\": 0.9, "
                                       "\"knee\": null},\n  \"peaks\": [1.1, 0.8, 1.05],\n  \"note\": \"a<b\"\n}\n"), 0);
    int ns = -1;
    int st = hw_report_build(dir, &ns, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(ns, 2);
    snprintf(p, sizeof p, "%s/report.html", dir);
    char *h = hwt_read_file(p, NULL);
    assert_non_null(h);
    assert_non_null(strstr(h, "<img src=\"a%20fig.svg\""));
    assert_non_null(strstr(h, "<img src=\"b_fig.svg\""));
    assert_true(strstr(h, "a%20fig.svg") < strstr(h, "b_fig.svg")); /* sorted */
    assert_non_null(strstr(h, "href=\"curves.csv\""));
    assert_non_null(strstr(h, "href=\"kinematics.sto\""));
    assert_non_null(strstr(h, "href=\"grf.mot\""));
    assert_null(strstr(h, "notes.bin"));
    assert_null(strstr(h, "<script"));
    assert_non_null(strstr(h, "<th>speed</th><td>1.25</td>"));
    assert_non_null(strstr(h, "<th>R.knee</th><td>null</td>"));
    assert_non_null(strstr(h, "<th>peaks</th><td>1.1, 0.8, 1.05</td>"));
    assert_non_null(strstr(h, "a&lt;b"));
    free(h);

    /* CLI */
    char args[400], out[2048];
    snprintf(args, sizeof args, "report %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "2 figures"));
    assert_int_equal(hwt_run("report", out, sizeof out), 2);
    assert_non_null(strstr(out, "usage:"));
    assert_int_equal(hwt_run("report --bogus", out, sizeof out), 2);
    assert_int_equal(hwt_run("report /nonexistent/run", out, sizeof out), 1);
    assert_non_null(strstr(out, "no such folder"));

    /* malformed summary: line number in the message */
    snprintf(p, sizeof p, "%s/summary.json", dir);
    assert_int_equal(hwt_write_file(p, "{\n  \"a\": 1,\n  \"b\": nan\n}\n"), 0);
    assert_int_equal(hw_report_build(dir, &ns, err, sizeof err), HW_ERR_PARSE);
    assert_non_null(strstr(err, "summary.json:3:"));
    assert_int_equal(hw_report_build("/nonexistent/run", &ns, err, sizeof err), HW_ERR_IO);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* A folder with neither summary.json nor an SVG is not a run folder: hw_report_build refuses it
 * before writing anything (no report.html is created and later removed); a data file alone does
 * not make a run folder. */
static void test_report_refuses_non_run_folder(void **state)
{
    (void)state;
    char dir[256], p[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plot_norun"), 0);
    snprintf(p, sizeof p, "%s/curves.csv", dir);
    assert_int_equal(hwt_write_file(p, "a,b\n1,2\n"), 0);
    int ns = -1;
    assert_int_equal(hw_report_build(dir, &ns, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "not a run folder"));
    assert_int_equal(ns, 0);
    snprintf(p, sizeof p, "%s/report.html", dir);
    assert_null(hwt_read_file(p, NULL));
    /* one figure is enough */
    snprintf(p, sizeof p, "%s/fig.svg", dir);
    assert_int_equal(hwt_write_file(p, "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n"), 0);
    assert_int_equal(hw_report_build(dir, &ns, err, sizeof err), 0);
    assert_int_equal(ns, 1);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* ---- walker figures of a short GH2010 run --------------------------------------------------------- */

static hw_walker_model M;

static void test_walker_figures(void **state)
{
    (void)state;
    char err[1024] = "", dir[256], p[300];
    int st = hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    M.duration = 3.0; /* a few strides; ~0.3 s of CPU */
    static hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    static hw_gait_summary g;
    hw_gait_summarise(&w, "data/reference/winter1991_normal.csv", &g, err, sizeof err);
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "plotw"), 0);
    st = hw_walker_figures_write(dir, &w, &g, "data/reference/winter1991_normal.csv", err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    const char *svg[] = {"activations.svg", "timeline.svg", "stick.svg", "angles.svg", "moments.svg", "grf.svg"};
    int nsvg = g.strides_used > 0 ? 6 : 3;
    for (int i = 0; i < nsvg; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, svg[i]);
        char *s = hwt_read_file(p, NULL);
        assert_non_null(s);
        int line = xml_check(s, NULL);
        if (line) fprintf(stderr, "%s: line %d\n", svg[i], line);
        assert_int_equal(line, 0);
        free(s);
    }
    /* the stick figure of skeleton7: HAT, 2 thighs, 2 shanks, 2 × (ankle-heel, ankle-ball, heel-ball) */
    int fb[32], fp[32], tb[32], tp[32];
    assert_int_equal(hw_walker_stick_segments(&M.skel, 32, fb, fp, tb, tp), 11);
    assert_int_equal(hw_walker_stick_segments(&M.skel, 5, fb, fp, tb, tp), HW_ERR_LIMIT);
    snprintf(p, sizeof p, "%s/stick.svg", dir);
    char *s = hwt_read_file(p, NULL);
    assert_int_equal(count(s, "<animate "), 11 * 4 + 2 * 5);
    free(s);
    /* the OpenSim files are there (their content: test_opensim) */
    const char *osim[] = {"kinematics.sto", "grf.mot", "external_loads.xml"};
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, osim[i]);
        assert_true(hwt_count_in_file(p, i ? "ground_force_r_v" : "knee_angle_r", NULL) > 0);
    }
    /* unwritable folder: clear error */
    assert_int_equal(hw_walker_figures_write("/nonexistent/out", &w, &g, NULL, err, sizeof err), HW_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/out"));
    hw_walker_deinit(&w);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_xml_checker),    cmocka_unit_test(test_ticks),
        cmocka_unit_test(test_figure_wellformed_deterministic), cmocka_unit_test(test_figure_errors),
        cmocka_unit_test(test_anim),
        cmocka_unit_test(test_report),         cmocka_unit_test(test_report_refuses_non_run_folder),
        cmocka_unit_test(test_walker_figures),
        cmocka_unit_test(test_anim_frames),    cmocka_unit_test(test_marker_labels_over_lines),
    };
    return cmocka_run_group_tests_name("plot", tests, NULL, NULL);
}
