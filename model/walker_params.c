/* hillwalk — a walker model's parameters by their model-file path, and its derived constants.
 *
 * A parameter is a number of the model file named by its path: the keys from the top level down
 * joined with '.', a list entry by its `name:`.  The same value means the same thing in both
 * places (units, checks, messages), so a parameter file's `set: {path: value}` gives the model
 * that editing the value into the model file gives, bit for bit.  The paths:
 *
 *   run.duration              s, 0 < d <= HW_WALKER_MAX_DURATION
 *   run.fall_height           m
 *   run.output_dt             s, 0 < dt <= 0.1
 *   run.ground_sink           m (the initial base height y is lowered by it)
 *   run.stance_foot_at_rest   0 or 1
 *   integrator.rtol, .atol    > 0
 *   integrator.max_step, .init_step                       s, >= 0 (0: unlimited / CVODE's estimate)
 *   integrator.max_order      integer 1..5
 *   integrator.max_steps      integer >= 0 (0: unlimited)
 *   integrator.atol_q, .atol_qd, .atol_a, .atol_lce, .atol_energy    >= 0 (0: integrator.atol)
 *   integrator.atol_lce_lopt  >= 0 (fraction of each muscle's l_opt; 0: off)
 *   integrator.static_elim    0 or 1
 *   integrator.jac_every, .setup_every   integer 0..1e6 (steps; 0: CVODE's 51 and 20)
 *   integrator.jac_keep       0 or 1 (hw_sim_config)
 *   integrator.event_step     0..1000, nl_coef 0..1, nl_iters 0..100, eta_cf [0, 1), eta_fixed 0 or
 *                             1..10 (0: CVODE's default; hw_sim_config)
 *   muscle_initial.a          initial activation of every muscle, 0..1 (0: each muscle's s_min)
 *   ground.terrain.<feature>.<key>   uneven ground (contact/terrain.h: step.x, step.height,
 *                             step.width, slope.angle_deg, random.roughness, random.seed, ...);
 *                             contact.terrain.<...> is the same
 *   push.force, .angle_deg, .duration, .t, .count, .phase, .delay   the push on the HAT (hw_push
 *                             in model/walker.h; its event and leg are names: model file only)
 *   initial.q.<coord>, initial.qd.<coord>       m, rad (m/s, rad/s); <coord> is x, y, theta or a
 *   initial.q.<coord>_deg, initial.qd.<coord>_deg   joint name; _deg: degrees, angles only
 *   muscles.list.<muscle>.<key>   Fmax, l_opt, v_max (l_opt/s), l_slack, w, c, N, K, k_se, eps_ref,
 *                                 tau, s_min, s_max, a_pre, slow_twitch, mass, pe, be
 *                                 (muscle/muscle_load.c; checked as there, and by hw_hill_check)
 *   controllers.s_min, controllers.s_max      0 <= s_min < s_max <= 1
 *   controllers.terms.<term>.<key>   kp, kd, gain, x0 (rad or the sensor's unit), x0_deg, delay
 *                                 (s, 0..1): every leg copy of the named term (and every term of
 *                                 that name); a constant term: const, gain
 *   state_machines.<machine>.transitions.<name>.ref, .ref_deg   rad (or m) of a named transition
 *   secs.<clutch>.stiffness       N·m/rad (one joint) or N/m (arms), > 0; .stiffness_per_deg
 *                                 N·m/deg (one joint)
 *   ligaments.<name>.stiffness, .stiffness_per_deg, .angle, .angle_deg   (springs: likewise)
 *   achilles.<name>.stiffness     N/m > 0;  achilles.<name>.rest_length  m > 0 (the stiffness is
 *                                 not derived again: with youngs_modulus, set both)
 *   prosthesis.params.<field>     any field of hw_pros_params (prosthesis/prosthesis.h: units and
 *                                 ranges in its table), checked by hw_pros_check, e.g.
 *                                 prosthesis.params.ag_on (0: AG off), prosthesis.params.g_f
 *
 * Two conveniences on top of the paths: "$leg" in a path sets every leg's copy (secs.KE_$leg.
 * stiffness), and paths joined by '+' take one value (controllers.terms.a.kp+controllers.terms.b.kp).
 *
 * Not settable (edit the model file): names and choices (integrator.solver, .jacobian, a muscle's series,
 * torque_arm, a term's sensor, gate, states ...), structure (a muscle's joints, bodies, points,
 * contact, state machines) and the `defaults:` of the muscles.  A constant term's `const` and `gain`
 * are settable: its value is their product, as in the model file. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/prosthesis_load.h"
#include "model/walker.h"
#include "model/walker_internal.h"

static const char *const run_keys[] = {"duration",    "fall_height", "output_dt", "ground_sink",
                                       "stance_foot_at_rest", NULL};
static const char *const integrator_keys[] = {"rtol",      "atol",   "max_step",   "init_step",
                                              "max_order", "max_steps", "atol_q",  "atol_qd",
                                              "atol_a",    "atol_lce", "atol_energy", "atol_lce_lopt",
                                              "static_elim", "jac_every", "setup_every",
                                              "jac_keep", "event_step", "nl_coef", "nl_iters",
                                              "eta_cf", "eta_fixed", NULL};
static const char *const muscle_keys[] = {"Fmax", "l_opt",   "v_max", "l_slack", "w",     "c",
                                          "N",    "K",       "k_se",  "eps_ref", "tau",   "s_min",
                                          "s_max", "a_pre",  "slow_twitch", "mass", "pe", "be",
                                          NULL};
static const char *const term_keys[] = {"kp", "kd", "gain", "x0", "x0_deg", "delay", NULL};
/* model-file keys of the same entries that are not numbers a parameter file can set */
static const char *const fixed_keys[] = {"solver", "jacobian", "name", "series", "torque_arm",
                                         "joints", "muscle", "machine", "states", "const",      "force",
                                         "length", "velocity", "coord", "body",       "load",
                                         "gate",   "vgate",  "scale",  "latch",       "form",
                                         "negate", "torque", NULL};

