/* hillwalk nsga2 — NSGA-II on a shipped benchmark problem.  Writes to --out DIR:
 *   front.csv        feasible first front of the final population (objectives then variables, %.17g)
 *   population.csv   the whole final population (variables, objectives, cv, rank, crowding, status)
 *   log.csv          one row per generation (evaluations, failures, best per objective, HV and IGD
 *                    where --hv-every and --igd-every compute them, else empty)
 *   indicators.json  hypervolume at the stated reference point, IGD against data/pareto-fronts/
 *   checkpoint.txt   the run's state (nsga2/checkpoint.c), written during the run as
 *                    --checkpoint-every says and after the last generation; --resume uses it
 *   budget.csv       after --extend raised the budget: the budgets from the generation each
 *                    took force (hw_nsga2_budget_note)
 * The checkpoint records the problem, sizes, settings, budget, HV reference and IGD reference front:
 * --resume refuses one of another run, naming what differs, or of another budget (--extend raises
 * it: the files are then those of a run of that budget from the start), and a new run refuses to
 * overwrite one (--force).
 * Progress: one updating line on a terminal's stderr (--progress: one line per generation on any
 * stream, --quiet: none); a one-line summary at the end always (but with --quiet). */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/farm_kinds.h"
#include "dds/farm.h"
#include "apps/progress.h"
#include "report/nsga2_out.h"
#include "report/report.h"
#include "dds/progress.h"
#include "nsga2/nsga2.h"
#include "report/json.h"

static const char *const USAGE =
    "hillwalk nsga2 --problem NAME [--pop N] [--evals E | --generations G] [--seed S]\n"
    "       [--workers W|auto] [--timeout SEC] [--out DIR] [--resume | --extend | --force] [--nobj M]\n"
    "       [--nvar N] [--eta-c X] [--eta-m X] [--pc P] [--pm P] [--hv-ref a,b,..] [--ref-front FILE]\n"
    "       [--checkpoint-every G|Ts] [--hv-every G|end] [--igd-every G|end] [--eval-delay-ms D]\n"
    "       [--progress | --quiet] [--live [--live-linger S]] [--farm [--farm-wait S]\n"
    "       [--farm-deadline S]] [--domain N] [--study-id ID]\n"
    "  --problem NAME      ZDT1 ZDT2 ZDT3 ZDT4 ZDT6 DTLZ1..DTLZ7 BNH SRN TNK OSY CONSTR\n"
    "  --pop N             population size, even (default 100)\n"
    "  --evals E           evaluation budget (default 25000), or\n"
    "  --generations G     generations after the initial population\n"
    "  --seed S            random seed (default 1); same seed, same front, whatever --workers\n"
    "  --workers W|auto    worker processes 0..1024, 0 = serial in-process (default auto: times a\n"
    "                      few evaluations and takes one worker per core when that saves at\n"
    "                      least a fifth of the serial time over the pool's round trip, else 0);\n"
    "                      with --farm: W local processes evaluate besides the workers on the\n"
    "                      domain (default with --farm: none)\n"
    "  --timeout SEC       per evaluation in a worker; a slower one counts as failed (default 0: none)\n"
    "  --out DIR           output folder (default out/nsga2-NAME)\n"
    "  --resume            continue the run whose checkpoint.txt is in DIR (same problem, settings\n"
    "                      and budget, else refused naming what differs)\n"
    "  --extend            --resume to the larger budget --evals or --generations gives\n"
    "  --force             start a new run into a DIR that holds a checkpoint (else refused)\n"
    "  --nobj M            objectives of a DTLZ problem (default 2)\n"
    "  --nvar N            variables (default: the problem's)\n"
    "  --eta-c X           SBX crossover distribution index (default 20)\n"
    "  --eta-m X           polynomial mutation distribution index (default 20)\n"
    "  --pc P              crossover probability (default 0.9)\n"
    "  --pm P              mutation probability per variable (default 1/nvar)\n"
    "  --hv-ref a,b,..     hypervolume reference point (default: the problem's)\n"
    "  --ref-front FILE    reference front for IGD (default DATA/pareto-fronts/NAME[.MD].pf)\n"
    "  --hv-every G|end    hypervolume in log.csv (empty in the other rows) at generation 0, every\n"
    "                      G-th and the last (end: the last only; default 10)\n"
    "  --igd-every G|end   IGD likewise (default end)\n"
    "  --indicators-every G|end  both\n"
    "  --checkpoint-every G|Ts  write checkpoint.txt after generation 0 and every G-th, or (Ts)\n"
    "                      after the first generation ending T s after the last write (or the\n"
    "                      start); always after the last one (default 1s)\n"
    "  --eval-delay-ms D   sleep D ms in every evaluation (to test kill/resume and the pool)\n"
    "  --progress          a status line per generation on stderr (default when it is a terminal)\n"
    "  --quiet             no status lines\n"
    "  --live              publish each generation on DDS (reliable, transient-local; `hillwalk\n"
    "                      monitor`): front (f1, f2) as (R, COT), hypervolume, evaluations\n"
    "  --domain N          DDS domain id 0..230 (default: CYCLONEDDS_URI's, else 0)\n"
    "  --study-id ID       the run's key on the domain, 1..63 characters (default nsga2-NAME-pid)\n"
    "  --live-linger S     keep the last generation available to late monitors S s (default 0)\n"
    "  --farm              evaluate on the `hillwalk worker` processes of the DDS domain, with a\n"
    "                      local pool only if --workers is given (same front as a serial run,\n"
    "                      whatever the mix; workers may join, leave or be killed during the run)\n"
    "  --farm-wait S       with --farm: fail when no worker has been live for S s (default 60)\n"
    "  --farm-deadline S   with --farm: a task without a result after S s stalls its worker and is\n"
    "                      retried alone; past S again it fails (default with --timeout T: 2 T + 10,\n"
    "                      else none)";

