/* hillwalk dds/ — a study's progress on a DDS domain (topic hillwalk/progress: reliable,
 * transient-local, keep-last 1 per study, so a monitor that joins late receives the latest).
 * Published from nsga2's per-generation callback; nsga2/ itself knows nothing of DDS. */
#ifndef HW_DDS_PROGRESS_H
#define HW_DDS_PROGRESS_H

#include <stddef.h>

#include "nsga2/nsga2.h"

typedef struct hw_progress hw_progress;

/* Join `domain` (< 0: the configuration's default) as study `study_id` (1..63 characters); after
 * the study, hw_progress_close keeps the last progress available linger_s more seconds.  0 and
 * *out, or HW_ERR_INVALID / HW_ERR_IO / HW_ERR_NOMEM with the reason. */
int hw_progress_open(hw_progress **out, int domain, const char *study_id, double linger_s,
                     char *err, size_t n);
/* Publish generation p: the feasible first front as (R, COT) points with R = r_sign * f[0] (the
 * study minimises -R: r_sign = -1; a plain problem: 1) and COT = f[1] (NaN with one objective),
 * the individual of best R, the hypervolume, evaluations, failures and `walkers`. 0 or HW_ERR_IO /
 * HW_ERR_NOMEM. */
int hw_progress_publish(hw_progress *pg, const hw_nsga2_progress *p, int walkers, double r_sign,
                        char *err, size_t n);
/* How a population's objectives and genes map to what is published: R = r_offset + r_scale *
 * f[r_obj] (r_obj < 0: NaN), COT = f[cot_obj] (cot_obj < 0: NaN); the best individual's decision vector is
 * x_map(x_ctx, genes, out) (NULL: the genes as they are). */
typedef struct hw_progress_map {
    int r_obj;
    double r_offset, r_scale;
    int cot_obj;
    void (*x_map)(void *x_ctx, const double *genes, double *out);
    void *x_ctx;
} hw_progress_map;
/* As hw_progress_publish, with the objectives mapped as m says. */
int hw_progress_publish_map(hw_progress *pg, const hw_nsga2_progress *p, int walkers,
                            const hw_progress_map *m, char *err, size_t n);
/* Wait (bounded, 2 s) for present readers to acknowledge, linger, leave the domain, free pg. */
void hw_progress_close(hw_progress *pg);

#endif
