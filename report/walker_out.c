/* hillwalk — the walker's output files and printed summary (see report/walker_out.h). */
#include <math.h>
#include <stdio.h>

#include "report/json.h"
#include "report/walker_out.h"

int hw_walker_write_summary_json(FILE *f, const char *model_path, const char *params_path,
                                 const hw_walker *w, const hw_gait_summary *g)
{
    const hw_sim_stats *st = &w->stats;
    hw_json j;
    hw_json_init(&j, f);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "model", model_path ? model_path : "");
    hw_json_str(&j, "params", params_path ? params_path : "");
    hw_json_build(&j);
    hw_json_str(&j, "outcome", hw_walker_outcome_name(g->outcome));
    hw_json_str(&j, "message", w->message);
    hw_json_sig(&j, "duration_s", w->m->duration, 10);
    hw_json_sig(&j, "time_walked_s", g->time, 10);
    hw_json_sig(&j, "distance_m", g->distance, 10);
    hw_json_sig(&j, "speed_m_per_s", g->speed, 10);
    hw_json_sig(&j, "step_length_m", g->step_length, 10);
    hw_json_sig(&j, "stride_time_s", g->stride_time, 10);
    hw_json_sig(&j, "cadence_steps_per_min", g->cadence, 10);
    hw_json_int(&j, "steps", g->steps);
    hw_json_int(&j, "strides", g->strides);
    hw_json_int(&j, "strides_analysed", g->strides_used);
    hw_json_int(&j, "strides_with_expected_events", g->sequence_ok);
    hw_json_sig(&j, "R_hip_angle", g->R_angle[0], 10);
    hw_json_sig(&j, "R_knee_angle", g->R_angle[1], 10);
    hw_json_sig(&j, "R_ankle_angle", g->R_angle[2], 10);
    hw_json_sig(&j, "R_angle_mean", g->R_angle_mean, 10);
    hw_json_sig(&j, "R_hip_moment", g->R_moment[0], 10);
    hw_json_sig(&j, "R_knee_moment", g->R_moment[1], 10);
    hw_json_sig(&j, "R_ankle_moment", g->R_moment[2], 10);
    hw_json_sig(&j, "R_moment_mean", g->R_moment_mean, 10);
    hw_json_sig(&j, "grf_vertical_impact_BW", g->grf_impact, 10);
    hw_json_sig(&j, "grf_vertical_peak1_BW", g->grf_peak1, 10);
    hw_json_sig(&j, "grf_vertical_valley_BW", g->grf_valley, 10);
    hw_json_sig(&j, "grf_vertical_peak2_BW", g->grf_peak2, 10);
    hw_json_sig(&j, "cot_metabolic", g->cot_metab, 10);
    hw_json_sig(&j, "cot_mechanical", g->cot_mech, 10);
    hw_json_sig(&j, "energy_metabolic_J", g->e_metab, 10);
    hw_json_sig(&j, "work_positive_ce_J", g->w_pos, 10);
    hw_limit_work lw;
    if (hw_gait_limit_work(w, g, &lw) == 0) {
        /* J per stride over the analysed strides (the whole run's J without one) */
        hw_json_sig(&j, "soft_limits_absorbed_J", lw.absorbed, 10);
        hw_json_sig(&j, "soft_limit_absorbed_max_J", lw.absorbed_max, 10);
    }
    hw_json_object(&j, "integrator", 0);
    hw_json_str(&j, "solver", w->m->cfg.solver == HW_SOLVER_DENSE ? "dense" : "klu");
    hw_json_sig(&j, "rtol", w->m->cfg.rtol, 6);
    hw_json_sig(&j, "atol", w->m->cfg.atol, 6);
    hw_json_int(&j, "steps", st->steps);
    hw_json_int(&j, "rhs_evals", st->rhs_evals);
    hw_json_int(&j, "rhs_evals_jac", st->rhs_evals_jac);
    hw_json_int(&j, "jac_evals", st->jac_evals);
    hw_json_int(&j, "lin_setups", st->lin_setups);
    hw_json_int(&j, "err_test_fails", st->err_test_fails);
    hw_json_int(&j, "conv_fails", st->conv_fails);
    hw_json_int(&j, "events", st->events);
    hw_json_int(&j, "reinits", st->reinits);
    hw_json_int(&j, "history_snapshots", w->snapshot_evals);
    hw_json_int(&j, "numeric_retries", w->numeric_issues);
    hw_json_end(&j);
    if (w->m->cfg.profile) { /* only a profiled run has the breakdown (hillwalk simulate --profile) */
        hw_json_object(&j, "profile_s", 0);
        hw_json_sig(&j, "rhs", st->time_rhs, 4);
        hw_json_sig(&j, "jacobian", st->time_jac, 4);
        hw_json_sig(&j, "linear", st->time_lin, 4);
        hw_json_sig(&j, "events", st->time_events, 4);
        hw_json_sig(&j, "total", st->time_total, 4);
        hw_json_end(&j);
    }
    hw_json_sig(&j, "wall_time_s", w->wall, 10);
    hw_json_sig(&j, "real_time_factor", w->wall > 0 ? g->time / w->wall : (double)NAN, 10);
    hw_json_end(&j);
    return hw_json_finish(&j);
}

