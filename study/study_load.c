/* hillwalk — reading and checking a study file.
 *
 * Study file (YAML; paths relative to the study file's folder; every key but model, parameters and
 * objectives optional; unknown keys are errors):
 *   base: endo2012_ch3.yaml                  a variant of another study file (study_derive.c):
 *                                            the base's entries with this file's over them whole,
 *                                            but parameters: amended by name (an entry naming a
 *                                            base parameter sets the fields it writes, in place;
 *                                            others appended) after remove_parameters: [NAME, ...];
 *                                            an entry written as null (params: ~) removes the
 *                                            base's; each path relative to the file that writes it
 *   name: gh2010_reflex                      default: the file name without folder and extension
 *                                            (never the base's)
 *   description: "..."                       free text
 *   model: ../models/gh2010.yaml             walker model file
 *   params: ../params/x.yaml                 base params file applied before the free parameters,
 *                                            its values written for the model file's own body
 *                                            (scaled for a participant, as the starts are)
 *   reference: ../reference/winter1991_normal.csv   reference curves for R (default
 *                                            data/reference/winter1991_normal.csv, relative to the
 *                                            working directory; `optimize --ref` overrides)
 *   duration: 20                             s per evaluation (default: the model's run.duration)
 *   leg_length: 1.0                          m, normalises the fall progress D (default: the hip's
 *                                            height above the feet with every joint at 0)
 *   parameters:                              the free parameters (1..64)
 *     - {name: controllers.terms.sol_kf.kp, lower: 0.96, upper: 1.44, start: 1.2}
 *     - {name: muscles.list.SOL_l.Fmax, lower: 20, upper: 80, per_kg: true}  bounds, start × mass
 *   objectives: [cot_metab, one_minus_mean_R]   1..4 of cot_metab, one_minus_mean_R, cot_mech,
 *                                            one_minus_mean_R_moment, one_minus_R_hip,
 *                                            one_minus_R_knee, one_minus_R_ankle, one_minus_min_R
 *                                            (one joint's angle R; the least of the three)
 *   hypervolume_ref: [1.0, 1.0]              one per objective (default 1 each)
 *   speed_window: [1.2, 1.35]                m/s, or `none`
 *   falls: {base: 10, scale: 10, min_progress: 0.1, min_strides: 10}   a fall's violation
 *                                            base + scale / max(D + N, min_progress); a completed
 *                                            run with fewer than min_strides complete strides does
 *                                            not walk (study.h; default one stride per 2 s of the
 *                                            duration, at least 1)
 *   population: 100                          even, >= 4
 *   generations: 200                         >= 1
 *   seed: 1                                  0 .. 2^63 - 1
 *   crossover: {probability: 0.9, eta: 15}   SBX
 *   mutation: {probability: 0.05, eta: 20}   polynomial; probability absent: 1 / (number of parameters)
 *   seeding: {fraction: 0.1, spread: 0.05}   share of the initial population seeded at the starts
 *                                            (the first exactly, the others scattered uniformly by
 *                                            ± spread of each range; a parameter without start is
 *                                            drawn uniformly); the rest uniform in the bounds;
 *            {..., starts: PARAMS}           the starts of the parameters a params file names
 *                                            (relative to the study file) are its values, as the
 *                                            participant's model holds them (hw_study_set_starts:
 *                                            exact, where `start:` × per_kg may differ by an ulp;
 *                                            for a participant scaled as the model scales, a seed
 *                                            outside its bounds put on the bound);
 *                                            `optimize --starts PARAMS` replaces them again
 *   cot_band: [0.19, 0.28]                   human net metabolic COT band: the optimum is the best-R
 *                                            walker inside it (ARCHITECTURE.md, "The Chapter 3 study")
 *   constraints: {limit_work_max: 10}        J per stride the soft joint limits of both legs may
 *                                            absorb (over the analysed strides), or per joint
 *                                            {limit_work_max: {knee: 5, hip: 2}} (the leg absorbing
 *                                            more); each bound > 0; a walker above one is infeasible
 *                                            by Σ (W − bound) / bound (study.h, v_limit)
 *   constraints: {angle_min: {joint: knee, from: 15, to: 50, deg: 0}}   the right leg's mean-cycle
 *                                            angle (hip/knee flexion, ankle dorsiflexion, deg) must
 *                                            stay >= deg over the cycle points from..to (% of the
 *                                            cycle, 0..100); below it a walker is infeasible by
 *                                            (deg − least angle) / 10 (added to v_limit); with
 *                                            limit_work_max or alone
 *   constraints: {angle_max: {joint: ankle, from: 30, to: 55, deg: 12}}   the upper bound of the
 *                                            same kind: above it a walker is infeasible by
 *                                            (largest angle − deg) / 10 (added to v_limit); with
 *                                            the others or alone
 *   robust: {trials: 8, scale: [1.0e-13, 1.0e-9, 1.0e-6], candidates: 100}   the optimum must be
 *                                            robust (study.h): the first candidate in the order
 *                                            of preference whose `trials` perturbed copies at each
 *                                            scale (every free parameter × (1 ± scale),
 *                                            study/robust.h) all walk the duration in the speed
 *                                            window; trials 1..1000 (0: off), 1..4 scales, each
 *                                            0 < scale < 1, candidates 1..100000 (default 100);
 *                                            not part of the run's identity
 * A parameter's name is a params key (model/walker.h, hw_walker_set_param); run.* and integrator.*
 * keys are not accepted (they change how a walker is simulated, not the walker). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/doc.h"
#include "study/internal.h"
#include "study/study.h"

static const char *const obj_names[HW_STUDY_NOBJ_KINDS] = {
    "cot_metab",       "one_minus_mean_R",  "cot_mech",          "one_minus_mean_R_moment",
    "one_minus_R_hip", "one_minus_R_knee",  "one_minus_R_ankle", "one_minus_min_R"};
#define OBJ_LIST "cot_metab, one_minus_mean_R, cot_mech, one_minus_mean_R_moment, one_minus_R_hip, " \
                 "one_minus_R_knee, one_minus_R_ankle or one_minus_min_R"

const char *hw_study_obj_name(int obj)
{
    return obj >= 0 && obj < HW_STUDY_NOBJ_KINDS ? obj_names[obj] : NULL;
}

void hw_study_denormalise(const hw_study *s, const double *u, double *x)
{
    for (int i = 0; i < s->nvar; i++)
        x[i] = s->var[i].lo + u[i] * (s->var[i].hi - s->var[i].lo);
}

/* The path at root[key], relative to the file that writes it (a derived study's base writes
 * its own entries), into out[on]; unchanged if absent. */
