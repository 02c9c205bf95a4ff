/* hillwalk — precision_runs.csv, precision.csv and precision.svg of a work-precision study
 * (report/precision_out.h). */
#include "report/precision_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report/plot.h"

static void put(FILE *out, double v, const char *fmt)
{
    fputc(',', out);
    if (isfinite(v))
        fprintf(out, fmt, v);
    else
        fputs("nan", out);
}

void hw_precision_aggregate(const hw_precision *p, int s, int r, hw_prec_agg *a)
{
    memset(a, 0, sizeof *a);
    int ne = 0, nev = 0, ntr = 0;
    for (int k = 0; k < p->nstarts; k++) {
        const hw_prec_run *o = hw_precision_at(p, s, r, k);
        a->completed += o->outcome == HW_WALKER_COMPLETED;
        a->rhs += (double)(o->rhs + o->rhs_jac) / p->nstarts;
        a->rhs_jac += (double)o->rhs_jac / p->nstarts;
        a->steps += (double)o->steps / p->nstarts;
        a->wall += o->wall / p->nstarts;
        if (isfinite(o->e_speed) && isfinite(o->e_step) && isfinite(o->e_cot)) {
            ne++;
            a->rms_speed += o->e_speed * o->e_speed;
            a->rms_step += o->e_step * o->e_step;
            a->rms_cot += o->e_cot * o->e_cot;
            a->max_speed = fmax(a->max_speed, o->e_speed);
            a->max_step = fmax(a->max_step, o->e_step);
            a->max_cot = fmax(a->max_cot, o->e_cot);
        }
        if (isfinite(o->e_events)) {
            nev++;
            a->max_events = fmax(a->max_events, o->e_events);
        }
        if (isfinite(o->e_traj)) {
            ntr++;
            a->max_traj = fmax(a->max_traj, o->e_traj);
        }
    }
    if (ne > 0) {
        a->rms_speed = sqrt(a->rms_speed / ne);
        a->rms_step = sqrt(a->rms_step / ne);
        a->rms_cot = sqrt(a->rms_cot / ne);
    } else {
        a->rms_speed = a->rms_step = a->rms_cot = (double)NAN;
        a->max_speed = a->max_step = a->max_cot = (double)NAN;
    }
    if (nev == 0)
        a->max_events = (double)NAN;
    if (ntr == 0)
        a->max_traj = (double)NAN;
}

static void run_row(FILE *out, const char *setting, double rtol, int k, const hw_prec_run *o)
{
    fprintf(out, "%s,%.3g,%d,%s", setting, rtol, k, hw_walker_outcome_name(o->outcome));
    put(out, o->t_end, "%.6f");
    fprintf(out, ",%ld,%ld,%ld,%ld", o->rhs + o->rhs_jac, o->rhs_jac, o->steps, o->jac_evals);
    put(out, o->wall, "%.5f");
    put(out, o->speed, "%.9f");
    put(out, o->step_length, "%.9f");
    put(out, o->cot, "%.9f");
    put(out, o->e_speed, "%.4e");
    put(out, o->e_step, "%.4e");
    put(out, o->e_cot, "%.4e");
    put(out, o->e_events, "%.4e");
    fprintf(out, ",%d,%d", o->events_matched, o->events_ref);
    put(out, o->e_traj, "%.4e");
    fputc('\n', out);
}

int hw_precision_write_runs_csv(FILE *out, const hw_precision *p)
{
    fputs("setting,rtol,start,outcome,t_end_s,rhs,rhs_jac,steps,jac_evals,wall_s,speed_m_s,"
          "step_length_m,cot,err_speed,err_step_length,err_cot,err_event_time_s,events_matched,"
          "events_ref,err_trajectory\n", out);
    for (int k = 0; k < p->nstarts; k++)
        run_row(out, "reference", p->ref_rtol, k, &p->ref[k]);
    for (int s = 0; s < p->nsettings; s++)
        for (int r = 0; r < p->nrungs; r++)
            for (int k = 0; k < p->nstarts; k++)
                run_row(out, p->setting[s].spec, p->rtol[r], k, hw_precision_at(p, s, r, k));
    return ferror(out) ? HW_ERR_IO : 0;
}

int hw_precision_write_csv(FILE *out, const hw_precision *p)
{
    fprintf(out, "# reference: the model's setting at rtol %.3g, %d start(s), %.4g s\n", p->ref_rtol,
            p->nstarts, p->duration);
    fputs("setting,rtol,starts,completed,rms_err_speed,max_err_speed,rms_err_step_length,"
          "max_err_step_length,rms_err_cot,max_err_cot,max_err_event_time_s,max_err_trajectory,"
          "mean_rhs,mean_rhs_jac,mean_steps,mean_wall_s\n", out);
    for (int s = 0; s < p->nsettings; s++)
        for (int r = 0; r < p->nrungs; r++) {
            hw_prec_agg a;
            hw_precision_aggregate(p, s, r, &a);
            fprintf(out, "%s,%.3g,%d,%d", p->setting[s].spec, p->rtol[r], p->nstarts, a.completed);
            put(out, a.rms_speed, "%.4e");
            put(out, a.max_speed, "%.4e");
            put(out, a.rms_step, "%.4e");
            put(out, a.max_step, "%.4e");
            put(out, a.rms_cot, "%.4e");
            put(out, a.max_cot, "%.4e");
            put(out, a.max_events, "%.4e");
            put(out, a.max_traj, "%.4e");
            put(out, a.rhs, "%.1f");
            put(out, a.rhs_jac, "%.1f");
            put(out, a.steps, "%.1f");
            put(out, a.wall, "%.5f");
            fputc('\n', out);
        }
    return ferror(out) ? HW_ERR_IO : 0;
}

