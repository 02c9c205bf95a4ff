/* hillwalk — penalty ground contact for foot points (ARCHITECTURE.md).
 *
 * Ground: the line y = ground_y + h(x) (world frame: x forward, y up), h the terrain profile
 * (contact/terrain.h; 0 for level ground).  Each contact point is a named skeleton point (heel and
 * ball of each foot) with its own law:
 *
 * GH2010 (Geyer & Herr 2010; ../shared/data/gh2010/README.md)
 *   vertical    F_y = k_y·d·max(0, 1 − ẏ/v_y),  d = max(0, ground_y − y)            (F_y ≥ 0)
 *   horizontal  stick: F_x = −k_x·Δx·max(0, 1 + sgn(Δx)·ẋ/v_x),  Δx = x − anchor
 *               (the same relaxation form: grows while the spring is being stretched, fades while
 *               it relaxes; never pulls the point away from the anchor)
 *               slip:  F_x = −μ_slide·F_y·dir (dir = ±1, the slip direction, fixed per slip phase)
 *   defaults    k_y = m·g/0.01, v_y = 0.03 m/s, k_x = m·g/0.1, v_x = 0.03 m/s, μ_stick 0.9,
 *               μ_slide 0.8, v_stick 0.01 m/s (m = total body mass).
 *   No cap beyond F_y ≥ 0: the force is linear in d and in ẏ, so any finite (y, ẏ) gives a finite
 *   force (deep or fast penetration is stiff but never inf/NaN; non-finite inputs are reported).
 *   Discrete state per point: AIR, STICK (anchor x), SLIP (dir).  Three root functions per point:
 *     g0 = min(ground_y − y, τ_g·(v_y − ẏ))   contact measure, τ_g = 1 s (only its sign matters):
 *          > 0 ⇔ the vertical force can be positive.  Rising in AIR: touch-down; falling in
 *          contact: lift-off (the point left the ground, or relaxes faster than v_y so F_y = 0).
 *     g1 = STICK: |F_x| − μ_stick·F_y − ε_F   rising: stick → slip (dir = sgn(Δx))
 *          SLIP:  dir·ẋ − v_stick            falling: slip → stick (new anchor = x)
 *     g2 = SLIP:  dir·ẋ + ε_v                falling: the slip reversed before reaching v_stick → stick
 *     (constant 1 where a root is not used by the mode).  ε_F = 1e-6 N and ε_v = 1e-6 m/s keep the
 *     roots sign-definite right after the event that starts the mode (CVODE ignores a root function
 *     that starts at exactly zero).  Touch-down enters SLIP (dir = sgn ẋ) if |ẋ| ≥ v_stick, else
 *     STICK with anchor = x.
 *
 * Pressure sheet (GH2010's thigh pressure sheet, NMS_Model_MechInit.m §1.5): the GH2010 vertical law
 * alone, frictionless: F_y = k·d·max(0, 1 − ẏ/v_max), F_x = 0; defaults k = m_HAT·g/0.005 (the HAT's
 * weight compresses it 5 mm), v_max = 0.5 m/s (m_HAT = the floating base's mass).  Parameters in the
 * point's hw_gh2010_ground (k_y = k, v_y = v_max; the horizontal fields unused).  Root g0 as GH2010's;
 * modes AIR and STICK (= in contact, no anchor force); no friction roots.
 *
 * Hunt–Crossley (alternative, smooth; no mode switching except the AIR/CONTACT flag for reporting)
 *   F_y = max(0, k·dⁿ·(1 + 1.5·c·ḋ)),  ḋ = −ẏ
 *   F_x = −μ(ẋ)·F_y,  μ(v) = [μ_d + (μ_s − μ_d)·exp(−(v/v_s)²)]·tanh(v/v_t)   (Stribeck-like)
 *   defaults k = m·g/0.01ⁿ (n = 1.5), c = 1 s/m, μ_s 0.9, μ_d 0.8, v_t = 0.01 m/s, v_s = 0.05 m/s.
 *
 * On uneven ground every law acts in the surface's local frame at the point's x: unit tangent
 * t = (c, s) = (1, h')/√(1 + h'²), outward normal n = (−s, c).  The laws above read "vertical" as
 * along n and "horizontal" as along t: the penetration is d = (ground_y + h(x) − y)·c (the distance
 * to the tangent line, exact on a plane), the normal and tangential speeds are v·n and v·t, a
 * stiction anchor is a point of the surface (x_a, ground_y + h(x_a)) and the spring's stretch is
 * (p − anchor)·t, and the force is F_t·t + F_n·n.  Chosen over "vertical with the profile's height"
 * because under that law an incline never loads friction: the vertical force alone carries the
 * weight, so a block would rest on an icy slope, and a step's rounded edge would push a toe up,
 * never back.  On level ground (h' = 0: c = 1, s = 0) the local frame is
 * the world frame and every expression reduces exactly to the level law (no rounding: the flat case
 * skips the rotation), so the GH2010 walk is unchanged bit for bit.
 *
 * Reported: per-point force (ground on body: forward +, up +), per-foot GRF and centre of pressure
 * COP = Σ x_i F_y,i / Σ F_y,i (if Σ F_y < HW_CONTACT_COP_MIN the COP is the mean x of the foot's
 * points and `loaded` is 0).
 *
 * The model (hw_contact_model) is constant after loading; hw_contact_state is the caller-owned
 * discrete state; every evaluation is pure and allocation-free. */
