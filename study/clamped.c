/* hillwalk — the clamped leg model of thesis Chapter 2: model file, evaluation over the cycle,
 * measures (Eq. 2.5–2.12).  Fitting (steps 1–5) is in study/clamped_fit.c.
 *
 * The spring law of every unit (SEC and ligament: F = k·s₊, E = ½ k s₊²; SEA series spring and
 * Achilles: s = F/k, E = ½ F²/k) is muscle/sec.h's hw_sec_force / hw_sec_stretch, the same functions
 * hw_sec_eval, hw_spring_eval and the junction use.  What is specific to this file is the bookkeeping
 * on the prescribed 100-sample cycle: engagement and release are located inside sampling intervals
 * so that the work of every interval equals the exact change of the linear spring's energy (the
 * continuous-state hw_sec_eval / hw_junction_* work with root-found events instead).  Winter moments
 * M_j = R_j·F are −τ_j of sec.h.  The Achilles stiffness is hw_achilles_stiffness (Eq. 2.4). */
#include "study/clamped.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/doc.h"
#include "muscle/sec.h"
#include "study/clamped_internal.h"

#define CL_G 9.81

/* ---- model file ------------------------------------------------------------------------------- */

static int read_pair(const hw_node *map, const char *key, double out[2], int required, char *err,
                     size_t n)
{
    const hw_node *v = hw_node_get(map, key);
    if (!v) {
        if (required)
            return hw_node_errorf(map, err, n, HW_ERR_PARSE, "missing '%s: [lo, hi]'", key);
        return 0;
    }
    int got = 0;
    int st = hw_node_doubles(map, key, out, 2, 2, &got, err, n);
    if (st)
        return st;
    if (!(out[0] <= out[1]))
        return hw_node_errorf(v, err, n, HW_ERR_INVALID, "'%s' bounds [%g, %g]: expected lo <= hi",
                              key, out[0], out[1]);
    return 1;
}

