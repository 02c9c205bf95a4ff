/* hillwalk — the assembled forward-dynamics walker (skeleton + Hill muscles + joint soft limits +
 * ground contact + reflex controller + gait state machines) and its run.  Its gait measures are in
 * gait/gait.h, its output files in report/.
 *
 * One ODE (core/sim.h parts): q (nq), q̇ (nq), activation a (nm), CE length l_CE (nm), and two
 * quadratures: metabolic energy (J, Eq. 3.13) and positive CE work (J).  The right-hand side:
 *   kinematics → MTU lengths → stimulation from delayed sensor snapshots (history at t − delay) →
 *   activation and CE dynamics (GH2010 force balance) → muscle torques + soft limits + ground
 *   forces → M(q) q̈ = Q − h(q, q̇).
 * Event groups: contact (touch-down, lift-off, stick/slip per point: the force law's modes) and the
 * controller's roots (heel/ball height crossing the ground line, coordinate extrema and crossings).
 * Gait contact is geometric (point below the ground line): the GH2010 force law lets a point that
 * relaxes faster than v_y lose its force while still in the ground and regain it a moment later;
 * that chatter must not be read as lift-off and touch-down of the leg.
 *
 * Delays (ARCHITECTURE.md): snapshots are evaluated from the integrator history at t − delay (cubic
 * Hermite between accepted steps) and the step is capped at the shortest delay.  Snapshots are
 * cached per t, so the finite-difference Jacobian (same t, perturbed y) reuses them.
 *
 * hw_walker_model is constant after loading; hw_walker is one run (owns the integrator, the discrete
 * state, the event log and the recorded time series). */
#ifndef HW_WALKER_H
#define HW_WALKER_H

#include <stddef.h>
#include <stdio.h>

#include "contact/contact.h"
#include "control/control.h"
#include "core/body.h"
#include "core/sim.h"
#include "muscle/muscle.h"
#include "muscle/sec.h"
#include "prosthesis/prosthesis.h"

/* Longest run accepted (s): model file `run.duration`, parameter `run.duration`, `simulate
 * --duration` and hw_walker_init all check 0 < duration <= this (finite) before using it. */
#define HW_WALKER_MAX_DURATION 3600.0
/* The accepted run durations, the one predicate of those four checks:
 * 0 < d <= HW_WALKER_MAX_DURATION (false for NaN and ±inf). */
static inline int hw_walker_duration_ok(double d) { return d > 0.0 && d <= HW_WALKER_MAX_DURATION; }

/* The KLU Jacobian: every column by coloured finite differences, or the muscles' activation and
 * CE-length columns analytic and the rest finite differences (model/walker_jac.c). */
typedef enum hw_walker_jacobian { HW_WALKER_JAC_FD = 0, HW_WALKER_JAC_ANALYTIC = 1 } hw_walker_jacobian;

/* An external push on the HAT (model file `push:`, parameters push.*, `simulate --push`;
 * model/walker_push.c): a constant force of `force` N (signed) along the direction angle_deg
 * (from the forward horizontal, counter-clockwise: 0 forward, 90 up, 180 backward) at the HAT's
 * centre of mass for `duration` s, starting at time `t`, or after the count-th gait event `event`
 * of leg `leg` (touchdown, liftoff, heel_strike ...) by phase·(the time since the previous such
 * event of that leg) + delay s: phase is the fraction of the gait cycle measured from that event.
 * force 0 is no push (no event group: the walk is the unpushed one bit for bit). */
typedef struct hw_push {
    double force;                 /* N */
    double angle_deg;             /* direction, degrees */
    double duration;              /* s, > 0 */
    double t;                     /* start time, s (event < 0) */
    int event;                    /* hw_gait_event that starts it, -1: at time t */
    int leg;                      /* the event's leg (index into ctrl.leg) */
    int count;                    /* the count-th such event, >= 1 (>= 2 with phase > 0) */
    double phase;                 /* 0 <= phase < 1: fraction of the last period of the event */
    double delay;                 /* s, >= 0 */
} hw_push;

/* A powered prosthesis on one leg (model file `prosthesis:`, model/walker_prosthesis.c): the
 * controller of prosthesis/ called at its fixed rate as a sampler of the integrator (exact sample
 * instants), its ankle torque command held (zero-order hold) on the ankle coordinate between
 * samples, its clutch command engaging and releasing one clutch of `secs:`. */
