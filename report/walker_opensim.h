/* hillwalk — a walking run's OpenSim files, mapped onto OpenSim's gait10dof18musc model (planar,
 * 10 DOF; the gait2392 family and the SCONE models built on it use the same coordinates):
 *   kinematics.sto      pelvis_tilt, pelvis_tx, pelvis_ty, hip_flexion_r/l, knee_angle_r/l,
 *                       ankle_angle_r/l, lumbar_extension (deg and m, every 0.01 s)
 *   grf.mot             ground_force_<s>_v*, ground_force_<s>_p*, ground_torque_<s>_* per foot
 *   external_loads.xml  one ExternalForce per foot (calcn_r, calcn_l), data file grf.mot
 * The mapping (also written in each file's header and in the README):
 *   - angles: hip_flexion = clinical hip flexion, knee_angle = −clinical knee flexion (OpenSim's knee
 *     is flexion negative), ankle_angle = clinical dorsiflexion; pelvis_tilt = the HAT's world angle
 *     (counter-clockwise seen from the right = OpenSim's +z rotation), lumbar_extension = 0 (the HAT
 *     is one rigid trunk and pelvis);
 *   - pelvis origin: gait10dof18musc's hip centre lies at (−0.0707, −0.0661, ±0.0835) m in the pelvis
 *     frame; scaled by s = (our thigh + shank) / (0.396 + 0.430 m, the model's), the pelvis origin is
 *     our hip + R(pelvis_tilt)·s·(0.0707, 0.0661): the hip centres of the scaled model coincide with
 *     ours, and so do knees and ankles;
 *   - feet: side from the leg's name (r/right, l/left; otherwise two legs are l, r in file order and
 *     one leg is r); force on the foot in ground axes (x forward, y up, z right; vz = 0), applied at
 *     the centre of pressure on the ground (y = 0) at z = ±s·0.0835 (right +), an unloaded foot's
 *     point at the middle of its heel and ball on the ground line with zero force; torques 0 (a planar
 *     force at the centre of pressure). */
#ifndef HW_REPORT_WALKER_OPENSIM_H
#define HW_REPORT_WALKER_OPENSIM_H

#include <stddef.h>

#include "model/walker.h"

#define HW_OSIM_NCOORD 10
#define HW_OSIM_HIP_X 0.0707   /* m: gait10dof18musc's pelvis origin ahead of the hip centre */
#define HW_OSIM_HIP_Y 0.0661   /* m: and above it (pelvis frame) */
#define HW_OSIM_HIP_Z 0.0835   /* m: hip centre lateral of the pelvis origin */
#define HW_OSIM_LEG 0.826      /* m: the model's thigh (0.396) + shank (0.430) */

/* The mapping of one walker model onto gait10dof18musc, found once from the skeleton and legs. */
typedef struct hw_osim_map {
    int ncol;                           /* coordinates written (a missing joint is left out) */
    const char *name[HW_OSIM_NCOORD];   /* their OpenSim names */
    int kind[HW_OSIM_NCOORD];           /* private: what each column holds */
    int leg[HW_OSIM_NCOORD];            /* private: the walker leg of a joint column */
    int nfeet;                          /* 1 or 2 */
    int foot_leg[2];                    /* walker leg of foot k */
    const char *side[2];                /* "r" / "l" */
    double scale;                       /* s above */
    int thigh[2];                       /* body whose origin is the hip of walker leg l (−1: none) */
    int heel[2], ball[2];               /* contact points of walker leg l */
} hw_osim_map;

/* Build the map of w's model; error if it has no HAT angle or no legs. */
int hw_osim_map_init(hw_osim_map *mp, const hw_walker_model *m, char *err, size_t n);
/* One row of kinematics (deg, m) from a recorded sample: out[mp->ncol]. */
void hw_osim_kinematics_row(const hw_osim_map *mp, const hw_walker_model *m, const hw_walker_sample *s,
                            double *out);
/* One row of ground loads: force[nfeet*3], point[nfeet*3] (foot order as mp->side). */
void hw_osim_grf_row(const hw_osim_map *mp, const hw_walker_model *m, const hw_walker_sample *s, double *force,
                     double *point);

/* kinematics.sto, grf.mot and external_loads.xml of a finished run into the existing folder dir. */
int hw_walker_opensim_write(const char *dir, const hw_walker *w, char *err, size_t n);

#endif