#ifndef HW_CONTACT_H
#define HW_CONTACT_H

#include <stddef.h>

#include "core/body.h"
#include "core/doc.h"
#include "core/hw.h"
#include "contact/terrain.h"

#define HW_CONTACT_MAX 8
#define HW_CONTACT_MAX_FEET 4
#define HW_CONTACT_ROOTS_PER_POINT 3
#define HW_CONTACT_COP_MIN 1e-6 /* N */
#define HW_CONTACT_EPS_F 1e-6   /* N */
#define HW_CONTACT_EPS_V 1e-6   /* m/s */

typedef enum hw_contact_law {
    HW_CONTACT_GH2010 = 0,
    HW_CONTACT_HUNT_CROSSLEY = 1,
    HW_CONTACT_SHEET = 2           /* GH2010's vertical law only, frictionless (pressure sheet) */
} hw_contact_law;

typedef enum hw_contact_mode {
    HW_CONTACT_AIR = 0,
    HW_CONTACT_STICK = 1,          /* GH2010 stiction spring (anchor) — also "in contact" for HC */
    HW_CONTACT_SLIP = 2
} hw_contact_mode;

typedef struct hw_gh2010_ground {
    double k_y;                    /* N/m, > 0 */
    double v_y;                    /* vertical relaxation speed, m/s, > 0 */
    double k_x;                    /* stiction stiffness, N/m, > 0 */
    double v_x;                    /* horizontal relaxation speed, m/s, > 0 */
    double mu_stick;               /* > 0 */
    double mu_slide;               /* > 0, ≤ mu_stick */
    double v_stick;                /* slip → stick speed, m/s, > 0 */
} hw_gh2010_ground;

typedef struct hw_hunt_crossley {
    double k;                      /* N/mⁿ, > 0 */
    double n;                      /* exponent (1.5 Hertz), ≥ 1 */
    double c;                      /* dissipation, s/m, ≥ 0 */
    double mu_s, mu_d;             /* static (Stribeck peak) and dynamic friction, > 0 */
    double v_t;                    /* tanh transition speed, m/s, > 0 */
    double v_s;                    /* Stribeck speed, m/s, > 0 */
} hw_hunt_crossley;

typedef struct hw_contact_point {
    char name[HW_NAME_MAX];        /* the skeleton point's name */
    int point;                     /* skeleton point index (−1 for free-standing use) */
    int body;                      /* its body */
    double r[2];                   /* its position in the body frame, m */
    int foot;                      /* index into hw_contact_model.foot_name */
    hw_contact_law law;
    hw_gh2010_ground gh;           /* used if law == GH2010 */
    hw_hunt_crossley hc;           /* used if law == HUNT_CROSSLEY */
} hw_contact_point;

typedef struct hw_contact_model {
    int n;                         /* points */
    hw_contact_point pt[HW_CONTACT_MAX];
    int nfoot;
    char foot_name[HW_CONTACT_MAX_FEET][HW_NAME_MAX];
    double ground_y;               /* ground height, m */
    hw_terrain terrain;            /* profile on top of ground_y (level by default) */
} hw_contact_model;

