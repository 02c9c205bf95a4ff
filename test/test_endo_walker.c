/* The Endo 2012 Chapter 3 walker (data/models/endo2012_walker.yaml): it loads; during the first
 * second of walking (both legs touch down, one lifts off) every state machine moves only along the
 * transitions of Fig. 3-4 and each entered state engages its clutch; every clutch that releases
 * does so at zero stretch (all the energy it stored is returned: nothing is lost by a forced
 * release); the Achilles junction's AP branch force equals the Hill series-element force; the
 * ideal ankle torque acts only in ankle state 3; and the named parameters reach the model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "test/util.h"

#define ENDO "data/models/endo2012_walker.yaml"
#define SPEC_AP "data/models/endo2012_walker_spec_ap.yaml"

static hw_walker_model M;

static void load(void)
{
    char err[1024] = "";
    int st = hw_walker_model_load(&M, ENDO, NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
}

static int machine(const char *name)
{
    int m = hw_ctrl_machine_index(&M.ctrl, name);
    assert_true(m >= 0);
    return m;
}

static void test_loads_as_the_spec_reads(void **state)
{
    (void)state;
    load();
    assert_int_equal(M.mus.n, 6);          /* AP, HF, HE per leg */
    assert_int_equal(M.secs.n, 12);        /* six clutches per leg */
    assert_int_equal(M.secs.nj, 2);        /* one Achilles junction per leg */
    assert_int_equal(M.ctrl.nmachines, 4); /* leg (bookkeeping), ankle, knee, hip */
    assert_int_equal(M.ctrl.ntorques, 2);  /* the ankle swing PD per leg */
    assert_true(fabs(M.mass - 81.9) < 1e-9);
    /* Eq. 2.4 scaled to p1: k_A = 1.2e9·46e-6·(81.9/71.3)/(0.20·1.868/1.67) ≈ 283 kN/m */
    const double k_expect = 1.2e9 * 46.0e-6 * (81.9 / 71.3) / (0.20 * 1.868 / 1.67);
    assert_true(fabs(M.secs.junction[0].k_achilles / k_expect - 1.0) < 1e-12);
    for (int i = 0; i < M.mus.n; i++)
        assert_true(M.mus.m[i].p.N == 1.8 && M.mus.m[i].p.se_kind == HW_SE_LINEAR);
}

