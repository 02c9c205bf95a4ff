/* hillwalk fit — the kinematically clamped leg model of thesis Chapter 2 fitted to gait data.
 *
 *   hillwalk fit [--data FILE] [--participant N] [--participants FILE] [--model FILE]
 *                [--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N]
 *                [--thesis DIR] [--table2-2] --out DIR
 *
 * Writes into DIR: summary.json (every Table 2.1 number and more), curves.csv, units.csv (per-unit
 * curves), fig2_6a_knee_moment.svg, fig2_7_energies.svg, fig2_8_sequence.svg, fig2_9_unit_power.svg,
 * comparison.md/.csv (this run beside the thesis), report.html (report/report.h), and with --table2-2
 * table2_2.csv/.md.
 * Exit status: 0 ok, 1 runtime failure, 2 usage error or bad input file. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "apps/cmds.h"
#include "apps/progress.h"
#include "gait/refdata.h"
#include "report/clamped_out.h"
#include "report/report.h"
#include "study/clamped.h"

static const char *const USAGE =
    "hillwalk fit [--data FILE] [--participant N] [--participants FILE] [--model FILE] "
    "[--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N] [--thesis DIR] "
    "[--table2-2] [--progress | --quiet] --out DIR\n"
    "  progress: one updating line on a terminal (--progress: a line per Table 2.2 variant on any stream,\n"
    "  --quiet: none); the one-line result always";

#define MAX_REMOVE 8

typedef struct fit_opts {
    const char *data, *participants, *model, *out, *thesis;
    const char *remove[MAX_REMOVE];
    int nremove;
    int participant;
    uint64_t seed;
    int ga_pop, ga_gens, local_evals; /* -1: model file's */
    int table22;
    hw_cli_progress_mode progress;
} fit_opts;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One fit, timed, with its results checked for non-finite numbers; messages to stderr. */
static int do_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed,
                  hw_clamped_result *r, hw_clamped_fit_info *info, double *secs)
{
    char err[512];
    double t = now_s();
    int st = hw_clamped_fit(m, in, seed, r, info, err, sizeof err);
    *secs = now_s() - t;
    if (st) {
        fprintf(stderr, "hillwalk fit: fit failed: %s\n", err);
        return st;
    }
    if ((st = hw_clamped_result_check(m, r, err, sizeof err)))
        fprintf(stderr, "hillwalk fit: %s\n", err);
    return st;
}

/* Table 2.2: the full fit, then one re-fit per removed unit (a unit the model does not have is
 * skipped with a message). */
