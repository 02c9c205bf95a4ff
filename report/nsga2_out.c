/* hillwalk — figures of an NSGA-II run folder (see report/nsga2_out.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/nsga2_out.h"
#include "report/plot.h"

#define MAX_PAIRS 3

int hw_nsga2_front_figure(const char *path, const char *problem, int m, int k, const double *front, int nref,
                          const double *ref, char *err, size_t n)
{
    if (!path || m < 2 || k < 0 || (k > 0 && !front) || (nref > 0 && !ref))
        return hw_errorf(err, n, HW_ERR_INVALID, "front figure: need 2 or more objectives (got %d) and the points", m);
    int np = m == 2 ? 1 : MAX_PAIRS;
    static const int pa[MAX_PAIRS][2] = {{0, 1}, {0, 2}, {1, 2}};
    size_t need = (size_t)2 * ((size_t)k + (size_t)nref) * (size_t)np;
    double *buf = malloc(sizeof(double) * (need ? need : 1));
    if (!buf) return hw_errorf(err, n, HW_ERR_NOMEM, "front figure: out of memory");
    hw_plot_chart c[MAX_PAIRS];
    char xl[MAX_PAIRS][16], yl[MAX_PAIRS][16];
    double *b = buf;
    int nonempty = 0;
    for (int q = 0; q < np; q++) {
        int a = pa[q][0], d = pa[q][1];
        snprintf(xl[q], sizeof xl[q], "f%d", a + 1);
        snprintf(yl[q], sizeof yl[q], "f%d", d + 1);
        hw_plot_chart_init(&c[q], np > 1 ? "" : NULL, xl[q], yl[q]);
        c[q].legend = q == 0 ? HW_PLOT_LEGEND_INSIDE : HW_PLOT_LEGEND_NONE;
        if (nref > 0) {
            double *x = b, *y = b + nref;
            b += 2 * (size_t)nref;
            for (int i = 0; i < nref; i++) x[i] = ref[(size_t)i * (size_t)m + (size_t)a], y[i] = ref[(size_t)i * (size_t)m + (size_t)d];
            hw_plot_series *s = hw_plot_add_series(&c[q], "reference front", nref, x, y);
            s->style = HW_PLOT_MARKS;
            s->mark_radius = 1.2;
            s->color = "#999999";
        }
        if (k > 0) {
            double *x = b, *y = b + k;
            b += 2 * (size_t)k;
            for (int i = 0; i < k; i++) x[i] = front[(size_t)i * (size_t)m + (size_t)a], y[i] = front[(size_t)i * (size_t)m + (size_t)d];
            hw_plot_series *s = hw_plot_add_series(&c[q], "this run's first front", k, x, y);
            s->style = HW_PLOT_MARKS;
            s->color = "#d62728";
        }
        nonempty |= k > 0 || nref > 0;
    }
    int st;
    char title[160];
    snprintf(title, sizeof title, "%s: first front (%d points)%s", problem ? problem : "NSGA-II", k,
             nref > 0 ? " and reference front" : ", no reference front");
    if (!nonempty) st = hw_errorf(err, n, HW_ERR_INVALID, "%s: the run has no feasible front to draw", path);
    else if (np == 1) {
        c[0].title = title;
        st = hw_plot_chart_write(path, &c[0], 640, 480, err, n);
    } else {
        hw_plot_figure f;
        hw_plot_figure_init(&f, title, 1, np);
        f.panel_w = 380;
        f.panel_h = 340;
        for (int q = 0; q < np; q++) f.panel[q] = &c[q];
        st = hw_plot_figure_write(path, &f, err, n);
    }
    free(buf);
    return st;
}

/* Column index of name in a CSV header line, or -1. */
static int csv_col(const char *hdr, const char *name)
{
    int c = 0;
    size_t L = strlen(name);
    for (const char *p = hdr; p; c++) {
        const char *e = strpbrk(p, ",\n\r");
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == L && strncmp(p, name, L) == 0) return c;
        p = e && *e == ',' ? e + 1 : NULL;
    }
    return -1;
}

