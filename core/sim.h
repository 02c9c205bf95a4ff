/* hillwalk — the integrator driver (CVODE BDF + Newton, KLU sparse or dense linear solver).
 *
 * The driver integrates a generic ODE system ẏ = f(t, y) whose state vector is assembled from named
 * parts registered by modules (skeleton q and q̇, muscle activations and CE lengths, metabolic energy,
 * ...).  Each part declares which parts its derivatives depend on, which gives the sparsity pattern of
 * the Jacobian for KLU (finite differences with column colouring).  Events are root functions with a
 * direction and a handler that may change discrete state (and y); the driver locates the root,
 * calls the handler and re-initialises CVODE.  Accepted steps are recorded in a history that
 * right-hand sides may read at t − delay.
 *
 * This header is the integrator's whole API and includes no SUNDIALS header.  The implementation is
 * core/sim*.c (the driver's set-up in sim.c and its run in sim_run.c, the Jacobian in sim_jac.c, the
 * static elimination in sim_elim.c, the dense LU in sim_dense.c, the vector kernels in sim_vec.c,
 * the history in sim_history.c; core/sim_internal.h, private, is what they share): these are the
 * only files of hillwalk that include SUNDIALS or KLU headers.
 *
 * Callback return convention (CVODE's): 0 ok, > 0 recoverable (the step is retried smaller: use it for
 * a non-finite value or a length out of domain), < 0 fatal.  Callbacks never allocate. */
#ifndef HW_SIM_H
#define HW_SIM_H

#include <stddef.h>

#include "core/hw.h"

typedef struct hw_sim hw_sim;

typedef enum hw_solver { HW_SOLVER_KLU = 0, HW_SOLVER_DENSE = 1 } hw_solver;

typedef struct hw_sim_config {
    hw_solver solver;    /* default KLU */
    double rtol;         /* relative tolerance (default 1e-6) */
    double atol;         /* absolute tolerance applied to every component (default 1e-8) */
    double max_step;     /* s, 0 = unlimited (default 0); the driver also caps it at the history's
                            min_delay when one is set */
    double init_step;    /* s, 0 = CVODE's estimate */
    int max_order;       /* BDF order limit, 1..5 (default 5) */
    long max_steps;      /* maximum internal steps per hw_sim_run call, 0 = unlimited */
    int profile;         /* nonzero: time RHS / Jacobian / linear solve / events (wall clock) */
    /* KLU solver only; default 1.  1 = where the declared pattern lets
     * variables be eliminated without fill (diagonal pivots, in an order fixed at start: e.g. a
     * part whose derivative is another part, activations, CE lengths), do that and factor the core
     * left densely with partial pivoting, handing any set-up whose eliminations grow the entries by
     * more than 1e6 to KLU; 0 = KLU on the whole matrix.  Both solve the same Newton systems; the
     * results differ by rounding only. */
    int static_elim;
    /* Jacobian and Newton-matrix reuse (KLU solver; 0 = CVODE's defaults: a new Jacobian every 51
     * steps at most, a new Newton matrix every 20).  jac_every: steps between Jacobian evaluations
     * at most (CVodeSetJacEvalFrequency); setup_every: steps between Newton-matrix set-ups at most
     * (CVodeSetLSetupFrequency).  jac_keep = 1: after an event's re-initialisation the first
     * Newton matrix is built from the Jacobian of before the event instead of a new one (the
     * Newton iteration converges or CVODE asks again, and then gets a new one); 0 = a new
     * Jacobian at every re-initialisation (CVODE's rule).  Reuse changes only the Newton
     * iteration's matrix, never the error control, so the walk changes within the tolerances. */
    long jac_every, setup_every;
    int jac_keep;
    /* Step selection and the Newton iteration (each 0 = CVODE's default).  event_step: the first
     * step after a re-initialisation (an event's or a sampler's) is event_step × the last accepted
     * step before it, instead of CVODE's estimate or init_step (init_step still sets the first step
     * of the run).  nl_coef: the Newton iteration's convergence coefficient
     * (CVodeSetNonlinConvCoef; CVODE 0.1); nl_iters: Newton iterations per step attempt at most
     * (CVodeSetMaxNonlinIters; CVODE 3); eta_cf: the step's reduction factor after a convergence
     * failure (CVodeSetEtaConvFail; CVODE 0.25); eta_fixed: after a successful step the step size
     * is kept unless CVODE's estimate lets it grow by at least this factor
     * (CVodeSetEtaFixedStepBounds' upper bound; CVODE 1.5).  All change the trajectory within the
     * tolerances (the error test is CVODE's in every case). */
    double event_step, nl_coef, eta_cf, eta_fixed;
    int nl_iters;
} hw_sim_config;

