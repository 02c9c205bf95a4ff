/* hillwalk CLI — the dds/ interface in the program without DDS (build/hillwalk).
 *
 * The program users run is linked without Cyclone DDS and libmicrohttpd, whose dynamic linking
 * (OpenSSL, GnuTLS, iceoryx, libstdc++) would cost every start several milliseconds; apps/main.c
 * hands any command line that needs DDS (`worker`, `monitor`, `--live`, `--farm`) to hillwalk-dds
 * beside it, the same program linked with dds/.  These definitions satisfy the references of
 * apps/ in the program without DDS: reached only when that hand-over missed a command line, they
 * refuse with a message and leave nothing to free. */
#include <stdio.h>
#include <string.h>

#include "core/hw.h"
#include "dds/farm.h"
#include "dds/live.h"
#include "dds/monitor.h"
#include "dds/progress.h"

static int absent(char *err, size_t n)
{
    if (err && n)
        snprintf(err, n, "this hillwalk has no DDS: run hillwalk-dds (built beside it) instead");
    return HW_ERR_INVALID;
}

int hw_live_open(hw_live **out, const hw_live_config *c, char *err, size_t n)
{
    (void)c;
    *out = NULL;
    return absent(err, n);
}
const char *hw_live_run_id(const hw_live *l)
{
    (void)l;
    return "";
}
int hw_live_wait_reader(hw_live *l)
{
    (void)l;
    return 0;
}
void hw_live_attach(hw_live *l, hw_walker *w)
{
    (void)l;
    (void)w;
}
void hw_live_publish(hw_live *l, const hw_walker *w, const hw_walker_sample *s, const double *y)
{
    (void)l;
    (void)w;
    (void)s;
    (void)y;
}
long hw_live_published(hw_live *l)
{
    (void)l;
    return 0;
}
long hw_live_failed(hw_live *l)
{
    (void)l;
    return 0;
}
long hw_live_dropped(hw_live *l)
{
    (void)l;
    return 0;
}
double hw_live_writer_cpu(hw_live *l)
{
    (void)l;
    return -1.0;
}
int hw_live_publish_summary(hw_live *l, const hw_walker *w, const hw_gait_summary *g, char *err,
                            size_t n)
{
    (void)l;
    (void)w;
    (void)g;
    return absent(err, n);
}
void hw_live_close(hw_live *l)
{
    (void)l;
}

int hw_farm_open(hw_farm **out, const hw_farm_def *def, const hw_nsga2_problem *prob, char *err,
                 size_t n)
{
    (void)def;
    (void)prob;
    *out = NULL;
    return absent(err, n);
}
/* an evaluator whose every batch fails (never reached: hw_farm_open refused) */
static int no_batch(void *ctx, const hw_nsga2_problem *prob, int n, const double *x, double *f,
                    double *g, int *status)
{
    (void)ctx;
    (void)prob;
    (void)n;
    (void)x;
    (void)f;
    (void)g;
    (void)status;
    return HW_ERR_INVALID;
}
hw_nsga2_evaluator hw_farm_evaluator(hw_farm *f)
{
    hw_nsga2_evaluator e = {no_batch, f};
    return e;
}
int hw_farm_slots(const hw_farm *f)
{
    (void)f;
    return 0;
}
hw_farm_stats hw_farm_get_stats(const hw_farm *f)
{
    hw_farm_stats s;
    memset(&s, 0, sizeof s);
    (void)f;
    return s;
}
void hw_farm_log_stats(const hw_farm *f, FILE *log, const char *who)
{
    (void)f;
    (void)log;
    (void)who;
}
void hw_farm_close(hw_farm **f)
{
    if (f)
        *f = NULL;
}
int hw_farm_worker_run(const hw_farm_worker_def *def, char *err, size_t n)
{
    (void)def;
    return absent(err, n);
}

int hw_monitor_run(const hw_monitor_config *c, char *err, size_t n)
{
    (void)c;
    return absent(err, n);
}

int hw_progress_open(hw_progress **out, int domain, const char *study_id, double linger_s,
                     char *err, size_t n)
{
    (void)domain;
    (void)study_id;
    (void)linger_s;
    *out = NULL;
    return absent(err, n);
}
int hw_progress_publish(hw_progress *pg, const hw_nsga2_progress *p, int walkers, double r_sign,
                        char *err, size_t n)
{
    (void)pg;
    (void)p;
    (void)walkers;
    (void)r_sign;
    return absent(err, n);
}
int hw_progress_publish_map(hw_progress *pg, const hw_nsga2_progress *p, int walkers,
                            const hw_progress_map *m, char *err, size_t n)
{
    (void)pg;
    (void)p;
    (void)walkers;
    (void)m;
    return absent(err, n);
}
void hw_progress_close(hw_progress *pg)
{
    (void)pg;
}