typedef struct hw_walker_prosthesis {
    int on;                /* 0: no prosthesis */
    int leg;               /* index in ctrl.leg: its heel and ball points are the contact switches */
    int ankle_q, knee_q;   /* coordinates of the ankle and knee joints */
    int clutch;            /* clutch (m->secs.sec) the clutch command drives, -1 none */
    hw_pros_params p;      /* the controller's parameters */
} hw_walker_prosthesis;

/* One sample of the prosthesis in a run's trace (hw_walker.pros_trace). */
typedef struct hw_walker_pros_sample {
    double t;              /* s: the sample instant */
    hw_pros_in in;         /* what the controller measured */
    hw_pros_out out;       /* what it returned */
    double Q;              /* N·m, the generalised torque held on the ankle coordinate after it */
    int clutch_engaged;    /* the clutch's state after the sample */
} hw_walker_pros_sample;

typedef struct hw_walker_model {
    char name[HW_NAME_MAX];
    hw_skeleton skel;             /* skel.q0[1] is derived: initial_y - ground_sink */
    hw_muscle_set mus;            /* mus.m[i].p.v_max and .g.l_ref are derived (finalize) */
    hw_sec_set secs;              /* joint limits, ligaments and SECs (clutches; GH2010 has none) */
    hw_contact_model contact;
    hw_ctrl ctrl;                 /* ctrl.delay[] is derived from the terms' delays (finalize) */
    hw_push push;                 /* external push on the HAT (force 0: none) */
    double mass;                  /* total body mass, kg */
    double duration;              /* s (model file `run: duration`, default 20) */
    double fall_height;           /* m: the run ends as a fall when the hip height drops below */
    double output_dt;             /* s, recording interval of the time series (default 0.001) */
    double ground_sink;           /* m (model file `run: ground_sink`): initial y lowered by this */
    double initial_y;             /* m, the base height y as written (skeleton `initial: q: y`) */
    double a0[HW_MAX_MUSCLES];    /* initial activations (default: the stimulation floor) */
    double lce0[HW_MAX_MUSCLES];  /* initial CE lengths, m (0 = static equilibrium at a0) */
    int hip_point;                /* skeleton point index used for the fall height (hip_l) */
    int stance_foot_at_rest;      /* 1 (default): initial stance-leg rates put its foot at rest */
    hw_sim_config cfg;            /* integrator settings (model file `integrator:`) */
    hw_walker_jacobian jacobian;  /* integrator.jacobian: fd (default) or analytic */
    /* Per-part absolute tolerances (model file integrator: atol_q, ...; 0 = cfg.atol): coordinates
     * (m or rad), their rates (m/s or rad/s), activations (1), CE lengths (m), energies (J).
     * atol_lce_lopt > 0: each muscle's CE length gets atol_lce_lopt × its l_opt instead (a
     * tolerance on l_CE/l_opt, the length the muscle's force laws read); 0 = off. */
    double atol_q, atol_qd, atol_a, atol_lce, atol_energy, atol_lce_lopt;
    /* The scaled body of an `anthropometry:` section (0, 0: `bodies:`): its mass (kg) and leg length
     * (m) as built, and the ratios the model file's lengths and stiffnesses were scaled by to reach
     * them from the values the file was written for (1, 1 unless loaded for another participant:
     * hw_walker_model_load_as). */
    double anthro_mass, anthro_leg;
    double scale_length, scale_mass;
    /* anthropometry.similarity: 0 "mass" (forces, gains, times as written; stiffnesses ∝ mass),
     * 1 "froude" (dynamic similarity at equal Froude number: hw_walker_model_load_as) */
    int similarity;
    hw_walker_prosthesis pros;    /* model file `prosthesis:` (pros.on = 0 without one) */
} hw_walker_model;

/* Read a complete walker model file (sections bodies, points, initial, muscles, joint_limits,
 * contact, legs, state_machines, controllers, run, integrator, muscle_initial).  If params_path is
 * not NULL, its `set:` map overrides values (see hw_walker_apply_params).  The model is finalized
 * (hw_walker_model_finalize).  Errors "file:line: ..." */
int hw_walker_model_load(hw_walker_model *m, const char *path, const char *params_path, char *err,
                         size_t n);
