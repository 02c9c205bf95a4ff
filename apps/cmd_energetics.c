/* hillwalk energetics — the thesis's Appendix B: metabolic cost of a single Hill MTU whose force
 * F(t) = k'·x(t) and length change x(t) are enforced, versus the SEE stiffness ratio k/k'.
 * Writes energetics.csv (cost curves), energetics_minima.csv and energetics.svg into --out, and prints
 * the minima and their spread next to the thesis's numbers (Fig. B-3, §B.2). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "muscle/muscle.h"
#include "report/plot.h"
#include "study/appendix_b.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char *const USAGE =
    "hillwalk energetics [--out DIR] [--points N] [--force F] [--samples M] [--metabolics NAME]\n"
    "  --out DIR         output folder (default out/energetics)\n"
    "  --points N        stiffness ratios k/k' on [0.7, 1.3] (default 121, >= 3)\n"
    "  --force F         peak force k'*l_opt as a fraction of Fmax (default 0.1; the cost scales with it)\n"
    "  --samples M       time samples per cycle (default 4000, >= 100)\n"
    "  --metabolics NAME minetti (default, Eq. 3.13) | umberger | bhargava\n";

#define K_LO 0.7
#define K_HI 1.3
#define MAX_POINTS 100001
#define NIN 3

static const char *const input_name[NIN] = {"peak_T/4", "peak_T/2", "peak_3T/4"};
static const char *const input_colour[NIN] = {"#d62728", "#1f77b4", "#2ca02c"}; /* as Fig. B-2 */

/* The three cost curves and their local minima (report/plot.h), y fixed to [ymin, ymax] (clipped). */
static int write_svg(const char *path, int n, const double *k, double *const cost[NIN], double ymin,
                     double ymax, const double *kmin, const double *cmin, const int *nmin, double force,
                     char *err, size_t errn)
{
    static const char *const label[NIN] = {"x peak at T/4", "x peak at T/2", "x peak at 3T/4"};
    char title[128];
    snprintf(title, sizeof title, "Appendix B: metabolic cost of a single Hill MTU (peak force %.3g Fmax)", force);
    hw_plot_chart c;
    hw_plot_chart_init(&c, title, "k / k'", "Cost / (Fmax v_max) (s)");
    c.xlim[0] = K_LO;
    c.xlim[1] = K_HI;
    c.ylim[0] = ymin;
    c.ylim[1] = ymax;
    c.legend = HW_PLOT_LEGEND_RIGHT;
    for (int s = 0; s < NIN; s++) {
        hw_plot_series *l = hw_plot_add_series(&c, label[s], n, k, cost[s]);
        l->color = input_colour[s];
        l->width = 1.6;
    }
    int labelled = 0;
    for (int s = 0; s < NIN; s++) {
        if (nmin[s] < 1) continue;
        hw_plot_series *m = hw_plot_add_series(&c, labelled ? NULL : "local minima", nmin[s], kmin + 4 * s, cmin + 4 * s);
        m->color = input_colour[s];
        m->style = HW_PLOT_MARKS;
        m->mark_radius = 3.5;
        labelled = 1;
    }
    return hw_plot_chart_write(path, &c, 720, 440, err, errn);
}

