/* hillwalk — reading a walker model file (parameter files and derived constants: walker_params.c).
 *
 * Model file (YAML):
 *   name: gh2010
 *   include: [skeleton7.yaml, gh2010_muscles.yaml]   # relative to this file, followed to any
 *                                                     # depth (model/sections.h: cycles and the
 *                                                     # same section in two includes refused); a
 *                                                     # section missing here is taken from the
 *                                                     # first include that has it.  Includes hold
 *                                                     # bodies (with gravity, points, initial),
 *                                                     # muscles, contact, secs/ligaments/springs/
 *                                                     # achilles (with joint_limits); the other
 *                                                     # sections only the model file itself
 *   base: endo2012_walker.yaml                        # or: a variant of another model file, its
 *                                                     # documents edited by remove:, replace:,
 *                                                     # set:, add: (model/derive.c)
 *   bodies/points/initial/gravity  (core/body.h)      muscles (muscle/muscle.h)
 *   initial: {q: {...}, qd: {...}}     here, with the skeleton from an include: overrides the
 *                                      included initial coordinates one by one
 *   legs/state_machines/controllers (control/control.h)
 *   contact: (contact/contact.h schema, e.g. include gh2010_contact.yaml) — or the shortcut
 *   ground: {law: gh2010, y: 0}        GH2010 ground on every leg's heel and ball (defaults from the
 *                                      total mass; optional k_y, v_y, k_x, v_x, mu_stick, mu_slide,
 *                                      v_stick override; thigh_sheet: 1 adds GH2010's thigh
 *                                      pressure sheets, sheet_k, sheet_v_max, sheet_at: see
 *                                      read_thigh_sheet; terrain: uneven ground,
 *                                      contact/terrain.h)
 *   joint_limits: gh2010               GH2010 soft limits on every leg (or none; or the map form of
 *                                      muscle/sec.h, e.g. data/models/gh2010_limits.yaml)
 *   secs: / ligaments:                 series-elastic clutches and pull-only springs (muscle/sec.h;
 *                                      in this file or an include).  State-machine entry actions
 *                                      `{state: S, engage: NAME}` / `disengage: NAME` ($leg
 *                                      substituted per leg copy) engage a clutch at the current
 *                                      angles or release it (forced); an engaged clutch releases
 *                                      itself when its stretch returns to zero (root-found).
 *   prosthesis: {leg: r, ankle: ankle_r, knee: knee_r, clutch: AG_r, params: {...}}
 *                                      a powered prosthesis run by prosthesis/'s controller at its
 *                                      fixed rate (model/walker_prosthesis.c)
 * Every top-level key of the file and its includes must be a known section (model/sections.h).
 *   run: {duration: 20, fall_height: 0.7, output_dt: 0.001, ground_sink: 0.0,
 *         stance_foot_at_rest: 1}      (0: every joint rate 0, the whole body translating)
 *   integrator: {solver: klu|dense, rtol, atol, max_step, max_order, init_step (s, after each event),
 *                atol_q, atol_qd, atol_a, atol_lce, atol_energy (per-part atol; 0/absent = atol),
 *                atol_lce_lopt (each muscle's l_CE atol as a fraction of its l_opt; 0 = off),
 *                static_elim: 1|0 (klu only: static-pivot elimination with KLU as fallback, the
 *                default; 0 = KLU on the whole Newton matrix; see hw_sim_config),
 *                jac_every, setup_every (steps between Jacobians / Newton-matrix set-ups at most,
 *                0: CVODE's), jac_keep: 1|0 (keep the Jacobian across events; hw_sim_config),
 *                event_step (first step after an event, times the step before it), nl_coef,
 *                nl_iters, eta_cf, eta_fixed (CVODE's step and Newton settings; 0/absent =
 *                CVODE's default; hw_sim_config),
 *                jacobian: fd|analytic (klu only: fd, the default, every Jacobian column by
 *                coloured finite differences; analytic: the muscles' a and l_CE columns from their
 *                derivatives, model/walker_jac.c)}
 *   muscle_initial: {a: 0.01}          initial activation of every muscle (CE at equilibrium)
 *   push: {force, angle_deg, duration, t | event, leg, count, phase, delay}   an external push on
 *                                      the HAT (hw_push in model/walker.h, model/walker_push.c)
 * Every number of run:, integrator: and muscle_initial: is checked as a parameter file's is
 * (walker_params.c: ranges, messages "file:line: integrator.rtol: expected ...").  A parameter
 * file `set: {path: value}` names the model file's numbers by path (walker_params.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/anthro.h"
#include "model/sections.h"
#include "model/walker.h"
#include "model/walker_internal.h"

/* A section an include may hold (the loader reads it from the first file that has it); the others
 * (name, anthropometry, ground, run, integrator, muscle_initial, legs, state_machines, controllers)
 * are read from the model file itself, so in an include they are refused rather than ignored.
 * gravity, points and initial go with bodies, joint_limits with the secs of the same file. */