/* Forked worker processes at most: beyond this a typo (--workers 100000) would fork-bomb the host. */
#define MAX_WORKERS 1024

/* A CSV row built in memory and written at once: room for cols numbers of hw_fmt_g17 with their
 * separators and TAIL_MAX characters more. */
#define TAIL_MAX 160
typedef struct csv_row {
    char *b;
    size_t n;
} csv_row;

static int row_alloc(csv_row *r, int cols)
{
    r->n = 0;
    r->b = malloc((size_t)cols * (HW_FMT_G17_MAX + 1) + TAIL_MAX);
    return r->b != NULL;
}

/* sep (if not '\0') then v as "%.17g" (hw_fmt_g17: the same bytes, without printf's cost) */
static void row17(csv_row *r, char sep, double v)
{
    if (sep)
        r->b[r->n++] = sep;
    r->n += (size_t)hw_fmt_g17(r->b + r->n, v);
}

/* at most TAIL_MAX - 1 characters in all per row */
static void row_str(csv_row *r, const char *s)
{
    size_t len = strlen(s);
    memcpy(r->b + r->n, s, len);
    r->n += len;
}

static void row_long(csv_row *r, long v)
{
    r->n += hw_fmt_long(r->b + r->n, v);
}

static void row_end(csv_row *r, FILE *fp)
{
    r->b[r->n++] = '\n';
    fwrite(r->b, 1, r->n, fp);
    r->n = 0;
}

typedef struct cli_log {
    FILE *fp;
    int m;
    const double *ref_front;
    int nref;
    hw_progress *live; /* --live: the generation is published too (NULL = not) */
    int walkers;
    const hw_farm *farm; /* --farm: walkers are its live slots */
    hw_cli_progress pr; /* the progress line */
    long total_evals;   /* for the line: the budget in evaluations (0: by generations) */
    int total_gens;
    int nfront;         /* the last generation's front size, hypervolume and IGD, for the summary */
    double hv, igd;     /* the latest computed (NAN before the first) */
    int hv_every;       /* --hv-every, --igd-every: at generation 0, every this many and the last */
    int igd_every;      /* (INDICATORS_END: the last only) */
    const hw_nsga2 *run;
    /* the last generation's front and indicators, for the final files (computed once) */
    int *last_front;    /* malloc'd, NULL until the last generation is logged */
    int last_k;
    double last_hv, last_igd;
    csv_row row;        /* log.csv's row being built */
    double flushed;     /* monotonic time log.csv was last flushed, s */
} cli_log;

/* --workers auto: a worker's round trip per evaluation (socket write, read, wake-up), s: above what
 * bench_nsga2 part 2 measures, so that the choice errs towards staying in the process. */
#define AUTO_ROUNDTRIP_S 50e-6

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* --workers auto: the workers of a pool, or 0 (serial, in this process) when a pool cannot pay.
 * The cost c of one evaluation is timed in this process at points spread over the problem's box (a
 * generator of its own: the run's random stream is untouched, and the front does not depend on the
 * choice) for 20 ms or 64 evaluations, whichever comes first (with --eval-delay-ms, c is at least
 * the delay and nothing is timed).  W workers, one per core, pay when (c + o)/W <= 0.8 c with o the
 * round trip AUTO_ROUNDTRIP_S: at least a fifth of the serial time saved.  *cost gets c (s). */
static int auto_workers(hw_nsga2_cli_eval *ce, double *cost)
{
    long nc = sysconf(_SC_NPROCESSORS_ONLN);
    int W = nc > 0 ? (int)(nc < MAX_WORKERS ? nc : MAX_WORKERS) : 1;
    const hw_nsga2_problem *p = &ce->b.prob;
    double c = ce->delay_ms > 0 ? 1e-3 * ce->delay_ms : 0.0;
    if (ce->delay_ms == 0) {
        double x[HW_NSGA2_BENCH_MAXVAR], f[64], g[64];
        hw_nsga2_rng r;
        hw_nsga2_rng_seed(&r, 0x5eed);
        int k = 0;
        double t0 = mono_s(), t = t0;
        do {
            for (int j = 0; j < p->nvar; j++)
                x[j] = p->lower[j] + (p->upper[j] - p->lower[j]) * hw_nsga2_rng_uniform(&r);
            hw_nsga2_cli_eval_fn(ce, x, f, g);
            k++;
            t = mono_s();
        } while (k < 64 && t - t0 < 0.02);
        c = (t - t0) / k;
    }
    *cost = c;
    return W > 1 && (c + AUTO_ROUNDTRIP_S) / W <= 0.8 * c ? W : 0;
}



/* IGD against ref (NAN without a reference front) of the feasible first front of pop, the k points
 * idx as hw_nsga2_front_indices gives them (k < 0: that failed, NAN). */
