/* hillwalk — the integrator driver's run: steps, events and re-initialisation, output sampling,
 * statistics and profiling (the set-up is sim.c; core/sim_internal.h lists the other files).
 *
 * - CVODE runs in CV_ONE_STEP mode with CVodeSetStopTime(t_end).  Outputs at t0 + k·dt come from
 *   CVodeGetDky on the last step's interpolating polynomial, so sampling never changes step selection.
 * - Events: one CVodeRootInit over all groups.  At a root, handlers of the groups with a fired
 *   component are called in registration order (all of them, then the run stops if one asked to;
 *   a negative status fails the run at once), then CVodeReInit(t_root, y) — unless every one of them
 *   returned HW_SIM_UNCHANGED: then CVODE carries on from its own state.  Re-fire guard: CVODE
 *   ignores a root function that is exactly zero at the initial time, but the located root lies just
 *   past the crossing, so after a handler g may sit at ±1e-16 and cross again immediately.  A root
 *   of a component that fired at the last event and is reported again within
 *   1000·uround·(|t_e| + |h_last|) (ten times CVODE's own root tolerance) of that event is ignored
 *   (counted in roots_ignored).  Zeno-like chattering beyond that window is the model's business
 *   (max_steps bounds it).
 * - Every accepted step and both sides of every re-initialising event go into the history
 *   (sim_history.c).
 * - Statistics accumulate from hw_sim_start across re-initialisations (CVodeReInit zeroes CVODE's
 *   counters, so they are banked before each).  lin_solves counts Newton iterations (one linear
 *   solve each).  Profiling ticks are converted to seconds at the end of each hw_sim_run. */
#include "core/sim_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Record a run failure: CVODE flag (flag < 0, its name from CVodeGetReturnFlagName) or, with
 * flag == 0, just the text. */
