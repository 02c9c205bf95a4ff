/* hillwalk — sweep.csv and sweep.svg of a robustness map (report/sweep_out.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/plot.h"
#include "report/sweep_out.h"

static void put_num(FILE *out, double v, const char *fmt)
{
    if (isfinite(v))
        fprintf(out, fmt, v);
    else
        fputs("nan", out);
}

int hw_sweep_write_csv(FILE *out, const hw_sweep *s)
{
    for (int k = 0; k < s->naxes; k++)
        fprintf(out, "%s,", s->axis[k].name);
    fputs("outcome,status,time_s,distance_m,speed_m_s,steps,strides,cot,r_angles,r_moments\n", out);
    for (int p = 0; p < s->npoints; p++) {
        const hw_sweep_point *q = &s->pt[p];
        for (int k = 0; k < s->naxes; k++)
            fprintf(out, "%.10g,", q->v[k]);
        fprintf(out, "%s,%d,", q->status ? "error" : hw_walker_outcome_name(q->outcome), q->status);
        put_num(out, q->time, "%.4f");
        fputc(',', out);
        put_num(out, q->distance, "%.4f");
        fputc(',', out);
        put_num(out, q->speed, "%.5f");
        fprintf(out, ",%d,%d,", q->steps, q->strides);
        put_num(out, q->cot, "%.5f");
        fputc(',', out);
        put_num(out, q->r_angles, "%.4f");
        fputc(',', out);
        put_num(out, q->r_moments, "%.4f");
        fputc('\n', out);
    }
    return ferror(out) ? HW_ERR_IO : 0;
}

/* 1-D: time walked (top) and speed of the completed walks (bottom) against the value. */
static int write_line(FILE *out, const hw_sweep *s, char *err, size_t n)
{
    const int np = s->npoints;
    double *buf = malloc(sizeof(double) * (size_t)np * 3);
    if (!buf)
        return hw_errorf(err, n, HW_ERR_NOMEM, "sweep.svg: out of memory");
    double *x = buf, *t = buf + np, *v = buf + 2 * np;
    for (int p = 0; p < np; p++) {
        const hw_sweep_point *q = &s->pt[p];
        x[p] = q->v[0];
        t[p] = q->time;
        v[p] = q->status == 0 && q->outcome == HW_WALKER_COMPLETED ? q->speed : (double)NAN;
    }
    hw_plot_chart c1, c2;
    hw_plot_chart_init(&c1, "Time walked", s->axis[0].name, "time walked (s)");
    hw_plot_chart_init(&c2, "Speed of the completed walks", s->axis[0].name, "speed (m/s)");
    c1.ylim[0] = 0.0;
    c1.ylim[1] = s->duration;
    c1.legend = c2.legend = HW_PLOT_LEGEND_NONE;
    hw_plot_series *a = hw_plot_add_series(&c1, "time walked", np, x, t);
    a->style = HW_PLOT_LINE_MARKS;
    int nv = 0;
    for (int p = 0; p < np; p++)
        nv += isfinite(v[p]);
    if (nv > 0) {
        hw_plot_series *b = hw_plot_add_series(&c2, "speed", np, x, v);
        b->style = HW_PLOT_LINE_MARKS;
    }
    hw_plot_figure f;
    hw_plot_figure_init(&f, "Robustness map", 2, 1);
    f.panel[0] = &c1;
    f.panel[1] = nv > 0 ? &c2 : NULL;
    int st = hw_plot_figure_fwrite(out, &f, err, n);
    free(buf);
    return st;
}

/* The metric that colours a completed walk (speed or COT) and its range over the completed walks
 * (lo = hi = NaN if none). */
static double metric(const hw_sweep *s, const hw_sweep_point *q)
{
    return s->map_cot ? q->cot : q->speed;
}

static int completed(const hw_sweep_point *q)
{
    return q->status == 0 && q->outcome == HW_WALKER_COMPLETED;
}

static void metric_range(const hw_sweep *s, double *lo, double *hi)
{
    *lo = *hi = NAN;
    for (int p = 0; p < s->npoints; p++) {
        double v = metric(s, &s->pt[p]);
        if (!completed(&s->pt[p]) || !isfinite(v))
            continue;
        if (!(v >= *lo))
            *lo = v;
        if (!(v <= *hi))
            *hi = v;
    }
}

/* Colour of a completed walk by its metric's place u in the range: light green (low) to dark blue
 * (high); mid green without a range. */
static void walk_color(double u, char *buf, size_t n)
{
    if (!isfinite(u)) {
        snprintf(buf, n, "#1a9850");
        return;
    }
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    static const double c[3][3] = {{199, 233, 180}, {65, 182, 196}, {37, 52, 148}};
    int seg = u < 0.5 ? 0 : 1;
    double w = u < 0.5 ? u * 2.0 : (u - 0.5) * 2.0;
    int r = (int)lround(c[seg][0] + w * (c[seg + 1][0] - c[seg][0]));
    int g = (int)lround(c[seg][1] + w * (c[seg + 1][1] - c[seg][1]));
    int b = (int)lround(c[seg][2] + w * (c[seg + 1][2] - c[seg][2]));
    snprintf(buf, n, "#%02x%02x%02x", r, g, b);
}

