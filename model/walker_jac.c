/* hillwalk — the walker's analytic Jacobian columns (model file integrator: {jacobian: analytic}).
 *
 * Block by block, the columns of each muscle's activation a_i and CE length l_i (core/sim.h: user
 * Jacobian columns; every other column stays a coloured finite difference):
 *   ∂ȧ_i/∂a_i = −1/τ, ∂l̇_i/∂a_i, ∂l̇_i/∂l_i     the muscle's own Hill laws (hw_hill_jacobian);
 *   ∂q̈/∂l_i = M(q)⁻¹ r_i ∂F_SE,i/∂l_i          the sparse muscle → joint map (moment arms r_i),
 *                                               then the tree-sparse LᵀDL factor the RHS holds.
 * Nothing else reads a or l_CE in the right-hand side (the energy rows are outside the pattern), so
 * these columns are complete when (a) the stimulations do not depend on the state now (no delay-0
 * sensor: ws->stim_cacheable) and (b) the muscle's MTU length and torque are its own geometry's (not
 * an Achilles junction's, whose balance couples l_CE to the clutch).  Columns outside (a) and (b) stay
 * finite differences.  The 14 l_CE columns of GH2010 pairwise share the q̈ rows, so they cost 14 of
 * the 32 colours; filled here, the finite differences need 18. */
#include "model/walker_internal.h"

#include <string.h>

/* This run's positions of each analytic entry in the Jacobian's values (the pattern is fixed once
 * the integrator is built). */
static void jac_positions(hw_walker *w, walker_ws *ws)
{
    for (int i = 0; i < w->nm; i++) {
        const int ca = w->off_a + i, cl = w->off_l + i;
        long *p = ws->jac_pos[i];
        p[0] = hw_sim_jac_index(w->sim, ca, ca);
        p[1] = hw_sim_jac_index(w->sim, cl, ca);
        p[2] = hw_sim_jac_index(w->sim, cl, cl);
        for (int k = 0; k < w->nq; k++)
            p[3 + k] = hw_sim_jac_index(w->sim, w->off_qd + k, cl);
    }
    ws->jac_ready = 1;
}

static int walker_jac(double t, const double *y, const double *f, hw_sim_jac *J, void *user)
{
    (void)f;
    hw_walker *w = user;
    walker_ws *ws = w->ws;
    const hw_walker_model *m = w->m;
    const int nq = w->nq;
    /* the caches (kinematics, M's factor, geometry, Hill outputs) at y: hits when the last RHS
     * call was at y, as it usually is when CVODE asks for a Jacobian */
    if (hw_walker_rhs(t, y, ws->jac_f, w) != 0 || ws->fact_st != 0)
        return 1;
    if (!ws->jac_ready)
        jac_positions(w, ws);
    double *val = hw_sim_jac_values(J);
    /* M⁻¹ e_k of every spanned coordinate: one solve each, shared by the muscles spanning it */
    for (int k = 0; k < nq; k++) {
        if (!ws->jac_q[k])
            continue;
        for (int r = 0; r < nq; r++)
            ws->jac_Q[r] = r == k ? 1.0 : 0.0;
        if (hw_dyn_solve(&m->skel, ws->dH, ws->jac_zero, ws->jac_Q, ws->jac_minv[k], ws->work) != 0)
            return 1;
    }
    for (int i = 0; i < w->nm; i++) {
        if (!ws->jac_mus[i])
            continue;
        const hw_muscle_def *md = &m->mus.m[i];
        const long *p = ws->jac_pos[i];
        hw_hill_jac d;
        if (hw_hill_jacobian(&md->p, ws->lm[i], y[w->off_a + i], y[w->off_l + i], &ws->hout[i], &d) != 0)
            return 1;
        if (p[0] >= 0)
            val[p[0]] = d.da_da;
        if (p[1] >= 0)
            val[p[1]] = d.dv_da;
        if (p[2] >= 0)
            val[p[2]] = d.dv_dl;
        if (d.dF_dl == 0.0)
            continue; /* slack tendon: no q̈ entry */
        /* ∂Q/∂l_CE = r ∂F_SE/∂l_CE (the muscle's torque map at unit force, times ∂F), then M⁻¹ */
        for (int k = 0; k < nq; k++)
            ws->jac_Q[k] = 0.0;
        hw_geom_add_torques_arms(&md->g, ws->arm[i], d.dF_dl, ws->jac_Q);
        for (int r = 0; r < nq; r++) {
            if (p[3 + r] < 0)
                continue;
            double s = 0.0;
            for (int k = 0; k < nq; k++)
                if (ws->jac_q[k] && ws->jac_Q[k] != 0.0)
                    s += ws->jac_minv[k][r] * ws->jac_Q[k]; /* M symmetric: (M⁻¹)_rk = (M⁻¹ e_k)_r */
            val[p[3 + r]] = s;
        }
    }
    return 0;
}
int hw_walker_jac_declare(hw_walker *w, char *err, size_t n)
{
    walker_ws *ws = w->ws;
    memset(ws->jac_mus, 0, sizeof ws->jac_mus);
    memset(ws->jac_zero, 0, sizeof ws->jac_zero);
    memset(ws->jac_q, 0, sizeof ws->jac_q);
    ws->jac_ready = 0;
    if (!ws->stim_cacheable || w->nm == 0)
        return 0;
    int st = hw_sim_set_jacobian(w->sim, walker_jac, w);
    for (int i = 0; i < w->nm && st == 0; i++) {
        if (ws->mus_junction[i] >= 0)
            continue;
        ws->jac_mus[i] = 1;
        const hw_mtu_geom *g = &w->m->mus.m[i].g;
        for (int k = 0; k < g->nj; k++)
            ws->jac_q[g->j[k].q] = 1;
        if ((st = hw_sim_jac_columns(w->sim, w->off_a + i, 1)) == 0)
            st = hw_sim_jac_columns(w->sim, w->off_l + i, 1);
    }
    if (st < 0)
        return hw_errorf(err, n, st, "walker: analytic Jacobian columns: %s", hw_status_string(st));
    return 0;
}
