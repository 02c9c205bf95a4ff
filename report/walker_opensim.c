/* hillwalk — a walking run's OpenSim files mapped onto gait10dof18musc (see report/walker_opensim.h for
 * the mapping; the same text goes into the files' headers). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/opensim.h"
#include "report/walker_opensim.h"

#define STO_DT 0.01 /* s between .sto/.mot rows */

enum { K_TILT, K_TX, K_TY, K_HIP, K_KNEE, K_ANKLE, K_LUMBAR };

/* Side of a leg from its name: 'r' or 'l', 0 when the name does not say. */
static char side_of(const char *name)
{
    if (!strcmp(name, "r") || !strcmp(name, "R") || !strcmp(name, "right")) return 'r';
    if (!strcmp(name, "l") || !strcmp(name, "L") || !strcmp(name, "left")) return 'l';
    return 0;
}

static double joint_length(const hw_skeleton *sk, const char *joint)
{
    int q = hw_skeleton_q_index(sk, joint);
    if (q < 3) return NAN;
    const hw_body_def *b = &sk->body[q - 2];
    return hypot(b->joint[0], b->joint[1]);
}

int hw_osim_map_init(hw_osim_map *mp, const hw_walker_model *m, char *err, size_t n)
{
    memset(mp, 0, sizeof *mp);
    const hw_skeleton *sk = &m->skel;
    const hw_ctrl *c = &m->ctrl;
    if (sk->nq < 3 || c->nlegs < 1 || c->nlegs > 2)
        return hw_errorf(err, n, HW_ERR_INVALID, "OpenSim files: model %s has %d legs and %d coordinates; the "
                         "gait10dof18musc mapping needs 1 or 2 legs and a floating HAT", m->name, c->nlegs, sk->nq);
    /* side of each walker leg */
    char side[2] = {0, 0};
    for (int l = 0; l < c->nlegs; l++) side[l] = side_of(c->leg[l].name);
    if (c->nlegs == 2 && (!side[0] || !side[1] || side[0] == side[1])) side[0] = 'l', side[1] = 'r';
    if (c->nlegs == 1 && !side[0]) side[0] = 'r';
    /* feet in OpenSim's order: right first */
    for (int want = 0; want < 2; want++)
        for (int l = 0; l < c->nlegs; l++)
            if (side[l] == (want ? 'l' : 'r')) {
                mp->foot_leg[mp->nfeet] = l;
                mp->side[mp->nfeet++] = want ? "l" : "r";
            }
    for (int l = 0; l < 2; l++) mp->thigh[l] = mp->heel[l] = mp->ball[l] = -1;
    double legsum = 0;
    int nlen = 0;
    for (int l = 0; l < c->nlegs; l++) {
        char jn[HW_NAME_MAX + 8];
        snprintf(jn, sizeof jn, "hip_%s", c->leg[l].name);
        int q = hw_skeleton_q_index(sk, jn);
        mp->thigh[l] = q >= 3 ? q - 2 : -1;
        mp->heel[l] = c->leg[l].heel;
        mp->ball[l] = c->leg[l].ball;
        char kn[HW_NAME_MAX + 8], an[HW_NAME_MAX + 8];
        snprintf(kn, sizeof kn, "knee_%s", c->leg[l].name);
        snprintf(an, sizeof an, "ankle_%s", c->leg[l].name);
        double L = joint_length(sk, kn) + joint_length(sk, an);
        if (isfinite(L) && L > 0) legsum += L, nlen++;
    }
    mp->scale = nlen ? legsum / nlen / HW_OSIM_LEG : 1.0;
    /* columns in gait10dof18musc's order */
    static const char *const fixed[3] = {"pelvis_tilt", "pelvis_tx", "pelvis_ty"};
    for (int i = 0; i < 3; i++) mp->name[mp->ncol] = fixed[i], mp->kind[mp->ncol++] = K_TILT + i;
    static const char *const jpre[3] = {"hip_", "knee_", "ankle_"};
    static const char *const oname[3][2] = {{"hip_flexion_r", "hip_flexion_l"},
                                            {"knee_angle_r", "knee_angle_l"},
                                            {"ankle_angle_r", "ankle_angle_l"}};
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < mp->nfeet; k++) {
            int l = mp->foot_leg[k];
            char jn[HW_NAME_MAX + 8];
            snprintf(jn, sizeof jn, "%s%s", jpre[j], c->leg[l].name);
            if (hw_skeleton_q_index(sk, jn) < 3) continue;
            mp->name[mp->ncol] = oname[j][mp->side[k][0] == 'l'];
            mp->kind[mp->ncol] = K_HIP + j;
            mp->leg[mp->ncol++] = l;
        }
    mp->name[mp->ncol] = "lumbar_extension";
    mp->kind[mp->ncol++] = K_LUMBAR;
    return 0;
}

