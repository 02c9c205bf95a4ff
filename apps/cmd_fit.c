/* hillwalk fit — the kinematically clamped leg model of thesis Chapter 2 fitted to gait data.
 *
 *   hillwalk fit [--data FILE] [--participant N|all] [--participants FILE] [--model FILE]
 *                [--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N]
 *                [--thesis DIR] [--table2-2] [--jobs N] --out DIR
 *
 * Writes into DIR: summary.json (every Table 2.1 number and more), curves.csv, units.csv (per-unit
 * curves), fig2_6a_knee_moment.svg, fig2_7_energies.svg, fig2_8_sequence.svg, fig2_9_unit_power.svg,
 * comparison.md/.csv (this run beside the thesis), report.html (report/report.h), and with --table2-2
 * table2_2.csv/.md.
 * With --participant all: those files per participant in DIR/pN/, and in DIR comparison.md/.csv
 * (Table 2.1 per participant and mean ± SD beside the thesis), fig2_6a_knee_moment_all.svg, with
 * --table2-2 table2_2.csv/.md over the participants, and for a model without an Achilles (Appendix
 * C) tableC_1.csv/.md.  --jobs N fits N participants at once in forked processes; the results do not
 * depend on N.
 * Exit status: 0 ok, 1 runtime failure, 2 usage error or bad input file. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sys/wait.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/progress.h"
#include "core/hw.h"
#include "gait/refdata.h"
#include "report/clamped_out.h"
#include "report/clamped_table.h"
#include "report/report.h"
#include "study/clamped.h"

static const char *const USAGE =
    "hillwalk fit [--data FILE] [--participant N|all] [--participants FILE] [--model FILE]\n"
    "             [--remove UNIT]... [--seed S] [--ga-pop N] [--ga-gens N] [--local-evals N]\n"
    "             [--thesis DIR] [--table2-2] [--jobs N] [--progress | --quiet] --out DIR\n"
    "  --data FILE          gait data to fit (default DATA/reference/winter1991_normal.csv)\n"
    "  --participant N|all  participant of Table A.1 whose body is scaled (default 1); all: each\n"
    "                       participant of the file, with the tables as mean +- SD\n"
    "  --participants FILE  the participants (default DATA/participants.csv)\n"
    "  --model FILE         clamped model (default DATA/models/endo2012_clamped.yaml)\n"
    "  --remove UNIT        fit without this unit (repeatable; names in the model file)\n"
    "  --seed S             random seed of the GA (default 1)\n"
    "  --ga-pop N           GA population, even, >= 4 (default: the model file's)\n"
    "  --ga-gens N          GA generations (default: the model file's)\n"
    "  --local-evals N      NLopt local-search evaluations (default: the model file's)\n"
    "  --thesis DIR         the thesis's tables to compare with (default DATA/endo2012)\n"
    "  --table2-2           also refit with each unit removed (Table 2.2)\n"
    "  --jobs N             participants fitted in parallel processes (default 1; results do not\n"
    "                       depend on it)\n"
    "  --progress           a progress line per fit on any stream (default: one updating line on a\n"
    "                       terminal)\n"
    "  --quiet              no progress line (the one-line result is always printed)\n"
    "  --out DIR            output folder (required): summary.json, curves, figures, comparison,\n"
    "                       report.html";

#define MAX_REMOVE 8

typedef struct fit_opts {
    const char *data, *participants, *model, *out, *thesis;
    const char *remove[MAX_REMOVE];
    int nremove;
    int participant; /* 0: all */
    int jobs;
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

/* The fit (and with table22 its Table 2.2 variants), timed, with the full fit's results checked for
 * non-finite numbers; messages to stderr. */
