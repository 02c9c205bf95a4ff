/* hillwalk — animated stick-figure SVG (see report/anim.h, hw_anim_write).  Every moving line carries
 * four SMIL <animate> elements (x1, y1, x2, y2) with one value per frame; the animation loops over the
 * run's duration.  Frames evenly spaced in time need no keyTimes (the common case: the caller
 * resamples); otherwise keyTimes are written. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/anim.h"
#include "report/plot.h"

typedef struct view {
    double W, H, s, gy; /* px size, px per m, ground line y in px */
    double x_fixed;     /* world x at the centre when not following */
    const hw_anim_input *in;
    int keytimes;
    double dur;
} view;

static double cx(const view *v, int r, double x)
{
    double c = v->in->follow_x ? v->in->follow_x[r] : v->x_fixed;
    double p = v->W / 2 + (x - c) * v->s;
    return p > 1e5 ? 1e5 : p < -1e5 ? -1e5 : p;
}

static double cy(const view *v, double y)
{
    double p = v->gy - y * v->s;
    return p > 1e5 ? 1e5 : p < -1e5 ? -1e5 : p;
}

static void anim_head(FILE *f, const view *v, const char *attr)
{
    fprintf(f, "<animate attributeName=\"%s\" dur=\"%.3fs\" repeatCount=\"indefinite\"", attr, v->dur);
    if (v->keytimes) {
        const double *t = v->in->t;
        int nf = v->in->nframes;
        fputs(" keyTimes=\"", f);
        for (int r = 0; r < nf; r++) {
            double k = r == nf - 1 ? 1.0 : (t[r] - t[0]) / (t[nf - 1] - t[0]);
            fprintf(f, "%.6f%s", k, r + 1 < nf ? ";" : "");
        }
        fputc('"', f);
    }
    fputs(" values=\"", f);
}

/* One animated attribute: which = 0 x1, 1 y1, 2 x2, 3 y2 of line `i` in a per-frame block of `per`
 * values (stride `stride`, offset `off`). */
static void anim_coord(FILE *f, const view *v, const double *base, int stride, int which, int arrow,
                       double scale)
{
    static const char *const attr[4] = {"x1", "y1", "x2", "y2"};
    anim_head(f, v, attr[which]);
    for (int r = 0; r < v->in->nframes; r++) {
        const double *p = base + (size_t)r * (size_t)stride;
        double val;
        if (!arrow) {
            val = (which & 1) ? cy(v, p[which]) : cx(v, r, p[which]);
        } else { /* force: p = (x, y, fx, fy) → tail at the point, head at point + scale·f */
            double x = p[0] + (which >= 2 ? scale * p[2] : 0), y = p[1] + (which >= 2 ? scale * p[3] : 0);
            val = (which & 1) ? cy(v, y) : cx(v, r, x);
        }
        fprintf(f, "%.1f%s", val, r + 1 < v->in->nframes ? ";" : "");
    }
    fputs("\"/>\n", f);
}