static int load_unit(hw_clamped_unit *u, const hw_node *map, char *err, size_t n)
{
    static const char *const keys[] = {"name",   "kind",   "rotary",    "junction", "arms",
                                       "stiffness", "engage", "angle_deg", "emg",      "enabled",
                                       NULL};
    int st = hw_node_expect(map, HW_NODE_MAP, "unit", err, n);
    if (!st)
        st = hw_node_check_keys(map, keys, "unit", err, n);
    if (st)
        return st;
    memset(u, 0, sizeof *u);
    u->enabled = 1;
    const char *name = NULL, *kind = NULL;
    if ((st = hw_node_string(map, "name", &name, err, n)) ||
        (st = hw_node_string(map, "kind", &kind, err, n)))
        return st;
    if (strlen(name) >= HW_NAME_MAX)
        return hw_node_errorf(map, err, n, HW_ERR_INVALID, "unit name '%s' too long", name);
    snprintf(u->name, sizeof u->name, "%s", name);
    if (strcmp(kind, "sec") == 0)
        u->kind = HW_CLAMPED_SEC;
    else if (strcmp(kind, "sea") == 0)
        u->kind = HW_CLAMPED_SEA;
    else if (strcmp(kind, "ligament") == 0)
        u->kind = HW_CLAMPED_LIGAMENT;
    else
        return hw_node_errorf(hw_node_get(map, "kind"), err, n, HW_ERR_INVALID,
                              "unknown unit kind '%s', expected sec, sea or ligament", kind);
    static const char *const flags[3] = {"rotary", "junction", "enabled"};
    int *dst[3] = {&u->rotary, &u->junction, &u->enabled};
    for (int i = 0; i < 3; i++) {
        const char *v = NULL;
        if ((st = hw_node_string_opt(map, flags[i], &v, err, n)))
            return st;
        if (!v)
            continue;
        if (strcmp(v, "true") == 0)
            *dst[i] = 1;
        else if (strcmp(v, "false") == 0)
            *dst[i] = 0;
        else
            return hw_node_errorf(hw_node_get(map, flags[i]), err, n, HW_ERR_INVALID,
                                  "'%s: %s', expected true or false", flags[i], v);
    }
    const hw_node *arms = hw_node_get(map, "arms");
    if (!arms)
        return hw_node_errorf(map, err, n, HW_ERR_PARSE, "unit '%s': missing 'arms'", u->name);
    static const char *const jkeys[] = {"hip", "knee", "ankle", NULL};
    if ((st = hw_node_expect(arms, HW_NODE_MAP, "arms", err, n)) ||
        (st = hw_node_check_keys(arms, jkeys, "arms", err, n)))
        return st;
    int nz = 0;
    for (int j = 0; j < HW_CLAMPED_NJ; j++) {
        if ((st = hw_node_double_opt(arms, jkeys[j], &u->arm[j], err, n)))
            return st;
        nz += u->arm[j] != 0.0;
        /* a linear arm is a length at the reference leg: no more than that leg (1e300 overflowed) */
        if (!u->rotary && !(fabs(u->arm[j]) <= 1.0))
            return hw_node_errorf(arms, err, n, HW_ERR_INVALID,
                                  "unit '%s': arm %g m at %s, expected |arm| <= 1 m", u->name,
                                  u->arm[j], jkeys[j]);
        if (u->rotary && u->arm[j] != 0.0 && fabs(u->arm[j]) != 1.0)
            return hw_node_errorf(arms, err, n, HW_ERR_INVALID,
                                  "unit '%s': rotary arm %g at %s, expected +1 or -1", u->name,
                                  u->arm[j], jkeys[j]);
    }
    if (nz == 0 || nz > 2)
        return hw_node_errorf(arms, err, n, HW_ERR_INVALID,
                              "unit '%s': %d joints, expected 1 or 2 nonzero arms", u->name, nz);
    if (u->junction && u->arm[HW_CLAMPED_ANKLE] <= 0)
        return hw_node_errorf(arms, err, n, HW_ERR_INVALID,
                              "unit '%s': a junction unit needs an ankle arm > 0", u->name);
    double b[2] = {0, 0};
    if ((st = read_pair(map, "stiffness", b, 1, err, n)) < 0)
        return st;
    if (b[0] < 0)
        return hw_node_errorf(hw_node_get(map, "stiffness"), err, n, HW_ERR_INVALID,
                              "negative stiffness bound %g", b[0]);
    /* an SEA's series spring has s = F/k: k = 0 would divide by zero (SECs and the ligament may be
       switched off by k = 0) */
    if (u->kind == HW_CLAMPED_SEA && !(b[0] > 0))
        return hw_node_errorf(hw_node_get(map, "stiffness"), err, n, HW_ERR_INVALID,
                              "SEA '%s': stiffness bounds [%g, %g], expected lo > 0", u->name, b[0],
                              b[1]);
    u->k_lo = b[0];
    u->k_hi = b[1];
    if (u->kind == HW_CLAMPED_SEC) {
        if ((st = read_pair(map, "engage", b, 1, err, n)) < 0)
            return st;
        if (b[1] - b[0] > 100)
            return hw_node_errorf(hw_node_get(map, "engage"), err, n, HW_ERR_INVALID,
                                  "engagement window wider than the cycle (%g %%)", b[1] - b[0]);
        u->t_lo = b[0];
        u->t_hi = b[1];
    }
    if (u->kind == HW_CLAMPED_LIGAMENT) {
        if ((st = read_pair(map, "angle_deg", b, 1, err, n)) < 0)
            return st;
        u->a_lo = b[0] * HW_DEG;
        u->a_hi = b[1] * HW_DEG;
        if (!u->rotary || u->arm[HW_CLAMPED_HIP] == 0 || nz != 1)
            return hw_node_errorf(map, err, n, HW_ERR_INVALID,
                                  "ligament '%s': expected a rotary hip-only unit", u->name);
    }
    if (u->kind == HW_CLAMPED_SEA && nz != 1)
        return hw_node_errorf(map, err, n, HW_ERR_INVALID,
                              "SEA '%s': expected one joint (monoarticular)", u->name);
    const hw_node *emg = hw_node_get(map, "emg");
    if (emg) {
        static const char *const ekeys[] = {"muscle", "on", NULL};
        const char *mus = NULL;
        if ((st = hw_node_expect(emg, HW_NODE_MAP, "emg", err, n)) ||
            (st = hw_node_check_keys(emg, ekeys, "emg", err, n)) ||
            (st = hw_node_string(emg, "muscle", &mus, err, n)))
            return st;
        snprintf(u->emg, sizeof u->emg, "%s", mus);
        const hw_node *on = hw_node_get(emg, "on");
        if (on) {
            if ((st = hw_node_expect(on, HW_NODE_SEQ, "emg.on", err, n)))
                return st;
            if (hw_node_size(on) > 2)
                return hw_node_errorf(on, err, n, HW_ERR_LIMIT, "at most 2 EMG intervals");
            for (int i = 0; i < hw_node_size(on); i++) {
                const hw_node *iv = hw_node_at(on, i);
                if ((st = hw_node_expect(iv, HW_NODE_SEQ, "EMG interval [on, off]", err, n)))
                    return st;
                if (hw_node_size(iv) != 2)
                    return hw_node_errorf(iv, err, n, HW_ERR_PARSE,
                                          "EMG interval: expected [on, off] in %%");
                for (int k = 0; k < 2; k++)
                    if ((st = hw_node_as_double(hw_node_at(iv, k), &u->emg_on[i][k], err, n)))
                        return st;
                u->nemg++;
            }
        }
    }
    return 0;
}

