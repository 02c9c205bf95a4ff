/* hillwalk — the prosthesis's samples of a walker run (a model with `prosthesis:`) as
 * prosthesis.csv: one row per controller sample (1 kHz), what it measured and what it returned. */
#ifndef HW_REPORT_PROSTHESIS_OUT_H
#define HW_REPORT_PROSTHESIS_OUT_H

#include <stddef.h>

#include "model/walker.h"

/* Write dir/prosthesis.csv from w->pros_trace[0 .. w->pros_ntrace): columns t_s, ankle_rad,
 * ankle_vel_rad_s, knee_rad, knee_vel_rad_s, heel, toe, ankle_state (1..3), ag_state (1..3),
 * events (hw_pros_out bits), torque_Nm (plantarflexor +), tau_ap_Nm, tau_ad_Nm, tau_pd_Nm,
 * clutch (command), clutch_engaged (the simulated clutch), tau_ag_Nm, stim, act, f_ap_N, l_ce_m,
 * v_ce_m_s.  0 or a negative status with a message in err. */
int hw_prosthesis_write_csv(const char *dir, const hw_walker *w, char *err, size_t n);

#endif
