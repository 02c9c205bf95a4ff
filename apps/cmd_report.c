/* hillwalk report DIR — build DIR/report.html from a run folder: summary.json as tables, every SVG
 * figure of the folder, links to the CSV, .sto and .mot files (report/report.c). */
#include <stdio.h>
#include <string.h>

#include "apps/cmds.h"
#include "report/report.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char *const USAGE =
    "hillwalk report DIR\n"
    "  writes DIR/report.html: summary.json as tables, every *.svg of DIR, links to its data files\n";

int hw_cmd_report(int argc, char **argv)
{
    const char *cmd = "report", *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (argv[i][0] == '-') return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", argv[i]);
        if (dir) return hw_cmd_usage_error(cmd, USAGE, "one folder expected, got '%s' and '%s'", dir, argv[i]);
        dir = argv[i];
    }
    if (!dir) return hw_cmd_usage_error(cmd, USAGE, "missing the run folder DIR");
    char err[512];
    int nsvg = 0;
    if (hw_report_build(dir, &nsvg, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk report: %s\n", err);
        return 1;
    }
    printf("wrote %s/report.html (%d figure%s)\n", dir, nsvg, nsvg == 1 ? "" : "s");
    return 0;
}