int hw_clamped_load(hw_clamped_model *m, const char *path, char *err, size_t n)
{
    HW_ASSERT(m != NULL && path != NULL);
    memset(m, 0, sizeof *m);
    hw_doc *doc = hw_doc_load(path, err, n);
    if (!doc)
        return HW_ERR_PARSE;
    const hw_node *root = hw_doc_root(doc);
    static const char *const keys[] = {"model", "arm_reference_leg_length", "achilles", "fit",
                                       "units", NULL};
    int st = hw_node_expect(root, HW_NODE_MAP, "clamped model", err, n);
    if (!st)
        st = hw_node_check_keys(root, keys, "clamped model", err, n);
    const char *name = NULL;
    if (!st)
        st = hw_node_string(root, "model", &name, err, n);
    if (!st)
        snprintf(m->name, sizeof m->name, "%s", name);
    m->arm_ref_leg = 1.0;
    if (!st)
        st = hw_node_double_opt(root, "arm_reference_leg_length", &m->arm_ref_leg, err, n);
    if (!st && !(m->arm_ref_leg > 0))
        st = hw_node_errorf(root, err, n, HW_ERR_INVALID, "arm_reference_leg_length must be > 0");
    /* Achilles: defaults are muscle/sec.h's literature values */
    m->ach_Y = HW_ACHILLES_YOUNG;
    m->ach_csa = HW_ACHILLES_CSA_REF;
    m->ach_csa_ref_mass = HW_ACHILLES_MASS_REF;
    m->ach_len = HW_ACHILLES_LEN_REF;
    m->ach_len_ref_height = HW_ACHILLES_HEIGHT_REF;
    m->ach_arm = 0.05;
    m->achilles = 1;
    const hw_node *ach = st ? NULL : hw_node_get(root, "achilles");
    const char *ach_s = ach ? hw_node_scalar(ach) : NULL;
    if (ach_s) {
        if (strcmp(ach_s, "none") != 0)
            st = hw_node_errorf(ach, err, n, HW_ERR_INVALID,
                                "achilles: '%s', expected a map or 'none'", ach_s);
        m->achilles = 0;
        ach = NULL;
    }
    if (ach) {
        static const char *const akeys[] = {"youngs_modulus", "csa", "csa_reference_mass", "length",
                                            "length_reference_height", "arm", NULL};
        double *dst[6] = {&m->ach_Y,   &m->ach_csa,            &m->ach_csa_ref_mass,
                          &m->ach_len, &m->ach_len_ref_height, &m->ach_arm};
        st = hw_node_expect(ach, HW_NODE_MAP, "achilles", err, n);
        if (!st)
            st = hw_node_check_keys(ach, akeys, "achilles", err, n);
        for (int i = 0; i < 6 && !st; i++) {
            st = hw_node_double_opt(ach, akeys[i], dst[i], err, n);
            if (!st && !(*dst[i] > 0))
                st = hw_node_errorf(ach, err, n, HW_ERR_INVALID, "achilles.%s must be > 0",
                                    akeys[i]);
        }
    }
    m->fit = (hw_clamped_fit_def){.ga_pop = 100, .ga_gens = 120, .local_evals = 4000,
                                  .local_starts = 4, .w_push = 100.0};
    const hw_node *fit = st ? NULL : hw_node_get(root, "fit");
    if (fit) {
        static const char *const fkeys[] = {"ga_population", "ga_generations", "local_max_evals",
                                            "local_starts", "penalty_sea_push", NULL};
        st = hw_node_expect(fit, HW_NODE_MAP, "fit", err, n);
        if (!st)
            st = hw_node_check_keys(fit, fkeys, "fit", err, n);
        if (!st)
            st = hw_node_int_opt(fit, "ga_population", &m->fit.ga_pop, err, n);
        if (!st)
            st = hw_node_int_opt(fit, "ga_generations", &m->fit.ga_gens, err, n);
        if (!st)
            st = hw_node_int_opt(fit, "local_max_evals", &m->fit.local_evals, err, n);
        if (!st)
            st = hw_node_int_opt(fit, "local_starts", &m->fit.local_starts, err, n);
        if (!st)
            st = hw_node_double_opt(fit, "penalty_sea_push", &m->fit.w_push, err, n);
        if (!st && (m->fit.ga_pop < 4 || m->fit.ga_pop % 2 || m->fit.ga_gens < 0 ||
                    m->fit.local_evals < 0 || m->fit.local_starts < 1 || m->fit.w_push < 0))
            st = hw_node_errorf(fit, err, n, HW_ERR_INVALID,
                                "fit: expected even ga_population >= 4, ga_generations >= 0, "
                                "local_max_evals >= 0, local_starts >= 1, penalty_sea_push >= 0");
    }
    const hw_node *units = st ? NULL : hw_node_get(root, "units");
    if (!st && !units)
        st = hw_node_errorf(root, err, n, HW_ERR_PARSE, "missing 'units' list");
    if (!st)
        st = hw_node_expect(units, HW_NODE_SEQ, "units", err, n);
    for (int i = 0; !st && i < hw_node_size(units); i++) {
        if (m->nu >= HW_CLAMPED_MAX_UNITS) {
            st = hw_node_errorf(units, err, n, HW_ERR_LIMIT, "more than %d units",
                                HW_CLAMPED_MAX_UNITS);
            break;
        }
        const hw_node *un = hw_node_at(units, i);
        st = load_unit(&m->u[m->nu], un, err, n);
        if (!st && hw_clamped_unit_index(m, m->u[m->nu].name) >= 0)
            st = hw_node_errorf(un, err, n, HW_ERR_INVALID, "duplicate unit name '%s'",
                                m->u[m->nu].name);
        if (!st)
            m->nu++;
    }
    hw_doc_destroy(&doc);
    return st;
}

int hw_clamped_unit_index(const hw_clamped_model *m, const char *name)
{
    for (int i = 0; i < m->nu; i++)
        if (strcmp(m->u[i].name, name) == 0)
            return i;
    return -1;
}

int hw_clamped_remove(hw_clamped_model *m, const char *name, char *err, size_t n)
{
    int i = hw_clamped_unit_index(m, name);
    if (i < 0) {
        char list[512] = "";
        for (int k = 0; k < m->nu; k++) {
            size_t l = strlen(list);
            snprintf(list + l, sizeof list - l, "%s%s", k ? ", " : "", m->u[k].name);
        }
        return hw_errorf(err, n, HW_ERR_NOTFOUND, "unknown unit '%s' (expected one of: %s)", name,
                         list);
    }
    m->u[i].enabled = 0;
    return 0;
}

const char *hw_clamped_table22_unit(int k)
{
    static const char *const units[] = {"hip_ligament",         "ankle_dorsiflexor",
                                        "ankle_knee_posterior", "knee_extensor",
                                        "knee_flexor",          "knee_hip_anterior",
                                        "knee_hip_posterior"};
    return (k >= 0 && k < (int)(sizeof units / sizeof units[0])) ? units[k] : NULL;
}

/* ---- inputs ----------------------------------------------------------------------------------- */

