/* hillwalk dds/ — the live publisher of a walk: its state at a fixed rate while it runs and its
 * summary when it ends, on a DDS domain (topics and QoS in dds/hillwalk.idl).
 *
 * The state goes out best-effort, keep-last, volatile.  The walker's output-time observer
 * (hw_walker.observer) only copies a due sample into a queue of 256 and never waits (a full queue
 * drops the sample, counted); a writer thread of the publisher hands the queue to DDS, whose
 * best-effort write never waits for a reader, so a slow or absent monitor cannot slow the run.  The rate counts samples per second of simulated time (the walk may run 100 times faster
 * than real time): at rate HZ the samples are the output times at or after k / HZ, k = 0, 1, ...
 * The summary goes out reliable and transient-local: a monitor present at the end receives it (the
 * close waits for its acknowledgement, bounded), and one that joins while the publisher lingers
 * receives it as the latest. */
#ifndef HW_DDS_LIVE_H
#define HW_DDS_LIVE_H

#include <stddef.h>

#include "gait/gait.h"
#include "model/walker.h"

typedef struct hw_live hw_live;

typedef struct hw_live_config {
    int domain;           /* DDS domain id, < 0 = the configuration's default */
    double rate_hz;       /* samples per simulated second, > 0 (default 100) */
    const char *run_id;   /* key of the run's samples (<= 63 characters); NULL = host:pid */
    const char *model;    /* model file named in the summary (may be NULL) */
    double wait_s;        /* before the run: wait up to this long for a live reader (0 = none) */
    double linger_s;      /* after the summary: keep it available to late readers this long */
    int ros2;             /* also publish the joint coordinates as ROS 2 sensor_msgs/msg/JointState
                           * on rt/hillwalk/joint_states (dds/ros2_msgs.idl) */
} hw_live_config;

/* Defaults: domain -1, 100 Hz, no wait, no linger (inline: the program without DDS,
 * apps/nodds/dds_absent.c, parses the same options). */
static inline hw_live_config hw_live_default_config(void)
{
    hw_live_config c = {.domain = -1, .rate_hz = 100.0};
    return c;
}

/* Join the domain and create the writers.  0 and *out, or HW_ERR_INVALID (bad configuration) /
 * HW_ERR_IO (DDS) / HW_ERR_NOMEM with the reason. */
int hw_live_open(hw_live **out, const hw_live_config *c, char *err, size_t n);
/* The run's id as published. */
const char *hw_live_run_id(const hw_live *l);
/* Wait up to the configured wait_s for a live reader; 1 if one matched, 0 if not. */
int hw_live_wait_reader(hw_live *l);
/* Make l the observer of w (between hw_walker_init and hw_walker_run). */
void hw_live_attach(hw_live *l, hw_walker *w);
/* Queue one sample for publishing now, whatever the rate (the observer calls this when a sample is
 * due); never waits. */
void hw_live_publish(hw_live *l, const hw_walker *w, const hw_walker_sample *s, const double *y);
/* Samples written so far and writes that failed (both after the queue has drained, waiting up to
 * 2 s), and samples dropped because the queue was full. */
long hw_live_published(hw_live *l);
long hw_live_failed(hw_live *l);
long hw_live_dropped(hw_live *l);
/* CPU time the writer thread has used, s (-1 if unknown). */
double hw_live_writer_cpu(hw_live *l);
/* Publish the run's summary (reliable, transient-local).  0 or HW_ERR_IO. */
int hw_live_publish_summary(hw_live *l, const hw_walker *w, const hw_gait_summary *g, char *err,
                            size_t n);
/* Wait (bounded, 2 s) for present readers to acknowledge the summary, linger as configured, leave
 * the domain and free l (NULL is accepted). */
void hw_live_close(hw_live *l);

#endif
