/* hillwalk optimize — its DDS options: --farm (evaluations on the `hillwalk worker` processes of a
 * DDS domain, content kind "study": apps/farm_study.c) and --live (the study's progress on the
 * domain after each generation, for `hillwalk monitor`).  Kept apart from apps/cmd_optimize.c, which
 * passes unknown options here and calls open and close around the study. */
#ifndef HW_APPS_OPTIMIZE_DDS_H
#define HW_APPS_OPTIMIZE_DDS_H

#include <stddef.h>
#include <stdio.h>

#include "nsga2/nsga2.h"
#include "study/study.h"

#define HW_OPTIMIZE_DDS_USAGE_LINE \
    "                         [--live [--live-linger S]] [--farm [--farm-wait S] [--farm-deadline S]]\n" \
    "                         [--domain N] [--study-id ID]\n"

#define HW_OPTIMIZE_DDS_USAGE \
    "  --live           publish the study's progress on DDS after each generation (reliable,\n" \
    "                   transient-local: `hillwalk monitor`): generation, evaluations, walkers,\n" \
    "                   the front as (R, COT), hypervolume, the best-R individual's parameters\n" \
    "  --live-linger S  keep the last generation available to late monitors S s (default 0)\n" \
    "  --farm           evaluate on the `hillwalk worker` processes of the DDS domain instead of\n" \
    "                   the local pool (the study's files travel with it: no shared filesystem;\n" \
    "                   same front as a serial run whether workers join, leave or are killed)\n" \
    "  --farm-wait S    with --farm: fail when no worker has been live for S s (default 60)\n" \
    "  --farm-deadline S  with --farm: a task without a result after S s stalls its worker and\n" \
    "                   is retried alone; past S again it fails (default with --timeout T:\n" \
    "                   2 T + 10, else none)\n" \
    "  --domain N       DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n" \
    "  --study-id ID    the study's key on the domain, 1..50 characters (default\n" \
    "                   optimize-NAME-pid; -pN added for participant N)\n"

typedef struct hw_farm hw_farm;
typedef struct hw_progress hw_progress;

typedef struct hw_optimize_dds {
    int farm, live;
    long domain; /* -1: the configuration's */
    const char *study_id;
    double farm_wait, deadline, linger;
    /* while open */
    const hw_study *s;
    int workers; /* local evaluation processes (for the progress' walkers) */
    char id[64];
    char *content;
    hw_farm *f;
    hw_progress *pg;
    hw_nsga2_evaluator ev;
    /* --farm with --workers: the local pool beside the farm and the study it evaluates */
    hw_nsga2_pool *pool;
    hw_nsga2_evaluator local;
    hw_study_eval lev;
    int lev_init;
    int r_obj, cot_obj;
} hw_optimize_dds;

/* Defaults: no farm, no live, domain -1. */
void hw_optimize_dds_init(hw_optimize_dds *d);
/* Option a (with its value v, NULL if none): 0 not a DDS option, 1 a flag, 2 an option and its
 * value, -1 a bad value (a usage message written into msg). */
int hw_optimize_dds_option(hw_optimize_dds *d, const char *a, const char *v, char *msg, size_t n);
/* Before the study: join the domain as the options say and plug the farm's evaluator and the
 * progress publisher into def (timeout: --timeout, also the workers' per evaluation).  With --farm
 * and def->workers != 0, a local pool of that many processes (< 0: one per core) evaluates beside
 * the workers.  0, or nonzero with the reason. */
int hw_optimize_dds_open(hw_optimize_dds *d, const hw_study *s, hw_study_run_def *def,
                         double timeout, char *err, size_t n);
/* After the study: the farm's counters on log (NULL: none), leave the domain. */
void hw_optimize_dds_close(hw_optimize_dds *d, FILE *log);

#endif
