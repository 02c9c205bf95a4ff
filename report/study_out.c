/* hillwalk — a finished study's summary.json (report/study_out.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/json.h"
#include "report/study_out.h"

static void result_json(hw_json *j, const char *key, const hw_study *s, const hw_study_result *r)
{
    hw_json_object(j, key, 1);
    hw_json_str(j, "outcome", hw_walker_outcome_name((hw_walker_outcome)r->outcome));
    hw_json_num(j, "time_s", r->time);
    hw_json_num(j, "distance_m", r->distance);
    hw_json_num(j, "speed_m_per_s", r->speed);
    hw_json_int(j, "steps", r->N);
    hw_json_int(j, "strides_used", r->strides_used);
    hw_json_num(j, "cot_metabolic", r->cot_metab);
    hw_json_num(j, "cot_mechanical", r->cot_mech);
    hw_json_array(j, "R_angle_hip_knee_ankle", 0);
    for (int k = 0; k < 3; k++)
        hw_json_num(j, NULL, r->R[k]);
    hw_json_end(j);
    hw_json_num(j, "R_angle_mean", r->R_mean);
    hw_json_object(j, "objectives", 0);
    for (int q = 0; q < s->nobj; q++)
        hw_json_num(j, hw_study_obj_name(s->obj[q]), r->f[q]);
    hw_json_end(j);
    hw_json_end(j);
}

/* "budget_history": the budgets of the run from the generation each took force, as budget.csv
 * (written by an extension: hw_nsga2_budget_note) lists them, else the study's alone; "extended". */
static void budget_json(hw_json *j, const hw_study *s, const char *out)
{
    char path[HW_STUDY_PATH + 32], line[128];
    snprintf(path, sizeof path, "%s/budget.csv", out ? out : ".");
    FILE *fp = out ? fopen(path, "r") : NULL;
    int rows = 0;
    hw_json_array(j, "budget_history", 0);
    while (fp && fgets(line, sizeof line, fp)) {
        int from, gens;
        if (sscanf(line, "%d,%d,", &from, &gens) != 2)
            continue; /* the header */
        hw_json_object(j, NULL, 0);
        hw_json_int(j, "from_generation", from);
        hw_json_int(j, "generations", gens);
        hw_json_end(j);
        rows++;
    }
    if (fp)
        fclose(fp);
    if (rows == 0) {
        hw_json_object(j, NULL, 0);
        hw_json_int(j, "from_generation", 0);
        hw_json_int(j, "generations", s->generations);
        hw_json_end(j);
    }
    hw_json_end(j);
    hw_json_bool(j, "extended", rows > 1);
}

