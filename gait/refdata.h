/* hillwalk — human gait-cycle reference data (joint angles, moments, GRF) and the study participants.
 * The anthropometric scaling from a participant's measures is in model/anthro.h.
 *
 * File format ("hillwalk-refdata 1", documented in data/reference/README.md): a CSV file with
 *   #! hillwalk-refdata 1                         (required first directive)
 *   #! units angle=deg moment=Nm/kg power=W/kg grf=N/kg   (required; angle deg|rad, moment Nm/kg,
 *                                                   power W/kg, grf N/kg|BW)
 *   #! meta stride_time_s=1.1396 speed_m_per_s=1.325 source=...   (optional)
 *   # free comments
 *   percent,hip_angle,knee_angle,ankle_angle,hip_moment,knee_moment,ankle_moment[,optional...]
 * Required columns: percent (gait cycle 0..100, strictly increasing, first 0, last <= 100) and the
 * six angle/moment columns.  Optional: hip_power, knee_power, ankle_power, grf_x, grf_y, and "<col>_sd"
 * for any data column.  Signs (ARCHITECTURE.md): hip flexion +, knee flexion +, ankle dorsiflexion +;
 * internal moments hip extensor +, knee extensor +, ankle plantarflexor +; GRF forward +, up +
 * (one leg, the leg whose heel strike starts the cycle).
 *
 * Loaded data are resampled to HW_REF_N = 101 points (0, 1, .., 100 %; point 100 equals point 0, the
 * cycle is periodic) by periodic monotone-free cubic Hermite (Catmull–Rom with non-uniform spacing),
 * and stored in SI per kilogram: rad, N·m/kg, W/kg, N/kg.  Loaders never print; errors are
 * "file:line: column C (name): what is wrong, what was expected" in a caller buffer. */
#ifndef HW_GAIT_REFDATA_H
#define HW_GAIT_REFDATA_H

#include <stddef.h>

#include "core/hw.h"

#define HW_REF_N 101 /* samples per gait cycle, 0..100 % */

/* Data columns (percent is not one of them). */
typedef enum hw_ref_col {
    HW_REF_HIP_ANGLE = 0,
    HW_REF_KNEE_ANGLE,
    HW_REF_ANKLE_ANGLE,
    HW_REF_HIP_MOMENT,
    HW_REF_KNEE_MOMENT,
    HW_REF_ANKLE_MOMENT,
    HW_REF_HIP_POWER,
    HW_REF_KNEE_POWER,
    HW_REF_ANKLE_POWER,
    HW_REF_GRF_X,
    HW_REF_GRF_Y,
    HW_REF_NCOL
} hw_ref_col;

/* Reference gait cycle (per kg of body mass).  v[c][i] valid if bit c of `has` is set; sd likewise
 * with has_sd.  stride_time and speed are 0 when the file does not give them. */
typedef struct hw_refdata {
    double v[HW_REF_NCOL][HW_REF_N];  /* rad, N·m/kg, W/kg, N/kg */
    double sd[HW_REF_NCOL][HW_REF_N]; /* same units */
    unsigned has, has_sd;             /* bit masks over hw_ref_col */
    double stride_time;               /* s */
    double speed;                     /* m/s */
    int nrows;                        /* data rows in the file */
    char source[160];                 /* meta source=..., or the file name */
} hw_refdata;

/* Column name as written in files ("hip_angle", ...); NULL if out of range. */
const char *hw_refdata_col_name(int col);

/* Parse a reference file / an in-memory text (name used in messages).  Returns 0, HW_ERR_IO,
 * HW_ERR_PARSE (format, unknown/missing column, units marker, order of percent), or
 * HW_ERR_NONFINITE (NaN/inf); err gets "name:line: column C (col): ...". */
int hw_refdata_load(hw_refdata *r, const char *path, char *err, size_t n);
int hw_refdata_parse(hw_refdata *r, const char *text, const char *name, char *err, size_t n);

/* The other leg's curve: out[i] = v[col][(i + 50) mod 100] (shift by 50 % of the cycle). */
void hw_refdata_other_leg(const hw_refdata *r, int col, double out[HW_REF_N]);

/* Periodic derivative d/d(percent) of a 101-point cycle (central differences on 0..99, out[100] =
 * out[0]); units per percent of the cycle. */
void hw_refdata_dpercent(const double in[HW_REF_N], double out[HW_REF_N]);

/* A short name of a data set for legends and prose: "Surname YYYY" from a source such as
 * "Winter DA (1991) Biomechanics ..." (its first word and the first year 1900..2099 in it), else
 * the source up to its first ',' (at most 40 characters; a path: its file name).  Never empty. */
void hw_refdata_label(const char *source, char *out, size_t n);

/* Check the file's joint powers against its moments and angles: the power of an internal moment in
 * this convention is P = −M·dθ/dt at every joint (extensor / plantarflexor moment against flexion /
 * dorsiflexion velocity).  For each joint with angle, moment and power, corr[j] (may be NULL) gets
 * the correlation over the cycle of the file's power with −M·dθ/d(percent) (NaN: not checked); a
 * correlation below 0.5 means a sign (or a column) is wrong, and when the file gives a stride time
 * the powers' size must also match it within 25 %.  Each contradiction is one line in msg[n]
 * ("knee: ..."), naming the columns to check; returns how many joints contradict (0 also when no
 * power column is present). */
int hw_refdata_check_powers(const hw_refdata *r, double corr[3], char *msg, size_t n);

/* ---- participants (thesis Table A.1) ---------------------------------------------------------- */

typedef struct hw_participant {
    int id;            /* 1-based */
    double mass;       /* kg */
    double speed;      /* self-selected walking speed, m/s */
    double cm_height;  /* standing whole-body centre-of-mass height, m */
    double leg_length; /* ground to hip joint standing, m */
} hw_participant;

#define HW_MAX_PARTICIPANTS 32

/* Read data/participants.csv (header participant,mass_kg,speed_m_per_s,cm_height_m,leg_length_m;
 * '#' comments).  Fills p[0..*count).  Errors "file:line: ...". */
int hw_refdata_participants_load(const char *path, hw_participant *p, int max, int *count,
                                 char *err, size_t n);

#endif
