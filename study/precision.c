/* hillwalk — the work-precision study (study/precision.h).  Starts are the outer loop: a start's
 * reference run is kept (its coordinates at the output times and its controller transitions) while
 * every setting and rung of that start runs against it, then dropped. */
#include "study/precision.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"

/* Integrator keys a setting may carry (rtol and atol are the ladder's; a per-part atol is scaled
 * with the rung as the model's are). */
static const char *const setting_keys[] = {"max_order", "static_elim", "jac_every", "setup_every",
                                           "jac_keep",  "init_step",   "max_step", "event_step",
                                           "nl_coef",   "nl_iters",    "eta_cf",   "eta_fixed",
                                           "atol_q",    "atol_qd",     "atol_a",   "atol_lce",
                                           "atol_energy", "atol_lce_lopt", NULL};

int hw_prec_setting_parse(hw_prec_setting *s, const hw_walker_model *m, const char *spec, char *err,
                          size_t n)
{
    memset(s, 0, sizeof *s);
    s->jacobian = -1;
    if (spec == NULL || strlen(spec) >= sizeof s->spec)
        return hw_errorf(err, n, HW_ERR_INVALID, "setting '%.40s': expected NAME[+KEY=VALUE...] of at "
                         "most %d characters", spec ? spec : "", HW_PREC_SPEC_MAX - 1);
    memcpy(s->spec, spec, strlen(spec) + 1);
    char buf[HW_PREC_SPEC_MAX];
    memcpy(buf, spec, strlen(spec) + 1);
    char *save = NULL, *tok = strtok_r(buf, "+", &save);
    if (tok == NULL || (strcmp(tok, "klu") != 0 && strcmp(tok, "dense") != 0))
        return hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': expected klu or dense before any "
                         "+KEY=VALUE, got '%s'", spec, tok ? tok : "");
    s->solver = strcmp(tok, "klu") == 0 ? HW_SOLVER_KLU : HW_SOLVER_DENSE;
    hw_walker_model *mc = malloc(sizeof *mc);
    if (mc == NULL)
        return hw_errorf(err, n, HW_ERR_NOMEM, "setting '%s': out of memory", spec);
    *mc = *m;
    int st = 0;
    while (st == 0 && (tok = strtok_r(NULL, "+", &save)) != NULL) {
        char *eq = strchr(tok, '=');
        if (eq == NULL || eq == tok || eq[1] == '\0') {
            st = hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': '%s': expected KEY=VALUE", spec, tok);
            break;
        }
        *eq = '\0';
        const char *key = tok, *val = eq + 1;
        if (strcmp(key, "jacobian") == 0) {
            if (strcmp(val, "fd") == 0 || strcmp(val, "analytic") == 0) {
                s->jacobian = val[0] == 'f' ? HW_WALKER_JAC_FD : HW_WALKER_JAC_ANALYTIC;
                continue;
            }
            st = hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': jacobian: expected fd or analytic, got "
                           "'%s'", spec, val);
            break;
        }
        int known = 0;
        for (int i = 0; setting_keys[i]; i++)
            known |= strcmp(setting_keys[i], key) == 0;
        if (!known) {
            st = hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': unknown key '%s' (expected jacobian, "
                           "max_order, static_elim, jac_every, setup_every, jac_keep, init_step, "
                           "max_step, event_step, nl_coef, nl_iters, eta_cf, eta_fixed or a per-part atol "
                           "(atol_q, atol_qd, atol_a, atol_lce, atol_energy, atol_lce_lopt, scaled with the "
                           "rung); the "
                           "tolerances are the ladder's, --rtol)", spec, key);
            break;
        }
        if (s->nkeys == HW_PREC_MAX_KEYS) {
            st = hw_errorf(err, n, HW_ERR_LIMIT, "setting '%s': more than %d keys", spec, HW_PREC_MAX_KEYS);
            break;
        }
        char *end = NULL;
        double v = strtod(val, &end);
        if (end == val || *end != '\0' || !isfinite(v)) {
            st = hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': %s: expected a number, got '%s'", spec,
                           key, val);
            break;
        }
        char path[64], msg[256];
        snprintf(path, sizeof path, "integrator.%s", key);
        if (hw_walker_set_param(mc, path, v, msg, sizeof msg) != 0) {
            st = hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': %s", spec, msg);
            break;
        }
        snprintf(s->key[s->nkeys], sizeof s->key[0], "%s", key);
        s->value[s->nkeys++] = v;
    }
    free(mc);
    return st;
}

hw_prec_run *hw_precision_at(const hw_precision *p, int s, int r, int k)
{
    return &p->run[((long)s * p->nrungs + r) * p->nstarts + k];
}

/* What a start's reference keeps for the comparisons. */
typedef struct ref_keep {
    int nq, nrec, nlog;
    double *t, *q;          /* (nrec), (nrec * nq) */
    hw_ctrl_record *log;    /* (nlog) */
} ref_keep;