int hw_anim_write(const char *path, const hw_anim_input *in, char *err, size_t n)
{
    if (!path || !in) return hw_errorf(err, n, HW_ERR_INVALID, "anim: NULL path or input");
    if (in->nframes < 2 || !in->t || in->nseg < 1 || !in->seg)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need >= 2 frames with times and >= 1 segment (got %d frames, "
                         "%d segments)", path, in->nframes, in->nseg);
    if (in->nforce < 0 || (in->nforce > 0 && !in->force))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: %d forces but no force array", path, in->nforce);
    int nf = in->nframes;
    for (int r = 0; r < nf; r++) {
        if (!isfinite(in->t[r]) || (r > 0 && !(in->t[r] > in->t[r - 1])))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: frame %d: time %g not finite or not increasing", path, r,
                             in->t[r]);
        for (int k = 0; k < 4 * in->nseg; k++)
            if (!isfinite(in->seg[(size_t)r * (size_t)(4 * in->nseg) + (size_t)k]))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: frame %d: segment %d has a non-finite end", path, r,
                                 k / 4);
        for (int k = 0; k < 4 * in->nforce; k++)
            if (!isfinite(in->force[(size_t)r * (size_t)(4 * in->nforce) + (size_t)k]))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: frame %d: force %d is not finite", path, r, k / 4);
        if (in->follow_x && !isfinite(in->follow_x[r]))
            return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: frame %d: follow x is not finite", path, r);
    }
    view v = {in->width > 0 ? in->width : 640, in->height > 0 ? in->height : 400,
              in->px_per_m > 0 ? in->px_per_m : 200, 0, 0, in, 0, in->t[nf - 1] - in->t[0]};
    v.gy = v.H - 50;
    /* evenly spaced frames need no keyTimes (relative spacing error below 1e-6) */
    double dt = v.dur / (nf - 1);
    for (int r = 1; r < nf && !v.keytimes; r++)
        if (fabs(in->t[r] - in->t[0] - r * dt) > 1e-6 * v.dur) v.keytimes = 1;
    if (!in->follow_x) {
        double lo = INFINITY, hi = -INFINITY;
        for (int r = 0; r < nf; r++)
            for (int k = 0; k < in->nseg; k++) {
                const double *p = in->seg + ((size_t)r * (size_t)in->nseg + (size_t)k) * 4;
                lo = fmin(lo, fmin(p[0], p[2]));
                hi = fmax(hi, fmax(p[0], p[2]));
            }
        v.x_fixed = (lo + hi) / 2;
    }
    double fs = in->force_scale > 0 ? in->force_scale : 1.0 / 1500;

    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    hw_plot_svg_begin(f, v.W, v.H);
    fputs("<defs><marker id=\"head\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"6\" markerHeight=\"6\" "
          "orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#2ca02c\"/></marker></defs>\n", f);
    if (in->title) {
        fputs("<text x=\"12\" y=\"20\" font-size=\"14\">", f);
        hw_plot_xml_escape(f, in->title);
        fputs("</text>\n", f);
    }
    fprintf(f, "<text x=\"12\" y=\"%.0f\" fill=\"#555\">%.2f s of motion, looping; ticks every 0.5 m</text>\n",
            v.H - 12, v.dur);
    /* ground: a fixed line and tick marks that slide with the view */
    fprintf(f, "<line x1=\"0\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#555\" stroke-width=\"2\"/>\n", v.gy, v.W, v.gy);
    {
        double c0 = in->follow_x ? in->follow_x[0] : v.x_fixed, lo = c0, hi = c0;
        if (in->follow_x)
            for (int r = 0; r < nf; r++) lo = fmin(lo, in->follow_x[r]), hi = fmax(hi, in->follow_x[r]);
        lo -= v.W / 2 / v.s + 0.5;
        hi += v.W / 2 / v.s + 0.5;
        if (hi - lo > 2000) hi = lo + 2000; /* bounded file size for runaway inputs */
        fputs("<g stroke=\"#999\">\n", f);
        if (in->follow_x) {
            fprintf(f, "<animateTransform attributeName=\"transform\" type=\"translate\" dur=\"%.3fs\" "
                       "repeatCount=\"indefinite\"", v.dur);
            if (v.keytimes) {
                fputs(" keyTimes=\"", f);
                for (int r = 0; r < nf; r++)
                    fprintf(f, "%.6f%s", r == nf - 1 ? 1.0 : (in->t[r] - in->t[0]) / v.dur, r + 1 < nf ? ";" : "");
                fputc('"', f);
            }
            fputs(" values=\"", f);
            for (int r = 0; r < nf; r++)
                fprintf(f, "%.1f 0%s", -(in->follow_x[r] - c0) * v.s, r + 1 < nf ? ";" : "");
            fputs("\"/>\n", f);
        }
        for (double x = ceil(lo * 2) / 2; x <= hi; x += 0.5) {
            double p = v.W / 2 + (x - c0) * v.s;
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", p, v.gy, p - 8, v.gy + 10);
        }
        fputs("</g>\n", f);
    }
    /* segments */
    for (int k = 0; k < in->nseg; k++) {
        const double *p0 = in->seg + (size_t)k * 4;
        const char *col = in->seg_color && in->seg_color[k] ? in->seg_color[k] : "black";
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"", cx(&v, 0, p0[0]), cy(&v, p0[1]),
                cx(&v, 0, p0[2]), cy(&v, p0[3]));
        hw_plot_xml_escape(f, col);
        fputs("\" stroke-width=\"4\" stroke-linecap=\"round\">\n", f);
        for (int w = 0; w < 4; w++) anim_coord(f, &v, p0, 4 * in->nseg, w, 0, 0);
        fputs("</line>\n", f);
    }
    /* force arrows */
    for (int k = 0; k < in->nforce; k++) {
        const double *p0 = in->force + (size_t)k * 4;
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#2ca02c\" stroke-width=\"2\" "
                   "marker-end=\"url(#head)\">\n", cx(&v, 0, p0[0]), cy(&v, p0[1]), cx(&v, 0, p0[0] + fs * p0[2]),
                cy(&v, p0[1] + fs * p0[3]));
        for (int w = 0; w < 4; w++) anim_coord(f, &v, p0, 4 * in->nforce, w, 1, fs);
        fprintf(f, "<animate attributeName=\"visibility\" calcMode=\"discrete\" dur=\"%.3fs\" repeatCount=\"indefinite\"",
                v.dur);
        if (v.keytimes) {
            fputs(" keyTimes=\"", f);
            for (int r = 0; r < nf; r++)
                fprintf(f, "%.6f%s", r == 0 ? 0.0 : (in->t[r] - in->t[0]) / v.dur, r + 1 < nf ? ";" : "");
            fputc('"', f);
        }
        fputs(" values=\"", f);
        for (int r = 0; r < nf; r++) {
            const double *p = p0 + (size_t)r * (size_t)(4 * in->nforce);
            fprintf(f, "%s%s", hypot(p[2], p[3]) >= 1 ? "visible" : "hidden", r + 1 < nf ? ";" : "");
        }
        fputs("\"/>\n</line>\n", f);
    }
    fputs("</svg>\n", f);
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}

/* ---- static frames (hw_anim_write_frames) ---------------------------------------------------------- */