/* hw_walker_model_load for a participant of body mass `mass` (kg) and leg length `leg_length` (m,
 * ground to hip standing; Table A.1), both > 0, of a model file with an `anthropometry:` section
 * written for another body (its mass M₀ and leg length L₀).  With λ = leg_length / L₀ and
 * μ = mass / M₀ (model/walker_participant.c):
 *   the body is built for the participant (hw_anthro_skeleton_scaled), and the ground stiffnesses
 *   that the `ground:` shortcut derives from the body weight follow it;
 *   ∝ λ: every muscle's l_opt, l_slack and moment arms (v_max stays in l_opt/s, so it follows
 *   l_opt), every linear clutch arm (m), each Achilles junction's heel arm and rest length (and an
 *   explicit path_ref), run.fall_height;
 *   ∝ μ ("per kg"): every muscle's linear series stiffness k_se, every clutch and ligament
 *   stiffness;
 *   ∝ μ/λ: each Achilles stiffness (Eq. 2.4, k = Y·CSA/l with CSA ∝ mass and l ∝ height);
 *   unscaled: Fmax (spec §1.5: forces from the literature), the controller's gains, thresholds
 *   (normalised signals) and delays, reference angles, the joint soft limits (GH2010's
 *   0.3 N·m/deg), ideal joint torques' gains, rotary clutch signs;
 *   a prosthesis (`prosthesis:`): its virtual AP as the intact AP (l_opt, l_slack, the Achilles
 *   rest length and the arm ∝ λ, k_se ∝ μ, k_tendon ∝ μ/λ) and its dorsiflexor spring ∝ μ; its
 *   clutch (the AG: hardware), the AG spring and the swing PD unscaled.
 * With `anthropometry: {..., similarity: froude}` the participant is instead the model scaled
 * dynamically similar at equal Froude number (g fixed, so times ∝ √λ, speeds ∝ √λ, forces ∝ μ):
 *   ∝ λ: as above, and run.ground_sink;
 *   ∝ μ: every muscle's Fmax;
 *   ∝ μ/λ (N/m): every muscle's linear k_se, every linear clutch, each Achilles stiffness, the
 *   ground's vertical and horizontal stiffnesses (the body weight's share already follows μ);
 *   ∝ μ·λ (N·m/rad): every rotary clutch, ligament and joint soft limit, ideal joint torques' kp;
 *   ∝ μ·λ^1.5: ideal joint torques' kd;
 *   ∝ √λ (s, m/s): muscles' activation time constant tau, the controller's delays and every
 *   stimulation term's kd (per rad/s or per unit of ẋ), the ground's relaxation and stiction
 *   speeds, the initial forward and vertical speeds;
 *   ∝ 1/√λ: muscles' v_max (l_opt/s), soft limits' relaxation rates, the initial joint and HAT
 *   rates;
 *   unscaled: angles, normalised thresholds, stimulation gains on normalised signals, friction,
 *   run.duration (the walk is timed in seconds).  A prosthesis's virtual AP follows the intact AP
 *   (Fmax, k_se, tau, v_max, its reflex delay) and its dorsiflexor spring the rotary clutches; the
 *   device's swing PD, sample period and AG spring stay as written.
 * The parameter file (if any) is applied after the scaling, so its values are absolute
 * (hw_walker_model_load_as_base_params applies it before).  A model
 * without `anthropometry:` gets HW_ERR_INVALID ("...: --participant needs an anthropometry:
 * section").  mass = leg_length = 0: hw_walker_model_load. */
int hw_walker_model_load_as(hw_walker_model *m, const char *path, const char *params_path,
                            double mass, double leg_length, char *err, size_t n);
/* hw_walker_model_load_as with the parameter file's values written for the model file's own body
 * (its `anthropometry:` mass and leg length, e.g. participant 1's optimum): they are applied before
 * the participant's scaling and scale with the model's other values.  Without a participant
 * (mass = leg_length = 0) the same as hw_walker_model_load. */
int hw_walker_model_load_as_base_params(hw_walker_model *m, const char *path,
                                        const char *params_path, double mass, double leg_length,
                                        char *err, size_t n);
/* The value of the number a parameter path names (the paths of hw_walker_set_param: muscles'
 * numbers, controller terms' kp, kd, gain, const, x0, x0_deg, delay, clutch, ligament and Achilles
 * numbers, named transitions' ref / ref_deg, the prosthesis controller's prosthesis.params.*,
 * run.duration, run.fall_height, run.ground_sink), in
 * the units a parameter file sets it.  "$leg" and '+'-joined paths must all hold the same value.
 * 0, or HW_ERR_NOTFOUND / HW_ERR_INVALID with a message. */
int hw_walker_get_param(const hw_walker_model *m, const char *name, double *value, char *err,
                        size_t n);