int hw_clamped_input_from_ref(hw_clamped_input *in, const hw_refdata *ref, const hw_participant *p,
                              char *err, size_t n)
{
    HW_ASSERT(in != NULL && ref != NULL && p != NULL);
    memset(in, 0, sizeof *in);
    if (!(p->mass > 20 && p->mass < 250) || !(p->leg_length > 0.4 && p->leg_length < 1.5) ||
        !(p->cm_height > 0.4 && p->cm_height < 1.6))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "participant %d: mass %g kg, leg length %g m, CM height %g m: expected "
                         "20..250 kg, 0.4..1.5 m, 0.4..1.6 m",
                         p->id, p->mass, p->leg_length, p->cm_height);
    in->mass = p->mass;
    in->leg_length = p->leg_length;
    in->cm_height = p->cm_height;
    in->speed = ref->speed > 0 ? ref->speed : p->speed;
    in->stride_time = ref->stride_time > 0 ? ref->stride_time : 1.1396;
    /* walking, not standing or flying: D = speed·stride time divides cmt (Eq. 2.8) */
    if (!(in->speed >= 0.1 && in->speed <= 5.0) ||
        !(in->stride_time >= 0.3 && in->stride_time <= 5.0))
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "walking speed %g m/s, stride time %g s (from the data file, else from "
                         "participant %d): expected 0.1..5 m/s and 0.3..5 s",
                         in->speed, in->stride_time, p->id);
    for (int j = 0; j < HW_CLAMPED_NJ; j++)
        for (int i = 0; i < HW_REF_N; i++) {
            in->theta[j][i] = ref->v[HW_REF_HIP_ANGLE + j][i];
            in->moment[j][i] = ref->v[HW_REF_HIP_MOMENT + j][i] * p->mass;
        }
    unsigned grf = (1u << HW_REF_GRF_X) | (1u << HW_REF_GRF_Y);
    in->has_grf = (ref->has & grf) == grf;
    if (in->has_grf)
        for (int i = 0; i < HW_REF_N; i++) {
            in->grf[0][i] = ref->v[HW_REF_GRF_X][i] * p->mass;
            in->grf[1][i] = ref->v[HW_REF_GRF_Y][i] * p->mass;
        }
    hw_anthro_leg_scaled(p->mass, p->leg_length, &in->anthro);
    return 0;
}

/* ---- parameters ------------------------------------------------------------------------------- */

void hw_clamped_params_default(const hw_clamped_model *m, const hw_clamped_input *in,
                               hw_clamped_params *p)
{
    memset(p, 0, sizeof *p);
    double arm_scale = in->leg_length / m->arm_ref_leg;
    for (int i = 0; i < m->nu; i++) {
        const hw_clamped_unit *u = &m->u[i];
        for (int j = 0; j < HW_CLAMPED_NJ; j++)
            p->arm[i][j] = u->rotary ? u->arm[j] : u->arm[j] * arm_scale;
        p->k[i] = 0.5 * (u->k_lo + u->k_hi) * in->mass;
        p->t0[i] = hw_clamped_wrap(0.5 * (u->t_lo + u->t_hi));
        p->angle[i] = 0.5 * (u->a_lo + u->a_hi);
    }
    double height = in->anthro.height;
    double csa = m->ach_csa * in->mass / m->ach_csa_ref_mass;
    p->l_achilles = m->ach_len * height / m->ach_len_ref_height;
    p->k_achilles = hw_achilles_stiffness(m->ach_Y, csa, p->l_achilles);
    p->r_achilles = m->ach_arm * arm_scale;
    if (!m->achilles)
        p->k_achilles = 0.0; /* no Achilles: hw_clamped_achilles gives zero force */
}

double hw_clamped_wrap(double t)
{
    double w = fmod(t, 100.0);
    if (w < 0)
        w += 100.0;
    if (w >= 100.0)
        w = 0.0;
    return w;
}

/* ---- geometry and unit laws ------------------------------------------------------------------- */

void hw_clamped_geom_build(const hw_clamped_unit *u, const double arm[HW_CLAMPED_NJ],
                           const hw_clamped_input *in, const double *x_ach, hw_clamped_geom *g)
{
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double lam = 0;
        for (int j = 0; j < HW_CLAMPED_NJ; j++) {
            g->comp[j][i] = arm[j] * in->theta[j][i];
            lam += g->comp[j][i];
        }
        g->comp[3][i] = u->junction ? -x_ach[i] : 0.0;
        g->lam[i] = lam + g->comp[3][i];
    }
}

static void out_zero(hw_clamped_unit_out *o)
{
    memset(o, 0, sizeof *o);
}

/* Per-sample powers from interval works wint[c][i] (interval i -> i+1), dt seconds. */
static void powers_from_intervals(double wint[4][HW_CLAMPED_M], double dt, hw_clamped_unit_out *o)
{
    for (int c = 0; c < 4; c++) {
        double W = 0;
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            W += wint[c][i];
            o->P[c][i] = 0.5 * (wint[c][(i + HW_CLAMPED_M - 1) % HW_CLAMPED_M] + wint[c][i]) / dt;
        }
        o->P[c][HW_CLAMPED_M] = o->P[c][0];
        o->W[c] = W;
    }
}