static double unit(double v, double lo, double hi)
{
    return hi > lo ? (v - lo) / (hi - lo) : (isfinite(v) ? 0.5 : (double)NAN);
}

/* Colour of a fall by the fraction u of the duration walked before it, red (at once) to yellow
 * (nearly all of it); grey for no walk (u not finite). */
static void cell_color(double u, int completed_walk, char *buf, size_t n)
{
    if (completed_walk) {
        snprintf(buf, n, "#1a9850");
        return;
    }
    if (!isfinite(u)) {
        snprintf(buf, n, "#bbbbbb");
        return;
    }
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    int r = (int)lround(215.0 + u * (254.0 - 215.0));
    int g = (int)lround(48.0 + u * (224.0 - 48.0));
    int b = (int)lround(39.0 + u * (139.0 - 39.0));
    snprintf(buf, n, "#%02x%02x%02x", r, g, b);
}

/* The legend row of a 2-D map: falls by time walked, completed walks by the metric's range. */
static void legend(FILE *out, const hw_sweep *s, double y, double lo, double hi)
{
    for (int k = 0; k <= 10; k++) {
        char col[16];
        cell_color(k / 10.0, 0, col, sizeof col);
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"12\" height=\"10\" fill=\"%s\"/>\n",
                10.0 + 12.0 * k, y, col);
    }
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\">fell after 0 .. %.4g s</text>\n",
            10.0 + 12.0 * 11 + 6.0, y + 9.0, s->duration);
    const double x0 = 280.0;
    for (int k = 0; k <= 10; k++) {
        char col[16];
        walk_color(isfinite(lo) ? k / 10.0 : (double)NAN, col, sizeof col);
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"12\" height=\"10\" fill=\"%s\"/>\n",
                x0 + 12.0 * k, y, col);
    }
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\">completed, %s ", x0 + 12.0 * 11 + 6.0,
            y + 9.0, s->map_cot ? "COT" : "speed (m/s)");
    if (isfinite(lo))
        fprintf(out, "%.3g .. %.3g", lo, hi);
    else
        fputs("(none)", out);
    fputs(" (grey: could not run)</text>\n", out);
}

static void axis_titles(FILE *out, const hw_sweep *s, double L, double T, double w, double h)
{
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">", L + w / 2.0, T + h + 34.0);
    hw_plot_xml_escape(out, s->axis[0].name);
    fprintf(out, "</text>\n<text x=\"14\" y=\"%.2f\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
                 "%.2f)\">", T + h / 2.0, T + h / 2.0);
    hw_plot_xml_escape(out, s->axis[1].name);
    fputs("</text>\n", out);
}

static void title(FILE *out, const hw_sweep *s)
{
    fprintf(out, "<text x=\"10\" y=\"20\" font-size=\"13\">Robustness map (%d walks of %.4g s%s): "
                 "completed walks coloured by %s, falls by the time walked</text>\n",
            s->npoints, s->duration, s->samples ? ", random samples" : "",
            s->map_cot ? "COT" : "speed");
}

/* 2-D grid: one cell per walk, axis 0 across, axis 1 up; completed walks coloured (and labelled)
 * by speed or COT, falls by the fraction of the duration walked. */
static int write_heat(FILE *out, const hw_sweep *s)
{
    const int nx = s->axis[0].steps, ny = s->axis[1].steps;
    const double L = 110.0, R = 30.0, T = 50.0, B = 60.0;
    double cw = 560.0 / nx, ch = 400.0 / ny;
    if (cw > 70.0)
        cw = 70.0;
    if (ch > 40.0)
        ch = 40.0;
    const double W = fmax(L + cw * nx + R, 640.0), H = T + ch * ny + B + 30.0;
    double lo, hi;
    metric_range(s, &lo, &hi);
    hw_plot_svg_begin(out, W, H);
    title(out, s);
    for (int p = 0; p < s->npoints; p++) {
        const hw_sweep_point *q = &s->pt[p];
        int i = p % nx, j = p / nx;
        double x0 = L + cw * i, y0 = T + ch * (ny - 1 - j);
        char col[16];
        const int done = completed(q);
        if (done)
            walk_color(unit(metric(s, q), lo, hi), col, sizeof col);
        else
            cell_color(q->status ? (double)NAN : q->time / s->duration, 0, col, sizeof col);
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\" "
                     "stroke=\"#ffffff\"/>\n", x0, y0, cw, ch, col);
        if (done && isfinite(metric(s, q)) && cw >= 28.0)
            fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"10\" "
                         "fill=\"%s\">%.*f</text>\n", x0 + cw / 2.0, y0 + ch / 2.0 + 3.5,
                    unit(metric(s, q), lo, hi) > 0.6 ? "#ffffff" : "#000000", s->map_cot ? 3 : 2,
                    metric(s, q));
    }
    char lab[64];
    /* at most about 12 labels per axis */
    const int sx = (nx + 11) / 12, sy = (ny + 11) / 12;
    for (int i = 0; i < nx; i += sx) {
        snprintf(lab, sizeof lab, "%.4g", hw_sweep_axis_value(&s->axis[0], i));
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"10\">%s</text>\n",
                L + cw * (i + 0.5), T + ch * ny + 14.0, lab);
    }
    for (int j = 0; j < ny; j += sy) {
        snprintf(lab, sizeof lab, "%.4g", hw_sweep_axis_value(&s->axis[1], j));
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\" font-size=\"10\">%s</text>\n",
                L - 6.0, T + ch * (ny - 1 - j + 0.5) + 3.5, lab);
    }
    axis_titles(out, s, L, T, cw * nx, ch * ny);
    legend(out, s, H - 22.0, lo, hi);
    fputs("</svg>\n", out);
    return ferror(out) ? HW_ERR_IO : 0;
}

