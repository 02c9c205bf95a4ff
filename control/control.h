/* hillwalk — neural control: reflex and PD terms with delays, gait events and gait state machines.
 *
 * The controller is data (model-file sections `state_machines:` and `controllers:`), and it is pure:
 * it never touches the integrator or the physics.  The model hands it "sensor snapshots"
 * (hw_ctrl_io) — one per distinct sensory delay, taken from the recorded solution at t − delay — and
 * gets back a stimulation per muscle (ARCHITECTURE.md, Eq. 3.5–3.11 style terms):
 *
 *     S_m = clamp( Σ_terms active in the current state   gain · scale · gate( kp·(x − x0) + kd·ẋ ) ,
 *                  s_min, s_max )
 *
 * where x is the term's sensor (a muscle's F/Fmax, l_CE/l_opt or v_CE/|v_max|, a joint coordinate,
 * a body's world angle, or the constant 1), gate is identity, positive part or negative part, an
 * optional velocity gate requires ẋ > 0 (or < 0), `scale` is 1 or the leg's load (vertical ground
 * force of that leg / body weight, GH2010 load sharing), and a latched term freezes its value at the
 * moment its state is entered (GH2010's lean at take-off).
 *
 * Gait state machines: each machine (per leg or global) has named states and transitions fired by
 * gait events.  Gait events come from root functions evaluated on the current (undelayed) snapshot:
 * heel/ball height crossing 0 (→ heel_strike, ball_strike, heel_off, ball_off and the derived
 * touchdown, flat_foot, liftoff, and the contralateral versions), a coordinate's velocity crossing 0
 * (q_max / q_min: local extremum of a coordinate), a coordinate crossing a reference (q_up / q_down).
 * Entering a state may request actions (engage / disengage a named clutch); the model executes them.
 * Every transition is logged with its time.
 *
 * Delay scheme (ARCHITECTURE.md): the model evaluates each snapshot from the integrator's history at
 * t − delay (hw_sim_history_eval), the integrator's step being capped at the shortest delay.  This
 * module only lists the distinct delays (hw_ctrl_delay).
 *
 * hw_ctrl (constant during a run; after a change to it, hw_ctrl_finalize) and hw_ctrl_data (mutable:
 * states, contact flags, latches, log) are separate; evaluation and event handling never allocate. */
#ifndef HW_CONTROL_H
#define HW_CONTROL_H

#include <stddef.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/hw.h"

#define HW_CTRL_MAX_TERMS 256
#define HW_CTRL_MAX_MUSCLES 64
#define HW_CTRL_MAX_DELAYS 8
#define HW_CTRL_MAX_LEGS 2
#define HW_CTRL_MAX_MACHINES 8
#define HW_CTRL_MAX_STATES 8
#define HW_CTRL_MAX_TRANS 32
#define HW_CTRL_MAX_ROOTS 64
#define HW_CTRL_MAX_ACTIONS 8
#define HW_CTRL_MAX_TORQUES 8

/* Sensor of a term. */
typedef enum hw_ctrl_sensor {
    HW_SENS_CONST = 0,  /* x = 1, ẋ = 0 */
    HW_SENS_FORCE,      /* muscle force / Fmax */
    HW_SENS_LENGTH,     /* CE length / l_opt */
    HW_SENS_VELOCITY,   /* CE velocity / |v_max| (v_max in m/s), shortening negative */
    HW_SENS_COORD,      /* generalised coordinate q_i (rad or m) and q̇_i */
    HW_SENS_BODY,       /* world angle of a body (rad, ccw +) and its angular velocity */
    HW_SENS_LOAD        /* the term's leg load (vertical GRF / body weight), ẋ = 0 */
} hw_ctrl_sensor;

typedef enum hw_ctrl_gate { HW_GATE_NONE = 0, HW_GATE_POS = 1, HW_GATE_NEG = -1 } hw_ctrl_gate;

/* Law of a term.  PD: gain·gate(kp·(x − x0) + kd·ẋ) (GH2010's reflexes and PD terms).  GATED: the
 * raw delayed signal switched on by its threshold, gain·kp·x·u(x − x0) (Endo 2012 Eq. 3.5: "the
 * feedback terms are only enabled when the argument ... is positive"; kd and gate unused). */
