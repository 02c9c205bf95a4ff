/* Model-file sections of the SEC part of the muscle module (see muscle/sec.h; example fragments in
 * data/models/endo2012_secs.yaml and data/models/gh2010_limits.yaml).  SI units; angles in rad under
 * `key` or in degrees under `key_deg`; unknown keys are errors.
 *
 *   secs:                                   # sequence
 *     - name: knee_extensor_r               # unique
 *       joint: knee_r                       # monoarticular, rotary:
 *       sign: 1                             #   +1 increasing clinical angle stretches it, −1 decreasing
 *       stiffness: 150                      #   N·m/rad > 0 (or stiffness_per_deg, N·m/deg)
 *     - name: gastrocnemius_r               # biarticular, linear:
 *       arms: {ankle_r: 0.05, knee_r: -0.04}#   signed moment arms, m (+ = increasing angle stretches)
 *       stiffness: 20000                    #   N/m > 0
 *   achilles:                               # sequence of Achilles junctions
 *     - name: achilles_r
 *       ankle: ankle_r                      # joint
 *       arm: 0.05                           # m > 0, heel attachment moment arm (r_a)
 *       stiffness: 2.85e5                   # N/m; or youngs_modulus (Pa) + csa (m²) with rest_length
 *                                           # (Eq. 2.4), or participant: {mass, height} (scaled
 *                                           # literature values, hw_achilles_scaled)
 *       rest_length: 0.2                    # m (optional with participant)
 *       muscle: AP_r                        # optional `muscles:` entry (linear series element)
 *       muscle_mode: ce                     # ce (default with muscle) | force | none (default without)
 *       k_se: ..., l_slack: ...             # optional: AP series element (default: the muscle's)
 *       path_ref: ...                       # m, heel-to-AP-origin path at ref_angle (default
 *                                           # rest_length + l_opt + l_slack of the muscle)
 *       ref_angle_deg: 0                    # clinical ankle angle of path_ref (default 0)
 *       sec: gastrocnemius_r                # optional: the ankle–knee posterior SEC; it must list the
 *                                           # junction's ankle with the same arm
 *   ligaments:                              # (alias springs:) one-sided pure springs
 *     - name: hip_ligament_r
 *       joint: hip_r
 *       angle_deg: -10                      # engagement angle (clinical)
 *       side: below                         # below | above: acts once the angle passes it this way
 *       stiffness: 50                       # N·m/rad > 0 (or stiffness_per_deg)
 *   joint_limits:                           # GH2010 soft limits (spring × (1 + rate/relax_speed))
 *     defaults: {stiffness_per_deg: 0.3, relax_speed_deg: 1}   # optional; these are the defaults
 *     list:
 *       - {joint: ankle_l, min_deg: -40, max_deg: 20}         # clinical bounds, at least one
 *       - {joint: knee_l, min_deg: 5}
 *       - {joint: hip_l, min_deg: -50}
 *       (entries may override stiffness / stiffness_per_deg / relax_speed / relax_speed_deg) */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "muscle/muscle.h"
#include "muscle/sec.h"

static const char *const sec_keys[] = {"name", "joint", "sign", "arms", "stiffness",
                                       "stiffness_per_deg", NULL};
static const char *const ach_keys[] = {"name", "ankle", "arm", "stiffness", "youngs_modulus", "csa",
                                       "participant", "rest_length", "muscle", "muscle_mode", "k_se",
                                       "l_slack", "path_ref", "ref_angle", "ref_angle_deg", "sec",
                                       NULL};
static const char *const part_keys[] = {"mass", "height", NULL};
static const char *const lig_keys[] = {"name", "joint", "angle", "angle_deg", "side", "stiffness",
                                       "stiffness_per_deg", NULL};
static const char *const lim_sec_keys[] = {"defaults", "list", NULL};
static const char *const lim_def_keys[] = {"stiffness", "stiffness_per_deg", "relax_speed",
                                           "relax_speed_deg", NULL};
static const char *const lim_keys[] = {"name", "joint", "min", "min_deg", "max", "max_deg",
                                       "stiffness", "stiffness_per_deg", "relax_speed",
                                       "relax_speed_deg", NULL};

