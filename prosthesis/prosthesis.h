/* hillwalk prosthesis — the fixed-step controller of a powered ankle prosthesis with an artificial
 * gastrocnemius (AG), after Endo (2012) Appendix C, Fig. C-4 (thesis text @146015–147529).
 *
 * Stand-alone: this folder includes nothing of the rest of hillwalk and needs only the C library's
 * <math.h> (libm); it never allocates and keeps no global mutable state (every byte of its state is
 * in the caller's hw_pros_state), so it is the kind of code a prosthesis microcontroller runs at a
 * fixed rate (1 kHz by default).  A parameter file loader lives outside the library
 * (model/prosthesis_load.c); here the parameters are a plain struct with defaults.
 *
 * Each call of hw_pros_step is one sample k (time k·dt from hw_pros_init): it reads the measured
 * ankle and knee angles and velocities and the heel and toe contact switches and returns the ankle
 * torque command and the AG clutch command.  The result depends on the sequence of samples only,
 * never on wall-clock time or on how the calls are grouped.
 *
 * Ankle state machine (Fig. C-4 left, the Chapter 3 ankle machine, Fig. 3-4):
 *   A1  heel strike (HS: first contact) .. foot flat: dorsiflexor spring emulation — a pull-only
 *       rotary spring k_ad engaged at the ankle angle of HS; it resists plantarflexion and
 *       disengages for the stride when its stretch returns to zero (as the Chapter 3 AD clutch);
 *   A2  foot flat (FF: heel and toe down) .. toe off: the virtual ankle plantar flexor (AP) with
 *       the reflex of Eq. 3.5 switched on;
 *   A3  toe off (TO: last contact lost) .. heel strike: PD to the equilibrium angle theta_pd.
 *   A heel strike and foot flat in one sample pass through A1 (the spring engaged) to A2; a contact
 *   change within t_bounce of the last contact event is ignored (a bounce).
 * The virtual AP is a Hill muscle (Eq. 3.1–3.4, the walker's laws: f_l, f_v with N and K, GH2010
 * parallel and buffer elasticity) with a linear series spring (its series element and the Achilles
 * tendon in series) on a constant moment arm; its activation and CE length are integrated in every
 * state (stimulation s0 outside A2), so its force — the AP's share of the command — is continuous
 * across every transition.  Ankle torque command = r·F_AP + spring + (A3: PD).
 * AG state machine (Fig. C-4 right, @147115): K1 from HS, clutch off; K2 at the maximum stance knee
 * flexion: clutch on, the spring's equilibrium at the knee angle then; K3 when the knee returns to
 * that angle (the stretch falling back to zero) or at TO: clutch off until the next HS.
 * The maximum-flexion detector arms at the first stance sample whose knee flexion velocity exceeds
 * flex_arm, records the knee's running maximum from then on, and fires at the first sample with
 *   knee velocity <= 0,  knee <= running maximum − flex_hyst,  time since HS >= flex_t_min.
 * With flex_hyst = flex_t_min = 0 that is the first pause of flexion (the velocity turning from > 0
 * to <= 0).  A loading response with a wobble — the knee pausing for a few milliseconds at foot
 * flat, flexing on a few degrees to its true maximum, then extending by 20–30° into mid stance, as
 * the Chapter 3 amputee walker's does (a 0.4° dip at 24° before its 26° peak) — fires that rule at
 * the wobble, and the knee flexing on through the engagement angle releases the clutch at once.
 * flex_hyst separates the two by amplitude (a dip smaller than flex_hyst never fires; the true
 * peak does, flex_hyst later), which does not depend on the cadence; flex_t_min separates them by
 * time, which does.  The clutch is engaged at the knee angle of the firing sample, flex_hyst (and
 * the extension since) below the peak, as a clutch locks its spring where it is: a larger flex_hyst
 * costs that much of the spring's stretch.
 *
 * Sign conventions: angles clinical — ankle dorsiflexion +, knee flexion + (rad, rad/s); the torque
 * command is the internal ankle moment, plantarflexor + (N·m, Winter's convention).  A device with
 * a parallel spring subtracts that spring's torque from the command in its motor layer. */
#ifndef HW_PROSTHESIS_H
#define HW_PROSTHESIS_H

/* Length of the reflex delay line, samples: delay/dt must be at most HW_PROS_DELAY_MAX − 2. */
#define HW_PROS_DELAY_MAX 128

