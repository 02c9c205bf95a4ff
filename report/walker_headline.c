/* hillwalk — headline.csv of a walking run (see report/walker_headline.h). */
#include <math.h>
#include <stdio.h>

#include "report/walker_headline.h"

/* Net metabolic cost of transport of human walking at self-selected speed, dimensionless (J/(kg m)
 * over g): about 0.2 (ARCHITECTURE.md, "Metabolics"). */
#define HUMAN_COT_NET 0.2

static void num(FILE *f, double v, int digits)
{
    if (isfinite(v)) fprintf(f, "%.*g", digits, v);
}

static void row(FILE *f, const char *measure, const char *unit, double model, double ref, const char *note)
{
    fprintf(f, "%s,%s,", measure, unit);
    num(f, model, 4);
    fputc(',', f);
    num(f, ref, 4);
    fprintf(f, ",%s\n", note ? note : "");
}

int hw_walker_headline_write(const char *dir, const hw_gait_summary *g, const hw_limit_work *lw,
                             const hw_refdata *ref, double gravity, char *err, size_t n)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/headline.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    char name[64];
    hw_refdata_label(ref ? ref->source : NULL, name, sizeof name);
    fprintf(f, "# reference: %s\nmeasure,unit,model,reference,note\n", ref ? name : "none");
    double T = ref && ref->stride_time > 0 ? ref->stride_time : (double)NAN;
    double v = ref && ref->speed > 0 ? ref->speed : (double)NAN;
    row(f, "Speed", "m/s", g->speed, v, NULL);
    row(f, "Step length", "m", g->step_length, v * T / 2, "speed x stride time / 2");
    row(f, "Cadence", "steps/min", g->cadence, 120.0 / T, NULL);
    row(f, "Stride time", "s", g->stride_time, T, NULL);
    static const char *const jn[3] = {"hip", "knee", "ankle"};
    char m[64];
    for (int k = 0; k < 3; k++) {
        snprintf(m, sizeof m, "R %s angle", jn[k]);
        row(f, m, "1", g->R_angle[k], NAN, "Pearson R of the mean cycle against the reference curve");
    }
    for (int k = 0; k < 3; k++) {
        snprintf(m, sizeof m, "R %s moment", jn[k]);
        row(f, m, "1", g->R_moment[k], NAN, "Pearson R of the mean cycle against the reference curve");
    }
    double imp = NAN, p1 = NAN, val = NAN, p2 = NAN;
    if (ref && ((ref->has >> HW_REF_GRF_Y) & 1) && gravity > 0) {
        double fy[HW_GAIT_POINTS];
        for (int p = 0; p < HW_GAIT_POINTS; p++) fy[p] = ref->v[HW_REF_GRF_Y][p] / gravity;
        hw_gait_grf_humps(fy, &imp, &p1, &val, &p2);
    }
    row(f, "Vertical GRF first peak", "BW", g->grf_peak1, p1, NULL);
    row(f, "Vertical GRF valley", "BW", g->grf_valley, val, NULL);
    row(f, "Vertical GRF second peak", "BW", g->grf_peak2, p2, NULL);
    row(f, "Metabolic COT (net)", "1", g->cot_metab, HUMAN_COT_NET,
        "reference: a typical human net value from the literature; not from the reference data");
    row(f, "Mechanical COT (positive CE work)", "1", g->cot_mech, NAN, NULL);
    if (lw) {
        const char *per = lw->strides > 0 ? "J/stride" : "J (run)";
        row(f, "Soft joint limits absorb", per, lw->absorbed, NAN,
            "both legs: the limit torque times the joint rate (limit_work.csv)");
        row(f, "Right knee limit absorbs", per, 0.0 - lw->neg[1][1], NAN,
            "share of the knee's net work in limit_work.csv");
    }
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}
