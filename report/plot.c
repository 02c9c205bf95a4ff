/* hillwalk — SVG figures (see report/plot.h).  Plain fprintf of fixed-precision numbers: the same
 * input gives the same bytes on every machine. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/plot.h"

static const char *const palette[10] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

const char *hw_plot_palette(int i)
{
    if (i < 0) i = -i;
    return palette[i % 10];
}

void hw_plot_svg_begin(FILE *out, double W, double H)
{
    fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
                 "font-family=\"sans-serif\" font-size=\"12\">\n", W, H, W, H);
    fputs("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n", out);
}

void hw_plot_xml_escape(FILE *out, const char *s)
{
    if (!s) return;
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        case '\'': fputs("&apos;", out); break;
        default:
            /* control characters are not allowed in XML 1.0 text */
            if ((unsigned char)*s < 0x20 && *s != '\n' && *s != '\t') fputc(' ', out);
            else fputc(*s, out);
        }
    }
}

/* ---- ticks -------------------------------------------------------------------------------------- */

/* The 1-2-5 number nearest to raw (Heckbert's "nice numbers", thresholds 1.5, 3, 7 on the mantissa). */
static double nice_step(double raw)
{
    double e = floor(log10(raw));
    double p = pow(10.0, e);
    double m = raw / p;
    double s = m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10;
    return s * p;
}

int hw_plot_nice_ticks(double lo, double hi, int target, double *first, double *step)
{
    if (!isfinite(lo) || !isfinite(hi) || !(hi > lo)) return 0;
    if (target < 2) target = 2;
    double s = nice_step((hi - lo) / target);
    if (!(s > 0) || !isfinite(s)) return 0;
    double f = ceil(lo / s - 1e-9) * s;
    int k = (int)floor((hi - f) / s + 1e-9) + 1;
    if (k > HW_PLOT_MAX_TICKS) k = HW_PLOT_MAX_TICKS;
    if (k < 0) k = 0;
    if (first) *first = f;
    if (step) *step = s;
    return k;
}

int hw_plot_nice_range(double *lo, double *hi, int target)
{
    if (!isfinite(*lo) || !isfinite(*hi) || *hi < *lo) return HW_ERR_INVALID;
    if (*hi == *lo) {
        double d = *lo == 0 ? 1 : 0.1 * fabs(*lo);
        *lo -= d;
        *hi += d;
    }
    if (target < 2) target = 2;
    double s = nice_step((*hi - *lo) / target);
    double a = floor(*lo / s + 1e-9) * s, b = ceil(*hi / s - 1e-9) * s;
    if (b <= a) b = a + s;
    *lo = a;
    *hi = b;
    return isfinite(a) && isfinite(b) ? 0 : HW_ERR_INVALID;
}

void hw_plot_format_tick(double v, double step, char *buf, size_t n)
{
    if (fabs(v) < 1e-9 * step) v = 0;
    double mag = fmax(fabs(v), step);
    int es = (int)floor(log10(step) + 1e-9);
    if (mag >= 1e6 || mag < 1e-3) {
        int em = (int)floor(log10(mag) + 1e-9);
        int d = em - es;
        if (d < 0) d = 0;
        if (d > 6) d = 6;
        snprintf(buf, n, "%.*e", d, v);
    } else {
        int d = es < 0 ? -es : 0;
        if (d > 9) d = 9;
        snprintf(buf, n, "%.*f", d, v);
    }
    if (strcmp(buf, "-0") == 0 || (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1)))
        memmove(buf, buf + 1, strlen(buf));
}

/* ---- building ----------------------------------------------------------------------------------- */

void hw_plot_chart_init(hw_plot_chart *c, const char *title, const char *xlabel, const char *ylabel)
{
    memset(c, 0, sizeof *c);
    c->title = title;
    c->xlabel = xlabel;
    c->ylabel = ylabel;
    c->xlim[0] = c->xlim[1] = c->ylim[0] = c->ylim[1] = NAN;
    c->legend = HW_PLOT_LEGEND_INSIDE;
    c->grid = 1;
}