static int read_path(const hw_node *root, const char *key, char *out, size_t on, char *err,
                     size_t n)
{
    const char *p = NULL;
    int st = hw_node_string_opt(root, key, &p, err, n);
    if (st || !p)
        return st;
    if (p[0] == '\0' || hw_study_resolve(out, on, hw_node_file(hw_node_get(root, key)), p) != 0)
        return hw_node_errorf(hw_node_get(root, key), err, n, HW_ERR_INVALID,
                              "%s: '%s' (expected a file path shorter than %zu characters)", key, p,
                              on);
    return 0;
}

/* A number pair [a, b] with lo <= a <= b (strictly a < b if strict). */
static int read_pair(const hw_node *root, const char *key, double lo, int strict, double *a,
                     double *b, char *err, size_t n)
{
    const hw_node *v = hw_node_get(root, key);
    if (!v)
        return 0;
    double p[2];
    int got = 0, st = hw_node_doubles(root, key, p, 2, 2, &got, err, n);
    if (st)
        return st;
    if (!(p[0] >= lo) || (strict ? !(p[0] < p[1]) : !(p[0] <= p[1])))
        return hw_node_errorf(v, err, n, HW_ERR_INVALID, "%s: [%g, %g] (expected %g <= low %s high)",
                              key, p[0], p[1], lo, strict ? "<" : "<=");
    *a = p[0];
    *b = p[1];
    return 0;
}

/* A number in [lo, hi] at map[key] (left unchanged if absent). */
static int read_range(const hw_node *map, const char *key, const char *what, double lo, double hi,
                      double *out, char *err, size_t n)
{
    double v = *out;
    int st = hw_node_double_opt(map, key, &v, err, n);
    if (st)
        return st;
    if (hw_node_get(map, key) && !(v >= lo && v <= hi))
        return hw_node_errorf(hw_node_get(map, key), err, n, HW_ERR_INVALID,
                              "%s %g (expected %g <= %s <= %g)", what, v, lo, key, hi);
    *out = v;
    return 0;
}

static int read_bool(const hw_node *map, const char *key, int *out, char *err, size_t n)
{
    const hw_node *v = hw_node_get(map, key);
    if (!v)
        return 0;
    const char *t = hw_node_scalar(v);
    if (t && (strcmp(t, "true") == 0 || strcmp(t, "1") == 0))
        *out = 1;
    else if (t && (strcmp(t, "false") == 0 || strcmp(t, "0") == 0))
        *out = 0;
    else
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "%s: '%s' (expected true or false)", key,
                              t ? t : "(not a scalar)");
    return 0;
}