static int check_included_sections(const hw_doc *const *docs, int nd, char *err, size_t n)
{
    static const char *const ok[] = {"include", "bodies", "muscles", "contact", "secs", "ligaments",
                                     "springs", "achilles", NULL};
    for (int i = 1; i < nd; i++) {
        const hw_node *r = hw_doc_root(docs[i]);
        if (!r || hw_node_kind_of(r) != HW_NODE_MAP)
            return hw_node_errorf(r, err, n, HW_ERR_PARSE, "an included file's top level must be a "
                                  "mapping of sections");
        int has_bodies = hw_node_get(r, "bodies") != NULL;
        int has_secs = 0;
        for (int k = 4; k < 8; k++)
            has_secs |= hw_node_get(r, ok[k]) != NULL;
        for (int k = 0; k < hw_node_size(r); k++) {
            const char *key = hw_node_key_at(r, k);
            int fine = 0;
            for (int j = 0; ok[j] && !fine; j++)
                fine = strcmp(key, ok[j]) == 0;
            if (!fine && has_bodies)
                fine = strcmp(key, "gravity") == 0 || strcmp(key, "points") == 0 ||
                       strcmp(key, "initial") == 0;
            if (!fine && has_secs)
                fine = strcmp(key, "joint_limits") == 0;
            if (!fine)
                return hw_errorf(err, n, HW_ERR_PARSE,
                                 "%s:%d: section '%s' is read from the model file itself (%s), not "
                                 "from an include%s; expected it there",
                                 hw_node_key_file(r, k), hw_node_key_line(r, k), key,
                                 hw_doc_name(docs[0]),
                                 strcmp(key, "joint_limits") == 0 ? " without secs or ligaments" :
                                 strcmp(key, "gravity") == 0 || strcmp(key, "points") == 0 ||
                                 strcmp(key, "initial") == 0 ? " without bodies" : "");
        }
    }
    return 0;
}

static const hw_node *section(const hw_doc *const *docs, int nd, const char *key, const hw_doc **from)
{
    for (int i = 0; i < nd; i++) {
        const hw_node *s = hw_node_get(hw_doc_root(docs[i]), key);
        if (s) {
            if (from)
                *from = docs[i];
            return s;
        }
    }
    return NULL;
}

/* GH2010's thigh pressure sheet (ground shorthand `thigh_sheet: 1`): one frictionless contact point
 * per leg on the thigh at sheet_at (default 4/5) of its length from the knee, law sheet
 * (contact/contact.h; sheet_k default m_HAT g / 0.005, sheet_v_max default 0.5 m/s).  The points are
 * added to the skeleton as thigh_sheet_<leg>; they belong to no foot (not in GRF, COP or the leg
 * load).  Called after the feet's points, so the feet keep their contact indices. */