static double front_igd(const hw_nsga2_pop *pop, const int *idx, int k, const double *ref, int nref)
{
    if (ref == NULL || k < 0)
        return NAN;
    int m = pop->nobj;
    double v = k == 0 ? HUGE_VAL : (double)NAN;
    double *f = k > 0 ? malloc(sizeof *f * (size_t)k * (size_t)m) : NULL;
    if (f != NULL) {
        for (int j = 0; j < k; j++)
            memcpy(f + (size_t)j * m, pop->f + (size_t)idx[j] * m, sizeof *f * (size_t)m);
        v = hw_nsga2_igd(k, m, f, nref, ref);
    }
    free(f);
    return v;
}

/* --hv-every/--igd-every end: at the last generation only (hw_nsga2_config.hv_every < 0) */
#define INDICATORS_END (-1)

/* G|end of --hv-every, --igd-every, --indicators-every into *every; nonzero if it is neither */
static int parse_every(const char *v, long *every)
{
    if (strcmp(v, "end") == 0) {
        *every = INDICATORS_END;
        return 0;
    }
    return hw_cmd_parse_long(v, 1, 1000000000L, every);
}

/* whether an indicator computed every `every` generations (or INDICATORS_END) is due at gen */
static int indicator_due(int every, int gen, int last)
{
    return last || (every != INDICATORS_END && gen % every == 0);
}

/* ", hv X, IGD Y" for those of hv and igd that are finite (the latest computed) into buf */
static const char *indicators_str(char *buf, size_t n, double hv, double igd)
{
    int len = isfinite(hv) ? snprintf(buf, n, ", hv %.6g", hv) : 0;
    if (len < 0)
        len = 0;
    buf[len] = '\0';
    if (isfinite(igd) && (size_t)len < n)
        snprintf(buf + len, n - (size_t)len, ", IGD %.4g", igd);
    return buf;
}

static int on_gen(void *ctx, const hw_nsga2_progress *p)
{
    cli_log *l = ctx;
    csv_row *row = &l->row;
    row_long(row, p->generation);
    row->b[row->n++] = ',';
    row_long(row, p->evals);
    row->b[row->n++] = ',';
    row_long(row, p->failures);
    row->b[row->n++] = ',';
    row_long(row, p->nfeasible);
    row->b[row->n++] = ',';
    row_long(row, p->nfront);
    for (int k = 0; k < l->m; k++)
        row17(row, ',', p->best[k]);
    /* HV at the library's generations (hw_nsga2_config.hv_every), IGD at its own; both at the last */
    const int done = hw_nsga2_done(l->run);
    if (indicator_due(l->hv_every, p->generation, done)) {
        row17(row, ',', p->hv);
        l->hv = p->hv;
    } else
        row_str(row, ","); /* not computed at this generation: an empty field */
    if (indicator_due(l->igd_every, p->generation, done)) {
        /* the front the library's hypervolume was computed on, else this generation's own */
        const int *front = p->front;
        int k = front ? p->nfront_distinct : -1, *own = NULL;
        if (front == NULL) {
            k = hw_nsga2_front_indices(p->pop, &own);
            front = own;
        }
        double igd = front_igd(p->pop, front, k, l->ref_front, l->nref);
        row17(row, ',', igd);
        l->igd = igd;
        if (done && k >= 0) { /* the final files use these */
            free(l->last_front);
            l->last_front = malloc(sizeof *l->last_front * (size_t)(k > 0 ? k : 1));
            if (l->last_front != NULL)
                memcpy(l->last_front, front, sizeof *front * (size_t)k);
            l->last_k = k, l->last_hv = p->hv, l->last_igd = igd;
        }
        free(own);
    } else
        row_str(row, ",");
    row_end(row, l->fp);
    /* in the file before the checkpoint of this generation (a resumed run keeps the rows up to it),
     * and at least every second for a reader following the run */
    double now = mono_s();
    if (p->checkpoint || now - l->flushed >= 1.0) {
        fflush(l->fp);
        l->flushed = now;
    }
    l->nfront = p->nfront;
    if (l->pr.tty || l->pr.lines) {
        char budget[64], ind[96];
        if (l->total_gens > 0)
            snprintf(budget, sizeof budget, "gen %d/%d, %ld evals", p->generation, l->total_gens, p->evals);
        else
            snprintf(budget, sizeof budget, "gen %d, %ld/%ld evals", p->generation, p->evals, l->total_evals);
        hw_cli_progress_update(&l->pr, 0, "hillwalk nsga2: %s, %ld failed, %d feasible, front %d%s", budget,
                               p->failures, p->nfeasible, p->nfront, indicators_str(ind, sizeof ind, l->hv, l->igd));
    }
    char err[256];
    int walkers = l->farm ? hw_farm_slots(l->farm) : l->walkers;
    hw_nsga2_progress pub = *p;
    pub.hv = l->hv; /* the latest computed (--hv-every), not NaN between */
    if (l->live && hw_progress_publish(l->live, &pub, walkers, 1.0, err, sizeof err) != 0) {
        hw_cli_progress_clear(&l->pr);
        fprintf(stderr, "hillwalk nsga2: --live: %s\n", err);
    }
    return 0;
}

static void default_ref(const hw_nsga2_bench *b, double *ref)
{
    int m = b->prob.nobj;
    for (int k = 0; k < m; k++)
        ref[k] = 1.0;
    const char *n = b->name;
    if (strcmp(n, "DTLZ7") == 0)
        ref[m - 1] = 2.0 * m;
    else if (strcmp(n, "BNH") == 0) {
        ref[0] = 140.0;
        ref[1] = 50.0;
    } else if (strcmp(n, "SRN") == 0) {
        ref[0] = 250.0;
        ref[1] = 50.0;
    } else if (strcmp(n, "TNK") == 0) {
        ref[0] = 1.2;
        ref[1] = 1.2;
    } else if (strcmp(n, "OSY") == 0) {
        ref[0] = 0.0;
        ref[1] = 80.0;
    } else if (strcmp(n, "CONSTR") == 0) {
        ref[0] = 1.0;
        ref[1] = 10.0;
    }
}

