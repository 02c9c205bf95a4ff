/* hillwalk — gait measures of a finished walker run: gait cycles (right touch-down to right
 * touch-down), strides, step length, cadence, the Pearson R of the mean cycle against a human
 * reference (Tables 3.3–3.4), GRF humps and the cost of transport.  Method in gait/gait.c. */
#ifndef HW_GAIT_GAIT_H
#define HW_GAIT_GAIT_H

#include <stddef.h>

#include "gait/refdata.h"
#include "model/walker.h"

#define HW_GAIT_POINTS 101

typedef struct hw_gait_summary {
    hw_walker_outcome outcome;
    double time;               /* s walked */
    double distance;           /* m, forward hip (HAT base) travel */
    double speed;              /* m/s, mean over the analysed strides (or distance/time) */
    double step_length;        /* m */
    double stride_time;        /* s */
    double cadence;            /* steps/min */
    int steps;                 /* touchdowns of either leg */
    int strides;               /* complete right-leg strides */
    int strides_used;          /* strides averaged (last ≤ 10) */
    int sequence_ok;           /* strides whose event sequence was swing→stance→ds→swing */
    double R_angle[3];         /* Pearson R model vs reference: hip, knee, ankle */
    double R_moment[3];
    double R_angle_mean, R_moment_mean;
    double grf_peak1, grf_peak2, grf_valley; /* vertical GRF of the right leg (BW): first (8–30 % of
                                                the cycle) and second (30–62 %) hump of the mean
                                                cycle and the valley between */
    double grf_impact;         /* largest vertical GRF in 0–8 % (heel/foot-flat impact), BW */
    double cot_metab;          /* metabolic energy / (m g distance) (net, Eq. 3.13) */
    double cot_mech;           /* positive CE work / (m g distance) */
    double e_metab, w_pos;     /* J over the run */
    /* mean ± SD gait cycles (right heel strike to right heel strike), right leg */
    double angle_mean[3][HW_GAIT_POINTS], angle_sd[3][HW_GAIT_POINTS]; /* deg */
    double moment_mean[3][HW_GAIT_POINTS], moment_sd[3][HW_GAIT_POINTS]; /* N·m/kg */
    double grf_mean[2][HW_GAIT_POINTS], grf_sd[2][HW_GAIT_POINTS];       /* BW */
    int have_ref;
    double ref_angle[3][HW_GAIT_POINTS], ref_moment[3][HW_GAIT_POINTS];
} hw_gait_summary;

/* The vertical GRF's double hump of a mean cycle fy (any unit): the touch-down impact (maximum over
 * 0–8 %), the first peak (8–30 %), the second (30–62 %) and the valley between them. */
void hw_gait_grf_humps(const double fy[HW_GAIT_POINTS], double *impact, double *peak1, double *valley,
                       double *peak2);

/* Gait measures from a finished run.  ref_csv: Winter-style reference (may be NULL: R are NaN). */
int hw_gait_summarise(const hw_walker *w, const char *ref_csv, hw_gait_summary *g, char *err,
                      size_t n);
/* The same with the reference already loaded (ref may be NULL: R are NaN; not kept), so that a
 * caller that loaded it once (simulate) does not read the file again.  hw_gait_summarise loads
 * ref_csv and calls this. */
int hw_gait_summarise_ref(const hw_walker *w, const hw_refdata *ref, hw_gait_summary *g,
                          char *err, size_t n);

/* The heel-strike times t0[i] → t1[i] of the strides the summary analysed (right leg; at most max;
 * the last block of well-formed strides, newest first): the count, or HW_ERR_NOMEM. */
int hw_gait_strides(const hw_walker *w, const hw_gait_summary *g, double *t0, double *t1, int max);

/* The soft joint limits' work (gait/limit_work.c): the record's limit power (model/walker.h
 * hw_walker_limit_power, the torque the dynamics applies at each output time) integrated by the
 * trapezoid rule, split exactly into its positive and negative parts, over the strides g analysed
 * (per stride), or over the whole run when g is NULL or has none (strides = 0: totals). */
typedef struct hw_limit_work {
    int strides;               /* strides integrated over (0: the whole run, totals) */
    double t0, t1;             /* the interval, s */
    int have[2][3];            /* leg 0/1, joint hip/knee/ankle has a soft limit */
    double pos[2][3], neg[2][3]; /* the limits' positive and negative work at the joint, J per stride */
    double net[2][3];          /* the joint's net work (every generalised force at it), J per stride */
    double absorbed;           /* −Σ neg over both legs and every joint, J per stride */
    double absorbed_max;       /* the largest −neg of one joint of one leg, J per stride */
} hw_limit_work;
/* 0 or HW_ERR_NOMEM. */
int hw_gait_limit_work(const hw_walker *w, const hw_gait_summary *g, hw_limit_work *lw);

#endif