/* Apply a parameter file `set: {path: value, ...}`: each path names a number of the model file by
 * its keys joined with '.', a list entry by its name (model/walker_params.c lists them), e.g.
 *   run.duration, integrator.rtol, integrator.atol_qd, muscle_initial.a,
 *   initial.q.theta_deg, initial.qd.x, muscles.list.SOL_l.l_opt, controllers.s_max,
 *   controllers.terms.sol_kf.kp (every leg copy of the named term).
 * Values in the model file's units and with its checks.  Returns 0 or a negative status with
 * "file:line: ..." in err (an unknown path lists the nearest valid ones). */
int hw_walker_apply_params(hw_walker_model *m, const char *params_path, char *err, size_t n);
/* The SEC (index into m->secs.sec) an entry action names for leg copy `leg` ($leg replaced by the
 * leg's name; leg < 0 or a global machine: the name as written), or -1.  The resolved name goes to
 * name[n] unless NULL. */
int hw_walker_action_sec(const hw_walker_model *m, const hw_ctrl_action *a, int leg, char *name,
                         size_t n);
/* Set one parameter (a path as in the parameter file) to value and finalize the model.  Returns 0,
 * or a negative status with "path: what is wrong (expected ...)" in err (the model unchanged). */
int hw_walker_set_param(hw_walker_model *m, const char *name, double value, char *err, size_t n);
/* Set the push from "KEY=VALUE,..." (keys of the model file's push: section; event and leg by
 * name), on top of the model's push.  0 or a negative status with a message (the model unchanged). */
int hw_walker_set_push(hw_walker_model *m, const char *spec, char *err, size_t n);
/* Recompute every derived constant of the model from the values as written (each muscle's
 * hw_muscle_finalize: v_max from v_max_lopt and l_opt, l_ref = l_opt + l_slack, the laws'
 * constants; the initial y from initial_y and ground_sink; the controller's table of distinct
 * delays and hw_ctrl_finalize): called by the loader and by hw_walker_set_param; a caller that
 * edits fields directly calls it before hw_walker_init.
 * Returns 0 or a negative status with a message in err. */
int hw_walker_model_finalize(hw_walker_model *m, char *err, size_t n);

typedef enum hw_walker_outcome {
    HW_WALKER_COMPLETED = 0, /* reached the duration */
    HW_WALKER_FELL = 1,      /* hip below fall_height */
    HW_WALKER_NONFINITE = 2, /* non-finite state */
    HW_WALKER_SOLVER = 3     /* integrator failure */
} hw_walker_outcome;

const char *hw_walker_outcome_name(hw_walker_outcome o);

/* One recorded sample (every output_dt). */
typedef struct hw_walker_sample {
    double t;
    double q[HW_MAX_Q], qd[HW_MAX_Q];
    double grf[2][2];           /* per leg (0 = first leg, l) ground force, N (x fwd, y up) */
    double cop[2];              /* per leg centre of pressure x, m */
    double act[HW_MAX_MUSCLES]; /* activations (the stimulations are not recorded: no output
                                   reads them, and they would need the delayed snapshots) */
    double force[HW_MAX_MUSCLES]; /* MTU forces, N */
    double moment[2][3];        /* internal joint moments per leg (hip ext +, knee ext +, ankle
                                   plantarflexor +; Winter's convention), N·m: muscles + limits */
    double angle[2][3];         /* clinical hip flexion, knee flexion, ankle dorsiflexion, rad */
    double metab;               /* metabolic energy so far, J */
    double work_pos;            /* positive CE work so far, J */
    double energy_mech;         /* kinetic + potential energy, J */
    int state[2];               /* first machine's state per leg */
} hw_walker_sample;

/* The per-unit trace of a run (hw_walker.trace_units = 1 between hw_walker_init and hw_walker_run;
 * model/walker_trace.c): one row of HW_WALKER_TRACE_W doubles per unit per output time, next to
 * w->rec (row block i belongs to w->rec[i]).  Units in this order: the muscles (index i), the
 * clutches (m->secs.sec), the ligaments (m->secs.spring of kind ligament), the Achilles junctions,
 * the soft joint limits (m->secs.spring of kind limit).
 * Values of a unit row:
 *   [0] elastic energy stored, J (muscle: its series element F_SE²/(2 k_se) or the quadratic law's
 *       ∫F dl; clutch ½k s₊²; ligament ½k Δ²; junction: the Achilles spring ½F_A²/k_A alone);
 *   [1..3] power the unit delivers to the skeleton at the coordinates q_unit[u][0..2] (W: the
 *       unit's generalised force there times q̇; -1 coordinate: 0);
 *   muscle [4] l_CE m, [5] v_CE m/s (+ lengthening), [6] F_CE N (a·Fmax·f_l·f_v), [7] F_SE N;
 *   clutch [4] stretch (m or rad), [5] force (N or N·m); junction [4] F_A N; soft limit [0] its
 *   elastic part ½kΔ² (the limit is viscoelastic: not a spring of the thesis's model), [4]
 *   penetration Δ rad, [5] torque N·m (conjugate to the clinical angle). */
