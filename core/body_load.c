/* hillwalk — skeleton sections of a model file.
 *
 * Schema (YAML; SI units; every key not listed below, inside these sections, is an error; other
 * top-level sections are ignored here — muscle/, contact/, control/ read them):
 *
 *   gravity: 9.81                  # m/s² along −y; optional, default 9.81
 *   bodies:                        # list, parents before children; the first entry is the floating base
 *     - name: hat                  # base: no parent and no joint keys
 *       mass: 53.5                 # kg, > 0
 *       com: [0.0, 0.35]           # m, centre of mass in the body frame (origin at the joint)
 *       inertia: 3.0               # kg·m² about the centre of mass, > 0
 *     - name: thigh_l
 *       parent: hat                # name of an earlier body
 *       joint: [0.0, 0.0]          # m, joint position in the parent's frame
 *       joint_name: hip_l          # name of the coordinate (child rotation relative to the parent, ccw +)
 *       sign: 1                    # clinical angle = sign·q + offset; optional, default +1 (must be ±1)
 *       offset_deg: 0              # or `offset` in rad; optional, default 0
 *       mass: 8.5
 *       com: [0.0, -0.2]
 *       inertia: 0.15
 *   points:                        # optional list of named points
 *     - {name: knee_l, body: thigh_l, r: [0.0, -0.5]}   # r: m, in the body frame
 *   initial:                       # optional; missing coordinates are 0
 *     q:  {x: 0.0, y: 1.0, theta_deg: -5, hip_l_deg: 5}  # by coordinate name: x, y (m), theta and joint
 *                                                       # names (rad, or <name>_deg in degrees)
 *     qd: {x: 1.3}                                      # m/s, rad/s (or <name>_deg in deg/s)
 *
 * The values are generalised coordinates (relative rotations), not clinical angles.  Names of bodies,
 * points and joints are unique; "x", "y", "theta" are reserved coordinate names. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/body.h"
#include "core/doc.h"

/* Copy a name into dst (HW_NAME_MAX), with a line-numbered error if it does not fit or is empty. */
static int read_name(const hw_node *map, const char *key, int required, char *dst, char *err, size_t n)
{
    const char *v = NULL;
    int st = required ? hw_node_string(map, key, &v, err, n) : hw_node_string_opt(map, key, &v, err, n);
    if (st != HW_OK)
        return st;
    if (v == NULL) {
        dst[0] = '\0';
        return HW_OK;
    }
    const hw_node *node = hw_node_get(map, key);
    if (v[0] == '\0')
        return hw_node_errorf(node, err, n, HW_ERR_PARSE, "empty '%s'; expected a name", key);
    if (strlen(v) >= HW_NAME_MAX)
        return hw_node_errorf(node, err, n, HW_ERR_LIMIT, "'%s' is longer than %d characters; "
                              "expected a shorter name",
                              key, HW_NAME_MAX - 1);
    strcpy(dst, v);
    return HW_OK;
}

/* List the names of bodies into buf for "expected one of" messages. */
static void list_bodies(const hw_skeleton *s, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < s->nb && used < len; i++) {
        int w = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", s->body[i].name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
}

static void list_coords(const hw_skeleton *s, char *buf, size_t len)
{
    size_t used = 0;
    int w = snprintf(buf, len, "x, y, theta");
    used = w > 0 ? (size_t)w : 0;
    for (int i = 1; i < s->nb && used < len; i++) {
        w = snprintf(buf + used, len - used, ", %s", s->body[i].joint_name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
}

int hw_skeleton_body_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *body,
                         char *err, size_t n)
{
    const char *v = NULL;
    int st = hw_node_string(map, key, &v, err, n);
    if (st != HW_OK)
        return st;
    int i = hw_skeleton_body_index(s, v);
    if (i < 0) {
        char list[512];
        list_bodies(s, list, sizeof list);
        return hw_node_errorf(hw_node_get(map, key), err, n, HW_ERR_NOTFOUND,
                              "unknown body '%s' (expected one of: %s)", v, list);
    }
    *body = i;
    return HW_OK;
}

int hw_skeleton_point_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *point,
                          char *err, size_t n)
{
    const char *v = NULL;
    int st = hw_node_string(map, key, &v, err, n);
    if (st != HW_OK)
        return st;
    int i = hw_skeleton_point_index(s, v);
    if (i < 0) {
        char list[1024];
        size_t used = 0;
        list[0] = '\0';
        for (int j = 0; j < s->np && used < sizeof list; j++) {
            int w = snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "", s->point[j].name);
            if (w < 0)
                break;
            used += (size_t)w;
        }
        return hw_node_errorf(hw_node_get(map, key), err, n, HW_ERR_NOTFOUND,
                              "unknown point '%s' (expected one of: %s)", v, list);
    }
    *point = i;
    return HW_OK;
}