static int read_name(const hw_node *m, const char *key, char *out, char *err, size_t n)
{
    const char *v = NULL;
    int st = hw_node_string(m, key, &v, err, n);
    if (st)
        return st;
    if (v[0] == '\0' || strlen(v) >= HW_NAME_MAX)
        return hw_node_errorf(hw_node_get(m, key), err, n, HW_ERR_INVALID,
                              "'%s' must be a non-empty name of fewer than %d characters", key,
                              HW_NAME_MAX);
    snprintf(out, HW_NAME_MAX, "%s", v);
    return 0;
}

static int must_be_positive(const hw_node *m, const char *key, double v, const char *unit, char *err,
                            size_t n)
{
    if (v > 0.0)
        return 0;
    const hw_node *w = hw_node_get(m, key);
    return hw_node_errorf(w ? w : m, err, n, HW_ERR_INVALID, "'%s' must be > 0 (%s), got %g", key,
                          unit, v);
}

/* Rotary stiffness: `stiffness` (N·m/rad) or `stiffness_per_deg` (N·m/deg); *have set if present. */
static int rotary_stiffness(const hw_node *m, double *k, int *have, char *err, size_t n)
{
    const hw_node *a = hw_node_get(m, "stiffness"), *b = hw_node_get(m, "stiffness_per_deg");
    int st;
    *have = 0;
    if (a && b)
        return hw_node_errorf(b, err, n, HW_ERR_PARSE,
                              "both 'stiffness' and 'stiffness_per_deg' given; expected one of them");
    if (a) {
        if ((st = hw_node_double(m, "stiffness", k, err, n)))
            return st;
        *have = 1;
        return must_be_positive(m, "stiffness", *k, "N·m/rad", err, n);
    }
    if (b) {
        double v;
        if ((st = hw_node_double(m, "stiffness_per_deg", &v, err, n)))
            return st;
        if ((st = must_be_positive(m, "stiffness_per_deg", v, "N·m/deg", err, n)))
            return st;
        *k = v / HW_DEG;
        *have = 1;
    }
    return 0;
}