/* Parameters (all double).  hw_pros_default_params gives the thesis's values (Chapter 3 walker,
 * participant 1, and Appendix C's AG spring); hw_pros_param_info_at lists every field with its
 * unit, range and meaning. */
typedef struct hw_pros_params {
    double dt;          /* s, sample period (0.001: 1 kHz) */
    /* virtual ankle plantar flexor (AP): Hill CE + linear series spring on a constant arm */
    double fmax;        /* N, maximum isometric force (4000) */
    double l_opt;       /* m, CE optimal length (0.04) */
    double v_max;       /* l_opt/s, maximum shortening speed (6) */
    double w;           /* 1, f_l width (0.56) */
    double fl_c;        /* 1, f_l shape (ln 0.05) */
    double n_ecc;       /* 1, eccentric force enhancement N (1.8, Table 3.1) */
    double k_hill;      /* 1, Hill curvature K (5) */
    double tau;         /* s, excitation–contraction time constant (0.01) */
    double k_se;        /* N/m, series element stiffness (251 120, Table 3.9) */
    double l_slack;     /* m, series element rest length (0.0337) */
    double k_tendon;    /* N/m, Achilles stiffness in series with it (283 400; 0 = rigid) */
    double l_tendon;    /* m, Achilles rest length (0.2237) */
    double arm;         /* m, moment arm at the ankle (0.0495) */
    double theta_ref;   /* rad, ankle dorsiflexion where the CE is at l_opt and the springs slack (−10°) */
    /* reflex, Eq. 3.5: S = s0 + g_f·F̂·u(F̂ − f0) + g_l·l̂·u(l̂ − l0) + g_v·v̂·u(v̂ − v0), signals
     * delayed by `delay`; F̂ = F/fmax, l̂ = l_CE/l_opt, v̂ = shortening speed/v_max */
    double s0;          /* 1, pre-stimulation (0.01) */
    double s_min;       /* 1, stimulation floor (0.01) */
    double s_max;       /* 1, stimulation ceiling (1) */
    double g_f, f0;     /* force gain and threshold (1.2, 0.05) */
    double g_l, l0;     /* length gain and threshold (0.5, 1.0) */
    double g_v, v0;     /* velocity gain and threshold (0.5, 0.0) */
    double delay;       /* s, reflex delay (0.020) */
    /* A1: dorsiflexor spring emulation */
    double k_ad;        /* N·m/rad (38.91, the Chapter 2 fit of participant 1) */
    /* A3: swing PD */
    double kp;          /* N·m/rad (5) */
    double kd;          /* N·m·s/rad (0.3) */
    double theta_pd;    /* rad, equilibrium ankle angle (0) */
    /* AG */
    double k_ag;        /* N·m/rad, the AG coil spring (120, @145362): for the expected AG torque */
    double ag_on;       /* 1: the clutch is commanded (AG on); 0: never engaged (AG off, the pilot
                           study's second condition, @147800); the machine still runs */
    double flex_arm;    /* rad/s, the stance knee flexion velocity that arms the maximum-flexion
                           detector (0: any flexion) */
    double flex_hyst;   /* rad, how far the knee must extend below its running stance maximum
                           before the detector fires (0: at the first pause of flexion) */
    double flex_t_min;  /* s, time from heel strike before the detector may fire (0: at once) */
    /* contact */
    double t_bounce;    /* s, a contact change this soon after the last contact event is ignored
                           (0.01: the spec's bounce rule) */
} hw_pros_params;

/* One sample's measurements. */
typedef struct hw_pros_in {
    double ankle, ankle_vel; /* rad, rad/s: dorsiflexion + */
    double knee, knee_vel;   /* rad, rad/s: flexion + */
    int heel, toe;           /* contact switches: nonzero = on the ground */
} hw_pros_in;

enum { HW_PROS_A1 = 1, HW_PROS_A2 = 2, HW_PROS_A3 = 3 }; /* ankle states */
enum { HW_PROS_K1 = 1, HW_PROS_K2 = 2, HW_PROS_K3 = 3 }; /* AG states */

/* Events of a sample (hw_pros_out.events bits). */
enum {
    HW_PROS_EV_HS = 1,       /* heel strike: first contact */
    HW_PROS_EV_FF = 2,       /* foot flat: heel and toe down */
    HW_PROS_EV_TO = 4,       /* toe off: last contact lost */
    HW_PROS_EV_MAXFLEX = 8,  /* maximum stance knee flexion: AG engaged */
    HW_PROS_EV_AG_OFF = 16,  /* AG released (knee back to its engagement angle, or TO) */
    HW_PROS_EV_AD_OFF = 32   /* dorsiflexor spring released at zero stretch */
};