int hw_skeleton_joint_ref(const hw_skeleton *s, const hw_node *map, const char *key, int *body,
                          char *err, size_t n)
{
    const char *v = NULL;
    int st = hw_node_string(map, key, &v, err, n);
    if (st != HW_OK)
        return st;
    return hw_skeleton_joint_named(s, hw_node_get(map, key), v, body, err, n);
}

int hw_skeleton_joint_named(const hw_skeleton *s, const hw_node *at, const char *name, int *body,
                            char *err, size_t n)
{
    int qi = hw_skeleton_q_index(s, name);
    if (qi < 3) {
        char list[512];
        size_t used = 0;
        list[0] = '\0';
        for (int j = 1; j < s->nb && used < sizeof list; j++) {
            int w = snprintf(list + used, sizeof list - used, "%s%s", j > 1 ? ", " : "",
                             s->body[j].joint_name);
            if (w < 0)
                break;
            used += (size_t)w;
        }
        return hw_node_errorf(at, err, n, HW_ERR_NOTFOUND, "unknown joint '%s' (expected one of: %s)",
                              name, list);
    }
    *body = qi - 2;
    return HW_OK;
}

/* Required/optional [x, y] pair. */
static int read_vec2(const hw_node *map, const char *key, int required, double out[2], char *err,
                     size_t n)
{
    if (!required && hw_node_get(map, key) == NULL)
        return HW_OK;
    return hw_node_doubles(map, key, out, 2, 2, NULL, err, n);
}

static int read_positive(const hw_node *map, const char *key, const char *unit, double *out, char *err,
                         size_t n)
{
    int st = hw_node_double(map, key, out, err, n);
    if (st != HW_OK)
        return st;
    if (!(*out > 0))
        return hw_node_errorf(hw_node_get(map, key), err, n, HW_ERR_INVALID,
                              "%s %g; expected a value > 0 (%s)", key, *out, unit);
    return HW_OK;
}