static int read_thigh_sheet(hw_walker_model *m, const hw_node *g, char *err, size_t n)
{
    int on = 0, st;
    hw_gh2010_ground sh = hw_pressure_sheet_default(m->skel.body[0].mass, m->skel.gravity);
    double at = 0.8;
    if ((st = hw_node_int_opt(g, "thigh_sheet", &on, err, n)) ||
        (st = hw_node_double_opt(g, "sheet_k", &sh.k_y, err, n)) ||
        (st = hw_node_double_opt(g, "sheet_v_max", &sh.v_y, err, n)) ||
        (st = hw_node_double_opt(g, "sheet_at", &at, err, n)))
        return st;
    if (on != 0 && on != 1)
        return hw_node_errorf(hw_node_get(g, "thigh_sheet"), err, n, HW_ERR_INVALID,
                              "ground.thigh_sheet: expected 0 or 1, got %d", on);
    if (!(sh.k_y > 0.0) || !(sh.v_y > 0.0) || !(at >= 0.0 && at <= 1.0))
        return hw_node_errorf(g, err, n, HW_ERR_INVALID,
                              "ground: expected sheet_k > 0 N/m, sheet_v_max > 0 m/s and sheet_at in "
                              "[0, 1] (fraction of the thigh from the knee), got %g, %g, %g",
                              sh.k_y, sh.v_y, at);
    if (!on)
        return 0;
    for (int l = 0; l < m->ctrl.nlegs; l++) {
        /* heel on the foot, whose parent is the shank, whose parent is the thigh */
        int foot = m->skel.point[m->ctrl.leg[l].heel].body;
        int shank = foot > 0 ? m->skel.body[foot].parent : -1;
        int thigh = shank > 0 ? m->skel.body[shank].parent : -1;
        if (thigh <= 0)
            return hw_node_errorf(hw_node_get(g, "thigh_sheet"), err, n, HW_ERR_INVALID,
                                  "ground.thigh_sheet: leg '%s' has no thigh (expected heel on a "
                                  "foot below a shank below a thigh)", m->ctrl.leg[l].name);
        const double *knee = m->skel.body[shank].joint; /* the knee in the thigh's frame */
        double r[2] = {(1.0 - at) * knee[0], (1.0 - at) * knee[1]};
        char name[HW_NAME_MAX];
        snprintf(name, sizeof name, "thigh_sheet_%s", m->ctrl.leg[l].name);
        int pi = hw_skeleton_add_point(&m->skel, name, thigh, r[0], r[1]);
        if (pi < 0 || hw_contact_add_point(&m->contact, name, pi, thigh, r, -1, HW_CONTACT_SHEET, &sh,
                                           NULL) < 0)
            return hw_errorf(err, n, HW_ERR_LIMIT, "ground.thigh_sheet: too many points");
    }
    return 0;
}

static int read_ground(hw_walker_model *m, const hw_node *g, char *err, size_t n)
{
    static const char *const keys[] = {"law",      "y",           "k_y",     "v_y",     "k_x",
                                       "v_x",      "mu_stick",    "mu_slide", "v_stick", "thigh_sheet",
                                       "sheet_k",  "sheet_v_max", "sheet_at", "terrain",  NULL};
    hw_contact_model_init(&m->contact);
    hw_gh2010_ground gh = hw_gh2010_ground_default(m->mass, m->skel.gravity);
    hw_hunt_crossley hc = hw_hunt_crossley_default(m->mass, m->skel.gravity);
    hw_contact_law law = HW_CONTACT_GH2010;
    int st;
    if (g) {
        if ((st = hw_node_expect(g, HW_NODE_MAP, "ground", err, n)) ||
            (st = hw_node_check_keys(g, keys, "ground", err, n)))
            return st;
        const char *lname = NULL;
        if ((st = hw_node_string_opt(g, "law", &lname, err, n)))
            return st;
        if (lname && hw_contact_law_parse(lname, &law) != 0)
            return hw_node_errorf(g, err, n, HW_ERR_INVALID,
                                  "ground law '%s' (expected gh2010 or hunt_crossley)", lname);
        if ((st = hw_node_double_opt(g, "y", &m->contact.ground_y, err, n)) ||
            (st = hw_node_double_opt(g, "k_y", &gh.k_y, err, n)) ||
            (st = hw_node_double_opt(g, "v_y", &gh.v_y, err, n)) ||
            (st = hw_node_double_opt(g, "k_x", &gh.k_x, err, n)) ||
            (st = hw_node_double_opt(g, "v_x", &gh.v_x, err, n)) ||
            (st = hw_node_double_opt(g, "mu_stick", &gh.mu_stick, err, n)) ||
            (st = hw_node_double_opt(g, "mu_slide", &gh.mu_slide, err, n)) ||
            (st = hw_node_double_opt(g, "v_stick", &gh.v_stick, err, n)))
            return st;
        if (hw_node_get(g, "terrain") &&
            (st = hw_terrain_from_node(&m->contact.terrain, hw_node_get(g, "terrain"), err, n)))
            return st;
    }
    for (int l = 0; l < m->ctrl.nlegs; l++) {
        int pts[2] = {m->ctrl.leg[l].heel, m->ctrl.leg[l].ball};
        char foot[HW_NAME_MAX + 8];
        snprintf(foot, sizeof foot, "foot_%s", m->ctrl.leg[l].name);
        int fi = hw_contact_foot(&m->contact, foot);
        for (int k = 0; k < 2; k++) {
            const hw_point_def *p = &m->skel.point[pts[k]];
            if (hw_contact_add_point(&m->contact, p->name, pts[k], p->body, p->r, fi, law, &gh, &hc) <
                0)
                return hw_errorf(err, n, HW_ERR_LIMIT, "too many contact points");
        }
    }
    return g ? read_thigh_sheet(m, g, err, n) : 0;
}