static int read_sec(hw_sec_set *set, const hw_node *m, const hw_skeleton *s, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "an SEC entry", err, n)))
        return st;
    if ((st = hw_node_check_keys(m, sec_keys, "an SEC entry", err, n)))
        return st;
    if (set->n >= HW_MAX_SECS)
        return hw_node_errorf(m, err, n, HW_ERR_LIMIT, "too many SECs; expected at most %d",
                              HW_MAX_SECS);
    hw_sec_def d;
    memset(&d, 0, sizeof d);
    d.junction = -1;
    if ((st = read_name(m, "name", d.name, err, n)))
        return st;
    if (hw_sec_index(set, d.name) >= 0)
        return hw_node_errorf(hw_node_get(m, "name"), err, n, HW_ERR_INVALID,
                              "duplicate SEC name '%s'; expected unique names", d.name);
    const hw_node *jn = hw_node_get(m, "joint"), *an = hw_node_get(m, "arms");
    if ((jn != NULL) == (an != NULL))
        return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                              "SEC '%s': expected exactly one of 'joint' (monoarticular, with 'sign') "
                              "or 'arms' (biarticular map joint: moment arm in m)",
                              d.name);
    if (jn) {
        if ((st = hw_skeleton_joint_ref(s, m, "joint", &d.body[0], err, n)))
            return st;
        double sg = 1.0;
        if ((st = hw_node_double(m, "sign", &sg, err, n)))
            return st;
        if (sg != 1.0 && sg != -1.0)
            return hw_node_errorf(hw_node_get(m, "sign"), err, n, HW_ERR_INVALID,
                                  "SEC '%s': sign %g; expected +1 or -1", d.name, sg);
        d.nj = 1;
        d.R[0] = sg;
        int have = 0;
        if ((st = rotary_stiffness(m, &d.k, &have, err, n)))
            return st;
        if (!have)
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "SEC '%s' is missing 'stiffness' (N·m/rad) or 'stiffness_per_deg'",
                                  d.name);
    } else {
        if (hw_node_get(m, "sign"))
            return hw_node_errorf(hw_node_get(m, "sign"), err, n, HW_ERR_PARSE,
                                  "SEC '%s': 'sign' is for monoarticular SECs; the signs of 'arms' "
                                  "give the direction",
                                  d.name);
        if ((st = hw_node_expect(an, HW_NODE_MAP, "'arms' (joint: moment arm in m)", err, n)))
            return st;
        int na = hw_node_size(an);
        if (na < 1 || na > HW_SEC_MAX_JOINTS)
            return hw_node_errorf(an, err, n, HW_ERR_INVALID,
                                  "SEC '%s': %d arms; expected 1 or %d joints", d.name, na,
                                  HW_SEC_MAX_JOINTS);
        for (int i = 0; i < na; i++) {
            const char *jname = hw_node_key_at(an, i);
            int b = -1;
            if ((st = hw_skeleton_joint_named(s, hw_node_at(an, i), jname, &b, err, n)))
                return st;
            for (int q = 0; q < i; q++)
                if (d.body[q] == b)
                    return hw_node_errorf(hw_node_at(an, i), err, n, HW_ERR_INVALID,
                                          "SEC '%s': joint '%s' listed twice", d.name, jname);
            if ((st = hw_node_as_double(hw_node_at(an, i), &d.R[i], err, n)))
                return st;
            if (d.R[i] == 0.0)
                return hw_node_errorf(hw_node_at(an, i), err, n, HW_ERR_INVALID,
                                      "SEC '%s': arm of '%s' is 0; expected a signed arm in m",
                                      d.name, jname);
            d.body[i] = b;
        }
        d.nj = na;
        if (hw_node_get(m, "stiffness_per_deg"))
            return hw_node_errorf(hw_node_get(m, "stiffness_per_deg"), err, n, HW_ERR_PARSE,
                                  "SEC '%s' is linear; expected 'stiffness' in N/m", d.name);
        if ((st = hw_node_double(m, "stiffness", &d.k, err, n)))
            return st;
        if ((st = must_be_positive(m, "stiffness", d.k, "N/m", err, n)))
            return st;
    }
    set->sec[set->n++] = d;
    return 0;
}