int hw_study_write_summary(const char *path, const hw_study *s, const hw_study_run_def *def,
                           const hw_study_run_result *res, const hw_gait_summary *resim, char *err,
                           size_t n)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    hw_json j;
    hw_json_init(&j, fp);
    hw_json_object(&j, NULL, 1);
    hw_json_str(&j, "study", s->name);
    hw_json_str(&j, "study_file", s->path);
    hw_json_str(&j, "model", s->model);
    hw_json_str(&j, "params", s->params[0] ? s->params : NULL);
    hw_json_str(&j, "reference", s->ref);
    hw_json_num(&j, "body_mass_kg", s->mass);
    hw_json_array(&j, "parameters", 1);
    for (int i = 0; i < s->nvar; i++) {
        const hw_study_var *v = &s->var[i];
        hw_json_object(&j, NULL, 0);
        hw_json_str(&j, "name", v->key);
        hw_json_num(&j, "lower", v->lo);
        hw_json_num(&j, "upper", v->hi);
        if (v->has_start)
            hw_json_num(&j, "start", v->x0);
        else
            hw_json_null(&j, "start");
        hw_json_bool(&j, "per_kg", v->per_kg);
        hw_json_end(&j);
    }
    hw_json_end(&j);
    hw_json_array(&j, "objectives", 0);
    for (int q = 0; q < s->nobj; q++)
        hw_json_str(&j, NULL, hw_study_obj_name(s->obj[q]));
    hw_json_end(&j);
    if (s->speed_on) {
        hw_json_array(&j, "speed_window_m_per_s", 0);
        hw_json_sig(&j, NULL, s->speed_lo, 12);
        hw_json_sig(&j, NULL, s->speed_hi, 12);
        hw_json_end(&j);
    } else
        hw_json_null(&j, "speed_window_m_per_s");
    hw_json_object(&j, "falls", 0);
    hw_json_sig(&j, "base", s->fall_base, 12);
    hw_json_sig(&j, "scale", s->fall_scale, 12);
    hw_json_sig(&j, "min_progress", s->fall_min_progress, 12);
    if (s->min_strides > 0)
        hw_json_int(&j, "min_strides", s->min_strides);
    else
        hw_json_str(&j, "min_strides", "one per 2 s of the duration");
    hw_json_end(&j);
    hw_json_object(&j, "nsga2", 0);
    hw_json_int(&j, "population", s->pop);
    hw_json_int(&j, "generations", s->generations);
    budget_json(&j, s, def->out);
    hw_json_uint(&j, "seed", (unsigned long long)s->seed);
    hw_json_sig(&j, "pc", s->pc, 12);
    hw_json_sig(&j, "eta_c", s->eta_c, 12);
    hw_json_sig(&j, "pm", s->pm < 0 ? 1.0 / s->nvar : s->pm, 12);
    hw_json_sig(&j, "eta_m", s->eta_m, 12);
    hw_json_sig(&j, "seed_fraction", s->seed_fraction, 12);
    hw_json_sig(&j, "seed_spread", s->seed_spread, 12);
    hw_json_end(&j);
    hw_json_int(&j, "workers", def->workers);
    hw_json_int(&j, "generation", res->generations);
    hw_json_int(&j, "evaluations", res->evals);
    hw_json_int(&j, "failed_evaluations", res->failures);
    hw_json_int(&j, "walkers", res->walkers);
    hw_json_int(&j, "steady_walkers", res->steady);
    hw_json_int(&j, "walkers_in_speed_window", res->feasible);
    hw_json_int(&j, "fallers", res->fallers);
    hw_json_num(&j, "faller_share", res->evals > 0 ? (double)res->fallers / (double)res->evals : (double)NAN);
    hw_json_int(&j, "front_size", res->front_size);
    hw_json_array(&j, "hv_ref", 0);
    for (int q = 0; q < s->nobj; q++)
        hw_json_num(&j, NULL, s->hv_ref[q]);
    hw_json_end(&j);
    hw_json_num(&j, "hv", res->hv);
    hw_json_array(&j, "cot_band", 0);
    hw_json_sig(&j, NULL, s->cot_lo, 12);
    hw_json_sig(&j, NULL, s->cot_hi, 12);
    hw_json_end(&j);
    if (res->have_optimal) {
        hw_json_object(&j, "optimal", 1);
        hw_json_bool(&j, "cot_in_band", res->optimal_in_band);
        hw_json_int(&j, "generation", res->optimal_generation);
        hw_json_int(&j, "index", res->optimal_index);
        hw_json_object(&j, "parameters", 1);
        for (int i = 0; i < s->nvar; i++)
            hw_json_num(&j, s->var[i].key, res->optimal_x[i]);
        hw_json_end(&j);
        result_json(&j, "evaluation", s, &res->optimal);
        if (resim) {
            const hw_study_result *r = &res->optimal;
            int same = (int)resim->outcome == r->outcome && resim->time == r->time &&
                       resim->distance == r->distance && resim->steps == r->N &&
                       resim->cot_metab == r->cot_metab &&
                       (resim->R_angle_mean == r->R_mean ||
                        (isnan(resim->R_angle_mean) && isnan(r->R_mean)));
            hw_json_bool(&j, "resimulation_identical", same);
            hw_json_str(&j, "run_folder", "optimal");
        }
        hw_json_end(&j);
    } else
        hw_json_null(&j, "optimal");
    if (s->robust_trials > 0) { /* the robust choice (study.h); robust.csv lists the tried */
        hw_json_object(&j, "robust", 1);
        hw_json_int(&j, "trials", s->robust_trials);
        hw_json_array(&j, "scales", 0);
        for (int q = 0; q < s->robust_nscales; q++)
            hw_json_num(&j, NULL, s->robust_scale[q]);
        hw_json_end(&j);
        hw_json_int(&j, "max_candidates", s->robust_candidates);
        hw_json_int(&j, "tried", res->robust_tried);
        hw_json_bool(&j, "found", res->robust_found);
        hw_json_int(&j, "rejected", res->robust_tried - res->robust_found);
        hw_json_int(&j, "rejected_fell", res->robust_rej_fell);
        hw_json_int(&j, "rejected_left_window", res->robust_rej_window);
        hw_json_int(&j, "rejected_repeats", res->robust_repeats);
        hw_json_int(&j, "first_choice_generation", res->first_generation);
        hw_json_int(&j, "first_choice_index", res->first_index);
        hw_json_end(&j);
    }
    hw_json_num(&j, "wall_s", res->wall);
    hw_json_int(&j, "evaluations_this_process", res->evals_run);
    hw_json_num(&j, "evaluations_per_s", res->wall > 0 ? (double)res->evals_run / res->wall : (double)NAN);
    hw_json_end(&j);
    int st = hw_json_finish(&j);
    if (fclose(fp) != 0 && st == 0)
        st = HW_ERR_IO;
    return st ? hw_errorf(err, n, st, "%s: cannot write", path) : 0;
}