static double lg(double v) { return v > 0.0 && isfinite(v) ? log10(v) : (double)NAN; }

int hw_precision_write_svg(FILE *out, const hw_precision *p, char *err, size_t n)
{
    const int ns = p->nsettings, nr = p->nrungs;
    /* per setting: x = log10 RHS, log10 wall; y = log10 speed rms, events, trajectory */
    double *buf = malloc(sizeof(double) * (size_t)ns * (size_t)nr * 5);
    if (buf == NULL)
        return hw_errorf(err, n, HW_ERR_NOMEM, "precision.svg: out of memory");
    double *xr = buf, *xw = buf + ns * nr, *ys = buf + 2 * ns * nr, *ye = buf + 3 * ns * nr,
           *yt = buf + 4 * ns * nr;
    hw_plot_chart c[4];
    hw_plot_chart_init(&c[0], "Speed error against work", "log10 RHS calls", "log10 rms relative speed error");
    hw_plot_chart_init(&c[1], "Speed error against wall time", "log10 wall time (s)",
                       "log10 rms relative speed error");
    hw_plot_chart_init(&c[2], "Event times", "log10 RHS calls", "log10 largest event-time error (s)");
    hw_plot_chart_init(&c[3], "Trajectory", "log10 RHS calls", "log10 largest coordinate error (m, rad)");
    for (int s = 0; s < ns; s++) {
        for (int r = 0; r < nr; r++) {
            hw_prec_agg a;
            hw_precision_aggregate(p, s, r, &a);
            int i = s * nr + r;
            xr[i] = lg(a.rhs);
            xw[i] = lg(a.wall);
            ys[i] = lg(a.rms_speed);
            ye[i] = lg(a.max_events);
            yt[i] = lg(a.max_traj);
        }
        const double *xs[4] = {xr + s * nr, xw + s * nr, xr + s * nr, xr + s * nr};
        const double *yv[4] = {ys + s * nr, ys + s * nr, ye + s * nr, yt + s * nr};
        for (int k = 0; k < 4; k++) {
            int fin = 0;
            for (int r = 0; r < nr; r++)
                fin += isfinite(xs[k][r]) && isfinite(yv[k][r]);
            if (fin == 0)
                continue; /* no finite point: the setting has no curve in this panel */
            hw_plot_series *se = hw_plot_add_series(&c[k], p->setting[s].spec, nr, xs[k], yv[k]);
            if (se) {
                se->style = HW_PLOT_LINE_MARKS;
                se->color = hw_plot_palette(s);
            }
        }
    }
    hw_plot_figure f;
    char title[160];
    snprintf(title, sizeof title, "Work-precision: %d setting(s), rtol %.3g .. %.3g, reference at %.3g, "
             "%d start(s)", ns, p->rtol[0], p->rtol[nr - 1], p->ref_rtol, p->nstarts);
    hw_plot_figure_init(&f, title, 2, 2);
    int legend = 0; /* on the first panel that has curves */
    for (int k = 0; k < 4; k++) {
        c[k].legend = !legend && c[k].nseries > 0 ? HW_PLOT_LEGEND_INSIDE : HW_PLOT_LEGEND_NONE;
        legend |= c[k].nseries > 0;
        f.panel[k] = c[k].nseries > 0 ? &c[k] : NULL;
    }
    if (!legend) {
        free(buf);
        return hw_errorf(err, n, HW_ERR_NONFINITE, "precision.svg: no run has both a finite error and work");
    }
    int st = hw_plot_figure_fwrite(out, &f, err, n);
    free(buf);
    return st;
}

int hw_precision_write_files(const char *dir, const hw_precision *p, char *err, size_t n)
{
    static const char *const names[3] = {"precision_runs.csv", "precision.csv", "precision.svg"};
    for (int k = 0; k < 3; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        FILE *f = fopen(path, "w");
        if (!f)
            return hw_errorf(err, n, HW_ERR_IO, "%s: cannot write", path);
        char msg[512] = "";
        int st = k == 0 ? hw_precision_write_runs_csv(f, p)
                 : k == 1 ? hw_precision_write_csv(f, p)
                          : hw_precision_write_svg(f, p, msg, sizeof msg);
        if (fclose(f) != 0 && st == 0)
            st = HW_ERR_IO;
        if (st)
            return hw_errorf(err, n, st, "%s: %s", path, msg[0] ? msg : "write error");
    }
    return 0;
}
