/* The `contact:` section of a model file (example: data/models/gh2010_contact.yaml).
 *
 *   contact:
 *     law: gh2010            # default law of the points: gh2010 | hunt_crossley
 *     mass: 80               # kg scaling the default stiffnesses (default: the skeleton's total mass)
 *     ground_y: 0            # m, ground height (default 0)
 *     gh2010: {k_y: 78480, v_y: 0.03, k_x: 7848, v_x: 0.03, mu_stick: 0.9, mu_slide: 0.8,
 *              v_stick: 0.01}             # optional overrides (N/m, m/s)
 *     hunt_crossley: {k: ..., n: 1.5, c: 1, mu_s: 0.9, mu_d: 0.8, v_t: 0.01, v_s: 0.05}
 *     sheet: {k: ..., v_max: 0.5}           # pressure sheet (law sheet): default k = m_HAT g / 0.005
 *     terrain: {step: {x: 5, height: 0.05}}  # uneven ground (contact/terrain.h); default level
 *     points:
 *       - {point: heel_l, foot: left}     # skeleton point name; foot label for GRF/COP
 *       - {point: ball_l, foot: left, law: hunt_crossley, hunt_crossley: {c: 2}}
 *       - {point: thigh_sheet_l, law: sheet}   # no foot: not part of a foot's GRF
 *
 * m_HAT is the floating base's mass (body 0).
 * Per-point `gh2010:` / `hunt_crossley:` maps override the section's.  Unknown keys, unknown points,
 * non-positive stiffness or speeds, μ_slide > μ_stick are errors with file:line. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "contact/contact.h"

static const char *const sec_keys[] = {"law",   "mass",   "ground_y", "gh2010", "hunt_crossley",
                                       "sheet", "points", "terrain",  NULL};
static const char *const pt_keys[] = {"point", "foot", "law", "gh2010", "hunt_crossley", "sheet", NULL};
static const char *const sheet_keys[] = {"k", "v_max", NULL};
static const char *const gh_keys[] = {"k_y", "v_y", "k_x", "v_x", "mu_stick", "mu_slide", "v_stick",
                                      NULL};
static const char *const hc_keys[] = {"k", "n", "c", "mu_s", "mu_d", "v_t", "v_s", NULL};

static int pos_opt(const hw_node *m, const char *key, double *v, double min, const char *what,
                   char *err, size_t n)
{
    const hw_node *x = hw_node_get(m, key);
    if (!x)
        return 0;
    int st = hw_node_double(m, key, v, err, n);
    if (st)
        return st;
    if (min == 0.0 ? !(*v > 0.0) : !(*v >= min))
        return hw_node_errorf(x, err, n, HW_ERR_INVALID, "'%s' must be %s %g (%s), got %g", key,
                              min == 0.0 ? ">" : ">=", min, what, *v);
    return 0;
}

static int read_gh(const hw_node *m, hw_gh2010_ground *p, char *err, size_t n)
{
    int st;
    if (!m)
        return 0;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "'gh2010' parameters", err, n)) ||
        (st = hw_node_check_keys(m, gh_keys, "'gh2010' parameters", err, n)) ||
        (st = pos_opt(m, "k_y", &p->k_y, 0, "N/m", err, n)) ||
        (st = pos_opt(m, "v_y", &p->v_y, 0, "m/s", err, n)) ||
        (st = pos_opt(m, "k_x", &p->k_x, 0, "N/m", err, n)) ||
        (st = pos_opt(m, "v_x", &p->v_x, 0, "m/s", err, n)) ||
        (st = pos_opt(m, "mu_stick", &p->mu_stick, 0, "friction coefficient", err, n)) ||
        (st = pos_opt(m, "mu_slide", &p->mu_slide, 0, "friction coefficient", err, n)) ||
        (st = pos_opt(m, "v_stick", &p->v_stick, 0, "m/s", err, n)))
        return st;
    return 0;
}

static int read_sheet(const hw_node *m, hw_gh2010_ground *p, char *err, size_t n)
{
    int st;
    if (!m)
        return 0;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "'sheet' parameters", err, n)) ||
        (st = hw_node_check_keys(m, sheet_keys, "'sheet' parameters", err, n)) ||
        (st = pos_opt(m, "k", &p->k_y, 0, "N/m", err, n)) ||
        (st = pos_opt(m, "v_max", &p->v_y, 0, "m/s", err, n)))
        return st;
    return 0;
}

static int read_hc(const hw_node *m, hw_hunt_crossley *p, char *err, size_t n)
{
    int st;
    if (!m)
        return 0;
    if ((st = hw_node_expect(m, HW_NODE_MAP, "'hunt_crossley' parameters", err, n)) ||
        (st = hw_node_check_keys(m, hc_keys, "'hunt_crossley' parameters", err, n)) ||
        (st = pos_opt(m, "k", &p->k, 0, "N/m^n", err, n)) ||
        (st = pos_opt(m, "n", &p->n, 1.0, "exponent", err, n)) ||
        (st = pos_opt(m, "mu_s", &p->mu_s, 0, "friction coefficient", err, n)) ||
        (st = pos_opt(m, "mu_d", &p->mu_d, 0, "friction coefficient", err, n)) ||
        (st = pos_opt(m, "v_t", &p->v_t, 0, "m/s", err, n)) ||
        (st = pos_opt(m, "v_s", &p->v_s, 0, "m/s", err, n)))
        return st;
    if (hw_node_get(m, "c")) {
        if ((st = hw_node_double(m, "c", &p->c, err, n)))
            return st;
        if (!(p->c >= 0.0))
            return hw_node_errorf(hw_node_get(m, "c"), err, n, HW_ERR_INVALID,
                                  "'c' must be >= 0 (s/m), got %g", p->c);
    }
    return 0;
}

static int read_law(const hw_node *m, hw_contact_law *law, char *err, size_t n)
{
    const char *s = NULL;
    int st = hw_node_string_opt(m, "law", &s, err, n);
    if (st || !s)
        return st;
    if (hw_contact_law_parse(s, law) != HW_OK)
        return hw_node_errorf(hw_node_get(m, "law"), err, n, HW_ERR_INVALID,
                              "unknown contact law '%s' (expected one of: gh2010, hunt_crossley, sheet)",
                              s);
    return 0;
}

int hw_contact_from_node(hw_contact_model *m, const hw_node *node, const hw_skeleton *s, char *err,
                         size_t n)
{
    hw_contact_model_init(m);
    int st;
    if ((st = hw_node_expect(node, HW_NODE_MAP, "'contact'", err, n)) ||
        (st = hw_node_check_keys(node, sec_keys, "'contact'", err, n)))
        return st;
    double mass = 0.0;
    for (int b = 0; b < s->nb; b++)
        mass += s->body[b].mass;
    if ((st = pos_opt(node, "mass", &mass, 0, "kg", err, n)))
        return st;
    if (!(mass > 0.0))
        return hw_node_errorf(node, err, n, HW_ERR_INVALID,
                              "'contact' needs a body mass > 0 (the skeleton has none; set 'mass')");
    if ((st = hw_node_double_opt(node, "ground_y", &m->ground_y, err, n)))
        return st;
    if (hw_node_get(node, "terrain") &&
        (st = hw_terrain_from_node(&m->terrain, hw_node_get(node, "terrain"), err, n)))
        return st;
    const double g = s->gravity > 0.0 ? s->gravity : 9.81;
    hw_contact_law law = HW_CONTACT_GH2010;
    hw_gh2010_ground gh = hw_gh2010_ground_default(mass, g);
    hw_hunt_crossley hc = hw_hunt_crossley_default(mass, g);
    hw_gh2010_ground sh = hw_pressure_sheet_default(s->nb > 0 ? s->body[0].mass : mass, g);
    if ((st = read_law(node, &law, err, n)) || (st = read_gh(hw_node_get(node, "gh2010"), &gh, err, n)) ||
        (st = read_hc(hw_node_get(node, "hunt_crossley"), &hc, err, n)) ||
        (st = read_sheet(hw_node_get(node, "sheet"), &sh, err, n)))
        return st;
    const hw_node *pts = hw_node_get(node, "points");
    if (!pts)
        return hw_node_errorf(node, err, n, HW_ERR_PARSE,
                              "'contact' is missing 'points' (a list of {point, foot})");
    if ((st = hw_node_expect(pts, HW_NODE_SEQ, "'contact.points'", err, n)))
        return st;
    for (int i = 0; i < hw_node_size(pts); i++) {
        const hw_node *p = hw_node_at(pts, i);
        if ((st = hw_node_expect(p, HW_NODE_MAP, "a contact point", err, n)) ||
            (st = hw_node_check_keys(p, pt_keys, "a contact point", err, n)))
            return st;
        if (m->n >= HW_CONTACT_MAX)
            return hw_node_errorf(p, err, n, HW_ERR_LIMIT, "too many contact points; expected at most %d",
                                  HW_CONTACT_MAX);
        int pi;
        if ((st = hw_skeleton_point_ref(s, p, "point", &pi, err, n)))
            return st;
        for (int j = 0; j < m->n; j++)
            if (m->pt[j].point == pi)
                return hw_node_errorf(hw_node_get(p, "point"), err, n, HW_ERR_INVALID,
                                      "contact point '%s' listed twice", s->point[pi].name);
        hw_contact_law pl = law;
        hw_gh2010_ground pgh = gh;
        hw_hunt_crossley phc = hc;
        hw_gh2010_ground psh = sh;
        if ((st = read_law(p, &pl, err, n)) || (st = read_gh(hw_node_get(p, "gh2010"), &pgh, err, n)) ||
            (st = read_hc(hw_node_get(p, "hunt_crossley"), &phc, err, n)) ||
            (st = read_sheet(hw_node_get(p, "sheet"), &psh, err, n)))
            return st;
        if (pl == HW_CONTACT_SHEET)
            pgh = psh;
        if (pgh.mu_slide > pgh.mu_stick)
            return hw_node_errorf(p, err, n, HW_ERR_INVALID,
                                  "mu_slide %g > mu_stick %g; expected sliding friction <= stiction",
                                  pgh.mu_slide, pgh.mu_stick);
        int foot = -1;
        const char *fname = NULL;
        if ((st = hw_node_string_opt(p, "foot", &fname, err, n)))
            return st;
        if (fname) {
            if (fname[0] == '\0' || strlen(fname) >= HW_NAME_MAX)
                return hw_node_errorf(hw_node_get(p, "foot"), err, n, HW_ERR_INVALID,
                                      "'foot' must be a non-empty label of fewer than %d characters",
                                      HW_NAME_MAX);
            foot = hw_contact_foot(m, fname);
            if (foot < 0)
                return hw_node_errorf(hw_node_get(p, "foot"), err, n, HW_ERR_LIMIT,
                                      "too many feet; expected at most %d labels", HW_CONTACT_MAX_FEET);
        }
        const hw_point_def *sp = &s->point[pi];
        hw_contact_add_point(m, sp->name, pi, sp->body, sp->r, foot, pl, &pgh, &phc);
    }
    return 0;
}

int hw_contact_from_doc(hw_contact_model *m, const hw_doc *doc, const hw_skeleton *s, char *err,
                        size_t n)
{
    hw_contact_model_init(m);
    const hw_node *root = hw_doc_root(doc);
    if (!root || hw_node_kind_of(root) != HW_NODE_MAP)
        return hw_errorf(err, n, HW_ERR_PARSE, "%s: the model file must be a mapping",
                         hw_doc_name(doc));
    const hw_node *c = hw_node_get(root, "contact");
    if (!c)
        return 0;
    return hw_contact_from_node(m, c, s, err, n);
}
