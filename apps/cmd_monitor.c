/* hillwalk monitor — a live view of the walks and studies on a DDS domain (dds/monitor.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "core/hw.h"
#include "dds/monitor.h"
#include "model/walker.h"

static const char USAGE[] =
    "hillwalk monitor [--duration S] [--csv FILE] [--domain N] [--summaries K] [--lines]\n"
    "                        [--http PORT] [--ros2 [--model FILE]]\n"
    "  a live view of what is on the DDS domain: each walk (simulate --live: time, distance,\n"
    "  speed, state machines, metabolic energy) and each study (generation, evaluations per\n"
    "  second, walkers, best R and COT, hypervolume)\n"
    "  --duration S   stop after S s of wall clock (default: until Ctrl-C / SIGTERM)\n"
    "  --csv FILE     record every sample received (kind,id,wall_s,...)\n"
    "  --domain N     DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n"
    "  --summaries K  stop after K run summaries\n"
    "  --lines        one line per event even on a terminal (the default when stdout is not one)\n"
    "  --http PORT    also serve a page on http://127.0.0.1:PORT/ (this machine only) that draws\n"
    "                 each walk's stick figure and each study's front, live; its data at\n"
    "                 /state.json\n"
    "  --ros2         republish every walk's live state received as ROS 2\n"
    "                 sensor_msgs/msg/JointState on /hillwalk/joint_states (DDS topic\n"
    "                 rt/hillwalk/joint_states), as simulate --live --ros2 does: for a walk\n"
    "                 published without --ros2 (frame_id = the run id)\n"
    "  --model FILE   with --ros2: the joints' names from this model (default\n"
    "                 DATA/models/gh2010.yaml); a walk with another number of joints gets q3, q4..\n"
    "exit status: 0 stopped by time, count or signal; 1 DDS or --csv failure; 2 usage error\n";

/* The joint names of the model at path (bodies 1.. of its skeleton) into names[HW_MAX_Q]; their
 * number, or -1 with the reason on stderr. */
static int joint_names(const char *path, char (*names)[HW_NAME_MAX])
{
    hw_walker_model *m = calloc(1, sizeof *m);
    char err[1024];
    if (!m || hw_walker_model_load(m, path, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk monitor: --ros2: %s\n", m ? err : "out of memory");
        free(m);
        return -1;
    }
    int nj = 0;
    for (int b = 1; b < m->skel.nb && nj < HW_MAX_Q; b++)
        snprintf(names[nj++], HW_NAME_MAX, "%s", m->skel.body[b].joint_name);
    free(m);
    return nj;
}

int hw_cmd_monitor(int argc, char **argv)
{
    hw_monitor_config c = {.domain = -1, .out = stdout, .view = isatty(STDOUT_FILENO)};
    const char *model = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (strcmp(a, "--csv") == 0 && has) {
            c.csv = argv[++i];
        } else if (strcmp(a, "--lines") == 0) {
            c.view = 0;
        } else if (strcmp(a, "--ros2") == 0) {
            c.ros2 = 1;
        } else if (strcmp(a, "--model") == 0 && has) {
            model = argv[++i];
        } else if (strcmp(a, "--duration") == 0 && has) {
            double v = 0;
            if (hw_cmd_parse_double(argv[++i], &v) != 0 || !(v > 0 && v <= 1e7))
                return hw_cmd_usage_error("monitor", USAGE,
                                          "--duration: expected 0 < S <= 1e7, got '%s'", argv[i]);
            c.duration = v;
        } else if (strcmp(a, "--http") == 0 && has) {
            long v = 0;
            if (hw_cmd_parse_long(argv[++i], 1, 65535, &v) != 0)
                return hw_cmd_usage_error("monitor", USAGE, "--http: expected a port 1..65535, got '%s'",
                                          argv[i]);
            c.http_port = (int)v;
        } else if ((strcmp(a, "--domain") == 0 || strcmp(a, "--summaries") == 0) && has) {
            long v = 0;
            const int dom = a[2] == 'd';
            if (hw_cmd_parse_long(argv[++i], dom ? 0 : 1, dom ? 230 : 1000000, &v) != 0)
                return hw_cmd_usage_error("monitor", USAGE, "%s: expected an integer %s, got '%s'",
                                          a, dom ? "0..230" : ">= 1", argv[i]);
            if (dom)
                c.domain = (int)v;
            else
                c.summaries = (int)v;
        } else {
            return hw_cmd_usage_error("monitor", USAGE, "unknown or incomplete option '%s'", a);
        }
    }
    if (model && !c.ros2)
        return hw_cmd_usage_error("monitor", USAGE, "--model names the joints for --ros2");
    char names[HW_MAX_Q][HW_NAME_MAX], model_buf[4200];
    const char *name_ptr[HW_MAX_Q];
    if (c.ros2) {
        const int nj = joint_names(model ? model : hw_data_path("models/gh2010.yaml", model_buf,
                                                                sizeof model_buf), names);
        if (nj < 0)
            return 1;
        for (int j = 0; j < nj; j++)
            name_ptr[j] = names[j];
        c.joint_names = name_ptr;
        c.njoint = nj;
    }
    char err[512] = "";
    if (hw_monitor_run(&c, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk monitor: %s\n", err);
        return 1;
    }
    return 0;
}
