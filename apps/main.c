/* hillwalk — command-line entry point: dispatches to the subcommands of apps/cmds.h.
 *
 * Built twice (Makefile): as hillwalk-dds, linked dynamically with dds/ (Cyclone DDS,
 * libmicrohttpd), and with HW_DDS_EXEC as hillwalk, linked without them (apps/nodds/dds_absent.c)
 * and statically when it can be, which starts without loading the DDS stack (or anything) and hands
 * every command line that needs DDS to hillwalk-dds in its own folder (apps/nodds/handover.c:
 * execv, same arguments, same process); `fit` goes there too, for NLopt (hw_cmd_fit in
 * handover.c). */
#include <stdio.h>
#include <string.h>
#include "apps/cmds.h"
#ifdef HW_DDS_EXEC
#include "apps/nodds/handover.h"
#endif
#include "core/build.h"

typedef struct command {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"simulate", hw_cmd_simulate, "forward-dynamics walking simulation of a model (Chapter 3, GH2010)"},
    {"passive", hw_cmd_passive, "passive dynamics of the 7-segment skeleton on a simple ground"},
    {"fit", hw_cmd_fit, "kinematically clamped model fitted to gait data (Chapter 2)"},
    {"energetics", hw_cmd_energetics, "single Hill MTU energetics vs series stiffness (Appendix B)"},
    {"nsga2", hw_cmd_nsga2, "run NSGA-II on a benchmark problem (ZDT, DTLZ, constrained)"},
    {"optimize", hw_cmd_optimize, "NSGA-II study over the parameters of a walker model (Chapter 3)"},
    {"worker", hw_cmd_worker, "evaluate a farm's tasks on a DDS domain (nsga2, optimize, sweep --farm)"},
    {"monitor", hw_cmd_monitor, "live view of simulations and optimisations on a DDS domain"},
    {"sweep", hw_cmd_sweep, "robustness map: walks over a grid or random samples of up to four parameters"},
    {"precision", hw_cmd_precision, "work-precision diagrams: solver settings over a tolerance ladder"},
    {"robust", hw_cmd_robust, "robustness check: perturbed copies of a walker, and tighter tolerances"},
    {"report", hw_cmd_report, "gather a run folder into report.html"},
    {"verify", hw_cmd_verify, "re-run the shipped reference cases and compare their hashes (bit for bit)"},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: hillwalk <command> [options]\n\ncommands:\n");
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-11s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "  %-11s %s\n", "help", "this list; `hillwalk <command> --help` for a command's options");
    fprintf(f, "  %-11s %s\n", "--version", "version, git revision, compiler, libraries, CPU");
    fprintf(f, "\nDATA in the options' defaults is the shipped data folder: $HILLWALK_DATA if set, else\n"
               "the data/ folder next to the executable (or its parent: a build tree), else the\n"
               "installed share/hillwalk (make install PREFIX=...).\n");
}

static void version(void)
{
    hw_build_info b;
    hw_build_info_get(&b);
    char data[4200];
    printf("hillwalk %s (git %s)\n", b.version, b.git_rev);
    printf("compiler:    %s\ncflags:      %s\n", b.compiler, b.cflags);
    printf("sundials:    %s\nsuitesparse: %s\n", b.sundials, b.suitesparse);
    printf("cpu:         %s\nos:          %s\n", b.cpu, b.os);
    printf("data:        %s\n", hw_data_path("", data, sizeof data));
}

#ifdef HW_DDS_EXEC
/* What of the command line needs DDS, or NULL: the commands worker and monitor, and the options
 * --live and --farm of any command (a value spelt so only costs the hand-over: hillwalk-dds runs
 * every command alike). */
static const char *needs_dds(int argc, char **argv)
{
    if (strcmp(argv[1], "worker") == 0 || strcmp(argv[1], "monitor") == 0)
        return argv[1];
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--live") == 0 || strcmp(argv[i], "--farm") == 0)
            return argv[i];
    return NULL;
}
#endif

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
#ifdef HW_DDS_EXEC
    const char *dds = needs_dds(argc, argv);
    if (dds != NULL)
        return hw_handover(dds, "DDS", argv);
#endif
    if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        version();
        return 0;
    }
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(cmd, commands[i].name) == 0)
            return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "hillwalk: unknown command '%s'\n\n", cmd);
    usage(stderr);
    return 2;
}