int hw_nsga2_hv_figure(const char *dir, const char *problem, char *err, size_t n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "r");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "%s: cannot read the run's log", path);
    char line[8192];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return hw_errorf(err, n, HW_ERR_PARSE, "%s:1: empty, expected the header generation,...,hv,igd", path);
    }
    int cg = csv_col(line, "generation"), ch = csv_col(line, "hv"), ci = csv_col(line, "igd");
    if (cg < 0 || ch < 0) {
        fclose(f);
        return hw_errorf(err, n, HW_ERR_PARSE, "%s:1: no 'generation' or 'hv' column", path);
    }
    int cap = 256, nr = 0, lineno = 1, st = 0;
    double *g = malloc(sizeof(double) * 3 * (size_t)cap);
    while (g && fgets(line, sizeof line, f)) {
        lineno++;
        if (nr == cap) { /* three numbers per row */
            double *t = realloc(g, sizeof(double) * 3 * 2 * (size_t)cap);
            if (!t) {
                st = hw_errorf(err, n, HW_ERR_NOMEM, "hypervolume figure: out of memory");
                break;
            }
            g = t;
            cap *= 2;
        }
        double v[3] = {NAN, NAN, NAN};
        int c = 0;
        for (char *p = line; p; c++) {
            char *e = strchr(p, ',');
            if (c == cg || c == ch || c == ci) {
                char *end;
                double x = strtod(p, &end);
                if (end == p) x = NAN;
                v[c == cg ? 0 : c == ch ? 1 : 2] = x;
            }
            p = e ? e + 1 : NULL;
        }
        if (!isfinite(v[0])) {
            st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: no generation number", path, lineno);
            break;
        }
        memcpy(g + 3 * (size_t)nr, v, sizeof v);
        nr++;
    }
    fclose(f);
    if (!g) return hw_errorf(err, n, HW_ERR_NOMEM, "hypervolume figure: out of memory");
    if (!st && nr == 0) st = hw_errorf(err, n, HW_ERR_PARSE, "%s: no generation logged", path);
    if (st) {
        free(g);
        return st;
    }
    double *x = malloc(sizeof(double) * 3 * (size_t)nr);
    if (!x) {
        free(g);
        return hw_errorf(err, n, HW_ERR_NOMEM, "hypervolume figure: out of memory");
    }
    double *hv = x + nr, *igd = hv + nr;
    /* each curve over the generations that have its value (hillwalk nsga2 --indicators-every leaves
     * the others empty): x and hv compacted in place, xi and igd likewise */
    double *xi = malloc(sizeof(double) * (size_t)nr);
    if (!xi) {
        free(g);
        free(x);
        return hw_errorf(err, n, HW_ERR_NOMEM, "hypervolume figure: out of memory");
    }
    int nh = 0, ni = 0;
    for (int r = 0; r < nr; r++) {
        double gv = g[3 * r], h = g[3 * r + 1], d = g[3 * r + 2];
        if (isfinite(h))
            x[nh] = gv, hv[nh++] = h;
        if (isfinite(d) && d < HUGE_VAL)
            xi[ni] = gv, igd[ni++] = d;
    }
    int have_hv = nh > 1, have_igd = ni > 1; /* a curve needs two values */
    free(g);
    hw_plot_chart c[2];
    hw_plot_chart_init(&c[0], "Hypervolume of the first front", "Generation", "Hypervolume");
    hw_plot_chart_init(&c[1], "IGD to the reference front", "Generation", "IGD");
    c[0].legend = c[1].legend = HW_PLOT_LEGEND_NONE;
    int np = 0;
    const hw_plot_chart *panel[2];
    if (have_hv) {
        hw_plot_add_series(&c[0], "hypervolume", nh, x, hv)->color = "#1f77b4";
        panel[np++] = &c[0];
    }
    if (have_igd) {
        hw_plot_add_series(&c[1], "IGD", ni, xi, igd)->color = "#d62728";
        panel[np++] = &c[1];
    }
    char title[160];
    snprintf(title, sizeof title, "%s: progress by generation", problem ? problem : "NSGA-II");
    snprintf(path, sizeof path, "%s/hypervolume.svg", dir);
    if (np == 0) {
        /* nothing to draw (each indicator at one generation at most): no figure, nor an earlier one */
        if (remove(path) != 0 && errno != ENOENT)
            st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot remove: %s", path, strerror(errno));
    } else {
        hw_plot_figure fig;
        hw_plot_figure_init(&fig, title, 1, np);
        fig.panel_w = 460;
        fig.panel_h = 320;
        for (int q = 0; q < np; q++) fig.panel[q] = panel[q];
        st = hw_plot_figure_write(path, &fig, err, n);
    }
    free(x);
    free(xi);
    return st;
}