hw_plot_series *hw_plot_add_series(hw_plot_chart *c, const char *label, int n, const double *x,
                                   const double *y)
{
    if (c->nseries >= HW_PLOT_MAX_SERIES) return NULL;
    hw_plot_series *s = &c->series[c->nseries++];
    memset(s, 0, sizeof *s);
    s->label = label;
    s->n = n;
    s->x = x;
    s->y = y;
    s->style = HW_PLOT_LINE;
    return s;
}

int hw_plot_add_bar(hw_plot_chart *c, int row, const char *row_label, double x0, double x1, const char *color)
{
    if (c->nbars >= HW_PLOT_MAX_BARS) return HW_ERR_LIMIT;
    c->bars[c->nbars++] = (hw_plot_bar){x0, x1, row, row_label, color};
    return 0;
}

int hw_plot_add_marker(hw_plot_chart *c, double x, const char *label, const char *color)
{
    if (c->nmarkers >= HW_PLOT_MAX_MARKERS) return HW_ERR_LIMIT;
    c->markers[c->nmarkers++] = (hw_plot_marker){x, label, color};
    return 0;
}

void hw_plot_figure_init(hw_plot_figure *f, const char *title, int rows, int cols)
{
    memset(f, 0, sizeof *f);
    f->title = title;
    f->rows = rows;
    f->cols = cols;
}

/* ---- validation and ranges ---------------------------------------------------------------------- */

static const char *nm(const char *s) { return s && *s ? s : "(untitled)"; }

static int check_chart(const hw_plot_chart *c, char *err, size_t n)
{
    for (int k = 0; k < 2; k++) {
        const double *lim = k ? c->ylim : c->xlim;
        int f0 = isfinite(lim[0]), f1 = isfinite(lim[1]);
        if (isinf(lim[0]) || isinf(lim[1]))
            return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': %s limit is infinite", nm(c->title), k ? "y" : "x");
        if (f0 && f1 && !(lim[1] > lim[0]))
            return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': %s limits [%g, %g] are empty, expected min < max",
                             nm(c->title), k ? "y" : "x", lim[0], lim[1]);
    }
    if (c->nseries < 0 || c->nseries > HW_PLOT_MAX_SERIES || c->nbars < 0 || c->nbars > HW_PLOT_MAX_BARS ||
        c->nmarkers < 0 || c->nmarkers > HW_PLOT_MAX_MARKERS)
        return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': element counts out of range", nm(c->title));
    if (c->timeline) {
        const hw_plot_timeline *t = c->timeline;
        if (t->nrows < 1 || t->nrows > HW_PLOT_MAX_ROWS || t->nstates < 1 || t->nstates > HW_PLOT_MAX_STATES ||
            t->niv < 0 || (t->niv > 0 && !t->iv))
            return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': timeline needs 1..%d rows, 1..%d states and "
                             "its intervals", nm(c->title), HW_PLOT_MAX_ROWS, HW_PLOT_MAX_STATES);
        for (int i = 0; i < t->niv; i++) {
            const hw_plot_interval *v = &t->iv[i];
            if (v->row < 0 || v->row >= t->nrows || v->state < 0 || v->state >= t->nstates)
                return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': interval %d has row %d / state %d, expected "
                                 "row < %d and state < %d", nm(c->title), i, v->row, v->state, t->nrows, t->nstates);
            if (!isfinite(v->x0) || !isfinite(v->x1))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "chart '%s': interval %d has a non-finite end",
                                 nm(c->title), i);
        }
        return 0;
    }
    for (int i = 0; i < c->nseries; i++) {
        const hw_plot_series *s = &c->series[i];
        if (s->n < 0 || (s->n > 0 && (!s->x || !s->y)))
            return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': series '%s': %d points but no x/y arrays",
                             nm(c->title), nm(s->label), s->n);
        int finite = 0;
        for (int j = 0; j < s->n && !finite; j++) finite = isfinite(s->x[j]) && isfinite(s->y[j]);
        if (!finite)
            return hw_errorf(err, n, HW_ERR_NONFINITE, "chart '%s': series '%s' has no finite point (%d points); "
                             "expected at least one finite (x, y)", nm(c->title), nm(s->label), s->n);
    }
    for (int i = 0; i < c->nbars; i++)
        if (!isfinite(c->bars[i].x0) || !isfinite(c->bars[i].x1) || c->bars[i].row < 0 ||
            c->bars[i].row >= HW_PLOT_MAX_ROWS)
            return hw_errorf(err, n, HW_ERR_INVALID, "chart '%s': bar %d: non-finite ends or row out of 0..%d",
                             nm(c->title), i, HW_PLOT_MAX_ROWS - 1);
    for (int i = 0; i < c->nmarkers; i++)
        if (!isfinite(c->markers[i].x))
            return hw_errorf(err, n, HW_ERR_NONFINITE, "chart '%s': marker %d at a non-finite x", nm(c->title), i);
    return 0;
}