static int in_list(const char *const *list, const char *key)
{
    for (int i = 0; list[i]; i++)
        if (strcmp(list[i], key) == 0)
            return 1;
    return 0;
}

static int is_int(double v, double lo, double hi) { return v >= lo && v <= hi && v == floor(v); }

/* ---- run, integrator, muscle_initial ------------------------------------------------------- */

/* Check and store section.key = v; the expected range goes to expected[ne] on HW_ERR_INVALID. */
static int set_section_value(hw_walker_model *m, const char *sec, const char *key, double v,
                             char *expected, size_t ne)
{
    if (strcmp(sec, "run") == 0) {
        if (strcmp(key, "duration") == 0) {
            snprintf(expected, ne, "0 < duration <= %g s", HW_WALKER_MAX_DURATION);
            if (!hw_walker_duration_ok(v))
                return HW_ERR_INVALID;
            m->duration = v;
        } else if (strcmp(key, "output_dt") == 0) {
            snprintf(expected, ne, "0 < output_dt <= 0.1 s");
            if (!(isfinite(v) && v > 0.0 && v <= 0.1))
                return HW_ERR_INVALID;
            m->output_dt = v;
        } else if (strcmp(key, "fall_height") == 0 || strcmp(key, "ground_sink") == 0) {
            /* a hip height below the ground (fall_height < 0) can never be reached: no fall
             * would ever be detected */
            snprintf(expected, ne, key[0] == 'f' ? "0 <= fall_height <= 10 m" : "a finite length, m");
            if (!isfinite(v) || (key[0] == 'f' && !(v >= 0.0 && v <= 10.0)))
                return HW_ERR_INVALID;
            *(key[0] == 'f' ? &m->fall_height : &m->ground_sink) = v;
        } else if (strcmp(key, "stance_foot_at_rest") == 0) {
            snprintf(expected, ne, "0 or 1");
            if (v != 0.0 && v != 1.0)
                return HW_ERR_INVALID;
            m->stance_foot_at_rest = (int)v;
        } else {
            return HW_ERR_NOTFOUND;
        }
        return 0;
    }
    if (strcmp(sec, "integrator") == 0) {
        hw_sim_config *c = &m->cfg;
        double *atol = strcmp(key, "atol_q") == 0      ? &m->atol_q
                       : strcmp(key, "atol_qd") == 0   ? &m->atol_qd
                       : strcmp(key, "atol_a") == 0    ? &m->atol_a
                       : strcmp(key, "atol_lce") == 0  ? &m->atol_lce
                       : strcmp(key, "atol_energy") == 0 ? &m->atol_energy
                       : strcmp(key, "atol_lce_lopt") == 0 ? &m->atol_lce_lopt
                                                         : NULL;
        if (strcmp(key, "rtol") == 0 || strcmp(key, "atol") == 0) {
            snprintf(expected, ne, "a finite value > 0");
            if (!(isfinite(v) && v > 0.0))
                return HW_ERR_INVALID;
            *(key[0] == 'r' ? &c->rtol : &c->atol) = v;
        } else if (strcmp(key, "max_step") == 0 || strcmp(key, "init_step") == 0) {
            snprintf(expected, ne, "a finite value >= 0 s");
            if (!(isfinite(v) && v >= 0.0))
                return HW_ERR_INVALID;
            *(key[0] == 'm' ? &c->max_step : &c->init_step) = v;
        } else if (atol) {
            snprintf(expected, ne, "a finite value >= 0 (0: %s)",
                     atol == &m->atol_lce_lopt ? "off" : "integrator.atol");
            if (!(isfinite(v) && v >= 0.0))
                return HW_ERR_INVALID;
            *atol = v;
        } else if (strcmp(key, "max_order") == 0) {
            snprintf(expected, ne, "an integer 1..5");
            if (!is_int(v, 1.0, 5.0))
                return HW_ERR_INVALID;
            c->max_order = (int)v;
        } else if (strcmp(key, "max_steps") == 0) {
            snprintf(expected, ne, "an integer 0..1e12 (0: unlimited)");
            if (!is_int(v, 0.0, 1e12))
                return HW_ERR_INVALID;
            c->max_steps = (long)v;
        } else if (strcmp(key, "static_elim") == 0) {
            snprintf(expected, ne, "1 (static elimination, KLU as fallback) or 0 (KLU alone)");
            if (v != 0.0 && v != 1.0)
                return HW_ERR_INVALID;
            c->static_elim = (int)v;
        } else if (strcmp(key, "jac_every") == 0 || strcmp(key, "setup_every") == 0) {
            snprintf(expected, ne, "an integer 0..1e6 (steps; 0: CVODE's default)");
            if (!is_int(v, 0.0, 1e6))
                return HW_ERR_INVALID;
            *(key[0] == 'j' ? &c->jac_every : &c->setup_every) = (long)v;
        } else if (strcmp(key, "jac_keep") == 0) {
            snprintf(expected, ne, "1 (keep the Jacobian across events) or 0 (a new one after each)");
            if (v != 0.0 && v != 1.0)
                return HW_ERR_INVALID;
            c->jac_keep = (int)v;
        } else if (strcmp(key, "event_step") == 0) {
            snprintf(expected, ne, "0..1000 (times the step before the event; 0: CVODE's estimate)");
            if (!(v >= 0.0 && v <= 1e3))
                return HW_ERR_INVALID;
            c->event_step = v;
        } else if (strcmp(key, "nl_coef") == 0) {
            snprintf(expected, ne, "0..1 (0: CVODE's 0.1)");
            if (!(v >= 0.0 && v <= 1.0))
                return HW_ERR_INVALID;
            c->nl_coef = v;
        } else if (strcmp(key, "nl_iters") == 0) {
            snprintf(expected, ne, "an integer 0..100 (0: CVODE's 3)");
            if (!is_int(v, 0.0, 100.0))
                return HW_ERR_INVALID;
            c->nl_iters = (int)v;
        } else if (strcmp(key, "eta_cf") == 0) {
            snprintf(expected, ne, "0 <= eta_cf < 1 (0: CVODE's 0.25)");
            if (!(v >= 0.0 && v < 1.0))
                return HW_ERR_INVALID;
            c->eta_cf = v;
        } else if (strcmp(key, "eta_fixed") == 0) {
            snprintf(expected, ne, "0 (CVODE's 1.5) or 1..10");
            if (!(v == 0.0 || (v >= 1.0 && v <= 10.0)))
                return HW_ERR_INVALID;
            c->eta_fixed = v;
        } else {
            return HW_ERR_NOTFOUND;
        }
        return 0;
    }
    if (strcmp(sec, "muscle_initial") == 0 && strcmp(key, "a") == 0) {
        snprintf(expected, ne, "an activation in [0, 1] (0: each muscle's s_min)");
        if (!(v >= 0.0 && v <= 1.0))
            return HW_ERR_INVALID;
        for (int i = 0; i < m->mus.n; i++)
            m->a0[i] = v;
        return 0;
    }
    return HW_ERR_NOTFOUND;
}

