/* hillwalk — OpenSim 4 storage files: .sto kinematics and .mot ground reaction forces.  Errors as
 * report/plot.h: 0 or a negative status with the message in err[n]; output deterministic. */
#ifndef HW_REPORT_OPENSIM_H
#define HW_REPORT_OPENSIM_H

#include <stddef.h>

#include "core/hw.h"

/* Write an OpenSim 4 storage file (.sto kinematics, or .mot motion) with header
 *   <name>\nversion=1\nnRows=<rows>\nnColumns=<1 + ncol>\ninDegrees=<yes|no>\nendheader
 * then a tab-separated row "time\t<col names>" and rows of time and data[r * ncol + c]
 * ("%.8g").  Non-finite values are an error (OpenSim cannot read "nan"). */
int hw_opensim_write_table(const char *path, const char *name, int in_degrees, int nrows,
                           const double *time, int ncol, const char *const *colname,
                           const double *data, char *err, size_t n);

/* Ground reaction forces of nfeet feet (OpenSim external-loads layout, one force per foot):
 * columns <prefix>ground_force_vx/vy/vz, <prefix>ground_force_px/py/pz, <prefix>ground_torque_x/y/z
 * per foot, where prefix is "" for foot 0 and "<k>_" for foot k (k ≥ 1), as OpenSim's example
 * external-loads files (subject01_walk1_grf.mot) name them.  force[r*nfeet*2 + 2k + {0,1}] is the
 * planar force of foot k (N, x forward, y up) and cop[r*nfeet + k] its centre-of-pressure x (m, on
 * the ground y = 0; z = 0); torques are 0 (the force acts at the COP).  A foot with no load may
 * have a non-finite COP: it is written as 0. */
int hw_opensim_write_grf(const char *path, int nrows, const double *time, int nfeet,
                         const double *force, const double *cop, char *err, size_t n);

#endif
