/* hillwalk — a walker's powered prosthesis (model file `prosthesis:`): the stand-alone controller
 * of prosthesis/ run as a fixed-rate sampler of the integrator.
 *
 *   prosthesis:
 *     leg: r                 # the leg (legs:) wearing it: its heel and ball points are the switches
 *     ankle: ankle_r         # the joint whose torque it commands
 *     knee: knee_r           # the knee it measures
 *     clutch: AG_r           # optional: the clutch (secs:) its clutch command drives
 *     params: {g_f: 1.2, ...}   # optional overrides of hw_pros_params (model/prosthesis_load.h)
 *
 * At every sample t_k = k·dt (hw_sim_set_sampler: the integration stops exactly there) the walker
 * measures the clinical ankle and knee angles and rates (sign·q + offset, sign·q̇) and the heel and
 * ball contact (the point at or below the ground line, the gait machines' geometric contact), calls
 * hw_pros_step, and holds its torque command (an internal moment, plantarflexor +) as the
 * generalised torque −sign·τ on the ankle coordinate until the next sample; the clutch command's
 * rising edge engages the clutch at the current angles, its falling edge releases it if it has not
 * already released itself at zero stretch.  A sample that changes neither the held torque nor the
 * clutch leaves the integrator running; any other restarts it (the RHS changed: a discontinuity). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/prosthesis_load.h"
#include "model/walker_internal.h"

int hw_walker_prosthesis_read(hw_walker_model *m, const hw_node *P, char *err, size_t n)
{
    hw_walker_prosthesis *pr = &m->pros;
    memset(pr, 0, sizeof *pr);
    pr->clutch = -1;
    if (!P)
        return 0;
    static const char *const keys[] = {"leg", "ankle", "knee", "clutch", "params", NULL};
    int st;
    if ((st = hw_node_expect(P, HW_NODE_MAP, "prosthesis", err, n)) ||
        (st = hw_node_check_keys(P, keys, "prosthesis", err, n)))
        return st;
    const char *leg = NULL, *ankle = NULL, *knee = NULL, *clutch = NULL;
    if ((st = hw_node_string(P, "leg", &leg, err, n)) || (st = hw_node_string(P, "ankle", &ankle, err, n)) ||
        (st = hw_node_string(P, "knee", &knee, err, n)) ||
        (st = hw_node_string_opt(P, "clutch", &clutch, err, n)))
        return st;
    pr->leg = -1;
    for (int l = 0; l < m->ctrl.nlegs; l++)
        if (strcmp(m->ctrl.leg[l].name, leg) == 0)
            pr->leg = l;
    if (pr->leg < 0)
        return hw_node_errorf(hw_node_get(P, "leg"), err, n, HW_ERR_NOTFOUND,
                              "prosthesis.leg: unknown leg '%s' (expected a name from 'legs:')", leg);
    pr->ankle_q = hw_skeleton_q_index(&m->skel, ankle);
    pr->knee_q = hw_skeleton_q_index(&m->skel, knee);
    if (pr->ankle_q < 3 || pr->knee_q < 3 || pr->ankle_q == pr->knee_q)
        return hw_node_errorf(P, err, n, HW_ERR_NOTFOUND,
                              "prosthesis: ankle '%s', knee '%s' (expected two joints of the skeleton)",
                              ankle, knee);
    if (clutch && (pr->clutch = hw_sec_index(&m->secs, clutch)) < 0)
        return hw_node_errorf(hw_node_get(P, "clutch"), err, n, HW_ERR_NOTFOUND,
                              "prosthesis.clutch: no clutch '%s' in 'secs:'", clutch);
    pr->p = hw_pros_default_params();
    const hw_node *pm = hw_node_get(P, "params");
    if (pm && (st = hw_pros_params_read(pm, "prosthesis.params", &pr->p, err, n)))
        return st;
    const int bad = hw_pros_check(&pr->p);
    if (bad) {
        char msg[384];
        hw_pros_check_message(&pr->p, bad, msg, sizeof msg);
        return hw_node_errorf(P, err, n, HW_ERR_INVALID, "prosthesis.params.%s", msg);
    }
    pr->on = 1;
    return 0;
}

/* The controller's measurements at state y. */
static void measure(hw_walker *w, const double *y, hw_pros_in *in)
{
    const hw_walker_model *m = w->m;
    const hw_walker_prosthesis *pr = &m->pros;
    walker_ws *ws = w->ws;
    walker_kin_at(w, ws, y);
    const hw_body_def *ba = &m->skel.body[pr->ankle_q - 2], *bk = &m->skel.body[pr->knee_q - 2];
    const double *q = y + w->off_q, *qd = y + w->off_qd;
    in->ankle = ba->joint_sign * q[pr->ankle_q] + ba->joint_offset;
    in->ankle_vel = ba->joint_sign * qd[pr->ankle_q];
    in->knee = bk->joint_sign * q[pr->knee_q] + bk->joint_offset;
    in->knee_vel = bk->joint_sign * qd[pr->knee_q];
    const hw_ctrl_leg *L = &m->ctrl.leg[pr->leg];
    const int pts[2] = {L->heel, L->ball};
    int on[2];
    for (int j = 0; j < 2; j++) {
        const hw_point_def *pd = &m->skel.point[pts[j]];
        double pos[2], vel[2];
        hw_kin_point(&m->skel, &ws->kin, pd->body, pd->r, pos, vel);
        on[j] = pos[1] - m->contact.ground_y <= 0.0;
    }
    in->heel = on[0];
    in->toe = on[1];
}

