/* The `muscles:` section of a model file (schema documented in data/models/gh2010_muscles.yaml).
 *
 *   muscles:
 *     metabolics: minetti            # minetti | umberger | bhargava (optional)
 *     defaults: { <muscle keys> }    # optional; any muscle key except name and joints
 *     list:
 *       - name: SOL_l
 *         Fmax: 4000                 # N
 *         l_opt: 0.04                # m
 *         v_max: 6                   # l_opt/s (positive)
 *         l_slack: 0.26              # m
 *         ...
 *         joints:
 *           - {joint: ankle_l, arm: cos, r: 0.05, phi_max: 110, phi_ref: 80, rho: 0.5, action: 1,
 *              phi_zero: 90, phi_sign: -1}   # angles in degrees
 *
 * Every error is "file:line: what is wrong, what was expected". */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "muscle/muscle.h"

static const char *const section_keys[] = {"metabolics", "defaults", "list", NULL};
static const char *const muscle_keys[] = {
    "name", "Fmax", "l_opt", "v_max", "l_slack", "w", "c", "N", "K", "series", "k_se", "eps_ref",
    "pe", "be", "tau", "s_min", "s_max", "a_pre", "slow_twitch", "mass", "torque_arm", "joints", NULL};
static const char *const joint_keys[] = {"joint", "arm", "r", "phi_max", "phi_ref", "rho",
                                         "action", "phi_zero", "phi_sign", NULL};

/* A number from the muscle map, else from defaults, else keep *out.  required: error if absent
 * from both. */
static int num(const hw_node *m, const hw_node *def, const char *key, double *out, int required,
               char *err, size_t n)
{
    if (hw_node_get(m, key)) return hw_node_double(m, key, out, err, n);
    if (def && hw_node_get(def, key)) return hw_node_double(def, key, out, err, n);
    if (required)
        return hw_node_errorf(m, err, n, HW_ERR_PARSE, "muscle is missing '%s' (a number)", key);
    return 0;
}

static int str(const hw_node *m, const hw_node *def, const char *key, const char **out, char *err,
               size_t n)
{
    if (hw_node_get(m, key)) return hw_node_string(m, key, out, err, n);
    if (def && hw_node_get(def, key)) return hw_node_string(def, key, out, err, n);
    return 0;
}

/* Node carrying `key` (muscle or defaults) for line numbers in value errors. */
static const hw_node *where(const hw_node *m, const hw_node *def, const char *key)
{
    const hw_node *v = hw_node_get(m, key);
    if (!v && def) v = hw_node_get(def, key);
    return v ? v : m;
}

static int positive(const hw_node *m, const hw_node *def, const char *key, double v, const char *unit,
                    char *err, size_t n)
{
    if (v > 0) return 0;
    return hw_node_errorf(where(m, def, key), err, n, HW_ERR_INVALID, "'%s' must be > 0 (%s), got %g",
                          key, unit, v);
}

static int read_joint(hw_mtu_joint *j, const hw_node *jn, const hw_skeleton *s, char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(jn, HW_NODE_MAP, "muscle joint entry", err, n))) return st;
    if ((st = hw_node_check_keys(jn, joint_keys, "muscle joint entry", err, n))) return st;
    const char *jname = NULL, *arm = "const";
    if ((st = hw_node_string(jn, "joint", &jname, err, n))) return st;
    if ((st = hw_node_string_opt(jn, "arm", &arm, err, n))) return st;
    int body = -1;
    if ((st = hw_skeleton_joint_ref(s, jn, "joint", &body, err, n))) return st;
    int q = body + 2;
    double r = 0, phi_max = 0, phi_ref = 0, rho = 1, action = 0, phi_zero = 0, phi_sign = 1;
    if ((st = hw_node_double(jn, "r", &r, err, n))) return st;
    if ((st = hw_node_double(jn, "phi_ref", &phi_ref, err, n))) return st;
    if ((st = hw_node_double(jn, "action", &action, err, n))) return st;
    if ((st = hw_node_double_opt(jn, "rho", &rho, err, n))) return st;
    if ((st = hw_node_double_opt(jn, "phi_zero", &phi_zero, err, n))) return st;
    if ((st = hw_node_double_opt(jn, "phi_sign", &phi_sign, err, n))) return st;
    if (strcmp(arm, "cos") == 0) {
        j->kind = HW_ARM_COS;
        if ((st = hw_node_double(jn, "phi_max", &phi_max, err, n))) return st;
    } else if (strcmp(arm, "const") == 0) {
        j->kind = HW_ARM_CONST;
        if (hw_node_get(jn, "phi_max"))
            return hw_node_errorf(hw_node_get(jn, "phi_max"), err, n, HW_ERR_INVALID,
                                  "'phi_max' is only used with arm: cos");
    } else {
        return hw_node_errorf(hw_node_get(jn, "arm"), err, n, HW_ERR_INVALID,
                              "unknown arm '%s', expected const or cos", arm);
    }
    if (!(r > 0))
        return hw_node_errorf(hw_node_get(jn, "r"), err, n, HW_ERR_INVALID,
                              "moment arm 'r' must be > 0 (m), got %g", r);
    if (!(rho > 0))
        return hw_node_errorf(hw_node_get(jn, "rho"), err, n, HW_ERR_INVALID,
                              "'rho' must be > 0, got %g", rho);
    if (action != 1 && action != -1)
        return hw_node_errorf(hw_node_get(jn, "action"), err, n, HW_ERR_INVALID,
                              "'action' must be 1 or -1 (muscle drives phi up / down), got %g", action);
    if (phi_sign != 1 && phi_sign != -1)
        return hw_node_errorf(hw_node_get(jn, "phi_sign"), err, n, HW_ERR_INVALID,
                              "'phi_sign' must be 1 or -1, got %g", phi_sign);
    hw_mtu_joint_frame(j, s, q - 2, phi_zero * HW_DEG, phi_sign);
    j->r = r;
    j->phi_max = phi_max * HW_DEG;
    j->phi_ref = phi_ref * HW_DEG;
    j->rho = rho;
    j->d = action;
    return 0;
}