static int write_outputs(const char *dir, const hw_nsga2_bench *b, const hw_nsga2 *run, const double *ref,
                         const double *ref_front, int nref, const char *ref_path, const hw_nsga2_config *cfg,
                         int workers, cli_log *lg, char *err, size_t errn)
{
    const hw_nsga2_pop *p = hw_nsga2_population(run);
    int m = p->nobj, nv = p->nvar, *idx = NULL, k;
    /* the last generation's front and indicators when it was logged in this process (the same
     * population and functions, so the same values), else computed here (a finished run resumed) */
    const int known = lg->last_front != NULL;
    if (known) {
        idx = lg->last_front, k = lg->last_k;
        lg->last_front = NULL;
    } else
        k = hw_nsga2_front_indices(p, &idx);
    if (k < 0)
        return hw_errorf(err, errn, HW_ERR_NOMEM, "out of memory");
    char path[4200];
    snprintf(path, sizeof path, "%s/front.csv", dir);
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        free(idx);
        return hw_errorf(err, errn, HW_ERR_IO, "%s: %s", path, strerror(errno));
    }
    for (int j = 0; j < m; j++)
        fprintf(fp, "%sf%d", j ? "," : "", j + 1);
    for (int j = 0; j < nv; j++)
        fprintf(fp, ",x%d", j + 1);
    fputc('\n', fp);
    double *ff = malloc(sizeof *ff * (size_t)(k > 0 ? k : 1) * (size_t)m);
    csv_row row;
    int bad = !row_alloc(&row, m + nv + 2);
    for (int i = 0; i < k && !bad; i++) {
        for (int j = 0; j < m; j++) {
            row17(&row, j ? ',' : '\0', p->f[(size_t)idx[i] * m + j]);
            if (ff)
                ff[(size_t)i * m + j] = p->f[(size_t)idx[i] * m + j];
        }
        for (int j = 0; j < nv; j++)
            row17(&row, ',', p->x[(size_t)idx[i] * nv + j]);
        row_end(&row, fp);
    }
    bad |= fclose(fp) != 0;
    snprintf(path, sizeof path, "%s/population.csv", dir);
    if (!bad && (fp = fopen(path, "w")) != NULL) {
        for (int j = 0; j < nv; j++)
            fprintf(fp, "x%d,", j + 1);
        for (int j = 0; j < m; j++)
            fprintf(fp, "f%d,", j + 1);
        fprintf(fp, "cv,rank,crowding,status\n");
        for (int i = 0; i < p->n; i++) {
            for (int j = 0; j < nv; j++) {
                row17(&row, '\0', p->x[(size_t)i * nv + j]);
                row.b[row.n++] = ',';
            }
            for (int j = 0; j < m; j++) {
                row17(&row, '\0', p->f[(size_t)i * m + j]);
                row.b[row.n++] = ',';
            }
            row17(&row, '\0', p->cv[i]);
            row.b[row.n++] = ',';
            row_long(&row, p->rank[i]);
            row17(&row, ',', p->crowd[i]);
            row.b[row.n++] = ',';
            char why[128] = "ok";
            if (p->status[i] != HW_NSGA2_EVAL_OK)
                hw_nsga2_eval_describe(p->status[i], why, sizeof why);
            row_str(&row, why);
            row_end(&row, fp);
        }
        bad |= fclose(fp) != 0;
    } else
        bad = 1;
    free(row.b);
    double hv = NAN, igd = NAN;
    if (known && k > 0 && m <= 3) /* the library's hypervolume at cfg->hv_ref == ref */
        hv = lg->last_hv;
    else if (ff != NULL && m <= 5 && hw_nsga2_hypervolume(k, m, ff, ref, &hv) != 0)
        hv = NAN;
    if (known && k > 0)
        igd = lg->last_igd;
    else if (ref_front && ff && k > 0)
        igd = hw_nsga2_igd(k, m, ff, nref, ref_front);
    lg->hv = hv, lg->igd = igd, lg->nfront = k;
    /* the pictures: front against the reference, hypervolume and IGD by generation */
    char ferr[512];
    snprintf(path, sizeof path, "%s/front.svg", dir);
    if (ff && (k > 0 || nref > 0) && hw_nsga2_front_figure(path, b->name, m, k, ff, nref, ref_front, ferr, sizeof ferr))
        fprintf(stderr, "hillwalk nsga2: warning: %s\n", ferr);
    free(ff);
    free(idx);
    snprintf(path, sizeof path, "%s/indicators.json", dir);
    if ((fp = fopen(path, "w")) != NULL) {
        hw_json j;
        hw_json_init(&j, fp);
        hw_json_object(&j, NULL, 1);
        hw_json_str(&j, "problem", b->name);
        hw_json_build(&j);
        hw_json_int(&j, "nobj", m);
        hw_json_int(&j, "nvar", nv);
        hw_json_int(&j, "ncon", p->ncon);
        hw_json_int(&j, "pop", cfg->pop_size);
        hw_json_uint(&j, "seed", (unsigned long long)cfg->seed);
        hw_json_int(&j, "workers", workers);
        hw_json_num(&j, "eta_c", cfg->eta_c);
        hw_json_num(&j, "eta_m", cfg->eta_m);
        hw_json_num(&j, "pc", cfg->pc);
        hw_json_num(&j, "pm", cfg->pm < 0 ? 1.0 / nv : cfg->pm);
        hw_json_int(&j, "generations", hw_nsga2_generation(run));
        hw_json_int(&j, "evals", hw_nsga2_evals(run));
        hw_json_object(&j, "failures", 0);
        hw_json_int(&j, "total", hw_nsga2_failures(run));
        for (int kind = 1; kind <= HW_NSGA2_EVAL_LOST; kind++)
            hw_json_int(&j, hw_nsga2_eval_kind_string(kind), hw_nsga2_failures_of_kind(run, kind));
        hw_json_end(&j);
        int nfeas = 0;
        for (int i = 0; i < p->n; i++)
            nfeas += p->cv[i] <= 0.0;
        hw_json_int(&j, "feasible", nfeas);
        hw_json_int(&j, "front_size", k);
        hw_json_array(&j, "hv_ref", 0);
        for (int q = 0; q < m; q++)
            hw_json_num(&j, NULL, ref[q]);
        hw_json_end(&j);
        hw_json_num(&j, "hv", hv);
        hw_json_num(&j, "igd", igd);
        if (isfinite(igd)) {
            hw_json_str(&j, "igd_ref_front", ref_path);
            hw_json_int(&j, "igd_ref_points", nref);
        } else
            hw_json_null(&j, "igd_ref_front");
        hw_json_end(&j);
        bad |= hw_json_finish(&j) != 0;
        bad |= fclose(fp) != 0;
    } else
        bad = 1;
    if (bad)
        return hw_errorf(err, errn, HW_ERR_IO, "%s: cannot write the outputs", dir);
    return 0;
}