hw_sim_config hw_sim_default_config(void);
/* The SUNDIALS and SuiteSparse (KLU) versions this integrator was compiled against, e.g. "6.4.1" and
 * "5.12.0 (KLU 1.3.9)": static strings. */
const char *hw_sim_sundials_version(void);
const char *hw_sim_suitesparse_version(void);

/* Right-hand side: ydot = f(t, y).  user is the pointer given to hw_sim_create. */
typedef int (*hw_rhs_fn)(double t, const double *y, double *ydot, void *user);
/* An event group: g[0..ng) = root functions at (t, y). */
typedef int (*hw_roots_fn)(double t, const double *y, double *g, void *user);
/* Called at a located root.  fired[i] = +1 (g rising), −1 (falling) or 0 for each event of the group.
 * It may change the user's discrete state and y[] in place.  Returns HW_SIM_CONTINUE, HW_SIM_STOP,
 * or a negative status (fatal). */
typedef int (*hw_handler_fn)(double t, double *y, const int *fired, void *user);
/* Called after every accepted step and after every event; nonzero stops the run (HW_SIM_STOP). */
typedef int (*hw_step_fn)(double t, const double *y, void *user);
/* Called at each output time t_k = t0 + k·dt with the interpolated state. Nonzero stops the run. */
typedef int (*hw_output_fn)(double t, const double *y, void *user);
/* A periodic sampler (a fixed-rate digital controller): called at t_k = t0 + k·dt, k = 1, 2, ...
 * with the state there, where the integration stops exactly (CVODE's stop time, never an
 * interpolated or root-located time).  It may change the user's discrete state (a held command)
 * and y.  Returns HW_SIM_CONTINUE (it changed what the RHS reads: the driver re-initialises CVODE
 * there, a discontinuity), HW_SIM_UNCHANGED (same command: no restart), HW_SIM_STOP, or a negative
 * status (fatal). */
typedef int (*hw_sample_fn)(double t, double *y, void *user);

enum { HW_SIM_CONTINUE = 0, HW_SIM_STOP = 1 };
/* A handler may return HW_SIM_UNCHANGED: continue, and the handler changed neither y nor
 * anything the RHS reads (e.g. a gait event that only counts or logs).  When every handler fired at
 * a root returns it, the driver continues the integration without re-initialising CVODE (no order-1
 * restart, no new Jacobian); the root still counts in events, not in reinits. */
enum { HW_SIM_UNCHANGED = 2 };

/* Outcome of hw_sim_run. */
typedef enum hw_sim_outcome {
    HW_SIM_REACHED_END = 0,  /* t_end reached */
    HW_SIM_STOPPED = 1,      /* a handler, step or output callback asked to stop */
    HW_SIM_FAILED = -1       /* CVODE failure or fatal callback; see hw_sim_message */
} hw_sim_outcome;

typedef struct hw_sim_stats {
    long steps, rhs_evals, rhs_evals_jac; /* RHS calls by the integrator / by FD Jacobians */
    long jac_evals, lin_setups, lin_solves;
    long err_test_fails, conv_fails;      /* error-test and nonlinear-convergence failures */
    long events, reinits, outputs;
    long samples;          /* sampler calls (hw_sim_set_sampler) */
    int last_order;
    double last_step;
    double time_rhs, time_jac, time_lin, time_events, time_total; /* s of wall clock, if profiled */
    int jac_colors;        /* column colours of the sparse FD Jacobian (RHS calls per Jacobian); 0 dense */
    long roots_ignored;    /* root returns dropped by the re-fire guard just after a re-initialisation */
    long history_points;   /* points currently held by the history (0 if disabled) */
    long history_dropped;  /* points dropped while still inside `keep` (history hard cap reached) */
    long warnings;         /* CVODE warnings (e.g. t + h = t), text of the last in hw_sim_message if failed */
    /* KLU with static elimination (cfg.static_elim = 1; all 0 otherwise): */
    int lin_peeled;        /* variables eliminated with static pivots */
    int lin_core;          /* size of the dense core */
    long lin_fallbacks;    /* set-ups handed to KLU because a static pivot failed */
} hw_sim_stats;

/* Direction of an event: +1 only rising, −1 only falling, 0 both. */