void hw_clamped_sec_eval(const hw_clamped_geom *g, double k, double t0, double dt,
                         const double arm[HW_CLAMPED_NJ], int junction, hw_clamped_unit_out *o)
{
    out_zero(o);
    double wint[4][HW_CLAMPED_M];
    memset(wint, 0, sizeof wint);
    t0 = hw_clamped_wrap(t0);
    int i0 = (int)floor(t0);
    if (i0 >= HW_CLAMPED_M)
        i0 = HW_CLAMPED_M - 1;
    double f0 = t0 - i0;
    int i1 = (i0 + 1) % HW_CLAMPED_M;
    double lam0 = g->lam[i0] + f0 * (g->lam[i1] - g->lam[i0]);
    double cA[4];
    for (int c = 0; c < 4; c++)
        cA[c] = g->comp[c][i0] + f0 * (g->comp[c][i1] - g->comp[c][i0]);
    double sA = 0.0, tA = t0;
    o->t_engage = t0;
    o->t_release = t0 + 100.0;
    /* points: samples i0+1 .. i0+100, then t0 + 100 if t0 is not a sample (there the stretch is 0
       again by periodicity; if t0 is a sample, sample i0 + 100 is that point) */
    double cA0[4];
    memcpy(cA0, cA, sizeof cA0);
    int npts = f0 > 0.0 ? HW_CLAMPED_M + 1 : HW_CLAMPED_M;
    for (int step = 1; step <= npts; step++) {
        int fin = step == HW_CLAMPED_M + 1;
        int i = (i0 + step) % HW_CLAMPED_M;
        double tB = fin ? t0 + 100.0 : (double)(i0 + step);
        double sB = fin ? 0.0 : g->lam[i] - lam0;
        double cB[4];
        for (int c = 0; c < 4; c++)
            cB[c] = fin ? cA0[c] : g->comp[c][i];
        int slot = ((int)floor(tA)) % HW_CLAMPED_M; /* the interval (tA, tB) lies in */
        if (sB > 0.0) {
            double Favg = 0.5 * k * (sA + sB);
            for (int c = 0; c < 4; c++)
                wint[c][slot] -= Favg * (cB[c] - cA[c]);
            o->s[i] = sB;
            o->F[i] = hw_sec_force(k, sB, &o->E[i]);
            o->on[i] = 1;
            sA = sB;
            tA = tB;
            memcpy(cA, cB, sizeof cA);
            continue;
        }
        /* release inside (tA, tB]: stretch linear from sA >= 0 to sB <= 0 */
        double f = (sA > 0.0) ? sA / (sA - sB) : 0.0;
        double Favg = 0.5 * k * sA;
        for (int c = 0; c < 4; c++)
            wint[c][slot] -= Favg * f * (cB[c] - cA[c]);
        o->t_release = tA + f * (tB - tA);
        break;
    }
    /* energy given back by the spring: the sum of its energy decrements (= the work it delivers in
       the intervals where it shortens; each interval's work is the exact energy change) */
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double w = wint[0][i] + wint[1][i] + wint[2][i] + wint[3][i];
        if (w > 0)
            o->E_release += w;
    }
    for (int i = 0; i < HW_CLAMPED_M; i++)
        for (int j = 0; j < HW_CLAMPED_NJ; j++)
            o->M[j][i] = (junction && j == HW_CLAMPED_ANKLE) ? 0.0 : arm[j] * o->F[i];
    powers_from_intervals(wint, dt, o);
    for (int j = 0; j < HW_CLAMPED_NJ; j++)
        o->M[j][HW_CLAMPED_M] = o->M[j][0];
    o->F[HW_CLAMPED_M] = o->F[0];
    o->s[HW_CLAMPED_M] = o->s[0];
    o->E[HW_CLAMPED_M] = o->E[0];
    o->on[HW_CLAMPED_M] = o->on[0];
}

void hw_clamped_ligament_eval(const hw_clamped_geom *g, double k, double angle, double dt,
                              const double arm[HW_CLAMPED_NJ], hw_clamped_unit_out *o)
{
    out_zero(o);
    double wint[4][HW_CLAMPED_M];
    memset(wint, 0, sizeof wint);
    double lam0 = arm[HW_CLAMPED_HIP] * angle;
    double s[HW_CLAMPED_M];
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        s[i] = g->lam[i] - lam0;
        o->s[i] = s[i] > 0 ? s[i] : 0;
        o->F[i] = hw_sec_force(k, s[i], &o->E[i]);
        o->on[i] = s[i] > 0;
        o->M[HW_CLAMPED_HIP][i] = arm[HW_CLAMPED_HIP] * o->F[i];
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        int b = (i + 1) % HW_CLAMPED_M;
        double sA = s[i], sB = s[b], dc = g->comp[HW_CLAMPED_HIP][b] - g->comp[HW_CLAMPED_HIP][i];
        double w = 0;
        if (sA > 0 && sB > 0)
            w = -0.5 * k * (sA + sB) * dc;
        else if (sA > 0)
            w = -0.5 * k * sA * (sA / (sA - sB)) * dc;
        else if (sB > 0)
            w = -0.5 * k * sB * (sB / (sB - sA)) * dc;
        wint[HW_CLAMPED_HIP][i] = w;
        if (w > 0)
            o->E_release += w;
    }
    powers_from_intervals(wint, dt, o);
    o->F[HW_CLAMPED_M] = o->F[0];
    o->s[HW_CLAMPED_M] = o->s[0];
    o->E[HW_CLAMPED_M] = o->E[0];
    o->on[HW_CLAMPED_M] = o->on[0];
    o->M[HW_CLAMPED_HIP][HW_CLAMPED_M] = o->M[HW_CLAMPED_HIP][0];
}