int hw_cmd_nsga2(int argc, char **argv)
{
    hw_cmd_nsga2_memory();
    const char *cmd = "nsga2", *problem = NULL, *out = NULL, *ref_path_opt = NULL, *hvref_opt = NULL;
    long pop = 100, evals = -1, gens = -1, seed = 1, workers = -1, nobj = 0, nvar = 0, delay = 0;
    double eta_c = 20.0, eta_m = 20.0, pc = 0.9, pm = -1.0, timeout = 0.0, ckpt_seconds = 1.0;
    long ckpt_every = 1, hv_every = 10, igd_every = INDICATORS_END;
    int resume = 0, extend = 0, force = 0, live = 0, farm = 0, workers_set = 0;
    hw_cli_progress_mode progress = HW_PROGRESS_AUTO;
    double farm_wait = 60.0, farm_deadline = 0.0;
    long domain = -1;
    double linger = 0.0;
    const char *study_id = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int takes = 1, bad = 0;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s\n", USAGE);
            return 0;
        } else if (strcmp(a, "--resume") == 0 || strcmp(a, "--extend") == 0) {
            resume = 1;
            extend |= a[2] == 'e';
            takes = 0;
        } else if (strcmp(a, "--force") == 0) {
            force = 1;
            takes = 0;
        } else if (strcmp(a, "--progress") == 0) {
            progress = HW_PROGRESS_LINES;
            takes = 0;
        } else if (strcmp(a, "--quiet") == 0) {
            progress = HW_PROGRESS_OFF;
            takes = 0;
        } else if (strcmp(a, "--live") == 0) {
            live = 1;
            takes = 0;
        } else if (strcmp(a, "--farm") == 0) {
            farm = 1;
            takes = 0;
        } else if (v == NULL) {
            if (strncmp(a, "--", 2) == 0 && strlen(a) > 2)
                return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s' or missing value", a);
            return hw_cmd_usage_error(cmd, USAGE, "unexpected argument '%s'", a);
        } else if (strcmp(a, "--problem") == 0)
            problem = v;
        else if (strcmp(a, "--out") == 0)
            out = v;
        else if (strcmp(a, "--ref-front") == 0)
            ref_path_opt = v;
        else if (strcmp(a, "--hv-ref") == 0)
            hvref_opt = v;
        else if (strcmp(a, "--pop") == 0)
            bad = hw_cmd_parse_long(v, 4, 1000000, &pop) || pop % 2 != 0;
        else if (strcmp(a, "--evals") == 0)
            bad = hw_cmd_parse_long(v, 1, 1000000000000L, &evals);
        else if (strcmp(a, "--generations") == 0)
            bad = hw_cmd_parse_long(v, 1, 100000000, &gens);
        else if (strcmp(a, "--seed") == 0)
            bad = hw_cmd_parse_long(v, 0, 0x7fffffffffffffffL, &seed);
        else if (strcmp(a, "--workers") == 0) {
            workers_set = 1;
            if (strcmp(v, "auto") == 0)
                workers = -1;
            else if (hw_cmd_parse_long(v, 0, MAX_WORKERS, &workers) != 0)
                return hw_cmd_usage_error(cmd, USAGE,
                                          "--workers '%s': expected auto or 0..%d worker processes",
                                          v, MAX_WORKERS);
        } else if (strcmp(a, "--nobj") == 0)
            bad = hw_cmd_parse_long(v, 2, 32, &nobj);
        else if (strcmp(a, "--nvar") == 0)
            bad = hw_cmd_parse_long(v, 2, HW_NSGA2_BENCH_MAXVAR, &nvar);
        else if (strcmp(a, "--domain") == 0)
            bad = hw_cmd_parse_long(v, 0, 230, &domain);
        else if (strcmp(a, "--study-id") == 0)
            bad = v[0] == '\0' || strlen(v) > 63, study_id = v;
        else if (strcmp(a, "--farm-wait") == 0)
            bad = hw_cmd_parse_double(v, &farm_wait) || !(farm_wait > 0 && farm_wait <= 1e6);
        else if (strcmp(a, "--farm-deadline") == 0)
            bad = hw_cmd_parse_double(v, &farm_deadline) || !(farm_deadline > 0 && farm_deadline <= 1e6);
        else if (strcmp(a, "--live-linger") == 0)
            bad = hw_cmd_parse_double(v, &linger) || linger < 0 || linger > 3600;
        else if (strcmp(a, "--eval-delay-ms") == 0)
            bad = hw_cmd_parse_long(v, 0, 60000, &delay);
        else if (strcmp(a, "--eta-c") == 0)
            bad = hw_cmd_parse_double(v, &eta_c) || eta_c < 0;
        else if (strcmp(a, "--eta-m") == 0)
            bad = hw_cmd_parse_double(v, &eta_m) || eta_m < 0;
        else if (strcmp(a, "--pc") == 0)
            bad = hw_cmd_parse_double(v, &pc) || pc < 0 || pc > 1;
        else if (strcmp(a, "--pm") == 0)
            bad = hw_cmd_parse_double(v, &pm) || pm < 0 || pm > 1;
        else if (strcmp(a, "--checkpoint-every") == 0) {
            size_t len = strlen(v);
            if (len > 1 && v[len - 1] == 's') {
                char num[64];
                snprintf(num, sizeof num, "%.*s", (int)(len - 1), v);
                bad = len - 1 >= sizeof num || hw_cmd_parse_double(num, &ckpt_seconds) || !(ckpt_seconds > 0) ||
                      ckpt_seconds > 1e6;
            } else {
                bad = hw_cmd_parse_long(v, 1, 100000000, &ckpt_every);
                ckpt_seconds = 0.0;
            }
        } else if (strcmp(a, "--hv-every") == 0)
            bad = parse_every(v, &hv_every);
        else if (strcmp(a, "--igd-every") == 0)
            bad = parse_every(v, &igd_every);
        else if (strcmp(a, "--indicators-every") == 0) {
            bad = parse_every(v, &hv_every);
            igd_every = hv_every;
        } else if (strcmp(a, "--timeout") == 0)
            bad = hw_cmd_parse_double(v, &timeout) || timeout < 0;
        else
            return hw_cmd_usage_error(cmd, USAGE, "unknown option '%s'", a);
        if (bad)
            return hw_cmd_usage_error(cmd, USAGE, "bad value '%s' for %s", v, a);
        i += takes;
    }
    if (problem == NULL)
        return hw_cmd_usage_error(cmd, USAGE, "--problem is required");
    if (resume && force)
        return hw_cmd_usage_error(cmd, USAGE, "--force starts a new run: give --resume (--extend) or --force, not both");
    if (extend && evals < 0 && gens < 0)
        return hw_cmd_usage_error(cmd, USAGE, "--extend needs the budget to extend to: --evals E or --generations G");
    if (evals > 0 && gens > 0)
        return hw_cmd_usage_error(cmd, USAGE, "give --evals or --generations, not both");
    if (evals > 0 && evals < pop)
        return hw_cmd_usage_error(cmd, USAGE, "--evals %ld is below the population size %ld", evals, pop);
    char err[512];
    hw_nsga2_cli_eval ce;
    ce.delay_ms = (int)delay;
    int st = hw_nsga2_bench_init(&ce.b, problem, (int)nobj, (int)nvar, err, sizeof err);
    if (st != 0)
        return hw_cmd_usage_error(cmd, USAGE, "%s", err);
    const hw_nsga2_problem *prob = &ce.b.prob;
    int m = prob->nobj;
    double ref[32];
    default_ref(&ce.b, ref);
    if (hvref_opt != NULL) {
        const char *s = hvref_opt;
        for (int k = 0; k < m; k++) {
            char *end;
            ref[k] = strtod(s, &end);
            if (end == s || !isfinite(ref[k]) || (k + 1 < m ? *end != ',' : *end != '\0'))
                return hw_cmd_usage_error(cmd, USAGE, "--hv-ref needs %d comma-separated numbers", m);
            s = end + 1;
        }
    }
    char dirbuf[4096], ref_path[4096], path[4200];
    if (out == NULL) {
        snprintf(dirbuf, sizeof dirbuf, "out/nsga2-%s", ce.b.name);
        out = dirbuf;
    }
    if (hw_cmd_out_dir("nsga2", out))
        return 1;
    /* reference front for IGD: --ref-front, else DATA/pareto-fronts/ (hw_data_path) */
    double *ref_front = NULL;
    int nref = 0;
    if (ref_path_opt != NULL)
        snprintf(ref_path, sizeof ref_path, "%s", ref_path_opt);
    else {
        char rel[128];
        if (strncmp(ce.b.name, "DTLZ", 4) == 0)
            snprintf(rel, sizeof rel, "pareto-fronts/%s.%dD.pf", ce.b.name, m);
        else
            snprintf(rel, sizeof rel, "pareto-fronts/%s.pf", ce.b.name);
        hw_data_path(rel, ref_path, sizeof ref_path);
    }
    if (access(ref_path, R_OK) == 0 || ref_path_opt != NULL) {
        if (hw_nsga2_front_load(ref_path, m, &ref_front, &nref, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk nsga2: %s\n", err);
            return 1;
        }
    } else if (strncmp(ce.b.name, "ZDT", 3) == 0 || strncmp(ce.b.name, "DTLZ", 4) == 0) {
        /* a shipped benchmark whose front should be there: say that IGD is missing, and why */
        fprintf(stderr, "hillwalk nsga2: no reference front %s (HILLWALK_DATA?): IGD not computed\n",
                ref_path);
    }

    /* what the checkpoint belongs to beyond the run's own settings: the problem, and the references
     * the log's HV and IGD columns are computed against (a resumed log must stay consistent) */
    char hvref_s[32 * 32] = "", front_s[24] = "none";
    for (int k = 0; k < m; k++) {
        size_t len = strlen(hvref_s);
        snprintf(hvref_s + len, sizeof hvref_s - len, "%s%.17g", k ? " " : "", ref[k]);
    }
    if (ref_front != NULL) {
        uint64_t h = HW_NSGA2_HASH_INIT;
        if (hw_nsga2_hash_file(ref_path, &h, err, sizeof err) != 0) {
            fprintf(stderr, "hillwalk nsga2: %s\n", err);
            free(ref_front);
            return 1;
        }
        snprintf(front_s, sizeof front_s, "%016llx", (unsigned long long)h);
    }
    const hw_nsga2_id_field idf[2] = {{"hv_ref", hvref_s}, {"igd_ref_front", front_s}};

    hw_nsga2_config cfg = hw_nsga2_default_config();
    cfg.pop_size = (int)pop;
    cfg.max_evals = evals > 0 ? evals : (gens > 0 ? 0 : 25000);
    cfg.generations = gens > 0 ? (int)gens : 0;
    cfg.seed = (uint64_t)seed;
    cfg.eta_c = eta_c;
    cfg.eta_m = eta_m;
    cfg.pc = pc;
    cfg.pm = pm;
    cfg.hv_ref = m <= 3 ? ref : NULL; /* HSO costs O(N^(M-1)): per generation only up to 3 objectives */
    cfg.progress = NULL; /* the progress line is this command's (on_gen) */
    cfg.hv_every = (int)hv_every;
    char ckpt[4200];
    snprintf(ckpt, sizeof ckpt, "%s/checkpoint.txt", out);
    cfg.checkpoint_path = ckpt;
    cfg.checkpoint_every = (int)ckpt_every;
    cfg.checkpoint_seconds = ckpt_seconds;
    cfg.identity.name = ce.b.name;
    cfg.identity.program = "hillwalk nsga2";
    cfg.identity.fields = idf;
    cfg.identity.nfields = 2;
    snprintf(path, sizeof path, "%s/log.csv", out);
    cli_log lg = {NULL, m, ref_front, nref, NULL, 1, NULL, {0}, cfg.max_evals, cfg.generations, 0, NAN, NAN,
                  (int)hv_every, (int)igd_every, NULL, NULL, 0, NAN, NAN, {NULL, 0}, 0.0};
    hw_cli_progress_init(&lg.pr, stderr, progress);
    cfg.on_generation = on_gen;
    cfg.on_generation_ctx = &lg;

    hw_nsga2 *run = NULL;
    hw_nsga2_pool *pool = NULL;
    hw_farm *farm_ev = NULL;
    int rc = 1;
    if ((st = hw_nsga2_create(&run, &cfg, prob, err, sizeof err)) != 0) {
        fprintf(stderr, "hillwalk nsga2: %s\n", err);
        goto done;
    }
    lg.run = run;
    const int mode = extend ? HW_NSGA2_BEGIN_EXTEND : resume ? HW_NSGA2_BEGIN_RESUME : HW_NSGA2_BEGIN_NEW;
    char budget_csv[4200];
    snprintf(budget_csv, sizeof budget_csv, "%s/budget.csv", out);
    if ((st = hw_nsga2_checkpoint_begin(run, ckpt, mode, force, err, sizeof err)) != 0) {
        const char *what = extend ? "extend" : "resume";
        if (!resume)
            fprintf(stderr, "hillwalk nsga2: %s (--resume, --force)\n", err);
        else if (st == HW_ERR_INVALID)
            fprintf(stderr, "hillwalk nsga2: cannot %s: %s\n  to start this folder over: the same command "
                    "without --%s, with --force\n", what, err, what);
        else
            fprintf(stderr, "hillwalk nsga2: cannot %s: %s%s\n", what, err, st == HW_ERR_LIMIT ? " (--extend)" : "");
        goto done;
    }
    if (resume && hw_nsga2_budget_note(run, budget_csv, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk nsga2: %s\n", err);
        goto done;
    } else if (!resume)
        remove(budget_csv);
    if (resume) {
        /* the last kept row was logged as the last generation (indicators computed) if the run
         * ended there; continued, it keeps only those due at its generation */
        const int g = hw_nsga2_generation(run), more = !hw_nsga2_done(run);
        const unsigned blank = more ? (indicator_due((int)hv_every, g, 0) ? 0u : 2u) |
                                          (indicator_due((int)igd_every, g, 0) ? 0u : 1u)
                                    : 0u;
        if (hw_log_truncate(path, g, blank) != 0) {
            fprintf(stderr, "hillwalk nsga2: cannot resume: %s: %s\n", path, strerror(errno));
            goto done;
        }
        lg.fp = fopen(path, "a");
    } else {
        lg.fp = fopen(path, "w");
        if (lg.fp != NULL) {
            fprintf(lg.fp, "generation,evals,failures,feasible,front");
            for (int k = 0; k < m; k++)
                fprintf(lg.fp, ",best_f%d", k + 1);
            fprintf(lg.fp, ",hv,igd\n");
        }
    }
    if (lg.fp == NULL) {
        fprintf(stderr, "hillwalk nsga2: %s: %s\n", path, strerror(errno));
        goto done;
    }
    if (!row_alloc(&lg.row, m + 7)) { /* 5 counts, the best of each objective, HV, IGD */
        fprintf(stderr, "hillwalk nsga2: out of memory\n");
        goto done;
    }
    hw_nsga2_serial ser = {hw_nsga2_cli_eval_fn, &ce};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&ser);
    int nw = 0;
    char sid[64];
    if (study_id)
        snprintf(sid, sizeof sid, "%s", study_id);
    else
        snprintf(sid, sizeof sid, "nsga2-%s-%ld", ce.b.name, (long)getpid());
    const int local = !farm || workers_set; /* with --farm a local pool only when asked for */
    if (local && workers < 0) {
        double cost = 0.0;
        workers = auto_workers(&ce, &cost);
        if (progress != HW_PROGRESS_OFF)
            fprintf(stderr, "hillwalk nsga2: --workers auto: %.3g ms per evaluation: %s\n", 1e3 * cost,
                    workers ? "a pool of one worker per core" : "serial, in this process (a pool cannot pay)");
    }
    /* the local pool (also beside the farm with --workers) before DDS: its children do not inherit
     * the DDS threads */
    if (local && workers != 0) {
        hw_nsga2_pool_def pd = hw_nsga2_default_pool_def();
        pd.workers = workers < 0 ? 0 : (int)workers;
        pd.timeout = timeout;
        if ((st = hw_nsga2_pool_create(&pool, &pd, prob, hw_nsga2_cli_eval_fn, &ce, err, sizeof err)) != 0) {
            fprintf(stderr, "hillwalk nsga2: %s\n", err);
            goto done;
        }
        ev = hw_nsga2_pool_evaluator(pool);
        nw = hw_nsga2_pool_workers(pool);
        lg.walkers = nw;
    }
    hw_nsga2_evaluator local_ev = ev;
    if (farm) {
        char content[256], prog[160];
        int len = hw_farm_nsga2_content(&ce, content, sizeof content);
        hw_farm_def fd = {.domain = (int)domain, .study_id = sid, .program = hw_farm_program(prog, sizeof prog),
                          .kind = "nsga2", .content = content, .content_len = len > 0 ? (size_t)len : 0,
                          .timeout = timeout, .wait_s = farm_wait, .log = stderr,
                          .deadline = farm_deadline > 0 ? farm_deadline : timeout > 0 ? 2 * timeout + 10 : 0,
                          .local = pool ? &local_ev : NULL, .local_slots = nw};
        if ((st = hw_farm_open(&farm_ev, &fd, prob, err, sizeof err)) != 0) {
            fprintf(stderr, "hillwalk nsga2: --farm: %s\n", err);
            goto done;
        }
        ev = hw_farm_evaluator(farm_ev);
        lg.farm = farm_ev;
    }
    /* after the pool has forked its workers: they do not inherit the DDS threads */
    if (live) {
        if ((st = hw_progress_open(&lg.live, (int)domain, sid, linger, err, sizeof err)) != 0) {
            fprintf(stderr, "hillwalk nsga2: --live: %s\n", err);
            goto done;
        }
    }
    if (!(hw_nsga2_generation(run) >= 0 && hw_nsga2_done(run)) &&
        (st = hw_nsga2_solve(run, &ev, err, sizeof err)) != 0) {
        hw_cli_progress_clear(&lg.pr);
        fprintf(stderr, "hillwalk nsga2: %s\n", err);
        goto done;
    }
    hw_cli_progress_clear(&lg.pr);
    fflush(lg.fp); /* the hypervolume figure reads the log */
    if ((st = write_outputs(out, &ce.b, run, ref, ref_front, nref, ref_path, &cfg, nw, &lg, err, sizeof err)) != 0) {
        fprintf(stderr, "hillwalk nsga2: %s\n", err);
        goto done;
    }
    if (hw_nsga2_hv_figure(out, ce.b.name, err, sizeof err) != 0)
        fprintf(stderr, "hillwalk nsga2: warning: %s\n", err);
    if (hw_report_build(out, NULL, err, sizeof err) != 0)
        fprintf(stderr, "hillwalk nsga2: warning: %s\n", err);
    if (progress != HW_PROGRESS_OFF) {
        char ind[96];
        fprintf(stderr, "hillwalk nsga2: %s: %d generations, %ld evaluations, %ld failed, front %d%s; results in %s\n",
                ce.b.name, hw_nsga2_generation(run), hw_nsga2_evals(run), hw_nsga2_failures(run), lg.nfront,
                indicators_str(ind, sizeof ind, lg.hv, lg.igd), out);
    }
    rc = 0;
done:
    hw_cli_progress_clear(&lg.pr);
    hw_progress_close(lg.live);
    if (lg.pr.tty || lg.pr.lines)
        hw_farm_log_stats(farm_ev, stderr, "hillwalk nsga2");
    hw_farm_close(&farm_ev);
    hw_nsga2_pool_destroy(&pool);
    hw_nsga2_destroy(&run);
    if (lg.fp != NULL)
        fclose(lg.fp);
    free(lg.last_front);
    free(lg.row.b);
    free(ref_front);
    return rc;
}
