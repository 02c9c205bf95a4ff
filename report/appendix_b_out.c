/* hillwalk — the Appendix B study's files and summary (see report/appendix_b_out.h). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "report/appendix_b_out.h"
#include "report/plot.h"

#define NIN HW_APPENDIX_B_NIN

static const char *const input_name[NIN] = {"peak_T/4", "peak_T/2", "peak_3T/4"};
static const char *const input_colour[NIN] = {"#d62728", "#1f77b4", "#2ca02c"}; /* as Fig. B-2 */

/* The three cost curves and their local minima, y fixed to [ymin, ymax] (clipped). */
static int write_svg(const char *path, const hw_appendix_b_config *cfg, const hw_appendix_b_sweep *s,
                     double ymin, double ymax, char *err, size_t errn)
{
    static const char *const label[NIN] = {"x peak at T/4", "x peak at T/2", "x peak at 3T/4"};
    char title[128];
    snprintf(title, sizeof title, "Appendix B: metabolic cost of a single Hill MTU (peak force %.3g Fmax)",
             cfg->force);
    hw_plot_chart c;
    hw_plot_chart_init(&c, title, "k / k'", "Cost / (Fmax v_max) (s)");
    c.xlim[0] = s->lo;
    c.xlim[1] = s->hi;
    c.ylim[0] = ymin;
    c.ylim[1] = ymax;
    c.legend = HW_PLOT_LEGEND_RIGHT;
    for (int in = 0; in < NIN; in++) {
        hw_plot_series *l = hw_plot_add_series(&c, label[in], s->n, s->k, s->cost[in]);
        l->color = input_colour[in];
        l->width = 1.6;
    }
    int labelled = 0;
    for (int in = 0; in < NIN; in++) {
        if (s->nmin[in] < 1) continue;
        hw_plot_series *m = hw_plot_add_series(&c, labelled ? NULL : "local minima", s->nmin[in],
                                               s->k_min[in], s->cost_min[in]);
        m->color = input_colour[in];
        m->style = HW_PLOT_MARKS;
        m->mark_radius = 3.5;
        labelled = 1;
    }
    return hw_plot_chart_write(path, &c, 720, 440, err, errn);
}

int hw_appendix_b_write_outputs(const char *dir, const hw_appendix_b_config *c,
                                const hw_appendix_b_sweep *s, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/energetics.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) goto io;
    fprintf(f, "# hillwalk energetics (thesis Appendix B): cost = integral of metabolic power / (Fmax*v_max), s\n");
    fprintf(f, "# metabolics=%s force=%.6g*Fmax l_opt=%.6g m v_max=%.6g m/s N=%.6g K=%.6g T=%.6g s samples=%d\n",
            hw_metab_kind_name(c->metab), c->force, c->p.l_opt, c->p.v_max, c->p.N, c->p.K, c->T, c->nt);
    fprintf(f, "k_ratio,cost_peak_T4,cost_peak_T2,cost_peak_3T4,a_max_T4,a_max_T2,a_max_3T4\n");
    for (int i = 0; i < s->n; i++)
        fprintf(f, "%.6f,%.9e,%.9e,%.9e,%.6f,%.6f,%.6f\n", s->k[i], s->cost[0][i], s->cost[1][i],
                s->cost[2][i], s->a_max[0][i], s->a_max[1][i], s->a_max[2][i]);
    if (fclose(f)) goto io;

    snprintf(path, sizeof path, "%s/energetics_minima.csv", dir);
    f = fopen(path, "w");
    if (!f) goto io;
    fprintf(f, "input,k_ratio,cost,cost_over_cost_at_k1\n");
    for (int in = 0; in < NIN; in++)
        for (int m = 0; m < s->nmin[in]; m++)
            fprintf(f, "%s,%.6f,%.9e,%.6f\n", input_name[in], s->k_min[in][m], s->cost_min[in][m],
                    s->cost_min[in][m] / s->cost_k1[in]);
    if (fclose(f)) goto io;

    double lo = s->cost_k1[0];
    for (int in = 0; in < NIN; in++)
        for (int m = 0; m < s->nmin[in]; m++)
            if (s->cost_min[in][m] < lo) lo = s->cost_min[in][m];
    snprintf(path, sizeof path, "%s/energetics.svg", dir);
    return write_svg(path, c, s, 0.9 * lo, 1.8 * s->cost_k1[0], err, n);
io:
    return hw_errorf(err, n, HW_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
}

void hw_appendix_b_print_summary(FILE *f, const hw_appendix_b_config *c,
                                 const hw_appendix_b_sweep *s, const char *dir)
{
    const double c1 = s->cost_k1[0];
    fprintf(f, "Appendix B (%s metabolics, peak force %.3g Fmax, %d stiffness ratios, %d samples/cycle)\n",
            hw_metab_kind_name(c->metab), c->force, s->n, c->nt);
    fprintf(f, "cost at k = k': %.6e s for every input", c1);
    if (c->metab == HW_METAB_MINETTI)
        fprintf(f, " (closed form P(0)*force*T/2 = %.6e)", hw_metab_minetti_P(0) * c->force * c->T / 2);
    fprintf(f, "\n");
    double spread = 0;
    for (int in = 0; in < NIN; in++) {
        fprintf(f, "%-10s local minima:", input_name[in]);
        for (int m = 0; m < s->nmin[in]; m++) {
            double d = 1 - s->cost_min[in][m] / s->cost_k1[in];
            if (d > spread) spread = d;
            fprintf(f, "  k/k' = %.4f cost %.6e (%.2f %% below k = k')", s->k_min[in][m],
                    s->cost_min[in][m], 100 * d);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "largest reduction below k = k': %.2f %% (thesis: 1.25e-4 -> 1.20e-4, 4 %%)\n", 100 * spread);
    fprintf(f, "thesis cost at k = k' is 1.25e-4 s: ours is %.2fx that.  The scale is set by the thesis's "
               "unpublished P and k' (for minetti ours is P(0)*force*T/2 exactly, so 1.25e-4 needs "
               "force = 2.5e-4/P(0) = %.4g); the shape does not depend on it\n",
            c1 / 1.25e-4, 2.5e-4 / hw_metab_minetti_P(0));
    if (s->a_worst > 1)
        fprintf(f, "warning: the enforced force needs activation up to %.3f > 1 somewhere on the sweep "
                   "(lower --force to stay feasible; the normalised curves do not change)\n", s->a_worst);
    fprintf(f, "wrote %s/energetics.csv, energetics_minima.csv, energetics.svg\n", dir);
}