void hw_walker_print_summary(FILE *f, const hw_walker *w, const hw_gait_summary *g)
{
    fprintf(f, "outcome: %s%s%s\n", hw_walker_outcome_name(g->outcome), w->message[0] ? " — " : "",
            w->message);
    fprintf(f, "time %.3f s, distance %.3f m, speed %.3f m/s, steps %d, strides %d (%d with the "
               "expected events)\n",
            g->time, g->distance, g->speed, g->steps, g->strides, g->sequence_ok);
    fprintf(f, "stride %.3f s, step length %.3f m, cadence %.1f /min\n", g->stride_time,
            g->step_length, g->cadence);
    fprintf(f, "R angles hip/knee/ankle %.3f %.3f %.3f (mean %.3f); R moments %.3f %.3f %.3f\n",
            g->R_angle[0], g->R_angle[1], g->R_angle[2], g->R_angle_mean, g->R_moment[0],
            g->R_moment[1], g->R_moment[2]);
    fprintf(f, "vertical GRF impact %.3f, peaks %.3f / valley %.3f / %.3f BW; COT metabolic %.3f, "
               "mechanical %.3f\n",
            g->grf_impact, g->grf_peak1, g->grf_valley, g->grf_peak2, g->cot_metab, g->cot_mech);
    hw_limit_work lw;
    if (hw_gait_limit_work(w, g, &lw) == 0)
        fprintf(f, "soft joint limits absorb %.2f J %s (knee l/r %.2f / %.2f J)\n", lw.absorbed,
                lw.strides > 0 ? "per stride" : "over the run", -lw.neg[0][1], -lw.neg[1][1]);
    fprintf(f, "integrator: %ld steps, %ld RHS (+%ld for Jacobians), %ld Jacobians, %ld events; "
               "wall %.3f s (%.1fx real time)\n",
            w->stats.steps, w->stats.rhs_evals, w->stats.rhs_evals_jac, w->stats.jac_evals,
            w->stats.events, w->wall, w->wall > 0 ? g->time / w->wall : 0.0);
}