/* Clutches, ligaments and map-form joint limits (muscle/sec.h schema): read from the first document
 * that has `secs:`, `ligaments:`/`springs:` or `achilles:`, and map-form `joint_limits:` of the
 * model file itself.  An Achilles junction must carry a Hill muscle with a linear series element
 * (muscle_mode ce: the walker integrates its CE).  Entry actions of
 * the state machines must name a SEC (after $leg substitution) for every leg copy. */
static int read_secs(hw_walker_model *m, const hw_doc *const *docs, int nd, char *err, size_t n)
{
    static const char *const keys[] = {"secs", "ligaments", "springs", "achilles"};
    memset(&m->secs, 0, sizeof m->secs);
    const hw_doc *sd = NULL;
    for (int i = 0; i < nd && !sd; i++)
        for (int k = 0; k < 4 && !sd; k++)
            if (hw_node_get(hw_doc_root(docs[i]), keys[k]))
                sd = docs[i];
    const hw_node *root = hw_doc_root(docs[0]);
    const hw_node *jl = hw_node_get(root, "joint_limits");
    int jl_map = jl && hw_node_kind_of(jl) == HW_NODE_MAP;
    int st;
    if (sd) {
        const hw_node *sjl = hw_node_get(hw_doc_root(sd), "joint_limits");
        if (sjl && hw_node_kind_of(sjl) != HW_NODE_MAP)
            return hw_node_errorf(sjl, err, n, HW_ERR_PARSE,
                                  "joint_limits: the '%s' shortcut in a file with secs/ligaments; "
                                  "expected the map form there (defaults, list; as in "
                                  "data/models/gh2010_limits.yaml) or the secs in an include",
                                  hw_node_scalar(sjl) ? hw_node_scalar(sjl) : "?");
        if ((st = hw_secs_from_doc(&m->secs, sd, &m->skel, &m->mus, err, n)))
            return st;
    }
    if (jl_map && sd != docs[0]) {
        hw_sec_set *tmp = calloc(1, sizeof *tmp);
        if (!tmp)
            return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        st = hw_secs_from_doc(tmp, docs[0], &m->skel, &m->mus, err, n);
        for (int i = 0; st == 0 && i < tmp->ns; i++) {
            if (m->secs.ns >= HW_MAX_SPRINGS)
                st = hw_errorf(err, n, HW_ERR_LIMIT, "too many joint limits and ligaments");
            else
                m->secs.spring[m->secs.ns++] = tmp->spring[i];
        }
        free(tmp);
        if (st)
            return st;
    }
    for (int j = 0; j < m->secs.nj; j++) {
        const hw_junction_def *jd = &m->secs.junction[j];
        const hw_node *ach = sd ? hw_node_get(hw_doc_root(sd), "achilles") : NULL;
        if (jd->muscle_kind != HW_JUNCTION_MUSCLE_CE || jd->muscle < 0 ||
            m->mus.m[jd->muscle].p.se_kind != HW_SE_LINEAR)
            return hw_node_errorf(ach, err, n, HW_ERR_INVALID,
                                  "achilles '%s': the walker needs a muscle with a linear series "
                                  "element in muscle_mode ce (the AP branch is integrated: its CE "
                                  "length is a state)",
                                  jd->name);
        /* the junction's AP branch is the muscle's series element: one law, one set of numbers
         * (each run copies them from the muscle, so that a parameter change reaches both) */
        const hw_hill_params *p = &m->mus.m[jd->muscle].p;
        if (jd->k_se != p->k_se || jd->l_slack != p->l_slack)
            return hw_node_errorf(ach, err, n, HW_ERR_INVALID,
                                  "achilles '%s': k_se %g N/m, l_slack %g m differ from muscle "
                                  "'%s' (%g N/m, %g m); expected them set on the muscle only",
                                  jd->name, jd->k_se, jd->l_slack, m->mus.m[jd->muscle].name,
                                  p->k_se, p->l_slack);
    }
    /* entry actions name clutches */
    const hw_ctrl *c = &m->ctrl;
    for (int mi = 0; mi < c->nmachines; mi++) {
        const hw_ctrl_machine *M = &c->machine[mi];
        for (int si = 0; si < M->nstates; si++)
            for (int a = 0; a < M->nact[si]; a++)
                for (int l = 0; l < (M->per_leg ? c->nlegs : 1); l++) {
                    char nm[HW_NAME_MAX];
                    if (M->act[si][a].leg1 && M->act[si][a].leg1 != l + 1)
                        continue;
                    if (hw_walker_action_sec(m, &M->act[si][a], l, nm, sizeof nm) < 0)
                        return hw_errorf(err, n, HW_ERR_NOTFOUND,
                                         "%s: state machine '%s', state '%s': entry action %s "
                                         "'%s' names no clutch (expected a name from 'secs:'%s)",
                                         hw_doc_name(docs[0]), M->name, M->state[si],
                                         M->act[si][a].engage ? "engage" : "disengage", nm,
                                         m->secs.n ? "" : ", which is empty");
                }
    }
    return 0;
}