/* Data range of the chart (series incl. bands, bars and markers on x; timeline intervals). */
static void data_range(const hw_plot_chart *c, double *x0, double *x1, double *y0, double *y1)
{
    double a = INFINITY, b = -INFINITY, p = INFINITY, q = -INFINITY;
    if (c->timeline) {
        for (int i = 0; i < c->timeline->niv; i++) {
            a = fmin(a, fmin(c->timeline->iv[i].x0, c->timeline->iv[i].x1));
            b = fmax(b, fmax(c->timeline->iv[i].x0, c->timeline->iv[i].x1));
        }
    }
    for (int i = 0; i < c->nseries && !c->timeline; i++) {
        const hw_plot_series *s = &c->series[i];
        for (int j = 0; j < s->n; j++) {
            if (!isfinite(s->x[j]) || !isfinite(s->y[j])) continue;
            a = fmin(a, s->x[j]);
            b = fmax(b, s->x[j]);
            double d = s->sd && isfinite(s->sd[j]) ? fabs(s->sd[j]) : 0;
            p = fmin(p, s->y[j] - d);
            q = fmax(q, s->y[j] + d);
        }
    }
    for (int i = 0; i < c->nbars; i++) {
        a = fmin(a, fmin(c->bars[i].x0, c->bars[i].x1));
        b = fmax(b, fmax(c->bars[i].x0, c->bars[i].x1));
    }
    if (c->zero_line && isfinite(p)) {
        p = fmin(p, 0);
        q = fmax(q, 0);
    }
    if (!isfinite(a)) a = 0, b = 1;
    if (!isfinite(p)) p = 0, q = 1;
    *x0 = a, *x1 = b, *y0 = p, *y1 = q;
}

/* ---- drawing ------------------------------------------------------------------------------------ */

typedef struct frame {
    double L, T, W, H; /* plot area, px in the figure */
    double x0, x1, y0, y1;
} frame;

/* Pixel coordinate, kept within ±1e5 px so clipped outliers stay short numbers. */
static double clampp(double v) { return v > 1e5 ? 1e5 : v < -1e5 ? -1e5 : v; }
static double PX(const frame *f, double x) { return clampp(f->L + (x - f->x0) / (f->x1 - f->x0) * f->W); }
static double PY(const frame *f, double y) { return clampp(f->T + f->H - (y - f->y0) / (f->y1 - f->y0) * f->H); }

static double text_w(const char *s, double size) { return s ? 0.58 * size * (double)strlen(s) : 0; }

/* Font size at most `size` (down to 8 px) at which s fits in avail px (bold text: 0.62 em per character). */
static double fit_size(const char *s, double size, double avail)
{
    double need = s ? 0.62 * size * (double)strlen(s) : 0;
    if (need <= avail || need <= 0) return size;
    return fmax(8, floor(size * avail / need));
}

static void text(FILE *o, double x, double y, const char *anchor, double size, const char *extra, const char *s)
{
    fprintf(o, "<text x=\"%.2f\" y=\"%.2f\"", x, y);
    if (anchor) fprintf(o, " text-anchor=\"%s\"", anchor);
    if (size > 0) fprintf(o, " font-size=\"%.0f\"", size);
    if (extra) fprintf(o, " %s", extra);
    fputc('>', o);
    hw_plot_xml_escape(o, s);
    fputs("</text>\n", o);
}

static const char *scolor(const hw_plot_series *s, int i) { return s->color ? s->color : hw_plot_palette(i); }

static int finite_pt(const hw_plot_series *s, int j) { return isfinite(s->x[j]) && isfinite(s->y[j]); }