typedef enum hw_ctrl_form { HW_FORM_PD = 0, HW_FORM_GATED = 1 } hw_ctrl_form;

/* Gait events (per leg).  The contralateral versions are the other leg's. */
typedef enum hw_gait_event {
    HW_EV_HEEL_STRIKE = 0, HW_EV_HEEL_OFF, HW_EV_BALL_STRIKE, HW_EV_BALL_OFF,
    HW_EV_TOUCHDOWN,      /* first contact point of the leg touches the ground */
    HW_EV_FLAT_FOOT,      /* second contact point touches (both down) */
    HW_EV_LIFTOFF,        /* last contact point leaves the ground */
    HW_EV_CONTRA_TOUCHDOWN, HW_EV_CONTRA_LIFTOFF, HW_EV_CONTRA_HEEL_STRIKE,
    HW_EV_Q_MAX,          /* coordinate velocity crosses 0 downwards (local maximum of q) */
    HW_EV_Q_MIN,          /* ... upwards (local minimum of q) */
    HW_EV_Q_UP,           /* q crosses the reference upwards */
    HW_EV_Q_DOWN,         /* q crosses the reference downwards */
    HW_EV_ENTERED,        /* a machine (this one or another of the same leg copy) entered a
                             given state: chains machines (Endo's thigh reference switches when the
                             knee machine reaches max swing extension) */
    HW_EV_COUNT
} hw_gait_event;

/* Name of a gait event as used in model files ("touchdown", "q_max", ...). */
const char *hw_gait_event_name(hw_gait_event e);

typedef struct hw_ctrl_term {
    char name[HW_NAME_MAX]; /* optional name (parameter files address every leg copy by it), "" */
    int muscle;           /* target: index into the output S of hw_ctrl_stimulation; below
                             nmuscles a muscle's stimulation, else the ideal joint torque
                             hw_ctrl.torque_q[muscle − nmuscles] */
    int leg;              /* leg whose machine state gates the term; -1 global */
    int machine;          /* state machine index, -1: always active */
    unsigned states;      /* bit mask of active states of `machine` */
    hw_ctrl_sensor sensor;
    int source;           /* muscle / coordinate / body index of the sensor */
    int delay;            /* index into hw_ctrl.delay */
    double gain, kp, kd, x0;
    double c_gain, c_value; /* a constant term: its written gain and const (gain = c_gain·c_value
                             after loading; parameter files set either); 0 for other sensors */
    hw_ctrl_gate gate;
    int vgate;            /* 0, +1 (only while ẋ > 0), −1 (only while ẋ < 0) */
    int scale_load;       /* multiply by the leg's load */
    int latch;            /* value frozen on entry to the active state */
    hw_ctrl_form form;
    int negate;           /* 1: the sensor reads −x, −ẋ (e.g. a shortening-positive CE velocity) */
} hw_ctrl_term;

typedef struct hw_ctrl_action {
    int engage;           /* 1 engage, 0 disengage */
    char name[HW_NAME_MAX]; /* clutch name, resolved by the model */
    int leg1;             /* 0: every leg copy; l + 1: leg copy l only (the entry's `leg:`) */
} hw_ctrl_action;

typedef struct hw_ctrl_trans {
    char name[HW_NAME_MAX]; /* optional: parameter files set the ref of every such transition
                             (state_machines.<machine>.transitions.<name>.ref) */
    int from;             /* state index, -1 = any */
    int to;
    hw_gait_event event;
    int coord[HW_CTRL_MAX_LEGS]; /* coordinate (per leg copy) for Q_* events and guards, else -1 */
    double ref;           /* reference for Q_UP / Q_DOWN and for the guard, rad or m */
    int root[HW_CTRL_MAX_LEGS]; /* Q_UP / Q_DOWN: root index per leg copy (its ref follows), -1 */
    int src_machine, src_state; /* HW_EV_ENTERED: the machine and state whose entry fires it */
    int guard;            /* 0 none; +1 fires only if q > ref, -1 only if q < ref (current q of
                             coord, read from the delay-0 snapshot) */
} hw_ctrl_trans;

