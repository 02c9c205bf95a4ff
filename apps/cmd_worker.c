/* hillwalk worker — evaluates a farm's tasks on a DDS domain until stopped (dds/farm.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/farm_kinds.h"
#include "dds/farm.h"

static const char USAGE[] =
    "hillwalk worker [--jobs J] [--domain N] [--duration-limit S] [--name NAME]\n"
    "  joins the DDS domain and evaluates the tasks of every study a master (nsga2 --farm,\n"
    "  optimize --farm, sweep --farm) runs there, until SIGTERM or Ctrl-C: the evaluations in\n"
    "  progress are then stopped and their tasks handed back to the master, which gives them to\n"
    "  other workers.  The master sends the study's content (for optimize and sweep: its files)\n"
    "  with its hash; a worker of another version or build, or whose reading of the content hashes\n"
    "  differently, refuses the study and the master shows why.\n"
    "  --jobs J            evaluations at once, each in its own process (default 1)\n"
    "  --domain N          DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n"
    "  --duration-limit S  stop after S s, as on SIGTERM (default: none)\n"
    "  --name NAME         the worker's name on the domain (default host:pid)\n"
    "  --test-hash-salt K  testing: fold K into the content hash (refuses every study)\n"
    "exit status: 0 stopped; 1 DDS failure; 2 usage error\n";

int hw_cmd_worker(int argc, char **argv)
{
    char prog[160];
    hw_farm_worker_def d = {.domain = -1, .jobs = 1, .program = hw_farm_program(prog, sizeof prog), .load = hw_farm_load};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (!v)
            return hw_cmd_usage_error("worker", USAGE, "unknown option '%s' or missing value", a);
        long l = 0;
        double s = 0;
        if (strcmp(a, "--jobs") == 0) {
            if (hw_cmd_parse_long(v, 1, 4096, &l) != 0)
                return hw_cmd_usage_error("worker", USAGE, "--jobs: expected 1..4096, got '%s'", v);
            d.jobs = (int)l;
        } else if (strcmp(a, "--domain") == 0) {
            if (hw_cmd_parse_long(v, 0, 230, &l) != 0)
                return hw_cmd_usage_error("worker", USAGE, "--domain: expected 0..230, got '%s'", v);
            d.domain = (int)l;
        } else if (strcmp(a, "--duration-limit") == 0) {
            if (hw_cmd_parse_double(v, &s) != 0 || !(s > 0 && s <= 1e9))
                return hw_cmd_usage_error("worker", USAGE, "--duration-limit: expected 0 < S <= 1e9, "
                                          "got '%s'", v);
            d.duration_limit = s;
        } else if (strcmp(a, "--name") == 0) {
            if (!v[0] || strlen(v) > 63)
                return hw_cmd_usage_error("worker", USAGE, "--name: expected 1 to 63 characters");
            d.name = v;
        } else if (strcmp(a, "--test-hash-salt") == 0) {
            if (hw_cmd_parse_long(v, 1, 0x7fffffffL, &l) != 0)
                return hw_cmd_usage_error("worker", USAGE, "--test-hash-salt: expected 1..2^31-1");
            d.hash_salt = (uint64_t)l;
        } else
            return hw_cmd_usage_error("worker", USAGE, "unknown option '%s'", a);
        i++;
    }
    setvbuf(stderr, NULL, _IOLBF, 0);
    char err[512] = "";
    if (hw_farm_worker_run(&d, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk worker: %s\n", err);
        return 1;
    }
    return 0;
}
