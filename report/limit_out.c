/* hillwalk — the soft joint limits' work of a run: limit_work.csv and limit_work.md
 * (report/walker_out.h hw_limit_work_write; the numbers are gait/ hw_gait_limit_work's). */
#include <math.h>
#include <stdio.h>

#include "report/walker_out.h"

static const char *const JN[3] = {"hip", "knee", "ankle"};

/* The limit's net work over the joint's (NaN for a joint without net work). */
static double share(const hw_limit_work *lw, int l, int j)
{
    const double net = lw->net[l][j];
    return net != 0.0 ? (lw->pos[l][j] + lw->neg[l][j]) / net : (double)NAN;
}

void hw_limit_work_md(FILE *f, const hw_walker *w, const hw_limit_work *lw, const char *heading)
{
    const hw_walker_model *m = w->m;
    fprintf(f, "%s Soft joint limits' work\n\n", heading);
    if (lw->strides > 0)
        fprintf(f, "Per stride, J, over the %d analysed strides (t %.3f–%.3f s)", lw->strides, lw->t0,
                lw->t1);
    else
        fprintf(f, "Over the whole run (no analysed stride), J (t %.3f–%.3f s)", lw->t0, lw->t1);
    fprintf(f, ": the limit torque the dynamics applies at each output time times the joint's rate, "
               "integrated by the trapezoid rule; the joint's net work is every generalised force at "
               "it (muscles, clutches, ligament, limits, ideal torques) times its rate.  Share = "
               "limit net / joint net.\n\n| leg | joint | limit + | limit − | limit net | joint net | "
               "share |\n|---|---|---|---|---|---|---|\n");
    for (int l = 0; l < 2 && l < m->ctrl.nlegs; l++)
        for (int j = 0; j < 3; j++) {
            if (!lw->have[l][j])
                continue;
            const double s = share(lw, l, j);
            fprintf(f, "| %s | %s | %.3f | %.3f | %.3f | %.3f | ", m->ctrl.leg[l].name, JN[j],
                    lw->pos[l][j], lw->neg[l][j], lw->pos[l][j] + lw->neg[l][j], lw->net[l][j]);
            fprintf(f, isfinite(s) ? "%.3f |\n" : "– |\n", s);
        }
    fprintf(f, "\nAll limits absorb %.3f J%s (the largest one joint: %.3f J).\n\n", lw->absorbed,
            lw->strides > 0 ? " per stride" : "", lw->absorbed_max);
}

int hw_limit_work_write(const char *dir, const hw_walker *w, const hw_limit_work *lw, char *err,
                        size_t n)
{
    const hw_walker_model *m = w->m;
    char path[2048];
    snprintf(path, sizeof path, "%s/limit_work.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    fprintf(f, "# Soft joint limits' work, J %s (%d strides; 0 = the whole run), t %.10g to %.10g s; "
               "share = limit net / joint net\nleg,joint,limit_pos_J,limit_neg_J,limit_net_J,"
               "joint_net_J,share\n",
            lw->strides > 0 ? "per stride" : "over the run", lw->strides, lw->t0, lw->t1);
    for (int l = 0; l < 2 && l < m->ctrl.nlegs; l++)
        for (int j = 0; j < 3; j++) {
            if (!lw->have[l][j])
                continue;
            const double s = share(lw, l, j);
            fprintf(f, "%s,%s,%.10g,%.10g,%.10g,%.10g,", m->ctrl.leg[l].name, JN[j], lw->pos[l][j],
                    lw->neg[l][j], lw->pos[l][j] + lw->neg[l][j], lw->net[l][j]);
            fprintf(f, isfinite(s) ? "%.10g\n" : "nan\n", s);
        }
    if (fclose(f) != 0)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    snprintf(path, sizeof path, "%s/limit_work.md", dir);
    if (!(f = fopen(path, "w")))
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    hw_limit_work_md(f, w, lw, "#");
    return fclose(f) != 0 ? hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path) : 0;
}