typedef struct hw_ctrl_machine {
    char name[HW_NAME_MAX];
    int per_leg;          /* 1: one copy per leg; 0: one global copy (leg 0's events) */
    int nstates;
    char state[HW_CTRL_MAX_STATES][HW_NAME_MAX];
    int initial[HW_CTRL_MAX_LEGS];
    int ntrans;
    hw_ctrl_trans trans[HW_CTRL_MAX_TRANS];
    /* on-entry actions per state */
    int nact[HW_CTRL_MAX_STATES];
    hw_ctrl_action act[HW_CTRL_MAX_STATES][HW_CTRL_MAX_ACTIONS];
} hw_ctrl_machine;

typedef struct hw_ctrl_leg {
    char name[HW_NAME_MAX];   /* "l", "r": substituted for $leg in names */
    int contra;               /* index of the other leg */
    int heel, ball;           /* point indices (skeleton) of the contact points */
} hw_ctrl_leg;

/* One root function: kind 0 point height, 1 coordinate velocity, 2 coordinate − ref. */
typedef struct hw_ctrl_root {
    int kind, index, leg;
    double ref;
} hw_ctrl_root;

/* One term in the form the evaluation reads, derived from hw_ctrl_term by hw_ctrl_finalize: ~56
 * bytes instead of hw_ctrl_term's ~130 with its name first, and the leg copy of the term's machine
 * resolved. */
typedef struct hw_ctrl_plan_term {
    double kp, x0, kd, gain;
    unsigned states;         /* active-state mask of `machine` */
    short muscle, source;
    signed char machine;     /* -1: always active */
    signed char copy;        /* leg copy of `machine` that gates the term */
    signed char sensor, delay, gate, vgate, leg, scale_load, latch, form, negate;
} hw_ctrl_plan_term;

typedef struct hw_ctrl {
    int nlegs;
    hw_ctrl_leg leg[HW_CTRL_MAX_LEGS];
    int nmuscles;
    double s_min, s_max;      /* stimulation clamp (default 0.01, 1) */
    int ndelays;
    double delay[HW_CTRL_MAX_DELAYS]; /* s, distinct, ascending */
    int nterms;
    hw_ctrl_term term[HW_CTRL_MAX_TERMS];
    int nmachines;
    hw_ctrl_machine machine[HW_CTRL_MAX_MACHINES];
    int nroots;
    hw_ctrl_root root[HW_CTRL_MAX_ROOTS];
    int ntorques;             /* ideal joint torques (terms with `torque:`), metabolically free */
    int torque_q[HW_CTRL_MAX_TORQUES];          /* generalised coordinate each one acts on */
    char torque_name[HW_CTRL_MAX_TORQUES][HW_NAME_MAX];
    int delay0;               /* index of the zero delay (the current state), -1 if none */
    /* Derived from term[] by hw_ctrl_finalize (never edited directly): every evaluation reads
     * these.  Whoever changes term[] or nterms calls hw_ctrl_finalize before the next evaluation. */
    hw_ctrl_plan_term plan[HW_CTRL_MAX_TERMS];
} hw_ctrl;

/* A sensor snapshot.  All arrays are owned by the caller and indexed like the model: q/qd (nq),
 * angle/omega (nb), point_y/point_vy (np), muscle arrays (nmuscles, normalised as in hw_ctrl_sensor),
 * load (nlegs).  Unused arrays may be NULL if no term reads them. */
typedef struct hw_ctrl_io {
    const double *q, *qd;
    const double *angle, *omega;
    const double *point_y;
    const double *mus_f, *mus_l, *mus_v;
    const double *load;
} hw_ctrl_io;

typedef struct hw_ctrl_record {
    double t;
    int machine, leg, from, to;
    hw_gait_event event;
} hw_ctrl_record;

/* Mutable controller state. */
typedef struct hw_ctrl_data {
    int state[HW_CTRL_MAX_MACHINES][HW_CTRL_MAX_LEGS];
    int down[HW_CTRL_MAX_LEGS][2];          /* heel / ball on the ground */
    double latched[HW_CTRL_MAX_TERMS];
    double entered[HW_CTRL_MAX_MACHINES][HW_CTRL_MAX_LEGS]; /* time of last entry */
    /* log of transitions (caller-sized, see hw_ctrl_data_init); overflow counted */
    hw_ctrl_record *log;
    int nlog, caplog;
    long dropped;
    /* actions requested by the last hw_ctrl_handle call */
    int npending;
    hw_ctrl_action pending[HW_CTRL_MAX_ACTIONS * 4];
    int pending_leg[HW_CTRL_MAX_ACTIONS * 4];
    long events[HW_CTRL_MAX_LEGS][HW_EV_COUNT];  /* counts of each gait event */
} hw_ctrl_data;

