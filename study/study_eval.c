/* hillwalk — one study evaluation: the walker with a parameter vector, its gait summary, the
 * objectives and the constraint violations (study/study.h; ARCHITECTURE.md, "The Chapter 3 study"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/study.h"

/* Hip height above the lower of the first leg's heel and ball with every coordinate at 0 (the
 * standing leg length, ground to hip joint), or NaN if the model has no hip point or legs. */
static double model_leg_length(const hw_walker_model *m)
{
    if (m->hip_point < 0 || m->ctrl.nlegs < 1)
        return NAN;
    double q[HW_MAX_Q] = {0}, qd[HW_MAX_Q] = {0};
    hw_kin k;
    hw_kin_update(&m->skel, q, qd, &k);
    int pts[3] = {m->hip_point, m->ctrl.leg[0].heel, m->ctrl.leg[0].ball};
    double y[3];
    for (int i = 0; i < 3; i++) {
        if (pts[i] < 0)
            return NAN;
        const hw_point_def *p = &m->skel.point[pts[i]];
        double pos[2], vel[2];
        hw_kin_point(&m->skel, &k, p->body, p->r, pos, vel);
        y[i] = pos[1];
    }
    return y[0] - fmin(y[1], y[2]);
}

int hw_study_eval_init(hw_study_eval *e, const hw_study *s, char *err, size_t n)
{
    memset(e, 0, sizeof *e);
    e->s = s;
    e->model = malloc(sizeof *e->model);
    e->ref = malloc(sizeof *e->ref);
    if (!e->model || !e->ref) {
        hw_study_eval_deinit(e);
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    }
    char msg[768];
    int st = hw_study_model_load(s, e->model, msg, sizeof msg);
    if (st) {
        hw_study_eval_deinit(e);
        return hw_errorf(err, n, st, "%s: model: %s", s->path, msg);
    }
    if (s->duration > 0)
        e->model->duration = s->duration;
    if ((st = hw_refdata_load(e->ref, s->ref, msg, sizeof msg))) {
        hw_study_eval_deinit(e);
        return hw_errorf(err, n, st, "reference curves: %s", msg);
    }
    e->leg_length = s->leg_length > 0 ? s->leg_length : model_leg_length(e->model);
    if (!(e->leg_length > 0)) {
        hw_study_eval_deinit(e);
        return hw_errorf(err, n, HW_ERR_INVALID,
                         "%s: the model has no hip point (hip_l) or legs to measure the leg length "
                         "from; expected 'leg_length: <m>' in the study file", s->path);
    }
    e->min_strides = s->min_strides;
    if (e->min_strides <= 0) {
        double d = e->model->duration / 2.0;
        e->min_strides = d < 1.0 ? 1 : d > 100000.0 ? 100000 : (int)d;
    }
    return 0;
}

void hw_study_eval_deinit(hw_study_eval *e)
{
    free(e->model);
    free(e->ref);
    e->model = NULL;
    e->ref = NULL;
}

/* Forward hip (base) position at time t from the record (the last sample at or before t). */
static double hip_x_at(const hw_walker *w, double t)
{
    int i = hw_walker_rec_index(w, t);
    return i < 0 ? 0.0 : w->rec[i].q[0];
}

/* Steps: touch-downs of the leg state machine (machine 0, swing -> stance) that alternate legs and
 * come after at least 0.2 leg lengths of forward hip travel since the last counted one.  A leg's
 * repeated touch-down (a dragging toe's contact chatter, a bounce) and stepping in place are not
 * steps, so they cannot buy progress. */
static int steps_forward(const hw_walker *w, double leg_length)
{
    const hw_ctrl *c = &w->m->ctrl;
    if (c->nmachines < 1 || w->nrec < 1)
        return 0;
    int stance = hw_ctrl_state_index(c, 0, "stance"), swing = hw_ctrl_state_index(c, 0, "swing");
    int n = 0, last = -1;
    double x_last = w->rec[0].q[0];
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *r = &w->cd.log[i];
        if (r->machine != 0 || r->to != stance || r->from != swing || r->leg == last)
            continue;
        double x = hip_x_at(w, r->t);
        if (x - x_last < 0.2 * leg_length)
            continue;
        n++;
        last = r->leg;
        x_last = x;
    }
    return n;
}

