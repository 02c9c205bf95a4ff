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
    fputs("outcome,status,time_s,distance_m,speed_m_s,steps,strides,cot\n", out);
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

/* Colour of a cell: green for a completed walk; otherwise by the fraction u of the duration walked
 * before the fall, red (at once) to yellow (nearly all of it); grey for no walk (u not finite). */
static void cell_color(double u, int completed, char *buf, size_t n)
{
    if (completed) {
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

/* 2-D: one cell per walk, axis 0 across, axis 1 up; colour = time walked / duration; completed
 * walks show their speed. */
static int write_heat(FILE *out, const hw_sweep *s)
{
    const int nx = s->axis[0].steps, ny = s->axis[1].steps;
    const double L = 110.0, R = 30.0, T = 50.0, B = 60.0;
    double cw = 560.0 / nx, ch = 400.0 / ny;
    if (cw > 70.0)
        cw = 70.0;
    if (ch > 40.0)
        ch = 40.0;
    const double W = fmax(L + cw * nx + R, 600.0), H = T + ch * ny + B + 30.0;
    hw_plot_svg_begin(out, W, H);
    fprintf(out, "<text x=\"10\" y=\"20\" font-size=\"13\">Robustness map: completed walks green with "
                 "their speed (m/s); falls red (at once) to yellow (near %.4g s)</text>\n",
            s->duration);
    for (int p = 0; p < s->npoints; p++) {
        const hw_sweep_point *q = &s->pt[p];
        int i = p % nx, j = p / nx;
        double x0 = L + cw * i, y0 = T + ch * (ny - 1 - j);
        char col[16];
        int done = q->status == 0 && q->outcome == HW_WALKER_COMPLETED;
        cell_color(q->status ? (double)NAN : q->time / s->duration, done, col, sizeof col);
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\" "
                     "stroke=\"#ffffff\"/>\n", x0, y0, cw, ch, col);
        if (done && isfinite(q->speed) && cw >= 28.0)
            fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"10\">"
                         "%.2f</text>\n", x0 + cw / 2.0, y0 + ch / 2.0 + 3.5, q->speed);
    }
    char lab[64];
    for (int i = 0; i < nx; i++) {
        double v = hw_sweep_axis_value(&s->axis[0], i);
        snprintf(lab, sizeof lab, "%.4g", v);
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"10\">%s</text>\n",
                L + cw * (i + 0.5), T + ch * ny + 14.0, lab);
    }
    for (int j = 0; j < ny; j++) {
        double v = hw_sweep_axis_value(&s->axis[1], j);
        snprintf(lab, sizeof lab, "%.4g", v);
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\" font-size=\"10\">%s</text>\n",
                L - 6.0, T + ch * (ny - 1 - j + 0.5) + 3.5, lab);
    }
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">", L + cw * nx / 2.0,
            T + ch * ny + 34.0);
    hw_plot_xml_escape(out, s->axis[0].name);
    fprintf(out, "</text>\n<text x=\"14\" y=\"%.2f\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
                 "%.2f)\">", T + ch * ny / 2.0, T + ch * ny / 2.0);
    hw_plot_xml_escape(out, s->axis[1].name);
    fputs("</text>\n", out);
    /* legend: fell at once .. fell near the end, completed */
    for (int k = 0; k <= 10; k++) {
        char col[16];
        cell_color(k / 10.0, 0, col, sizeof col);
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"16\" height=\"10\" fill=\"%s\"/>\n",
                10.0 + 16.0 * k, H - 22.0, col);
    }
    fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"16\" height=\"10\" fill=\"#1a9850\"/>\n",
            10.0 + 16.0 * 11 + 4.0, H - 22.0);
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\">fell after 0 .. %.4g s; completed "
                 "(grey: could not run)</text>\n</svg>\n", 10.0 + 16.0 * 12 + 10.0, H - 13.0,
            s->duration);
    return ferror(out) ? HW_ERR_IO : 0;
}

int hw_sweep_write_svg(FILE *out, const hw_sweep *s, char *err, size_t n)
{
    int st = s->naxes == 1 ? write_line(out, s, err, n) : write_heat(out, s);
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