int hw_walker_write_outputs(const char *dir, const char *model_path, const char *params_path,
                            const hw_walker *w, const hw_gait_summary *g, char *err, size_t n)
{
    char path[2048];
    FILE *f;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (!(f = fopen(path, "w")))
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    int js = hw_walker_write_summary_json(f, model_path, params_path, w, g);
    if (fclose(f) != 0 && js == 0)
        js = HW_ERR_IO;
    if (js != 0)
        return hw_errorf(err, n, js, "cannot write %s: %s", path, hw_status_string(js));

    snprintf(path, sizeof path, "%s/gait_cycle.csv", dir);
    if (!(f = fopen(path, "w")))
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    fprintf(f, "# right-leg gait cycle (touch-down to touch-down), mean and SD over the last %d "
               "strides; reference: Winter 1991 normal cadence\n"
               "# angles deg (hip flexion +, knee flexion +, ankle dorsiflexion +); moments N.m/kg "
               "(hip extensor +, knee extensor +, ankle plantarflexor +); GRF BW (forward +, up +)\n",
            g->strides_used);
    static const char *const jn[3] = {"hip", "knee", "ankle"};
    fprintf(f, "percent");
    for (int k = 0; k < 3; k++)
        fprintf(f, ",%s_angle,%s_angle_sd,%s_angle_ref", jn[k], jn[k], jn[k]);
    for (int k = 0; k < 3; k++)
        fprintf(f, ",%s_moment,%s_moment_sd,%s_moment_ref", jn[k], jn[k], jn[k]);
    fprintf(f, ",grf_x,grf_x_sd,grf_y,grf_y_sd\n");
    for (int p = 0; p < HW_GAIT_POINTS; p++) {
        fprintf(f, "%d", p);
        for (int k = 0; k < 3; k++)
            fprintf(f, ",%.5g,%.5g,%.5g", g->angle_mean[k][p], g->angle_sd[k][p],
                    g->have_ref ? g->ref_angle[k][p] : (double)NAN);
        for (int k = 0; k < 3; k++)
            fprintf(f, ",%.5g,%.5g,%.5g", g->moment_mean[k][p], g->moment_sd[k][p],
                    g->have_ref ? g->ref_moment[k][p] : (double)NAN);
        fprintf(f, ",%.5g,%.5g,%.5g,%.5g\n", g->grf_mean[0][p], g->grf_sd[0][p], g->grf_mean[1][p],
                g->grf_sd[1][p]);
    }
    fclose(f);

    const hw_walker_model *m = w->m;
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    if (!(f = fopen(path, "w")))
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    fprintf(f, "t");
    static const char *const qn[3] = {"x", "y", "theta"};
    for (int i = 0; i < m->skel.nq; i++)
        fprintf(f, ",q_%s", i < 3 ? qn[i] : m->skel.body[i - 2].joint_name);
    for (int i = 0; i < m->skel.nq; i++)
        fprintf(f, ",qd_%s", i < 3 ? qn[i] : m->skel.body[i - 2].joint_name);
    fprintf(f, ",grf_x_l,grf_y_l,grf_x_r,grf_y_r");
    for (int i = 0; i < m->mus.n; i++)
        fprintf(f, ",a_%s", m->mus.m[i].name);
    for (int i = 0; i < m->mus.n; i++)
        fprintf(f, ",F_%s", m->mus.m[i].name);
    fprintf(f, ",state_l,state_r,metab_J\n");
    int stride = (int)(0.01 / m->output_dt + 0.5);
    if (stride < 1)
        stride = 1;
    for (int r = 0; r < w->nrec; r += stride) {
        const hw_walker_sample *s = &w->rec[r];
        fprintf(f, "%.4f", s->t);
        for (int i = 0; i < m->skel.nq; i++)
            fprintf(f, ",%.6g", s->q[i]);
        for (int i = 0; i < m->skel.nq; i++)
            fprintf(f, ",%.6g", s->qd[i]);
        fprintf(f, ",%.5g,%.5g,%.5g,%.5g", s->grf[0][0], s->grf[0][1], s->grf[1][0], s->grf[1][1]);
        for (int i = 0; i < m->mus.n; i++)
            fprintf(f, ",%.4g", s->act[i]);
        for (int i = 0; i < m->mus.n; i++)
            fprintf(f, ",%.5g", s->force[i]);
        fprintf(f, ",%d,%d,%.5g\n", s->state[0], s->state[1], s->metab);
    }
    fclose(f);

    snprintf(path, sizeof path, "%s/events.csv", dir);
    if (!(f = fopen(path, "w")))
        return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    fprintf(f, "t,machine,leg,from,to,event\n");
    for (int i = 0; i < w->cd.nlog; i++) {
        const hw_ctrl_record *r = &w->cd.log[i];
        const hw_ctrl_machine *M = &m->ctrl.machine[r->machine];
        fprintf(f, "%.6f,%s,%s,%s,%s,%s\n", r->t, M->name, m->ctrl.leg[r->leg].name,
                M->state[r->from], M->state[r->to], hw_gait_event_name(r->event));
    }
    fclose(f);
    hw_limit_work lw;
    int st = hw_gait_limit_work(w, g, &lw);
    if (st)
        return hw_errorf(err, n, st, "soft limit work: out of memory");
    return hw_limit_work_write(dir, w, &lw, err, n);
}
