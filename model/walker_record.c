/* hillwalk — the walker's record: one hw_walker_sample per output time (coordinates, joint moments
 * and clinical angles per leg, ground forces and centres of pressure, activations and MTU forces,
 * energies, machine states), written from the output callback into a buffer that grows by
 * doubling. */
#define _DEFAULT_SOURCE /* madvise(MADV_HUGEPAGE) where available (record buffer, below) */
#include "model/walker_internal.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

/* Storage for n record samples, contents undefined (hw_walker_record clears each sample it
 * writes).  The 1 ms record of a 20 s run is ~25 MB, written once; with 4 KiB pages its first
 * touch costs thousands of page faults, so where the system offers transparent huge pages on
 * request the buffer is 2 MiB aligned and advised, and faults in a few huge pages instead.
 * Freed with free(). */
hw_walker_sample *hw_walker_record_alloc(size_t n)
{
#if defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    size_t bytes = n * sizeof(hw_walker_sample);
    if (bytes >= huge && n <= ((size_t)-1 - huge) / sizeof(hw_walker_sample)) {
        bytes = (bytes + huge - 1) / huge * huge;
        void *p = aligned_alloc(huge, bytes);
        if (p) {
            (void)madvise(p, bytes, MADV_HUGEPAGE); /* a hint: failure only costs page faults */
            return p; /* not zeroed: hw_walker_record clears each sample it writes */
        }
    }
#endif
    return malloc(n * sizeof(hw_walker_sample));
}

