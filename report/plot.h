/* hillwalk — SVG charts, shared by every subcommand (ARCHITECTURE.md): line charts with mean ± SD
 * bands, horizontal interval bars and vertical event markers, scatter plots, state timelines,
 * multi-panel figures.  The rest of the output layer: report/anim.h (animated and static stick
 * figures), report/opensim.h (OpenSim files), report/report.h (report.html), report/json.h.
 *
 * Ownership: every struct here is caller storage and only points at caller-owned arrays and strings,
 * which must stay alive until the write call returns; nothing is allocated and there is no global
 * state.  Fixed capacities (HW_PLOT_MAX_*) bound the structs; the add functions return HW_ERR_LIMIT
 * when full.
 *
 * Output is deterministic: the same input gives a byte-identical file (every number is printed with
 * a fixed precision: coordinates "%.2f" px, tick labels with the digits the tick step needs).  A
 * non-finite x or y breaks a line (and a band) instead of being written; a series with no finite
 * point at all is an error (HW_ERR_NONFINITE).  All text is escaped for XML. */
#ifndef HW_REPORT_PLOT_H
#define HW_REPORT_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "core/hw.h"

#define HW_PLOT_MAX_SERIES 16
#define HW_PLOT_MAX_BARS 64
#define HW_PLOT_MAX_MARKERS 64
#define HW_PLOT_MAX_PANELS 16
#define HW_PLOT_MAX_ROWS 16   /* timeline rows and bar rows */
#define HW_PLOT_MAX_STATES 16 /* timeline states (colours) */
#define HW_PLOT_MAX_TICKS 64

/* How a series is drawn: a line, markers (scatter), or both. */
typedef enum hw_plot_style { HW_PLOT_LINE = 1, HW_PLOT_MARKS = 2, HW_PLOT_LINE_MARKS = 3 } hw_plot_style;

/* Where the legend goes: inside the plot area (top right), to the right of it, in one row under the
 * x-axis label, or nowhere. */
typedef enum hw_plot_legend {
    HW_PLOT_LEGEND_INSIDE = 0,
    HW_PLOT_LEGEND_RIGHT,
    HW_PLOT_LEGEND_NONE,
    HW_PLOT_LEGEND_BELOW
} hw_plot_legend;

/* One series: n points (x[i], y[i]); sd (may be NULL) draws the band y ± sd as a filled polygon
 * behind the line (the mean ± SD of gait-cycle curves).  label NULL or "" = no legend entry;
 * color NULL = the palette colour of the series index; width 0 = 1.5 px; dash NULL = solid. */
typedef struct hw_plot_series {
    const char *label;
    const double *x, *y, *sd; /* (n) each */
    int n;
    const char *color;
    double width;
    const char *dash;         /* SVG stroke-dasharray, e.g. "6,3" */
    hw_plot_style style;
    double mark_radius;       /* px, 0 = 3; markers are open circles */
    double band_opacity;      /* 0 = 0.2 */
} hw_plot_series;

/* A horizontal interval [x0, x1] in a strip under the plot area (row 0 at the top; e.g. EMG-on
 * intervals under a unit's power curve, thesis Fig. 2-9).  row_label names the strip row
 * (the label of the first bar of a row is used). */
typedef struct hw_plot_bar {
    double x0, x1;
    int row;
    const char *row_label;
    const char *color;        /* NULL = grey */
} hw_plot_bar;

/* A vertical event marker at x (e.g. toe-off), dashed, with an optional label at the top. */
typedef struct hw_plot_marker {
    double x;
    const char *label;
    const char *color;        /* NULL = grey */
} hw_plot_marker;

/* One interval of a state timeline: row `row` is in state `state` over [x0, x1]. */
typedef struct hw_plot_interval {
    double x0, x1;
    int row, state;
} hw_plot_interval;

/* A state timeline (thesis Fig. 3-8): one row per state machine (and leg), coloured intervals.
 * Intervals are caller-owned (niv). */
typedef struct hw_plot_timeline {
    int nrows;
    const char *row_label[HW_PLOT_MAX_ROWS];
    int nstates;
    const char *state_label[HW_PLOT_MAX_STATES];
    const char *state_color[HW_PLOT_MAX_STATES]; /* NULL = palette */
    const hw_plot_interval *iv;
    int niv;
} hw_plot_timeline;

/* One chart (a panel).  xlim/ylim NaN = automatic (data range widened to nice ticks); finite =
 * fixed, data outside are clipped.  timeline != NULL makes it a timeline chart (rows instead of a
 * y axis; series are ignored). */