static int do_fit(const hw_clamped_model *m, const hw_clamped_input *in, uint64_t seed, int table22,
                  hw_clamped_family *fam, double *secs)
{
    char err[512];
    double t = now_s();
    int st = hw_clamped_family_fit(fam, m, in, seed, table22, err, sizeof err);
    *secs = now_s() - t;
    if (st) {
        fprintf(stderr, "hillwalk fit: fit failed: %s\n", err);
        return st;
    }
    for (int r = 0; r < fam->nrow && !st; r++)
        if ((st = hw_clamped_result_check(&fam->model[r], &fam->res[r], err, sizeof err)))
            fprintf(stderr, "hillwalk fit: %s\n", err);
    return st;
}

/* One participant's outputs into dir (created): the fit's files, comparison, Table 2.2 rows. */
static int write_one(const char *dir, const hw_clamped_run *run, const hw_participant *part,
                     const hw_clamped_input *in, const hw_refdata *ref, const hw_clamped_family *fam)
{
    char err[1024];
    if (hw_mkdirs(dir)) {
        fprintf(stderr, "hillwalk fit: cannot create %s (%s)\n", dir, strerror(errno));
        return 1;
    }
    int bad = 0;
    if (hw_clamped_write_outputs(dir, run, &fam->model[0], part, in, ref, &fam->res[0],
                                 &fam->info[0], err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    int cst = hw_clamped_write_comparison(dir, run, &fam->res[0], err, sizeof err);
    if (cst == HW_ERR_NOTFOUND)
        fprintf(stderr, "hillwalk fit: note: %s\n", err);
    else if (cst) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    if (!bad && hw_report_build(dir, NULL, err, sizeof err)) {
        fprintf(stderr, "hillwalk fit: %s\n", err);
        bad = 1;
    }
    if (fam->nrow > 1) {
        hw_clamped_table22 t;
        if (hw_clamped_table22_begin(&t, dir, run, err, sizeof err)) {
            fprintf(stderr, "hillwalk fit: %s\n", err);
            return 1;
        }
        for (int r = 0; r < fam->nrow; r++)
            hw_clamped_table22_row(&t, fam->removed[r], &fam->model[r], &fam->res[r]);
        if (hw_clamped_table22_end(&t, err, sizeof err)) {
            fprintf(stderr, "hillwalk fit: %s\n", err);
            bad = 1;
        }
    }
    return bad;
}

/* Fit participants [0, np) into fam[]: `jobs` forked processes at a time, each fitting one
 * participant and sending its family back through a pipe; every fit is a function of its own inputs
 * and the seed, and the results are placed by index, so the answer does not depend on jobs. */
static int fit_all(const hw_clamped_model *m, const hw_clamped_input *in, int np, const fit_opts *o,
                   hw_clamped_family *fam, double *secs)
{
    if (o->jobs <= 1) {
        for (int k = 0; k < np; k++)
            if (do_fit(m, &in[k], o->seed, o->table22, &fam[k], &secs[k]))
                return 1;
        return 0;
    }
    int bad = 0;
    for (int b = 0; b < np && !bad; b += o->jobs) {
        int fds[HW_MAX_PARTICIPANTS];
        pid_t pid[HW_MAX_PARTICIPANTS];
        int e = b + o->jobs < np ? b + o->jobs : np;
        int started = b;
        for (int k = b; k < e; k++, started++) {
            int pf[2];
            if (pipe(pf)) {
                fprintf(stderr, "hillwalk fit: pipe: %s\n", strerror(errno));
                bad = 1;
                break;
            }
            fflush(NULL);
            pid[k] = fork();
            if (pid[k] < 0) {
                fprintf(stderr, "hillwalk fit: fork: %s\n", strerror(errno));
                close(pf[0]);
                close(pf[1]);
                bad = 1;
                break;
            }
            if (pid[k] == 0) {
                close(pf[0]);
                int st = do_fit(m, &in[k], o->seed, o->table22, &fam[k], &secs[k]);
                if (!st && (hw_write_full(pf[1], &fam[k], sizeof fam[k]) ||
                            hw_write_full(pf[1], &secs[k], sizeof secs[k])))
                    st = 1;
                close(pf[1]);
                _exit(st ? 1 : 0);
            }
            close(pf[1]);
            fds[k] = pf[0];
        }
        for (int k = b; k < started; k++) {
            if (hw_read_full(fds[k], &fam[k], sizeof fam[k]) ||
                hw_read_full(fds[k], &secs[k], sizeof secs[k]))
                bad = 1;
            close(fds[k]);
            int ws = 0;
            while (waitpid(pid[k], &ws, 0) < 0 && errno == EINTR)
                ;
            if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0)
                bad = 1;
        }
    }
    if (bad)
        fprintf(stderr, "hillwalk fit: a participant's fit failed\n");
    return bad;
}

/* ---- CLI -------------------------------------------------------------------------------------- */

int hw_cmd_fit(int argc, char **argv)
{
    char data_buf[4200], part_buf[4200], model_buf[4200], thesis_buf[4200];
    fit_opts o = {.data = hw_data_path("reference/winter1991_normal.csv", data_buf, sizeof data_buf),
                  .participants = hw_data_path("participants.csv", part_buf, sizeof part_buf),
                  .model = hw_data_path("models/endo2012_clamped.yaml", model_buf, sizeof model_buf),
                  .thesis = hw_data_path("endo2012", thesis_buf, sizeof thesis_buf),
                  .participant = 1,
                  .jobs = 1,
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
        } else if (strcmp(a, "--participant") == 0 && strcmp(val, "all") == 0) {
            o.participant = 0;
        } else if (strcmp(a, "--jobs") == 0) {
            if (hw_cmd_parse_long(val, 1, HW_MAX_PARTICIPANTS, &v))
                return hw_cmd_usage_error("fit", USAGE, "--jobs '%s': expected 1..%d", val,
                                          HW_MAX_PARTICIPANTS);
            o.jobs = (int)v;
        } else if (strcmp(a, "--participant") == 0) {
            if (hw_cmd_parse_long(val, 1, HW_MAX_PARTICIPANTS, &v))
                return hw_cmd_usage_error("fit", USAGE, "--participant '%s': expected 1..%d or all", val,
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
    int sel[HW_MAX_PARTICIPANTS], ns = 0;
    for (int k = 0; k < np; k++)
        if (o.participant == 0 || pp[k].id == o.participant)
            sel[ns++] = k;
    if (ns == 0)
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
    hw_clamped_input *in = calloc((size_t)ns, sizeof *in);
    hw_clamped_family *fam = calloc((size_t)ns, sizeof *fam);
    double secs[HW_MAX_PARTICIPANTS] = {0};
    int rc = 0;
    if (!in || !fam) {
        fprintf(stderr, "hillwalk fit: out of memory\n");
        rc = 1;
        goto done;
    }
    for (int k = 0; k < ns; k++)
        if (hw_clamped_input_from_ref(&in[k], &ref, &pp[sel[k]], err, sizeof err)) {
            fprintf(stderr, "hillwalk fit: %s\n", err);
            rc = 2;
            goto done;
        }
    /* the data must agree with themselves, and a value taken from elsewhere is said */
    char warn[1600];
    if (hw_refdata_check_powers(&ref, NULL, warn, sizeof warn) > 0)
        for (char *l = warn, *e; l && *l; l = e ? e + 1 : NULL) {
            e = strchr(l, '\n');
            fprintf(stderr, "hillwalk fit: warning: %s: %.*s\n", o.data,
                    e ? (int)(e - l) : (int)strlen(l), l);
        }
    if (!(ref.stride_time > 0))
        fprintf(stderr, "hillwalk fit: note: %s gives no stride time (#! meta stride_time_s=...): "
                        "using Winter 1991's %.4g s\n", o.data, in[0].stride_time);
    if (!(ref.speed > 0) && ns == 1)
        fprintf(stderr, "hillwalk fit: note: %s gives no walking speed (#! meta speed_m_per_s=...): "
                        "using participant %d's %.4g m/s (Table A.1)\n", o.data, pp[sel[0]].id,
                        in[0].speed);
    else if (!(ref.speed > 0))
        fprintf(stderr, "hillwalk fit: note: %s gives no walking speed (#! meta speed_m_per_s=...): "
                        "using each participant's Table A.1 speed\n", o.data);
    if (hw_cmd_out_dir("fit", o.out)) {
        rc = 1;
        goto done;
    }
    hw_cli_progress pr;
    hw_cli_progress_init(&pr, stderr, o.progress);
    hw_cli_progress_update(&pr, 1, "hillwalk fit: fitting %s to %s for %d participant(s)%s (GA %d x "
                           "%d, then up to %d local evaluations) ...", o.model, o.data, ns,
                           o.table22 ? " with Table 2.2" : "", m.fit.ga_pop, m.fit.ga_gens,
                           m.fit.local_evals);
    int fst = fit_all(&m, in, ns, &o, fam, secs);
    hw_cli_progress_clear(&pr);
    if (fst) {
        rc = 1;
        goto done;
    }
    hw_clamped_cohort coh = {.np = ns};
    for (int k = 0; k < ns; k++) {
        const hw_participant *part = &pp[sel[k]];
        const hw_clamped_result *r = &fam[k].res[0];
        char dir[4096];
        if (o.participant == 0)
            snprintf(dir, sizeof dir, "%s/p%d", o.out, part->id);
        else
            snprintf(dir, sizeof dir, "%s", o.out);
        const hw_clamped_run run = {.model_file = o.model,
                                    .data_file = o.data,
                                    .data_source = ref.source,
                                    .thesis_dir = o.thesis,
                                    .participant = part->id,
                                    .seed = o.seed,
                                    .seconds = secs[k]};
        if (write_one(dir, &run, part, &in[k], &ref, &fam[k]))
            rc = 1;
        printf("hillwalk fit: %s, participant %d, seed %llu: knee R2 %.3f, cmt %.4f, %%REC %.1f, "
               "ET k->h %.4f, ET a->k %.4f, ActNet %.4f, ActPos %.4f, ActNeg %.4f, ElaPos %.4f "
               "(%.2f s) -> %s\n",
               o.data, part->id, (unsigned long long)o.seed, r->r2_knee, r->cmt, r->rec_pct,
               r->et_k_h, r->et_a_k, r->act_net, r->act_pos, r->act_neg, r->ela_pos, secs[k], dir);
        for (int q = 1; q < fam[k].nrow; q++)
            fprintf(stderr, "hillwalk fit: table 2.2: removed %-24s Rk %.3f  cmt %.4f\n",
                    fam[k].removed[q], fam[k].res[q].r2_knee, fam[k].res[q].cmt);
        if (fam[k].nrow > 1)
            fprintf(stderr, "hillwalk fit: table 2.2: warm starts changed %d variant fit(s) and %d "
                            "full re-fit(s); %d nesting violation(s)\n",
                    fam[k].variants_changed, fam[k].full_changed, fam[k].nest_violations);
        coh.id[k] = part->id;
        coh.in[k] = &in[k];
        coh.fam[k] = &fam[k];
    }
    if (o.participant == 0) {
        const hw_clamped_run run = {.model_file = o.model,
                                    .data_file = o.data,
                                    .data_source = ref.source,
                                    .thesis_dir = o.thesis,
                                    .participant = 0,
                                    .seed = o.seed};
        if (hw_clamped_write_cohort(o.out, &run, &coh, err, sizeof err)) {
            fprintf(stderr, "hillwalk fit: %s\n", err);
            rc = 1;
        } else
            printf("hillwalk fit: %d participants -> %s/comparison.md\n", ns, o.out);
    }
done:
    free(in);
    free(fam);
    return rc;
}