int hw_walker_action_sec(const hw_walker_model *m, const hw_ctrl_action *a, int leg, char *name,
                         size_t n)
{
    char buf[HW_NAME_MAX];
    const char *src = a->name, *p = strstr(src, "$leg");
    if (p && leg >= 0 && leg < m->ctrl.nlegs)
        snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - src), src, m->ctrl.leg[leg].name, p + 4);
    else
        snprintf(buf, sizeof buf, "%s", src);
    if (name && n)
        snprintf(name, n, "%s", buf);
    return hw_sec_index(&m->secs, buf);
}

static int read_limits(hw_walker_model *m, const hw_node *jl, char *err, size_t n)
{
    if (jl && hw_node_kind_of(jl) == HW_NODE_MAP)
        return 0; /* map form: read with the SEC sections (read_secs) */
    const char *kind = jl ? hw_node_scalar(jl) : "gh2010";
    if (!kind)
        return hw_node_errorf(jl, err, n, HW_ERR_PARSE, "joint_limits: expected gh2010 or none");
    if (strcmp(kind, "none") == 0)
        return 0;
    if (strcmp(kind, "gh2010") != 0)
        return hw_node_errorf(jl, err, n, HW_ERR_INVALID,
                              "joint_limits '%s' (expected gh2010 or none)", kind);
    for (int l = 0; l < m->ctrl.nlegs; l++) {
        const char *ln = m->ctrl.leg[l].name;
        char nm[HW_NAME_MAX + 8];
        int b[3];
        static const char *const jn[3] = {"ankle_", "knee_", "hip_"};
        for (int j = 0; j < 3; j++) {
            snprintf(nm, sizeof nm, "%s%s", jn[j], ln);
            int qi = hw_skeleton_q_index(&m->skel, nm);
            if (qi < 3)
                return hw_errorf(err, n, HW_ERR_NOTFOUND,
                                 "joint_limits: leg '%s' has no joint '%s'", ln, nm);
            b[j] = qi - 2;
        }
        if (m->secs.ns + 4 > HW_MAX_SPRINGS)
            return hw_errorf(err, n, HW_ERR_LIMIT, "too many joint limits");
        char suffix[HW_NAME_MAX];
        snprintf(suffix, sizeof suffix, "_%s", ln);
        m->secs.ns += hw_spring_gh2010_limits(&m->secs.spring[m->secs.ns], b[0], b[1], b[2], suffix);
    }
    return 0;
}

/* `anthropometry: {scaling: dempster, mass: kg, leg_length: m, similarity: mass | froude}` (how
 * another participant scales the rest: hw_walker_model_load_as): the 7-segment body scaled from
 * Winter/Dempster fractions (hw_anthro_skeleton_scaled, the Chapter 2 clamped model's scaling)
 * instead of `bodies:`; `hillwalk --participant N` sets mass and leg length from Table A.1. */
