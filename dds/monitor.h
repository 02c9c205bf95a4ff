/* hillwalk dds/ — `hillwalk monitor`: what is on a DDS domain, live.
 *
 * Reads the live state of every walk (best-effort, latest sample per run), every run summary and
 * every study's progress (reliable, transient-local: a monitor that joins late receives the latest
 * of each).  On a terminal it redraws a table of walks (time, speed, state machines, metabolic
 * energy) and studies (generation, evaluations per second, walkers, best R and COT, hypervolume);
 * otherwise it prints one line per new run, per summary and per study generation.  --csv records
 * every sample received.  With http_port, a web page on 127.0.0.1 shows each walk's stick figure
 * and each study's front, fed from a JSON snapshot of the same tables (dds/http.h).  With ros2,
 * each live sample is also written as a ROS 2 JointState (dds/ros2.c), so that a walk published
 * without --ros2 can be plotted in ROS 2 tools.  SIGINT and SIGTERM end it cleanly (the signals are blocked and polled, so
 * no handler and no global state). */
#ifndef HW_DDS_MONITOR_H
#define HW_DDS_MONITOR_H

#include <stddef.h>
#include <stdio.h>

typedef struct hw_monitor_config {
    int domain;         /* DDS domain id, < 0 = the configuration's default */
    double duration;    /* s of wall clock, 0 = until a signal */
    const char *csv;    /* record every sample received here (NULL = none) */
    int summaries;      /* exit after this many run summaries (0 = never) */
    int view;           /* 1: redraw a terminal table; 0: line per event */
    FILE *out;          /* the view's stream */
    int http_port;      /* > 0: also serve the page and /state.json on 127.0.0.1:port (dds/http.h) */
    int ros2;           /* republish every live sample received as ROS 2 sensor_msgs/msg/JointState
                         * on rt/hillwalk/joint_states, as `simulate --live --ros2` writes it */
    const char *const *joint_names; /* with ros2: names of the joints q[3..] (a walk with another
                                     * number of joints gets q3, q4, ...) */
    int njoint;
} hw_monitor_config;

/* Watch until the duration, the summary count or a signal.  0, or HW_ERR_IO (DDS, the CSV file)
 * with the reason. */
int hw_monitor_run(const hw_monitor_config *c, char *err, size_t n);

#endif
