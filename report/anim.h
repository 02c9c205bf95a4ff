/* hillwalk — stick figures as SVG: an animated one (SMIL, plays in a browser) and static frames side
 * by side.  Caller storage, errors and determinism as report/plot.h. */
#ifndef HW_REPORT_ANIM_H
#define HW_REPORT_ANIM_H

#include <stddef.h>

#include "core/hw.h"

/* A segment drawn between two world points given per frame. */
typedef struct hw_anim_input {
    int nframes;
    const double *t;          /* (nframes) s, increasing */
    int nseg;
    const double *seg;        /* (nframes × nseg × 4): x1, y1, x2, y2 in m, world frame */
    const char *const *seg_color; /* (nseg) or NULL (black) */
    int nforce;
    const double *force;      /* (nframes × nforce × 4) or NULL: x, y of the point of action (m),
                                 fx, fy (N); drawn as an arrow of length force_scale·|f| */
    double force_scale;       /* m/N (0 = 1/1500: body weight ≈ 0.5 m) */
    const double *follow_x;   /* (nframes) or NULL: the view follows this x (e.g. the hip) */
    const char *title;
    double width, height;     /* px (0 = 640 × 400) */
    double px_per_m;          /* 0 = 200 */
} hw_anim_input;

/* Write an SVG whose lines move by SMIL <animate> (values per frame, linear in time, looping):
 * the segments, a ground line y = 0 with tick marks every 0.5 m (moving when following), and the
 * optional force arrows (hidden while |f| < 1 N).  Plays in a browser.  Errors as hw_plot. */
int hw_anim_write(const char *path, const hw_anim_input *in, char *err, size_t n);

/* Static frames side by side (a walking sequence, thesis Fig. 2-8): frame r is drawn in its own cell
 * of width width/nframes, world x origin_x[r] at the cell centre, y up.  A segment with a non-finite
 * end is not drawn in that frame (e.g. a unit that is not engaged).  Caller-owned arrays. */
typedef struct hw_frames_input {
    int nframes;
    int nseg;
    const double *seg;            /* (nframes × nseg × 4): x1, y1, x2, y2 in m */
    const char *const *color;     /* (nframes × nseg) or NULL; a NULL entry = black */
    const double *seg_width;      /* (nseg) px or NULL (4 px) */
    const double *origin_x;       /* (nframes) m or NULL (0) */
    const char *const *label;     /* (nframes) or NULL: caption under each frame */
    const char *title;            /* top line (may be NULL) */
    const char *caption;          /* small text at the bottom, '\n' breaks lines (may be NULL) */
    double width, height;         /* px (0 = 900 × 330) */
    double px_per_m;              /* 0 = the largest scale that fits every frame in its cell */
    int ground;                   /* 1: draw the ground line y = 0 */
} hw_frames_input;

/* Write the frames as one static SVG.  0, HW_ERR_INVALID (no frames/segments, NULL arrays, no
 * finite segment at all), HW_ERR_IO; all text XML-escaped. */
int hw_anim_write_frames(const char *path, const hw_frames_input *in, char *err, size_t n);

#endif