/* The per-point text of a series (coordinate lists, one mark a point) is built in a buffer with
 * hw_fmt_f2 (printf's %.2f byte for byte) and written a buffer at a time. */
typedef struct pts_out {
    FILE *o;
    int n;
    char b[4096];
} pts_out;

static void pts_init(pts_out *p, FILE *o)
{
    p->o = o;
    p->n = 0;
}

static void pts_flush(pts_out *p)
{
    if (p->n > 0)
        fwrite(p->b, 1, (size_t)p->n, p->o);
    p->n = 0;
}

/* Room for len more characters (a string longer than the buffer is written through). */
static int pts_room(pts_out *p, size_t len)
{
    if ((size_t)p->n + len > sizeof p->b)
        pts_flush(p);
    return len <= sizeof p->b;
}

static void pts_str(pts_out *p, const char *str)
{
    size_t len = strlen(str);
    if (!pts_room(p, len)) {
        fwrite(str, 1, len, p->o);
        return;
    }
    memcpy(p->b + p->n, str, len);
    p->n += (int)len;
}

static void pts_f2(pts_out *p, double v)
{
    pts_room(p, HW_FMT_F2_MAX);
    p->n += hw_fmt_f2(p->b + p->n, v);
}

/* "x,y" then sep (may be empty) */
static void pts_xy(pts_out *p, double x, double y, const char *sep)
{
    pts_f2(p, x);
    pts_str(p, ",");
    pts_f2(p, y);
    pts_str(p, sep);
}

static void draw_band(FILE *o, const frame *f, const hw_plot_series *s, int i, const char *clip)
{
    int j = 0;
    while (j < s->n) {
        while (j < s->n && !(finite_pt(s, j) && isfinite(s->sd[j]))) j++;
        int a = j;
        while (j < s->n && finite_pt(s, j) && isfinite(s->sd[j])) j++;
        if (j - a < 2) continue;
        fprintf(o, "<polygon clip-path=\"url(#%s)\" fill=\"%s\" fill-opacity=\"%.2f\" stroke=\"none\" points=\"",
                clip, scolor(s, i), s->band_opacity > 0 ? s->band_opacity : 0.2);
        pts_out p;
        pts_init(&p, o);
        for (int k = a; k < j; k++) pts_xy(&p, PX(f, s->x[k]), PY(f, s->y[k] + fabs(s->sd[k])), " ");
        for (int k = j - 1; k >= a; k--) pts_xy(&p, PX(f, s->x[k]), PY(f, s->y[k] - fabs(s->sd[k])), k > a ? " " : "");
        pts_flush(&p);
        fputs("\"/>\n", o);
    }
}

static void stroke_attrs(FILE *o, const hw_plot_series *s, int i)
{
    fprintf(o, "fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\"", scolor(s, i), s->width > 0 ? s->width : 1.5);
    if (s->dash) {
        fputs(" stroke-dasharray=\"", o);
        hw_plot_xml_escape(o, s->dash);
        fputc('"', o);
    }
}