static int read_muscle(hw_muscle_def *md, const hw_node *m, const hw_node *def, const hw_skeleton *s,
                       char *err, size_t n)
{
    int st;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "muscle entry", err, n))) return st;
    if ((st = hw_node_check_keys(m, muscle_keys, "muscle entry", err, n))) return st;
    const char *name = NULL;
    if ((st = hw_node_string(m, "name", &name, err, n))) return st;
    if (strlen(name) >= HW_NAME_MAX || name[0] == '\0')
        return hw_node_errorf(hw_node_get(m, "name"), err, n, HW_ERR_INVALID,
                              "muscle name must have 1..%d characters", HW_NAME_MAX - 1);
    memset(md, 0, sizeof *md);
    snprintf(md->name, sizeof md->name, "%s", name);

    hw_hill_params p = hw_hill_default_params();
    double vmax_lopt = 0, pe = 1, be = 1;
    if ((st = num(m, def, "Fmax", &p.Fmax, 1, err, n))) return st;
    if ((st = num(m, def, "l_opt", &p.l_opt, 1, err, n))) return st;
    if ((st = num(m, def, "v_max", &vmax_lopt, 1, err, n))) return st;
    if ((st = num(m, def, "l_slack", &p.l_slack, 1, err, n))) return st;
    if ((st = positive(m, def, "Fmax", p.Fmax, "N", err, n))) return st;
    if ((st = positive(m, def, "l_opt", p.l_opt, "m", err, n))) return st;
    if ((st = positive(m, def, "v_max", vmax_lopt, "l_opt/s", err, n))) return st;
    if ((st = positive(m, def, "l_slack", p.l_slack, "m", err, n))) return st;
    md->v_max_lopt = vmax_lopt;
    const char *const opt[] = {"w", "c", "N", "K", "k_se", "eps_ref", "tau", "s_min", "s_max",
                               "a_pre", "slow_twitch", "mass"};
    double *dst[] = {&p.w,     &p.c,     &p.N,     &p.K,           &p.k_se, &p.eps_ref,
                     &p.tau,   &p.s_min, &p.s_max, &p.a_pre,       &p.slow_twitch, &p.mass};
    for (size_t i = 0; i < sizeof opt / sizeof opt[0]; i++)
        if ((st = num(m, def, opt[i], dst[i], 0, err, n))) return st;
    if ((st = num(m, def, "pe", &pe, 0, err, n))) return st;
    if ((st = num(m, def, "be", &be, 0, err, n))) return st;
    p.use_pe = pe != 0;
    p.use_be = be != 0;

    const char *series = "quadratic", *tarm = "consistent";
    if ((st = str(m, def, "series", &series, err, n))) return st;
    if (strcmp(series, "quadratic") == 0)
        p.se_kind = HW_SE_QUADRATIC;
    else if (strcmp(series, "linear") == 0)
        p.se_kind = HW_SE_LINEAR;
    else
        return hw_node_errorf(where(m, def, "series"), err, n, HW_ERR_INVALID,
                              "unknown series '%s', expected quadratic or linear", series);
    if (p.se_kind == HW_SE_LINEAR) {
        if (!hw_node_get(m, "k_se") && !(def && hw_node_get(def, "k_se")))
            return hw_node_errorf(m, err, n, HW_ERR_PARSE,
                                  "series: linear needs 'k_se' (stiffness, N/m)");
        if ((st = positive(m, def, "k_se", p.k_se, "N/m", err, n))) return st;
    }
    if ((st = positive(m, def, "eps_ref", p.eps_ref, "strain", err, n))) return st;
    if ((st = positive(m, def, "tau", p.tau, "s", err, n))) return st;
    if ((st = str(m, def, "torque_arm", &tarm, err, n))) return st;
    if (strcmp(tarm, "consistent") == 0)
        md->g.torque_arm = HW_TORQUE_CONSISTENT;
    else if (strcmp(tarm, "gh2010") == 0)
        md->g.torque_arm = HW_TORQUE_GH2010;
    else
        return hw_node_errorf(where(m, def, "torque_arm"), err, n, HW_ERR_INVALID,
                              "unknown torque_arm '%s', expected consistent or gh2010", tarm);
    md->p = p;

    const hw_node *jl = hw_node_get(m, "joints");
    if (!jl) return hw_node_errorf(m, err, n, HW_ERR_PARSE, "muscle '%s' has no 'joints' list", name);
    if ((st = hw_node_expect(jl, HW_NODE_SEQ, "joints", err, n))) return st;
    int nj = hw_node_size(jl);
    if (nj < 1 || nj > HW_MTU_MAX_JOINTS)
        return hw_node_errorf(jl, err, n, HW_ERR_INVALID, "muscle '%s' must span 1..%d joints, got %d",
                              name, HW_MTU_MAX_JOINTS, nj);
    for (int i = 0; i < nj; i++) {
        if ((st = read_joint(&md->g.j[i], hw_node_at(jl, i), s, err, n))) return st;
        for (int k = 0; k < i; k++)
            if (md->g.j[k].q == md->g.j[i].q)
                return hw_node_errorf(hw_node_at(jl, i), err, n, HW_ERR_INVALID,
                                      "muscle '%s' lists the same joint twice", name);
    }
    md->g.nj = nj;
    char msg[256];
    if (hw_muscle_finalize(md, msg, sizeof msg))
        return hw_node_errorf(m, err, n, HW_ERR_INVALID, "muscle '%s': %s", md->name, msg);
    return 0;
}