/* An objective's value from the gait measures (a cost's COT, 1 − an R). */
static double objective_value(int o, const hw_study_result *r)
{
    switch (o) {
    case HW_STUDY_COT_METAB: return r->cot_metab;
    case HW_STUDY_COT_MECH: return r->cot_mech;
    case HW_STUDY_ONE_MINUS_R: return 1.0 - r->R_mean;
    case HW_STUDY_ONE_MINUS_R_MOMENT: return 1.0 - r->R_moment_mean;
    case HW_STUDY_ONE_MINUS_R_HIP: return 1.0 - r->R[0];
    case HW_STUDY_ONE_MINUS_R_KNEE: return 1.0 - r->R[1];
    case HW_STUDY_ONE_MINUS_R_ANKLE: return 1.0 - r->R[2];
    default: /* HW_STUDY_ONE_MINUS_MIN_R; a NaN R makes it NaN, as it does the mean */
        return isnan(r->R[0]) || isnan(r->R[1]) || isnan(r->R[2])
                   ? (double)NAN
                   : 1.0 - fmin(r->R[0], fmin(r->R[1], r->R[2]));
    }
}

/* Objectives and violations from the gait measures (study.h, "Constraints and falls"). */
static void score(const hw_study *s, int min_strides, hw_study_result *r)
{
    double progress = r->D + (double)r->N;
    if (r->outcome != HW_WALKER_COMPLETED) {
        r->cost1 = progress > 0 ? 10.0 / progress : HUGE_VAL; /* Eq. 3.12, the literal branch */
        r->v_fall = s->fall_base + s->fall_scale / fmax(progress, s->fall_min_progress);
    } else if (r->steady) {
        r->cost1 = r->cot_metab;
        r->v_fall = 0.0;
    } else {
        /* completed without walking (stood, stepped in place, or too few strides): progress P =
           the lesser of strides / min_strides and D / min_strides (one leg length a stride), so
           each stride and each metre forward is less infeasible; never below a walker's 0 nor
           above a fall's base */
        r->cost1 = r->cot_metab;
        double ps = (double)r->strides / min_strides, pd = r->D / min_strides;
        double P = fmin(fmin(ps, pd), 1.0);
        r->v_fall = s->fall_base * fmax(1.0 - P, 1e-3);
    }
    r->v_speed = 0.0;
    r->v_limit = 0.0;
    if (r->v_fall == 0.0 && s->lim_on)
        for (int k = 0; k < 4; k++) {
            const double b = s->lim_max[k], W = k == 0 ? r->limit_work : r->limit_joint[k - 1];
            if (b >= 0.0 && W > b)
                r->v_limit += (W - b) / b;
        }
    if (r->v_fall == 0.0 && s->ang_joint >= 0 && r->angle_least < s->ang_min_deg)
        r->v_limit += (s->ang_min_deg - r->angle_least) / 10.0;
    if (r->v_fall == 0.0 && s->angx_joint >= 0 && r->angle_most > s->ang_max_deg)
        r->v_limit += (r->angle_most - s->ang_max_deg) / 10.0;
    if (r->v_fall == 0.0 && s->speed_on) {
        if (r->speed < s->speed_lo)
            r->v_speed = s->speed_lo - r->speed;
        else if (r->speed > s->speed_hi)
            r->v_speed = r->speed - s->speed_hi;
    }
    double lit = 10.0 / fmax(progress, s->fall_min_progress);
    for (int j = 0; j < s->nobj; j++) {
        double v = objective_value(s->obj[j], r);
        if (r->v_fall > 0.0) /* no steady gait: the literal cost₁ and R = 0 */
            v = s->obj[j] == HW_STUDY_COT_METAB || s->obj[j] == HW_STUDY_COT_MECH ? lit : 1.0;
        r->f[j] = v;
    }
}

