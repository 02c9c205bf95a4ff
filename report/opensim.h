/* hillwalk — OpenSim 4 files: .sto/.mot storage tables, ground reaction forces named per foot as
 * OpenSim's ExternalLoads expect, and the matching external-loads XML.  Errors as report/plot.h: 0 or
 * a negative status with the message in err[n]; output deterministic. */
#ifndef HW_REPORT_OPENSIM_H
#define HW_REPORT_OPENSIM_H

#include <stddef.h>

#include "core/hw.h"

/* Write an OpenSim 4 storage file (.sto kinematics, or .mot motion) with the header
 *   <name>\nversion=1\nnRows=<rows>\nnColumns=<1 + ncol>\ninDegrees=<yes|no>\n<note lines>\nendheader
 * then a tab-separated row "time\t<col names>" and rows of time and data[r * ncol + c] ("%.8g").
 * note (may be NULL) is free text for people, one or more lines: OpenSim's readers keep lines
 * without '=' as header text, so a note line may not contain '=' nor the word that ends the header.
 * Non-finite values are an error (OpenSim cannot read "nan"). */
int hw_opensim_write_table(const char *path, const char *name, const char *note, int in_degrees, int nrows,
                           const double *time, int ncol, const char *const *colname, const double *data,
                           char *err, size_t n);

/* Ground reaction forces of nfeet feet, one external force per foot, named by side[k] ("r", "l"):
 * columns ground_force_<s>_vx/vy/vz (N), ground_force_<s>_px/py/pz (m), ground_torque_<s>_x/y/z
 * (N·m), foot after foot, as OpenSim's gait pipelines name them (force_identifier
 * "ground_force_<s>_v", point_identifier "ground_force_<s>_p", torque_identifier
 * "ground_torque_<s>_").  force[(r*nfeet + k)*3 + {0,1,2}] and point[...] are foot k's force and
 * point of application in ground axes (x forward, y up, z to the right); torque[...] its torque
 * about that point (NULL: zero).  note as hw_opensim_write_table.  Non-finite values are an error. */
int hw_opensim_write_grf(const char *path, const char *note, int nrows, const double *time, int nfeet,
                         const char *const *side, const double *force, const double *point,
                         const double *torque, char *err, size_t n);

/* external_loads.xml for a file written by hw_opensim_write_grf: one ExternalForce per foot named
 * <side>, applied to body[k] (e.g. "calcn_r"), force and point expressed in ground, identifiers as
 * hw_opensim_write_grf names the columns, datafile = the .mot file's name (relative to the XML's
 * folder, as OpenSim resolves it). */
int hw_opensim_write_external_loads(const char *path, const char *datafile, int nfeet,
                                    const char *const *side, const char *const *body, char *err, size_t n);

#endif
