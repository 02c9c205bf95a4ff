/* hillwalk sweep — --farm: the map's walks evaluated on the `hillwalk worker` processes of a DDS
 * domain (content kind "sweep": apps/farm_sweep.c), optionally beside a local pool (--farm
 * --workers W).  Kept apart from apps/cmd_sweep.c, which passes unknown options here and calls open
 * and close around hw_sweep_run. */
#ifndef HW_APPS_SWEEP_DDS_H
#define HW_APPS_SWEEP_DDS_H

#include <stddef.h>
#include <stdio.h>

#include "apps/farm_kinds.h"
#include "nsga2/nsga2.h"
#include "study/sweep.h"

#define HW_SWEEP_DDS_USAGE_LINE \
    "                      [--farm [--farm-wait S] [--farm-deadline S] [--domain N]]\n"

#define HW_SWEEP_DDS_USAGE \
    "  --farm           walk the points on the `hillwalk worker` processes of the DDS domain (the\n" \
    "                   model, its includes, params and reference travel with the sweep: no\n" \
    "                   shared filesystem); with --workers W also on W local processes beside them\n" \
    "                   (0 = one per core; without --workers: none).  The same files whether\n" \
    "                   workers join, leave or are killed\n" \
    "  --farm-wait S    with --farm: fail when no worker has been live for S s (default 60)\n" \
    "  --farm-deadline S  with --farm: a walk without a result after S s stalls its worker and is\n" \
    "                   retried alone; past S again it fails (default none)\n" \
    "  --domain N       DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n"

typedef struct hw_farm hw_farm;

typedef struct hw_sweep_dds {
    int farm;
    long domain; /* -1: the configuration's */
    double farm_wait, deadline;
    /* while open */
    char id[64];
    char *content;
    hw_farm *f;
    hw_nsga2_evaluator ev;
    hw_nsga2_pool *pool; /* --farm --workers W: the local pool beside the farm */
    hw_nsga2_evaluator local;
    hw_sweep_eval lev;
    int lev_init;
} hw_sweep_dds;

/* Defaults: no farm, domain -1, wait 60 s, no deadline. */
void hw_sweep_dds_init(hw_sweep_dds *d);
/* Option a (with its value v, NULL if none): 0 not a DDS option, 1 a flag, 2 an option and its
 * value, -1 a bad value (a usage message written into msg). */
int hw_sweep_dds_option(hw_sweep_dds *d, const char *a, const char *v, char *msg, size_t n);
/* Before the sweep: pack the content (fd: the files as loaded; fd->axes set up against base), with
 * local_workers >= 0 fork a local pool of that many processes (0: one per core) evaluating over
 * base and ref, join the domain and set o->evaluator.  0, or nonzero with the reason. */
int hw_sweep_dds_open(hw_sweep_dds *d, const hw_farm_sweep_def *fd, const hw_walker_model *base,
                      const struct hw_refdata *ref, int local_workers, hw_sweep_opts *o, char *err,
                      size_t n);
/* After the sweep: the farm's counters on log (NULL: none), leave the domain. */
void hw_sweep_dds_close(hw_sweep_dds *d, FILE *log);

#endif
