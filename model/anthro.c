/* hillwalk — the Winter/Dempster anthropometric scaling (see model/anthro.h). */
#include "model/anthro.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- one leg --------------------------------------------------------------------------------- */

void hw_anthro_leg_scaled(double mass, double leg_length, hw_anthro_leg *a)
{
    HW_ASSERT(a != NULL);
    /* foot COM at mid-length */
    static const double mf[3] = {HW_ANTHRO_THIGH_MASS, HW_ANTHRO_SHANK_MASS, HW_ANTHRO_FOOT_MASS};
    static const double lf[3] = {HW_ANTHRO_THIGH_LEN, HW_ANTHRO_SHANK_LEN, HW_ANTHRO_FOOT_LEN};
    static const double cf[3] = {HW_ANTHRO_THIGH_COM, HW_ANTHRO_SHANK_COM, 0.50};
    static const double rf[3] = {HW_ANTHRO_THIGH_RG, HW_ANTHRO_SHANK_RG, HW_ANTHRO_FOOT_RG};
    a->height = leg_length / HW_ANTHRO_LEG_OF_HEIGHT;
    double legs = 0;
    for (int i = 0; i < 3; i++) {
        a->mass[i] = mf[i] * mass;
        a->length[i] = lf[i] * a->height;
        a->com[i] = cf[i] * a->length[i];
        a->rg[i] = rf[i] * a->length[i];
        legs += 2 * a->mass[i];
    }
    a->hat_mass = mass - legs;
}

/* ---- the 7-segment skeleton scaled to a participant ---------------------------------------------
 *
 * Segment mass fractions, centre-of-mass positions and radii of gyration (about the COM, as fractions
 * of segment length): Dempster (1955) as tabulated by Winter, Biomechanics and Motor Control of Human
 * Movement, Table 4.1 (data/anthropometry/bsp_dempster_winter.csv, via demotu/BMC, CC BY 4.0):
 *   HAT (greater trochanter → glenohumeral joint)  mass 0.678, COM 0.626 from proximal, ρ 0.496
 *   thigh (greater trochanter → knee)             mass 0.100, COM 0.433 from proximal, ρ 0.323
 *   leg/shank (knee → medial malleolus)           mass 0.0465, COM 0.433 from proximal, ρ 0.302
 *   foot (lateral malleolus → 2nd metatarsal head) mass 0.0145, COM 0.500,              ρ 0.475
 * (the seven masses add up to 1.000 of body mass).
 * Segment lengths: Winter's segment-length fractions of height H (Winter Fig. 4.1, after Drillis &
 * Contini 1966): greater trochanter (hip) height 0.530 H, knee 0.285 H, ankle 0.039 H, shoulder
 * (glenohumeral) 0.818 H, foot length 0.152 H.  Height estimate: H = leg_length / 0.530, taking the
 * participant's leg length (ground to hip joint, standing) as the greater trochanter height.  Then
 * thigh = 0.245 H, shank = 0.246 H, ankle height 0.039 H, HAT (hip → shoulder) 0.288 H, and the leg
 * length is reproduced exactly (0.245 + 0.246 + 0.039 = 0.530).
 * Foot geometry (not in Dempster/Winter; model choice): heel and ball on the ground line 0.039 H below
 * the ankle; heel-to-ball distance 0.72 of the foot length (ball ≈ metatarsal heads), split 0.2 : 0.8
 * behind : in front of the ankle as in GH2010's foot (0.04 / 0.16 m of 0.20 m); the Dempster foot
 * segment is ankle → ball, COM at its midpoint, ρ 0.475 of that length.
 * HAT top point: top of head, 0.470 H above the hip. */
