/* hillwalk — the thesis's Appendix B study: metabolic cost of one Hill MTU with enforced force and
 * length versus its series-elastic stiffness. */
#ifndef HW_STUDY_APPENDIX_B_H
#define HW_STUDY_APPENDIX_B_H

#include "muscle/muscle.h"

/* Thesis Appendix B: the MTU length change x(t) and force F(t) = k'·x(t) are enforced; with a linear
 * SEE of stiffness k the CE follows exactly: l_CE = l_opt + (1 − k'/k)·x, v_CE = (1 − k'/k)·ẋ, and the
 * activation needed is a = (F/f_v − F_PE)/(Fmax·f_l) (Eq. 3.1; F_PE = 0 by default: Fig. B-1 has only
 * CE and SEE).  The cost is ∫ Ė dt/(Fmax·v_max) over one cycle (s). */
typedef struct hw_appendix_b_config {
    hw_hill_params p;  /* Table B.1: w 0.56, c ln 0.05, N 1.8, K 5, l_opt 0.1 m, v_max 6 l_opt/s;
                          Fmax 1000 N (the normalised Minetti cost does not depend on it); PE, BE off */
    double T;          /* cycle, s (1) */
    double amp;        /* peak length change, m (l_opt: "stretch at first to l_opt") */
    double force;      /* peak force k'·amp as a fraction of Fmax (0.1; the cost scales with it) */
    int nt;            /* midpoint-rule samples per cycle (4000) */
    hw_metab_kind metab;
} hw_appendix_b_config;

typedef struct hw_appendix_b_result {
    double cost;                 /* ∫ Ė dt / (Fmax·v_max), s */
    double energy;               /* ∫ Ė dt, J */
    int feasible;                /* 1: a ≤ 1 and v_CE > −v_max wherever the force is positive */
    double a_max;                /* largest required activation (> 1 means the task is infeasible) */
    double l_ce_min, l_ce_max;   /* m */
    double v_ce_min, v_ce_max;   /* m/s */
} hw_appendix_b_result;

/* The Appendix B set-up (Table B.1: N 1.8, K 5, w 0.56, c = ln 0.05; l_opt 0.1 m, v_max 6 l_opt/s,
 * Fmax 1000 N, linear SE, no PE/BE; T 1 s, amplitude 0.1 m, peak force 0.1 Fmax, 4000 samples,
 * Minetti metabolics).  Returned by value; the caller changes fields before use. */
hw_appendix_b_config hw_appendix_b_default(void);
/* Input `input` (0, 1, 2: peak at T/4, T/2, 3T/4): x(t) rises as a half cosine from 0 to amp at the
 * peak time t_p and returns as a half cosine to 0 at T (C¹, zero speed at 0, t_p and T; the mean of x
 * is amp/2 for every input, which is why the thesis finds one common value at k = k').  x in m, xd m/s. */
void hw_appendix_b_input(const hw_appendix_b_config *c, int input, double t, double *x, double *xd);
/* Cost of one cycle at stiffness ratio k/k' (> 0).  Returns 0 or HW_ERR_INVALID. */
int hw_appendix_b_cost(const hw_appendix_b_config *c, int input, double k_ratio, hw_appendix_b_result *r);
/* Local minima of the cost over k/k' ∈ [lo, hi]: grid of n points, each interior grid minimum
 * refined by golden-section search to 1e-6.  Writes up to max minima (ascending k/k'); returns the
 * count or a negative status. */
int hw_appendix_b_minima(const hw_appendix_b_config *c, int input, double lo, double hi, int n,
                         double *k_min, double *cost_min, int max);

/* ---- the study: the three inputs over a range of stiffness ratios ----------------------------- */

#define HW_APPENDIX_B_NIN 3     /* inputs: peak at T/4, T/2, 3T/4 */
#define HW_APPENDIX_B_MAX_MIN 4 /* local minima kept per input */