static int read_var(hw_study *s, const hw_node *e, char *err, size_t n)
{
    static const char *const keys[] = {"name", "lower", "upper", "start", "per_kg", NULL};
    int st;
    if ((st = hw_node_expect(e, HW_NODE_MAP, "a parameter entry", err, n)) ||
        (st = hw_node_check_keys(e, keys, "a parameter entry", err, n)))
        return st;
    if (s->nvar >= HW_STUDY_MAX_VARS)
        return hw_node_errorf(e, err, n, HW_ERR_LIMIT, "more than %d free parameters",
                              HW_STUDY_MAX_VARS);
    hw_study_var *v = &s->var[s->nvar];
    memset(v, 0, sizeof *v);
    v->line = hw_node_line(e);
    v->file = hw_study_file_index(s->file, s->nfile, hw_node_file(e));
    const char *name = NULL;
    if ((st = hw_node_string(e, "name", &name, err, n)))
        return st;
    if (strlen(name) >= sizeof v->key || name[0] == '\0')
        return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                              "parameter name '%s' (expected 1..%zu characters)", name,
                              sizeof v->key - 1);
    if (strpbrk(name, ", \t\"'") != NULL)
        return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                              "parameter name '%s' (expected a params key without commas, blanks "
                              "or quotes)", name);
    if (strncmp(name, "run.", 4) == 0 || strncmp(name, "integrator.", 11) == 0)
        return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                              "parameter '%s': run.* and integrator.* settings cannot be free "
                              "(expected a walker parameter: controllers.terms.<term>.<key>, "
                              "muscles.list.<muscle>.<key>, secs.<clutch>.stiffness, ...)", name);
    snprintf(v->key, sizeof v->key, "%s", name);
    for (int i = 0; i < s->nvar; i++)
        if (strcmp(s->var[i].key, v->key) == 0) {
            char at[HW_STUDY_PATH + 16] = "";
            if (s->var[i].file != v->file)
                snprintf(at, sizeof at, "%s:", s->file[s->var[i].file]);
            return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                                  "parameter '%s' is already free (%s%s%d); expected each name once",
                                  name, at, at[0] ? "" : "line ", s->var[i].line);
        }
    if ((st = hw_node_double(e, "lower", &v->lower, err, n)) ||
        (st = hw_node_double(e, "upper", &v->upper, err, n)) ||
        (st = read_bool(e, "per_kg", &v->per_kg, err, n)))
        return st;
    if (hw_node_get(e, "start")) {
        if ((st = hw_node_double(e, "start", &v->start, err, n)))
            return st;
        v->has_start = 1;
    }
    if (!(v->lower <= v->upper))
        return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                              "parameter '%s': lower %g > upper %g (expected lower <= upper)", name,
                              v->lower, v->upper);
    if (v->has_start && !(v->start >= v->lower && v->start <= v->upper)) {
        /* a derived entry that moves the bounds past its base's start: at the derived entry */
        const hw_node *sn = hw_node_get(e, "start");
        char from[HW_STUDY_PATH + 48] = "";
        if (strcmp(hw_node_file(sn), hw_node_file(e)) != 0)
            snprintf(from, sizeof from, " (the start of %s:%d)", hw_node_file(sn),
                     hw_node_line(sn));
        return hw_node_errorf(from[0] ? e : sn, err, n, HW_ERR_INVALID,
                              "parameter '%s': start %g%s outside its bounds [%g, %g]", name,
                              v->start, from, v->lower, v->upper);
    }
    s->nvar++;
    return 0;
}

static int read_objectives(hw_study *s, const hw_node *root, char *err, size_t n)
{
    const hw_node *o = hw_node_get(root, "objectives");
    if (!o)
        return hw_node_errorf(root, err, n, HW_ERR_PARSE,
                              "missing 'objectives' (expected a list of 1..%d of: " OBJ_LIST ")",
                              HW_STUDY_MAX_OBJ);
    int st = hw_node_expect(o, HW_NODE_SEQ, "objectives", err, n);
    if (st)
        return st;
    if (hw_node_size(o) < 1 || hw_node_size(o) > HW_STUDY_MAX_OBJ)
        return hw_node_errorf(o, err, n, HW_ERR_INVALID, "objectives: %d given (expected 1..%d)",
                              hw_node_size(o), HW_STUDY_MAX_OBJ);
    for (int i = 0; i < hw_node_size(o); i++) {
        const hw_node *e = hw_node_at(o, i);
        const char *t = hw_node_scalar(e);
        int k = 0;
        while (k < HW_STUDY_NOBJ_KINDS && !(t && strcmp(t, obj_names[k]) == 0))
            k++;
        if (k == HW_STUDY_NOBJ_KINDS)
            return hw_node_errorf(e, err, n, HW_ERR_NOTFOUND,
                                  "unknown objective '%s' (expected " OBJ_LIST ")",
                                  t ? t : "(not a name)");
        for (int j = 0; j < s->nobj; j++)
            if (s->obj[j] == k)
                return hw_node_errorf(e, err, n, HW_ERR_INVALID,
                                      "objective '%s' given twice (expected each once)", t);
        s->obj[s->nobj++] = k;
    }
    for (int j = 0; j < s->nobj; j++)
        s->hv_ref[j] = 1.0;
    const hw_node *hv = hw_node_get(root, "hypervolume_ref");
    if (hv) {
        int got = 0;
        if ((st = hw_node_doubles(root, "hypervolume_ref", s->hv_ref, s->nobj, s->nobj, &got, err,
                                  n)))
            return st;
    }
    return 0;
}