typedef struct hw_plot_chart {
    const char *title, *xlabel, *ylabel; /* labels carry their units, e.g. "Knee angle (deg)" */
    double xlim[2], ylim[2];
    int nseries;
    hw_plot_series series[HW_PLOT_MAX_SERIES];
    int nbars;
    hw_plot_bar bars[HW_PLOT_MAX_BARS];
    int nmarkers;
    hw_plot_marker markers[HW_PLOT_MAX_MARKERS];
    hw_plot_legend legend;
    int zero_line;            /* 1: draw y = 0 when it is inside the range */
    int grid;                 /* 1 (default): light horizontal grid lines at the y ticks */
    const hw_plot_timeline *timeline;
} hw_plot_chart;

/* A figure: rows × cols panels of panel_w × panel_h px each (0 = 460 × 300), filled row by row,
 * with an optional title across the top.  panel[i] may be NULL (an empty cell). */
typedef struct hw_plot_figure {
    const char *title;
    int rows, cols;
    const hw_plot_chart *panel[HW_PLOT_MAX_PANELS];
    double panel_w, panel_h;
} hw_plot_figure;

/* Empty chart with the given labels (may be NULL), automatic limits, inside legend, grid on. */
void hw_plot_chart_init(hw_plot_chart *c, const char *title, const char *xlabel, const char *ylabel);
/* Add a line series; returns a pointer to it (to set colour, dash, sd, style) or NULL when the
 * chart is full.  x, y: (n), caller-owned. */
hw_plot_series *hw_plot_add_series(hw_plot_chart *c, const char *label, int n, const double *x,
                                   const double *y);
/* Add a horizontal bar / a vertical marker; 0 or HW_ERR_LIMIT. */
int hw_plot_add_bar(hw_plot_chart *c, int row, const char *row_label, double x0, double x1, const char *color);
int hw_plot_add_marker(hw_plot_chart *c, double x, const char *label, const char *color);

/* Empty figure of rows × cols panels. */
void hw_plot_figure_init(hw_plot_figure *f, const char *title, int rows, int cols);

/* Write a figure as one SVG document to an open stream / to a file.  Returns 0, HW_ERR_INVALID
 * (bad layout, NULL arrays, n < 0, non-finite limits or an empty range), HW_ERR_NONFINITE (a series
 * with no finite point), HW_ERR_IO; err gets "chart 'title': series 'label': what is wrong". */
int hw_plot_figure_fwrite(FILE *out, const hw_plot_figure *f, char *err, size_t n);
int hw_plot_figure_write(const char *path, const hw_plot_figure *f, char *err, size_t n);
/* A single chart of w × h px (0 = 640 × 400) as its own SVG file. */
int hw_plot_chart_write(const char *path, const hw_plot_chart *c, double w, double h, char *err, size_t n);

/* Nice ticks over [lo, hi] by the 1-2-5 rule: step = the number of {1, 2, 5}·10^k nearest to
 * (hi − lo)/target (mantissa thresholds 1.5, 3, 7: Heckbert, Graphics Gems 1990), first =
 * ceil(lo/step)·step; ticks first, first + step, ... ≤ hi (at most HW_PLOT_MAX_TICKS).  Returns the
 * number of ticks (0 if lo, hi are not finite or hi <= lo). */
int hw_plot_nice_ticks(double lo, double hi, int target, double *first, double *step);
/* Widen [*lo, *hi] outward to multiples of the nice step for `target` ticks (a flat range
 * [v, v] becomes [v − 1, v + 1] or ±10 %).  Returns 0 or HW_ERR_INVALID for non-finite input. */
int hw_plot_nice_range(double *lo, double *hi, int target);
/* Tick label of v for a tick step (fixed decimals the step needs, exponent form for very small or
 * large values, "-0" written as "0") into buf. */
void hw_plot_format_tick(double v, double step, char *buf, size_t n);

/* Write s to out with & < > " ' escaped (NULL writes nothing). */
void hw_plot_xml_escape(FILE *out, const char *s);
/* The i-th palette colour ("#rrggbb", 10 colours, cycling). */
const char *hw_plot_palette(int i);
/* Open an SVG document of W x H px on out: the <svg> element (sans-serif, 12 px) and a white
 * background; the caller writes the content and "</svg>\n".  Shared by the charts and animations. */
void hw_plot_svg_begin(FILE *out, double W, double H);

#endif
