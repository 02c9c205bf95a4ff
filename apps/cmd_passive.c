/* hillwalk passive — the 7-segment skeleton falling and swaying passively (joint springs and dampers)
 * on the demo penalty ground of model/passive.h.  Writes DIR/q.csv (generalised coordinates and
 * energies at every output time) and DIR/summary.json (energy balance, final posture, integrator
 * statistics).  Exit status: 0 ok, 1 runtime failure, 2 usage error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apps/cmds.h"
#include "model/passive.h"
#include "model/sections.h"
#include "report/json.h"

#define USAGE                                                                                           \
    "hillwalk passive [--model FILE] [--duration S] [--solver klu|dense] [--out DIR] [--dt S]\n"      \
    "                 [--rtol R] [--atol A] [--k-joint N*m/rad] [--c-joint N*m*s/rad] [--drop M]\n"    \
    "                 [--keep-velocity]\n"                                                            \
    "  defaults: --model data/models/skeleton7.yaml --duration 5 --solver klu --out out/passive\n"    \
    "            --dt 0.01 --rtol 1e-6 --atol 1e-8 --k-joint 1000 --c-joint 30 --drop 0.02"

typedef struct out_ctx {
    FILE *f;
    hw_passive *pm;
    double e0, e_prev, max_rise, e_last;
    long rows;
    int io_error;
} out_ctx;

static int on_output(double t, const double *y, void *user)
{
    out_ctx *o = user;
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

static const char *coord_name(const hw_skeleton *s, int i)
{
    static const char *base[] = {"x", "y", "theta"};
    return i < 3 ? base[i] : s->body[i - 2].joint_name;
}

static int run(const char *model, const char *out, const char *solver, double duration, double dt,
               const hw_passive_params *pp, hw_sim_config *cfgp, hw_skeleton *skel, hw_passive *pmp);

int hw_cmd_passive(int argc, char **argv)
{
    const char *model = "data/models/skeleton7.yaml", *out = "out/passive", *solver = "klu";
    double duration = 5.0, dt = 0.01;
    hw_passive_params pp;
    hw_passive_default_params(&pp);
    hw_sim_config cfg = hw_sim_default_config();
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s\n", USAGE);
            return 0;
        }
        if (strcmp(a, "--keep-velocity") == 0) {
            pp.keep_velocity = 1;
            continue;
        }
        if (strncmp(a, "--", 2) != 0)
            return hw_cmd_usage_error("passive", USAGE, "unexpected argument '%s'", a);
        if (i + 1 >= argc)
            return hw_cmd_usage_error("passive", USAGE, "option '%s' needs a value or is unknown", a);
        const char *v = argv[++i];
        double x = 0.0;
        int num = hw_cmd_parse_double(v, &x) == 0;
        if (strcmp(a, "--model") == 0)
            model = v;
        else if (strcmp(a, "--out") == 0)
            out = v;
        else if (strcmp(a, "--solver") == 0) {
            if (strcmp(v, "klu") != 0 && strcmp(v, "dense") != 0)
                return hw_cmd_usage_error("passive", USAGE, "--solver '%s': expected klu or dense", v);
            solver = v;
        } else if (strcmp(a, "--duration") == 0) {
            if (!num || !(x > 0))
                return hw_cmd_usage_error("passive", USAGE, "--duration '%s': expected seconds > 0", v);
            duration = x;
        } else if (strcmp(a, "--dt") == 0) {
            if (!num || !(x > 0))
                return hw_cmd_usage_error("passive", USAGE, "--dt '%s': expected seconds > 0", v);
            dt = x;
        } else if (strcmp(a, "--rtol") == 0) {
            if (!num || !(x > 0) || x >= 1)
                return hw_cmd_usage_error("passive", USAGE, "--rtol '%s': expected 0 < R < 1", v);
            cfg.rtol = x;
        } else if (strcmp(a, "--atol") == 0) {
            if (!num || !(x > 0))
                return hw_cmd_usage_error("passive", USAGE, "--atol '%s': expected > 0", v);
            cfg.atol = x;
        } else if (strcmp(a, "--k-joint") == 0) {
            if (!num || x < 0)
                return hw_cmd_usage_error("passive", USAGE, "--k-joint '%s': expected >= 0", v);
            pp.k_joint = x;
        } else if (strcmp(a, "--c-joint") == 0) {
            if (!num || x < 0)
                return hw_cmd_usage_error("passive", USAGE, "--c-joint '%s': expected >= 0", v);
            pp.c_joint = x;
        } else if (strcmp(a, "--drop") == 0) {
            if (!num || x < 0 || x > 10)
                return hw_cmd_usage_error("passive", USAGE, "--drop '%s': expected 0..10 m", v);
            pp.drop = x;
        } else
            return hw_cmd_usage_error("passive", USAGE, "unknown option '%s'", a);
    }
    cfg.solver = strcmp(solver, "dense") == 0 ? HW_SOLVER_DENSE : HW_SOLVER_KLU;
    cfg.max_steps = 2000000; /* a bound, never a hang */

    hw_skeleton *skel = malloc(sizeof *skel);
    hw_passive *pmp = malloc(sizeof *pmp);
    if (skel == NULL || pmp == NULL) {
        free(skel);
        free(pmp);
        fprintf(stderr, "hillwalk passive: out of memory\n");
        return 1;
    }
    int rc = run(model, out, solver, duration, dt, &pp, &cfg, skel, pmp);
    free(skel);
    free(pmp);
    return rc;
}