/* ---- set-up (before hw_sim_start) ----------------------------------------------------------- */
hw_sim *hw_sim_create(const hw_sim_config *cfg, hw_rhs_fn rhs, void *user, char *err, size_t n);
void hw_sim_destroy(hw_sim **sim);
/* Register a part of n components; returns its offset in y (or a negative status). */
int hw_sim_add_part(hw_sim *sim, const char *name, int n);
int hw_sim_part_offset(const hw_sim *sim, const char *name);  /* −1 if absent */
int hw_sim_size(const hw_sim *sim);                           /* total state size so far */
/* Jacobian pattern: rows [r0, r0+nr) depend on columns [c0, c0+nc).  The diagonal is always in. */
int hw_sim_depends(hw_sim *sim, int r0, int nr, int c0, int nc);
/* Declare every entry (dense Jacobian pattern; the default if no hw_sim_depends call was made). */
int hw_sim_depends_all(hw_sim *sim);
/* Per-component absolute tolerance override for [i0, i0+n). */
int hw_sim_set_atol(hw_sim *sim, int i0, int nc, double atol);
/* An event group of ng roots with directions dir[ng] (copied). */
int hw_sim_add_events(hw_sim *sim, int ng, const int *dir, hw_roots_fn roots, hw_handler_fn handler,
                      void *user);
int hw_sim_set_step_callback(hw_sim *sim, hw_step_fn fn, void *user);
int hw_sim_set_output(hw_sim *sim, double dt, hw_output_fn fn, void *user);
/* Call fn at t0 + k·dt, k >= 1 (t0 of hw_sim_start; the module computes its sample at t0 itself,
 * before the start, since the RHS needs it from t0 on).  dt > 0; fn NULL removes the sampler.  The
 * sample instants are stop times of the integration, so the held command is piecewise constant
 * exactly between them; a sample and an output or an event at the same instant are all handled
 * (outputs first, then the sampler). */
int hw_sim_set_sampler(hw_sim *sim, double dt, hw_sample_fn fn, void *user);
/* Keep the accepted solution for at least `keep` seconds so that RHS evaluations can read
 * y(t − d) for d ≤ keep; min_delay (> 0) caps the step so that t − d never passes the last accepted
 * point (a delayed read never extrapolates).  The history grows as needed between steps (never inside a callback) up
 * to 64 MiB; beyond that the oldest points go even inside `keep` (counted in history_dropped). */
int hw_sim_enable_history(hw_sim *sim, double keep, double min_delay);

/* ---- user Jacobian columns (KLU solver) ------------------------------------------------------
 * By default every column of the declared pattern is a coloured finite difference (core/sim_jac.c).
 * A module may instead fill some columns itself (analytically, or by any local method): it declares
 * them with hw_sim_jac_columns and registers one callback; the columns it does not declare stay
 * finite differences, and only those are coloured (fewer colours, fewer RHS calls per Jacobian).  The
 * callback is called once per Jacobian evaluation, before the finite differences, with the state y
 * and f = f(t, y); it writes ∂f_i/∂y_j of its columns through hw_sim_jac_entry (every entry of
 * those columns starts at 0; an entry outside the declared pattern cannot be written).  The dense
 * solver ignores all of this (CVODE's own difference quotients).  Without a callback, or with no
 * declared column, the Jacobian is exactly the finite-difference one. */
typedef struct hw_sim_jac hw_sim_jac;
typedef int (*hw_jac_fn)(double t, const double *y, const double *f, hw_sim_jac *J, void *user);
/* Register the callback (before the first hw_sim_start; NULL: none). */
int hw_sim_set_jacobian(hw_sim *sim, hw_jac_fn fn, void *user);
/* Columns [c0, c0+nc) are filled by the callback (before the first hw_sim_start). */
int hw_sim_jac_columns(hw_sim *sim, int c0, int nc);
/* Inside the callback: the storage of entry (row, col), or NULL if (row, col) is not in the pattern
 * or col is not a callback column. */
double *hw_sim_jac_entry(hw_sim_jac *J, int row, int col);
/* The same storage by index, for a callback that looks its entries up once: hw_sim_jac_index gives
 * the position of (row, col) in hw_sim_jac_values (after the first hw_sim_start, fixed for the run;
 * −1 if (row, col) is not in the pattern or col is not a callback column). */
long hw_sim_jac_index(const hw_sim *sim, int row, int col);
double *hw_sim_jac_values(hw_sim_jac *J);
/* Diagnostic (after hw_sim_start; allocates, not for use inside callbacks): the Jacobian on the
 * declared pattern at (t, y) into Jd[n*n] (row-major, 0 outside the pattern).  user = 0: every
 * column by central differences of steps s and s/2, s = cbrt(uround)·max(|y_j|, 1), extrapolated
 * (Richardson: truncation error O(s⁴); a reference, not the integrator's forward differences);
 * user = 1: the callback's columns from the callback, the others as for user = 0.  Returns 0 or a negative status (HW_ERR_SOLVER if an RHS or the callback fails). */
int hw_sim_jacobian(hw_sim *sim, double t, const double *y, int user, double *Jd);