int hw_anthro_skeleton_scaled(hw_skeleton *s, double mass, double leg_length, char *err, size_t n)
{
    HW_ASSERT(s != NULL);
    hw_skeleton_init(s);
    if (!(mass > 0) || !isfinite(mass) || !(leg_length > 0) || !isfinite(leg_length))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "scaled body: mass %g kg, leg length %g m; expected finite values > 0", mass,
                         leg_length);
    const double H = leg_length / HW_ANTHRO_LEG_OF_HEIGHT;
    const double l_hat = HW_ANTHRO_HAT_LEN * H, l_thigh = HW_ANTHRO_THIGH_LEN * H,
                 l_shank = HW_ANTHRO_SHANK_LEN * H, h_ankle = HW_ANTHRO_ANKLE_HEIGHT * H;
    const double heel_ball = 0.72 * HW_ANTHRO_FOOT_LEN * H;
    const double x_heel = -0.2 * heel_ball, x_ball = 0.8 * heel_ball;
    const double l_foot = sqrt(x_ball * x_ball + h_ankle * h_ankle);

    const double m_hat = HW_ANTHRO_HAT_MASS * mass, m_thigh = HW_ANTHRO_THIGH_MASS * mass,
                 m_shank = HW_ANTHRO_SHANK_MASS * mass, m_foot = HW_ANTHRO_FOOT_MASS * mass;
    const double r_hat = HW_ANTHRO_HAT_RG * l_hat, r_thigh = HW_ANTHRO_THIGH_RG * l_thigh,
                 r_shank = HW_ANTHRO_SHANK_RG * l_shank, r_foot = HW_ANTHRO_FOOT_RG * l_foot;

    hw_body_def hat = {.parent = -1, .mass = m_hat, .com = {0.0, HW_ANTHRO_HAT_COM * l_hat},
                       .inertia = m_hat * r_hat * r_hat, .joint_sign = 1.0};
    strcpy(hat.name, "hat");
    int st = hw_skeleton_add_body(s, &hat);
    const char *side[2] = {"l", "r"};
    for (int k = 0; k < 2 && st >= 0; k++) {
        hw_body_def th = {.parent = 0, .joint = {0.0, 0.0}, .mass = m_thigh,
                          .com = {0.0, -HW_ANTHRO_THIGH_COM * l_thigh}, .inertia = m_thigh * r_thigh * r_thigh,
                          .joint_sign = 1.0};
        snprintf(th.name, sizeof th.name, "thigh_%s", side[k]);
        snprintf(th.joint_name, sizeof th.joint_name, "hip_%s", side[k]);
        int it = st = hw_skeleton_add_body(s, &th);
        if (st < 0)
            break;
        hw_body_def sh = {.parent = it, .joint = {0.0, -l_thigh}, .mass = m_shank,
                          .com = {0.0, -HW_ANTHRO_SHANK_COM * l_shank}, .inertia = m_shank * r_shank * r_shank,
                          .joint_sign = -1.0};
        snprintf(sh.name, sizeof sh.name, "shank_%s", side[k]);
        snprintf(sh.joint_name, sizeof sh.joint_name, "knee_%s", side[k]);
        int is = st = hw_skeleton_add_body(s, &sh);
        if (st < 0)
            break;
        hw_body_def ft = {.parent = is, .joint = {0.0, -l_shank}, .mass = m_foot,
                          .com = {0.5 * x_ball, -0.5 * h_ankle}, .inertia = m_foot * r_foot * r_foot,
                          .joint_sign = 1.0};
        snprintf(ft.name, sizeof ft.name, "foot_%s", side[k]);
        snprintf(ft.joint_name, sizeof ft.joint_name, "ankle_%s", side[k]);
        int ifo = st = hw_skeleton_add_body(s, &ft);
        if (st < 0)
            break;
        char name[HW_NAME_MAX];
        const struct {
            const char *what;
            int body;
            double x, y;
        } pts[] = {{"hip", it, 0.0, 0.0},           {"knee", is, 0.0, 0.0},
                   {"ankle", ifo, 0.0, 0.0},        {"heel", ifo, x_heel, -h_ankle},
                   {"ball", ifo, x_ball, -h_ankle}};
        for (size_t p = 0; p < sizeof pts / sizeof pts[0] && st >= 0; p++) {
            snprintf(name, sizeof name, "%s_%s", pts[p].what, side[k]);
            st = hw_skeleton_add_point(s, name, pts[p].body, pts[p].x, pts[p].y);
        }
    }
    if (st >= 0)
        st = hw_skeleton_add_point(s, "hat_top", 0, 0.0, 0.470 * H);
    if (st < 0)
        return hw_errorf(err, n, st, "scaled body: cannot build (%s)", hw_status_string(st));

    /* Initial posture as data/models/skeleton7.yaml (GH2010 initial state in the project convention):
     * HAT 5° forward lean; left stance leg hip 5° flexion, knee 5° flexion, ankle 5° dorsiflexion
     * (foot flat); right swing leg hip 40°, knee 5°, ankle 0°; forward speed 1.3 m/s; y puts the left
     * heel and ball on the ground. */
    s->q0[2] = -5.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "hip_l")] = 5.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "knee_l")] = -5.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "ankle_l")] = 5.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "hip_r")] = 40.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "knee_r")] = -5.0 * HW_DEG;
    s->q0[hw_skeleton_q_index(s, "ankle_r")] = 0.0;
    s->qd0[0] = 1.3;
    hw_kin k;
    double zero[HW_MAX_Q] = {0};
    hw_kin_update(s, s->q0, zero, &k);
    const hw_point_def *heel = &s->point[hw_skeleton_point_index(s, "heel_l")];
    double p[2];
    hw_kin_point(s, &k, heel->body, heel->r, p, NULL);
    s->q0[1] = -p[1];
    return hw_skeleton_validate(s, err, n);
}