static void ref_free(ref_keep *r)
{
    free(r->t);
    free(r->q);
    free(r->log);
    memset(r, 0, sizeof *r);
}

/* One walk of model m (already set up), its measures into *out; keep (may be NULL) receives the
 * record's coordinates and the transitions; cmp (may be NULL) is the reference to compare with. */
static int walk(const hw_walker_model *m, hw_prec_run *out, ref_keep *keep, const ref_keep *cmp,
                hw_gait_summary *g, char *err, size_t n)
{
    memset(out, 0, sizeof *out);
    hw_walker w;
    if (hw_walker_init(&w, m, err, n) != 0)
        return HW_ERR_INVALID;
    int st = hw_walker_run(&w);
    if (st != 0) {
        hw_errorf(err, n, st, "%s", w.message);
        hw_walker_deinit(&w);
        return st;
    }
    out->outcome = w.outcome;
    out->t_end = w.t_end;
    out->rhs = w.stats.rhs_evals;
    out->rhs_jac = w.stats.rhs_evals_jac;
    out->steps = w.stats.steps;
    out->jac_evals = w.stats.jac_evals;
    out->wall = w.wall;
    char gerr[256];
    if (hw_gait_summarise(&w, NULL, g, gerr, sizeof gerr) == 0) {
        out->speed = g->speed;
        out->step_length = g->step_length;
        out->cot = g->cot_metab;
    } else {
        out->speed = out->step_length = out->cot = (double)NAN;
    }
    const int nq = w.nq;
    out->e_speed = out->e_step = out->e_cot = out->e_events = out->e_traj = (double)NAN;
    if (cmp) {
        double e = 0.0;
        int nr = w.nrec < cmp->nrec ? w.nrec : cmp->nrec;
        for (int k = 0; k < nr; k++)
            for (int i = 0; i < nq; i++)
                e = fmax(e, fabs(w.rec[k].q[i] - cmp->q[(long)k * nq + i]));
        out->e_traj = nr > 0 ? e : (double)NAN;
        int nl = w.cd.nlog < cmp->nlog ? w.cd.nlog : cmp->nlog, k = 0;
        double et = 0.0;
        for (; k < nl; k++) {
            const hw_ctrl_record *a = &w.cd.log[k], *b = &cmp->log[k];
            if (a->machine != b->machine || a->leg != b->leg || a->to != b->to)
                break;
            et = fmax(et, fabs(a->t - b->t));
        }
        out->events_matched = k;
        out->events_ref = cmp->nlog;
        out->e_events = k > 0 ? et : (double)NAN;
    }
    if (keep) {
        keep->nq = nq;
        keep->nrec = w.nrec;
        keep->nlog = w.cd.nlog;
        keep->t = malloc((size_t)(w.nrec > 0 ? w.nrec : 1) * sizeof *keep->t);
        keep->q = malloc((size_t)(w.nrec > 0 ? w.nrec : 1) * (size_t)nq * sizeof *keep->q);
        keep->log = malloc((size_t)(w.cd.nlog > 0 ? w.cd.nlog : 1) * sizeof *keep->log);
        if (!keep->t || !keep->q || !keep->log) {
            hw_walker_deinit(&w);
            return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory keeping the reference run");
        }
        for (int k = 0; k < w.nrec; k++) {
            keep->t[k] = w.rec[k].t;
            memcpy(keep->q + (long)k * nq, w.rec[k].q, (size_t)nq * sizeof(double));
        }
        if (w.cd.nlog > 0)
            memcpy(keep->log, w.cd.log, (size_t)w.cd.nlog * sizeof *keep->log);
    }
    hw_walker_deinit(&w);
    return 0;
}

/* Model of setting s (NULL: the model's own) at rung rtol, start offset dtheta, into m. */
static int setup(hw_walker_model *m, const hw_walker_model *base, const hw_prec_setting *s, double rtol,
                 double dtheta, char *err, size_t n)
{
    *m = *base;
    if (s) {
        m->cfg.solver = s->solver;
        if (s->jacobian >= 0)
            m->jacobian = (hw_walker_jacobian)s->jacobian;
        for (int i = 0; i < s->nkeys; i++) {
            char path[64], msg[256];
            snprintf(path, sizeof path, "integrator.%s", s->key[i]);
            if (hw_walker_set_param(m, path, s->value[i], msg, sizeof msg) != 0)
                return hw_errorf(err, n, HW_ERR_INVALID, "setting '%s': %s", s->spec, msg);
        }
    }
    const double scale = rtol / base->cfg.rtol;
    m->cfg.rtol = rtol;
    m->cfg.atol *= scale;
    m->atol_q *= scale;
    m->atol_qd *= scale;
    m->atol_a *= scale;
    m->atol_lce *= scale;
    m->atol_energy *= scale;
    m->atol_lce_lopt *= scale;
    m->skel.q0[2] += dtheta;
    return 0;
}