void hw_clamped_sea_eval(const hw_clamped_geom *g, const double *F, double k, double dt,
                         const double arm[HW_CLAMPED_NJ], int junction, hw_clamped_unit_out *o)
{
    out_zero(o);
    double wint[4][HW_CLAMPED_M], wm[HW_CLAMPED_M];
    memset(wint, 0, sizeof wint);
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        o->F[i] = F[i];
        o->s[i] = hw_sec_stretch(k, F[i], &o->E[i]);
        o->on[i] = F[i] > 0;
        if (-F[i] > o->push)
            o->push = -F[i];
        for (int j = 0; j < HW_CLAMPED_NJ; j++)
            o->M[j][i] = (junction && j == HW_CLAMPED_ANKLE) ? 0.0 : arm[j] * F[i];
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        int b = (i + 1) % HW_CLAMPED_M;
        double Favg = 0.5 * (F[i] + F[b]), wj = 0;
        for (int c = 0; c < 4; c++) {
            wint[c][i] = -Favg * (g->comp[c][b] - g->comp[c][i]);
            wj += wint[c][i];
        }
        double dE = 0.5 * (F[b] * F[b] - F[i] * F[i]) / k;
        wm[i] = wj + dE; /* motor work = work delivered + energy stored in the series spring */
        if (wm[i] > 0)
            o->Wm_pos += wm[i];
        else
            o->Wm_neg += wm[i];
        if (dE < 0)
            o->E_release -= dE;
    }
    for (int i = 0; i < HW_CLAMPED_M; i++)
        o->Pm[i] = 0.5 * (wm[(i + HW_CLAMPED_M - 1) % HW_CLAMPED_M] + wm[i]) / dt;
    o->Pm[HW_CLAMPED_M] = o->Pm[0];
    powers_from_intervals(wint, dt, o);
    o->F[HW_CLAMPED_M] = o->F[0];
    o->s[HW_CLAMPED_M] = o->s[0];
    o->E[HW_CLAMPED_M] = o->E[0];
    o->on[HW_CLAMPED_M] = o->on[0];
    for (int j = 0; j < HW_CLAMPED_NJ; j++)
        o->M[j][HW_CLAMPED_M] = o->M[j][0];
}

void hw_clamped_achilles(const hw_clamped_input *in, const hw_clamped_params *p, double *F,
                         double *x, double *E)
{
    for (int i = 0; i < HW_REF_N; i++) {
        double Ma = in->moment[HW_CLAMPED_ANKLE][i];
        F[i] = (Ma > 0 && p->k_achilles > 0) ? Ma / p->r_achilles : 0.0; /* step 1: plantarflexor
                                                                            part of the moment */
        x[i] = p->k_achilles > 0 ? p->l_achilles + hw_sec_stretch(p->k_achilles, F[i], &E[i])
                                 : (E[i] = 0.0, p->l_achilles);
    }
}

/* ---- measures --------------------------------------------------------------------------------- */

double hw_clamped_r2(const double *ref, const double *sim)
{
    double mean = 0, sse = 0, sst = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++)
        mean += ref[i];
    mean /= HW_CLAMPED_M;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        sse += (ref[i] - sim[i]) * (ref[i] - sim[i]);
        sst += (ref[i] - mean) * (ref[i] - mean);
    }
    return sst > 0 ? 1.0 - sse / sst : (double)NAN;
}

static double pos_increments(const double *E)
{
    double w = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double d = E[(i + 1) % HW_CLAMPED_M] - E[i];
        if (d > 0)
            w += d;
    }
    return w;
}

double hw_clamped_rec_pct(const double *E_pk, const double *E_el, double *W_pk, double *W_el,
                          double *W_tot)
{
    double tot[HW_CLAMPED_M];
    for (int i = 0; i < HW_CLAMPED_M; i++)
        tot[i] = E_pk[i] + E_el[i];
    double a = pos_increments(E_pk), b = pos_increments(E_el), c = pos_increments(tot);
    if (W_pk)
        *W_pk = a;
    if (W_el)
        *W_el = b;
    if (W_tot)
        *W_tot = c;
    return (a + b) > 0 ? 100.0 * (a + b - c) / (a + b) : (double)NAN; /* Eq. 2.12 */
}

/* Net work of a moment curve (Winter sign) over the joint's clinical angle: Σ −M̄ Δθ. */
static double joint_work(const double *M, const double *th)
{
    double w = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        int b = (i + 1) % HW_CLAMPED_M;
        w -= 0.5 * (M[i] + M[b]) * (th[b] - th[i]);
    }
    return w;
}

/* Periodic cumulative trapezoid integral of a mean-removed rate; result has zero mean. */
static void integrate_periodic(const double *rate, double dt, double *out)
{
    double mean = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++)
        mean += rate[i];
    mean /= HW_CLAMPED_M;
    out[0] = 0;
    for (int i = 1; i < HW_CLAMPED_M; i++)
        out[i] = out[i - 1] + 0.5 * ((rate[i - 1] - mean) + (rate[i] - mean)) * dt;
    double m2 = 0;
    for (int i = 0; i < HW_CLAMPED_M; i++)
        m2 += out[i];
    m2 /= HW_CLAMPED_M;
    for (int i = 0; i < HW_CLAMPED_M; i++)
        out[i] -= m2;
}

/* Segment COM positions (relative to the hip) and absolute angles of one leg at sample i. */
static void leg_segments(const hw_clamped_input *in, const double th[3], double pos[3][2],
                         double ang[3])
{
    const hw_anthro_leg *a = &in->anthro;
    double ph_t = th[HW_CLAMPED_HIP], ph_s = ph_t - th[HW_CLAMPED_KNEE];
    double knee[2] = {a->length[0] * sin(ph_t), -a->length[0] * cos(ph_t)};
    double ankle[2] = {knee[0] + a->length[1] * sin(ph_s), knee[1] - a->length[1] * cos(ph_s)};
    double ph_f = ph_s + th[HW_CLAMPED_ANKLE]; /* foot axis: forward at neutral, toes up + */
    pos[0][0] = a->com[0] * sin(ph_t);
    pos[0][1] = -a->com[0] * cos(ph_t);
    pos[1][0] = knee[0] + a->com[1] * sin(ph_s);
    pos[1][1] = knee[1] - a->com[1] * cos(ph_s);
    /* foot COM: a quarter of the foot length ahead of the ankle along the foot axis (the ankle sits
       about a quarter of the length from the heel; COM at mid-foot) */
    pos[2][0] = ankle[0] + 0.25 * a->length[2] * cos(ph_f);
    pos[2][1] = ankle[1] + 0.25 * a->length[2] * sin(ph_f);
    ang[0] = ph_t;
    ang[1] = ph_s;
    ang[2] = ph_f;
}

