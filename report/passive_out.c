/* hillwalk — the passive run's q.csv, summary.json and printed summary (see report/passive_out.h). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "report/json.h"
#include "report/passive_out.h"

static const char *coord_name(const hw_skeleton *s, int i)
{
    static const char *base[] = {"x", "y", "theta"};
    return i < 3 ? base[i] : s->body[i - 2].joint_name;
}

void hw_passive_csv_header(FILE *f, const hw_passive *pm)
{
    const int nq = pm->s.nq;
    fprintf(f, "t_s");
    for (int i = 0; i < nq; i++)
        fprintf(f, ",%s_%s", coord_name(&pm->s, i), i < 2 ? "m" : "rad");
    for (int i = 0; i < nq; i++)
        fprintf(f, ",%s_dot_%s", coord_name(&pm->s, i), i < 2 ? "m_s" : "rad_s");
    fprintf(f, ",kinetic_J,gravity_J,ground_spring_J,joint_spring_J,total_J\n");
}

int hw_passive_log_output(double t, const double *y, void *user)
{
    hw_passive_log *o = user;
    const int nq = o->pm->s.nq;
    double ke, pe, eg, ej;
    double e = hw_passive_energy(o->pm, y, &ke, &pe, &eg, &ej);
    if (o->rows == 0)
        o->e0 = o->e_prev = e;
    if (e - o->e_prev > o->max_rise)
        o->max_rise = e - o->e_prev;
    o->e_prev = o->e_last = e;
    fprintf(o->f, "%.6f", t);
    for (int i = 0; i < 2 * nq; i++)
        fprintf(o->f, ",%.9g", y[i]);
    fprintf(o->f, ",%.9g,%.9g,%.9g,%.9g,%.9g\n", ke, pe, eg, ej, e);
    o->rows++;
    if (ferror(o->f)) {
        o->io_error = 1;
        return 1;
    }
    return 0;
}

const char *hw_passive_outcome_name(int outcome)
{
    return outcome == HW_SIM_REACHED_END ? "reached_end" : outcome == HW_SIM_STOPPED ? "stopped"
                                                                                      : "failed";
}

/* The end of the run as both summaries give it: the integrator's counts, the state, its energies
 * (hw_passive_energy), kinematics and centre of mass. */
typedef struct end_state {
    hw_sim_stats st;
    const double *y;
    double ke, pe, eg, ej, e_end;
    hw_kin k;
    double com[2], vcom[2];
} end_state;

static void end_of_run(hw_passive *pm, const hw_sim *sim, end_state *e)
{
    hw_sim_get_stats(sim, &e->st);
    e->y = hw_sim_state(sim);
    e->e_end = hw_passive_energy(pm, e->y, &e->ke, &e->pe, &e->eg, &e->ej);
    hw_kin_update(&pm->s, e->y, e->y + pm->s.nq, &e->k);
    hw_kin_com(&pm->s, &e->k, e->com, e->vcom);
}