static int read_sub(const hw_node *root, const char *key, const char *const *keys, const hw_node **m,
                    char *err, size_t n)
{
    *m = hw_node_get(root, key);
    int st = 0;
    if (*m && ((st = hw_node_expect(*m, HW_NODE_MAP, key, err, n)) ||
               (st = hw_node_check_keys(*m, keys, key, err, n))))
        return st;
    return 0;
}

static int read_settings(hw_study *s, const hw_node *root, char *err, size_t n)
{
    static const char *const fall_keys[] = {"base", "scale", "min_progress", "min_strides", NULL};
    static const char *const op_keys[] = {"probability", "eta", NULL};
    static const char *const seed_keys[] = {"fraction", "spread", "starts", NULL};
    static const char *const rob_keys[] = {"trials", "scale", "candidates", NULL};
    int st;
    const hw_node *sw = hw_node_get(root, "speed_window");
    if (sw && hw_node_scalar(sw) && strcmp(hw_node_scalar(sw), "none") == 0)
        s->speed_on = 0;
    else if ((st = read_pair(root, "speed_window", 0.0, 0, &s->speed_lo, &s->speed_hi, err, n)))
        return st;
    if ((st = read_pair(root, "cot_band", 0.0, 1, &s->cot_lo, &s->cot_hi, err, n)))
        return st;
    const hw_node *m;
    if ((st = read_sub(root, "falls", fall_keys, &m, err, n)))
        return st;
    if (m && ((st = read_range(m, "base", "falls:", 1e-9, 1e12, &s->fall_base, err, n)) ||
              (st = read_range(m, "scale", "falls:", 0.0, 1e12, &s->fall_scale, err, n)) ||
              (st = read_range(m, "min_progress", "falls:", 1e-9, 1e12, &s->fall_min_progress, err,
                               n)) ||
              (st = hw_node_int_opt(m, "min_strides", &s->min_strides, err, n))))
        return st;
    if (m && (s->min_strides < 0 || s->min_strides > 100000))
        return hw_node_errorf(hw_node_get(m, "min_strides"), err, n, HW_ERR_INVALID,
                              "falls: min_strides %d (expected 1 .. 100000, or 0 for one per 2 s "
                              "of the duration)", s->min_strides);
    if ((st = read_sub(root, "crossover", op_keys, &m, err, n)))
        return st;
    if (m && ((st = read_range(m, "probability", "crossover:", 0.0, 1.0, &s->pc, err, n)) ||
              (st = read_range(m, "eta", "crossover:", 0.0, 1e6, &s->eta_c, err, n))))
        return st;
    if ((st = read_sub(root, "mutation", op_keys, &m, err, n)))
        return st;
    if (m && ((st = read_range(m, "probability", "mutation:", 0.0, 1.0, &s->pm, err, n)) ||
              (st = read_range(m, "eta", "mutation:", 0.0, 1e6, &s->eta_m, err, n))))
        return st;
    if ((st = read_sub(root, "seeding", seed_keys, &m, err, n)))
        return st;
    if (m && ((st = read_range(m, "fraction", "seeding:", 0.0, 1.0, &s->seed_fraction, err, n)) ||
              (st = read_range(m, "spread", "seeding:", 0.0, 1.0, &s->seed_spread, err, n)) ||
              (st = read_path(m, "starts", s->seed_starts, sizeof s->seed_starts, err, n))))
        return st;
    if ((st = read_sub(root, "robust", rob_keys, &m, err, n)))
        return st;
    if (m) {
        double tr = 8, cand = 100, sc[HW_STUDY_MAX_RSCALES];
        int nsc = 0;
        const hw_node *sn = hw_node_get(m, "scale");
        if ((st = read_range(m, "trials", "robust:", 0.0, 1000.0, &tr, err, n)) ||
            (st = read_range(m, "candidates", "robust:", 1.0, 100000.0, &cand, err, n)))
            return st;
        if (sn && hw_node_kind_of(sn) == HW_NODE_SEQ)
            st = hw_node_doubles(m, "scale", sc, -1, HW_STUDY_MAX_RSCALES, &nsc, err, n);
        else if (sn && (st = hw_node_double(m, "scale", &sc[0], err, n)) == 0)
            nsc = 1;
        if (st)
            return st;
        if (tr != floor(tr) || cand != floor(cand))
            return hw_node_errorf(m, err, n, HW_ERR_INVALID, "robust: trials %g, candidates %g "
                                  "(expected whole numbers)", tr, cand);
        if ((!sn || nsc == 0) && tr > 0)
            return hw_node_errorf(m, err, n, HW_ERR_PARSE, "robust: missing 'scale' (expected the "
                                  "relative size of the perturbations, 0 < scale < 1)");
        for (int k = 0; tr > 0 && k < nsc; k++)
            if (!(sc[k] > 0.0 && sc[k] < 1.0))
                return hw_node_errorf(sn, err, n, HW_ERR_INVALID, "robust: scale %g (expected 0 < "
                                      "scale < 1)", sc[k]);
        s->robust_trials = (int)tr;
        s->robust_nscales = tr > 0 ? nsc : 0;
        for (int k = 0; k < s->robust_nscales; k++)
            s->robust_scale[k] = sc[k];
        s->robust_candidates = (int)cand;
    }
    if ((st = hw_node_int_opt(root, "population", &s->pop, err, n)) ||
        (st = hw_node_int_opt(root, "generations", &s->generations, err, n)))
        return st;
    if (s->pop < 4 || s->pop % 2 != 0 || s->pop > 100000)
        return hw_node_errorf(hw_node_get(root, "population"), err, n, HW_ERR_INVALID,
                              "population %d (expected an even number, 4 .. 100000)", s->pop);
    if (s->generations < 1 || s->generations > 1000000)
        return hw_node_errorf(hw_node_get(root, "generations"), err, n, HW_ERR_INVALID,
                              "generations %d (expected 1 .. 1000000)", s->generations);
    const hw_node *sd = hw_node_get(root, "seed");
    if (sd) {
        const char *t = hw_node_scalar(sd);
        char *end = NULL;
        errno = 0;
        unsigned long long v = t && t[0] >= '0' && t[0] <= '9' ? strtoull(t, &end, 10) : 0;
        if (!t || !end || *end != '\0' || errno != 0 || v > 0x7fffffffffffffffULL)
            return hw_node_errorf(sd, err, n, HW_ERR_PARSE,
                                  "seed '%s' (expected an integer 0 .. 2^63 - 1)", t ? t : "?");
        s->seed = (uint64_t)v;
    }
    if ((st = read_range(root, "duration", "duration", 1e-9, HW_WALKER_MAX_DURATION, &s->duration,
                         err, n)) ||
        (st = read_range(root, "leg_length", "leg_length", 1e-6, 1e3, &s->leg_length, err, n)))
        return st;
    return 0;
}