static void draw_series(FILE *o, const frame *f, const hw_plot_series *s, int i, const char *clip)
{
    if (s->style & HW_PLOT_LINE) {
        int j = 0;
        while (j < s->n) {
            while (j < s->n && !finite_pt(s, j)) j++;
            int a = j;
            while (j < s->n && finite_pt(s, j)) j++;
            if (j - a < 2) {
                /* an isolated finite point between gaps: a dot so it is not lost */
                if (j - a == 1 && !(s->style & HW_PLOT_MARKS))
                    fprintf(o, "<circle clip-path=\"url(#%s)\" cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n",
                            clip, PX(f, s->x[a]), PY(f, s->y[a]), s->width > 0 ? s->width : 1.5, scolor(s, i));
                continue;
            }
            fprintf(o, "<polyline clip-path=\"url(#%s)\" ", clip);
            stroke_attrs(o, s, i);
            fputs(" points=\"", o);
            pts_out p;
            pts_init(&p, o);
            for (int k = a; k < j; k++) pts_xy(&p, PX(f, s->x[k]), PY(f, s->y[k]), k + 1 < j ? " " : "");
            pts_flush(&p);
            fputs("\"/>\n", o);
        }
    }
    if (s->style & HW_PLOT_MARKS) {
        /* <circle clip-path="url(#CLIP)" cx="X" cy="Y" r="R" fill="none" stroke="COLOR"/> */
        char head[160], tail[160], r[HW_FMT_F2_MAX];
        hw_fmt_f2(r, s->mark_radius > 0 ? s->mark_radius : 3);
        int nh = snprintf(head, sizeof head, "<circle clip-path=\"url(#%s)\" cx=\"", clip);
        int nt = snprintf(tail, sizeof tail, "\" r=\"%s\" fill=\"none\" stroke=\"%s\"/>\n", r, scolor(s, i));
        if (nh < 0 || nh >= (int)sizeof head || nt < 0 || nt >= (int)sizeof tail) { /* a long colour name */
            for (int j = 0; j < s->n; j++)
                if (finite_pt(s, j))
                    fprintf(o, "<circle clip-path=\"url(#%s)\" cx=\"%.2f\" cy=\"%.2f\" r=\"%s\" fill=\"none\" "
                               "stroke=\"%s\"/>\n", clip, PX(f, s->x[j]), PY(f, s->y[j]), r, scolor(s, i));
            return;
        }
        pts_out p;
        pts_init(&p, o);
        for (int j = 0; j < s->n; j++)
            if (finite_pt(s, j)) {
                pts_str(&p, head);
                pts_f2(&p, PX(f, s->x[j]));
                pts_str(&p, "\" cy=\"");
                pts_f2(&p, PY(f, s->y[j]));
                pts_str(&p, tail);
            }
        pts_flush(&p);
    }
}

static int bar_rows(const hw_plot_chart *c)
{
    int r = 0;
    for (int i = 0; i < c->nbars; i++)
        if (c->bars[i].row + 1 > r) r = c->bars[i].row + 1;
    return r;
}

static const char *bar_row_label(const hw_plot_chart *c, int row)
{
    for (int i = 0; i < c->nbars; i++)
        if (c->bars[i].row == row && c->bars[i].row_label) return c->bars[i].row_label;
    return NULL;
}

static double legend_width(const hw_plot_chart *c)
{
    double w = 0;
    for (int i = 0; i < c->nseries; i++)
        if (c->series[i].label && *c->series[i].label) w = fmax(w, text_w(c->series[i].label, 11));
    if (c->timeline)
        for (int i = 0; i < c->timeline->nstates; i++) w = fmax(w, text_w(c->timeline->state_label[i], 11));
    return w > 0 ? w + 36 : 0;
}

/* Left margin a chart needs for its timeline or bar-row labels (px). */
static double chart_left(const hw_plot_chart *c)
{
    double L = 72;
    if (c->timeline)
        for (int r = 0; r < c->timeline->nrows; r++) L = fmax(L, text_w(c->timeline->row_label[r], 11) + 14);
    for (int r = 0, nbr = bar_rows(c); r < nbr; r++) L = fmax(L, text_w(bar_row_label(c, r), 9) + 14);
    return L;
}

/* Right margin (px): room for a legend to the right. */
static double chart_right(const hw_plot_chart *c)
{
    double lw = legend_width(c);
    return c->legend == HW_PLOT_LEGEND_RIGHT && lw > 0 ? lw + 16 : 16;
}

/* One chart inside the box (ox, oy, w, h) of the figure, its plot area starting at least L px from
 * the left and ending at least R px from the right (panels of one column share them so their x
 * axes line up); id makes the clip path unique. */