/* World position of the hip (mean of the legs' hip centres; the HAT origin when no leg has one). */
static void hip_position(const hw_osim_map *mp, const hw_walker_model *m, const hw_kin *k, double hip[2])
{
    int nh = 0;
    hip[0] = hip[1] = 0;
    for (int l = 0; l < m->ctrl.nlegs; l++)
        if (mp->thigh[l] >= 0) hip[0] += k->origin[mp->thigh[l]][0], hip[1] += k->origin[mp->thigh[l]][1], nh++;
    if (nh) hip[0] /= nh, hip[1] /= nh;
    else hip[0] = k->origin[0][0], hip[1] = k->origin[0][1];
}

void hw_osim_kinematics_row(const hw_osim_map *mp, const hw_walker_model *m, const hw_walker_sample *s,
                            double *out)
{
    const hw_skeleton *sk = &m->skel;
    hw_kin k;
    hw_kin_update(sk, s->q, s->qd, &k);
    double th = k.angle[0], hip[2];
    hip_position(mp, m, &k, hip);
    double ox = mp->scale * HW_OSIM_HIP_X, oy = mp->scale * HW_OSIM_HIP_Y;
    double px = hip[0] + cos(th) * ox - sin(th) * oy, py = hip[1] + sin(th) * ox + cos(th) * oy;
    for (int i = 0; i < mp->ncol; i++) {
        int l = mp->leg[i];
        switch (mp->kind[i]) {
        case K_TILT: out[i] = th / HW_DEG; break;
        case K_TX: out[i] = px; break;
        case K_TY: out[i] = py; break;
        case K_HIP: out[i] = s->angle[l][0] / HW_DEG; break;
        case K_KNEE: out[i] = -s->angle[l][1] / HW_DEG; break;
        case K_ANKLE: out[i] = s->angle[l][2] / HW_DEG; break;
        default: out[i] = 0; break;
        }
    }
}

void hw_osim_grf_row(const hw_osim_map *mp, const hw_walker_model *m, const hw_walker_sample *s, double *force,
                     double *point)
{
    const hw_skeleton *sk = &m->skel;
    hw_kin k;
    int have_kin = 0;
    for (int f = 0; f < mp->nfeet; f++) {
        int l = mp->foot_leg[f];
        double fx = s->grf[l][0], fy = s->grf[l][1], cx = s->cop[l];
        if (!isfinite(fx) || !isfinite(fy)) fx = fy = 0;
        if (!isfinite(cx)) {
            /* unloaded: the middle of heel and ball on the ground line, so the point never jumps away */
            fx = fy = 0;
            if (!have_kin) hw_kin_update(sk, s->q, s->qd, &k), have_kin = 1;
            double a[2], b[2], v[2];
            int h = mp->heel[l], bp = mp->ball[l];
            if (h >= 0 && bp >= 0) {
                hw_kin_point(sk, &k, sk->point[h].body, sk->point[h].r, a, v);
                hw_kin_point(sk, &k, sk->point[bp].body, sk->point[bp].r, b, v);
                cx = 0.5 * (a[0] + b[0]);
            } else cx = k.origin[0][0];
        }
        force[3 * f] = fx, force[3 * f + 1] = fy, force[3 * f + 2] = 0;
        point[3 * f] = cx, point[3 * f + 1] = 0;
        point[3 * f + 2] = (mp->side[f][0] == 'r' ? 1 : -1) * mp->scale * HW_OSIM_HIP_Z;
    }
}