int hw_precision_run(hw_precision *p, const hw_walker_model *base, const hw_prec_setting *settings,
                     int nsettings, const double *rtol, int nrungs, int nstarts,
                     void (*progress)(void *ctx, int done, int total), void *ctx, char *err, size_t n)
{
    memset(p, 0, sizeof *p);
    if (nsettings < 1 || nsettings > HW_PREC_MAX_SETTINGS || nrungs < 1 || nrungs > HW_PREC_MAX_RUNGS ||
        nstarts < 1 || nstarts > HW_PREC_MAX_STARTS)
        return hw_errorf(err, n, HW_ERR_INVALID, "precision: %d settings, %d rungs, %d starts: expected "
                         "1..%d, 1..%d, 1..%d", nsettings, nrungs, nstarts, HW_PREC_MAX_SETTINGS,
                         HW_PREC_MAX_RUNGS, HW_PREC_MAX_STARTS);
    double tight = INFINITY;
    for (int r = 0; r < nrungs; r++) {
        if (!(isfinite(rtol[r]) && rtol[r] > 0.0 && rtol[r] < 1.0))
            return hw_errorf(err, n, HW_ERR_INVALID, "precision: rtol %g: expected 0 < rtol < 1", rtol[r]);
        tight = fmin(tight, rtol[r]);
        p->rtol[r] = rtol[r];
    }
    if (tight / 100.0 < 1e-13)
        return hw_errorf(err, n, HW_ERR_INVALID, "precision: the tightest rtol %g gives a reference at %g, "
                         "below what double precision resolves (expected every rtol >= 1e-11)", tight,
                         tight / 100.0);
    p->nsettings = nsettings;
    p->nrungs = nrungs;
    p->nstarts = nstarts;
    p->ref_rtol = tight / 100.0;
    p->duration = base->duration;
    memcpy(p->setting, settings, (size_t)nsettings * sizeof *settings);
    p->run = calloc((size_t)nsettings * (size_t)nrungs * (size_t)nstarts, sizeof *p->run);
    hw_walker_model *m = malloc(sizeof *m);
    hw_gait_summary *g = malloc(sizeof *g);
    int st = 0;
    if (!p->run || !m || !g) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "precision: out of memory");
        goto out;
    }
    const int total = nstarts * (1 + nsettings * nrungs);
    int done = 0;
    for (int k = 0; k < nstarts && st == 0; k++) {
        const double dtheta = (double)(k - nstarts / 2) * 3e-9;
        ref_keep ref;
        memset(&ref, 0, sizeof ref);
        char why[512];
        if ((st = setup(m, base, NULL, p->ref_rtol, dtheta, err, n)) != 0)
            break;
        if ((st = walk(m, &p->ref[k], &ref, NULL, g, why, sizeof why)) != 0 ||
            p->ref[k].outcome != HW_WALKER_COMPLETED) {
            st = hw_errorf(err, n, HW_ERR_SOLVER, "precision: the reference run of start %d (rtol %g) %s: %s",
                           k, p->ref_rtol, st ? "failed" : "did not complete",
                           st ? why : hw_walker_outcome_name(p->ref[k].outcome));
            ref_free(&ref);
            break;
        }
        if (progress)
            progress(ctx, ++done, total);
        for (int s = 0; s < nsettings && st == 0; s++)
            for (int r = 0; r < nrungs && st == 0; r++) {
                hw_prec_run *o = hw_precision_at(p, s, r, k);
                if ((st = setup(m, base, &settings[s], rtol[r], dtheta, err, n)) != 0)
                    break;
                if (walk(m, o, NULL, &ref, g, why, sizeof why) != 0) {
                    /* a run the integrator cannot set up or finish is a point of the diagram */
                    memset(o, 0, sizeof *o);
                    o->outcome = HW_WALKER_SOLVER;
                    o->speed = o->step_length = o->cot = o->wall = (double)NAN;
                    o->e_speed = o->e_step = o->e_cot = o->e_events = o->e_traj = (double)NAN;
                } else {
                    const hw_prec_run *rf = &p->ref[k];
                    o->e_speed = fabs(o->speed - rf->speed) / fabs(rf->speed);
                    o->e_step = fabs(o->step_length - rf->step_length) / fabs(rf->step_length);
                    o->e_cot = fabs(o->cot - rf->cot) / fabs(rf->cot);
                }
                if (progress)
                    progress(ctx, ++done, total);
            }
        ref_free(&ref);
    }
out:
    free(m);
    free(g);
    if (st != 0)
        hw_precision_free(p);
    return st;
}

void hw_precision_free(hw_precision *p)
{
    if (p == NULL)
        return;
    free(p->run);
    p->run = NULL;
}
