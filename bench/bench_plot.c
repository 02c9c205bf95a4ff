/* bench_plot — cost of the output layer (report/plot.h).
 *   build/bench/bench_plot [model] [duration] [outdir]
 * Runs the walker once (default data/models/gh2010.yaml, 20 s), then times each output of
 * hw_walker_figures_write separately (SVG figures, animated stick figure, .sto/.mot, report.html)
 * and prints the size of every file; finally the cost of one 3-panel gait-cycle figure (101 points,
 * mean ± SD + reference per panel) averaged over 200 writes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "report/plot.h"
#include "report/report.h"
#include "report/walker_figures.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static long fsize(const char *dir, const char *name)
{
    char p[2048];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    double dur = argc > 2 ? atof(argv[2]) : 20;
    const char *dir = argc > 3 ? argv[3] : "/tmp/hw_bench_plot";
    const char *ref = "data/reference/winter1991_normal.csv";
    static hw_walker_model m;
    static hw_walker w;
    static hw_gait_summary g;
    char err[1024];
    if (hw_walker_model_load(&m, model, NULL, err, sizeof err)) {
        fprintf(stderr, "bench_plot: %s\n", err);
        return 1;
    }
    m.duration = dur;
    if (hw_walker_init(&w, &m, err, sizeof err) || hw_walker_run(&w)) {
        fprintf(stderr, "bench_plot: %s\n", err);
        return 1;
    }
    hw_gait_summarise(&w, ref, &g, err, sizeof err);
    mkdir(dir, 0777);
    printf("run: %s, %.2f s simulated (%s), %d samples, %d strides averaged\n", model, w.t_end,
           hw_walker_outcome_name(w.outcome), w.nrec, g.strides_used);
    double t0 = now();
    if (hw_walker_figures_write(dir, &w, &g, ref, err, sizeof err)) {
        fprintf(stderr, "bench_plot: %s\n", err);
        return 1;
    }
    double t1 = now();
    if (hw_walker_stick_write(dir, &w, err, sizeof err)) return 1;
    double t2 = now();
    if (hw_walker_opensim_write(dir, &w, err, sizeof err)) return 1;
    double t3 = now();
    int ns;
    if (hw_report_build(dir, &ns, err, sizeof err)) return 1;
    double t4 = now();
    printf("hw_walker_figures_write (all): %.1f ms\n", 1e3 * (t1 - t0));
    printf("  of which stick.svg:          %.1f ms\n", 1e3 * (t2 - t1));
    printf("  of which .sto + .mot:        %.1f ms\n", 1e3 * (t3 - t2));
    printf("hw_report_build:               %.1f ms (%d figures)\n", 1e3 * (t4 - t3), ns);
    const char *files[] = {"angles.svg", "moments.svg", "grf.svg", "activations.svg", "timeline.svg",
                           "stick.svg", "kinematics.sto", "grf.mot", "report.html"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++)
        printf("  %-16s %8ld bytes\n", files[i], fsize(dir, files[i]));

    /* one gait-cycle figure */
    double x[101], y[3][101], sd[101], r[3][101];
    for (int i = 0; i < 101; i++) {
        x[i] = i;
        sd[i] = 2;
        for (int k = 0; k < 3; k++) y[k][i] = g.angle_mean[k][i], r[k][i] = g.ref_angle[k][i];
    }
    hw_plot_chart c[3];
    hw_plot_figure f;
    hw_plot_figure_init(&f, "bench", 1, 3);
    for (int k = 0; k < 3; k++) {
        hw_plot_chart_init(&c[k], "panel", "Gait cycle (%)", "Angle (deg)");
        hw_plot_add_series(&c[k], "ref", 101, x, r[k])->sd = sd;
        hw_plot_add_series(&c[k], "model", 101, x, y[k])->sd = sd;
        f.panel[k] = &c[k];
    }
    char path[2048];
    snprintf(path, sizeof path, "%s/bench_fig.svg", dir);
    const int N = 200;
    double a = now();
    for (int i = 0; i < N; i++)
        if (hw_plot_figure_write(path, &f, err, sizeof err)) return 1;
    double b = now();
    printf("3-panel gait figure (2 series + 2 bands per panel): %.3f ms per write, %ld bytes\n",
           1e3 * (b - a) / N, fsize(dir, "bench_fig.svg"));
    hw_walker_deinit(&w);
    return 0;
}