int hw_walker_section_value(hw_walker_model *m, const char *sec, const char *key, double v,
                            char *err, size_t n)
{
    char expected[128];
    int st = set_section_value(m, sec, key, v, expected, sizeof expected);
    if (st == HW_ERR_INVALID)
        return hw_errorf(err, n, st, "%s.%s: expected %s, got %g", sec, key, expected, v);
    if (st)
        return hw_errorf(err, n, st, "%s.%s: unknown key", sec, key);
    return 0;
}

/* ---- the controller's delays ----------------------------------------------------------------- */

/* The table of distinct delays rebuilt from each term's delay d[nterms] as the loader builds it:
 * distinct values (within 1e-12 s, the first kept) in order of appearance, sorted ascending. */
static int rebuild_delays(hw_ctrl *c, const double *d, char *err, size_t n)
{
    double tab[HW_CTRL_MAX_DELAYS];
    int nd = 0, idx[HW_CTRL_MAX_TERMS];
    for (int i = 0; i < c->nterms; i++) {
        int k = 0;
        while (k < nd && !(fabs(tab[k] - d[i]) < 1e-12)) /* as hw_ctrl_add_delay */
            k++;
        if (k == nd) {
            if (nd >= HW_CTRL_MAX_DELAYS)
                return hw_errorf(err, n, HW_ERR_LIMIT,
                                 "controllers: too many distinct delays (max %d)",
                                 HW_CTRL_MAX_DELAYS);
            tab[nd++] = d[i];
        }
        idx[i] = k;
    }
    int order[HW_CTRL_MAX_DELAYS], inv[HW_CTRL_MAX_DELAYS];
    for (int i = 0; i < nd; i++)
        order[i] = i;
    for (int i = 1; i < nd; i++) /* insertion sort, as the loader's */
        for (int j = i; j > 0 && tab[order[j]] < tab[order[j - 1]]; j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    for (int i = 0; i < nd; i++) {
        c->delay[i] = tab[order[i]];
        inv[order[i]] = i;
    }
    c->ndelays = nd;
    for (int i = 0; i < c->nterms; i++)
        c->term[i].delay = inv[idx[i]];
    return 0;
}

static int term_delays(const hw_ctrl *c, double *d, char *err, size_t n)
{
    for (int i = 0; i < c->nterms; i++) {
        if (c->term[i].delay < 0 || c->term[i].delay >= c->ndelays)
            return hw_errorf(err, n, HW_ERR_INVALID, "controllers: term %d has no delay", i);
        d[i] = c->delay[c->term[i].delay];
    }
    return 0;
}

/* ---- finalize -------------------------------------------------------------------------------- */

int hw_walker_model_finalize(hw_walker_model *m, char *err, size_t n)
{
    for (int i = 0; i < m->mus.n; i++) {
        char msg[256];
        if (hw_muscle_finalize(&m->mus.m[i], msg, sizeof msg))
            return hw_errorf(err, n, HW_ERR_INVALID, "muscle '%s': %s", m->mus.m[i].name, msg);
    }
    m->skel.q0[1] = m->initial_y - m->ground_sink;
    double d[HW_CTRL_MAX_TERMS];
    int st;
    if ((st = hw_push_check(&m->push, err, n)) || (st = term_delays(&m->ctrl, d, err, n)) ||
        (st = rebuild_delays(&m->ctrl, d, err, n)))
        return st;
    return hw_ctrl_finalize(&m->ctrl, err, n); /* the controller's evaluation form */
}

/* ---- one parameter --------------------------------------------------------------------------- */

static int set_muscle(hw_walker_model *m, const char *name, const char *path, const char *key,
                      double v, char *err, size_t n)
{
    int i = hw_muscle_index(&m->mus, name);
    if (i < 0)
        return HW_ERR_NOTFOUND;
    if (!in_list(muscle_keys, key))
        return HW_ERR_NOTFOUND;
    hw_muscle_def md = m->mus.m[i]; /* changed and finalized as a copy: refused, nothing changes */
    hw_hill_params *p = &md.p;
    static const char *const positive[] = {"Fmax", "l_opt", "v_max", "l_slack", "eps_ref", "tau",
                                           NULL};
    if (in_list(positive, key) && !(v > 0.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a value > 0, got %g", path, v);
    if ((strcmp(key, "pe") == 0 || strcmp(key, "be") == 0) && v != 0.0 && v != 1.0)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected 0 or 1, got %g", path, v);
    if (strcmp(key, "k_se") == 0 && p->se_kind == HW_SE_LINEAR && !(v > 0.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a value > 0 (N/m), got %g", path, v);
    const char *const keys[] = {"Fmax", "l_opt", "l_slack", "w", "c", "N", "K", "k_se", "eps_ref",
                                "tau", "s_min", "s_max", "a_pre", "slow_twitch", "mass"};
    double *dst[] = {&p->Fmax, &p->l_opt, &p->l_slack, &p->w,     &p->c,     &p->N,
                     &p->K,    &p->k_se,  &p->eps_ref, &p->tau,   &p->s_min, &p->s_max,
                     &p->a_pre, &p->slow_twitch, &p->mass};
    if (strcmp(key, "v_max") == 0)
        md.v_max_lopt = v;
    else if (strcmp(key, "pe") == 0)
        p->use_pe = v != 0.0;
    else if (strcmp(key, "be") == 0)
        p->use_be = v != 0.0;
    else
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
            if (strcmp(key, keys[k]) == 0)
                *dst[k] = v;
    char msg[256];
    if (hw_muscle_finalize(&md, msg, sizeof msg))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: %s (muscle '%s')", path, msg, name);
    m->mus.m[i] = md;
    return 0;
}

static int set_term(hw_walker_model *m, const char *name, const char *path, const char *key,
                    double v, char *err, size_t n)
{
    hw_ctrl *c = &m->ctrl;
    int hits = 0;
    for (int i = 0; i < c->nterms; i++)
        hits += strcmp(c->term[i].name, name) == 0;
    if (hits == 0 || (!in_list(term_keys, key) && !in_list(fixed_keys, key)))
        return HW_ERR_NOTFOUND;
    /* a constant term: gain and const are the written numbers, the term's value their product
     * (as the loader folds them), so either set equals the same edit of the model file */
    int is_const = 0;
    for (int i = 0; i < c->nterms; i++)
        is_const |= strcmp(c->term[i].name, name) == 0 && c->term[i].sensor == HW_SENS_CONST;
    if (is_const && (strcmp(key, "gain") == 0 || strcmp(key, "const") == 0)) {
        if (!isfinite(v))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a finite value, got %g", path, v);
        for (int i = 0; i < c->nterms; i++) {
            hw_ctrl_term *t = &c->term[i];
            if (strcmp(t->name, name) != 0 || t->sensor != HW_SENS_CONST)
                continue;
            *(key[0] == 'g' ? &t->c_gain : &t->c_value) = v;
            t->gain = t->c_gain * t->c_value;
        }
        return 0;
    }
    if (!in_list(term_keys, key))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "%s: not settable from a parameter file (not a number; expected one of "
                         "kp, kd, gain, x0, x0_deg, delay)", path);
    if (strcmp(key, "delay") == 0) {
        if (!(v >= 0.0 && v <= 1.0))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a delay in [0, 1] s, got %g",
                             path, v);
        double d[HW_CTRL_MAX_TERMS];
        int st = term_delays(c, d, err, n);
        if (st)
            return st;
        for (int i = 0; i < c->nterms; i++)
            if (strcmp(c->term[i].name, name) == 0)
                d[i] = v;
        return rebuild_delays(c, d, err, n); /* c unchanged on failure */
    }
    for (int i = 0; i < c->nterms; i++) {
        hw_ctrl_term *t = &c->term[i];
        if (strcmp(t->name, name) != 0)
            continue;
        if (strcmp(key, "kp") == 0)
            t->kp = v;
        else if (strcmp(key, "kd") == 0)
            t->kd = v;
        else if (strcmp(key, "gain") == 0)
            t->gain = v;
        else if (strcmp(key, "x0") == 0)
            t->x0 = v;
        else
            t->x0 = v * HW_DEG;
    }
    return 0;
}

static int set_initial(hw_walker_model *m, const char *part, const char *coord, double v)
{
    int deg, qi = hw_skeleton_coord_index(&m->skel, coord, NULL, &deg);
    if (qi < 0 || (deg && qi < 2))
        return HW_ERR_NOTFOUND;
    double x = deg ? v * HW_DEG : v;
    if (strcmp(part, "qd") == 0)
        m->skel.qd0[qi] = x;
    else if (qi == 1)
        m->initial_y = x; /* q0[1] = initial_y - ground_sink (finalize) */
    else
        m->skel.q0[qi] = x;
    return 0;
}

/* secs.<clutch>.<key>, ligaments.<name>.<key> (kind 1), achilles.<name>.<key> (kind 2). */
static int set_element(hw_walker_model *m, int kind, const char *name, const char *key,
                       const char *path, double v, char *err, size_t n)
{
    hw_sec_set *set = &m->secs;
    const int i = kind == 0 ? hw_sec_index(set, name)
                  : kind == 1 ? hw_spring_index(set, name)
                              : hw_junction_index(set, name);
    if (i < 0 || (kind == 1 && set->spring[i].kind != HW_SPRING_LIGAMENT))
        return HW_ERR_NOTFOUND;
    const int rotary = kind == 1 || (kind == 0 && set->sec[i].nj == 1);
    double *dst = NULL, x = v;
    if (strcmp(key, "stiffness") == 0) {
        dst = kind == 0 ? &set->sec[i].k : kind == 1 ? &set->spring[i].k : &set->junction[i].k_achilles;
    } else if (strcmp(key, "stiffness_per_deg") == 0 && rotary) {
        dst = kind == 0 ? &set->sec[i].k : &set->spring[i].k;
        x = v / HW_DEG; /* as the loader */
    } else if (kind == 1 && (strcmp(key, "angle") == 0 || strcmp(key, "angle_deg") == 0)) {
        set->spring[i].bound = key[5] ? v * HW_DEG : v;
        return 0;
    } else if (kind == 2 && strcmp(key, "rest_length") == 0) {
        dst = &set->junction[i].l_achilles;
    } else {
        return HW_ERR_NOTFOUND;
    }
    if (!(v > 0.0))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: expected a value > 0, got %g", path, v);
    *dst = x;
    return 0;
}

/* state_machines.<machine>.transitions.<name>.ref | ref_deg: the transitions of that name, which
 * must all belong to that machine (hw_ctrl_set_trans_ref sets them by name, with their roots). */
static int set_transition(hw_walker_model *m, const char *machine, const char *name,
                          const char *key, const char *path, double v, char *err, size_t n)
{
    hw_ctrl *c = &m->ctrl;
    const int mi = hw_ctrl_machine_index(c, machine);
    int here = 0, elsewhere = 0;
    for (int k = 0; k < c->nmachines; k++)
        for (int t = 0; t < c->machine[k].ntrans; t++)
            if (strcmp(c->machine[k].trans[t].name, name) == 0)
                *(k == mi ? &here : &elsewhere) += 1;
    if (mi < 0 || !here || (strcmp(key, "ref") != 0 && strcmp(key, "ref_deg") != 0))
        return HW_ERR_NOTFOUND;
    if (elsewhere)
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "%s: other machines have transitions named '%s' too (expected a name of "
                         "this machine's alone)", path, name);
    hw_ctrl_set_trans_ref(c, name, key[3] ? v * HW_DEG : v);
    return 0;
}

/* The path split at its first dots: head.rest; returns 0 if there is no dot. */
static int split(const char *path, char *head, size_t nh, const char **rest)
{
    const char *dot = strchr(path, '.');
    if (!dot || (size_t)(dot - path) >= nh)
        return 0;
    snprintf(head, nh, "%.*s", (int)(dot - path), path);
    *rest = dot + 1;
    return 1;
}

/* Set without finalizing: 0, HW_ERR_NOTFOUND (no such path; err untouched) or another status with
 * its message in err. */
/* prosthesis.params.<field> */
static int set_prosthesis(hw_walker_model *m, const char *path, const char *rest, double v, char *err,
                          size_t n)
{
    if (!m->pros.on || strncmp(rest, "params.", 7) != 0)
        return HW_ERR_NOTFOUND;
    for (int i = 0; i < hw_pros_param_count(); i++)
        if (strcmp(hw_pros_param_info_at(i)->name, rest + 7) == 0) {
            hw_pros_params p = m->pros.p;
            *hw_pros_param_field(&p, i) = v;
            const int bad = hw_pros_check(&p);
            if (bad) {
                char msg[384];
                hw_pros_check_message(&p, bad, msg, sizeof msg);
                return hw_errorf(err, n, HW_ERR_INVALID, "%s: %s", path, msg);
            }
            m->pros.p = p;
            return 0;
        }
    return HW_ERR_NOTFOUND;
}

static int set_value(hw_walker_model *m, const char *path, double v, char *err, size_t n)
{
    char a[2 * HW_NAME_MAX], b[2 * HW_NAME_MAX];
    const char *r1, *r2;
    if (!split(path, a, sizeof a, &r1))
        return HW_ERR_NOTFOUND;
    if (strcmp(a, "run") == 0 || strcmp(a, "integrator") == 0 || strcmp(a, "muscle_initial") == 0) {
        if (strcmp(a, "integrator") == 0 && strcmp(r1, "solver") == 0)
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "%s: not settable from a parameter file (not a number: klu or dense "
                             "in the model file)", path);
        if (strcmp(a, "integrator") == 0 && strcmp(r1, "jacobian") == 0)
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "%s: not settable from a parameter file (not a number: fd or analytic "
                             "in the model file)", path);
        return hw_walker_section_value(m, a, r1, v, err, n);
    }
    if ((strcmp(a, "ground") == 0 || strcmp(a, "contact") == 0) && strncmp(r1, "terrain.", 8) == 0)
        return hw_terrain_set(&m->contact.terrain, r1 + 8, v, path, err, n);
    if (strcmp(a, "push") == 0)
        return hw_push_set(&m->push, r1, v, path, err, n);
    if (strcmp(a, "prosthesis") == 0)
        return set_prosthesis(m, path, r1, v, err, n);
    if (strcmp(a, "initial") == 0) {
        if (!split(r1, b, sizeof b, &r2) || (strcmp(b, "q") != 0 && strcmp(b, "qd") != 0))
            return HW_ERR_NOTFOUND;
        return set_initial(m, b, r2, v);
    }
    if (strcmp(a, "muscles") == 0) {
        if (!split(r1, b, sizeof b, &r2) || strcmp(b, "list") != 0)
            return HW_ERR_NOTFOUND;
        const char *dot = strrchr(r2, '.');
        if (!dot || (size_t)(dot - r2) >= sizeof b)
            return HW_ERR_NOTFOUND;
        snprintf(b, sizeof b, "%.*s", (int)(dot - r2), r2);
        if (in_list(fixed_keys, dot + 1) && hw_muscle_index(&m->mus, b) >= 0)
            return hw_errorf(err, n, HW_ERR_INVALID,
                             "%s: not settable from a parameter file (not a number; expected one "
                             "of the muscle's numbers: Fmax, l_opt, v_max, l_slack, ...)", path);
        return set_muscle(m, b, path, dot + 1, v, err, n);
    }
    if (strcmp(a, "controllers") == 0) {
        if (strcmp(r1, "s_min") == 0 || strcmp(r1, "s_max") == 0) {
            double lo = r1[2] == 'm' && r1[3] == 'i' ? v : m->ctrl.s_min;
            double hi = r1[2] == 'm' && r1[3] == 'i' ? m->ctrl.s_max : v;
            if (!(lo >= 0.0 && hi <= 1.0 && lo < hi))
                return hw_errorf(err, n, HW_ERR_INVALID,
                                 "%s: expected 0 <= s_min < s_max <= 1, got s_min %g, s_max %g",
                                 path, lo, hi);
            m->ctrl.s_min = lo;
            m->ctrl.s_max = hi;
            return 0;
        }
        if (!split(r1, b, sizeof b, &r2) || strcmp(b, "terms") != 0)
            return HW_ERR_NOTFOUND;
        const char *dot = strrchr(r2, '.');
        if (!dot || (size_t)(dot - r2) >= sizeof b)
            return HW_ERR_NOTFOUND;
        snprintf(b, sizeof b, "%.*s", (int)(dot - r2), r2);
        return set_term(m, b, path, dot + 1, v, err, n);
    }
    const int kind = strcmp(a, "secs") == 0        ? 0
                     : strcmp(a, "ligaments") == 0 ? 1
                     : strcmp(a, "springs") == 0   ? 1
                     : strcmp(a, "achilles") == 0  ? 2
                                                   : -1;
    if (kind >= 0) {
        const char *dot = strrchr(r1, '.');
        if (!dot || (size_t)(dot - r1) >= sizeof b)
            return HW_ERR_NOTFOUND;
        snprintf(b, sizeof b, "%.*s", (int)(dot - r1), r1);
        return set_element(m, kind, b, dot + 1, path, v, err, n);
    }
    if (strcmp(a, "state_machines") == 0) {
        char tn[2 * HW_NAME_MAX];
        const char *r3;
        if (!split(r1, b, sizeof b, &r2) || !split(r2, tn, sizeof tn, &r3) ||
            strcmp(tn, "transitions") != 0)
            return HW_ERR_NOTFOUND;
        const char *dot = strrchr(r3, '.');
        if (!dot || (size_t)(dot - r3) >= sizeof tn)
            return HW_ERR_NOTFOUND;
        snprintf(tn, sizeof tn, "%.*s", (int)(dot - r3), r3);
        return set_transition(m, b, tn, dot + 1, path, v, err, n);
    }
    return HW_ERR_NOTFOUND;
}