/* `constraints.angle_min` / `constraints.angle_max: {joint, from, to, deg}` (the header's schema)
 * into *joint, *from, *to, *deg; key names the constraint in messages. */
static int read_angle_bound(const hw_node *a, const char *key, int *joint, int *from_pc, int *to_pc,
                            double *deg_out, char *err, size_t n)
{
    static const char *const akeys[] = {"joint", "from", "to", "deg", NULL};
    static const char *const joints[] = {"hip", "knee", "ankle"};
    char what[64];
    snprintf(what, sizeof what, "constraints.%s", key);
    int st;
    if ((st = hw_node_expect(a, HW_NODE_MAP, what, err, n)) ||
        (st = hw_node_check_keys(a, akeys, what, err, n)))
        return st;
    for (int k = 0; k < 4; k++)
        if (!hw_node_get(a, akeys[k]))
            return hw_node_errorf(a, err, n, HW_ERR_PARSE, "%s: missing '%s' "
                                  "(expected {joint: hip|knee|ankle, from: %%, to: %%, deg: angle})",
                                  what, akeys[k]);
    const hw_node *jn = hw_node_get(a, "joint");
    const char *jt = hw_node_scalar(jn);
    *joint = -1;
    for (int j = 0; j < 3; j++)
        if (jt && strcmp(jt, joints[j]) == 0)
            *joint = j;
    if (*joint < 0)
        return hw_node_errorf(jn, err, n, HW_ERR_INVALID, "%s.joint: '%s' "
                              "(expected hip, knee or ankle)", what, jt ? jt : "(not a name)");
    double from = 0.0, to = 0.0, deg = 0.0;
    char pre[72];
    snprintf(pre, sizeof pre, "%s:", what);
    if ((st = read_range(a, "from", pre, 0.0, 100.0, &from, err, n)) ||
        (st = read_range(a, "to", pre, 0.0, 100.0, &to, err, n)) ||
        (st = read_range(a, "deg", pre, -180.0, 180.0, &deg, err, n)))
        return st;
    if (from != floor(from) || to != floor(to) || to < from)
        return hw_node_errorf(hw_node_get(a, "to"), err, n, HW_ERR_INVALID,
                              "%s: from %g, to %g (expected whole percent "
                              "points with from <= to)", what, from, to);
    *from_pc = (int)from;
    *to_pc = (int)to;
    *deg_out = deg;
    return 0;
}