/* The ground under a point: height y of the surface (m) and the unit tangent (c, s) there. */
typedef struct hw_ground_at {
    double h;
    double c, s;
} hw_ground_at;

typedef struct hw_contact_point_state {
    hw_contact_mode mode;
    double anchor;                 /* STICK: anchor x, m */
    double anchor_y;               /* STICK: surface height at the anchor, m */
    int dir;                       /* SLIP: slip direction ±1 */
    long n_touch, n_lift, n_slip, n_stick; /* transition counters */
} hw_contact_point_state;

typedef struct hw_contact_state {
    hw_contact_point_state pt[HW_CONTACT_MAX];
} hw_contact_state;

/* Per-point force and per-foot totals. */
typedef struct hw_contact_out {
    double f[HW_CONTACT_MAX][2];   /* ground force on the point, N (x forward, y up) */
    double pos[HW_CONTACT_MAX][2]; /* point positions used, m */
    double power[HW_CONTACT_MAX];  /* f·v, W (≤ 0 while the ground absorbs energy) */
    double foot_f[HW_CONTACT_MAX_FEET][2]; /* per-foot GRF, N */
    double foot_cop[HW_CONTACT_MAX_FEET];  /* per-foot centre of pressure x, m */
    int foot_loaded[HW_CONTACT_MAX_FEET];  /* 1 if Σ F_y ≥ HW_CONTACT_COP_MIN */
    double total_f[2];             /* all points, N */
    double total_cop;              /* all points, m */
    double energy;                 /* elastic energy estimate ½k_y d² + ½k_x Δx² (GH2010), J */
} hw_contact_out;

/* ---- parameters ----------------------------------------------------------------------------- */
/* GH2010 defaults for a body of total mass m (kg) and gravity g (m/s²). */
hw_gh2010_ground hw_gh2010_ground_default(double mass, double g);
/* Pressure-sheet defaults (in a hw_gh2010_ground, k_y and v_y used): k_y = m_hat·g/0.005,
 * v_y = 0.5 m/s; the horizontal fields are GH2010's for mass m_hat (unused by the law). */
hw_gh2010_ground hw_pressure_sheet_default(double m_hat, double g);
/* Hunt–Crossley defaults (own choice, not fitted): n 1.5, k = m g / 0.01^1.5 (1 cm static
 * penetration), c 1 s/m, μ_s 0.9, μ_d 0.8, v_t 0.01 m/s, v_s 0.05 m/s. */
hw_hunt_crossley hw_hunt_crossley_default(double mass, double g);
/* Empty model, ground at y = 0. */
void hw_contact_model_init(hw_contact_model *m);
/* Add a point (free-standing use: point = −1, body/r are still used by the kinematic helpers).
 * Returns its index or HW_ERR_LIMIT. foot < 0 creates no foot entry. */
int hw_contact_add_point(hw_contact_model *m, const char *name, int point, int body, const double r[2],
                         int foot, hw_contact_law law, const hw_gh2010_ground *gh,
                         const hw_hunt_crossley *hc);
/* Foot index by name, adding it if new; HW_ERR_LIMIT if full. */
int hw_contact_foot(hw_contact_model *m, const char *name);

/* The ground under x: ground_y + h(x) and the local tangent. */
hw_ground_at hw_contact_ground_at(const hw_contact_model *m, double x);
/* Height of pos above the ground surface measured vertically, y − ground_y − h(x), m. */
double hw_contact_height_above(const hw_contact_model *m, const double pos[2]);

/* ---- one point (pure law; world position pos and velocity vel of the point, m and m/s) -------- */
/* The functions with ground_y act on level ground y = ground_y; their _on forms on the ground g
 * under the point (hw_contact_ground_at of the point's x). */
/* Force of the ground on the point (N) for the point's discrete state.  Returns 0, or 1
 * (recoverable) if an input is non-finite (f = 0). */
int hw_contact_point_force(const hw_contact_point *p, const hw_contact_point_state *st, double ground_y,
                           const double pos[2], const double vel[2], double f[2]);
/* Vertical (normal) force of the law at (pos, vel), N ≥ 0, independent of the discrete state (the
 * value the point carries whenever it is in contact): for load sensors and reporting. */
double hw_contact_point_normal_force(const hw_contact_point *p, double ground_y, const double pos[2],
                                     const double vel[2]);
