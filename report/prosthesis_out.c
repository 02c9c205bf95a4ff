/* hillwalk — prosthesis.csv (report/prosthesis_out.h). */
#include "report/prosthesis_out.h"

#include <stdio.h>

int hw_prosthesis_write_csv(const char *dir, const hw_walker *w, char *err, size_t n)
{
    FILE *f = hw_open_in_dir(dir, "prosthesis.csv", err, n);
    if (!f)
        return HW_ERR_IO;
    fprintf(f, "t_s,ankle_rad,ankle_vel_rad_s,knee_rad,knee_vel_rad_s,heel,toe,ankle_state,ag_state,"
               "events,torque_Nm,tau_ap_Nm,tau_ad_Nm,tau_pd_Nm,clutch,clutch_engaged,tau_ag_Nm,stim,"
               "act,f_ap_N,l_ce_m,v_ce_m_s\n");
    for (int k = 0; k < w->pros_ntrace; k++) {
        const hw_walker_pros_sample *s = &w->pros_trace[k];
        const hw_pros_out *o = &s->out;
        fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g,%.6g,%.6g,"
                   "%.9g,%.9g,%.9g\n",
                s->t, s->in.ankle, s->in.ankle_vel, s->in.knee, s->in.knee_vel, s->in.heel != 0,
                s->in.toe != 0, o->ankle_state, o->ag_state, o->events, o->torque, o->tau_ap, o->tau_ad,
                o->tau_pd, o->clutch, s->clutch_engaged, o->tau_ag, o->stim, o->act, o->f_ap, o->l_ce,
                o->v_ce);
    }
    const int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return hw_errorf(err, n, HW_ERR_IO, "%s/prosthesis.csv: write failed", dir);
    return 0;
}