/* `constraints:` (the header's schema): the soft-limit work bounds and the angle bound. */
static int read_constraints(hw_study *s, const hw_node *root, char *err, size_t n)
{
    static const char *const ckeys[] = {"limit_work_max", "angle_min", "angle_max", NULL};
    static const char *const jkeys[] = {"hip", "knee", "ankle", NULL};
    const hw_node *c;
    int st = read_sub(root, "constraints", ckeys, &c, err, n);
    if (st || !c)
        return st;
    const hw_node *v = hw_node_get(c, "limit_work_max"), *am = hw_node_get(c, "angle_min"),
                  *ax = hw_node_get(c, "angle_max");
    if (!v && !am && !ax)
        return hw_node_errorf(c, err, n, HW_ERR_PARSE, "constraints: empty (expected "
                              "limit_work_max: <J per stride> or {hip:, knee:, ankle:}, "
                              "angle_min or angle_max: {joint:, from:, to:, deg:})");
    if (am && (st = read_angle_bound(am, "angle_min", &s->ang_joint, &s->ang_from, &s->ang_to,
                                     &s->ang_min_deg, err, n)))
        return st;
    if (ax && (st = read_angle_bound(ax, "angle_max", &s->angx_joint, &s->angx_from, &s->angx_to,
                                     &s->ang_max_deg, err, n)))
        return st;
    s->lim_on |= am || ax;
    if (!v)
        return 0;
    if (hw_node_kind_of(v) == HW_NODE_MAP) {
        if ((st = hw_node_check_keys(v, jkeys, "constraints.limit_work_max", err, n)))
            return st;
        for (int j = 0; j < 3; j++)
            if ((st = read_range(v, jkeys[j], "constraints.limit_work_max:", 1e-9, 1e9,
                                 &s->lim_max[1 + j], err, n)))
                return st;
    } else if ((st = read_range(c, "limit_work_max", "constraints:", 1e-9, 1e9, &s->lim_max[0],
                                err, n)))
        return st;
    int any = 0;
    for (int k = 0; k < 4; k++)
        any |= s->lim_max[k] >= 0.0;
    s->lim_on |= any;
    if (!any)
        return hw_node_errorf(v, err, n, HW_ERR_PARSE, "constraints.limit_work_max: no bound "
                              "(expected a number of J per stride or {hip:, knee:, ankle:})");
    return 0;
}

static void study_defaults(hw_study *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->ref, sizeof s->ref, "data/reference/winter1991_normal.csv");
    s->speed_on = 1;
    s->speed_lo = 1.2;
    s->speed_hi = 1.35;
    s->fall_base = 10.0;
    s->fall_scale = 10.0;
    s->fall_min_progress = 0.1;
    s->pop = 100;
    s->generations = 200;
    s->seed = 1;
    s->pc = 0.9;
    s->eta_c = 15.0;
    s->pm = -1.0;
    s->eta_m = 20.0;
    s->seed_fraction = 0.1;
    s->seed_spread = 0.05;
    s->cot_lo = 0.19;
    s->cot_hi = 0.28;
    for (int k = 0; k < 4; k++)
        s->lim_max[k] = -1.0;
    s->ang_joint = -1;
    s->angx_joint = -1;
    s->robust_candidates = 100;
}

/* Load the model (and base params) and try every free parameter's bounds and start, each on a
 * fresh copy (as an evaluation applies them: some settings, e.g. a delay, add to the model). */
static int check_against_model(hw_study *s, char *err, size_t n)
{
    hw_walker_model *m = malloc(sizeof *m), *c = malloc(sizeof *c);
    if (!m || !c) {
        free(m);
        free(c);
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    }
    char msg[768];
    int st = hw_study_model_load(s, m, msg, sizeof msg);
    if (st) {
        hw_errorf(err, n, st, "%s: model: %s", s->path, msg);
        free(m);
        free(c);
        return st;
    }
    s->mass = m->mass;
    for (int i = 0; i < s->nvar && st == 0; i++) {
        hw_study_var *v = &s->var[i];
        double k = v->per_kg ? m->mass : 1.0;
        v->lo = v->lower * k;
        v->hi = v->upper * k;
        v->x0 = v->start * k;
        double tries[3] = {v->lo, v->hi, v->x0};
        for (int t = 0; t < (v->has_start ? 3 : 2) && st == 0; t++) {
            memcpy(c, m, sizeof *c);
            if ((st = hw_walker_set_param(c, v->key, tries[t], msg, sizeof msg)) != 0)
                hw_errorf(err, n, st, "%s:%d: parameter '%s' = %g (%s of %s): %s",
                          s->file[v->file], v->line, v->key, tries[t],
                          t == 0 ? "lower" : t == 1 ? "upper" : "start", s->model, msg);
        }
    }
    free(m);
    free(c);
    return st;
}

/* The names of a starts file's set: that are not free parameters of the study (a whole walker's
 * file, such as another study's optimal.yaml): each must hold the value the study's own model
 * (with its base params) gives it, read on both models as loaded for the study's participant (m:
 * the model with the starts file), so that the seeds are the walker the file describes.  0 or
 * HW_ERR_NOTFOUND / HW_ERR_INVALID with "file:line: ..." in err. */