static int fail(hw_sim *sim, long flag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int fail(hw_sim *sim, long flag, const char *fmt, ...)
{
    char what[384];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (flag != 0) {
        char *name = CVodeGetReturnFlagName(flag);
        snprintf(sim->msg, sizeof sim->msg, "CVODE %s %s%s%s%s%s", name ? name : "(unknown flag)", what,
                 sim->cvmsg[0] ? ": " : "", sim->cvmsg, sim->cbmsg[0] ? "; last callback problem: " : "",
                 sim->cbmsg);
        free(name);
    } else {
        snprintf(sim->msg, sizeof sim->msg, "%s%s%s", what, sim->cbmsg[0] ? "; last callback problem: " : "",
                 sim->cbmsg);
    }
    sim->failed = 1;
    sim->fail_flag = flag;
    return HW_SIM_FAILED;
}

/* ---- counters --------------------------------------------------------------------------------------- */

/* Add CVODE's counters since the last (re-)initialisation to b. */
static void add_counters(const hw_sim *sim, hw_sim_bank *b)
{
    long v;
    if (CVodeGetNumSteps(sim->mem, &v) == CV_SUCCESS)
        b->steps += v;
    if (CVodeGetNumRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b->rhs += v;
    if (CVodeGetNumLinRhsEvals(sim->mem, &v) == CV_SUCCESS)
        b->rhs_ls += v;
    if (CVodeGetNumJacEvals(sim->mem, &v) == CV_SUCCESS)
        b->jac += v;
    if (CVodeGetNumLinSolvSetups(sim->mem, &v) == CV_SUCCESS)
        b->setups += v;
    if (CVodeGetNumNonlinSolvIters(sim->mem, &v) == CV_SUCCESS)
        b->iters += v;
    if (CVodeGetNumErrTestFails(sim->mem, &v) == CV_SUCCESS)
        b->etf += v;
    if (CVodeGetNumNonlinSolvConvFails(sim->mem, &v) == CV_SUCCESS)
        b->ncf += v;
}

static long total_steps(const hw_sim *sim)
{
    long v = 0;
    CVodeGetNumSteps(sim->mem, &v);
    return sim->bank.steps + v;
}

/* ---- running ----------------------------------------------------------------------------------------- */

/* Emit every output time t0 + k·dt <= t (from the current step's interpolant). */
static int emit_outputs(hw_sim *sim, double t)
{
    if (sim->out_fn == NULL)
        return HW_SIM_CONTINUE;
    double fuzz = 100.0 * SUN_UNIT_ROUNDOFF * (fabs(t) + fabs(sim->out_dt));
    for (;;) {
        double tk = sim->t_start + (double)sim->out_k * sim->out_dt;
        if (tk > t + fuzz)
            return HW_SIM_CONTINUE;
        const double *yk;
        if (sim->out_k == 0 && sim->outputs == 0 && tk == sim->t_start) {
            yk = sim->y0;
        } else {
            if (CVodeGetDky(sim->mem, fmin(tk, t), 0, sim->tmp2) != CV_SUCCESS)
                return fail(sim, 0, "cannot interpolate the output at t = %.17g: %s", tk, sim->cvmsg);
            yk = NV_DATA_S(sim->tmp2);
        }
        sim->out_k++;
        sim->outputs++;
        if (sim->out_fn(tk, yk, sim->out_user) != 0)
            return HW_SIM_STOP;
    }
}

/* Record the accepted point (t, y) in the history with ẏ from the interpolant. */
static int record_step(hw_sim *sim, double t)
{
    if (!sim->hist_on)
        return 0;
    if (CVodeGetDky(sim->mem, t, 1, sim->tmp) != CV_SUCCESS) {
        fail(sim, 0, "cannot interpolate the derivative at t = %.17g: %s", t, sim->cvmsg);
        return -1;
    }
    hw_sim_history_push(sim, t, NV_DATA_S(sim->y), NV_DATA_S(sim->tmp));
    return 0;
}

/* Bank the counters and re-initialise CVODE at (t, y), with the first step from cfg.event_step. */
static int reinit(hw_sim *sim, double t)
{
    if (sim->cfg.event_step > 0.0) {
        double hlast = 0.0;
        CVodeGetLastStep(sim->mem, &hlast);
        if (hlast > 0.0) /* 0: no step since the last re-initialisation; keep its first step */
            CVodeSetInitStep(sim->mem, sim->cfg.event_step * hlast);
    }
    add_counters(sim, &sim->bank);
    int fl = CVodeReInit(sim->mem, t, sim->y);
    if (fl != CV_SUCCESS)
        return fail(sim, fl, "in CVodeReInit at t = %.17g", t);
    sim->reinits++;
    return HW_SIM_CONTINUE;
}

static int handle_root(hw_sim *sim, double t)
{
    if (CVodeGetRootInfo(sim->mem, sim->rootsfound) != CV_SUCCESS)
        return fail(sim, 0, "CVodeGetRootInfo failed at t = %.17g", t);
    /* Re-fire guard (file comment). */
    int any = 0;
    for (int i = 0; i < sim->nroots; i++) {
        if (sim->rootsfound[i] != 0 && sim->mask[i] && t - sim->mask_t <= sim->mask_win) {
            sim->rootsfound[i] = 0;
            sim->roots_ignored++;
        }
        any |= sim->rootsfound[i] != 0;
    }
    if (!any)
        return HW_SIM_CONTINUE;

    /* An output callback asking to stop does not skip the event: it is handled first. */
    int st = emit_outputs(sim, t);
    if (st == HW_SIM_FAILED)
        return st;
    int stop = st == HW_SIM_STOP;
    if (record_step(sim, t) != 0)
        return HW_SIM_FAILED;
    hw_ticks te = sim->cfg.profile ? hw_sim_ticks() : 0;
    double *y = NV_DATA_S(sim->y);
    int unchanged = 1; /* every fired handler returned HW_SIM_UNCHANGED */
    for (int k = 0; k < sim->ngroups; k++) {
        const hw_sim_group *g = &sim->groups[k];
        int fired = 0;
        for (int i = 0; i < g->ng; i++)
            fired |= sim->rootsfound[g->g0 + i] != 0;
        if (!fired)
            continue;
        int r = g->handler(t, y, sim->rootsfound + g->g0, g->user);
        if (r < 0) {
            if (sim->cfg.profile)
                sim->tk_events += hw_sim_ticks() - te;
            return fail(sim, 0, "event handler of group %d returned %d (%s) at t = %.17g", k, r,
                        hw_status_string(r), t);
        }
        if (r == HW_SIM_STOP)
            stop = 1;
        if (r != HW_SIM_UNCHANGED)
            unchanged = 0;
    }
    if (sim->cfg.profile)
        sim->tk_events += hw_sim_ticks() - te;
    sim->events++;
    if (unchanged) {
        /* Nothing the RHS reads changed: CVODE continues from its own state (its next one-step
         * call returns the step end t_n > t it had already reached; CVODE's root finding handles
         * the root at t itself).  The pre-event history point above stays; no post-event one. */
        sim->t = t;
        if (sim->step_fn && sim->step_fn(t, y, sim->step_user) != 0)
            stop = 1;
        return stop ? HW_SIM_STOP : HW_SIM_CONTINUE;
    }
    for (int i = 0; i < sim->n; i++)
        if (!isfinite(y[i]))
            return fail(sim, 0, "event handler left a non-finite state y[%d] (part %s) at t = %.17g", i,
                        hw_sim_part_name(sim, i), t);
    if (sim->hist_on) {
        int r = hw_sim_cv_rhs(t, sim->y, sim->tmp, sim);
        sim->extra_rhs++;
        if (r != 0)
            return fail(sim, 0, "right-hand side failed after the event at t = %.17g", t);
        hw_sim_history_push(sim, t, y, NV_DATA_S(sim->tmp));
    }
    double hlast = 0.0;
    CVodeGetLastStep(sim->mem, &hlast);
    if (reinit(sim, t) != HW_SIM_CONTINUE)
        return HW_SIM_FAILED;
    sim->jac_kept = sim->cfg.jac_keep && sim->cfg.solver == HW_SOLVER_KLU;
    for (int i = 0; i < sim->nroots; i++)
        sim->mask[i] = sim->rootsfound[i] != 0;
    sim->mask_t = t;
    sim->mask_win = 1000.0 * SUN_UNIT_ROUNDOFF * (fabs(t) + fabs(hlast));
    sim->t = t;
    if (sim->step_fn && sim->step_fn(t, y, sim->step_user) != 0)
        stop = 1;
    return stop ? HW_SIM_STOP : HW_SIM_CONTINUE;
}

/* The sampler at its instant t (a stop time): call it, advance to the next instant, and
 * re-initialise CVODE when it changed what the RHS reads (as handle_root: the history gets the
 * post-sample point; no root is masked, none fired). */
static int handle_sample(hw_sim *sim, double t)
{
    double *y = NV_DATA_S(sim->y);
    hw_ticks te = sim->cfg.profile ? hw_sim_ticks() : 0;
    const int r = sim->samp_fn(t, y, sim->samp_user);
    if (sim->cfg.profile)
        sim->tk_events += hw_sim_ticks() - te;
    sim->samples++;
    sim->samp_k++;
    sim->samp_t = sim->t_start + (double)sim->samp_k * sim->samp_dt;
    if (r < 0)
        return fail(sim, 0, "sampler returned %d (%s) at t = %.17g", r, hw_status_string(r), t);
    if (r == HW_SIM_UNCHANGED)
        return HW_SIM_CONTINUE;
    for (int i = 0; i < sim->n; i++)
        if (!isfinite(y[i]))
            return fail(sim, 0, "sampler left a non-finite state y[%d] (part %s) at t = %.17g", i,
                        hw_sim_part_name(sim, i), t);
    if (sim->hist_on) {
        int rr = hw_sim_cv_rhs(t, sim->y, sim->tmp, sim);
        sim->extra_rhs++;
        if (rr != 0)
            return fail(sim, 0, "right-hand side failed after the sample at t = %.17g", t);
        hw_sim_history_push(sim, t, y, NV_DATA_S(sim->tmp));
    }
    if (reinit(sim, t) != HW_SIM_CONTINUE)
        return HW_SIM_FAILED;
    for (int i = 0; i < sim->nroots; i++)
        sim->mask[i] = 0;
    sim->t = t;
    return r == HW_SIM_STOP ? HW_SIM_STOP : HW_SIM_CONTINUE;
}

int hw_sim_run(hw_sim *sim, double t_end)
{
    if (sim == NULL)
        return HW_SIM_FAILED;
    if (!sim->started)
        return fail(sim, 0, "hw_sim_run: hw_sim_start was not called (or failed)");
    if (sim->failed)
        return HW_SIM_FAILED; /* keep the first message; restart with hw_sim_start */
    if (!isfinite(t_end))
        return fail(sim, 0, "hw_sim_run: t_end = %g is not finite", t_end);
    double wt = wall_now();
    hw_ticks kt = hw_sim_ticks();
    int outcome = HW_SIM_REACHED_END;
    sim->cbmsg[0] = sim->cvmsg[0] = '\0';
    if (sim->out_k == 0 && sim->outputs == 0) {
        int st = emit_outputs(sim, sim->t);
        if (st != HW_SIM_CONTINUE) {
            outcome = st == HW_SIM_STOP ? HW_SIM_STOPPED : HW_SIM_FAILED;
            goto done;
        }
    }
    if (t_end <= sim->t)
        goto done;
    long steps0 = total_steps(sim);
    double tstop_set = (double)NAN;
    int stalled = 0;
    for (;;) {
        /* stop at the end, or at the next sample instant before it */
        const double tstop = sim->samp_fn && sim->samp_t <= t_end ? sim->samp_t : t_end;
        if (!(tstop_set == tstop)) {
            int fl = CVodeSetStopTime(sim->mem, tstop);
            if (fl != CV_SUCCESS) {
                outcome = fail(sim, fl, "in CVodeSetStopTime(%.17g)", tstop);
                goto done;
            }
            tstop_set = tstop;
        }
        if (sim->cfg.max_steps > 0 && total_steps(sim) - steps0 >= sim->cfg.max_steps) {
            outcome = fail(sim, 0, "max_steps (%ld) reached at t = %.17g before t_end = %.17g", sim->cfg.max_steps,
                           sim->t, t_end);
            goto done;
        }
        double tret = sim->t;
        int fl = CVode(sim->mem, t_end, sim->y, &tret, CV_ONE_STEP);
        if (fl < 0) {
            outcome = fail(sim, fl, "at t = %.17g", tret);
            goto done;
        }
        if (fl == CV_ROOT_RETURN) {
            long reinits = sim->reinits;
            int st = handle_root(sim, tret);
            if (st == HW_SIM_FAILED) {
                outcome = HW_SIM_FAILED;
                goto done;
            }
            if (sim->reinits != reinits)
                tstop_set = (double)NAN; /* set the stop time again after a re-initialisation */
            if (st == HW_SIM_STOP) {
                outcome = HW_SIM_STOPPED;
                goto done;
            }
            continue;
        }
        /* An accepted step (CV_SUCCESS) or the stop time (CV_TSTOP_RETURN).  Stall guard: steps that
         * no longer move t (h below the resolution of t, e.g. a step pinned against a recoverable
         * RHS failure) would loop forever when max_steps is 0. */
        if (fl == CV_SUCCESS && tret - sim->t <= 4.0 * SUN_UNIT_ROUNDOFF * fabs(tret)) {
            if (++stalled >= 5) {
                double hl = 0.0;
                CVodeGetLastStep(sim->mem, &hl);
                outcome = fail(sim, 0, "integration stalled at t = %.17g (step %.3g below the resolution of t)",
                               tret, hl);
                goto done;
            }
        } else {
            stalled = 0;
        }
        sim->t = tret;
        int st = emit_outputs(sim, tret);
        if (st == HW_SIM_FAILED) {
            outcome = HW_SIM_FAILED;
            goto done;
        }
        if (record_step(sim, tret) != 0) {
            outcome = HW_SIM_FAILED;
            goto done;
        }
        if (st == HW_SIM_STOP) {
            outcome = HW_SIM_STOPPED;
            goto done;
        }
        if (sim->step_fn && sim->step_fn(tret, NV_DATA_S(sim->y), sim->step_user) != 0) {
            outcome = HW_SIM_STOPPED;
            goto done;
        }
        const int at_sample = sim->samp_fn && fl == CV_TSTOP_RETURN && tret == sim->samp_t;
        if (at_sample) {
            st = handle_sample(sim, tret);
            if (st == HW_SIM_FAILED) {
                outcome = HW_SIM_FAILED;
                goto done;
            }
            tstop_set = (double)NAN; /* the next sample's stop time */
            if (st == HW_SIM_STOP) {
                outcome = HW_SIM_STOPPED;
                goto done;
            }
        }
        if ((fl == CV_TSTOP_RETURN && !at_sample) || tret >= t_end)
            break;
    }
done:;
    double dw = wall_now() - wt;
    hw_ticks dk = hw_sim_ticks() - kt;
    sim->time_total += dw;
    if (sim->cfg.profile) {
        /* ticks → s over this run (ticks from hw_sim_start's RHS call are converted here too) */
        double spt = dk > 0 ? dw / (double)dk : 0.0;
        sim->time_rhs += (double)sim->tk_rhs * spt;
        sim->time_jac += (double)sim->tk_jac * spt;
        sim->time_lin += (double)sim->tk_lin * spt;
        sim->time_events += (double)sim->tk_events * spt;
        sim->tk_rhs = sim->tk_jac = sim->tk_lin = sim->tk_events = 0;
    }
    return outcome;
}

/* The last accepted step's estimated local errors and error weights (*le, *w: the driver's scratch
 * vectors): 1, or 0 right after a re-initialisation (CVODE holds no estimate), or a negative
 * status. */
static int local_errors(hw_sim *sim, const double **le, const double **w)
{
    if (sim == NULL || !sim->started)
        return HW_ERR_INVALID;
    if (sim->reinits > 0 && sim->t == sim->mask_t)
        return 0;
    if (CVodeGetEstLocalErrors(sim->mem, sim->tmp) != CV_SUCCESS ||
        CVodeGetErrWeights(sim->mem, sim->tmp2) != CV_SUCCESS)
        return HW_ERR_INVALID;
    *le = NV_DATA_S(sim->tmp);
    *w = NV_DATA_S(sim->tmp2);
    return 1;
}

int hw_sim_weighted_errors(hw_sim *sim, double *e)
{
    const double *le = NULL, *w = NULL;
    int st = e == NULL ? HW_ERR_INVALID : local_errors(sim, &le, &w);
    if (st < 0)
        return st;
    for (int i = 0; i < sim->n; i++)
        e[i] = st ? fabs(le[i] * w[i]) : 0.0;
    return HW_OK;
}

int hw_sim_largest_error(hw_sim *sim, int *imax)
{
    const double *le = NULL, *w = NULL;
    int st = imax == NULL ? HW_ERR_INVALID : local_errors(sim, &le, &w);
    if (st < 0)
        return st;
    *imax = -1;
    double emax = 0.0;
    for (int i = 0; st && i < sim->n; i++) {
        const double e = fabs(le[i] * w[i]);
        if (e > emax) {
            emax = e;
            *imax = i;
        }
    }
    return HW_OK;
}

int hw_sim_error_weights(hw_sim *sim, double *w)
{
    if (sim == NULL || w == NULL || !sim->started || CVodeGetErrWeights(sim->mem, sim->tmp2) != CV_SUCCESS)
        return HW_ERR_INVALID;
    memcpy(w, NV_DATA_S(sim->tmp2), (size_t)sim->n * sizeof *w);
    return HW_OK;
}

double hw_sim_time(const hw_sim *sim)
{
    return sim ? sim->t : (double)NAN;
}

const double *hw_sim_state(const hw_sim *sim)
{
    if (sim == NULL || !sim->built)
        return NULL;
    return NV_DATA_S(sim->y);
}

void hw_sim_get_stats(const hw_sim *sim, hw_sim_stats *st)
{
    if (st == NULL)
        return;
    memset(st, 0, sizeof *st);
    if (sim == NULL || !sim->built)
        return;
    hw_sim_bank b = sim->bank;
    add_counters(sim, &b);
    st->steps = b.steps;
    st->rhs_evals = b.rhs + sim->extra_rhs;
    st->rhs_evals_jac = sim->cfg.solver == HW_SOLVER_KLU ? sim->fd_rhs : b.rhs_ls;
    st->jac_evals = b.jac;
    st->lin_setups = b.setups;
    st->lin_solves = b.iters;
    st->err_test_fails = b.etf;
    st->conv_fails = b.ncf;
    st->events = sim->events;
    st->samples = sim->samples;
    st->reinits = sim->reinits;
    st->outputs = sim->outputs;
    int q = 0;
    double h = 0.0;
    CVodeGetLastOrder(sim->mem, &q);
    CVodeGetLastStep(sim->mem, &h);
    st->last_order = q;
    st->last_step = h;
    st->time_rhs = sim->time_rhs;
    st->time_jac = sim->time_jac;
    st->time_lin = sim->time_lin;
    st->time_events = sim->time_events;
    st->time_total = sim->time_total;
    st->jac_colors = sim->cfg.solver == HW_SOLVER_KLU ? sim->ncolors : 0;
    st->roots_ignored = sim->roots_ignored;
    st->history_points = sim->hist_on ? sim->h_count : 0;
    st->history_dropped = sim->h_dropped;
    st->warnings = sim->warnings;
    hw_sim_elim_stats(sim, st);
}

const char *hw_sim_message(const hw_sim *sim)
{
    return sim ? sim->msg : "";
}

hw_sim_failure hw_sim_failure_kind(const hw_sim *sim)
{
    if (sim == NULL || !sim->failed)
        return HW_SIM_FAIL_NONE;
    switch (sim->fail_flag) {
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
        return HW_SIM_FAIL_RHS;
    default:
        return HW_SIM_FAIL_OTHER;
    }
}
