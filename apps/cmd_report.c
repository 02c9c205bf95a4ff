/* hillwalk report DIR [--beside DIR2 [--beside-name NAME]] — build DIR/report.html from a run folder:
 * summary.json as tables, every SVG figure of the folder, links to the CSV, .sto and .mot files, and
 * optionally another run's headline values beside this one's (report/report.c).
 * hillwalk report --participants DIR — Tables 3.2–3.6 over the participants' studies DIR/pN
 * (report/ch3_all.c), e.g. after studies of single participants with their own budgets. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "apps/cmds.h"
#include "gait/refdata.h"
#include "report/ch3_out.h"
#include "report/report.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char *const USAGE =
    "hillwalk report DIR [--beside DIR2 [--beside-name NAME]] | --participants DIR\n"
    "  writes DIR/report.html: summary.json as tables, every *.svg of DIR, links to its data files\n"
    "  --beside DIR2       also show run folder DIR2's headline values in a column beside DIR's,\n"
    "                      with a link to DIR2/report.html (make run: the thesis model beside GH2010)\n"
    "  --beside-name NAME  that column's title (default DIR2)\n"
    "  --participants      DIR holds participants' studies DIR/p1, DIR/p2, ... (each an `optimize\n"
    "                      --participant N --out DIR/pN` folder, each with its own budget): instead\n"
    "                      of report.html, write DIR/table3_2..3_6 (.csv, .md) and DIR/comparison.md\n"
    "                      over those present, as `optimize --participant all` does; comparison.md\n"
    "                      lists each study's budget\n";

/* The folders DIR/p1..DIR/pMAX that exist, in order. */
static int participants_report(const char *dir)
{
    static char dirs[HW_MAX_PARTICIPANTS][4200];
    const char *dp[HW_MAX_PARTICIPANTS];
    int ids[HW_MAX_PARTICIPANTS], np = 0;
    for (int id = 1; id <= HW_MAX_PARTICIPANTS; id++) {
        struct stat sb;
        snprintf(dirs[np], sizeof dirs[np], "%s/p%d", dir, id);
        if (stat(dirs[np], &sb) == 0 && S_ISDIR(sb.st_mode)) {
            dp[np] = dirs[np];
            ids[np++] = id;
        }
    }
    if (np == 0) {
        fprintf(stderr, "hillwalk report: %s: no participant study folders (p1, p2, ...) in it\n", dir);
        return 1;
    }
    char err[1024], thesis[4200];
    if (hw_ch3_participants_write(dir, dp, ids, np, hw_data_path("endo2012", thesis, sizeof thesis),
                                  err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk report: the tables over the participants: %s\n", err);
        return 1;
    }
    printf("wrote %s/comparison.md and Tables 3.2-3.6 over %d participant%s\n", dir, np,
           np == 1 ? "" : "s");
    return 0;
}

int hw_cmd_report(int argc, char **argv)
{
    const char *cmd = "report", *dir = NULL, *beside = NULL, *beside_name = NULL;
    int participants = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--participants") == 0) {
            participants = 1;
            continue;
        }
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
    if (participants) {
        if (beside) return hw_cmd_usage_error(cmd, USAGE, "--participants takes no --beside");
        return participants_report(dir);
    }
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