static int check_fixed_starts(const hw_study *s, const hw_node *set, const hw_walker_model *m,
                              char *err, size_t n)
{
    const char *file = hw_node_file(set);
    hw_walker_model *m0 = malloc(sizeof *m0);
    if (!m0)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    char msg[768];
    int st = hw_study_model_load(s, m0, msg, sizeof msg);
    if (st)
        hw_errorf(err, n, st, "%s: model: %s", s->path, msg);
    for (int i = 0; st == 0 && i < hw_node_size(set); i++) {
        const char *key = hw_node_key_at(set, i);
        int j = 0;
        while (j < s->nvar && strcmp(s->var[j].key, key) != 0)
            j++;
        if (j < s->nvar || strncmp(key, "run.", 4) == 0)
            continue;
        double v, v0;
        int line = hw_node_key_line(set, i);
        if ((st = hw_walker_get_param(m, key, &v, msg, sizeof msg)) ||
            (st = hw_walker_get_param(m0, key, &v0, msg, sizeof msg))) {
            hw_errorf(err, n, HW_ERR_NOTFOUND,
                      "%s:%d: '%s' is not a parameter of the study %s, nor a value of its model "
                      "(%s); expected one of its %d parameters' names as the study file writes "
                      "them, e.g. '%s', or a model parameter", file, line, key, s->path, msg,
                      s->nvar, s->var[0].key);
            st = HW_ERR_NOTFOUND;
        } else if (memcmp(&v, &v0, sizeof v) != 0) {
            st = hw_errorf(err, n, HW_ERR_INVALID,
                           "%s:%d: '%s' = %.17g is not a parameter of the study %s, whose model%s%s "
                           "gives it %.17g; expected the study's value (the starts must be a walker "
                           "of this study) or one of its free parameters", file, line, key,
                           v, s->path, s->params[0] ? " with its base params " : "",
                           s->params[0] ? s->params : "", v0);
        }
    }
    free(m0);
    return st;
}

/* hw_study_set_starts; clip: a (scaled) value outside its bounds is put on the bound instead of
 * refused (the study file's own `seeding: {starts:}` for another participant). */
static int set_starts(hw_study *s, const char *params_path, int clip, char *err, size_t n)
{
    if (strlen(params_path) >= sizeof s->starts)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: path too long", params_path);
    hw_doc *doc = hw_doc_load(params_path, err, n);
    if (!doc)
        return HW_ERR_IO;
    hw_walker_model *m = NULL;
    int st = 0;
    double x0[HW_STUDY_MAX_VARS];
    int given[HW_STUDY_MAX_VARS] = {0}, has_fixed = 0;
    const hw_node *root = hw_doc_root(doc), *set = hw_node_get(root, "set");
    static const char *const top[] = {"set", NULL};
    if ((st = hw_node_expect(root, HW_NODE_MAP, "the starts file's top level", err, n)) ||
        (st = hw_node_check_keys(root, top, "the starts file", err, n)))
        goto done;
    if (!set) {
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE,
                            "starts file: missing 'set:' map of parameter: value");
        goto done;
    }
    if ((st = hw_node_expect(set, HW_NODE_MAP, "set", err, n)))
        goto done;
    for (int i = 0; i < hw_node_size(set); i++) {
        const char *key = hw_node_key_at(set, i);
        if (strncmp(key, "run.", 4) == 0)
            continue; /* how a walk is simulated (optimal.yaml's run.duration): the study's own */
        int j = 0;
        while (j < s->nvar && strcmp(s->var[j].key, key) != 0)
            j++;
        double v;
        if ((st = hw_node_as_double(hw_node_at(set, i), &v, err, n)))
            goto done;
        if (j < s->nvar)
            given[j] = hw_node_key_line(set, i);
        else
            has_fixed = 1;
    }
    /* the values as the participant's model holds them (the file read for the model's own body) */
    if (!(m = malloc(sizeof *m))) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        goto done;
    }
    char msg[1024];
    if ((st = hw_walker_model_load_as_base_params(m, s->model, params_path, s->p_mass, s->p_leg, msg,
                                                  sizeof msg))) {
        hw_errorf(err, n, st, "starts %s on the model %s: %s", params_path, s->model, msg);
        goto done;
    }
    if (has_fixed && (st = check_fixed_starts(s, set, m, err, n)))
        goto done;
    for (int j = 0; j < s->nvar; j++) {
        const hw_study_var *v = &s->var[j];
        if (!given[j])
            continue;
        if ((st = hw_walker_get_param(m, v->key, &x0[j], msg, sizeof msg))) {
            hw_errorf(err, n, st, "%s:%d: %s", params_path, given[j], msg);
            goto done;
        }
        if (clip && isfinite(x0[j]))
            x0[j] = x0[j] < v->lo ? v->lo : x0[j] > v->hi ? v->hi : x0[j];
        if (!(x0[j] >= v->lo && x0[j] <= v->hi)) {
            char who[96] = "";
            if (s->p_mass > 0)
                snprintf(who, sizeof who, " (for participant %d: %g kg, leg %g m)", s->participant,
                         s->p_mass, s->p_leg);
            st = hw_errorf(err, n, HW_ERR_INVALID,
                           "%s:%d: start '%s' = %.9g%s outside its bounds [%.9g, %.9g] (%s:%d); "
                           "expected a value inside them", params_path, given[j], v->key, x0[j],
                           who, v->lo, v->hi, s->file[v->file], v->line);
            goto done;
        }
    }
    for (int j = 0; j < s->nvar; j++)
        if (given[j]) {
            s->var[j].x0 = x0[j];
            s->var[j].has_start = 1;
        }
    snprintf(s->starts, sizeof s->starts, "%s", params_path);