static int read_anthropometry(hw_walker_model *m, const hw_node *a, int have_bodies,
                              double as_mass, double as_leg, char *err, size_t n)
{
    static const char *const keys[] = {"scaling", "mass", "leg_length", "similarity", NULL};
    const char *sc = NULL, *sim = NULL;
    double mass = 0.0, leg = 0.0;
    int st;
    if ((st = hw_node_expect(a, HW_NODE_MAP, "anthropometry", err, n)) ||
        (st = hw_node_check_keys(a, keys, "anthropometry", err, n)) ||
        (st = hw_node_string(a, "scaling", &sc, err, n)) ||
        (st = hw_node_double(a, "mass", &mass, err, n)) ||
        (st = hw_node_double(a, "leg_length", &leg, err, n)) ||
        (st = hw_node_string_opt(a, "similarity", &sim, err, n)))
        return st;
    if (sim && strcmp(sim, "mass") != 0 && strcmp(sim, "froude") != 0)
        return hw_node_errorf(hw_node_get(a, "similarity"), err, n, HW_ERR_INVALID,
                              "anthropometry.similarity: '%s' (expected mass or froude)", sim);
    m->similarity = sim && strcmp(sim, "froude") == 0;
    if (have_bodies)
        return hw_node_errorf(a, err, n, HW_ERR_PARSE,
                              "anthropometry: a scaled body and 'bodies:' both given; expected one");
    if (strcmp(sc, "dempster") != 0)
        return hw_node_errorf(a, err, n, HW_ERR_INVALID,
                              "anthropometry: scaling '%s' (expected dempster)", sc);
    if (!(mass >= 20.0 && mass <= 300.0) || !(leg >= 0.4 && leg <= 1.5))
        return hw_node_errorf(a, err, n, HW_ERR_INVALID,
                              "anthropometry: mass %g kg, leg length %g m (expected 20..300 kg, "
                              "0.4..1.5 m)",
                              mass, leg);
    if (as_mass > 0.0) { /* another participant: the ratios scale the rest of the file */
        m->scale_mass = as_mass / mass;
        m->scale_length = as_leg / leg;
        mass = as_mass;
        leg = as_leg;
    }
    m->anthro_mass = mass;
    m->anthro_leg = leg;
    char msg[256];
    if ((st = hw_anthro_skeleton_scaled(&m->skel, mass, leg, msg, sizeof msg)))
        return hw_node_errorf(a, err, n, st, "%s", msg);
    return 0;
}

/* `initial:` in the model file itself (when the skeleton comes from an include): every coordinate
 * given there overrides the included value; keys as in the skeleton's `initial` (x, y, theta, joint
 * names; suffix _deg for degrees). */
static int read_initial_override(hw_walker_model *m, const hw_node *in, char *err, size_t n)
{
    static const char *const keys[] = {"q", "qd", NULL};
    int st;
    if ((st = hw_node_expect(in, HW_NODE_MAP, "initial", err, n)) ||
        (st = hw_node_check_keys(in, keys, "initial", err, n)))
        return st;
    for (int part = 0; part < 2; part++) {
        const hw_node *map = hw_node_get(in, part ? "qd" : "q");
        if (!map)
            continue;
        if ((st = hw_node_expect(map, HW_NODE_MAP, part ? "initial.qd" : "initial.q", err, n)))
            return st;
        for (int i = 0; i < hw_node_size(map); i++) {
            int deg, qi = hw_skeleton_coord_index(&m->skel, hw_node_key_at(map, i), NULL, &deg);
            if (qi < 0 || (deg && qi < 2))
                return hw_node_errorf(hw_node_at(map, i), err, n, HW_ERR_NOTFOUND,
                                      "initial: unknown coordinate '%s' (expected x, y, theta or a "
                                      "joint name; _deg only for angles)",
                                      hw_node_key_at(map, i));
            double v;
            if ((st = hw_node_as_double(hw_node_at(map, i), &v, err, n)))
                return st;
            (part ? m->skel.qd0 : m->skel.q0)[qi] = deg ? v * HW_DEG : v;
        }
    }
    return 0;
}

/* Every number of a `run:`, `integrator:` or `muscle_initial:` map through the checks the
 * parameter files share (hw_walker_section_value): "file:line: integrator.rtol: expected ...". */