static int seg_finite(const double *p) { return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]) && isfinite(p[3]); }

int hw_anim_write_frames(const char *path, const hw_frames_input *in, char *err, size_t n)
{
    if (!path || !in) return hw_errorf(err, n, HW_ERR_INVALID, "frames: NULL path or input");
    if (in->nframes < 1 || in->nseg < 1 || !in->seg)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need >= 1 frame and >= 1 segment (got %d frames, %d segments)",
                         path, in->nframes, in->nseg);
    double W = in->width > 0 ? in->width : 900, H = in->height > 0 ? in->height : 330;
    int ncap = 0; /* caption lines ('\n' breaks a line) */
    if (in->caption) {
        ncap = 1;
        for (const char *c = in->caption; *c; c++) ncap += *c == '\n';
    }
    double cw = W / in->nframes, top = in->title ? 40 : 14, bot = H - 34 - 14.0 * ncap;
    /* extent of the drawing relative to each frame's origin */
    double xl = INFINITY, xr = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (int r = 0; r < in->nframes; r++) {
        double ox = in->origin_x ? in->origin_x[r] : 0;
        if (!isfinite(ox)) return hw_errorf(err, n, HW_ERR_INVALID, "%s: frame %d: origin x not finite", path, r);
        for (int k = 0; k < in->nseg; k++) {
            const double *p = in->seg + ((size_t)r * (size_t)in->nseg + (size_t)k) * 4;
            if (!seg_finite(p)) continue;
            xl = fmin(xl, fmin(p[0], p[2]) - ox), xr = fmax(xr, fmax(p[0], p[2]) - ox);
            yl = fmin(yl, fmin(p[1], p[3])), yh = fmax(yh, fmax(p[1], p[3]));
        }
    }
    if (!(xr >= xl) || !(yh >= yl)) return hw_errorf(err, n, HW_ERR_INVALID, "%s: no finite segment", path);
    if (in->ground) yl = fmin(yl, 0), yh = fmax(yh, 0);
    double s = in->px_per_m;
    if (!(s > 0)) {
        double ext = 2 * fmax(fabs(xl), fabs(xr));
        s = fmin(ext > 0 ? 0.9 * cw / ext : 1e9, yh > yl ? (bot - top) / (yh - yl) : 1e9);
        if (!(s < 1e9)) s = 200;
    }
    if (!isfinite(s)) return hw_errorf(err, n, HW_ERR_INVALID, "%s: non-finite scale", path);
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    hw_plot_svg_begin(f, W, H);
    if (in->title) {
        fprintf(f, "<text x=\"%.1f\" y=\"22\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">", W / 2);
        hw_plot_xml_escape(f, in->title);
        fputs("</text>\n", f);
    }
#define FX(r, x) fmax(-1e5, fmin(1e5, cw * ((r) + 0.5) + ((x) - (in->origin_x ? in->origin_x[r] : 0)) * s))
#define FY(y) fmax(-1e5, fmin(1e5, top + (yh - (y)) * s))
    if (in->ground)
        fprintf(f, "<line x1=\"0\" y1=\"%.2f\" x2=\"%.0f\" y2=\"%.2f\" stroke=\"#999\"/>\n", FY(0.0), W, FY(0.0));
    for (int r = 0; r < in->nframes; r++) {
        for (int k = 0; k < in->nseg; k++) {
            size_t i = (size_t)r * (size_t)in->nseg + (size_t)k;
            const double *p = in->seg + i * 4;
            if (!seg_finite(p)) continue;
            const char *col = in->color && in->color[i] ? in->color[i] : "black";
            fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"", FX(r, p[0]), FY(p[1]),
                    FX(r, p[2]), FY(p[3]));
            hw_plot_xml_escape(f, col);
            fprintf(f, "\" stroke-width=\"%.2f\" stroke-linecap=\"round\"/>\n",
                    in->seg_width && in->seg_width[k] > 0 ? in->seg_width[k] : 4.0);
        }
        if (in->label && in->label[r]) {
            /* right under the lowest point of the drawing */
            fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">", cw * (r + 0.5),
                    fmin(bot + 22, top + (yh - yl) * s + 22));
            hw_plot_xml_escape(f, in->label[r]);
            fputs("</text>\n", f);
        }
    }
#undef FX
#undef FY
    if (in->caption) {
        const char *c = in->caption;
        for (int l = 0; l < ncap; l++) {
            const char *e = strchr(c, '\n');
            size_t len = e ? (size_t)(e - c) : strlen(c);
            char line[512];
            if (len >= sizeof line) len = sizeof line - 1;
            memcpy(line, c, len);
            line[len] = '\0';
            fprintf(f, "<text x=\"12\" y=\"%.2f\" font-size=\"11\" fill=\"#444\">", H - 12 - 14.0 * (ncap - 1 - l));
            hw_plot_xml_escape(f, line);
            fputs("</text>\n", f);
            c = e ? e + 1 : c + len;
        }
    }
    fputs("</svg>\n", f);
    int bad = ferror(f);
    if (fclose(f) || bad) {
        remove(path);
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    }
    return 0;
}