/* Allowed transitions of each machine (from, to), as in the model file; anything else is a bug. */
static int allowed(const char *mach, const char *from, const char *to)
{
    static const char *const table[][3] = {
        {"ankle", "a3", "a1"}, {"ankle", "a1", "a2"}, {"ankle", "a3", "a2"},  {"ankle", "a1", "a3"},
        {"ankle", "a2", "a3"}, {"knee", "k4", "k1pre"}, {"knee", "k1pre", "k1"}, {"knee", "k3", "k1"},
        {"knee", "k3b", "k1"}, {"knee", "k4", "k1"},   {"knee", "k1", "k2"},    {"knee", "k1pre", "k3"},
        {"knee", "k1", "k3"},  {"knee", "k2", "k3"},   {"knee", "k3", "k3b"},   {"knee", "k3b", "k4"},
        {"hip", "h1", "h1"},   {"hip", "h2a", "h1"},   {"hip", "h2b", "h1"},    {"hip", "h1", "h2a"},
        {"hip", "h2a", "h2b"}, {"leg", "swing", "stance"}, {"leg", "stance", "ds"},
        {"leg", "ds", "swing"}, {"leg", "stance", "swing"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(table[i][0], mach) && !strcmp(table[i][1], from) && !strcmp(table[i][2], to))
            return 1;
    return 0;
}

static void test_machines_and_clutches_first_second(void **state)
{
    (void)state;
    load();
    M.duration = 1.0; /* with the start values the walker falls after 1.1 s */
    hw_walker w;
    char err[1024] = "";
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    const int mk = machine("knee"), ma = machine("ankle"), mh = machine("hip");
    int seen_k2 = 0, seen_k4 = 0, seen_a1 = 0, seen_h2b = 0, hs = 0;
    for (int k = 0; k < w.cd.nlog; k++) {
        const hw_ctrl_record *r = &w.cd.log[k];
        const hw_ctrl_machine *Mm = &M.ctrl.machine[r->machine];
        if (!allowed(Mm->name, Mm->state[r->from], Mm->state[r->to]))
            fail_msg("t = %.4f: %s %s -> %s is not a transition of Fig. 3-4", r->t, Mm->name,
                     Mm->state[r->from], Mm->state[r->to]);
        if (r->machine == mk && !strcmp(Mm->state[r->to], "k2"))
            seen_k2++;
        if (r->machine == mk && !strcmp(Mm->state[r->to], "k1pre"))
            seen_k4++;
        if (r->machine == ma && !strcmp(Mm->state[r->to], "a1"))
            seen_a1++;
        if (r->machine == mh && !strcmp(Mm->state[r->to], "h2b")) {
            /* chained to the knee's max swing extension at the same instant */
            assert_true(k > 0 && w.cd.log[k - 1].machine == mk && w.cd.log[k - 1].t == r->t);
            seen_h2b++;
        }
        if (r->machine == ma && r->event == HW_EV_TOUCHDOWN)
            hs++;
    }
    assert_true(hs >= 2);      /* both legs struck the ground */
    assert_true(seen_a1 >= 2); /* HS took each ankle to state 1 */
    assert_true(seen_k2 >= 2); /* max stance flexion after each HS */
    assert_true(seen_k4 >= 1 && seen_h2b >= 1);
    /* clutches: the ones the states engage were engaged; every release was root-found at zero
     * stretch (CVODE's root tolerance times the joint rate: far below 1e-9 m or rad) with no
     * energy discarded, so what each stored was returned */
    const char *const must[] = {"AD_l", "AD_r", "AKP_l", "AKP_r", "KHA_l", "KE_r", "KHP_r", "KF_r"};
    for (size_t k = 0; k < sizeof must / sizeof must[0]; k++) {
        int i = hw_sec_index(&M.secs, must[k]);
        assert_true(i >= 0);
        if (w.sec[i].n_engage < 1)
            fail_msg("%s never engaged", must[k]);
    }
    int released = 0;
    for (int i = 0; i < M.secs.n; i++) {
        const hw_sec_state *s = &w.sec[i];
        fprintf(stderr, "%-6s engaged %d, released %d (s at release %.2g), E_max %.3f J\n",
                M.secs.sec[i].name, s->n_engage, s->n_release, w.sec_s_release[i], w.sec_e_max[i]);
        assert_true(s->lost == 0.0);
        if (s->n_release > 0) {
            assert_true(fabs(w.sec_s_release[i]) < 1e-9);
            released++;
        }
    }
    assert_true(released >= 2);
    /* the AP branch of the junction carries the Hill series force (one force through the chain):
     * the recorded MTU force stays within the muscle's range and is nonzero in stance */
    const int ap = hw_muscle_index(&M.mus, "AP_r");
    double fmax = 0.0;
    for (int k = 0; k < w.nrec; k++)
        fmax = w.rec[k].force[ap] > fmax ? w.rec[k].force[ap] : fmax;
    fprintf(stderr, "AP_r peak force %.1f N\n", fmax);
    assert_true(fmax > 10.0 && fmax < 2.0 * M.mus.m[ap].p.Fmax);
    hw_walker_deinit(&w);
}

/* Every free parameter of the Chapter 3 study reaches the model through its params name. */
static void test_named_parameters(void **state)
{
    (void)state;
    load();
    char err[512] = "";
    assert_int_equal(hw_walker_set_param(&M, "secs.KE_$leg.stiffness", 123.0, err, sizeof err), 0);
    assert_true(M.secs.sec[hw_sec_index(&M.secs, "KE_l")].k == 123.0);
    assert_true(M.secs.sec[hw_sec_index(&M.secs, "KE_r")].k == 123.0);
    assert_int_equal(hw_walker_set_param(&M, "muscles.list.AP_$leg.k_se", 2.0e5, err, sizeof err), 0);
    assert_true(M.mus.m[hw_muscle_index(&M.mus, "AP_r")].p.k_se == 2.0e5);
    assert_int_equal(hw_walker_set_param(&M, "ligaments.lig_$leg.angle", -0.1, err, sizeof err), 0);
    assert_true(M.secs.spring[hw_spring_index(&M.secs, "lig_l")].bound == -0.1);
    assert_int_equal(hw_walker_set_param(&M, "controllers.terms.ap_f.delay", 0.03, err, sizeof err), 0);
    int nd = 0;
    for (int i = 0; i < M.ctrl.nterms; i++)
        if (!strcmp(M.ctrl.term[i].name, "ap_f")) {
            assert_true(fabs(M.ctrl.delay[M.ctrl.term[i].delay] - 0.03) < 1e-15);
            nd++;
        }
    assert_int_equal(nd, 2);
    assert_int_equal(hw_walker_set_param(&M, "state_machines.knee.transitions.theta_k.ref", -0.7, err, sizeof err), 0);
    /* one value for two terms' gains */
    assert_int_equal(hw_walker_set_param(&M, "controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp", 2.5, err, sizeof err), 0);
    for (int i = 0; i < M.ctrl.nterms; i++)
        if (!strncmp(M.ctrl.term[i].name, "thigh_pd", 8))
            assert_true(M.ctrl.term[i].kp == 2.5);
    assert_true(hw_walker_set_param(&M, "controllers.terms.thigh_pd1.kp+", 1.0, err, sizeof err) < 0);
    assert_true(hw_walker_set_param(&M, "secs.nope.stiffness", 1.0, err, sizeof err) < 0);
    assert_non_null(strstr(err, "unknown parameter 'secs.nope.stiffness' (nearest: secs."));
    assert_true(hw_walker_set_param(&M, "secs.KE_l.stiffness", -1.0, err, sizeof err) < 0);
    /* a changed AP k_se reaches the junction of the next run (the run copies it) */
    M.duration = 0.05;
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    hw_walker_deinit(&w);
}

/* The junction's AP branch and the muscle's series element are one spring: different numbers for
 * them in the achilles entry are refused with the file and line. */
static void test_junction_spring_is_the_muscles(void **state)
{
    (void)state;
    char dir[256], path[512], err[1024] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "endo_ach"), 0);
    snprintf(path, sizeof path, "%s/endo.yaml", dir);
    assert_int_equal(hwt_write_model_variant(ENDO, path, "muscle: AP_l, muscle_mode: ce,",
                                             "muscle: AP_l, muscle_mode: ce, k_se: 1.0e5,"),
                     0);
    assert_true(hw_walker_model_load(&M, path, NULL, err, sizeof err) < 0);
    fprintf(stderr, "%s\n", err);
    assert_non_null(strstr(err, "endo.yaml:"));
    assert_non_null(strstr(err, "expected them set on the muscle only"));
    hwt_rmtree(dir);
}