static int read_numbers(hw_walker_model *m, const hw_node *map, const char *sec,
                        const char *const *keys, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(map, HW_NODE_MAP, sec, err, n)) ||
        (st = hw_node_check_keys(map, keys, sec, err, n)))
        return st;
    for (int i = 0; i < hw_node_size(map); i++) {
        const char *key = hw_node_key_at(map, i);
        const hw_node *val = hw_node_at(map, i);
        if (strcmp(sec, "integrator") == 0 && strcmp(key, "solver") == 0) {
            const char *solver = hw_node_scalar(val);
            if (solver && strcmp(solver, "klu") == 0)
                m->cfg.solver = HW_SOLVER_KLU;
            else if (solver && strcmp(solver, "dense") == 0)
                m->cfg.solver = HW_SOLVER_DENSE;
            else
                return hw_node_errorf(val, err, n, HW_ERR_INVALID,
                                      "integrator.solver: expected klu or dense, got '%s'",
                                      solver ? solver : "?");
            continue;
        }
        if (strcmp(sec, "integrator") == 0 && strcmp(key, "jacobian") == 0) {
            const char *jac = hw_node_scalar(val);
            if (jac && strcmp(jac, "fd") == 0)
                m->jacobian = HW_WALKER_JAC_FD;
            else if (jac && strcmp(jac, "analytic") == 0)
                m->jacobian = HW_WALKER_JAC_ANALYTIC;
            else
                return hw_node_errorf(val, err, n, HW_ERR_INVALID,
                                      "integrator.jacobian: expected fd or analytic, got '%s'",
                                      jac ? jac : "?");
            continue;
        }
        double v;
        char msg[256];
        if ((st = hw_node_as_double(val, &v, err, n)))
            return st;
        if ((st = hw_walker_section_value(m, sec, key, v, msg, sizeof msg)))
            return hw_node_errorf(val, err, n, st, "%s", msg);
    }
    return 0;
}

static int read_run(hw_walker_model *m, const hw_node *root, char *err, size_t n)
{
    static const char *const rkeys[] = {"duration", "fall_height", "output_dt", "ground_sink",
                                        "stance_foot_at_rest", NULL};
    static const char *const ikeys[] = {"solver", "rtol", "atol", "max_step", "max_order",
                                        "max_steps", "init_step", "atol_q", "atol_qd", "atol_a",
                                        "atol_lce", "atol_energy", "atol_lce_lopt", "static_elim",
                                        "jacobian", "jac_every", "setup_every", "jac_keep", "event_step",
                                        "nl_coef", "nl_iters", "eta_cf", "eta_fixed", NULL};
    static const char *const mkeys[] = {"a", NULL};
    const hw_node *r = hw_node_get(root, "run"), *ig = hw_node_get(root, "integrator"),
                  *mi = hw_node_get(root, "muscle_initial");
    int st;
    if ((r && (st = read_numbers(m, r, "run", rkeys, err, n))) ||
        (ig && (st = read_numbers(m, ig, "integrator", ikeys, err, n))) ||
        (mi && (st = read_numbers(m, mi, "muscle_initial", mkeys, err, n))))
        return st;
    return 0;
}

int hw_walker_model_load(hw_walker_model *m, const char *path, const char *params_path, char *err,
                         size_t n)
{
    return hw_walker_model_load_as(m, path, params_path, 0.0, 0.0, err, n);
}

static int load_as(hw_walker_model *m, const char *path, const char *params_path, double as_mass,
                   double as_leg, int params_at_base, char *err, size_t n);

int hw_walker_model_load_as(hw_walker_model *m, const char *path, const char *params_path,
                            double as_mass, double as_leg, char *err, size_t n)
{
    return load_as(m, path, params_path, as_mass, as_leg, 0, err, n);
}

int hw_walker_model_load_as_base_params(hw_walker_model *m, const char *path,
                                        const char *params_path, double as_mass, double as_leg,
                                        char *err, size_t n)
{
    return load_as(m, path, params_path, as_mass, as_leg, 1, err, n);
}

