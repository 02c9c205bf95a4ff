/* hillwalk — reading a model's number by its parameter path (model/walker.h, hw_walker_get_param):
 * the inverse of hw_walker_set_param for the numbers a study tunes (muscles, controller terms,
 * clutches, ligaments, Achilles junctions, named transitions, the prosthesis controller's
 * parameters, run values). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/walker_internal.h"

static int get_one(const hw_walker_model *m, const char *path, double *v)
{
    char a[2 * HW_NAME_MAX], b[2 * HW_NAME_MAX];
    const char *dot1 = strchr(path, '.'), *last = strrchr(path, '.');
    if (!dot1 || (size_t)(dot1 - path) >= sizeof a)
        return HW_ERR_NOTFOUND;
    snprintf(a, sizeof a, "%.*s", (int)(dot1 - path), path);
    const char *key = last + 1;
    const char *mid = dot1 + 1; /* between the first and the last dot ("" for run.<key>) */
    if (last < mid || (size_t)(last - mid) >= sizeof b) {
        b[0] = '\0';
    } else {
        snprintf(b, sizeof b, "%.*s", (int)(last - mid), mid);
    }
    if (strcmp(a, "muscles") == 0 && strncmp(b, "list.", 5) == 0) {
        int i = hw_muscle_index(&m->mus, b + 5);
        if (i < 0)
            return HW_ERR_NOTFOUND;
        const hw_muscle_def *md = &m->mus.m[i];
        const hw_hill_params *p = &md->p;
        const char *const keys[] = {"Fmax", "l_opt", "l_slack", "w", "c", "N", "K", "k_se",
                                    "eps_ref", "tau", "s_min", "s_max", "a_pre", "slow_twitch",
                                    "mass"};
        const double val[] = {p->Fmax, p->l_opt, p->l_slack, p->w, p->c, p->N, p->K, p->k_se,
                              p->eps_ref, p->tau, p->s_min, p->s_max, p->a_pre, p->slow_twitch,
                              p->mass};
        if (strcmp(key, "v_max") == 0) {
            *v = md->v_max_lopt;
            return 0;
        }
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
            if (strcmp(key, keys[k]) == 0) {
                *v = val[k];
                return 0;
            }
        return HW_ERR_NOTFOUND;
    }
    if (strcmp(a, "controllers") == 0 && strncmp(b, "terms.", 6) == 0) {
        const hw_ctrl *c = &m->ctrl;
        for (int i = 0; i < c->nterms; i++) {
            const hw_ctrl_term *t = &c->term[i];
            if (strcmp(t->name, b + 6) != 0)
                continue;
            if (strcmp(key, "kp") == 0)
                *v = t->kp;
            else if (strcmp(key, "kd") == 0)
                *v = t->kd;
            else if (strcmp(key, "gain") == 0)
                *v = t->sensor == HW_SENS_CONST ? t->c_gain : t->gain;
            else if (strcmp(key, "const") == 0 && t->sensor == HW_SENS_CONST)
                *v = t->c_value;
            else if (strcmp(key, "x0") == 0)
                *v = t->x0;
            else if (strcmp(key, "x0_deg") == 0)
                *v = t->x0 / HW_DEG;
            else if (strcmp(key, "delay") == 0 && t->delay >= 0 && t->delay < c->ndelays)
                *v = c->delay[t->delay];
            else
                return HW_ERR_NOTFOUND;
            return 0;
        }
        return HW_ERR_NOTFOUND;
    }
    if (strcmp(a, "secs") == 0 || strcmp(a, "ligaments") == 0 || strcmp(a, "springs") == 0 ||
        strcmp(a, "achilles") == 0) {
        const hw_sec_set *set = &m->secs;
        if (a[0] == 's' && a[1] == 'e') {
            int i = hw_sec_index(set, b);
            if (i < 0 || strcmp(key, "stiffness") != 0)
                return HW_ERR_NOTFOUND;
            *v = set->sec[i].k;
            return 0;
        }
        if (a[0] == 'a') {
            int i = hw_junction_index(set, b);
            if (i < 0)
                return HW_ERR_NOTFOUND;
            if (strcmp(key, "stiffness") == 0)
                *v = set->junction[i].k_achilles;
            else if (strcmp(key, "rest_length") == 0)
                *v = set->junction[i].l_achilles;
            else
                return HW_ERR_NOTFOUND;
            return 0;
        }
        int i = hw_spring_index(set, b);
        if (i < 0 || set->spring[i].kind != HW_SPRING_LIGAMENT)
            return HW_ERR_NOTFOUND;
        if (strcmp(key, "stiffness") == 0)
            *v = set->spring[i].k;
        else if (strcmp(key, "angle") == 0)
            *v = set->spring[i].bound;
        else if (strcmp(key, "angle_deg") == 0)
            *v = set->spring[i].bound / HW_DEG;
        else
            return HW_ERR_NOTFOUND;
        return 0;
    }
    if (strcmp(a, "state_machines") == 0 && (strcmp(key, "ref") == 0 || strcmp(key, "ref_deg") == 0)) {
        const char *tr = strstr(b, ".transitions.");
        if (!tr)
            return HW_ERR_NOTFOUND;
        char mname[2 * HW_NAME_MAX];
        snprintf(mname, sizeof mname, "%.*s", (int)(tr - b), b);
        const int mi = hw_ctrl_machine_index(&m->ctrl, mname);
        if (mi < 0)
            return HW_ERR_NOTFOUND;
        const hw_ctrl_machine *M = &m->ctrl.machine[mi];
        for (int k = 0; k < M->ntrans; k++)
            if (strcmp(M->trans[k].name, tr + 13) == 0) {
                *v = key[3] ? M->trans[k].ref / HW_DEG : M->trans[k].ref;
                return 0;
            }
        return HW_ERR_NOTFOUND;
    }
    if (strcmp(a, "prosthesis") == 0 && strcmp(b, "params") == 0 && m->pros.on) {
        for (int i = 0; i < hw_pros_param_count(); i++)
            if (strcmp(hw_pros_param_info_at(i)->name, key) == 0) {
                hw_pros_params pp = m->pros.p;
                *v = *hw_pros_param_field(&pp, i);
                return 0;
            }
        return HW_ERR_NOTFOUND;
    }
    if (strcmp(a, "run") == 0 && dot1 == last) {
        if (strcmp(key, "duration") == 0)
            *v = m->duration;
        else if (strcmp(key, "fall_height") == 0)
            *v = m->fall_height;
        else if (strcmp(key, "ground_sink") == 0)
            *v = m->ground_sink;
        else
            return HW_ERR_NOTFOUND;
        return 0;
    }
    return HW_ERR_NOTFOUND;
}