/* Eq. 2.9–2.11: COM from the GRF of both legs by double integration with periodicity (mean vertical
 * acceleration and mean vertical velocity removed, mean height = standing CM height of Table A.1,
 * mean forward velocity = walking speed); segment kinetic energy about the COM from the clamped
 * kinematics (HAT upright, moving with the hip). */
static void wholebody(const hw_clamped_input *in, hw_clamped_result *r)
{
    const double M = in->mass, dt = in->stride_time / HW_CLAMPED_M;
    r->has_com = in->has_grf;
    double ax[HW_CLAMPED_M], ay[HW_CLAMPED_M], vx[HW_CLAMPED_M], vy[HW_CLAMPED_M], h[HW_CLAMPED_M];
    if (in->has_grf) {
        for (int i = 0; i < HW_CLAMPED_M; i++) {
            int o = (i + 50) % HW_CLAMPED_M;
            ax[i] = (in->grf[0][i] + in->grf[0][o]) / M;
            ay[i] = (in->grf[1][i] + in->grf[1][o]) / M - CL_G;
        }
        integrate_periodic(ax, dt, vx);
        integrate_periodic(ay, dt, vy);
        integrate_periodic(vy, dt, h);
    } else {
        memset(vx, 0, sizeof vx);
        memset(vy, 0, sizeof vy);
        memset(h, 0, sizeof h);
    }
    /* segment positions relative to the hip, both legs */
    double pos[HW_CLAMPED_M][6][2], ang[HW_CLAMPED_M][6];
    for (int i = 0; i < HW_CLAMPED_M; i++)
        for (int leg = 0; leg < 2; leg++) {
            int s = leg ? (i + 50) % HW_CLAMPED_M : i;
            double th[3] = {in->theta[0][s], in->theta[1][s], in->theta[2][s]};
            leg_segments(in, th, &pos[i][3 * leg], &ang[i][3 * leg]);
        }
    const hw_anthro_leg *a = &in->anthro;
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        int ip = (i + 1) % HW_CLAMPED_M, im = (i + HW_CLAMPED_M - 1) % HW_CLAMPED_M;
        double v[6][2], w[6], vc[2] = {0, 0};
        for (int s = 0; s < 6; s++) {
            for (int c = 0; c < 2; c++) {
                v[s][c] = (pos[ip][s][c] - pos[im][s][c]) / (2 * dt);
                vc[c] += a->mass[s % 3] * v[s][c] / M;
            }
            w[s] = (ang[ip][s] - ang[im][s]) / (2 * dt);
        }
        double erel = 0.5 * a->hat_mass * (vc[0] * vc[0] + vc[1] * vc[1]);
        for (int s = 0; s < 6; s++) {
            double m = a->mass[s % 3], rg = a->rg[s % 3];
            double dx = v[s][0] - vc[0], dy = v[s][1] - vc[1];
            erel += 0.5 * m * (dx * dx + dy * dy) + 0.5 * m * rg * rg * w[s] * w[s];
        }
        r->com_h[i] = in->cm_height + h[i];
        r->com_vx[i] = in->speed + vx[i];
        r->com_vy[i] = vy[i];
        r->E_pot[i] = M * CL_G * r->com_h[i];
        r->E_kin[i] = 0.5 * M * (r->com_vx[i] * r->com_vx[i] + vy[i] * vy[i]);
        r->E_rel[i] = erel;
        r->E_pk[i] = r->E_pot[i] + r->E_kin[i] + r->E_rel[i];
    }
    /* elastic energy of both legs */
    double el[HW_CLAMPED_M];
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        el[i] = r->E_ach[i];
        for (int u = 0; u < HW_CLAMPED_MAX_UNITS; u++)
            el[i] += r->u[u].E[i];
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        r->E_el[i] = el[i] + el[(i + 50) % HW_CLAMPED_M];
        r->E_tot[i] = r->E_pk[i] + r->E_el[i];
    }
    r->rec_pct = hw_clamped_rec_pct(r->E_pk, r->E_el, &r->W_pk, &r->W_el, &r->W_tot);
    if (!in->has_grf)
        r->rec_pct = (double)NAN;
    double *arr[] = {r->com_h, r->com_vx, r->com_vy, r->E_pot, r->E_kin,
                     r->E_rel, r->E_pk,   r->E_el,   r->E_tot};
    for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++)
        arr[k][HW_CLAMPED_M] = arr[k][0];
}

/* ---- whole-model evaluation ------------------------------------------------------------------- */

void hw_clamped_hip_residual(const hw_clamped_model *m, const hw_clamped_input *in,
                             const hw_clamped_result *r, int skip_sea, double *R)
{
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        R[i] = in->moment[HW_CLAMPED_HIP][i];
        for (int u = 0; u < m->nu; u++)
            if (m->u[u].enabled && (m->u[u].kind != HW_CLAMPED_SEA || !skip_sea))
                R[i] -= r->u[u].M[HW_CLAMPED_HIP][i];
    }
}

