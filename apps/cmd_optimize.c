/* hillwalk optimize — an NSGA-II study over walker model parameters (study/study.h): the study
 * file's settings, some overridden by options; the result files in --out; the optimum simulated
 * again into --out/optimal/ by the `simulate` code path (report/simulate.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/optimize_dds.h"
#include "gait/refdata.h"
#include "report/ch3_out.h"
#include "report/simulate.h"
#include "report/study_out.h"
#include "study/study.h"

/* Without the "usage: " prefix: hw_cmd_usage_error and --help add it. */
static const char USAGE[] =
    "hillwalk optimize --study FILE --out DIR [--pop N] [--generations G] [--seed S]\n"
    "                         [--workers W|auto] [--ref FILE] [--duration S] [--timeout SEC]\n"
    "                         [--participant N|all] [--starts PARAMS] [--resume | --extend]\n"
    "                         [--force] [--robust N,S|off] [--progress | --quiet]\n"
    HW_OPTIMIZE_DDS_USAGE_LINE
    "  --study FILE     study file (format: study/study_load.c; e.g. data/studies/gh2010_reflex.yaml)\n"
    "  --out DIR        result folder: front.csv, archive.csv (every walker), evaluations.csv,\n"
    "                   log.csv, optimal.yaml and optimal/ (its run, Chapter 3 tables),\n"
    "                   individual2/3 (the front's high-R, low-COT walkers), individuals.md\n"
    "                   (Tables 3.7-3.9), Figs 3-5, 3-14..3-16, summary.json, checkpoint.txt\n"
    "  --pop N          population (even, 4 .. 100000; default: the study's)\n"
    "  --generations G  generations after the first population (default: the study's)\n"
    "  --seed S         random seed, 0 .. 2^63 - 1 (default: the study's)\n"
    "  --workers W|auto worker processes 0..1024 (default auto: one per core; 0 = serial\n"
    "                   in-process; with --farm: none unless given)\n"
    "  --ref FILE       reference gait cycle for R (default: the study's, else\n"
    "                   DATA/reference/winter1991_normal.csv)\n"
    "  --duration S     s simulated per walk (default: the study's, else the model's)\n"
    "  --timeout SEC    kill an evaluation after SEC s (wall clock; counts as failed)\n"
    "  --participant N|all  scale the study's model to participant N of\n"
    "                   DATA/participants.csv (Table A.1; per_kg bounds follow the mass); all:\n"
    "                   the nine studies, each in DIR/pN, then DIR/table3_2..3_6 and\n"
    "                   comparison.md: mean +- SD beside the thesis (--resume skips the\n"
    "                   finished ones)\n"
    "  --starts PARAMS  seed from a params file (as optimal.yaml) instead of the study's\n"
    "                   starts; values for the model's own body, scaled to the participant\n"
    "  --resume         continue the study checkpointed in DIR (same study, model, params,\n"
    "                   reference, sizes, seed and budget, else refused)\n"
    "  --extend         --resume to a larger budget (--generations G, or the study file's)\n"
    "  --robust N,S..|off N copies x (1 +- each S) must walk (study.h)\n"
    "  --force          start afresh in a DIR with another run's checkpoint\n"
    "  --progress       a plain progress line per generation (on a terminal: one updating line)\n"
    "  --quiet          no progress lines and no summary line\n"
    HW_OPTIMIZE_DDS_USAGE
    "exit status: 0 the study ran and its results were written (with or without a walker in the\n"
    "  speed window: see summary.json \"optimal\"); 1 runtime failure (unreadable or invalid study,\n"
    "  model, params or reference file, with file:line; a refused --resume or overwrite; an\n"
    "  unwritable DIR); 2 usage error\n";

/* The options of one study run. */
typedef struct opts {
    const char *study, *ref, *starts;
    long pop, gens, seed, workers;
    double duration, timeout;
    int robust_set, robust_trials, robust_nscales; /* --robust given; its N (0: off), scales */
    double robust_scale[HW_STUDY_MAX_RSCALES];
    int resume, extend, force, quiet, plain, workers_set;
    hw_optimize_dds dds; /* --farm, --live and their options (apps/optimize_dds.h) */
} opts;