static void draw_chart(FILE *o, const hw_plot_chart *c, double ox, double oy, double w, double h, double L,
                       double R, int id)
{
    char clip[32];
    snprintf(clip, sizeof clip, "clip%d", id);
    const hw_plot_timeline *tl = c->timeline;
    int nbr = bar_rows(c);
    double strip = nbr > 0 ? 6 + 12.0 * nbr : 0;
    double T = c->title ? 30 : 12, B = 48 + strip;
    if (!c->xlabel) B -= 16;
    L = fmax(L, chart_left(c));
    double lw = legend_width(c);
    R = fmax(R, chart_right(c));
    if (c->legend == HW_PLOT_LEGEND_BELOW && lw > 0) B += 20;
    frame f = {ox + L, oy + T, w - L - R, h - T - B, 0, 1, 0, 1};
    if (f.W < 20) f.W = 20;
    if (f.H < 20) f.H = 20;

    double dx0, dx1, dy0, dy1;
    data_range(c, &dx0, &dx1, &dy0, &dy1);
    int xfixed = isfinite(c->xlim[0]) && isfinite(c->xlim[1]);
    int yfixed = isfinite(c->ylim[0]) && isfinite(c->ylim[1]);
    if (xfixed) dx0 = c->xlim[0], dx1 = c->xlim[1];
    else {
        if (isfinite(c->xlim[0])) dx0 = c->xlim[0];
        if (isfinite(c->xlim[1])) dx1 = c->xlim[1];
        /* x of data curves: the exact data range reads better than padding (0..100 % stays) */
        if (dx1 <= dx0) hw_plot_nice_range(&dx0, &dx1, 6);
    }
    if (yfixed) dy0 = c->ylim[0], dy1 = c->ylim[1];
    else {
        if (isfinite(c->ylim[0])) dy0 = c->ylim[0];
        if (isfinite(c->ylim[1])) dy1 = c->ylim[1];
        hw_plot_nice_range(&dy0, &dy1, 5);
        if (isfinite(c->ylim[0])) dy0 = c->ylim[0];
        if (isfinite(c->ylim[1])) dy1 = c->ylim[1];
    }
    /* one fixed end beyond the data: keep a usable range */
    if (!(dx1 > dx0)) dx1 = dx0 + 1;
    if (!(dy1 > dy0)) dy1 = dy0 + 1;
    f.x0 = dx0, f.x1 = dx1, f.y0 = dy0, f.y1 = dy1;
    if (tl) f.y0 = 0, f.y1 = tl->nrows;

    if (c->title) text(o, f.L, oy + 20, NULL, fit_size(c->title, 13, ox + w - f.L - 6), "font-weight=\"bold\"", c->title);
    fprintf(o, "<clipPath id=\"%s\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath>\n",
            clip, f.L, f.T, f.W, f.H);

    double first, step;
    int nt;
    /* y grid, ticks and labels */
    if (!tl) {
        nt = hw_plot_nice_ticks(f.y0, f.y1, 5, &first, &step);
        for (int i = 0; i < nt; i++) {
            double v = first + i * step, y = PY(&f, v);
            char lab[48];
            hw_plot_format_tick(v, step, lab, sizeof lab);
            if (c->grid)
                fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#e0e0e0\"/>\n", f.L, y,
                        f.L + f.W, y);
            fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n", f.L - 5, y, f.L, y);
            text(o, f.L - 8, y + 4, "end", 0, NULL, lab);
        }
        if (c->zero_line && f.y0 < 0 && f.y1 > 0)
            fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#888\"/>\n", f.L, PY(&f, 0),
                    f.L + f.W, PY(&f, 0));
    } else {
        for (int r = 0; r < tl->nrows; r++) {
            double yc = f.T + (r + 0.5) * f.H / tl->nrows;
            text(o, f.L - 8, yc + 4, "end", 11, NULL, tl->row_label[r]);
        }
        for (int i = 0; i < tl->niv; i++) {
            const hw_plot_interval *v = &tl->iv[i];
            double a = PX(&f, fmin(v->x0, v->x1)), b = PX(&f, fmax(v->x0, v->x1));
            double rh = f.H / tl->nrows;
            const char *col = tl->state_color[v->state] ? tl->state_color[v->state] : hw_plot_palette(v->state);
            fprintf(o, "<rect clip-path=\"url(#%s)\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n",
                    clip, a, f.T + v->row * rh + 0.15 * rh, b - a, 0.7 * rh, col);
        }
    }
    /* x ticks */
    nt = hw_plot_nice_ticks(f.x0, f.x1, 6, &first, &step);
    double yb = f.T + f.H;
    for (int i = 0; i < nt; i++) {
        double v = first + i * step, x = PX(&f, v);
        char lab[48];
        hw_plot_format_tick(v, step, lab, sizeof lab);
        fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n", x, yb, x, yb + 5);
        text(o, x, yb + strip + 18, "middle", 0, NULL, lab);
    }
    /* data */
    for (int i = 0; i < c->nseries && !tl; i++)
        if (c->series[i].sd) draw_band(o, &f, &c->series[i], i, clip);
    for (int i = 0; i < c->nseries && !tl; i++) draw_series(o, &f, &c->series[i], i, clip);
    /* marker lines first, then their labels over every line (a white halo keeps a label readable
       where a neighbouring marker line crosses it) */
    for (int i = 0; i < c->nmarkers; i++) {
        const hw_plot_marker *m = &c->markers[i];
        if (m->x < f.x0 || m->x > f.x1) continue;
        double x = PX(&f, m->x);
        fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" stroke-dasharray=\"4,3\"/>\n",
                x, f.T, x, f.T + f.H, m->color ? m->color : "#666");
    }
    double last_lx = -1e9;
    int level = 0;
    for (int i = 0; i < c->nmarkers; i++) {
        const hw_plot_marker *m = &c->markers[i];
        if (m->x < f.x0 || m->x > f.x1 || !m->label) continue;
        double x = PX(&f, m->x);
        /* a label within 40 px of the previous one steps down a line, so neither hides the other */
        level = fabs(x - last_lx) < 40 ? (level + 1) % 4 : 0;
        last_lx = x;
        text(o, x + 3, f.T + 13 + 11.0 * level, NULL, 10,
             "fill=\"#444\" stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\"", m->label);
    }
    fprintf(o, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" stroke=\"black\"/>\n", f.L,
            f.T, f.W, f.H);
    /* bar strip under the plot area */
    for (int r = 0; r < nbr; r++) {
        const char *lab = bar_row_label(c, r);
        if (lab) text(o, f.L - 6, yb + 6 + 12.0 * r + 8.5, "end", 9, NULL, lab);
    }
    for (int i = 0; i < c->nbars; i++) {
        const hw_plot_bar *b = &c->bars[i];
        double a = fmax(f.L, PX(&f, fmin(b->x0, b->x1))), e = fmin(f.L + f.W, PX(&f, fmax(b->x0, b->x1)));
        if (e <= a) continue;
        fprintf(o, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"9\" fill=\"%s\"/>\n", a, yb + 6 + 12.0 * b->row,
                e - a, b->color ? b->color : "#777");
    }
    /* axis labels */
    if (c->xlabel) text(o, f.L + f.W / 2, yb + strip + 38, "middle", 0, NULL, c->xlabel);
    if (c->ylabel && !tl) {
        char tr[96];
        snprintf(tr, sizeof tr, "transform=\"translate(%.2f %.2f) rotate(-90)\"", ox + 16, f.T + f.H / 2);
        fprintf(o, "<text x=\"0\" y=\"0\" text-anchor=\"middle\" %s>", tr);
        hw_plot_xml_escape(o, c->ylabel);
        fputs("</text>\n", o);
    }
    /* legend */
    if (c->legend != HW_PLOT_LEGEND_NONE && lw > 0) {
        int ne = 0;
        for (int i = 0; i < c->nseries && !tl; i++) ne += c->series[i].label && *c->series[i].label;
        if (tl) ne = tl->nstates;
        int below = c->legend == HW_PLOT_LEGEND_BELOW;
        double lx = c->legend == HW_PLOT_LEGEND_RIGHT ? f.L + f.W + 10 : below ? f.L - 6 : f.L + f.W - lw - 6;
        double ly = below ? yb + strip + (c->xlabel ? 46 : 30) : f.T + 6;
        if (c->legend == HW_PLOT_LEGEND_INSIDE)
            fprintf(o, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"white\" fill-opacity=\"0.85\" "
                       "stroke=\"#ccc\"/>\n", lx, ly, lw, 8 + 15.0 * ne);
        int k = 0;
        double ex = lx; /* BELOW: entries side by side */
        for (int i = 0; i < (tl ? tl->nstates : c->nseries); i++) {
            double y = below ? ly + 12 : ly + 12 + 15.0 * k;
            double x = below ? ex : lx;
            const char *lab;
            if (tl) {
                fprintf(o, "<rect x=\"%.2f\" y=\"%.2f\" width=\"20\" height=\"9\" fill=\"%s\"/>\n", x + 6, y - 5,
                        tl->state_color[i] ? tl->state_color[i] : hw_plot_palette(i));
                lab = tl->state_label[i];
            } else {
                const hw_plot_series *s = &c->series[i];
                if (!s->label || !*s->label) continue;
                if (s->sd)
                    fprintf(o, "<rect x=\"%.2f\" y=\"%.2f\" width=\"20\" height=\"8\" fill=\"%s\" fill-opacity=\"%.2f\"/>\n",
                            x + 6, y - 4, scolor(s, i), s->band_opacity > 0 ? s->band_opacity : 0.2);
                if (s->style & HW_PLOT_LINE) {
                    fprintf(o, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" ", x + 6, y, x + 26, y);
                    stroke_attrs(o, s, i);
                    fputs("/>\n", o);
                }
                if (s->style & HW_PLOT_MARKS)
                    fprintf(o, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"none\" stroke=\"%s\"/>\n", x + 16, y,
                            s->mark_radius > 0 ? s->mark_radius : 3, scolor(s, i));
                lab = s->label;
            }
            text(o, x + 30, y + 4, NULL, 11, NULL, lab);
            ex += 30 + text_w(lab, 11) + 14;
            k++;
        }
    }
}