static int read_junction(hw_sec_set *set, const hw_node *m, const hw_skeleton *s,
                         const struct hw_muscle_set *muscles, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "an achilles entry", err, n)))
        return st;
    if ((st = hw_node_check_keys(m, ach_keys, "an achilles entry", err, n)))
        return st;
    if (set->nj >= HW_MAX_JUNCTIONS)
        return hw_node_errorf(m, err, n, HW_ERR_LIMIT, "too many achilles entries; expected at most %d",
                              HW_MAX_JUNCTIONS);
    hw_junction_def j;
    memset(&j, 0, sizeof j);
    j.muscle = -1;
    j.sec = -1;
    if ((st = read_name(m, "name", j.name, err, n)))
        return st;
    if (hw_junction_index(set, j.name) >= 0)
        return hw_node_errorf(hw_node_get(m, "name"), err, n, HW_ERR_INVALID,
                              "duplicate achilles name '%s'; expected unique names", j.name);
    if ((st = hw_skeleton_joint_ref(s, m, "ankle", &j.ankle_body, err, n)))
        return st;
    if ((st = hw_node_double(m, "arm", &j.r_ankle, err, n)))
        return st;
    if ((st = must_be_positive(m, "arm", j.r_ankle, "m", err, n)))
        return st;
    /* stiffness and rest length */
    int have_rest = hw_node_get(m, "rest_length") != NULL;
    if (have_rest) {
        if ((st = hw_node_double(m, "rest_length", &j.l_achilles, err, n)))
            return st;
        if ((st = must_be_positive(m, "rest_length", j.l_achilles, "m", err, n)))
            return st;
    }
    const hw_node *pn = hw_node_get(m, "participant");
    int nsrc = (hw_node_get(m, "stiffness") != NULL) + (hw_node_get(m, "youngs_modulus") != NULL) +
               (pn != NULL);
    if (nsrc != 1)
        return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                              "achilles '%s': expected exactly one of 'stiffness' (N/m), "
                              "'youngs_modulus' (Pa, with 'csa' m² and 'rest_length' m) or "
                              "'participant' {mass, height}",
                              j.name);
    if (hw_node_get(m, "stiffness")) {
        if ((st = hw_node_double(m, "stiffness", &j.k_achilles, err, n)))
            return st;
        if ((st = must_be_positive(m, "stiffness", j.k_achilles, "N/m", err, n)))
            return st;
    } else if (hw_node_get(m, "youngs_modulus")) {
        double Y, csa;
        if ((st = hw_node_double(m, "youngs_modulus", &Y, err, n)) ||
            (st = must_be_positive(m, "youngs_modulus", Y, "Pa", err, n)) ||
            (st = hw_node_double(m, "csa", &csa, err, n)) ||
            (st = must_be_positive(m, "csa", csa, "m²", err, n)))
            return st;
        if (!have_rest)
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "achilles '%s': 'youngs_modulus' needs 'rest_length' (m, Eq. 2.4)",
                                  j.name);
        j.k_achilles = hw_achilles_stiffness(Y, csa, j.l_achilles);
    } else {
        double mass, height, l;
        if ((st = hw_node_expect(pn, HW_NODE_MAP, "'participant' {mass, height}", err, n)) ||
            (st = hw_node_check_keys(pn, part_keys, "'participant'", err, n)) ||
            (st = hw_node_double(pn, "mass", &mass, err, n)) ||
            (st = must_be_positive(pn, "mass", mass, "kg", err, n)) ||
            (st = hw_node_double(pn, "height", &height, err, n)) ||
            (st = must_be_positive(pn, "height", height, "m", err, n)))
            return st;
        hw_achilles_scaled(mass, height, &j.k_achilles, &l);
        if (!have_rest)
            j.l_achilles = l;
    }
    if (!(j.l_achilles > 0.0))
        return hw_node_errorf(m, err, n, HW_ERR_PARSE, "achilles '%s' is missing 'rest_length' (m)",
                              j.name);
    /* AP muscle branch */
    const char *mname = NULL, *mode = NULL;
    if ((st = hw_node_string_opt(m, "muscle", &mname, err, n)) ||
        (st = hw_node_string_opt(m, "muscle_mode", &mode, err, n)))
        return st;
    j.muscle_kind = mname ? HW_JUNCTION_MUSCLE_CE : HW_JUNCTION_MUSCLE_NONE;
    if (mode) {
        if (strcmp(mode, "ce") == 0)
            j.muscle_kind = HW_JUNCTION_MUSCLE_CE;
        else if (strcmp(mode, "force") == 0)
            j.muscle_kind = HW_JUNCTION_MUSCLE_FORCE;
        else if (strcmp(mode, "none") == 0)
            j.muscle_kind = HW_JUNCTION_MUSCLE_NONE;
        else
            return hw_node_errorf(hw_node_get(m, "muscle_mode"), err, n, HW_ERR_INVALID,
                                  "unknown muscle_mode '%s' (expected one of: ce, force, none)", mode);
    }
    const hw_muscle_def *md = NULL;
    if (mname && muscles) {
        j.muscle = hw_muscle_index(muscles, mname);
        if (j.muscle < 0)
            return hw_node_errorf(hw_node_get(m, "muscle"), err, n, HW_ERR_NOTFOUND,
                                  "achilles '%s': unknown muscle '%s'; expected a name from "
                                  "'muscles:'",
                                  j.name, mname);
        md = &muscles->m[j.muscle];
    }
    int have_kse = hw_node_get(m, "k_se") != NULL, have_sl = hw_node_get(m, "l_slack") != NULL;
    if (have_kse && ((st = hw_node_double(m, "k_se", &j.k_se, err, n)) ||
                     (st = must_be_positive(m, "k_se", j.k_se, "N/m", err, n))))
        return st;
    if (have_sl && ((st = hw_node_double(m, "l_slack", &j.l_slack, err, n)) ||
                    (st = must_be_positive(m, "l_slack", j.l_slack, "m", err, n))))
        return st;
    if ((st = hw_node_angle_opt(m, "ref_angle", &j.theta_ref, err, n)))
        return st;
    if (j.muscle_kind == HW_JUNCTION_MUSCLE_CE) {
        if (md && (!have_kse || !have_sl)) {
            if (md->p.se_kind != HW_SE_LINEAR)
                return hw_node_errorf(hw_node_get(m, "muscle"), err, n, HW_ERR_INVALID,
                                      "achilles '%s': muscle '%s' has a quadratic series element; "
                                      "expected series: linear (or muscle_mode: force)",
                                      j.name, mname);
            if (!have_kse)
                j.k_se = md->p.k_se;
            if (!have_sl)
                j.l_slack = md->p.l_slack;
        }
        if (!(j.k_se > 0.0) || !(j.l_slack > 0.0))
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "achilles '%s': muscle_mode ce needs the AP series element: "
                                  "'k_se' (N/m) and 'l_slack' (m), or a linear-series 'muscle'",
                                  j.name);
        if (hw_node_get(m, "path_ref")) {
            if ((st = hw_node_double(m, "path_ref", &j.path_ref, err, n)) ||
                (st = must_be_positive(m, "path_ref", j.path_ref, "m", err, n)))
                return st;
        } else if (md) {
            j.path_ref = j.l_achilles + md->p.l_opt + j.l_slack;
            j.path_ref_auto = 1;
        } else {
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "achilles '%s': muscle_mode ce without a known muscle needs "
                                  "'path_ref' (m)",
                                  j.name);
        }
    } else if (hw_node_get(m, "path_ref")) {
        if ((st = hw_node_double(m, "path_ref", &j.path_ref, err, n)))
            return st;
    }
    /* gastrocnemius SEC */
    const char *sname = NULL;
    if ((st = hw_node_string_opt(m, "sec", &sname, err, n)))
        return st;
    if (sname) {
        j.sec = hw_sec_index(set, sname);
        const hw_node *sn = hw_node_get(m, "sec");
        if (j.sec < 0)
            return hw_node_errorf(sn, err, n, HW_ERR_NOTFOUND,
                                  "achilles '%s': unknown SEC '%s'; expected a name from 'secs:'",
                                  j.name, sname);
        hw_sec_def *sd = &set->sec[j.sec];
        if (sd->junction >= 0)
            return hw_node_errorf(sn, err, n, HW_ERR_INVALID,
                                  "SEC '%s' is already attached to achilles '%s'; expected one "
                                  "junction per SEC",
                                  sname, set->junction[sd->junction].name);
        int ia = -1;
        for (int q = 0; q < sd->nj; q++)
            if (sd->body[q] == j.ankle_body)
                ia = q;
        if (ia < 0 || sd->nj != 2 || fabs(sd->R[ia] - j.r_ankle) > 1e-12 * j.r_ankle)
            return hw_node_errorf(sn, err, n, HW_ERR_INVALID,
                                  "SEC '%s' on achilles '%s' must be biarticular and list '%s' with "
                                  "arm %g m (the Achilles heel arm)",
                                  sname, j.name, s->body[j.ankle_body].joint_name, j.r_ankle);
        sd->junction = set->nj;
    }
    set->junction[set->nj++] = j;
    return 0;
}

