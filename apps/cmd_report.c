/* hillwalk report DIR [--beside DIR2 [--beside-name NAME]] — build DIR/report.html from a run folder:
 * summary.json as tables, every SVG figure of the folder, links to the CSV, .sto and .mot files, and
 * optionally another run's headline values beside this one's (report/report.c). */
#include <stdio.h>
#include <string.h>

#include "apps/cmds.h"
#include "report/report.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char *const USAGE =
    "hillwalk report DIR [--beside DIR2 [--beside-name NAME]]\n"
    "  writes DIR/report.html: summary.json as tables, every *.svg of DIR, links to its data files\n"
    "  --beside DIR2       also show run folder DIR2's headline values in a column beside DIR's,\n"
    "                      with a link to DIR2/report.html (make run: the thesis model beside GH2010)\n"
    "  --beside-name NAME  that column's title (default DIR2)\n";

int hw_cmd_report(int argc, char **argv)
{
    const char *cmd = "report", *dir = NULL, *beside = NULL, *beside_name = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (strcmp(argv[i], "--beside") == 0 || strcmp(argv[i], "--beside-name") == 0) {
            if (i + 1 >= argc) return hw_cmd_usage_error(cmd, USAGE, "%s needs a value", argv[i]);
            if (argv[i][8] == 0) beside = argv[++i];
            else beside_name = argv[++i];
            continue;
        }
        if (argv[i][0] == '-') return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", argv[i]);
        if (dir) return hw_cmd_usage_error(cmd, USAGE, "one folder expected, got '%s' and '%s'", dir, argv[i]);
        dir = argv[i];
    }
    if (!dir) return hw_cmd_usage_error(cmd, USAGE, "missing the run folder DIR");
    if (beside_name && !beside) return hw_cmd_usage_error(cmd, USAGE, "--beside-name without --beside");
    char err[512];
    int nsvg = 0;
    if (hw_report_build_beside(dir, beside, beside_name, &nsvg, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk report: %s\n", err);
        return 1;
    }
    printf("wrote %s/report.html (%d figure%s)\n", dir, nsvg, nsvg == 1 ? "" : "s");
    return 0;
}