#define HW_WALKER_TRACE_W 8
typedef struct hw_walker_trace {
    int nu;                       /* units */
    int kind[HW_MAX_MUSCLES + HW_MAX_SECS + HW_MAX_SPRINGS + HW_MAX_JUNCTIONS]; /* 0 muscle, 1
                                     clutch, 2 ligament, 3 junction, 4 soft limit */
    int index[HW_MAX_MUSCLES + HW_MAX_SECS + HW_MAX_SPRINGS + HW_MAX_JUNCTIONS]; /* in its set */
    int q[HW_MAX_MUSCLES + HW_MAX_SECS + HW_MAX_SPRINGS + HW_MAX_JUNCTIONS][3];
    int n, cap;                   /* rows recorded (== nrec while recording), allocated */
    double *v;                    /* n × nu × HW_WALKER_TRACE_W */
    int oom;                      /* 1: could not grow (the trace stops; the run goes on) */
} hw_walker_trace;

/* Row of unit u at sample i (NULL past the end). */
static inline const double *hw_walker_trace_row(const hw_walker_trace *t, int i, int u)
{
    return i >= 0 && i < t->n ? t->v + ((size_t)i * (size_t)t->nu + (size_t)u) * HW_WALKER_TRACE_W : NULL;
}

struct hw_walker;
/* The soft joint limits (m->secs.spring of kind limit) at recorded sample s of run w: plim[leg][j]
 * gets the power the limits of leg (0, 1) deliver at its joint j (0 hip, 1 knee, 2 ankle), W, by
 * the law and at the angles the right-hand side applies them (hw_spring_eval at the sample's q,
 * q̇); pnet (unless NULL) the joint's net power, every generalised force at it (muscles, junctions,
 * limits, ligaments, clutches, ideal torques: the record's moment) times its rate.  0 where the leg
 * or joint does not exist.  Nothing is integrated: gait/ hw_gait_limit_work integrates the record. */
void hw_walker_limit_power(const struct hw_walker *w, const hw_walker_sample *s, double plim[2][3],
                           double pnet[2][3]);
/* An observer of a run (e.g. a live publisher): called at every output time, after the sample s has
 * been recorded, with the state vector y at that time (layout off_q, off_qd, off_a, off_l, off_e of
 * the walker).  It sees the walker read-only, must not block, and cannot stop or change the run;
 * s and y are valid during the call only. */
typedef void (*hw_walker_observer)(void *ctx, const struct hw_walker *w, const hw_walker_sample *s,
                                 const double *y);