static int run(const char *model, const char *out, const char *solver, double duration, double dt,
               const hw_passive_params *pp, hw_sim_config *cfgp, hw_skeleton *skel, hw_passive *pmp)
{
    char err[1024] = "";
    /* a misspelt section (e.g. `bodis:`) must not be dropped silently (model/sections.h) */
    hw_doc *doc = hw_doc_load(model, err, sizeof err);
    if (!doc) {
        fprintf(stderr, "hillwalk passive: %s\n", err);
        return 1;
    }
    /* one parse: the sections check and the skeleton read the same document */
    int sst = hw_sections_check(doc, err, sizeof err);
    if (sst == 0)
        sst = hw_skeleton_from_doc(skel, doc, err, sizeof err);
    hw_doc_destroy(&doc);
    if (sst != 0) {
        fprintf(stderr, "hillwalk passive: %s\n", err);
        return 1;
    }
    if (hw_passive_init(pmp, skel, pp, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk passive: %s: %s\n", model, err);
        return 1;
    }
    hw_passive *pm = pmp;
    hw_sim_config cfg = *cfgp;
    if (hw_mkdirs(out) != 0) {
        fprintf(stderr, "hillwalk passive: cannot create '%s': %s\n", out, strerror(errno));
        return 1;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/q.csv", out);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "hillwalk passive: cannot write '%s': %s\n", path, strerror(errno));
        return 1;
    }
    const int nq = pm->s.nq;
    fprintf(f, "t_s");
    for (int i = 0; i < nq; i++)
        fprintf(f, ",%s_%s", coord_name(&pm->s, i), i < 2 ? "m" : "rad");
    for (int i = 0; i < nq; i++)
        fprintf(f, ",%s_dot_%s", coord_name(&pm->s, i), i < 2 ? "m_s" : "rad_s");
    fprintf(f, ",kinetic_J,gravity_J,ground_spring_J,joint_spring_J,total_J\n");

    hw_sim *sim = hw_passive_sim(pm, &cfg, err, sizeof err);
    if (sim == NULL) {
        fclose(f);
        fprintf(stderr, "hillwalk passive: %s\n", err);
        return 1;
    }
    out_ctx oc = {.f = f, .pm = pm};
    hw_sim_set_output(sim, dt, on_output, &oc);
    int outcome = hw_sim_run(sim, duration);
    hw_sim_stats st;
    hw_sim_get_stats(sim, &st);
    int io_bad = oc.io_error || fclose(f) != 0;

    const double *y = hw_sim_state(sim);
    double ke, pe, eg, ej, e_end = hw_passive_energy(pm, y, &ke, &pe, &eg, &ej);
    hw_kin k;
    hw_kin_update(&pm->s, y, y + nq, &k);
    double com[2], vcom[2];
    hw_kin_com(&pm->s, &k, com, vcom);

    snprintf(path, sizeof path, "%s/summary.json", out);
    FILE *js = fopen(path, "w");
    if (js == NULL) {
        fprintf(stderr, "hillwalk passive: cannot write '%s': %s\n", path, strerror(errno));
        hw_sim_destroy(&sim);
        return 1;
    }
    const char *oname = outcome == HW_SIM_REACHED_END ? "reached_end" : outcome == HW_SIM_STOPPED ? "stopped"
                                                                                                 : "failed";
    hw_json j;
    hw_json_init(&j, js);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "command", "passive");
    hw_json_str(&j, "model", model);
    hw_json_str(&j, "solver", solver);
    hw_json_sig(&j, "duration_s", duration, 6);
    hw_json_sig(&j, "t_end_s", hw_sim_time(sim), 9);
    hw_json_str(&j, "outcome", oname);
    hw_json_str(&j, "message", hw_sim_message(sim));
    hw_json_sig(&j, "rtol", cfg.rtol, 6);
    hw_json_sig(&j, "atol", cfg.atol, 6);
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
    hw_json_sig(&j, "initial", oc.e0, 9);
    hw_json_sig(&j, "final", e_end, 9);
    hw_json_sig(&j, "dissipated", oc.e0 - e_end, 9);
    hw_json_sig(&j, "max_rise_between_samples", oc.max_rise, 3);
    hw_json_sig(&j, "final_kinetic", ke, 6);
    hw_json_sig(&j, "final_gravity", pe, 9);
    hw_json_sig(&j, "final_ground_spring", eg, 6);
    hw_json_sig(&j, "final_joint_spring", ej, 6);
    hw_json_end(&j);
    hw_json_array(&j, "final_com_m", 0);
    hw_json_fixed(&j, NULL, com[0], 6);
    hw_json_fixed(&j, NULL, com[1], 6);
    hw_json_end(&j);
    hw_json_object(&j, "final_posture", 0);
    for (int i = 0; i < nq; i++) {
        char key[HW_NAME_MAX + 8];
        snprintf(key, sizeof key, "%s%s", coord_name(&pm->s, i), i < 2 ? "_m" : "_deg");
        hw_json_fixed(&j, key, i < 2 ? y[i] : y[i] / HW_DEG, 6);
    }
    hw_json_end(&j);
    hw_json_object(&j, "final_clinical_deg", 0);
    for (int b = 1; b < pm->s.nb; b++)
        hw_json_fixed(&j, pm->s.body[b].joint_name, hw_kin_clinical_angle(&pm->s, &k, b) / HW_DEG, 4);
    hw_json_end(&j);
    hw_json_bool(&j, "settled", ke < 0.01);
    hw_json_object(&j, "stats", 0);
    hw_json_int(&j, "steps", st.steps);
    hw_json_int(&j, "rhs_evals", st.rhs_evals);
    hw_json_int(&j, "rhs_evals_jac", st.rhs_evals_jac);
    hw_json_int(&j, "jac_evals", st.jac_evals);
    hw_json_int(&j, "jac_colors", st.jac_colors);
    hw_json_int(&j, "lin_setups", st.lin_setups);
    hw_json_int(&j, "newton_iters", st.lin_solves);
    hw_json_int(&j, "err_test_fails", st.err_test_fails);
    hw_json_int(&j, "conv_fails", st.conv_fails);
    hw_json_int(&j, "outputs", st.outputs);
    hw_json_int(&j, "last_order", st.last_order);
    hw_json_sig(&j, "last_step_s", st.last_step, 3);
    hw_json_fixed(&j, "wall_s", st.time_total, 4);
    hw_json_end(&j);
    hw_json_end(&j);
    io_bad |= hw_json_finish(&j) != 0;
    io_bad |= ferror(js) != 0;
    io_bad |= fclose(js) != 0;

    printf("passive: %s, %s solver, %.3g s simulated in %.3f s wall (%ld steps, %ld RHS + %ld for Jacobians)\n",
           oname, solver, hw_sim_time(sim), st.time_total, st.steps, st.rhs_evals, st.rhs_evals_jac);
    printf("passive: energy %.3f J -> %.3f J (dissipated %.3f J, largest rise between samples %.2g J); "
           "final KE %.3g J, COM height %.3f m\n", oc.e0, e_end, oc.e0 - e_end, oc.max_rise, ke, com[1]);
    printf("passive: wrote %s/q.csv (%ld rows) and %s/summary.json\n", out, oc.rows, out);
    int rc = 0;
    if (outcome == HW_SIM_FAILED) {
        fprintf(stderr, "hillwalk passive: integration failed: %s\n", hw_sim_message(sim));
        rc = 1;
    }
    if (io_bad) {
        fprintf(stderr, "hillwalk passive: error writing to '%s'\n", out);
        rc = 1;
    }
    hw_sim_destroy(&sim);
    return rc;
}