int hw_plot_figure_fwrite(FILE *out, const hw_plot_figure *f, char *err, size_t n)
{
    if (!out || !f) return hw_errorf(err, n, HW_ERR_INVALID, "plot: NULL stream or figure");
    if (f->rows < 1 || f->cols < 1 || f->rows * f->cols > HW_PLOT_MAX_PANELS)
        return hw_errorf(err, n, HW_ERR_INVALID, "figure '%s': %d x %d panels, expected 1..%d in all", nm(f->title),
                         f->rows, f->cols, HW_PLOT_MAX_PANELS);
    double pw = f->panel_w > 0 ? f->panel_w : 460, ph = f->panel_h > 0 ? f->panel_h : 300;
    if (!isfinite(pw) || !isfinite(ph))
        return hw_errorf(err, n, HW_ERR_INVALID, "figure '%s': non-finite panel size", nm(f->title));
    for (int i = 0; i < f->rows * f->cols; i++)
        if (f->panel[i]) {
            int st = check_chart(f->panel[i], err, n);
            if (st) return st;
        }
    double top = f->title ? 30 : 0;
    double W = pw * f->cols, H = top + ph * f->rows;
    hw_plot_svg_begin(out, W, H);
    if (f->title) text(out, W / 2, 21, "middle", fit_size(f->title, 15, W - 20), "font-weight=\"bold\"", f->title);
    for (int c = 0; c < f->cols; c++) {
        double L = 0, R = 0; /* the widest margins of the column */
        for (int r = 0; r < f->rows; r++)
            if (f->panel[r * f->cols + c]) {
                L = fmax(L, chart_left(f->panel[r * f->cols + c]));
                R = fmax(R, chart_right(f->panel[r * f->cols + c]));
            }
        for (int r = 0; r < f->rows; r++) {
            const hw_plot_chart *ch = f->panel[r * f->cols + c];
            if (ch) draw_chart(out, ch, c * pw, top + r * ph, pw, ph, L, R, r * f->cols + c);
        }
    }
    fputs("</svg>\n", out);
    return ferror(out) ? hw_errorf(err, n, HW_ERR_IO, "figure '%s': write error", nm(f->title)) : 0;
}

int hw_plot_figure_write(const char *path, const hw_plot_figure *f, char *err, size_t n)
{
    if (!path) return hw_errorf(err, n, HW_ERR_INVALID, "plot: NULL path");
    FILE *o = fopen(path, "w");
    if (!o) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    int st = hw_plot_figure_fwrite(o, f, err, n);
    if (fclose(o) && !st) st = hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    if (st) remove(path); /* no half-written figure left behind */
    return st;
}

int hw_plot_chart_write(const char *path, const hw_plot_chart *c, double w, double h, char *err, size_t n)
{
    hw_plot_figure f;
    hw_plot_figure_init(&f, NULL, 1, 1);
    f.panel[0] = c;
    f.panel_w = w > 0 ? w : 640;
    f.panel_h = h > 0 ? h : 400;
    return hw_plot_figure_write(path, &f, err, n);
}