/* Recording at output times. */
int hw_walker_record(double t, const double *y, void *user)
{
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    if (w->nrec >= w->caprec) {
        /* grow the record (outside the RHS: output callback); failure stops the run cleanly */
        size_t cap = (size_t)w->caprec * 2;
        hw_walker_sample *p = cap <= (size_t)INT_MAX && cap <= SIZE_MAX / sizeof *p
                                ? realloc(w->rec, cap * sizeof *p)
                                : NULL;
        if (!p) {
            w->rec_oom = 1;
            snprintf(w->message, sizeof w->message,
                     "out of memory: cannot grow the %g ms record beyond %d samples at t = %.3f s",
                     1e3 * m->output_dt, w->caprec, t);
            return HW_SIM_STOP;
        }
        w->rec = p;
        w->caprec = (int)cap;
    }
    hw_walker_sample *s = &w->rec[w->nrec++];
    memset(s, 0, sizeof *s); /* the buffer is not zeroed (hw_walker_record_alloc); grf/cop add up */
    s->t = t;
    walker_kin_at(w, ws, y);
    memcpy(s->q, ws->kin.q, sizeof s->q);
    memcpy(s->qd, ws->kin.qd, sizeof s->qd);
    /* Joint moments: muscles (MTU force F_SE from l_MTU and l_CE alone: the stimulation, the
     * delayed snapshots and the force-velocity balance do not enter it), then limits and clutches,
     * summed in the RHS's order.  The snapshot and stimulation caches are left as the RHS left
     * them. */
    for (int i = 0; i < w->nq; i++)
        ws->Qm[i] = 0.0;
    walker_geometry_at(w, ws, ws->kin.q);
    double e_sec[HW_MAX_SECS] = {0}; /* stored energy of each engaged clutch now, J */
    for (int j = 0; j < m->secs.nj; j++) { /* as the RHS: junction lengths and torques */
        hw_junction_out jo;
        walker_junction_eval(w, j, ws->kin.q, y, &jo);
        const int si = ws->jdef[j].sec;
        if (ws->jdef[j].muscle >= 0)
            ws->lm[ws->jdef[j].muscle] = jo.l_mtu;
        hw_junction_add_torques(&ws->jdef[j], si >= 0 ? &m->secs.sec[si] : NULL, &m->skel, &jo,
                                ws->Qm);
        if (si >= 0 && w->sec[si].engaged) {
            const double e = 0.5 * m->secs.sec[si].k * jo.s_sec * jo.s_sec;
            if (jo.s_sec > 0.0)
                e_sec[si] = e;
            if (jo.s_sec > 0.0 && e > w->sec_e_max[si])
                w->sec_e_max[si] = e;
        }
    }
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        s->force[i] = hw_hill_mtu_force(&md->p, ws->lm[i], y[w->off_a + i], y[w->off_l + i]);
        if (ws->mus_junction[i] < 0)
            hw_geom_add_torques_arms(&md->g, ws->arm[i], s->force[i], ws->Qm);
    }
    hw_walker_passive_torques(w, &ws->kin, ws->Qm);
    for (int i = 0; i < m->secs.n; i++) {
        if (!w->sec[i].engaged)
            continue;
        double th[HW_SEC_MAX_JOINTS];
        hw_sec_out so;
        hw_sec_angles(&m->secs.sec[i], &m->skel, ws->kin.q, NULL, th, NULL);
        if (hw_sec_eval(&m->secs.sec[i], &w->sec[i], th, NULL, &so) == 0) {
            if (m->secs.sec[i].junction < 0)
                e_sec[i] = so.energy;
            if (so.energy > w->sec_e_max[i])
                w->sec_e_max[i] = so.energy;
        }
    }
    for (int i = 0; i < m->secs.n; i++) { /* a clutch's positive work: its stored energy given back */
        if (w->sec[i].engaged && w->sec_e_prev[i] > e_sec[i])
            w->sec_w_pos[i] += w->sec_e_prev[i] - e_sec[i];
        else if (!w->sec[i].engaged && w->sec_e_prev[i] > 0.0) /* released between the samples */
            w->sec_w_pos[i] += w->sec_e_prev[i];
        w->sec_e_prev[i] = w->sec[i].engaged ? e_sec[i] : 0.0;
    }
    /* each muscle's metabolic rate at this sample (a local Hill evaluation: the RHS caches are
     * left as they are), integrated by the trapezoid rule over the output times */
    const double dt_rec = w->nrec > 1 ? t - w->rec[w->nrec - 2].t : 0.0;
    for (int i = 0; i < w->nm; i++) {
        const hw_muscle_def *md = &m->mus.m[i];
        hw_hill_out o;
        double rate = 0.0;
        if (hw_hill_derivs(&md->p, ws->lm[i], ws->S[i], y[w->off_a + i], y[w->off_l + i], &o) == 0) {
            hw_metab_in in = hw_metab_in_from(&o, y[w->off_a + i], y[w->off_l + i]);
            rate = hw_metab_rate(m->mus.metab, &md->p, &in);
        }
        if (!isfinite(rate))
            rate = 0.0;
        w->mus_metab[i] += 0.5 * dt_rec * (rate + w->mus_met_prev[i]);
        w->mus_met_prev[i] = rate;
    }
    for (int i = 0; i < w->nm; i++)
        s->act[i] = y[w->off_a + i];
    hw_contact_eval(&m->contact, &w->cst, &m->skel, &ws->kin, &ws->cout, NULL);
    double copn[2] = {0, 0};
    for (int i = 0; i < m->contact.n; i++) {
        int leg = ws->point_leg[i];
        if (leg < 0 || leg > 1)
            continue;
        s->grf[leg][0] += ws->cout.f[i][0];
        s->grf[leg][1] += ws->cout.f[i][1];
        s->cop[leg] += ws->cout.pos[i][0] * ws->cout.f[i][1];
        copn[leg] += ws->cout.f[i][1];
    }
    for (int l = 0; l < 2; l++)
        s->cop[l] = copn[l] > 1e-6 ? s->cop[l] / copn[l] : (double)NAN;
    /* moments and clinical angles per leg: bodies thigh, shank, foot of the leg (by joint names,
     * looked up once in hw_walker_init) */
    for (int l = 0; l < m->ctrl.nlegs && l < 2; l++)
        for (int j = 0; j < 3; j++) {
            int qi = ws->rec_q[l][j];
            if (qi < 3)
                continue;
            int b = qi - 2;
            double sg = m->skel.body[b].joint_sign;
            s->moment[l][j] = -sg * ws->Qm[qi];
            s->angle[l][j] = hw_kin_clinical_angle(&m->skel, &ws->kin, b);
        }
    s->metab = y[w->off_e];
    s->work_pos = y[w->off_e + 1];
    s->energy_mech = hw_kin_kinetic_energy(&m->skel, &ws->kin) +
                     hw_kin_potential_energy(&m->skel, &ws->kin);
    for (int l = 0; l < 2; l++)
        s->state[l] = m->ctrl.nmachines > 0 ? w->cd.state[0][l] : 0;
    if (w->trace_units)
        hw_walker_trace_record(w, y);
    if (w->observer)
        w->observer(w->observer_ctx, w, s, y);
    return HW_SIM_CONTINUE;
}