typedef struct hw_appendix_b_sweep {
    int n;                                  /* stiffness ratios */
    double lo, hi;                          /* k/k' range */
    double *k;                              /* (n) k/k', evenly spaced on [lo, hi] */
    double *cost[HW_APPENDIX_B_NIN];        /* (n) cost per input, s */
    double *a_max[HW_APPENDIX_B_NIN];       /* (n) largest required activation per input */
    double cost_k1[HW_APPENDIX_B_NIN];      /* cost at k = k', s */
    double a_worst;                         /* largest a_max over the sweep (> 1: infeasible) */
    int nmin[HW_APPENDIX_B_NIN];            /* local minima found per input (at most MAX_MIN kept) */
    double k_min[HW_APPENDIX_B_NIN][HW_APPENDIX_B_MAX_MIN];
    double cost_min[HW_APPENDIX_B_NIN][HW_APPENDIX_B_MAX_MIN];
} hw_appendix_b_sweep;

/* Cost curves of the three inputs at n >= 3 stiffness ratios on [lo, hi] (0 < lo < 1 < hi), their
 * cost at k = k' and their local minima (hw_appendix_b_minima on the same grid).  *s is caller
 * storage; the curves are allocated (hw_appendix_b_sweep_deinit frees them, also after a failure).
 * 0, HW_ERR_NOMEM, or HW_ERR_INVALID (the CE would have to shorten faster than v_max). */
int hw_appendix_b_sweep_run(hw_appendix_b_sweep *s, const hw_appendix_b_config *c, double lo,
                            double hi, int n);
void hw_appendix_b_sweep_deinit(hw_appendix_b_sweep *s);

/* ---- a sampled trajectory (thesis §3.4, Table 3.10: each clutch re-modelled as a Hill CE) ----- */

/* One period of an MTU's length change and force, sampled at the n uniform times t_i = i·T/n
 * (periodic: sample n would be sample 0).  x: length change of the MTU, m (lengthening +), from the
 * length at which the series element is slack with the CE at l_opt; F: MTU force, N (≥ 0).  A clutch
 * is this with x = its stretch while engaged and F = k'·x (Eq. B.1 with k' the clutch's spring). */
typedef struct hw_appendix_b_traj {
    int n;              /* samples (≥ 3) */
    double T;           /* period, s (> 0) */
    const double *x;    /* (n) m */
    const double *F;    /* (n) N */
} hw_appendix_b_traj;

/* The Appendix B procedure on a sampled trajectory with a linear SEE of stiffness k (N/m, > 0):
 * l_CE = l_opt + x − F/k, v_CE = ẋ − Ḟ/k with ẋ, Ḟ by periodic central differences, a from Eq. 3.1
 * as hw_appendix_b_cost (a = 0 where F = 0), the cost ∫ Ė dt by the periodic rectangle rule (the
 * trapezoid rule of a periodic function).  Uses c->p and c->metab only.  An infeasible sample (a > 1,
 * or F > 0 with the CE shortening at v_max or faster) leaves r->feasible 0 (its rate is taken at
 * a = 1, or not at all beyond v_max).  0 or HW_ERR_INVALID (n < 3, T ≤ 0, k ≤ 0, F < 0, non-finite). */
int hw_appendix_b_traj_cost(const hw_appendix_b_config *c, const hw_appendix_b_traj *tr, double k,
                            hw_appendix_b_result *r);
/* The feasible stiffness of least cost in [lo, hi] (N/m, 0 < lo < hi): n ≥ 3 evenly spaced grid
 * points, the best feasible one refined by golden-section search between its neighbours to
 * (hi − lo)·1e-7.  *k_best and *r (its result).  0, HW_ERR_NOTFOUND (no feasible grid point) or
 * HW_ERR_INVALID. */
int hw_appendix_b_traj_best(const hw_appendix_b_config *c, const hw_appendix_b_traj *tr, double lo,
                            double hi, int n, double *k_best, hw_appendix_b_result *r);

#endif