void hw_clamped_evaluate(const hw_clamped_model *m, const hw_clamped_input *in,
                         const hw_clamped_params *p, hw_clamped_result *r)
{
    HW_ASSERT(m != NULL && in != NULL && p != NULL && r != NULL);
    memset(r, 0, sizeof *r);
    r->par = *p;
    const double dt = in->stride_time / HW_CLAMPED_M;
    const double MgL = in->mass * CL_G * in->leg_length;
    hw_clamped_achilles(in, p, r->F_ach, r->x_ach, r->E_ach);
    hw_clamped_geom g;
    /* SECs and ligaments */
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        if (!un->enabled || un->kind == HW_CLAMPED_SEA)
            continue;
        hw_clamped_geom_build(un, p->arm[u], in, r->x_ach, &g);
        if (un->kind == HW_CLAMPED_SEC)
            hw_clamped_sec_eval(&g, p->k[u], p->t0[u], dt, p->arm[u], un->junction, &r->u[u]);
        else
            hw_clamped_ligament_eval(&g, p->k[u], p->angle[u], dt, p->arm[u], &r->u[u]);
    }
    /* hip SEAs: the hip moment left by the SECs and ligaments, split by sign */
    double R[HW_CLAMPED_M], F[HW_CLAMPED_M];
    hw_clamped_hip_residual(m, in, r, 1, R);
    int used_pos = 0, used_neg = 0;
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        if (!un->enabled || un->kind != HW_CLAMPED_SEA)
            continue;
        hw_clamped_geom_build(un, p->arm[u], in, r->x_ach, &g);
        if (un->junction) {
            for (int i = 0; i < HW_CLAMPED_M; i++) {
                F[i] = r->F_ach[i];
                for (int v = 0; v < m->nu; v++)
                    if (m->u[v].enabled && m->u[v].kind == HW_CLAMPED_SEC && m->u[v].junction)
                        F[i] -= r->u[v].F[i];
            }
        } else {
            double a =
                p->arm[u][HW_CLAMPED_HIP] + p->arm[u][HW_CLAMPED_KNEE] + p->arm[u][HW_CLAMPED_ANKLE];
            int *used = a > 0 ? &used_pos : &used_neg;
            for (int i = 0; i < HW_CLAMPED_M; i++) {
                double need = R[i] / a; /* force this unit must pull with */
                F[i] = (!*used && need > 0) ? need : 0.0;
            }
            *used = 1;
        }
        hw_clamped_sea_eval(&g, F, p->k[u], dt, p->arm[u], un->junction, &r->u[u]);
        if (r->u[u].push > r->sea_push)
            r->sea_push = r->u[u].push;
    }
    /* model joint moments */
    for (int i = 0; i < HW_REF_N; i++) {
        int s = i % HW_CLAMPED_M;
        for (int j = 0; j < HW_CLAMPED_NJ; j++) {
            double Mj = (j == HW_CLAMPED_ANKLE) ? p->r_achilles * r->F_ach[s] : 0.0;
            for (int u = 0; u < m->nu; u++)
                if (m->u[u].enabled)
                    Mj += r->u[u].M[j][s];
            r->M_model[j][i] = Mj;
        }
    }
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double e = fabs(r->M_model[HW_CLAMPED_HIP][i] - in->moment[HW_CLAMPED_HIP][i]);
        if (e > r->hip_unmatched)
            r->hip_unmatched = e;
    }
    r->r2_hip = hw_clamped_r2(in->moment[HW_CLAMPED_HIP], r->M_model[HW_CLAMPED_HIP]);
    r->r2_knee = hw_clamped_r2(in->moment[HW_CLAMPED_KNEE], r->M_model[HW_CLAMPED_KNEE]);
    r->r2_ankle = hw_clamped_r2(in->moment[HW_CLAMPED_ANKLE], r->M_model[HW_CLAMPED_ANKLE]);
    for (int j = 0; j < HW_CLAMPED_NJ; j++) {
        r->W_ref[j] = joint_work(in->moment[j], in->theta[j]);
        r->W_model[j] = joint_work(r->M_model[j], in->theta[j]);
    }
    /* Achilles energy released */
    for (int i = 0; i < HW_CLAMPED_M; i++) {
        double d = r->E_ach[(i + 1) % HW_CLAMPED_M] - r->E_ach[i];
        if (d < 0)
            r->ach_release -= d;
    }
    /* Eq. 2.7 energy transfer; actuator and spring work */
    double ela = r->ach_release;
    for (int u = 0; u < m->nu; u++) {
        const hw_clamped_unit *un = &m->u[u];
        const hw_clamped_unit_out *o = &r->u[u];
        if (!un->enabled)
            continue;
        ela += o->E_release;
        if (un->kind == HW_CLAMPED_SEA) {
            r->act_pos_J += o->Wm_pos;
            r->act_neg_J += o->Wm_neg;
        }
        if (un->kind != HW_CLAMPED_SEC || un->arm[HW_CLAMPED_KNEE] == 0)
            continue;
        if (un->junction)
            r->et_a_k_J += 0.5 * ((o->W[HW_CLAMPED_ANKLE] + o->W[3]) - o->W[HW_CLAMPED_KNEE]);
        else if (un->arm[HW_CLAMPED_HIP] != 0)
            r->et_k_h_J += 0.5 * (o->W[HW_CLAMPED_HIP] - o->W[HW_CLAMPED_KNEE]);
    }
    r->et_k_h = r->et_k_h_J / MgL;
    r->et_a_k = r->et_a_k_J / MgL;
    r->act_pos = r->act_pos_J / MgL;
    r->act_neg = r->act_neg_J / MgL;
    r->act_net = (r->act_pos_J + r->act_neg_J) / MgL;
    r->ela_pos = ela / MgL;
    r->stride_length = in->speed * in->stride_time;
    r->cmt_one_leg = r->act_pos_J / (in->mass * CL_G * r->stride_length);
    r->cmt = 2.0 * r->cmt_one_leg; /* Eq. 2.8: the force sources of both legs over one stride */
    wholebody(in, r);
}