int hw_passive_write_summary(const char *path, const hw_passive_run *run, hw_passive *pm,
                             const hw_sim *sim, const hw_sim_config *cfg, const hw_passive_log *log,
                             char *err, size_t n)
{
    const int nq = pm->s.nq;
    end_state e;
    end_of_run(pm, sim, &e);

    FILE *js = fopen(path, "w");
    if (js == NULL)
        return hw_errorf(err, n, HW_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    hw_json j;
    hw_json_init(&j, js);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "command", "passive");
    hw_json_build(&j);
    hw_json_str(&j, "model", run->model);
    hw_json_str(&j, "solver", run->solver);
    hw_json_sig(&j, "duration_s", run->duration, 6);
    hw_json_sig(&j, "t_end_s", hw_sim_time(sim), 9);
    hw_json_str(&j, "outcome", hw_passive_outcome_name(run->outcome));
    hw_json_str(&j, "message", hw_sim_message(sim));
    hw_json_sig(&j, "rtol", cfg->rtol, 6);
    hw_json_sig(&j, "atol", cfg->atol, 6);
    hw_json_object(&j, "ground", 0);
    hw_json_sig(&j, "k_N_per_m", pm->p.k_ground, 6);
    hw_json_sig(&j, "v_damp_m_s", pm->p.v_ground, 6);
    hw_json_sig(&j, "mu", pm->p.mu, 6);
    hw_json_sig(&j, "v_slip_m_s", pm->p.v_slip, 6);
    hw_json_int(&j, "points", pm->npts);
    hw_json_end(&j);
    hw_json_object(&j, "joints", 0);
    hw_json_sig(&j, "k_Nm_per_rad", pm->p.k_joint, 6);
    hw_json_sig(&j, "c_Nms_per_rad", pm->p.c_joint, 6);
    hw_json_end(&j);
    hw_json_object(&j, "energy_J", 0);
    hw_json_sig(&j, "initial", log->e0, 9);
    hw_json_sig(&j, "final", e.e_end, 9);
    hw_json_sig(&j, "dissipated", log->e0 - e.e_end, 9);
    hw_json_sig(&j, "max_rise_between_samples", log->max_rise, 3);
    hw_json_sig(&j, "final_kinetic", e.ke, 6);
    hw_json_sig(&j, "final_gravity", e.pe, 9);
    hw_json_sig(&j, "final_ground_spring", e.eg, 6);
    hw_json_sig(&j, "final_joint_spring", e.ej, 6);
    hw_json_end(&j);
    hw_json_array(&j, "final_com_m", 0);
    hw_json_fixed(&j, NULL, e.com[0], 6);
    hw_json_fixed(&j, NULL, e.com[1], 6);
    hw_json_end(&j);
    hw_json_object(&j, "final_posture", 0);
    for (int i = 0; i < nq; i++) {
        char key[HW_NAME_MAX + 8];
        snprintf(key, sizeof key, "%s%s", coord_name(&pm->s, i), i < 2 ? "_m" : "_deg");
        hw_json_fixed(&j, key, i < 2 ? e.y[i] : e.y[i] / HW_DEG, 6);
    }
    hw_json_end(&j);
    hw_json_object(&j, "final_clinical_deg", 0);
    for (int b = 1; b < pm->s.nb; b++)
        hw_json_fixed(&j, pm->s.body[b].joint_name, hw_kin_clinical_angle(&pm->s, &e.k, b) / HW_DEG, 4);
    hw_json_end(&j);
    hw_json_bool(&j, "settled", e.ke < 0.01);
    hw_json_object(&j, "stats", 0);
    hw_json_int(&j, "steps", e.st.steps);
    hw_json_int(&j, "rhs_evals", e.st.rhs_evals);
    hw_json_int(&j, "rhs_evals_jac", e.st.rhs_evals_jac);
    hw_json_int(&j, "jac_evals", e.st.jac_evals);
    hw_json_int(&j, "jac_colors", e.st.jac_colors);
    hw_json_int(&j, "lin_setups", e.st.lin_setups);
    hw_json_int(&j, "newton_iters", e.st.lin_solves);
    hw_json_int(&j, "err_test_fails", e.st.err_test_fails);
    hw_json_int(&j, "conv_fails", e.st.conv_fails);
    hw_json_int(&j, "outputs", e.st.outputs);
    hw_json_int(&j, "last_order", e.st.last_order);
    hw_json_sig(&j, "last_step_s", e.st.last_step, 3);
    hw_json_fixed(&j, "wall_s", e.st.time_total, 4);
    hw_json_end(&j);
    hw_json_end(&j);
    int bad = hw_json_finish(&j) != 0;
    bad |= ferror(js) != 0;
    bad |= fclose(js) != 0;
    return bad ? hw_errorf(err, n, HW_ERR_IO, "cannot write '%s'", path) : 0;
}

void hw_passive_print_summary(FILE *f, const hw_passive_run *run, hw_passive *pm, const hw_sim *sim,
                              const hw_passive_log *log, const char *dir)
{
    end_state e;
    end_of_run(pm, sim, &e);
    fprintf(f, "passive: %s, %s solver, %.3g s simulated in %.3f s wall (%ld steps, %ld RHS + %ld for Jacobians)\n",
            hw_passive_outcome_name(run->outcome), run->solver, hw_sim_time(sim), e.st.time_total,
            e.st.steps, e.st.rhs_evals, e.st.rhs_evals_jac);
    fprintf(f, "passive: energy %.3f J -> %.3f J (dissipated %.3f J, largest rise between samples %.2g J); "
               "final KE %.3g J, COM height %.3f m\n",
            log->e0, e.e_end, log->e0 - e.e_end, log->max_rise, e.ke, e.com[1]);
    fprintf(f, "passive: wrote %s/q.csv (%ld rows) and %s/summary.json\n", dir, log->rows, dir);
}