int hw_walker_opensim_write(const char *dir, const hw_walker *w, char *err, size_t n)
{
    const hw_walker_model *m = w->m;
    hw_osim_map mp;
    int st = hw_osim_map_init(&mp, m, err, n);
    if (st) return st;
    int stride = (int)(STO_DT / (m->output_dt > 0 ? m->output_dt : STO_DT) + 0.5);
    if (stride < 1) stride = 1;
    int nrow = (w->nrec + stride - 1) / stride;
    size_t nf3 = (size_t)mp.nfeet * 3;
    double *mem = malloc(sizeof(double) * (size_t)nrow * (1 + (size_t)mp.ncol + 2 * nf3));
    if (!mem) return hw_errorf(err, n, HW_ERR_NOMEM, "OpenSim files: out of memory");
    double *t = mem, *q = t + nrow, *f = q + (size_t)nrow * (size_t)mp.ncol, *p = f + (size_t)nrow * nf3;
    for (int r = 0; r < nrow; r++) {
        const hw_walker_sample *s = &w->rec[r * stride];
        t[r] = s->t;
        hw_osim_kinematics_row(&mp, m, s, q + (size_t)r * (size_t)mp.ncol);
        hw_osim_grf_row(&mp, m, s, f + (size_t)r * nf3, p + (size_t)r * nf3);
    }
    char note[1200];
    snprintf(note, sizeof note,
             "Coordinates of OpenSim's gait10dof18musc model (and gait2392, SCONE models on it), from hillwalk "
             "model %s.\n"
             "Angles in degrees: knee_angle is flexion negative (minus the clinical knee flexion); hip_flexion "
             "flexion positive; ankle_angle dorsiflexion positive; pelvis_tilt is the trunk's world angle, "
             "backward positive; lumbar_extension 0 (rigid trunk).\n"
             "pelvis_tx and pelvis_ty (m) place the pelvis origin of the model scaled by %.4f (our thigh plus "
             "shank over the model's 0.826 m) so that its hip centres lie on ours: origin at the hip plus "
             "%.4f m forward and %.4f m up in the pelvis frame.\n"
             "Units are S.I. units (second, meters, Newtons, ...)\n",
             m->name, mp.scale, mp.scale * HW_OSIM_HIP_X, mp.scale * HW_OSIM_HIP_Y);
    for (char *c = note; *c; c++)
        if (*c == '=') *c = ':'; /* a model name may not put a key into the header */
    char path[2048];
    snprintf(path, sizeof path, "%s/kinematics.sto", dir);
    st = hw_opensim_write_table(path, "hillwalk kinematics", note, 1, nrow, t, mp.ncol, mp.name, q, err, n);
    if (!st) {
        snprintf(note, sizeof note,
                 "Ground reaction forces on each foot (N) in ground axes, x forward, y up, z right, applied at the "
                 "centre of pressure on the ground (m); z of the point is the scaled model's foot "
                 "(%.4f m, right positive); an unloaded foot has zero force at the middle of its heel and ball.\n"
                 "Torques are zero (planar forces at the centre of pressure). See external_loads.xml.\n",
                 mp.scale * HW_OSIM_HIP_Z);
        snprintf(path, sizeof path, "%s/grf.mot", dir);
        st = hw_opensim_write_grf(path, note, nrow, t, mp.nfeet, mp.side, f, p, NULL, err, n);
    }
    if (!st) {
        const char *body[2];
        for (int k = 0; k < mp.nfeet; k++) body[k] = mp.side[k][0] == 'r' ? "calcn_r" : "calcn_l";
        snprintf(path, sizeof path, "%s/external_loads.xml", dir);
        st = hw_opensim_write_external_loads(path, "grf.mot", mp.nfeet, mp.side, body, err, n);
    }
    free(mem);
    return st;
}
