/* hillwalk — the files of a robustness check (report/robust_out.h). */
#include "report/robust_out.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "core/hw.h"

static void num(FILE *o, const char *fmt, double v)
{
    if (isfinite(v))
        fprintf(o, fmt, v);
    else
        fprintf(o, ",nan");
}

static void row(FILE *o, const char *what, double scale, int trial, const hw_robust_walk *w)
{
    fprintf(o, "%s", what);
    num(o, ",%.17g", scale);
    fprintf(o, ",%d,%s,%d", trial, w->status ? "failed" : hw_walker_outcome_name(w->outcome),
            w->status);
    num(o, ",%.17g", w->time);
    num(o, ",%.17g", w->speed);
    num(o, ",%.17g", w->R_mean);
    for (int k = 0; k < 3; k++)
        num(o, ",%.17g", w->R[k]);
    num(o, ",%.17g", w->cot);
    fprintf(o, ",%d\n", w->strides);
}

int hw_robust_write_csv(FILE *o, const hw_robust *r)
{
    fprintf(o, "walk,scale,trial,outcome,status,time_s,speed_m_s,R_mean,R_hip,R_knee,R_ankle,cot,"
               "strides\n");
    row(o, "base", 0.0, 0, &r->base);
    if (r->tight.status >= 0)
        row(o, "tight", 0.0, 0, &r->tight);
    for (int s = 0; s < r->def.nscales; s++)
        for (int k = 1; k <= r->def.trials; k++)
            row(o, "trial", r->def.scale[s], k, hw_robust_at(r, s, k));
    return ferror(o) ? HW_ERR_IO : 0;
}

/* "a–b" with 4 decimals, or "a" when they agree there, or "-". */
static void range(FILE *o, double a, double b)
{
    char ta[32], tb[32];
    snprintf(ta, sizeof ta, "%.4f", a);
    snprintf(tb, sizeof tb, "%.4f", b);
    if (!isfinite(a))
        fprintf(o, " - |");
    else if (strcmp(ta, tb) == 0)
        fprintf(o, " %s |", ta);
    else
        fprintf(o, " %s–%s |", ta, tb);
}

static void line(FILE *o, const char *label, const hw_robust_walk *w, int n, double dur, double lo,
                 double hi)
{
    hw_robust_stats st;
    hw_robust_stats_of(w, n, lo, hi, &st);
    fprintf(o, "| %s | %d/%d |", label, st.completed, n);
    if (lo <= hi)
        fprintf(o, " %d/%d |", st.in_window, n);
    range(o, st.speed_min, st.speed_max);
    range(o, st.R_min, st.R_max);
    range(o, st.cot_min, st.cot_max);
    if (isfinite(st.fall_min) && fabs(st.fall_max - st.fall_min) >= 0.05)
        fprintf(o, " %.1f–%.1f s |\n", st.fall_min, st.fall_max);
    else if (isfinite(st.fall_min))
        fprintf(o, " %.1f s |\n", st.fall_min);
    else
        fprintf(o, " none in %g s |\n", dur);
}

int hw_robust_write_md(FILE *o, const hw_robust *r, const char *title, double lo, double hi)
{
    const int win = lo <= hi;
    fprintf(o, "# Robustness of %s\n\n", title);
    fprintf(o, "%d trials per scale: every perturbed parameter multiplied by 1 ± scale (sign per "
               "parameter and trial, study/robust.h)", r->def.trials);
    if (r->def.hat > 0.0)
        fprintf(o, ", the initial HAT angle offset by ± %g rad", r->def.hat);
    fprintf(o, "; %g s walks.\n\n", r->duration);
    fprintf(o, "| walk | walked |%s speed m/s | R mean | COT | falls at |\n", win ? " in window |" : "");
    fprintf(o, "|---|---|%s---|---|---|---|\n", win ? "---|" : "");
    line(o, "as loaded", &r->base, 1, r->duration, lo, hi);
    if (r->tight.status >= 0) {
        char lab[64];
        snprintf(lab, sizeof lab, "tolerances × %g", r->def.tight);
        line(o, lab, &r->tight, 1, r->duration, lo, hi);
    }
    for (int s = 0; s < r->def.nscales; s++) {
        char lab[64];
        snprintf(lab, sizeof lab, "scale %g", r->def.scale[s]);
        line(o, lab, hw_robust_at(r, s, 1), r->def.trials, r->duration, lo, hi);
    }
    if (win)
        fprintf(o, "\nSpeed window [%g, %g] m/s.\n", lo, hi);
    return ferror(o) ? HW_ERR_IO : 0;
}

int hw_robust_write_files(const char *dir, const hw_robust *r, const char *title, double lo,
                          double hi, char *err, size_t n)
{
    static const char *const names[2] = {"robust_runs.csv", "robust.md"};
    for (int i = 0; i < 2; i++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        FILE *fp = fopen(path, "w");
        if (!fp)
            return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
        int st = i == 0 ? hw_robust_write_csv(fp, r) : hw_robust_write_md(fp, r, title, lo, hi);
        if (fclose(fp) != 0 || st != 0)
            return hw_errorf(err, n, HW_ERR_IO, "%s: write error", path);
    }
    return 0;
}