static int read_body(hw_skeleton *s, const hw_node *b, char *err, size_t n)
{
    static const char *const base_keys[] = {"name", "mass", "com", "inertia", NULL};
    static const char *const joint_keys[] = {"name",  "parent", "joint",      "joint_name",
                                             "sign",  "offset", "offset_deg", "mass",
                                             "com",   "inertia", NULL};
    int st = hw_node_expect(b, HW_NODE_MAP, "a body entry", err, n);
    if (st != HW_OK)
        return st;
    hw_body_def d;
    memset(&d, 0, sizeof d);
    d.joint_sign = 1.0;
    const int is_base = s->nb == 0;
    if (is_base && hw_node_get(b, "parent") != NULL)
        return hw_node_errorf(hw_node_get(b, "parent"), err, n, HW_ERR_PARSE,
                              "the first body is the floating base; expected no 'parent' (and no "
                              "joint keys) on it");
    if ((st = hw_node_check_keys(b, is_base ? base_keys : joint_keys,
                                 is_base ? "the base body (first entry of bodies)" : "a body", err, n)) !=
        HW_OK)
        return st;
    if ((st = read_name(b, "name", 1, d.name, err, n)) != HW_OK)
        return st;
    if (hw_skeleton_body_index(s, d.name) >= 0)
        return hw_node_errorf(hw_node_get(b, "name"), err, n, HW_ERR_INVALID,
                              "duplicate body name '%s'; expected unique body names", d.name);
    static const char *const required[][2] = {
        {"mass", "mass: <kg>"},          {"com", "com: [x, y] in m"},
        {"inertia", "inertia: <kg·m²>"}, {"parent", "parent: <earlier body>"},
        {"joint", "joint: [x, y] in m"}, {"joint_name", "joint_name: <coordinate name>"}};
    for (int r = 0; r < (is_base ? 3 : 6); r++)
        if (hw_node_get(b, required[r][0]) == NULL)
            return hw_node_errorf(b, err, n, HW_ERR_PARSE, "body '%s' has no '%s'; expected %s",
                                  d.name, required[r][0], required[r][1]);
    if ((st = read_positive(b, "mass", "kg", &d.mass, err, n)) != HW_OK)
        return st;
    if (!(d.mass >= HW_BODY_MIN_MASS && d.mass <= HW_BODY_MAX_MASS))
        return hw_node_errorf(hw_node_get(b, "mass"), err, n, HW_ERR_INVALID,
                              "mass %g kg; expected %g..%g kg (a lighter body makes the mass "
                              "matrix ill-conditioned)",
                              d.mass, HW_BODY_MIN_MASS, HW_BODY_MAX_MASS);
    if ((st = read_vec2(b, "com", 1, d.com, err, n)) != HW_OK)
        return st;
    if ((st = read_positive(b, "inertia", "kg·m² about the centre of mass", &d.inertia, err, n)) !=
        HW_OK)
        return st;
    if (is_base) {
        d.parent = -1;
    } else {
        if ((st = hw_skeleton_body_ref(s, b, "parent", &d.parent, err, n)) != HW_OK)
            return st;
        if ((st = read_vec2(b, "joint", 1, d.joint, err, n)) != HW_OK)
            return st;
        /* the parent's segment runs from its own joint (its frame's origin) to this joint: a
         * zero length is a typo (the floating base may carry joints at its origin: the hips) */
        if (s->body[d.parent].parent >= 0 && d.joint[0] == 0.0 && d.joint[1] == 0.0)
            return hw_node_errorf(hw_node_get(b, "joint"), err, n, HW_ERR_INVALID,
                                  "joint [0, 0]: at the joint of '%s', a segment of zero length; "
                                  "expected the joint's position in %s's frame",
                                  s->body[d.parent].name, s->body[d.parent].name);
        if ((st = read_name(b, "joint_name", 1, d.joint_name, err, n)) != HW_OK)
            return st;
        const hw_node *jn = hw_node_get(b, "joint_name");
        if (hw_skeleton_q_index(s, d.joint_name) >= 0)
            return hw_node_errorf(jn, err, n, HW_ERR_INVALID,
                                  "joint name '%s' is already used (x, y, theta are reserved); "
                                  "expected a unique coordinate name",
                                  d.joint_name);
        size_t L = strlen(d.joint_name);
        if (L > 4 && strcmp(d.joint_name + L - 4, "_deg") == 0)
            return hw_node_errorf(jn, err, n, HW_ERR_INVALID,
                                  "joint name '%s' ends in _deg; expected a name without the unit "
                                  "suffix (it marks degrees in 'initial')",
                                  d.joint_name);
        if ((st = hw_node_double_opt(b, "sign", &d.joint_sign, err, n)) != HW_OK)
            return st;
        if (d.joint_sign != 1.0 && d.joint_sign != -1.0)
            return hw_node_errorf(hw_node_get(b, "sign"), err, n, HW_ERR_INVALID,
                                  "sign %g; expected 1 or -1", d.joint_sign);
        if ((st = hw_node_angle_opt(b, "offset", &d.joint_offset, err, n)) != HW_OK)
            return st;
    }
    st = hw_skeleton_add_body(s, &d);
    if (st < 0)
        return hw_node_errorf(b, err, n, st, "cannot add body '%s' (%s)", d.name,
                              hw_status_string(st));
    return HW_OK;
}

static int read_point(hw_skeleton *s, const hw_node *p, char *err, size_t n)
{
    static const char *const keys[] = {"name", "body", "r", NULL};
    int st = hw_node_check_keys(p, keys, "a point", err, n);
    if (st != HW_OK)
        return st;
    char name[HW_NAME_MAX];
    int body;
    double r[2];
    if ((st = read_name(p, "name", 1, name, err, n)) != HW_OK)
        return st;
    if (hw_node_get(p, "body") == NULL || hw_node_get(p, "r") == NULL)
        return hw_node_errorf(p, err, n, HW_ERR_PARSE,
                              "point '%s' has no '%s'; expected {name, body, r: [x, y]}", name,
                              hw_node_get(p, "body") == NULL ? "body" : "r");
    if (hw_skeleton_point_index(s, name) >= 0)
        return hw_node_errorf(hw_node_get(p, "name"), err, n, HW_ERR_INVALID,
                              "duplicate point name '%s'; expected unique point names", name);
    if ((st = hw_skeleton_body_ref(s, p, "body", &body, err, n)) != HW_OK)
        return st;
    if ((st = read_vec2(p, "r", 1, r, err, n)) != HW_OK)
        return st;
    st = hw_skeleton_add_point(s, name, body, r[0], r[1]);
    if (st < 0)
        return hw_node_errorf(p, err, n, st, "cannot add point '%s' (%s)", name,
                              hw_status_string(st));
    return HW_OK;
}