/* Random samples or more than two axes: one dot per walk at its values of the first two axes
 * (completed: a filled circle by speed or COT; a fall: a cross by the time walked). */
static int write_scatter(FILE *out, const hw_sweep *s)
{
    const double L = 110.0, T = 50.0, w = 500.0, h = 400.0, B = 60.0;
    const double W = 640.0, H = T + h + B + 30.0;
    double lo, hi;
    metric_range(s, &lo, &hi);
    double x0 = s->axis[0].from, x1 = s->axis[0].to, y0 = s->axis[1].from, y1 = s->axis[1].to;
    if (x0 > x1) {
        double t = x0;
        x0 = x1;
        x1 = t;
    }
    if (y0 > y1) {
        double t = y0;
        y0 = y1;
        y1 = t;
    }
    if (!(x1 > x0)) {
        x0 -= 0.5;
        x1 += 0.5;
    }
    if (!(y1 > y0)) {
        y0 -= 0.5;
        y1 += 0.5;
    }
    hw_plot_svg_begin(out, W, H);
    title(out, s);
    fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
                 "stroke=\"#888888\"/>\n", L, T, w, h);
    for (int p = 0; p < s->npoints; p++) {
        const hw_sweep_point *q = &s->pt[p];
        double px = L + w * (q->v[0] - x0) / (x1 - x0), py = T + h * (1.0 - (q->v[1] - y0) / (y1 - y0));
        char col[16];
        if (completed(q)) {
            walk_color(unit(metric(s, q), lo, hi), col, sizeof col);
            fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"%s\" stroke=\"#333333\" "
                         "stroke-width=\"0.5\"/>\n", px, py, col);
        } else {
            cell_color(q->status ? (double)NAN : q->time / s->duration, 0, col, sizeof col);
            fprintf(out, "<path d=\"M%.2f %.2fl8 8m0 -8l-8 8\" stroke=\"%s\" stroke-width=\"2.5\"/>\n",
                    px - 4.0, py - 4.0, col);
        }
    }
    for (int k = 0; k <= 4; k++) {
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"10\">%.4g</text>\n",
                L + w * k / 4.0, T + h + 14.0, x0 + (x1 - x0) * k / 4.0);
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\" font-size=\"10\">%.4g</text>\n",
                L - 6.0, T + h * (1.0 - k / 4.0) + 3.5, y0 + (y1 - y0) * k / 4.0);
    }
    axis_titles(out, s, L, T, w, h);
    legend(out, s, H - 22.0, lo, hi);
    fputs("</svg>\n", out);
    return ferror(out) ? HW_ERR_IO : 0;
}

int hw_sweep_write_svg(FILE *out, const hw_sweep *s, char *err, size_t n)
{
    int st = s->naxes == 1               ? write_line(out, s, err, n)
             : s->naxes == 2 && !s->samples ? write_heat(out, s)
                                            : write_scatter(out, s);
    if (st == HW_ERR_IO)
        hw_errorf(err, n, st, "sweep.svg: write error");
    return st;
}

int hw_sweep_write_files(const char *dir, const hw_sweep *s, char *err, size_t n)
{
    static const char *const names[2] = {"sweep.csv", "sweep.svg"};
    for (int k = 0; k < 2; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        FILE *f = fopen(path, "w");
        if (!f)
            return hw_errorf(err, n, HW_ERR_IO, "%s: cannot write", path);
        char msg[512] = "";
        int st = k == 0 ? hw_sweep_write_csv(f, s) : hw_sweep_write_svg(f, s, msg, sizeof msg);
        if (fclose(f) != 0 && st == 0)
            st = HW_ERR_IO;
        if (st)
            return hw_errorf(err, n, st, "%s: %s", path, msg[0] ? msg : "write error");
    }
    return 0;
}