int hw_study_evaluate(const hw_study_eval *e, const double *x, hw_study_result *r, char *err,
                      size_t n)
{
    const hw_study *s = e->s;
    memset(r, 0, sizeof *r);
    hw_walker_model *m = malloc(sizeof *m);
    hw_gait_summary *g = malloc(sizeof *g);
    hw_walker w;
    int st = 0, have_w = 0;
    if (!m || !g) {
        st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
        goto done;
    }
    memcpy(m, e->model, sizeof *m);
    for (int i = 0; i < s->nvar && st == 0; i++)
        st = hw_walker_set_param(m, s->var[i].key, x[i], err, n);
    if (st || (st = hw_walker_init(&w, m, err, n)))
        goto done;
    have_w = 1;
    if ((st = hw_walker_run(&w))) {
        hw_errorf(err, n, st, "%s", w.message);
        goto done;
    }
    char msg[256];
    if (hw_gait_summarise_ref(&w, e->ref, g, msg, sizeof msg) != 0) {
        /* fewer than 2 samples (a run ending at once): nothing walked */
        g->distance = 0.0;
        g->steps = 0;
        g->strides_used = 0;
        g->strides = 0;
    }
    r->outcome = w.outcome;
    r->time = w.t_end;
    r->distance = g->distance;
    r->D = g->distance / e->leg_length;
    r->N = steps_forward(&w, e->leg_length);
    r->strides_used = g->strides_used;
    r->strides = g->sequence_ok;
    r->speed = g->speed;
    r->cot_metab = g->cot_metab;
    r->cot_mech = g->cot_mech;
    for (int k = 0; k < 3; k++)
        r->R[k] = g->R_angle[k];
    r->R_mean = g->R_angle_mean;
    r->R_moment_mean = g->R_moment_mean;
    r->steady = w.outcome == HW_WALKER_COMPLETED && g->strides_used >= 1 &&
                r->strides >= e->min_strides && r->D >= e->min_strides && isfinite(r->speed);
    for (int j = 0; j < s->nobj && r->steady; j++)
        if (!isfinite(objective_value(s->obj[j], r)))
            r->steady = 0;
    r->limit_work = NAN;
    r->angle_least = NAN;
    r->angle_most = NAN;
    if (r->steady && s->ang_joint >= 0) {
        double lo = HUGE_VAL;
        for (int i = s->ang_from; i <= s->ang_to; i++)
            lo = fmin(lo, g->angle_mean[s->ang_joint][i]);
        r->angle_least = lo;
        if (!isfinite(lo)) /* no mean cycle: not a walker the bound can judge */
            r->steady = 0;
    }
    if (r->steady && s->angx_joint >= 0) {
        double hi = -HUGE_VAL;
        for (int i = s->angx_from; i <= s->angx_to; i++)
            hi = fmax(hi, g->angle_mean[s->angx_joint][i]);
        r->angle_most = hi;
        if (!isfinite(hi))
            r->steady = 0;
    }
    if (r->steady) {
        hw_limit_work lw;
        if ((st = hw_gait_limit_work(&w, g, &lw)) != 0) {
            hw_errorf(err, n, st, "soft limit work: out of memory");
            goto done;
        }
        r->limit_work = lw.absorbed;
        for (int j = 0; j < 3; j++)
            r->limit_joint[j] = fmax(0.0 - lw.neg[0][j], 0.0 - lw.neg[1][j]);
    }
    score(s, e->min_strides, r);
done:
    if (have_w)
        hw_walker_deinit(&w);
    free(m);
    free(g);
    return st;
}

void hw_study_result_pack(const hw_study_result *r, double *a)
{
    double v[HW_STUDY_NAUX] = {(double)r->outcome, (double)r->steady, r->time, r->distance, r->D,
                               (double)r->N, (double)r->strides_used, r->speed, r->cot_metab,
                               r->cot_mech, r->R[0], r->R[1], r->R[2], r->R_mean,
                               r->R_moment_mean, r->cost1, r->limit_work};
    memcpy(a, v, sizeof v);
}

void hw_study_result_unpack(const double *a, int nobj, const double *f, hw_study_result *r)
{
    memset(r, 0, sizeof *r);
    r->outcome = (int)a[0];
    r->steady = (int)a[1];
    r->time = a[2];
    r->distance = a[3];
    r->D = a[4];
    r->N = (int)a[5];
    r->strides_used = (int)a[6];
    r->speed = a[7];
    r->cot_metab = a[8];
    r->cot_mech = a[9];
    for (int k = 0; k < 3; k++)
        r->R[k] = a[10 + k];
    r->R_mean = a[13];
    r->R_moment_mean = a[14];
    r->cost1 = a[15];
    r->limit_work = a[16];
    for (int j = 0; j < nobj; j++)
        r->f[j] = f[j];
}
