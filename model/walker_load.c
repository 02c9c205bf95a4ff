/* hillwalk — reading a walker model file and parameter files.
 *
 * Model file (YAML):
 *   name: gh2010
 *   include: [skeleton7.yaml, gh2010_muscles.yaml]   # relative to this file; a section missing
 *                                                     # here is taken from the first include
 *                                                     # that has it
 *   bodies/points/initial/gravity  (core/body.h)      muscles (muscle/muscle.h)
 *   initial: {q: {...}, qd: {...}}     here, with the skeleton from an include: overrides the
 *                                      included initial coordinates one by one
 *   legs/state_machines/controllers (control/control.h)
 *   contact: (contact/contact.h schema, e.g. include gh2010_contact.yaml) — or the shortcut
 *   ground: {law: gh2010, y: 0}        GH2010 ground on every leg's heel and ball (defaults from the
 *                                      total mass; optional k_y, v_y, k_x, v_x, mu_stick, mu_slide,
 *                                      v_stick override)
 *   joint_limits: gh2010               GH2010 soft limits on every leg (or none; or the map form of
 *                                      muscle/sec.h, e.g. data/models/gh2010_limits.yaml)
 *   secs: / ligaments:                 series-elastic clutches and pull-only springs (muscle/sec.h;
 *                                      in this file or an include).  State-machine entry actions
 *                                      `{state: S, engage: NAME}` / `disengage: NAME` ($leg
 *                                      substituted per leg copy) engage a clutch at the current
 *                                      angles or release it (forced); an engaged clutch releases
 *                                      itself when its stretch returns to zero (root-found).
 * Every top-level key of the file and its includes must be a known section (model/sections.h).
 *   run: {duration: 20, fall_height: 0.7, output_dt: 0.001, ground_sink: 0.0,
 *         stance_foot_at_rest: 1}      (0: every joint rate 0, the whole body translating)
 *   integrator: {solver: klu|dense, rtol, atol, max_step, max_order, init_step (s, after each event),
 *                atol_q, atol_qd, atol_a, atol_lce, atol_energy (per-part atol; 0/absent = atol),
 *                static_elim: 1|0 (klu only: static-pivot elimination with KLU as fallback, the
 *                default; 0 = KLU on the whole Newton matrix; see hw_sim_config)}
 *   muscle_initial: {a: 0.01}          initial activation of every muscle (CE at equilibrium)
 * Parameter file: `set: {name: value}` (see hw_walker_set_param). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/sections.h"
#include "model/walker.h"

#define MAX_INCLUDES 4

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

static int read_ground(hw_walker_model *m, const hw_node *g, char *err, size_t n)
{
    static const char *const keys[] = {"law", "y", "k_y", "v_y", "k_x", "v_x", "mu_stick",
                                       "mu_slide", "v_stick", NULL};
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
    return 0;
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
    }
    /* entry actions name clutches */
    const hw_ctrl *c = &m->ctrl;
    for (int mi = 0; mi < c->nmachines; mi++) {
        const hw_ctrl_machine *M = &c->machine[mi];
        for (int si = 0; si < M->nstates; si++)
            for (int a = 0; a < M->nact[si]; a++)
                for (int l = 0; l < (M->per_leg ? c->nlegs : 1); l++) {
                    char nm[HW_NAME_MAX];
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

/* `anthropometry: {scaling: dempster, mass: kg, leg_length: m}`: the 7-segment body scaled from
 * Winter/Dempster fractions (hw_skeleton_scaled_dempster, the Chapter 2 clamped model's scaling)
 * instead of `bodies:`; `hillwalk --participant N` sets mass and leg length from Table A.1. */
static int read_anthropometry(hw_walker_model *m, const hw_node *a, int have_bodies, char *err,
                              size_t n)
{
    static const char *const keys[] = {"scaling", "mass", "leg_length", NULL};
    const char *sc = NULL;
    double mass = 0.0, leg = 0.0;
    int st;
    if ((st = hw_node_expect(a, HW_NODE_MAP, "anthropometry", err, n)) ||
        (st = hw_node_check_keys(a, keys, "anthropometry", err, n)) ||
        (st = hw_node_string(a, "scaling", &sc, err, n)) ||
        (st = hw_node_double(a, "mass", &mass, err, n)) ||
        (st = hw_node_double(a, "leg_length", &leg, err, n)))
        return st;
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
    char msg[256];
    if ((st = hw_skeleton_scaled_dempster(&m->skel, mass, leg, msg, sizeof msg)))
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
            char name[HW_NAME_MAX + 8];
            snprintf(name, sizeof name, "%s", hw_node_key_at(map, i));
            size_t L = strlen(name);
            int deg = L > 4 && strcmp(name + L - 4, "_deg") == 0;
            if (deg)
                name[L - 4] = '\0';
            int qi = hw_skeleton_q_index(&m->skel, name);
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

static int read_run(hw_walker_model *m, const hw_node *root, char *err, size_t n)
{
    static const char *const rkeys[] = {"duration", "fall_height", "output_dt", "ground_sink",
                                        "stance_foot_at_rest", NULL};
    static const char *const ikeys[] = {"solver", "rtol", "atol", "max_step", "max_order",
                                        "max_steps", "init_step", "atol_q", "atol_qd", "atol_a",
                                        "atol_lce", "atol_energy", "static_elim", NULL};
    static const char *const mkeys[] = {"a", NULL};
    int st;
    const hw_node *r = hw_node_get(root, "run");
    double sink = 0.0;
    if (r) {
        if ((st = hw_node_expect(r, HW_NODE_MAP, "run", err, n)) ||
            (st = hw_node_check_keys(r, rkeys, "run", err, n)) ||
            (st = hw_node_double_opt(r, "duration", &m->duration, err, n)) ||
            (st = hw_node_double_opt(r, "fall_height", &m->fall_height, err, n)) ||
            (st = hw_node_double_opt(r, "output_dt", &m->output_dt, err, n)) ||
            (st = hw_node_double_opt(r, "ground_sink", &sink, err, n)) ||
            (st = hw_node_int_opt(r, "stance_foot_at_rest", &m->stance_foot_at_rest, err, n)))
            return st;
        if (!hw_walker_duration_ok(m->duration))
            return hw_node_errorf(r, err, n, HW_ERR_INVALID,
                                  "run: duration %g s (expected 0 < duration <= %g s)", m->duration,
                                  HW_WALKER_MAX_DURATION);
        if (!(m->output_dt > 0.0 && m->output_dt <= 0.1))
            return hw_node_errorf(r, err, n, HW_ERR_INVALID,
                                  "run: output_dt %g s (expected 0..0.1)", m->output_dt);
    }
    m->skel.q0[1] -= sink;
    const hw_node *ig = hw_node_get(root, "integrator");
    if (ig) {
        const char *solver = NULL;
        double max_steps = 0.0;
        int elim = m->cfg.static_elim;
        if ((st = hw_node_expect(ig, HW_NODE_MAP, "integrator", err, n)) ||
            (st = hw_node_check_keys(ig, ikeys, "integrator", err, n)) ||
            (st = hw_node_string_opt(ig, "solver", &solver, err, n)) ||
            (st = hw_node_double_opt(ig, "rtol", &m->cfg.rtol, err, n)) ||
            (st = hw_node_double_opt(ig, "atol", &m->cfg.atol, err, n)) ||
            (st = hw_node_double_opt(ig, "max_step", &m->cfg.max_step, err, n)) ||
            (st = hw_node_double_opt(ig, "init_step", &m->cfg.init_step, err, n)) ||
            (st = hw_node_double_opt(ig, "atol_q", &m->atol_part[0], err, n)) ||
            (st = hw_node_double_opt(ig, "atol_qd", &m->atol_part[1], err, n)) ||
            (st = hw_node_double_opt(ig, "atol_a", &m->atol_part[2], err, n)) ||
            (st = hw_node_double_opt(ig, "atol_lce", &m->atol_part[3], err, n)) ||
            (st = hw_node_double_opt(ig, "atol_energy", &m->atol_part[4], err, n)) ||
            (st = hw_node_int_opt(ig, "max_order", &m->cfg.max_order, err, n)) ||
            (st = hw_node_double_opt(ig, "max_steps", &max_steps, err, n)) ||
            (st = hw_node_int_opt(ig, "static_elim", &elim, err, n)))
            return st;
        if (elim != 0 && elim != 1)
            return hw_node_errorf(hw_node_get(ig, "static_elim"), err, n, HW_ERR_INVALID,
                                  "integrator: static_elim %d (expected 1: elimination with KLU as "
                                  "fallback, or 0: KLU alone)", elim);
        m->cfg.static_elim = elim;
        if (max_steps > 0)
            m->cfg.max_steps = (long)max_steps;
        if (solver) {
            if (strcmp(solver, "klu") == 0)
                m->cfg.solver = HW_SOLVER_KLU;
            else if (strcmp(solver, "dense") == 0)
                m->cfg.solver = HW_SOLVER_DENSE;
            else
                return hw_node_errorf(ig, err, n, HW_ERR_INVALID,
                                      "integrator: solver '%s' (expected klu or dense)", solver);
        }
    }
    const hw_node *mi = hw_node_get(root, "muscle_initial");
    if (mi) {
        double a = 0.0;
        if ((st = hw_node_expect(mi, HW_NODE_MAP, "muscle_initial", err, n)) ||
            (st = hw_node_check_keys(mi, mkeys, "muscle_initial", err, n)) ||
            (st = hw_node_double_opt(mi, "a", &a, err, n)))
            return st;
        for (int i = 0; i < m->mus.n; i++)
            m->a0[i] = a;
    }
    return 0;
}

int hw_walker_model_load(hw_walker_model *m, const char *path, const char *params_path, char *err,
                         size_t n)
{
    memset(m, 0, sizeof *m);
    m->duration = 20.0;
    m->fall_height = 0.7;
    m->output_dt = 0.001;
    m->stance_foot_at_rest = 1;
    m->cfg = hw_sim_default_config();
    const hw_doc *docs[1 + MAX_INCLUDES] = {NULL};
    hw_doc *own[1 + MAX_INCLUDES] = {NULL};
    int nd = 0, st = 0;
    own[0] = hw_doc_load(path, err, n);
    if (!own[0])
        return HW_ERR_IO;
    docs[nd++] = own[0];
    if ((st = hw_sections_check(own[0], err, n)))
        goto done;
    const hw_node *root = hw_doc_root(own[0]);
    if ((st = hw_node_expect(root, HW_NODE_MAP, "the model file's top level", err, n)))
        goto done;
    const char *name = NULL;
    if ((st = hw_node_string_opt(root, "name", &name, err, n)))
        goto done;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "walker");
    const hw_node *inc = hw_node_get(root, "include");
    if (inc) {
        if ((st = hw_node_expect(inc, HW_NODE_SEQ, "include", err, n)))
            goto done;
        if (hw_node_size(inc) > MAX_INCLUDES) {
            st = hw_node_errorf(inc, err, n, HW_ERR_LIMIT, "include: at most %d files",
                                MAX_INCLUDES);
            goto done;
        }
        char dir[1024];
        snprintf(dir, sizeof dir, "%s", path);
        char *slash = strrchr(dir, '/');
        if (slash)
            slash[1] = '\0';
        else
            dir[0] = '\0';
        for (int i = 0; i < hw_node_size(inc); i++) {
            const char *f = hw_node_scalar(hw_node_at(inc, i));
            if (!f) {
                st = hw_node_errorf(inc, err, n, HW_ERR_PARSE, "include: expected file names");
                goto done;
            }
            char full[2048];
            snprintf(full, sizeof full, "%s%s", f[0] == '/' ? "" : dir, f);
            own[nd] = hw_doc_load(full, err, n);
            if (!own[nd]) {
                st = HW_ERR_IO;
                goto done;
            }
            docs[nd] = own[nd];
            nd++;
            if ((st = hw_sections_check(own[nd - 1], err, n)))
                goto done;
        }
    }
    const hw_doc *from = NULL;
    const hw_node *anthro = hw_node_get(root, "anthropometry");
    if (anthro) {
        if ((st = read_anthropometry(m, anthro, section(docs, nd, "bodies", NULL) != NULL, err, n)))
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
    if (from != own[0] && hw_node_get(root, "initial") &&
        (st = read_initial_override(m, hw_node_get(root, "initial"), err, n)))
        goto done;
    m->hip_point = hw_skeleton_point_index(&m->skel, "hip_l");
    m->mass = 0.0;
    for (int i = 0; i < m->skel.nb; i++)
        m->mass += m->skel.body[i].mass;
    if (section(docs, nd, "muscles", &from) && (st = hw_muscles_from_doc(&m->mus, from, &m->skel, err, n)))
        goto done;
    const char *names[HW_MAX_MUSCLES];
    for (int i = 0; i < m->mus.n; i++)
        names[i] = m->mus.m[i].name;
    if ((st = hw_ctrl_from_doc(&m->ctrl, own[0], &m->skel, m->mus.n, names, err, n)))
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
    if ((st = read_run(m, root, err, n)))
        goto done;
    if (params_path && (st = hw_walker_apply_params(m, params_path, err, n)))
        goto done;
done:
    for (int i = 0; i < nd; i++)
        hw_doc_destroy(&own[i]);
    return st;
}

/* Parameters of the elements of the Chapter 3 walker: sec.<clutch>.k, ligament.<name>.k | angle
 * (rad), achilles.<name>.k | rest_length, <term>.delay (s), <transition>.ref.  Returns 1 if the
 * name is not one of these (the caller tries the others), else 0 or a negative status. */
static int set_element_param(hw_walker_model *m, const char *a, const char *b, double v,
                             const char *name, char *err, size_t n)
{
    if (strncmp(a, "sec.", 4) == 0 || strncmp(a, "ligament.", 9) == 0 ||
        strncmp(a, "achilles.", 9) == 0) {
        const int kind = a[0] == 's' ? 0 : a[0] == 'l' ? 1 : 2;
        const char *el = a + (kind == 0 ? 4 : 9);
        const int i = kind == 0 ? hw_sec_index(&m->secs, el)
                      : kind == 1 ? hw_spring_index(&m->secs, el)
                                  : hw_junction_index(&m->secs, el);
        if (i < 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': no %s named '%s'", name,
                             kind == 0 ? "clutch (secs:)" : kind == 1 ? "ligament" : "Achilles junction",
                             el);
        const int is_k = strcmp(b, "k") == 0;
        if (is_k && !(v > 0.0))
            return hw_errorf(err, n, HW_ERR_INVALID, "parameter '%s': %g (expected > 0)", name, v);
        if (kind == 0 && is_k)
            m->secs.sec[i].k = v;
        else if (kind == 1 && is_k)
            m->secs.spring[i].k = v;
        else if (kind == 1 && strcmp(b, "angle") == 0)
            m->secs.spring[i].bound = v;
        else if (kind == 2 && is_k)
            m->secs.junction[i].k_achilles = v;
        else if (kind == 2 && strcmp(b, "rest_length") == 0 && v > 0.0)
            m->secs.junction[i].l_achilles = v;
        else
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': field '%s' (expected %s)",
                             name, b, kind == 0 ? "k" : kind == 1 ? "k or angle" : "k or rest_length");
        return 0;
    }
    if (strcmp(b, "delay") == 0) {
        int hits = 0;
        if (!(v >= 0.0 && v <= 1.0))
            return hw_errorf(err, n, HW_ERR_INVALID, "parameter '%s': %g s (expected 0..1)", name, v);
        for (int i = 0; i < m->ctrl.nterms; i++) {
            if (strcmp(m->ctrl.term[i].name, a) != 0)
                continue;
            int di = hw_ctrl_add_delay(&m->ctrl, v);
            if (di < 0)
                return hw_errorf(err, n, HW_ERR_LIMIT, "parameter '%s': too many distinct delays",
                                 name);
            m->ctrl.term[i].delay = di;
            hits++;
        }
        if (hits)
            return hw_ctrl_finalize(&m->ctrl, err, n);
        return 1;
    }
    if (strcmp(b, "ref") == 0 && hw_ctrl_set_trans_ref(&m->ctrl, a, v) > 0)
        return 0;
    return 1;
}

int hw_walker_set_param(hw_walker_model *m, const char *name, double v, char *err, size_t n)
{
    /* "a.kp+b.kp": one value for several parameters (e.g. a gain shared by two terms) */
    const char *plus = strchr(name, '+');
    if (plus) {
        char first[3 * HW_NAME_MAX];
        if ((size_t)(plus - name) >= sizeof first || plus == name || plus[1] == '\0')
            return hw_errorf(err, n, HW_ERR_NOTFOUND,
                             "parameter '%s': expected names joined by '+' (a.kp+b.kp)", name);
        snprintf(first, sizeof first, "%.*s", (int)(plus - name), name);
        int st = hw_walker_set_param(m, first, v, err, n);
        return st ? st : hw_walker_set_param(m, plus + 1, v, err, n);
    }
    /* a name with $leg sets every leg's copy */
    if (strstr(name, "$leg")) {
        if (m->ctrl.nlegs == 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': the model has no legs", name);
        for (int l = 0; l < m->ctrl.nlegs; l++) {
            char nm[3 * HW_NAME_MAX];
            size_t o = 0;
            for (const char *p = name; *p && o + 1 < sizeof nm;) {
                if (strncmp(p, "$leg", 4) == 0) {
                    for (const char *q = m->ctrl.leg[l].name; *q && o + 1 < sizeof nm; q++)
                        nm[o++] = *q;
                    p += 4;
                } else {
                    nm[o++] = *p++;
                }
            }
            nm[o] = '\0';
            int st = hw_walker_set_param(m, nm, v, err, n);
            if (st)
                return st;
        }
        return 0;
    }
    char a[HW_NAME_MAX * 2], b[HW_NAME_MAX * 2];
    const char *dot = strrchr(name, '.');
    if (!dot)
        return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown parameter '%s' (expected a.b)", name);
    snprintf(a, sizeof a, "%.*s", (int)(dot - name), name);
    snprintf(b, sizeof b, "%s", dot + 1);
    if (!isfinite(v))
        return hw_errorf(err, n, HW_ERR_NONFINITE, "parameter '%s': non-finite value", name);
    if (strcmp(a, "run") == 0) {
        if (strcmp(b, "duration") == 0) {
            if (!hw_walker_duration_ok(v))
                return hw_errorf(err, n, HW_ERR_INVALID,
                                 "parameter '%s': %g s (expected 0 < duration <= %g s)", name, v,
                                 HW_WALKER_MAX_DURATION);
            m->duration = v;
        }
        else if (strcmp(b, "fall_height") == 0)
            m->fall_height = v;
        else
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown parameter '%s'", name);
        return 0;
    }
    if (strcmp(a, "integrator") == 0) {
        if (strcmp(b, "rtol") == 0 && v > 0)
            m->cfg.rtol = v;
        else if (strcmp(b, "atol") == 0 && v > 0)
            m->cfg.atol = v;
        else if (strcmp(b, "max_step") == 0 && v >= 0)
            m->cfg.max_step = v;
        else if (strcmp(b, "init_step") == 0 && v >= 0)
            m->cfg.init_step = v;
        else if (strcmp(b, "max_steps") == 0 && v >= 0 && v <= 1e12 && v == floor(v))
            m->cfg.max_steps = (long)v; /* 0 = unlimited; a run past it is an integrator failure */
        else
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown parameter '%s'", name);
        return 0;
    }
    if (strcmp(a, "initial") == 0 || strcmp(a, "initial_qd") == 0) {
        int qi = hw_skeleton_q_index(&m->skel, b);
        if (qi < 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': unknown coordinate", name);
        if (a[7] == '\0')
            m->skel.q0[qi] = v;
        else
            m->skel.qd0[qi] = v;
        return 0;
    }
    {
        int st = set_element_param(m, a, b, v, name, err, n);
        if (st <= 0)
            return st;
    }
    if (strncmp(a, "muscle.", 7) == 0) {
        int i = hw_muscle_index(&m->mus, a + 7);
        if (i < 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': unknown muscle", name);
        hw_hill_params *p = &m->mus.m[i].p;
        if (!(v > 0))
            return hw_errorf(err, n, HW_ERR_INVALID, "parameter '%s' must be > 0", name);
        if (strcmp(b, "Fmax") == 0)
            p->Fmax = v;
        else if (strcmp(b, "l_opt") == 0)
            p->l_opt = v;
        else if (strcmp(b, "v_max") == 0)
            p->v_max = v * p->l_opt;
        else if (strcmp(b, "l_slack") == 0)
            p->l_slack = v;
        else if (strcmp(b, "k_se") == 0 && p->se_kind == HW_SE_LINEAR)
            p->k_se = v;
        else
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown parameter '%s'", name);
        return 0;
    }
    int hits = 0;
    for (int i = 0; i < m->ctrl.nterms; i++) {
        hw_ctrl_term *t = &m->ctrl.term[i];
        if (strcmp(t->name, a) != 0)
            continue;
        if (strcmp(b, "gain") == 0)
            t->gain = v;
        else if (strcmp(b, "kp") == 0)
            t->kp = v;
        else if (strcmp(b, "kd") == 0)
            t->kd = v;
        else if (strcmp(b, "x0") == 0)
            t->x0 = v;
        else
            return hw_errorf(err, n, HW_ERR_NOTFOUND,
                             "parameter '%s': term field '%s' (expected gain, kp, kd, x0)", name, b);
        hits++;
    }
    if (!hits)
        return hw_errorf(err, n, HW_ERR_NOTFOUND,
                         "unknown parameter '%s' (expected <term>.<field>, muscle.<name>.<field>, "
                         "initial.<coord>, initial_qd.<coord>, run.<field>, integrator.<field>)",
                         name);
    return hw_ctrl_finalize(&m->ctrl, err, n);
}

int hw_walker_apply_params(hw_walker_model *m, const char *params_path, char *err, size_t n)
{
    hw_doc *doc = hw_doc_load(params_path, err, n);
    if (!doc)
        return HW_ERR_IO;
    int st = 0;
    const hw_node *set = hw_node_get(hw_doc_root(doc), "set");
    if (!set) {
        st = hw_node_errorf(hw_doc_root(doc), err, n, HW_ERR_PARSE,
                            "parameter file: missing 'set:' map of name: value");
        goto done;
    }
    if ((st = hw_node_expect(set, HW_NODE_MAP, "set", err, n)))
        goto done;
    for (int i = 0; i < hw_node_size(set); i++) {
        double v;
        const hw_node *val = hw_node_at(set, i);
        if ((st = hw_node_as_double(val, &v, err, n)))
            goto done;
        char msg[256];
        if ((st = hw_walker_set_param(m, hw_node_key_at(set, i), v, msg, sizeof msg))) {
            hw_node_errorf(val, err, n, st, "%s", msg);
            goto done;
        }
    }
done:
    hw_doc_destroy(&doc);
    return st;
}