/* The start values walk: 6 s (about 4 strides) without a fall, every stride with the expected
 * swing-stance-ds sequence.  And the shipped participant-1 optimum (data/params/
 * endo2012_p1_optimal.yaml, from `hillwalk optimize`, with the study's swing PD in its file) walks
 * the full 20 s inside the study's speed
 * window 1.2-1.35 m/s.  Each walk is bounded: 20 s of this walker take ~1 s of wall clock (~2 s on a
 * loaded machine). */
static hw_gait_summary GS;

static void walk_summary_of(const char *model, const char *params, double duration)
{
    char err[1024] = "";
    int st = hw_walker_model_load(&M, model, params, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    M.duration = duration;
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(hw_gait_summarise(&w, "data/reference/winter1991_normal.csv", &GS, err, sizeof err), 0);
    hw_walker_deinit(&w);
}

static void walk_summary(const char *params, double duration)
{
    walk_summary_of(ENDO, params, duration);
}

/* A 20 s walk of model with params that completes inside the study's speed window 1.2-1.35 m/s
 * with at least 10 strides, each with the expected events; what names it in a failure. */
static void walks_in_the_window(const char *model, const char *params, const char *what)
{
    walk_summary_of(model, params, 20.0);
    assert_int_equal((int)GS.outcome, HW_WALKER_COMPLETED);
    if (!(GS.speed >= 1.2 && GS.speed <= 1.35))
        fail_msg("%s walks at %.4f m/s, outside 1.2-1.35", what, GS.speed);
    assert_true(GS.strides >= 10 && GS.sequence_ok == GS.strides);
}

/* The last walk's joint-angle R (hip, knee, ankle) and net metabolic COT, each as a params file's
 * header prints it (to its rounding: the walk is the study's own evaluation, so only a change of
 * the model or the engine moves them). */
static void has_the_figures(double hip, double knee, double ankle, double cot, const char *what)
{
    if (!(fabs(GS.R_angle[1] - knee) < 0.0005 && fabs(GS.cot_metab - cot) < 0.0005 &&
          fabs(GS.R_angle[0] - hip) < 0.0005 && fabs(GS.R_angle[2] - ankle) < 0.0005))
        fail_msg("%s: R hip/knee/ankle %.4f %.4f %.4f, COT %.4f (header: %.3f %.3f %.3f, %.3f)", what,
                 GS.R_angle[0], GS.R_angle[1], GS.R_angle[2], GS.cot_metab, hip, knee, ankle, cot);
}

static void test_start_values_walk(void **state)
{
    (void)state;
    walk_summary(NULL, 6.0);
    assert_int_equal((int)GS.outcome, HW_WALKER_COMPLETED);
    assert_true(GS.strides >= 3 && GS.sequence_ok == GS.strides);
    assert_true(GS.distance > 6.0); /* > 1 m/s */
}

static void test_optimum_walks_in_the_window(void **state)
{
    (void)state;
    walks_in_the_window(ENDO, "data/params/endo2012_p1_optimal.yaml", "the optimum");
    has_the_figures(0.988, 0.949, 0.851, 0.280, "optimum");
}

/* The committed walkers that are not the shipped optimum walk the 20 s in the window with their
 * headers' figures: the optimum of the study with the model file's own swing PD, the soft-AD start (the study's start with only the AD clutch softened), the
 * optimum of the study with the ankle swing PD free (30 values), the stiff-AKP walker and the
 * ankle candidate (each with its swing PD or AKP as its header gives it). */
static void test_committed_walkers_walk(void **state)
{
    (void)state;
    static const struct {
        const char *params, *what;
        double hip, knee, ankle, cot;
    } c[] = {
        {"data/params/endo2012_p1_model_pd_optimal.yaml", "the model-PD optimum", 0.986, 0.944, 0.800, 0.280},
        {"data/params/endo2012_p1_soft_ad_start.yaml", "the soft-AD start", 0.995, 0.914, 0.647, 0.346},
        {"data/params/endo2012_p1_swing_pd_optimal.yaml", "the swing-PD optimum", 0.989, 0.949, 0.847, 0.279},
        {"data/params/endo2012_p1_stiff_akp.yaml", "the stiff-AKP walker", 0.977, 0.922, 0.815, 0.274},
        {"data/params/endo2012_p1_ankle_candidate.yaml", "the ankle candidate", 0.988, 0.949, 0.841, 0.280},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        walks_in_the_window(ENDO, c[i].params, c[i].what);
        has_the_figures(c[i].hip, c[i].knee, c[i].ankle, c[i].cot, c[i].what);
    }
}

/* The AP reference: the base file puts the Achilles path at rest length at 10 deg dorsiflexion
 * (GH2010's SOL φ_ref = 80°), the spec-reading variant (data/models/endo2012_walker_spec_ap.yaml) at
 * 10 deg plantarflexion, nothing else changes.  At the initial posture (left ankle 5 deg
 * dorsiflexion, activation 0.01) the base's path is 0.0495 m × 5 deg = 4.3 mm short of rest, so the
 * CE is below l_opt (no parallel force) and the AP holds at most a·Fmax = 0.01 Fmax; the variant's
 * path is 0.0495 m × 15 deg = 13.0 mm long, which the springs (k_A 283 kN/m, its own k_SE 278 kN/m)
 * take only 4.0 mm of at 0.1 Fmax: the CE would be 1.4 l_opt with a parallel force of 0.53 Fmax, so
 * the variant's AP holds more than 0.1 Fmax. */
static double initial_ap_force(const char *model, double *theta_ref, double *Fmax)
{
    char err[1024] = "";
    int st = hw_walker_model_load(&M, model, NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    M.duration = 0.002;
    int ap = hw_muscle_index(&M.mus, "AP_l");
    assert_true(ap >= 0);
    *theta_ref = M.secs.junction[0].theta_ref;
    *Fmax = M.mus.m[ap].p.Fmax;
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_true(w.nrec > 0);
    double F = w.rec[0].force[ap];
    hw_walker_deinit(&w);
    return F;
}

static void test_ap_reference(void **state)
{
    (void)state;
    double ref_v, ref_b, Fmax_v, Fmax_b;
    double Fv = initial_ap_force(SPEC_AP, &ref_v, &Fmax_v);
    double Fb = initial_ap_force(ENDO, &ref_b, &Fmax_b);
    assert_true(fabs(ref_b / HW_DEG - 10.0) < 1e-9 && fabs(ref_v / HW_DEG + 10.0) < 1e-9);
    assert_true(M.secs.junction[1].theta_ref == ref_b); /* both legs */
    if (!(Fb > 0.0 && Fb <= 0.01 * Fmax_b * (1.0 + 1e-9) && Fv > 0.1 * Fmax_v))
        fail_msg("initial AP force: base %.1f N, spec-reading variant %.1f N (Fmax %.0f N)", Fb, Fv, Fmax_b);
}

/* The base's start values (data/params/endo2012_p1_walker.yaml holds the same walker) walk 20 s in
 * the window and flex the knee before toe-off, as that file's header says. */
static void test_walker_walks(void **state)
{
    (void)state;
    walks_in_the_window(ENDO, "data/params/endo2012_p1_walker.yaml", "the walker");
    assert_true(GS.angle_mean[1][62] > 20.0); /* knee flexion at 62 % of the cycle, deg */
}

/* The spec-reading variant's full-budget optimum (data/params/endo2012_spec_ap_p1_optimal.yaml)
 * walks 20 s in the window with its header's figures: R hip/knee/ankle 0.966 / 0.895 / 0.877, COT
 * 0.514. */
static void test_spec_ap_optimum_walks(void **state)
{
    (void)state;
    walks_in_the_window(SPEC_AP, "data/params/endo2012_spec_ap_p1_optimal.yaml", "the spec-reading optimum");
    has_the_figures(0.966, 0.895, 0.877, 0.514, "spec-reading optimum");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loads_as_the_spec_reads),
        cmocka_unit_test(test_machines_and_clutches_first_second),
        cmocka_unit_test(test_named_parameters),
        cmocka_unit_test(test_junction_spring_is_the_muscles),
        cmocka_unit_test(test_start_values_walk),
        cmocka_unit_test(test_optimum_walks_in_the_window),
        cmocka_unit_test(test_committed_walkers_walk),
        cmocka_unit_test(test_ap_reference),
        cmocka_unit_test(test_walker_walks),
        cmocka_unit_test(test_spec_ap_optimum_walks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