/* Apply the output: the held generalised torque and the clutch edge.  Returns 1 if anything the
 * RHS reads changed. */
static int apply(hw_walker *w, double t, const double *y, const hw_pros_out *o, int was_clutch)
{
    const hw_walker_model *m = w->m;
    const hw_walker_prosthesis *pr = &m->pros;
    const double Q = -m->skel.body[pr->ankle_q - 2].joint_sign * o->torque;
    int changed = Q != w->pros_Q;
    w->pros_Q = Q;
    if (pr->clutch >= 0 && o->clutch != was_clutch) {
        const hw_sec_def *d = &m->secs.sec[pr->clutch];
        hw_sec_state *ss = &w->sec[pr->clutch];
        double th[HW_SEC_MAX_JOINTS];
        walker_kin_at(w, w->ws, y);
        hw_sec_angles(d, &m->skel, ((walker_ws *)w->ws)->kin.q, NULL, th, NULL);
        if (o->clutch) {
            hw_sec_engage(d, ss, th, t);
            changed = 1;
        } else if (ss->engaged) {
            hw_sec_release(d, ss, th, t);
            changed = 1;
        }
    }
    return changed;
}

static void trace(hw_walker *w, double t, const hw_pros_in *in)
{
    if (!w->pros_trace || w->pros_ntrace >= w->pros_trace_cap)
        return;
    const int c = w->m->pros.clutch;
    w->pros_trace[w->pros_ntrace++] = (hw_walker_pros_sample){
        t, *in, w->pros_out, w->pros_Q, c >= 0 ? w->sec[c].engaged : 0};
}

static int sample(double t, double *y, void *user)
{
    hw_walker *w = user;
    const hw_walker_prosthesis *pr = &w->m->pros;
    hw_pros_in in;
    measure(w, y, &in);
    const int was = w->pros_out.clutch;
    hw_pros_step(&w->pros_st, &pr->p, &in, &w->pros_out);
    w->pros_samples++;
    const int changed = apply(w, t, y, &w->pros_out, was);
    trace(w, t, &in);
    return changed ? HW_SIM_CONTINUE : HW_SIM_UNCHANGED;
}

int hw_walker_prosthesis_add(hw_walker *w, char *err, size_t n)
{
    if (!w->m->pros.on)
        return 0;
    const int st = hw_sim_set_sampler(w->sim, w->m->pros.p.dt, sample, w);
    return st < 0 ? hw_errorf(err, n, st, "walker: cannot sample the prosthesis every %g s: %s",
                              w->m->pros.p.dt, hw_status_string(st))
                  : 0;
}

int hw_walker_prosthesis_start(hw_walker *w, const double *y0)
{
    w->pros_Q = 0.0;
    w->pros_samples = 0;
    w->pros_ntrace = 0;
    memset(&w->pros_out, 0, sizeof w->pros_out);
    if (!w->m->pros.on)
        return 0;
    hw_pros_in in;
    measure(w, y0, &in);
    const int bad = hw_pros_init(&w->pros_st, &w->m->pros.p, &in);
    if (bad)
        return HW_ERR_INVALID;
    hw_pros_step(&w->pros_st, &w->m->pros.p, &in, &w->pros_out); /* sample 0, at t = 0 */
    w->pros_samples = 1;
    apply(w, 0.0, y0, &w->pros_out, 0);
    trace(w, 0.0, &in);
    return 0;
}