/* ---- running ---------------------------------------------------------------------------------- */
/* Initialise at (t0, y0).  May be called again to restart (clears history). */
int hw_sim_start(hw_sim *sim, double t0, const double *y0);
/* Integrate to t_end (or until stopped); returns hw_sim_outcome.  y at the final time is in
 * hw_sim_state().  Details (core/sim_run.c): hw_sim_state / hw_sim_time are the last accepted point
 * (or event); a stopped run may be continued by calling hw_sim_run again; a failed one needs
 * hw_sim_start.  Groups whose roots fire at the same instant are handled together (all their handlers,
 * in registration order, then one re-initialisation); a root of a component that fired at the last
 * event is ignored if it recurs within 1000·uround·(|t| + |h|) of it (re-fire guard).  The run fails
 * cleanly on cfg.max_steps, on a CVODE error (message names the flag and the last callback problem),
 * on a fatal callback, and when steps stop advancing t (stall guard, e.g. a step pinned against a
 * region where the RHS keeps failing). */
int hw_sim_run(hw_sim *sim, double t_end);
double hw_sim_time(const hw_sim *sim);
const double *hw_sim_state(const hw_sim *sim);
/* y(t) from the recorded history (cubic Hermite between accepted steps; for t before the start,
 * the initial state).  Callable from the RHS.  Returns 0, or HW_ERR_INVALID if t is outside the
 * recorded window (then y is the nearest recorded state). */
int hw_sim_history_eval(const hw_sim *sim, double t, double *y);
/* Counters accumulate from the last hw_sim_start over every hw_sim_run and re-initialisation.
 * rhs_evals: calls made by CVODE itself plus the driver's own (history derivative at the start and
 * after events); rhs_evals_jac: calls for finite-difference Jacobians (KLU: one per colour per
 * Jacobian; dense: CVODE's internal difference quotients).  lin_solves = Newton iterations. */
void hw_sim_get_stats(const hw_sim *sim, hw_sim_stats *st);
/* Diagnostic: per component, |estimated local error × error weight| of the last
 * accepted step (CVodeGetEstLocalErrors × CVodeGetErrWeights; CVODE accepts a step when the WRMS norm
 * of these, times its error constant, is ≤ 1), into e[hw_sim_size(sim)] (caller storage).  Meant for
 * the step callback; right after a re-initialisation there is no estimate (all 0).  Uses the
 * driver's scratch vectors, never allocates.  Returns 0 or a negative status. */
int hw_sim_weighted_errors(hw_sim *sim, double *e);
/* Diagnostic: the component whose weighted local error (hw_sim_weighted_errors) is the largest at
 * the last accepted step, the first of equal ones, into *imax; -1 where none is above 0 (right
 * after a re-initialisation: no estimate).  Never allocates.  Returns 0 or a negative status
 * (*imax unchanged). */
int hw_sim_largest_error(hw_sim *sim, int *imax);
/* Diagnostic: CVODE's error weights 1/(rtol·|y_i| + atol_i) at the current step into
 * w[hw_sim_size(sim)] (after the first step; meant for the step callback).  Returns 0 or a
 * negative status. */
int hw_sim_error_weights(hw_sim *sim, double *w);
/* Last failure message (CVODE flag name and text, or a callback's), "" if none. */
const char *hw_sim_message(const hw_sim *sim);
/* Why the run failed: HW_SIM_FAIL_NONE if it has not failed since hw_sim_start, HW_SIM_FAIL_RHS if
 * CVODE gave up on right-hand-side failures (its flags CV_RHSFUNC_FAIL, CV_FIRST_RHSFUNC_ERR,
 * CV_REPTD_RHSFUNC_ERR, CV_UNREC_RHSFUNC_ERR — the ones whose names hw_sim_message shows with
 * "RHSFUNC"), HW_SIM_FAIL_OTHER for anything else (other CVODE flags, max_steps, the stall guard, a
 * fatal handler, ...). */
typedef enum hw_sim_failure {
    HW_SIM_FAIL_NONE = 0,
    HW_SIM_FAIL_RHS = 1,
    HW_SIM_FAIL_OTHER = 2
} hw_sim_failure;
hw_sim_failure hw_sim_failure_kind(const hw_sim *sim);

/* Diagnostic for a module's declared pattern (after hw_sim_start; the modules' tests call it): a full
 * finite-difference Jacobian at (t, y) (n + 1 RHS calls; allocates, not for use inside callbacks);
 * counts the entries outside the declared pattern whose magnitude exceeds `thresh`.  Returns that
 * count (≥ 0; the first such entry in *row, *col if non-NULL) or a negative status. */
int hw_sim_check_pattern(hw_sim *sim, double t, const double *y, double thresh, int *row, int *col);

#endif