static int add_spring(hw_sec_set *set, const hw_node *at, const hw_spring_def *d, char *err, size_t n)
{
    if (set->ns >= HW_MAX_SPRINGS)
        return hw_node_errorf(at, err, n, HW_ERR_LIMIT,
                              "too many ligaments/joint limits; expected at most %d", HW_MAX_SPRINGS);
    if (hw_spring_index(set, d->name) >= 0)
        return hw_node_errorf(at, err, n, HW_ERR_INVALID,
                              "duplicate spring name '%s'; expected unique names", d->name);
    set->spring[set->ns++] = *d;
    return 0;
}

static int read_ligament(hw_sec_set *set, const hw_node *m, const hw_skeleton *s, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "a ligament entry", err, n)) ||
        (st = hw_node_check_keys(m, lig_keys, "a ligament entry", err, n)))
        return st;
    hw_spring_def d;
    memset(&d, 0, sizeof d);
    d.kind = HW_SPRING_LIGAMENT;
    if ((st = read_name(m, "name", d.name, err, n)) ||
        (st = hw_skeleton_joint_ref(s, m, "joint", &d.body, err, n)))
        return st;
    if (!hw_node_get(m, "angle") && !hw_node_get(m, "angle_deg"))
        return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                              "ligament '%s' is missing its engagement angle ('angle' rad or "
                              "'angle_deg')",
                              d.name);
    if ((st = hw_node_angle_opt(m, "angle", &d.bound, err, n)))
        return st;
    const char *side = NULL;
    if ((st = hw_node_string(m, "side", &side, err, n)))
        return st;
    if (strcmp(side, "above") == 0)
        d.side = 1;
    else if (strcmp(side, "below") == 0)
        d.side = -1;
    else
        return hw_node_errorf(hw_node_get(m, "side"), err, n, HW_ERR_INVALID,
                              "unknown side '%s' (expected one of: above, below)", side);
    int have = 0;
    if ((st = rotary_stiffness(m, &d.k, &have, err, n)))
        return st;
    if (!have)
        return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                              "ligament '%s' is missing 'stiffness' (N·m/rad) or 'stiffness_per_deg'",
                              d.name);
    return add_spring(set, m, &d, err, n);
}