done:
    free(m);
    hw_doc_destroy(&doc);
    return st;
}

int hw_study_set_starts(hw_study *s, const char *params_path, char *err, size_t n)
{
    return set_starts(s, params_path, 0, err, n);
}

int hw_study_model_load(const hw_study *s, hw_walker_model *m, char *err, size_t n)
{
    return hw_walker_model_load_as_base_params(m, s->model, s->params[0] ? s->params : NULL,
                                               s->p_mass, s->p_leg, err, n);
}

static int study_load(hw_study *s, const char *path, int id, double mass, double leg, char *err,
                      size_t n);

int hw_study_load(hw_study *s, const char *path, char *err, size_t n)
{
    return study_load(s, path, 0, 0.0, 0.0, err, n);
}

int hw_study_load_as(hw_study *s, const char *path, int id, double mass, double leg, char *err,
                     size_t n)
{
    return study_load(s, path, id, mass, leg, err, n);
}

static int study_load(hw_study *s, const char *path, int id, double mass, double leg, char *err,
                      size_t n)
{
    static const char *const keys[] = {
        "name", "description", "model", "params", "reference", "duration", "leg_length",
        "parameters", "objectives", "hypervolume_ref", "speed_window", "falls", "population",
        "generations", "seed", "crossover", "mutation", "seeding", "cot_band", "constraints",
        "robust", NULL};
    study_defaults(s);
    s->participant = id;
    s->p_mass = mass;
    s->p_leg = leg;
    if (strlen(path) >= sizeof s->path)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: path too long", path);
    snprintf(s->path, sizeof s->path, "%s", path);
    hw_doc *doc = NULL;
    int st = hw_study_doc_load(path, &doc, s->file, &s->nfile, err, n);
    if (st)
        return st;
    const hw_node *root = hw_doc_root(doc);
    if ((st = hw_node_expect(root, HW_NODE_MAP, "the study file's top level", err, n)) ||
        (st = hw_node_check_keys(root, keys, "a study file", err, n)))
        goto done;
    const char *name = NULL;
    if ((st = hw_node_string_opt(root, "name", &name, err, n)))
        goto done;
    if (name)
        snprintf(s->name, sizeof s->name, "%s", name);
    else {
        const char *b = strrchr(path, '/');
        b = b ? b + 1 : path;
        const char *dot = strrchr(b, '.');
        snprintf(s->name, sizeof s->name, "%.*s", dot && dot > b ? (int)(dot - b) : (int)strlen(b),
                 b);
    }
    if (!hw_node_get(root, "model")) {
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE, "missing 'model' (expected the walker "
                            "model file, relative to the study file)");
        goto done;
    }
    if ((st = read_path(root, "model", s->model, sizeof s->model, err, n)) ||
        (st = read_path(root, "params", s->params, sizeof s->params, err, n)) ||
        (st = read_path(root, "reference", s->ref, sizeof s->ref, err, n)))
        goto done;
    s->ref_given = hw_node_get(root, "reference") != NULL;
    const hw_node *ps = hw_node_get(root, "parameters");
    if (!ps) {
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE,
                            "missing 'parameters' (expected a list of {name, lower, upper})");
        goto done;
    }
    if ((st = hw_node_expect(ps, HW_NODE_SEQ, "parameters", err, n)))
        goto done;
    if (hw_node_size(ps) < 1) {
        st = hw_node_errorf(ps, err, n, HW_ERR_INVALID, "parameters: empty (expected 1..%d)",
                            HW_STUDY_MAX_VARS);
        goto done;
    }
    for (int i = 0; i < hw_node_size(ps); i++)
        if ((st = read_var(s, hw_node_at(ps, i), err, n)))
            goto done;
    if ((st = read_objectives(s, root, err, n)) || (st = read_settings(s, root, err, n)) ||
        (st = read_constraints(s, root, err, n)))
        goto done;
    if ((st = check_against_model(s, err, n)))
        goto done;
    if (s->seed_starts[0]) { /* seeding: {starts: PARAMS}, read once the bounds and the model are known */
        if ((st = set_starts(s, s->seed_starts, s->p_mass > 0.0, err, n))) {
            char why[1024];
            snprintf(why, sizeof why, "%s", err);
            st = hw_node_errorf(hw_node_get(hw_node_get(root, "seeding"), "starts"), err, n, st,
                                "seeding: starts: %s", why);
        }
    }
done:
    hw_doc_destroy(&doc);
    return st;
}
