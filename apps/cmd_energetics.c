/* hillwalk energetics — the thesis's Appendix B: metabolic cost of a single Hill MTU whose force
 * F(t) = k'·x(t) and length change x(t) are enforced, versus the SEE stiffness ratio k/k'.
 * Writes energetics.csv (cost curves), energetics_minima.csv and energetics.svg into --out, and prints
 * the minima and their spread next to the thesis's numbers (Fig. B-3, §B.2). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "report/report.h"
#include "muscle/muscle.h"
#include "report/appendix_b_out.h"
#include "study/appendix_b.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char *const USAGE =
    "hillwalk energetics [--out DIR] [--points N] [--force F] [--samples M] [--metabolics NAME]\n"
    "  --out DIR         output folder (default out/energetics)\n"
    "  --points N        stiffness ratios k/k' on [0.7, 1.3] (default 121, >= 3)\n"
    "  --force F         peak force k'*l_opt as a fraction of Fmax (default 0.1; the cost scales with it)\n"
    "  --samples M       time samples per cycle (default 4000, >= 100)\n"
    "  --metabolics NAME minetti (default, Eq. 3.13) | umberger | bhargava\n";

#define K_LO 0.7
#define K_HI 1.3
#define MAX_POINTS 100001

int hw_cmd_energetics(int argc, char **argv)
{
    const char *cmd = "energetics", *out = "out/energetics";
    hw_appendix_b_config c = hw_appendix_b_default();
    int npts = 121;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double v;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (i + 1 >= argc) return hw_cmd_usage_error(cmd, USAGE, "option '%s' needs a value or is unknown", a);
        const char *val = argv[++i];
        if (strcmp(a, "--out") == 0) {
            out = val;
        } else if (strcmp(a, "--points") == 0) {
            if (hw_cmd_parse_double(val, &v) || v < 3 || v > MAX_POINTS || v != floor(v))
                return hw_cmd_usage_error(cmd, USAGE, "--points must be an integer in [3, %d], got '%s'",
                                          MAX_POINTS, val);
            npts = (int)v;
        } else if (strcmp(a, "--force") == 0) {
            if (hw_cmd_parse_double(val, &v) || !(v > 0) || v > 10)
                return hw_cmd_usage_error(cmd, USAGE, "--force must be a number in (0, 10], got '%s'", val);
            c.force = v;
        } else if (strcmp(a, "--samples") == 0) {
            if (hw_cmd_parse_double(val, &v) || v < 100 || v > 1e7 || v != floor(v))
                return hw_cmd_usage_error(cmd, USAGE, "--samples must be an integer in [100, 1e7], got '%s'", val);
            c.nt = (int)v;
        } else if (strcmp(a, "--metabolics") == 0) {
            if (hw_metab_kind_parse(val, &c.metab))
                return hw_cmd_usage_error(cmd, USAGE, "unknown --metabolics '%s' (minetti, umberger, bhargava)", val);
        } else {
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", a);
        }
    }
    if (hw_cmd_out_dir("energetics", out))
        return 1;

    hw_appendix_b_sweep sw;
    int st = hw_appendix_b_sweep_run(&sw, &c, K_LO, K_HI, npts);
    int rc = 1;
    char err[512];
    if (st == HW_ERR_NOMEM)
        fprintf(stderr, "hillwalk energetics: out of memory\n");
    else if (st)
        fprintf(stderr, "hillwalk energetics: the study failed (CE would have to shorten faster than v_max)\n");
    else if (hw_appendix_b_write_outputs(out, &c, &sw, err, sizeof err) || hw_report_build(out, NULL, err, sizeof err))
        fprintf(stderr, "hillwalk energetics: %s\n", err);
    else {
        hw_appendix_b_print_summary(stdout, &c, &sw, out);
        rc = 0;
    }
    hw_appendix_b_sweep_deinit(&sw);
    return rc;
}