/* Limit constants from a map (defaults or entry): stiffness and relaxation speed, if present. */
static int limit_consts(const hw_node *m, double *k, double *v, char *err, size_t n)
{
    int st, have = 0;
    if ((st = rotary_stiffness(m, k, &have, err, n)))
        return st;
    if ((st = hw_node_angle_opt(m, "relax_speed", v, err, n)))
        return st;
    const hw_node *r = hw_node_get(m, "relax_speed");
    if (!r)
        r = hw_node_get(m, "relax_speed_deg");
    if (r && !(*v > 0.0))
        return hw_node_errorf(r, err, n, HW_ERR_INVALID,
                              "relaxation speed must be > 0 (relax_speed rad/s or relax_speed_deg "
                              "deg/s), got %g rad/s",
                              *v);
    return 0;
}

static int read_limits(hw_sec_set *set, const hw_node *sec, const hw_skeleton *s, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(sec, HW_NODE_MAP, "'joint_limits' (defaults, list)", err, n)) ||
        (st = hw_node_check_keys(sec, lim_sec_keys, "'joint_limits'", err, n)))
        return st;
    double k = HW_GH2010_LIMIT_K, v = HW_GH2010_LIMIT_VRELAX;
    const hw_node *def = hw_node_get(sec, "defaults");
    if (def) {
        if ((st = hw_node_expect(def, HW_NODE_MAP, "'joint_limits.defaults'", err, n)) ||
            (st = hw_node_check_keys(def, lim_def_keys, "'joint_limits.defaults'", err, n)) ||
            (st = limit_consts(def, &k, &v, err, n)))
            return st;
    }
    const hw_node *list = hw_node_get(sec, "list");
    if (!list)
        return hw_node_errorf(sec, err, n, HW_ERR_PARSE, "'joint_limits' is missing 'list'");
    if ((st = hw_node_expect(list, HW_NODE_SEQ, "'joint_limits.list'", err, n)))
        return st;
    for (int i = 0; i < hw_node_size(list); i++) {
        const hw_node *m = hw_node_at(list, i);
        if ((st = hw_node_expect(m, HW_NODE_MAP, "a joint limit entry", err, n)) ||
            (st = hw_node_check_keys(m, lim_keys, "a joint limit entry", err, n)))
            return st;
        hw_spring_def d;
        memset(&d, 0, sizeof d);
        d.kind = HW_SPRING_LIMIT;
        d.k = k;
        d.v_relax = v;
        if ((st = hw_skeleton_joint_ref(s, m, "joint", &d.body, err, n)) ||
            (st = limit_consts(m, &d.k, &d.v_relax, err, n)))
            return st;
        double lo = NAN, hi = NAN;
        if ((st = hw_node_angle_opt(m, "min", &lo, err, n)) ||
            (st = hw_node_angle_opt(m, "max", &hi, err, n)))
            return st;
        if (isnan(lo) && isnan(hi))
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "joint limit on '%s': expected 'min'/'min_deg' and/or "
                                  "'max'/'max_deg'",
                                  s->body[d.body].joint_name);
        if (!isnan(lo) && !isnan(hi) && !(lo < hi))
            return hw_node_errorf(m, err, n, HW_ERR_INVALID,
                                  "joint limit on '%s': min %g deg >= max %g deg; expected min < max",
                                  s->body[d.body].joint_name, lo / HW_DEG, hi / HW_DEG);
        char base[HW_NAME_MAX];
        if (hw_node_get(m, "name")) {
            if ((st = read_name(m, "name", base, err, n)))
                return st;
        } else {
            snprintf(base, sizeof base, "%s", s->body[d.body].joint_name);
        }
        if (!isnan(lo)) {
            hw_spring_def e = d;
            e.bound = lo;
            e.side = -1;
            snprintf(e.name, sizeof e.name, "%.*s_min", HW_NAME_MAX - 5, base);
            if ((st = add_spring(set, m, &e, err, n)))
                return st;
        }
        if (!isnan(hi)) {
            hw_spring_def e = d;
            e.bound = hi;
            e.side = 1;
            snprintf(e.name, sizeof e.name, "%.*s_max", HW_NAME_MAX - 5, base);
            if ((st = add_spring(set, m, &e, err, n)))
                return st;
        }
    }
    return 0;
}