/* One study into out (created): the NSGA-II run, the optimum and the front's individuals 2 and 3
 * simulated again with the Chapter 3 outputs, Fig. 3-5 and summary.json.  p: the participant the
 * model is scaled to, or NULL.  0 or 1 (message on stderr). */
static int optimize_one(const opts *o, const hw_participant *p, const char *out)
{
    /* the study, its result and the optimum's gait (~100 kB) on the heap */
    typedef struct state {
        hw_study s;
        hw_study_run_result res;
        hw_gait_summary g, gh; /* the optimum's gait, the GH2010 walker's (Fig. 3-5) */
    } state;
    state *st = calloc(1, sizeof *st);
    if (!st) {
        fprintf(stderr, "hillwalk optimize: out of memory\n");
        return 1;
    }
    hw_study *s = &st->s;
    hw_study_run_result *res = &st->res;
    char err[2048];
    int rc = 1;
    hw_optimize_dds dds = o->dds; /* this study's farm and progress */
    if ((p ? hw_study_load_as(s, o->study, p->id, p->mass, p->leg_length, err, sizeof err)
           : hw_study_load(s, o->study, err, sizeof err)) != 0) {
        fprintf(stderr, "hillwalk optimize: %s\n", err);
        goto done;
    }
    if (o->starts && hw_study_set_starts(s, o->starts, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk optimize: --starts: %s\n", err);
        goto done;
    }
    if (o->pop > 0)
        s->pop = (int)o->pop;
    if (o->gens > 0)
        s->generations = (int)o->gens;
    if (o->seed >= 0)
        s->seed = (uint64_t)o->seed;
    if (o->duration > 0)
        s->duration = o->duration;
    if (o->robust_set) {
        s->robust_trials = o->robust_trials;
        s->robust_nscales = o->robust_nscales;
        memcpy(s->robust_scale, o->robust_scale, sizeof s->robust_scale);
    }
    const char *ref = o->ref;
    char ref_buf[4200];
    if (!ref && !s->ref_given) /* the installed data, wherever the program runs from */
        ref = hw_data_path("reference/winter1991_normal.csv", ref_buf, sizeof ref_buf);
    if (ref)
        snprintf(s->ref, sizeof s->ref, "%s", ref);
    if (hw_cmd_out_dir("optimize", out))
        goto done;
    hw_study_run_def def = hw_study_default_run_def();
    def.out = out;
    def.workers = o->dds.farm && !o->workers_set ? 0 : (int)o->workers;
    def.timeout = o->timeout;
    def.resume = o->resume;
    def.extend = o->extend;
    def.force = o->force;
    def.progress = o->quiet ? NULL : stderr;
    def.progress_tty = !o->plain && isatty(STDERR_FILENO);
    def.program = "hillwalk optimize 1";
    if (hw_optimize_dds_open(&dds, s, &def, o->timeout, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk optimize: %s: %s\n", dds.farm ? "--farm" : "--live", err);
        goto done;
    }
    if (hw_study_optimize(s, &def, res, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk optimize: %s\n", err);
        goto done;
    }
    char path[4096], opt_dir[4096], params[4096], thesis[4200], gh_model[4200];
    hw_data_path("endo2012", thesis, sizeof thesis);
    const double pm = p ? p->mass : 0.0, pl = p ? p->leg_length : 0.0;
    if (res->have_optimal) {
        snprintf(opt_dir, sizeof opt_dir, "%s/optimal", out);
        snprintf(params, sizeof params, "%s/optimal.yaml", out);
        hw_simulate_req rq = {s->model, params, s->ref, opt_dir, NULL, 0.0, 0.0, 0.0, 0,
                              o->quiet ? NULL : stdout, NULL, "hillwalk optimize", NULL, NULL, NULL,
                              NULL, thesis, pm, pl, NULL};
        if (!o->quiet)
            printf("optimum (generation %d, evaluation %d; COT %s the band [%g, %g]), simulated "
                   "again into %s:\n", res->optimal_generation, res->optimal_index,
                   res->optimal_in_band ? "inside" : "OUTSIDE", s->cot_lo, s->cot_hi, opt_dir);
        char sc[128] = "";
        for (int q = 0, l = 0; q < s->robust_nscales && l >= 0 && (size_t)l < sizeof sc; q++)
            l += snprintf(sc + l, sizeof sc - (size_t)l, "%s%g", q ? ", " : "", s->robust_scale[q]);
        if (!o->quiet && s->robust_trials > 0)
            printf("robust choice (%d copies x (1 +- S) at S = %s): %s after %d candidate(s) rejected "
                   "(%d fell, %d left the window; robust.csv); first choice generation %d, "
                   "evaluation %d\n", s->robust_trials, sc,
                   res->robust_found ? "found" : "NONE ROBUST, the first choice kept",
                   res->robust_tried - res->robust_found, res->robust_rej_fell,
                   res->robust_rej_window, res->first_generation, res->first_index);
        if (hw_simulate_run(&rq, &st->g, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk optimize: the optimum's run: %s\n", err);
            goto done;
        }
        /* thesis Fig. 3-14's individuals 2 and 3 of the front, their run folders, Tables 3.7-3.9 */
        for (int k = 2; k <= 3; k++) {
            if (!(k == 2 ? res->have_ind2 : res->have_ind3))
                continue;
            char idir[4200], ipar[4200];
            snprintf(idir, sizeof idir, "%s/individual%d", out, k);
            snprintf(ipar, sizeof ipar, "%s/individual%d.yaml", out, k);
            hw_simulate_req iq = rq;
            iq.params = ipar, iq.out = idir, iq.summary = NULL;
            if (hw_simulate_run(&iq, NULL, err, sizeof err) != 0) {
                fprintf(stderr, "hillwalk optimize: individual %d's run: %s\n", k, err);
                goto done;
            }
        }
        if (hw_ch3_front_write(out, s->model, pm, pl, thesis, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk optimize: Tables 3.7-3.9, Figs 3-14..3-16: %s\n", err);
            goto done;
        }
    }
    {
        /* Fig. 3-5: every walker, the optimum and the GH2010 walker measured by the same code (its
         * model file's duration, the study's reference) */
        hw_simulate_req gq = {hw_data_path("models/gh2010.yaml", gh_model, sizeof gh_model), NULL, s->ref,
                              NULL, NULL, 0.0, 0.0, 0.0, 0, NULL, NULL, "hillwalk optimize", NULL, NULL,
                              NULL, NULL, NULL, 0.0, 0.0, NULL};
        hw_ch3_point opt = {NAN, NAN}, gh = {NAN, NAN};
        if (res->have_optimal)
            opt = (hw_ch3_point){st->g.R_angle_mean, st->g.cot_metab};
        if (hw_simulate_run(&gq, &st->gh, err, sizeof err) == 0)
            gh = (hw_ch3_point){st->gh.R_angle_mean, st->gh.cot_metab};
        else
            fprintf(stderr, "hillwalk optimize: warning: the GH2010 walker for Fig. 3-5: %s\n", err);
        snprintf(path, sizeof path, "%s/archive.csv", out);
        if (hw_ch3_fig3_5(out, path, s->cot_lo, s->cot_hi, opt, gh, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk optimize: Fig. 3-5: %s\n", err);
            goto done;
        }
    }
    snprintf(path, sizeof path, "%s/summary.json", out);
    if (hw_study_write_summary(path, s, &def, res, res->have_optimal ? &st->g : NULL, err,
                               sizeof err) != 0) {
        fprintf(stderr, "hillwalk optimize: %s\n", err);
        goto done;
    }
    if (!res->have_optimal)
        fprintf(stderr, "hillwalk optimize: warning: no walker reached the duration inside the "
                "speed window; no optimal.yaml\n");
    if (!o->quiet)
        fprintf(stderr, "hillwalk optimize: %s: %d generations, %ld evaluations (%ld walkers, %ld "
                "in the speed window, %ld fallers, %ld failed); results in %s\n", s->name,
                res->generations, res->evals, res->walkers, res->feasible, res->fallers,
                res->failures, out);
    rc = 0;
done:
    hw_optimize_dds_close(&dds, o->quiet ? NULL : stderr); /* after summary.json: a lingering --live */
    free(st);
    return rc;
}

static int file_exists(const char *dir, const char *name)
{
    char path[4400];
    const size_t a = strlen(dir), b = strlen(name);
    if (a + b + 2 > sizeof path)
        return 0;
    memcpy(path, dir, a);
    path[a] = '/';
    memcpy(path + a + 1, name, b + 1);
    return access(path, F_OK) == 0;
}

int hw_cmd_optimize(int argc, char **argv)
{
    const char *cmd = "optimize", *out = NULL, *participant = NULL;
    opts o = {NULL, NULL, NULL, -1, -1, -1, -1, 0.0, 0.0, 0, 0, 0, {0.0}, 0, 0, 0, 0, 0, 0, {0}};
    hw_optimize_dds_init(&o.dds);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0, k;
        char msg[160];
        if ((k = hw_optimize_dds_option(&o.dds, a, v, msg, sizeof msg)) != 0) {
            if (k < 0)
                return hw_cmd_usage_error(cmd, USAGE, "%s", msg);
            i += k - 1;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        } else if (strcmp(a, "--resume") == 0) {
            o.resume = 1;
            continue;
        } else if (strcmp(a, "--extend") == 0) {
            o.resume = o.extend = 1;
            continue;
        } else if (strcmp(a, "--force") == 0) {
            o.force = 1;
            continue;
        } else if (strcmp(a, "--quiet") == 0) {
            o.quiet = 1;
            continue;
        } else if (strcmp(a, "--progress") == 0) {
            o.plain = 1;
            continue;
        } else if (v == NULL)
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s' or missing value", a);
        else if (strcmp(a, "--study") == 0)
            o.study = v;
        else if (strcmp(a, "--out") == 0)
            out = v;
        else if (strcmp(a, "--ref") == 0)
            o.ref = v;
        else if (strcmp(a, "--starts") == 0)
            o.starts = v;
        else if (strcmp(a, "--participant") == 0)
            participant = v;
        else if (strcmp(a, "--robust") == 0) {
            o.robust_set = 1;
            if (strcmp(v, "off") != 0) {
                char buf[256], *save = NULL, *t = NULL;
                long nt = 0;
                snprintf(buf, sizeof buf, "%s", v);
                bad = (t = strtok_r(buf, ",", &save)) == NULL || hw_cmd_parse_long(t, 1, 1000, &nt);
                o.robust_nscales = 0;
                while (!bad && (t = strtok_r(NULL, ",", &save)) != NULL) {
                    double sc = 0.0;
                    bad = o.robust_nscales == HW_STUDY_MAX_RSCALES || hw_cmd_parse_double(t, &sc) ||
                          !(sc > 0.0 && sc < 1.0);
                    if (!bad)
                        o.robust_scale[o.robust_nscales++] = sc;
                }
                if (bad || o.robust_nscales == 0)
                    return hw_cmd_usage_error(cmd, USAGE, "--robust '%s': expected N,S[,S...] (N "
                                              "1..1000 trials, 1..%d scales 0 < S < 1) or off", v,
                                              HW_STUDY_MAX_RSCALES);
                o.robust_trials = (int)nt;
            }
        }
        else if (strcmp(a, "--pop") == 0)
            bad = hw_cmd_parse_long(v, 4, 100000, &o.pop) || o.pop % 2 != 0;
        else if (strcmp(a, "--generations") == 0)
            bad = hw_cmd_parse_long(v, 1, 1000000, &o.gens);
        else if (strcmp(a, "--seed") == 0)
            bad = hw_cmd_parse_long(v, 0, 0x7fffffffffffffffL, &o.seed);
        else if (strcmp(a, "--workers") == 0) {
            o.workers_set = 1;
            if (strcmp(v, "auto") == 0)
                o.workers = -1;
            else if (hw_cmd_parse_long(v, 0, 1024, &o.workers) != 0)
                return hw_cmd_usage_error(cmd, USAGE,
                                          "--workers '%s': expected auto or 0..1024 worker processes",
                                          v);
        } else if (strcmp(a, "--duration") == 0)
            bad = hw_cmd_parse_double(v, &o.duration) || !hw_walker_duration_ok(o.duration);
        else if (strcmp(a, "--timeout") == 0)
            bad = hw_cmd_parse_double(v, &o.timeout) || !(o.timeout > 0);
        else
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", a);
        if (bad)
            return hw_cmd_usage_error(cmd, USAGE, "bad value '%s' for %s", v, a);
        i++;
    }
    if (!o.study)
        return hw_cmd_usage_error(cmd, USAGE, "--study is required");
    if (!out)
        return hw_cmd_usage_error(cmd, USAGE, "--out is required");
    if (o.resume && o.force)
        return hw_cmd_usage_error(cmd, USAGE, "give --resume (or --extend) or --force, not both");
    if (o.ref && strlen(o.ref) >= HW_STUDY_PATH)
        return hw_cmd_usage_error(cmd, USAGE, "--ref: path too long");
    if (!participant)
        return optimize_one(&o, NULL, out);
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    char pbuf[4200], thesis[4200];
    int rc = hw_cmd_participants(cmd, USAGE, participant,
                                 hw_data_path("participants.csv", pbuf, sizeof pbuf), pp,
                                 HW_MAX_PARTICIPANTS, &np);
    if (rc != 0)
        return rc;
    if (strcmp(participant, "all") != 0)
        return optimize_one(&o, &pp[0], out);
    /* the nine studies one after another, each resumable in its own folder */
    if (hw_cmd_out_dir(cmd, out))
        return 1;
    char dirs[HW_MAX_PARTICIPANTS][4200];
    const char *dp[HW_MAX_PARTICIPANTS];
    int ids[HW_MAX_PARTICIPANTS];
    for (int k = 0; k < np; k++) {
        snprintf(dirs[k], sizeof dirs[k], "%s/p%d", out, pp[k].id);
        dp[k] = dirs[k];
        ids[k] = pp[k].id;
        if (o.resume && !o.extend && file_exists(dirs[k], "summary.json")) {
            if (!o.quiet)
                fprintf(stderr, "hillwalk optimize: participant %d: finished in %s; not run again\n",
                        pp[k].id, dirs[k]);
            continue;
        }
        opts ok = o;
        ok.resume = o.resume && file_exists(dirs[k], "checkpoint.txt");
        ok.extend = ok.resume && o.extend;
        if (!o.quiet)
            fprintf(stderr, "hillwalk optimize: participant %d of %d (%g kg, leg %g m) into %s\n",
                    pp[k].id, np, pp[k].mass, pp[k].leg_length, dirs[k]);
        if (optimize_one(&ok, &pp[k], dirs[k]) != 0) {
            fprintf(stderr, "hillwalk optimize: participant %d failed; the others are not run "
                    "(rerun with --resume to continue)\n", pp[k].id);
            return 1;
        }
    }
    char err[1024];
    if (hw_ch3_participants_write(out, dp, ids, np, hw_data_path("endo2012", thesis, sizeof thesis),
                                  err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk optimize: the tables over the participants: %s\n", err);
        return 1;
    }
    if (!o.quiet)
        fprintf(stderr, "hillwalk optimize: Tables 3.2-3.6 over %d participants in %s\n", np, out);
    return 0;
}