static int table22(const char *dir, const hw_clamped_run *run, const hw_clamped_model *base,
                   const hw_clamped_input *in, const hw_clamped_result *full, hw_cli_progress *pr)
{
    char err[512];
    hw_clamped_table22 t;
    if (hw_clamped_table22_begin(&t, dir, run, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 1;
    }
    static hw_clamped_result r;
    int st = 0, nunits = 0, done = 0;
    while (hw_clamped_table22_unit(nunits)) nunits++;
    for (int k = -1; !st && (k < 0 || hw_clamped_table22_unit(k)); k++) {
        const char *name = k < 0 ? "none" : hw_clamped_table22_unit(k);
        hw_clamped_model m = *base;
        const hw_clamped_result *rr = full;
        if (k >= 0) {
            if (hw_clamped_remove(&m, name, err, sizeof err)) {
                hw_cli_progress_clear(pr);
                fprintf(stderr, "hillwalk fit: --table2-2: %s (skipped)\n", err);
                continue;
            }
            hw_clamped_fit_info info;
            double secs;
            hw_cli_progress_update(pr, 1, "hillwalk fit: table 2.2: fitting without %s (%d of %d)", name, k + 1,
                                   nunits);
            if ((st = do_fit(&m, in, run->seed, &r, &info, &secs)))
                break;
            rr = &r;
        }
        hw_clamped_table22_row(&t, name, &m, rr);
        done++;
        hw_cli_progress_update(pr, 1, "hillwalk fit: table 2.2: removed %-22s Rk %.3f  cmt %.4f", name, rr->r2_knee,
                               rr->cmt);
    }
    hw_cli_progress_clear(pr);
    if (hw_clamped_table22_end(&t, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 1;
    }
    if (!st)
        printf("hillwalk fit: table 2.2: the full model and %d variant(s) fitted -> %s/table2_2.md\n", done - 1, dir);
    return st ? 1 : 0;
}

/* ---- CLI -------------------------------------------------------------------------------------- */

int hw_cmd_fit(int argc, char **argv)
{
    fit_opts o = {.data = "data/reference/winter1991_normal.csv",
                  .participants = "data/participants.csv",
                  .model = "data/models/endo2012_clamped.yaml",
                  .thesis = "data/endo2012",
                  .participant = 1,
                  .seed = 1,
                  .ga_pop = -1,
                  .ga_gens = -1,
                  .local_evals = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        long v = 0;
        if (strcmp(a, "--table2-2") == 0) {
            o.table22 = 1;
            continue;
        }
        if (strcmp(a, "--progress") == 0 || strcmp(a, "--quiet") == 0) {
            o.progress = a[2] == 'p' ? HW_PROGRESS_LINES : HW_PROGRESS_OFF;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s\n", USAGE);
            return 0;
        }
        if (!has)
            return hw_cmd_usage_error("fit", USAGE, "option '%s' needs a value or is unknown", a);
        const char *val = argv[++i];
        if (strcmp(a, "--data") == 0)
            o.data = val;
        else if (strcmp(a, "--participants") == 0)
            o.participants = val;
        else if (strcmp(a, "--model") == 0)
            o.model = val;
        else if (strcmp(a, "--out") == 0)
            o.out = val;
        else if (strcmp(a, "--thesis") == 0)
            o.thesis = val;
        else if (strcmp(a, "--remove") == 0) {
            if (o.nremove >= MAX_REMOVE)
                return hw_cmd_usage_error("fit", USAGE, "at most %d --remove options", MAX_REMOVE);
            o.remove[o.nremove++] = val;
        } else if (strcmp(a, "--participant") == 0) {
            if (hw_cmd_parse_long(val, 1, HW_MAX_PARTICIPANTS, &v))
                return hw_cmd_usage_error("fit", USAGE, "--participant '%s': expected 1..%d", val,
                                          HW_MAX_PARTICIPANTS);
            o.participant = (int)v;
        } else if (strcmp(a, "--seed") == 0) {
            char *e = NULL;
            errno = 0;
            unsigned long long s = strtoull(val, &e, 10);
            if (errno || e == val || *e || val[0] == '-')
                return hw_cmd_usage_error("fit", USAGE, "--seed '%s': expected an unsigned integer",
                                          val);
            o.seed = (uint64_t)s;
        } else if (strcmp(a, "--ga-pop") == 0) {
            if (hw_cmd_parse_long(val, 4, 100000, &v) || v % 2)
                return hw_cmd_usage_error("fit", USAGE, "--ga-pop '%s': expected an even number >= 4",
                                          val);
            o.ga_pop = (int)v;
        } else if (strcmp(a, "--ga-gens") == 0) {
            if (hw_cmd_parse_long(val, 0, 1000000, &v))
                return hw_cmd_usage_error("fit", USAGE, "--ga-gens '%s': expected >= 0", val);
            o.ga_gens = (int)v;
        } else if (strcmp(a, "--local-evals") == 0) {
            if (hw_cmd_parse_long(val, 0, 10000000, &v))
                return hw_cmd_usage_error("fit", USAGE, "--local-evals '%s': expected >= 0", val);
            o.local_evals = (int)v;
        } else {
            return hw_cmd_usage_error("fit", USAGE, "unknown option '%s'", a);
        }
    }
    if (!o.out)
        return hw_cmd_usage_error("fit", USAGE, "--out DIR is required");

    char err[1024];
    static hw_refdata ref;
    if (hw_refdata_load(&ref, o.data, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    if (hw_refdata_participants_load(o.participants, pp, HW_MAX_PARTICIPANTS, &np, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    const hw_participant *part = NULL;
    for (int k = 0; k < np; k++)
        if (pp[k].id == o.participant)
            part = &pp[k];
    if (!part)
        return hw_cmd_usage_error("fit", USAGE, "participant %d not in %s (%d participants)",
                                  o.participant, o.participants, np);
    static hw_clamped_model m;
    if (hw_clamped_load(&m, o.model, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    for (int k = 0; k < o.nremove; k++)
        if (hw_clamped_remove(&m, o.remove[k], err, sizeof err))
            return hw_cmd_usage_error("fit", USAGE, "--remove: %s", err);
    if (o.ga_pop > 0)
        m.fit.ga_pop = o.ga_pop;
    if (o.ga_gens >= 0)
        m.fit.ga_gens = o.ga_gens;
    if (o.local_evals >= 0)
        m.fit.local_evals = o.local_evals;
    static hw_clamped_input in;
    if (hw_clamped_input_from_ref(&in, &ref, part, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        return 2;
    }
    /* the data must agree with themselves, and a value taken from elsewhere is said */
    char warn[1600];
    if (hw_refdata_check_powers(&ref, NULL, warn, sizeof warn) > 0)
        for (char *l = warn, *e; l && *l; l = e ? e + 1 : NULL) {
            e = strchr(l, '\n');
            fprintf(stderr, "hillwalk fit: warning: %s: %.*s\n", o.data, e ? (int)(e - l) : (int)strlen(l), l);
        }
    if (!(ref.stride_time > 0))
        fprintf(stderr, "hillwalk fit: note: %s gives no stride time (#! meta stride_time_s=...): using Winter "
                        "1991's %.4g s\n", o.data, in.stride_time);
    if (!(ref.speed > 0))
        fprintf(stderr, "hillwalk fit: note: %s gives no walking speed (#! meta speed_m_per_s=...): using "
                        "participant %d's %.4g m/s (Table A.1)\n", o.data, part->id, in.speed);
    if (hw_mkdirs(o.out)) {
        fprintf(stderr, "hillwalk fit: cannot create %s (%s)\n", o.out, strerror(errno));
        return 1;
    }
    static hw_clamped_result r;
    hw_clamped_fit_info info;
    double secs = 0;
    hw_cli_progress pr;
    hw_cli_progress_init(&pr, stderr, o.progress);
    hw_cli_progress_update(&pr, 1, "hillwalk fit: fitting %s to %s (GA %d x %d, then up to %d local evaluations) ...",
                           o.model, o.data, m.fit.ga_pop, m.fit.ga_gens, m.fit.local_evals);
    int fst = do_fit(&m, &in, o.seed, &r, &info, &secs);
    hw_cli_progress_clear(&pr);
    if (fst)
        return 1;
    const hw_clamped_run run = {.model_file = o.model,
                                .data_file = o.data,
                                .data_source = ref.source,
                                .thesis_dir = o.thesis,
                                .participant = o.participant,
                                .seed = o.seed,
                                .seconds = secs};
    int bad = 0;
    if (hw_clamped_write_outputs(o.out, &run, &m, part, &in, &ref, &r, &info, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    int cst = hw_clamped_write_comparison(o.out, &run, &r, err, sizeof err);
    if (cst == HW_ERR_NOTFOUND)
        fprintf(stderr, "hillwalk fit: note: %s\n", err);
    else if (cst) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    if (!bad && hw_report_build(o.out, NULL, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    if (bad)
        return 1;
    printf("hillwalk fit: %s, participant %d, seed %llu: knee R2 %.3f, cmt %.4f, %%REC %.1f, "
           "ET k->h %.4f, ET a->k %.4f, ActNet %.4f, ActPos %.4f, ActNeg %.4f, ElaPos %.4f "
           "(%.2f s) -> %s\n",
           ref.source[0] ? o.data : o.data, o.participant, (unsigned long long)o.seed, r.r2_knee,
           r.cmt, r.rec_pct, r.et_k_h, r.et_a_k, r.act_net, r.act_pos, r.act_neg, r.ela_pos, secs,
           o.out);
    if (o.table22 && table22(o.out, &run, &m, &in, &r, &pr))
        return 1;
    return 0;
}