static int read_seq(const hw_node *root, const char *key, const hw_node **out, char *err, size_t n)
{
    *out = hw_node_get(root, key);
    if (!*out)
        return 0;
    char what[64];
    snprintf(what, sizeof what, "'%s'", key);
    return hw_node_expect(*out, HW_NODE_SEQ, what, err, n);
}

int hw_secs_from_doc(hw_sec_set *set, const hw_doc *doc, const hw_skeleton *s,
                     const struct hw_muscle_set *muscles, char *err, size_t n)
{
    memset(set, 0, sizeof *set);
    const hw_node *root = hw_doc_root(doc);
    if (!root || hw_node_kind_of(root) != HW_NODE_MAP)
        return hw_errorf(err, n, HW_ERR_PARSE, "%s: the model file must be a mapping",
                         hw_doc_name(doc));
    int st;
    const hw_node *secs, *ach, *lig, *spr;
    if ((st = read_seq(root, "secs", &secs, err, n)) || (st = read_seq(root, "achilles", &ach, err, n)) ||
        (st = read_seq(root, "ligaments", &lig, err, n)) ||
        (st = read_seq(root, "springs", &spr, err, n)))
        return st;
    if (lig && spr)
        return hw_node_errorf(spr, err, n, HW_ERR_PARSE,
                              "both 'ligaments' and 'springs' given; expected one (they are aliases)");
    if (!lig)
        lig = spr;
    for (int i = 0; secs && i < hw_node_size(secs); i++)
        if ((st = read_sec(set, hw_node_at(secs, i), s, err, n)))
            return st;
    for (int i = 0; ach && i < hw_node_size(ach); i++)
        if ((st = read_junction(set, hw_node_at(ach, i), s, muscles, err, n)))
            return st;
    for (int i = 0; lig && i < hw_node_size(lig); i++)
        if ((st = read_ligament(set, hw_node_at(lig, i), s, err, n)))
            return st;
    const hw_node *lim = hw_node_get(root, "joint_limits");
    if (lim && (st = read_limits(set, lim, s, err, n)))
        return st;
    return 0;
}

int hw_sec_index(const hw_sec_set *set, const char *name)
{
    for (int i = 0; i < set->n; i++)
        if (strcmp(set->sec[i].name, name) == 0)
            return i;
    return -1;
}

int hw_junction_index(const hw_sec_set *set, const char *name)
{
    for (int i = 0; i < set->nj; i++)
        if (strcmp(set->junction[i].name, name) == 0)
            return i;
    return -1;
}

int hw_spring_index(const hw_sec_set *set, const char *name)
{
    for (int i = 0; i < set->ns; i++)
        if (strcmp(set->spring[i].name, name) == 0)
            return i;
    return -1;
}