typedef struct hw_pros_out {
    double torque;       /* N·m, ankle torque command, plantarflexor + */
    int clutch;          /* AG clutch command: 1 engaged, 0 free */
    int ankle_state;     /* HW_PROS_A* */
    int ag_state;        /* HW_PROS_K* */
    int events;          /* HW_PROS_EV_* bits of this sample */
    /* the parts of the command and the virtual muscle */
    double tau_ap, tau_ad, tau_pd; /* N·m */
    double tau_ag;       /* N·m, expected AG knee flexion torque k_ag·stretch (0 when free) */
    double stim, act;    /* stimulation (clamped) and activation of the virtual AP */
    double f_ap;         /* N, its force */
    double l_ce, v_ce;   /* m, m/s (lengthening +) */
} hw_pros_out;

/* Run state: caller storage, plain data (copying it forks the controller). */
typedef struct hw_pros_state {
    long k;                      /* samples since hw_pros_init */
    int ankle_state, ag_state;
    int on_ground;               /* debounced foot contact */
    long k_contact;              /* sample of the last contact event */
    /* virtual AP */
    double a, l_ce, v_ce, stim;
    /* delay line of F̂, l̂, v̂ (ring, newest at head) */
    double hist[HW_PROS_DELAY_MAX][3];
    int head, filled;
    /* dorsiflexor spring */
    int ad_on, ad_stretched;
    double ad_theta0;
    /* AG */
    int ag_armed, ag_stretched;
    double ag_theta0;
    double ag_peak;              /* rad, the knee's maximum since the detector armed */
    long k_hs;                   /* sample of the last heel strike */
    /* derived from the parameters at hw_pros_init */
    double e_act;                /* exp(−dt/tau) */
    double vmax;                 /* m/s, v_max·l_opt */
    double k_s, l_s0;            /* the series springs as one: N/m, m */
    double d_steps;              /* delay/dt */
} hw_pros_state;

/* The thesis's parameters (see the field comments). */
hw_pros_params hw_pros_default_params(void);

/* One entry of the parameter table: name (the field's), unit, accepted range [lo, hi] (lo_open:
 * lo itself refused), default and a line of meaning.  i = 0 .. hw_pros_param_count() − 1; NULL
 * beyond. */
typedef struct hw_pros_param_info {
    const char *name, *unit;
    double lo, hi;
    int lo_open;
    double def;
    const char *what;
} hw_pros_param_info;
int hw_pros_param_count(void);
const hw_pros_param_info *hw_pros_param_info_at(int i);
/* The field of p (or NULL) of table entry i. */
double *hw_pros_param_field(hw_pros_params *p, int i);

/* 0 if p is usable, else 1 + the table index of the first offending field: a non-finite value, one
 * outside its range, or a broken cross-condition (s_min <= s_max, s_min <= s0 <= s_max, reported on
 * s_max and s0; delay/dt <= HW_PROS_DELAY_MAX − 2, reported on delay; ag_on 0 or 1). */
int hw_pros_check(const hw_pros_params *p);

/* Start at sample 0 from the first measurements: the virtual AP at rest (static equilibrium at
 * activation s0), the delay line filled with its signals, the states from the contacts (both
 * down: A2, one: A1 with the spring engaged, none: A3; AG K1 in stance, K3 in swing).  Returns
 * hw_pros_check(p) (the state is unusable unless 0). */
int hw_pros_init(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in0);

/* One sample: advance the virtual AP to this sample (backward Euler at the measured ankle angle,
 * the activation exact under the previous stimulation), detect the events, update the states,
 * and compute the commands into *out.  p must be the parameters given to hw_pros_init. */
void hw_pros_step(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in, hw_pros_out *out);

/* n samples in a row: in[i] → out[i], bit-identical to n calls of hw_pros_step. */
void hw_pros_run(hw_pros_state *st, const hw_pros_params *p, const hw_pros_in *in, hw_pros_out *out,
                 int n);

/* The virtual AP's laws (for tests and tools): MTU length at an ankle angle, and the CE velocity
 * (m/s, lengthening +) at MTU length l_mtu, activation a and CE length l_ce. */
double hw_pros_mtu_length(const hw_pros_state *st, const hw_pros_params *p, double ankle);
double hw_pros_ce_velocity(const hw_pros_state *st, const hw_pros_params *p, double l_mtu, double a,
                           double l_ce, double *f_se);

#endif