int hw_cmd_energetics(int argc, char **argv)
{
    const char *cmd = "energetics", *out = "out/energetics";
    hw_appendix_b_config c = hw_appendix_b_default();
    int npts = 121;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double v;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (i + 1 >= argc) return hw_cmd_usage_error(cmd, USAGE, "option '%s' needs a value or is unknown", a);
        const char *val = argv[++i];
        if (strcmp(a, "--out") == 0) {
            out = val;
        } else if (strcmp(a, "--points") == 0) {
            if (hw_cmd_parse_double(val, &v) || v < 3 || v > MAX_POINTS || v != floor(v))
                return hw_cmd_usage_error(cmd, USAGE, "--points must be an integer in [3, %d], got '%s'",
                                          MAX_POINTS, val);
            npts = (int)v;
        } else if (strcmp(a, "--force") == 0) {
            if (hw_cmd_parse_double(val, &v) || !(v > 0) || v > 10)
                return hw_cmd_usage_error(cmd, USAGE, "--force must be a number in (0, 10], got '%s'", val);
            c.force = v;
        } else if (strcmp(a, "--samples") == 0) {
            if (hw_cmd_parse_double(val, &v) || v < 100 || v > 1e7 || v != floor(v))
                return hw_cmd_usage_error(cmd, USAGE, "--samples must be an integer in [100, 1e7], got '%s'", val);
            c.nt = (int)v;
        } else if (strcmp(a, "--metabolics") == 0) {
            if (hw_metab_kind_parse(val, &c.metab))
                return hw_cmd_usage_error(cmd, USAGE, "unknown --metabolics '%s' (minetti, umberger, bhargava)", val);
        } else {
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", a);
        }
    }
    if (hw_mkdirs(out)) {
        fprintf(stderr, "hillwalk energetics: cannot create '%s': %s\n", out, strerror(errno));
        return 1;
    }

    double *k = malloc(sizeof(double) * (size_t)npts);
    double *cost[NIN], *amax[NIN];
    for (int s = 0; s < NIN; s++) {
        cost[s] = malloc(sizeof(double) * (size_t)npts);
        amax[s] = malloc(sizeof(double) * (size_t)npts);
    }
    int rc = 1;
    if (!k || !cost[0] || !cost[1] || !cost[2] || !amax[0] || !amax[1] || !amax[2]) {
        fprintf(stderr, "hillwalk energetics: out of memory\n");
        goto done;
    }
    double c1[NIN], a_worst = 0, kmin[NIN * 4], cmin[NIN * 4];
    int nmin[NIN];
    for (int s = 0; s < NIN; s++) {
        hw_appendix_b_result r;
        if (hw_appendix_b_cost(&c, s, 1.0, &r)) goto fail;
        c1[s] = r.cost;
        for (int i = 0; i < npts; i++) {
            k[i] = K_LO + (K_HI - K_LO) * i / (npts - 1);
            if (hw_appendix_b_cost(&c, s, k[i], &r)) goto fail;
            cost[s][i] = r.cost;
            amax[s][i] = r.a_max;
            if (r.a_max > a_worst) a_worst = r.a_max;
        }
        nmin[s] = hw_appendix_b_minima(&c, s, K_LO, K_HI, npts, kmin + 4 * s, cmin + 4 * s, 4);
        if (nmin[s] < 0) goto fail;
    }

    char path[4096];
    snprintf(path, sizeof path, "%s/energetics.csv", out);
    FILE *f = fopen(path, "w");
    if (!f) goto io;
    fprintf(f, "# hillwalk energetics (thesis Appendix B): cost = integral of metabolic power / (Fmax*v_max), s\n");
    fprintf(f, "# metabolics=%s force=%.6g*Fmax l_opt=%.6g m v_max=%.6g m/s N=%.6g K=%.6g T=%.6g s samples=%d\n",
            hw_metab_kind_name(c.metab), c.force, c.p.l_opt, c.p.v_max, c.p.N, c.p.K, c.T, c.nt);
    fprintf(f, "k_ratio,cost_peak_T4,cost_peak_T2,cost_peak_3T4,a_max_T4,a_max_T2,a_max_3T4\n");
    for (int i = 0; i < npts; i++)
        fprintf(f, "%.6f,%.9e,%.9e,%.9e,%.6f,%.6f,%.6f\n", k[i], cost[0][i], cost[1][i], cost[2][i],
                amax[0][i], amax[1][i], amax[2][i]);
    if (fclose(f)) goto io;

    snprintf(path, sizeof path, "%s/energetics_minima.csv", out);
    f = fopen(path, "w");
    if (!f) goto io;
    fprintf(f, "input,k_ratio,cost,cost_over_cost_at_k1\n");
    for (int s = 0; s < NIN; s++)
        for (int m = 0; m < nmin[s]; m++)
            fprintf(f, "%s,%.6f,%.9e,%.6f\n", input_name[s], kmin[4 * s + m], cmin[4 * s + m],
                    cmin[4 * s + m] / c1[s]);
    if (fclose(f)) goto io;

    double lo = c1[0];
    for (int s = 0; s < NIN; s++)
        for (int m = 0; m < nmin[s]; m++)
            if (cmin[4 * s + m] < lo) lo = cmin[4 * s + m];
    snprintf(path, sizeof path, "%s/energetics.svg", out);
    char perr[256];
    if (write_svg(path, npts, k, cost, 0.9 * lo, 1.8 * c1[0], kmin, cmin, nmin, c.force, perr, sizeof perr)) {
        fprintf(stderr, "hillwalk energetics: %s\n", perr);
        goto done;
    }

    printf("Appendix B (%s metabolics, peak force %.3g Fmax, %d stiffness ratios, %d samples/cycle)\n",
           hw_metab_kind_name(c.metab), c.force, npts, c.nt);
    printf("cost at k = k': %.6e s for every input", c1[0]);
    if (c.metab == HW_METAB_MINETTI)
        printf(" (closed form P(0)*force*T/2 = %.6e)", hw_metab_minetti_P(0) * c.force * c.T / 2);
    printf("\n");
    double spread = 0;
    for (int s = 0; s < NIN; s++) {
        printf("%-10s local minima:", input_name[s]);
        for (int m = 0; m < nmin[s]; m++) {
            double d = 1 - cmin[4 * s + m] / c1[s];
            if (d > spread) spread = d;
            printf("  k/k' = %.4f cost %.6e (%.2f %% below k = k')", kmin[4 * s + m], cmin[4 * s + m], 100 * d);
        }
        printf("\n");
    }
    printf("largest reduction below k = k': %.2f %% (thesis: 1.25e-4 -> 1.20e-4, 4 %%)\n", 100 * spread);
    printf("thesis cost at k = k' is 1.25e-4 s: ours is %.2fx that.  The scale is set by the thesis's "
           "unpublished P and k' (for minetti ours is P(0)*force*T/2 exactly, so 1.25e-4 needs "
           "force = 2.5e-4/P(0) = %.4g); the shape does not depend on it\n",
           c1[0] / 1.25e-4, 2.5e-4 / hw_metab_minetti_P(0));
    if (a_worst > 1)
        printf("warning: the enforced force needs activation up to %.3f > 1 somewhere on the sweep "
               "(lower --force to stay feasible; the normalised curves do not change)\n", a_worst);
    printf("wrote %s/energetics.csv, energetics_minima.csv, energetics.svg\n", out);
    rc = 0;
    goto done;
io:
    fprintf(stderr, "hillwalk energetics: cannot write '%s': %s\n", path, strerror(errno));
    goto done;
fail:
    fprintf(stderr, "hillwalk energetics: the study failed (CE would have to shorten faster than v_max)\n");
done:
    free(k);
    for (int s = 0; s < NIN; s++) {
        free(cost[s]);
        free(amax[s]);
    }
    return rc;
}