/* "$leg" replaced by leg l's name into out[n]. */
static void leg_path(const hw_walker_model *m, const char *name, int l, char *out, size_t n)
{
    size_t o = 0;
    for (const char *p = name; *p && o + 1 < n;) {
        if (strncmp(p, "$leg", 4) == 0) {
            for (const char *q = m->ctrl.leg[l].name; *q && o + 1 < n; q++)
                out[o++] = *q;
            p += 4;
        } else {
            out[o++] = *p++;
        }
    }
    out[o] = '\0';
}

int hw_walker_get_param(const hw_walker_model *m, const char *name, double *value, char *err,
                        size_t n)
{
    char path[4 * HW_NAME_MAX];
    int have = 0;
    double first = 0.0;
    const char *p = name;
    for (;;) { /* each '+'-joined path and each leg copy: one value */
        const char *plus = strchr(p, '+');
        size_t len = plus ? (size_t)(plus - p) : strlen(p);
        if (len == 0 || len >= sizeof path)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': expected paths joined by "
                             "'+' (a.kp+b.kp)", name);
        char one[4 * HW_NAME_MAX];
        snprintf(one, sizeof one, "%.*s", (int)len, p);
        const int legs = strstr(one, "$leg") ? m->ctrl.nlegs : 1;
        if (legs == 0)
            return hw_errorf(err, n, HW_ERR_NOTFOUND, "parameter '%s': the model has no legs", name);
        for (int l = 0; l < legs; l++) {
            if (strstr(one, "$leg"))
                leg_path(m, one, l, path, sizeof path);
            else
                snprintf(path, sizeof path, "%s", one);
            double v;
            if (get_one(m, path, &v) != 0)
                return hw_errorf(err, n, HW_ERR_NOTFOUND,
                                 "parameter '%s': '%s' is not a number this model can report "
                                 "(muscles, controller terms, clutches, ligaments, Achilles, named "
                                 "transitions, prosthesis.params, run)", name, path);
            if (have && !(v == first))
                return hw_errorf(err, n, HW_ERR_INVALID,
                                 "parameter '%s': its paths differ (%.17g and %.17g at %s): "
                                 "expected one value", name, first, v, path);
            first = v;
            have = 1;
        }
        if (!plus)
            break;
        p = plus + 1;
    }
    *value = first;
    return 0;
}