static int load_as(hw_walker_model *m, const char *path, const char *params_path, double as_mass,
                   double as_leg, int params_at_base, char *err, size_t n)
{
    memset(m, 0, sizeof *m);
    m->scale_length = m->scale_mass = 1.0;
    const int as = as_mass != 0.0 || as_leg != 0.0;
    if (as && !(as_mass >= 20.0 && as_mass <= 300.0 && as_leg >= 0.4 && as_leg <= 1.5))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "%s: participant of mass %g kg and leg length %g m: expected 20..300 kg "
                         "and 0.4..1.5 m", path, as_mass, as_leg);
    m->duration = 20.0;
    m->fall_height = 0.7;
    m->output_dt = 0.001;
    m->stance_foot_at_rest = 1;
    m->cfg = hw_sim_default_config();
    static const hw_model_docs zero;
    hw_model_docs set = zero;
    const hw_doc *docs[HW_MODEL_MAX_DOCS] = {NULL};
    int st = hw_model_docs_load(&set, path, err, n);
    if (st)
        return st;
    const int nd = set.n;
    for (int i = 0; i < nd; i++)
        docs[i] = set.doc[i];
    const hw_node *root = hw_doc_root(docs[0]);
    if ((st = hw_node_expect(root, HW_NODE_MAP, "the model file's top level", err, n)) ||
        (st = check_included_sections(docs, nd, err, n)))
        goto done;
    const char *name = NULL;
    if ((st = hw_node_string_opt(root, "name", &name, err, n)))
        goto done;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "walker");
    const hw_doc *from = NULL;
    const hw_node *anthro = hw_node_get(root, "anthropometry");
    if (as && !anthro) {
        st = hw_node_errorf(root, err, n, HW_ERR_INVALID,
                            "a participant (--participant) scales a model with an 'anthropometry:' "
                            "section (mass, leg_length); this model gives 'bodies:' instead");
        goto done;
    }
    if (anthro) {
        if ((st = read_anthropometry(m, anthro, section(docs, nd, "bodies", NULL) != NULL,
                                     as ? as_mass : 0.0, as_leg, err, n)))
            goto done;
        from = NULL; /* the scaled body: the model file's `initial:` overrides its posture */
    } else if (!section(docs, nd, "bodies", &from)) {
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE,
                            "no 'bodies' section in the model file or its includes (or "
                            "'anthropometry' for a scaled body)");
        goto done;
    } else if ((st = hw_skeleton_from_doc(&m->skel, from, err, n))) {
        goto done;
    }
    if (from != docs[0] && hw_node_get(root, "initial") &&
        (st = read_initial_override(m, hw_node_get(root, "initial"), err, n)))
        goto done;
    m->hip_point = hw_skeleton_point_index(&m->skel, "hip_l");
    m->mass = 0.0;
    for (int i = 0; i < m->skel.nb; i++)
        m->mass += m->skel.body[i].mass;
    if (section(docs, nd, "muscles", &from) &&
        (st = hw_muscles_from_doc(&m->mus, from, &m->skel, err, n)))
        goto done;
    const char *names[HW_MAX_MUSCLES];
    for (int i = 0; i < m->mus.n; i++)
        names[i] = m->mus.m[i].name;
    if ((st = hw_ctrl_from_doc(&m->ctrl, docs[0], &m->skel, m->mus.n, names, err, n)))
        goto done;
    if (section(docs, nd, "contact", &from)) {
        if (hw_node_get(root, "ground")) {
            st = hw_node_errorf(hw_node_get(root, "ground"), err, n, HW_ERR_PARSE,
                                "both 'ground' and 'contact' given; expected one of them");
            goto done;
        }
        if ((st = hw_contact_from_doc(&m->contact, from, &m->skel, err, n)))
            goto done;
    } else if ((st = read_ground(m, hw_node_get(root, "ground"), err, n))) {
        goto done;
    }
    if ((st = read_secs(m, docs, nd, err, n)))
        goto done;
    if ((st = read_limits(m, hw_node_get(root, "joint_limits"), err, n)))
        goto done;
    hw_push_init(&m->push);
    if (hw_node_get(root, "push") &&
        (st = hw_push_from_node(&m->push, hw_node_get(root, "push"), &m->ctrl, err, n)))
        goto done;
    if ((st = hw_walker_prosthesis_read(m, hw_node_get(root, "prosthesis"), err, n)))
        goto done;
    m->initial_y = m->skel.q0[1];
    if ((st = read_run(m, root, err, n)))
        goto done;
    if (as && params_at_base && params_path) { /* the values of the model's own body, then scaled */
        if ((st = hw_walker_model_finalize(m, err, n)) ||
            (st = hw_walker_apply_params(m, params_path, err, n)))
            goto done;
        params_path = NULL;
    }
    if (as)
        hw_walker_model_scale(m, m->scale_length, m->scale_mass);
    if ((st = hw_walker_model_finalize(m, err, n)))
        goto done;
    if (params_path && (st = hw_walker_apply_params(m, params_path, err, n)))
        goto done;
done:
    hw_model_docs_free(&set);
    return st;
}