/* ---- loading -------------------------------------------------------------------------------------- */
/* Read `legs:`, `state_machines:` and `controllers:` of a model document.  Names in them may contain
 * "$leg", replaced by each leg's name; muscle names resolve against muscle_names[nmuscles], joints and
 * bodies and points against the skeleton.  The result is finalized (hw_ctrl_finalize).  Errors:
 * "file:line: ..." in err. */
int hw_ctrl_from_doc(hw_ctrl *c, const hw_doc *doc, const hw_skeleton *s, int nmuscles,
                     const char *const *muscle_names, char *err, size_t n);
/* Rebuild the derived evaluation form c->plan from c->term (as MuJoCo's mj_setConst): called by the
 * loader and after any change to the terms (a gain, an offset, the term list).  Checks each term's
 * indices against c (muscle, delay, machine, leg, sensor, gates); returns 0, or HW_ERR_INVALID with
 * the offending term in err. */
int hw_ctrl_finalize(hw_ctrl *c, char *err, size_t n);
/* Index of a delay equal to d (within 1e-12 s), adding it if new; negative status if full. */
int hw_ctrl_add_delay(hw_ctrl *c, double d);
/* Index of a machine / of a state of machine m, or -1. */
int hw_ctrl_machine_index(const hw_ctrl *c, const char *name);
int hw_ctrl_state_index(const hw_ctrl *c, int m, const char *name);
/* Set the reference of every transition named `name` (rad or m; its Q_UP/Q_DOWN roots follow).
 * Returns the number of transitions changed (0: no such name). */
int hw_ctrl_set_trans_ref(hw_ctrl *c, const char *name, double ref);

/* ---- running -------------------------------------------------------------------------------------- */
/* Initialise states (machine initial states), contact flags from io_now (point height < 0 = down),
 * latches from io (ndelays snapshots) and the log storage (log[cap], caller-owned, may be NULL).
 * The entry actions of the initial states are queued in d->pending, as if each machine had just
 * entered its initial state at t = 0 (an initial state that engages a clutch starts engaged). */
void hw_ctrl_data_init(const hw_ctrl *c, hw_ctrl_data *d, const hw_ctrl_io *io_now,
                       const hw_ctrl_io *io, hw_ctrl_record *log, int cap);
/* Stimulations S[nmuscles] (clamped to [s_min, s_max]) followed by the ideal joint torques
 * S[nmuscles + k] (N·m on coordinate torque_q[k], unclamped) from the delayed snapshots io[ndelays]
 * (the right-hand side calls it once per new time). */
void hw_ctrl_stimulation(const hw_ctrl *c, const hw_ctrl_data *d, const hw_ctrl_io *io, double *S);
/* Value of one term (before clamping), for tests and plots. */
double hw_ctrl_term_value(const hw_ctrl *c, const hw_ctrl_data *d, int i, const hw_ctrl_io *io);
/* Root functions g[nroots] on the current snapshot; directions dir[nroots] (0 = both). */
void hw_ctrl_roots(const hw_ctrl *c, const hw_ctrl_io *io_now, double *g);
void hw_ctrl_root_dirs(const hw_ctrl *c, int *dir);
/* Apply fired roots (fired[nroots] = ±1 / 0) at time t: update contact flags, derive gait events,
 * fire transitions, log them, latch terms of entered states (from io[ndelays]) and queue actions
 * (d->pending).  Returns the number of transitions made. */
int hw_ctrl_handle(const hw_ctrl *c, hw_ctrl_data *d, double t, const int *fired,
                   const hw_ctrl_io *io);
/* Feed one gait event directly (scripted tests, or the model's own detection). */
int hw_ctrl_fire(const hw_ctrl *c, hw_ctrl_data *d, double t, int leg, hw_gait_event e, int coord,
                 const hw_ctrl_io *io);
/* As hw_ctrl_fire for Q_UP / Q_DOWN with the crossed reference (NAN: any reference). */
int hw_ctrl_fire_ref(const hw_ctrl *c, hw_ctrl_data *d, double t, int leg, hw_gait_event e,
                     int coord, double ref, const hw_ctrl_io *io);

#endif
