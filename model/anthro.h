/* hillwalk — the Winter/Dempster anthropometric scaling of a body from its mass and leg length: the
 * 7-segment skeleton (a walker's `anthropometry:` section) and one leg's segments (the clamped study).
 *
 * The fractions: Winter (2009) Table 4.1 (Dempster's segment masses, COM and radius-of-gyration
 * fractions) and Fig. 4.1 (height fractions, Drillis & Contini).  Height from leg length (ground to
 * greater trochanter): H = L_leg / 0.530.  hw_anthro_leg_scaled and hw_anthro_skeleton_scaled use the
 * same fractions, so both scale a participant the same way. */
#ifndef HW_MODEL_ANTHRO_H
#define HW_MODEL_ANTHRO_H

#include <stddef.h>

#include "core/body.h"

#define HW_ANTHRO_LEG_OF_HEIGHT 0.530 /* leg length / standing height */
#define HW_ANTHRO_HAT_LEN 0.288       /* hip to shoulder, × H */
#define HW_ANTHRO_THIGH_LEN 0.245     /* × H */
#define HW_ANTHRO_SHANK_LEN 0.246     /* × H */
#define HW_ANTHRO_ANKLE_HEIGHT 0.039  /* × H */
#define HW_ANTHRO_FOOT_LEN 0.152      /* heel to toe, × H */
#define HW_ANTHRO_HAT_MASS 0.678      /* × body mass */
#define HW_ANTHRO_THIGH_MASS 0.100    /* × body mass */
#define HW_ANTHRO_SHANK_MASS 0.0465   /* × body mass */
#define HW_ANTHRO_FOOT_MASS 0.0145    /* × body mass */
#define HW_ANTHRO_HAT_COM 0.626       /* COM from the hip, × HAT length */
#define HW_ANTHRO_THIGH_COM 0.433     /* COM from the proximal joint, × segment length */
#define HW_ANTHRO_SHANK_COM 0.433     /* COM from the proximal joint, × segment length */
#define HW_ANTHRO_HAT_RG 0.496        /* radius of gyration about the COM, × segment length */
#define HW_ANTHRO_THIGH_RG 0.323
#define HW_ANTHRO_SHANK_RG 0.302
#define HW_ANTHRO_FOOT_RG 0.475

/* ---- one leg ---------------------------------------------------------------------------------- */

/* One leg's segments scaled from Dempster (1955) via Winter's table (mass fractions thigh 0.100,
 * shank 0.0465, foot 0.0145; COM from proximal 0.433/0.433/0.50; radius of gyration about the COM
 * 0.323/0.302/0.475 of the segment length) and Winter's height fractions (thigh 0.245 H, shank
 * 0.246 H, foot 0.152 H), height estimated from leg length as H = L_leg / 0.530 (greater-trochanter
 * height fraction, the same estimate hw_anthro_skeleton_scaled uses).  Index 0 thigh, 1 shank,
 * 2 foot. */
typedef struct hw_anthro_leg {
    double height;    /* estimated standing height, m */
    double mass[3];   /* kg */
    double length[3]; /* m (foot: heel to toe) */
    double com[3];    /* COM distance from the proximal joint, m */
    double rg[3];     /* radius of gyration about the COM, m */
    double hat_mass;  /* body mass minus both legs, kg */
} hw_anthro_leg;

/* Fill *a for a body of mass (kg) and leg length (m, ground to hip) with the fractions above. */
void hw_anthro_leg_scaled(double mass, double leg_length, hw_anthro_leg *a);

/* ---- the 7-segment skeleton ------------------------------------------------------------------- */

/* Scale a Winter/Dempster (1955) 7-segment body to a participant of total mass (kg) and leg length
 * (ground to hip joint standing, m); segment lengths from the Winter height fractions with height
 * estimated from leg length (documented in the implementation).  Result has the same body and point
 * names as data/models/skeleton7.yaml. */
int hw_anthro_skeleton_scaled(hw_skeleton *s, double mass, double leg_length, char *err, size_t n);

#endif