/* initial.q / initial.qd: keys are coordinate names, or <name>_deg for degrees (deg/s). */
static int read_state(const hw_skeleton *s, const hw_node *map, const char *what, double *out, char *err,
                      size_t n)
{
    int st = hw_node_expect(map, HW_NODE_MAP, what, err, n);
    if (st != HW_OK)
        return st;
    int seen[HW_MAX_Q] = {0};
    for (int i = 0; i < hw_node_size(map); i++) {
        const char *key = hw_node_key_at(map, i);
        const hw_node *val = hw_node_at(map, i);
        char name[HW_NAME_MAX + 8];
        int deg, qi = hw_skeleton_coord_index(s, key, name, &deg);
        if (qi < 0) {
            char list[512];
            list_coords(s, list, sizeof list);
            return hw_node_errorf(val, err, n, HW_ERR_NOTFOUND,
                                  "unknown coordinate '%s' in %s (expected one of: %s, each "
                                  "optionally with _deg)",
                                  key, what, list);
        }
        if (deg && qi < 2)
            return hw_node_errorf(val, err, n, HW_ERR_PARSE,
                                  "'%s': %s is a position; expected '%s' in metres", key, name, name);
        if (seen[qi])
            return hw_node_errorf(val, err, n, HW_ERR_PARSE,
                                  "coordinate '%s' given twice in %s; expected it once (radians or "
                                  "_deg)",
                                  name, what);
        seen[qi] = 1;
        double v;
        if ((st = hw_node_as_double(val, &v, err, n)) != HW_OK)
            return st;
        out[qi] = deg ? v * HW_DEG : v;
    }
    return HW_OK;
}

int hw_skeleton_from_doc(hw_skeleton *s, const hw_doc *doc, char *err, size_t n)
{
    static const char *const initial_keys[] = {"q", "qd", NULL};
    HW_ASSERT(s != NULL);
    hw_skeleton_init(s);
    const hw_node *root = hw_doc_root(doc);
    int st = hw_node_expect(root, HW_NODE_MAP, "the model file's top level", err, n);
    if (st != HW_OK)
        return st;
    if ((st = hw_node_double_opt(root, "gravity", &s->gravity, err, n)) != HW_OK)
        return st;
    if (!(s->gravity >= 0))
        return hw_node_errorf(hw_node_get(root, "gravity"), err, n, HW_ERR_INVALID,
                              "gravity %g; expected a value >= 0 (m/s², acting along -y)", s->gravity);

    const hw_node *bodies = hw_node_get(root, "bodies");
    if (bodies == NULL)
        return hw_node_errorf(root, err, n, HW_ERR_PARSE,
                              "missing section 'bodies'; expected a list of bodies (base first)");
    if ((st = hw_node_expect(bodies, HW_NODE_SEQ, "'bodies'", err, n)) != HW_OK)
        return st;
    if (hw_node_size(bodies) == 0)
        return hw_node_errorf(bodies, err, n, HW_ERR_PARSE,
                              "'bodies' is empty; expected at least the floating base");
    if (hw_node_size(bodies) > HW_MAX_BODIES)
        return hw_node_errorf(bodies, err, n, HW_ERR_LIMIT, "%d bodies; expected at most %d",
                              hw_node_size(bodies), HW_MAX_BODIES);
    for (int i = 0; i < hw_node_size(bodies); i++)
        if ((st = read_body(s, hw_node_at(bodies, i), err, n)) != HW_OK)
            return st;

    const hw_node *points = hw_node_get(root, "points");
    if (points != NULL) {
        if ((st = hw_node_expect(points, HW_NODE_SEQ, "'points'", err, n)) != HW_OK)
            return st;
        if (hw_node_size(points) > HW_MAX_POINTS)
            return hw_node_errorf(points, err, n, HW_ERR_LIMIT, "%d points; expected at most %d",
                                  hw_node_size(points), HW_MAX_POINTS);
        for (int i = 0; i < hw_node_size(points); i++)
            if ((st = read_point(s, hw_node_at(points, i), err, n)) != HW_OK)
                return st;
    }

    const hw_node *initial = hw_node_get(root, "initial");
    if (initial != NULL) {
        if ((st = hw_node_check_keys(initial, initial_keys, "'initial'", err, n)) != HW_OK)
            return st;
        const hw_node *q = hw_node_get(initial, "q"), *qd = hw_node_get(initial, "qd");
        if (q != NULL && (st = read_state(s, q, "initial.q", s->q0, err, n)) != HW_OK)
            return st;
        if (qd != NULL && (st = read_state(s, qd, "initial.qd", s->qd0, err, n)) != HW_OK)
            return st;
    }
    char msg[256];
    if ((st = hw_skeleton_validate(s, msg, sizeof msg)) != HW_OK)
        return hw_node_errorf(root, err, n, st, "%s", msg);
    return HW_OK;
}

int hw_skeleton_load(hw_skeleton *s, const char *path, char *err, size_t n)
{
    hw_doc *doc = hw_doc_load(path, err, n);
    if (doc == NULL) {
        hw_skeleton_init(s);
        return HW_ERR_PARSE;
    }
    int st = hw_skeleton_from_doc(s, doc, err, n);
    hw_doc_destroy(&doc);
    return st;
}
