/* hillwalk monitor — a live view of the walks and studies on a DDS domain (dds/monitor.h). */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "dds/monitor.h"

static const char USAGE[] =
    "hillwalk monitor [--duration S] [--csv FILE] [--domain N] [--summaries K] [--lines]\n"
    "                        [--http PORT]\n"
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
    "exit status: 0 stopped by time, count or signal; 1 DDS or --csv failure; 2 usage error\n";

int hw_cmd_monitor(int argc, char **argv)
{
    hw_monitor_config c = {.domain = -1, .out = stdout, .view = isatty(STDOUT_FILENO)};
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
    char err[512] = "";
    if (hw_monitor_run(&c, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk monitor: %s\n", err);
        return 1;
    }
    return 0;
}