/* The point's three root values (see the header note). */
void hw_contact_point_roots(const hw_contact_point *p, const hw_contact_point_state *st,
                            double ground_y, const double pos[2], const double vel[2], double g[3]);
/* Handler: apply the transitions of the roots that fired (fired[3]: +1 rising, −1 falling, 0) for
 * the point's current mode; returns 1 if the mode changed.  Transitions in the "wrong" direction
 * for the mode are ignored. */
int hw_contact_point_handle(const hw_contact_point *p, hw_contact_point_state *st, double ground_y,
                            const double pos[2], const double vel[2], const int fired[3]);
/* Discrete state consistent with (pos, vel) for starting a run: AIR if g0 ≤ 0, else SLIP/STICK by
 * the touch-down rule (anchor = pos[0]). */
void hw_contact_point_state_init(const hw_contact_point *p, hw_contact_point_state *st,
                                 double ground_y, const double pos[2], const double vel[2]);

int hw_contact_point_force_on(const hw_contact_point *p, const hw_contact_point_state *st,
                              const hw_ground_at *g, const double pos[2], const double vel[2],
                              double f[2]);
double hw_contact_point_normal_force_on(const hw_contact_point *p, const hw_ground_at *g,
                                        const double pos[2], const double vel[2]);
void hw_contact_point_roots_on(const hw_contact_point *p, const hw_contact_point_state *st,
                               const hw_ground_at *g, const double pos[2], const double vel[2],
                               double out[3]);
int hw_contact_point_handle_on(const hw_contact_point *p, hw_contact_point_state *st,
                               const hw_ground_at *g, const double pos[2], const double vel[2],
                               const int fired[3]);
void hw_contact_point_state_init_on(const hw_contact_point *p, hw_contact_point_state *st,
                                    const hw_ground_at *g, const double pos[2], const double vel[2]);

/* ---- all points on a skeleton --------------------------------------------------------------- */
int hw_contact_num_roots(const hw_contact_model *m);   /* 3·n */
/* Initial discrete state from the kinematics k (hw_kin_update done by the caller). */
void hw_contact_state_init(const hw_contact_model *m, hw_contact_state *st, const hw_skeleton *s,
                           const hw_kin *k);
/* Forces of every point, per-foot GRF and COP into out (may be NULL), and Q += Σ Jᵀ f (Q may be
 * NULL).  Returns 0 or 1 (recoverable, non-finite input). */
int hw_contact_eval(const hw_contact_model *m, const hw_contact_state *st, const hw_skeleton *s,
                    const hw_kin *k, hw_contact_out *out, double *Q);
/* Root values g[3·n] (point i uses g[3i .. 3i+2]). */
void hw_contact_roots(const hw_contact_model *m, const hw_contact_state *st, const hw_skeleton *s,
                      const hw_kin *k, double *g);
/* Event handler: fired[3·n] from the driver; returns the number of points whose mode changed. */
int hw_contact_handle(const hw_contact_model *m, hw_contact_state *st, const hw_skeleton *s,
                      const hw_kin *k, const int *fired);
/* Per-foot totals and COP from per-point forces already in out->f and out->pos. */
void hw_contact_totals(const hw_contact_model *m, hw_contact_out *out);

/* "gh2010" / "hunt_crossley" / "sheet" ↔ law. */
int hw_contact_law_parse(const char *name, hw_contact_law *law);
const char *hw_contact_law_name(hw_contact_law law);
const char *hw_contact_mode_name(hw_contact_mode mode);

/* ---- model file ----------------------------------------------------------------------------- */
/* Read the `contact:` section (schema in contact/contact_load.c, `terrain:` in contact/terrain.h;
 * points are skeleton point names;
 * `law:` per model and per point; parameter maps `gh2010:` / `hunt_crossley:` per model and per
 * point override the defaults computed from the skeleton's total mass).  Absent section: n = 0.
 * Errors "file:line: ..." in err, negative status. */
int hw_contact_from_doc(hw_contact_model *m, const hw_doc *doc, const hw_skeleton *s, char *err,
                        size_t n);
/* Same, from the `contact:` node itself (a map). */
int hw_contact_from_node(hw_contact_model *m, const hw_node *node, const hw_skeleton *s, char *err,
                         size_t n);

#endif