typedef struct hw_walker {
    const hw_walker_model *m;
    hw_sim *sim;
    /* layout */
    int nq, nm, off_q, off_qd, off_a, off_l, off_e, ny;
    /* discrete state */
    hw_contact_state cst;
    hw_ctrl_data cd;
    hw_ctrl_record *log;
    int caplog;
    /* recorded series */
    hw_walker_sample *rec;       /* grows during the run (doubling, from the output callback) */
    int nrec, caprec;
    int rec_oom;                 /* 1: the record could not grow; the run stopped (w->message) */
    /* clutches (m->secs.sec): discrete state, the stretch found at each root-found release (m or
     * rad; ~0 up to the root tolerance; NaN before the first) and the largest stored energy seen
     * at the output times (J) */
    hw_sec_state sec[HW_MAX_SECS];
    double sec_s_release[HW_MAX_SECS];
    double sec_e_max[HW_MAX_SECS];
    /* Per-unit energetics over the run, accumulated at the output times (Table 3.7): each
     * clutch's positive work on the skeleton (the sum of the decreases of its stored energy between
     * consecutive output times while engaged; its stored energy at the previous output time in
     * sec_e_prev), J; each muscle's metabolic energy, the trapezoid over the output times of its
     * rate at the sample's a, l_CE and l_MTU with the stimulation of the latest right-hand side
     * evaluation (so it sums to the exact quadrature `metab` only to the order of output_dt; the
     * rate at the previous output time in mus_met_prev), J. */
    double sec_w_pos[HW_MAX_SECS], sec_e_prev[HW_MAX_SECS];
    double mus_metab[HW_MAX_MUSCLES], mus_met_prev[HW_MAX_MUSCLES];
    double t_nonfinite;          /* first t of a non-finite right-hand side, s (-1: none) */
    /* the push (m->push): 0 waiting for its event, 1 scheduled at push_on, 2 acting until
     * push_off, 3 done; push_prev: time of the previous counted event (for its phase) */
    int push_mode;
    double push_on, push_off, push_prev;
    /* outcome */
    hw_walker_outcome outcome;
    double t_end;
    char message[256];
    hw_sim_stats stats;
    double wall;                 /* s of wall clock for the run */
    long rhs_calls, snapshot_evals, numeric_issues;
    long step_hist[16];          /* accepted steps by size: bin b holds h in [2^b, 2^(b+1)) µs */
    double t_prev_step;
    /* Step diagnosis, only if the caller sets diag_steps = 1 between hw_walker_init and
     * hw_walker_run (bench_walk does): at every accepted step, the component of y with the largest
     * weighted local error (hw_sim_weighted_errors) is counted in err_dom[i] (y layout: off_q,
     * off_qd, off_a, off_l, off_e; a state of more than HW_WALKER_DIAG_MAX components is not
     * diagnosed at all: no step is counted anywhere), and the step in phase_steps/phase_time by
     * the number of legs with a contact point on the ground (0, 1, 2) and separately in
     * restart_steps/restart_time if it ends within 2 ms of the last CVODE re-initialisation. */
    int diag_steps;
#define HW_WALKER_DIAG_MAX 128
    long err_dom[HW_WALKER_DIAG_MAX];
    long phase_steps[3], restart_steps;
    double phase_time[3], restart_time, t_restart;
    /* diagnostic hook called after every accepted step and after every event (the driver's step
     * callback, before the fall check), with the state there; NULL (hw_walker_init's default) =
     * none.  It may read the integrator (hw_sim_get_stats, hw_sim_weighted_errors on w->sim) and
     * the discrete state, and must change nothing the run reads (bench/bench_steps.c uses it).
     * Set between hw_walker_init and hw_walker_run. */
    void (*step_hook)(void *ctx, struct hw_walker *w, double t, const double *y);
    void *step_hook_ctx;
    /* observer called at the output times; NULL (hw_walker_init's default) = none.  Set between
     * hw_walker_init and hw_walker_run. */
    hw_walker_observer observer;
    void *observer_ctx;
    /* per-unit trace (Chapter 3 outputs): set trace_units = 1 between hw_walker_init and
     * hw_walker_run; freed by hw_walker_deinit */
    int trace_units;
    hw_walker_trace trace;
    /* prosthesis (m->pros.on): the controller's state, its last output, the generalised torque held
     * on the ankle coordinate (read by the RHS), samples taken; an optional trace of every sample
     * into caller storage (set pros_trace and pros_trace_cap between hw_walker_init and
     * hw_walker_run; pros_ntrace counts the samples stored) */
    hw_pros_state pros_st;
    hw_pros_out pros_out;
    double pros_Q;
    long pros_samples;
    hw_walker_pros_sample *pros_trace;
    int pros_trace_cap, pros_ntrace;
    /* work space (RHS) */
    void *ws;
} hw_walker;

/* Create a run (integrator set up, initial state consistent with the model: stance foot on the
 * ground, muscles in static equilibrium).  *w is caller storage. */
int hw_walker_init(hw_walker *w, const hw_walker_model *m, char *err, size_t n);
void hw_walker_deinit(hw_walker *w);
/* Run to the model's duration or until a fall; returns 0 (the outcome is in w->outcome) or a
 * negative status for set-up failures and for HW_ERR_NOMEM when the record cannot grow (the run
 * then stopped early; w->message says where). */
int hw_walker_run(hw_walker *w);
/* The state vector at the end and its size. */
const double *hw_walker_state(const hw_walker *w);
/* The index of the last record sample at or before t (w->rec's times never decrease): 0 where t
 * precedes them all, -1 where the record is empty.  A bisection, O(log nrec). */
int hw_walker_rec_index(const hw_walker *w, double t);

#endif