int hw_muscles_from_node(hw_muscle_set *set, const hw_node *node, const hw_skeleton *s, char *err,
                         size_t n)
{
    int st;
    set->n = 0;
    set->metab = HW_METAB_MINETTI;
    if ((st = hw_node_expect(node, HW_NODE_MAP, "muscles", err, n))) return st;
    if ((st = hw_node_check_keys(node, section_keys, "muscles", err, n))) return st;
    const char *mk = NULL;
    if ((st = hw_node_string_opt(node, "metabolics", &mk, err, n))) return st;
    if (mk && hw_metab_kind_parse(mk, &set->metab))
        return hw_node_errorf(hw_node_get(node, "metabolics"), err, n, HW_ERR_INVALID,
                              "unknown metabolics '%s', expected minetti, umberger or bhargava", mk);
    const hw_node *def = hw_node_get(node, "defaults");
    if (def) {
        if ((st = hw_node_expect(def, HW_NODE_MAP, "muscles.defaults", err, n))) return st;
        if ((st = hw_node_check_keys(def, muscle_keys, "muscles.defaults", err, n))) return st;
        if (hw_node_get(def, "name") || hw_node_get(def, "joints"))
            return hw_node_errorf(def, err, n, HW_ERR_INVALID,
                                  "muscles.defaults may not set 'name' or 'joints'");
    }
    const hw_node *list = hw_node_get(node, "list");
    if (!list) return hw_node_errorf(node, err, n, HW_ERR_PARSE, "muscles needs a 'list' sequence");
    if ((st = hw_node_expect(list, HW_NODE_SEQ, "muscles.list", err, n))) return st;
    int nm = hw_node_size(list);
    if (nm > HW_MAX_MUSCLES)
        return hw_node_errorf(list, err, n, HW_ERR_LIMIT, "too many muscles (%d), at most %d", nm,
                              HW_MAX_MUSCLES);
    for (int i = 0; i < nm; i++) {
        const hw_node *m = hw_node_at(list, i);
        if ((st = read_muscle(&set->m[i], m, def, s, err, n))) {
            set->n = 0;
            return st;
        }
        for (int k = 0; k < i; k++)
            if (strcmp(set->m[k].name, set->m[i].name) == 0) {
                set->n = 0;
                return hw_node_errorf(hw_node_get(m, "name"), err, n, HW_ERR_INVALID,
                                      "duplicate muscle name '%s'", set->m[i].name);
            }
        set->n = i + 1;
    }
    return 0;
}

int hw_muscles_from_doc(hw_muscle_set *set, const hw_doc *doc, const hw_skeleton *s, char *err,
                        size_t n)
{
    set->n = 0;
    set->metab = HW_METAB_MINETTI;
    const hw_node *node = hw_node_get(hw_doc_root(doc), "muscles");
    if (!node) return 0;
    return hw_muscles_from_node(set, node, s, err, n);
}

int hw_muscle_finalize(hw_muscle_def *md, char *err, size_t n)
{
    md->p.v_max = md->v_max_lopt * md->p.l_opt;
    md->g.l_ref = md->p.l_opt + md->p.l_slack;
    hw_geom_finalize(&md->g);
    return hw_hill_finalize(&md->p, err, n);
}

int hw_muscle_index(const hw_muscle_set *set, const char *name)
{
    for (int i = 0; i < set->n; i++)
        if (strcmp(set->m[i].name, name) == 0) return i;
    return -1;
}