/* ---- nearest valid paths --------------------------------------------------------------------- */

/* Levenshtein distance of a and b (each up to 127 characters; longer ones are cut). */
static int edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 127)
        la = 127;
    if (lb > 127)
        lb = 127;
    int row[128];
    for (int j = 0; j <= lb; j++)
        row[j] = j;
    for (int i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = i;
        for (int j = 1; j <= lb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

#define NEAREST 3

typedef struct nearest {
    const char *key;
    int score[NEAREST];
    char path[NEAREST][3 * HW_NAME_MAX];
} nearest;

/* Distance of the unknown key to a valid path: to the whole path, or (plus 1) to a tail of it that
 * starts after a dot (so "sol_kf.kp" finds controllers.terms.sol_kf.kp). */
static void consider(nearest *nr, const char *path)
{
    int s = edit_distance(nr->key, path);
    for (const char *p = strchr(path, '.'); p; p = strchr(p + 1, '.')) {
        int t = edit_distance(nr->key, p + 1) + 1;
        if (t < s)
            s = t;
    }
    for (int k = 0; k < NEAREST; k++)
        if (nr->path[k][0] == '\0' || s < nr->score[k]) {
            for (int j = NEAREST - 1; j > k; j--) {
                nr->score[j] = nr->score[j - 1];
                memcpy(nr->path[j], nr->path[j - 1], sizeof nr->path[j]);
            }
            nr->score[k] = s;
            snprintf(nr->path[k], sizeof nr->path[k], "%s", path);
            return;
        }
}

static void consider_all(nearest *nr, const hw_walker_model *m)
{
    char p[3 * HW_NAME_MAX];
    for (int i = 0; run_keys[i]; i++) {
        snprintf(p, sizeof p, "run.%s", run_keys[i]);
        consider(nr, p);
    }
    for (int i = 0; integrator_keys[i]; i++) {
        snprintf(p, sizeof p, "integrator.%s", integrator_keys[i]);
        consider(nr, p);
    }
    consider(nr, "muscle_initial.a");
    for (int i = 0; hw_push_keys[i]; i++) {
        snprintf(p, sizeof p, "push.%s", hw_push_keys[i]);
        consider(nr, p);
    }
    for (int i = 0; hw_terrain_keys[i]; i++) {
        snprintf(p, sizeof p, "ground.terrain.%s", hw_terrain_keys[i]);
        consider(nr, p);
    }
    for (int i = 0; m->pros.on && i < hw_pros_param_count(); i++) {
        snprintf(p, sizeof p, "prosthesis.params.%s", hw_pros_param_info_at(i)->name);
        consider(nr, p);
    }
    consider(nr, "controllers.s_min");
    consider(nr, "controllers.s_max");
    for (int part = 0; part < 2; part++)
        for (int qi = 0; qi < m->skel.nq; qi++) {
            const char *c = qi == 0 ? "x" : qi == 1 ? "y" : qi == 2 ? "theta"
                                                              : m->skel.body[qi - 2].joint_name;
            snprintf(p, sizeof p, "initial.%s.%s", part ? "qd" : "q", c);
            consider(nr, p);
            if (qi >= 2) {
                snprintf(p, sizeof p, "initial.%s.%s_deg", part ? "qd" : "q", c);
                consider(nr, p);
            }
        }
    for (int i = 0; i < m->mus.n; i++)
        for (int k = 0; muscle_keys[k]; k++) {
            snprintf(p, sizeof p, "muscles.list.%s.%s", m->mus.m[i].name, muscle_keys[k]);
            consider(nr, p);
        }
    const hw_sec_set *set = &m->secs;
    for (int i = 0; i < set->n; i++) {
        snprintf(p, sizeof p, "secs.%s.stiffness", set->sec[i].name);
        consider(nr, p);
    }
    for (int i = 0; i < set->ns; i++)
        if (set->spring[i].kind == HW_SPRING_LIGAMENT && set->spring[i].name[0]) {
            static const char *const lk[] = {"stiffness", "angle", "angle_deg"};
            for (int k = 0; k < 3; k++) {
                snprintf(p, sizeof p, "ligaments.%s.%s", set->spring[i].name, lk[k]);
                consider(nr, p);
            }
        }
    for (int i = 0; i < set->nj; i++) {
        snprintf(p, sizeof p, "achilles.%s.stiffness", set->junction[i].name);
        consider(nr, p);
        snprintf(p, sizeof p, "achilles.%s.rest_length", set->junction[i].name);
        consider(nr, p);
    }
    for (int k = 0; k < m->ctrl.nmachines; k++)
        for (int t = 0; t < m->ctrl.machine[k].ntrans; t++)
            if (m->ctrl.machine[k].trans[t].name[0]) {
                snprintf(p, sizeof p, "state_machines.%s.transitions.%s.ref",
                         m->ctrl.machine[k].name, m->ctrl.machine[k].trans[t].name);
                consider(nr, p);
            }
    for (int i = 0; i < m->ctrl.nterms; i++) {
        const char *tn = m->ctrl.term[i].name;
        int first = tn[0] != '\0';
        for (int j = 0; j < i && first; j++)
            first = strcmp(m->ctrl.term[j].name, tn) != 0;
        if (!first)
            continue;
        for (int k = 0; term_keys[k]; k++) {
            snprintf(p, sizeof p, "controllers.terms.%s.%s", tn, term_keys[k]);
            consider(nr, p);
        }
        if (m->ctrl.term[i].sensor == HW_SENS_CONST) {
            snprintf(p, sizeof p, "controllers.terms.%s.const", tn);
            consider(nr, p);
        }
    }
}

static int set_one(hw_walker_model *m, const char *name, double value, char *err, size_t n);

int hw_walker_set_param(hw_walker_model *m, const char *name, double value, char *err, size_t n)
{
    /* "a+b": one value for several paths */
    const char *plus = strchr(name, '+');
    if (plus) {
        char first[4 * HW_NAME_MAX];
        if ((size_t)(plus - name) >= sizeof first || plus == name || plus[1] == '\0')
            return hw_errorf(err, n, HW_ERR_NOTFOUND,
                             "parameter '%s': expected paths joined by '+' (a.kp+b.kp)", name);
        snprintf(first, sizeof first, "%.*s", (int)(plus - name), name);
        int st = hw_walker_set_param(m, first, value, err, n);
        return st ? st : hw_walker_set_param(m, plus + 1, value, err, n);
    }
    /* "$leg": every leg's copy */
    if (strstr(name, "$leg")) {
        if (m->ctrl.nlegs == 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': the model has no legs", name);
        for (int l = 0; l < m->ctrl.nlegs; l++) {
            char nm[4 * HW_NAME_MAX];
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
            int st = set_one(m, nm, value, err, n);
            if (st)
                return st;
        }
        return 0;
    }
    return set_one(m, name, value, err, n);
}

/* One path (no '+', no "$leg"), then finalize. */
static int set_one(hw_walker_model *m, const char *name, double value, char *err, size_t n)
{
    if (!isfinite(value))
        return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: expected a finite value, got %g", name,
                         value);
    int st = set_value(m, name, value, err, n);
    if (st == HW_ERR_NOTFOUND) {
        nearest nr;
        memset(&nr, 0, sizeof nr);
        nr.key = name;
        consider_all(&nr, m);
        return hw_errorf(err, n, HW_ERR_NOTFOUND,
                         "unknown parameter '%s' (nearest: %s%s%s%s%s; a parameter is a number's "
                         "path in the model file, e.g. muscles.list.<muscle>.l_opt, "
                         "controllers.terms.<term>.kp, initial.q.<coord>, integrator.rtol)",
                         name, nr.path[0], nr.path[1][0] ? ", " : "", nr.path[1],
                         nr.path[2][0] ? ", " : "", nr.path[2]);
    }
    if (st)
        return st;
    return hw_walker_model_finalize(m, err, n);
}

int hw_walker_apply_params(hw_walker_model *m, const char *params_path, char *err, size_t n)
{
    static const char *const top[] = {"set", NULL};
    hw_doc *doc = hw_doc_load(params_path, err, n);
    if (!doc)
        return HW_ERR_IO;
    int st = 0;
    const hw_node *root = hw_doc_root(doc);
    const hw_node *set = hw_node_get(root, "set");
    if ((st = hw_node_expect(root, HW_NODE_MAP, "the parameter file's top level", err, n)) ||
        (st = hw_node_check_keys(root, top, "the parameter file", err, n)))
        goto done;
    if (!set) {
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE,
                            "parameter file: missing 'set:' map of path: value");
        goto done;
    }
    if ((st = hw_node_expect(set, HW_NODE_MAP, "set", err, n)))
        goto done;
    for (int i = 0; i < hw_node_size(set); i++) {
        double v;
        const hw_node *val = hw_node_at(set, i);
        if ((st = hw_node_as_double(val, &v, err, n)))
            goto done;
        char msg[768];
        if ((st = hw_walker_set_param(m, hw_node_key_at(set, i), v, msg, sizeof msg))) {
            hw_errorf(err, n, st, "%s:%d: %s", hw_node_file(val), hw_node_key_line(set, i), msg);
            goto done;
        }
    }
done:
    hw_doc_destroy(&doc);
    return st;
}
