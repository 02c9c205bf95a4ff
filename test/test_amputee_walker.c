/* The amputee forward walker (data/models/endo2012_amputee_walker.yaml): the Chapter 3 walker with
 * the right leg's ankle units replaced by the prosthesis controller (prosthesis/), sampled by the
 * integrator at 1 kHz, written as a variant of endo2012_walker.yaml (base:, model/derive.c); and
 * the same walker on the spec's reading of the AP reference
 * (data/models/endo2012_amputee_walker_spec_ap.yaml, a variant of endo2012_walker_spec_ap.yaml).
 * Each loads with the right leg's units removed and the AG added, shares every other number with
 * its intact walker whatever that file's values, and its prosthesis copies the intact leg's AP,
 * reflex, AD and swing PD; in closed loop (2 s of the shipped AG-on optimum) the sampler runs at exactly k·dt,
 * the torque the right-hand side applies is the module's command held since the last sample, a
 * replay of the measured samples through a fresh controller gives the same outputs bit for bit,
 * the controller's heel strike, foot flat, maximum stance knee flexion and toe off follow the
 * walker's root-found ones (its own gait machines still run on the prosthesis leg) by at most one
 * sample, its states move only along Fig. C-4's machine, and the AG clutch in the simulation
 * follows its command.  The shipped AG-on optima (data/params/endo2012_amputee_optimal.yaml, from
 * data/studies/endo2012_amputee.yaml; data/params/endo2012_amputee_spec_ap_optimal.yaml, from
 * data/studies/endo2012_amputee_spec_ap.yaml) walk 20 s in the study's speed window with the AG
 * engaged in every prosthesis stance; the same walkers with the AG off are printed, and the
 * corrected walker's optimum, which uses its AG, falls without it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "model/walker_internal.h"
#include "prosthesis/prosthesis.h"
#include "test/util.h"

#define AMP "data/models/endo2012_amputee_walker.yaml"
#define ENDO "data/models/endo2012_walker.yaml"
#define AMP_OPT "data/params/endo2012_amputee_optimal.yaml"
#define AMP_SPEC "data/models/endo2012_amputee_walker_spec_ap.yaml"
#define ENDO_SPEC "data/models/endo2012_walker_spec_ap.yaml"
#define AMP_SPEC_OPT "data/params/endo2012_amputee_spec_ap_optimal.yaml"
/* the AG-on optimum's header: R hip, knee, ankle, COT */
#define PIN_R_HIP 0.991
#define PIN_R_KNEE 0.907
#define PIN_R_ANKLE 0.776
#define PIN_COT 0.347

static hw_walker_model A, E;

static void load(hw_walker_model *m, const char *path)
{
    char err[1024] = "";
    int st = hw_walker_model_load(m, path, NULL, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
}

/* The left (intact) leg's copy of the control term `name` of model e, or NULL. */
static const hw_ctrl_term *left_term(const hw_walker_model *e, const char *name)
{
    for (int u = 0; u < e->ctrl.nterms; u++)
        if (strcmp(e->ctrl.term[u].name, name) == 0 && e->ctrl.term[u].leg == 0)
            return &e->ctrl.term[u];
    return NULL;
}

static void check_variant(const char *amp, const char *endo)
{
    load(&A, amp);
    load(&E, endo);
    assert_true(A.pros.on);
    assert_string_equal(A.ctrl.leg[A.pros.leg].name, "r");
    assert_int_equal(A.pros.ankle_q, hw_skeleton_q_index(&A.skel, "ankle_r"));
    assert_int_equal(A.pros.clutch, hw_sec_index(&A.secs, "AG_r"));
    assert_int_equal(A.mus.n, E.mus.n - 1);        /* no AP_r */
    assert_int_equal(A.secs.n, E.secs.n - 1);      /* AD_r, AKP_r out, AG_r in */
    assert_int_equal(A.secs.nj, E.secs.nj - 1);    /* no right Achilles junction */
    assert_int_equal(A.ctrl.ntorques, E.ctrl.ntorques - 1); /* no right ankle PD */
    assert_true(hw_sec_index(&A.secs, "AD_r") < 0 && hw_sec_index(&A.secs, "AKP_r") < 0);
    const hw_sec_def *ag = &A.secs.sec[A.pros.clutch];
    assert_true(ag->nj == 1 && ag->k == 120.0);
    /* everything else is endo2012_walker.yaml's */
    for (int i = 0; i < A.mus.n; i++) {
        int j = -1;
        for (int k = 0; k < E.mus.n; k++)
            if (strcmp(E.mus.m[k].name, A.mus.m[i].name) == 0)
                j = k;
        assert_true(j >= 0);
        if (memcmp(&A.mus.m[i].p, &E.mus.m[j].p, sizeof A.mus.m[i].p) != 0)
            fprintf(stderr, "muscle %s differs from %s's: the derivation in %s changed it\n",
                    A.mus.m[i].name, endo, amp);
        assert_memory_equal(&A.mus.m[i].p, &E.mus.m[j].p, sizeof A.mus.m[i].p);
    }
    for (int i = 0; i < A.secs.n; i++) {
        if (i == A.pros.clutch)
            continue;
        int j = hw_sec_index(&E.secs, A.secs.sec[i].name);
        assert_true(j >= 0);
        if (!(A.secs.sec[i].k == E.secs.sec[j].k && A.secs.sec[i].R[0] == E.secs.sec[j].R[0]))
            fprintf(stderr, "clutch %s differs from %s's: the derivation in %s changed it\n",
                    A.secs.sec[i].name, endo, amp);
        assert_true(A.secs.sec[i].k == E.secs.sec[j].k && A.secs.sec[i].R[0] == E.secs.sec[j].R[0]);
    }
    assert_int_equal(A.ctrl.nterms, E.ctrl.nterms - 5); /* s0_ap, ap_f, ap_l, ap_v, ankle_pd of the right leg */
    for (int t = 0; t < A.ctrl.nterms; t++) {
        int found = 0;
        for (int u = 0; u < E.ctrl.nterms && !found; u++) {
            const hw_ctrl_term *a = &A.ctrl.term[t], *e = &E.ctrl.term[u];
            found = strcmp(a->name, e->name) == 0 && a->leg == e->leg && a->kp == e->kp &&
                    a->kd == e->kd && a->x0 == e->x0 && a->delay == e->delay;
        }
        if (!found)
            fprintf(stderr, "term %s (leg %d) differs from %s's: the derivation in %s changed it\n",
                    A.ctrl.term[t].name, A.ctrl.term[t].leg, endo, amp);
        assert_true(found);
    }
    /* the virtual AP is the intact AP with the Achilles of the same participant (the prosthesis's
     * parameter table is the one copy of the base's numbers in the variant) */
    const hw_pros_params *p = &A.pros.p;
    const int ap = hw_muscle_index(&A.mus, "AP_l");
    assert_true(ap >= 0);
    if (!(p->fmax == A.mus.m[ap].p.Fmax && p->l_opt == A.mus.m[ap].p.l_opt &&
          p->k_se == A.mus.m[ap].p.k_se && p->l_slack == A.mus.m[ap].p.l_slack))
        fprintf(stderr, "the prosthesis's virtual AP differs from AP_l of %s: copy AP_l's values "
                "into prosthesis.params of %s\n", endo, amp);
    assert_true(p->fmax == A.mus.m[ap].p.Fmax && p->l_opt == A.mus.m[ap].p.l_opt);
    assert_true(p->k_se == A.mus.m[ap].p.k_se && p->l_slack == A.mus.m[ap].p.l_slack);
    assert_true(fabs(p->v_max * p->l_opt - A.mus.m[ap].p.v_max) < 1e-15);
    assert_true(fabs(p->k_tendon / A.secs.junction[0].k_achilles - 1) < 1e-5);
    assert_true(fabs(p->l_tendon - A.secs.junction[0].l_achilles) < 1e-4);
    assert_true(p->k_ad == E.secs.sec[hw_sec_index(&E.secs, "AD_r")].k);
    /* ... with the intact AP's reference angle (the Achilles path's), its reflex and the swing PD */
    assert_true(fabs(p->theta_ref - A.secs.junction[0].theta_ref) < 1e-15);
    const hw_ctrl_term *tf = left_term(&E, "ap_f"), *tl = left_term(&E, "ap_l"), *tv = left_term(&E, "ap_v");
    const hw_ctrl_term *pd = left_term(&E, "ankle_pd");
    assert_true(tf && tl && tv && pd);
    if (!(p->g_f == tf->kp && p->f0 == tf->x0 && p->g_l == tl->kp && p->l0 == tl->x0 && p->g_v == tv->kp &&
          p->v0 == tv->x0 && p->delay == E.ctrl.delay[tf->delay] && p->kp == -pd->kp && p->kd == -pd->kd &&
          p->theta_pd == pd->x0))
        fprintf(stderr, "the prosthesis's reflex or swing PD differs from %s's: copy its values into "
                "prosthesis.params of %s\n", endo, amp);
    assert_true(p->g_f == tf->kp && p->f0 == tf->x0 && p->g_l == tl->kp && p->l0 == tl->x0);
    assert_true(p->g_v == tv->kp && p->v0 == tv->x0 && p->delay == E.ctrl.delay[tf->delay]);
    assert_true(p->kp == -pd->kp && p->kd == -pd->kd && p->theta_pd == pd->x0);
}

/* The walker and its spec-reading variant, each against its intact walker; the two differ in the
 * virtual AP's reference angle as their intact walkers do (10° dorsiflexion, 10° plantarflexion). */
static void test_loads(void **state)
{
    (void)state;
    const double deg10 = 0.17453292519943295; /* rad */
    check_variant(AMP_SPEC, ENDO_SPEC);
    const double ref_spec = A.pros.p.theta_ref;
    check_variant(AMP, ENDO);
    assert_true(fabs(A.pros.p.theta_ref - deg10) < 1e-15);
    assert_true(fabs(ref_spec + deg10) < 1e-15);
}

/* Allowed ankle and AG transitions (Fig. C-4, prosthesis.h). */
static int ankle_ok(int from, int to)
{
    return from == to || (from == HW_PROS_A3 && to == HW_PROS_A1) || (from == HW_PROS_A3 && to == HW_PROS_A2) ||
           (from == HW_PROS_A1 && to == HW_PROS_A2) || (from == HW_PROS_A1 && to == HW_PROS_A3) ||
           (from == HW_PROS_A2 && to == HW_PROS_A3);
}
static int ag_ok(int from, int to)
{
    return from == to || (from == HW_PROS_K1 && to == HW_PROS_K2) || (from == HW_PROS_K2 && to == HW_PROS_K3) ||
           (from == HW_PROS_K1 && to == HW_PROS_K3) || (from == HW_PROS_K3 && to == HW_PROS_K1);
}

static void test_closed_loop(void **state)
{
    (void)state;
    char err[1024] = "";
    int st = hw_walker_model_load(&A, AMP, AMP_OPT, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    A.duration = 2.0;
    static hw_walker w;
    st = hw_walker_init(&w, &A, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    const int cap = 2100;
    hw_walker_pros_sample *tr = calloc((size_t)cap, sizeof *tr);
    assert_non_null(tr);
    w.pros_trace = tr;
    w.pros_trace_cap = cap;
    assert_int_equal(hw_walker_run(&w), 0);
    const double dt = A.pros.p.dt;
    const int n = w.pros_ntrace;
    /* a sample at every k·dt up to the end, bit for bit */
    assert_true(n >= 1000);
    assert_int_equal(n, (int)w.pros_samples);
    assert_int_equal(w.stats.samples, n - 1); /* the driver's; sample 0 is the walker's own */
    for (int k = 0; k < n; k++)
        assert_true(tr[k].t == (double)k * dt);
    /* (a run that ends at a sample instant, on a fall found at that step, ends before its sample) */
    assert_true(w.t_end - tr[n - 1].t <= dt * (1 + 1e-9));
    /* the held torque is the command, on the ankle coordinate */
    const double sgn = A.skel.body[A.pros.ankle_q - 2].joint_sign;
    for (int k = 0; k < n; k++)
        assert_true(tr[k].Q == -sgn * tr[k].out.torque);
    /* ... and the RHS applies exactly it: the generalised forces with and without it differ by it,
     * on that coordinate only */
    {
        walker_ws *ws = w.ws;
        const double *y = hw_walker_state(&w);
        walker_kin_at(&w, ws, y);
        double Q1[HW_MAX_Q] = {0}, Q0[HW_MAX_Q] = {0};
        hw_walker_passive_torques(&w, &ws->kin, Q1);
        const double keep = w.pros_Q;
        w.pros_Q = 0.0;
        hw_walker_passive_torques(&w, &ws->kin, Q0);
        w.pros_Q = keep;
        for (int i = 0; i < w.nq; i++)
            assert_true(Q1[i] - Q0[i] == (i == A.pros.ankle_q ? keep : 0.0));
        assert_true(keep == tr[n - 1].Q);
    }
    /* the closed loop calls the module and nothing else: a replay gives the same bits */
    hw_pros_state ps;
    assert_int_equal(hw_pros_init(&ps, &A.pros.p, &tr[0].in), 0);
    for (int k = 0; k < n; k++) {
        hw_pros_out o;
        hw_pros_step(&ps, &A.pros.p, &tr[k].in, &o);
        assert_memory_equal(&o, &tr[k].out, sizeof o);
    }
    /* states along Fig. C-4; HS and TO one sample or less after the walker's own root-found
     * touchdown and liftoff of the right leg (its `leg` machine) */
    const int legm = hw_ctrl_machine_index(&A.ctrl, "leg");
    const int r = A.pros.leg;
    int nhs = 0, nto = 0, nff = 0, nmax = 0, nagoff = 0, nhyst = 0;
    const int hyst = A.pros.p.flex_hyst > 0;
    assert_true(A.pros.p.flex_t_min == 0);
    double kmax = tr[0].in.knee;
    for (int k = 1; k < n; k++) {
        assert_true(ankle_ok(tr[k - 1].out.ankle_state, tr[k].out.ankle_state));
        assert_true(ag_ok(tr[k - 1].out.ag_state, tr[k].out.ag_state));
        const int ev = tr[k].out.events;
        nff += (ev & HW_PROS_EV_FF) != 0;
        nmax += (ev & HW_PROS_EV_MAXFLEX) != 0;
        nagoff += (ev & HW_PROS_EV_AG_OFF) != 0;
        /* the maximum stance knee flexion with flex_hyst: at least flex_hyst below the knee's
         * maximum since heel strike (the detector's is since it armed, at or after heel strike) */
        if (ev & HW_PROS_EV_HS)
            kmax = tr[k].in.knee;
        kmax = fmax(kmax, tr[k].in.knee);
        if ((ev & HW_PROS_EV_MAXFLEX) && hyst) {
            assert_true(tr[k].in.knee <= kmax - A.pros.p.flex_hyst && tr[k].in.knee_vel <= 0);
            nhyst++;
        }
        /* foot flat and (the pause rule) the maximum stance knee flexion likewise after the
         * walker's own ankle machine's a2 and knee machine's k2 (flat_foot, the knee's q_min root) */
        if (ev & (HW_PROS_EV_FF | (hyst ? 0 : HW_PROS_EV_MAXFLEX))) {
            const int mach = hw_ctrl_machine_index(&A.ctrl, (ev & HW_PROS_EV_FF) ? "ankle" : "knee");
            const int to = hw_ctrl_state_index(&A.ctrl, mach, (ev & HW_PROS_EV_FF) ? "a2" : "k2");
            assert_true(mach >= 0 && to >= 0);
            double best = 1e9;
            for (int i = 0; i < w.cd.nlog; i++) {
                const hw_ctrl_record *L = &w.log[i];
                if (L->machine == mach && L->leg == r && L->to == to && L->t <= tr[k].t)
                    best = fmin(best, tr[k].t - L->t);
            }
            assert_true(best >= 0 && best <= dt);
        }
        if (ev & (HW_PROS_EV_HS | HW_PROS_EV_TO)) {
            const hw_gait_event want = (ev & HW_PROS_EV_HS) ? HW_EV_TOUCHDOWN : HW_EV_LIFTOFF;
            double best = 1e9;
            for (int i = 0; i < w.cd.nlog; i++) {
                const hw_ctrl_record *L = &w.log[i];
                if (L->machine == legm && L->leg == r && L->event == want && L->t <= tr[k].t)
                    best = fmin(best, tr[k].t - L->t);
            }
            assert_true(best >= 0 && best <= dt);
            nhs += (ev & HW_PROS_EV_HS) != 0;
            nto += (ev & HW_PROS_EV_TO) != 0;
        }
        /* the AG clutch follows the command: on while commanded (until it releases itself at zero
         * stretch), never on when not */
        if (!tr[k].out.clutch)
            assert_false(tr[k].clutch_engaged);
        if (tr[k].out.clutch && !tr[k - 1].out.clutch)
            assert_true(tr[k].clutch_engaged);
    }
    const hw_sec_state *ags = &w.sec[A.pros.clutch];
    printf("  amputee walker: %s at %.3f s (%s); prosthesis leg: %d HS, %d FF, %d max stance knee "
           "flexions (AG on), %d AG releases (clutch released %d times, %.2g J discarded by releases at TO), %d TO; %d samples, "
           "%ld integrator re-initialisations\n",
           hw_walker_outcome_name(w.outcome), w.t_end, w.message[0] ? w.message : "-", nhs, nff, nmax,
           nagoff, ags->n_release, ags->lost, nto, n, w.stats.reinits);
    /* the first steps: the right foot starts in swing (A3), lands, goes flat and takes the AG
     * through its cycle */
    assert_int_equal(tr[0].out.ankle_state, HW_PROS_A3);
    assert_true(nhs >= 1 && nff >= 1 && nmax >= 1);
    assert_int_equal(nhyst, hyst ? nmax : 0);
    free(tr);
    hw_walker_deinit(&w);
}

/* The controller's parameters by path (prosthesis.params.<field>); AG off keeps the clutch free;
 * the AG off / on contrast of the pilot study (spec §6.6) is printed. */
static void test_params_and_ag_off(void **state)
{
    (void)state;
    load(&A, AMP);
    char err[1024] = "";
    assert_int_equal(hw_walker_set_param(&A, "prosthesis.params.g_f", 1.4, err, sizeof err), 0);
    assert_true(A.pros.p.g_f == 1.4);
    assert_true(hw_walker_set_param(&A, "prosthesis.params.ag_on", 0.5, err, sizeof err) < 0);
    assert_non_null(strstr(err, "prosthesis.params.ag_on: ag_on = 0.5: expected"));
    assert_true(hw_walker_set_param(&A, "prosthesis.params.gf", 1, err, sizeof err) < 0);
    assert_non_null(strstr(err, "prosthesis.params.g_f"));  /* the nearest valid path */
    assert_true(hw_walker_set_param(&E, "prosthesis.params.g_f", 1, err, sizeof err) < 0); /* none */
    double t_end[2];
    for (int on = 0; on < 2; on++) {
        load(&A, AMP);
        assert_int_equal(hw_walker_set_param(&A, "prosthesis.params.ag_on", on, err, sizeof err), 0);
        A.duration = 2.0;
        static hw_walker w;
        assert_int_equal(hw_walker_init(&w, &A, err, sizeof err), 0);
        assert_int_equal(hw_walker_run(&w), 0);
        const hw_sec_state *ag = &w.sec[A.pros.clutch];
        if (!on)
            assert_int_equal(ag->n_engage, 0);
        else
            assert_true(ag->n_engage >= 1);
        t_end[on] = w.t_end;
        hw_walker_deinit(&w);
    }
    printf("  AG off: the walk ends at %.3f s; AG on: at %.3f s\n", t_end[0], t_end[1]);
}

/* Loaded for another participant, the virtual AP scales as the intact AP, the AG (hardware) not. */
static void test_participant_scaling(void **state)
{
    (void)state;
    char err[1024] = "";
    static hw_walker_model S;
    assert_int_equal(hw_walker_model_load_as(&S, AMP, NULL, 60.0, 0.90, err, sizeof err), 0);
    load(&A, AMP);
    const int ap = hw_muscle_index(&S.mus, "AP_l");
    assert_true(fabs(S.pros.p.l_opt - S.mus.m[ap].p.l_opt) < 1e-15);
    assert_true(fabs(S.pros.p.k_se - S.mus.m[ap].p.k_se) < 1e-9 * S.pros.p.k_se);
    assert_true(fabs(S.pros.p.k_tendon / S.secs.junction[0].k_achilles - 1) < 1e-5);
    assert_true(fabs(S.pros.p.arm - S.secs.junction[0].r_ankle) < 1e-12);
    assert_true(S.secs.sec[S.pros.clutch].k == 120.0 && S.pros.p.k_ag == 120.0);
    assert_true(S.pros.p.kp == A.pros.p.kp && S.pros.p.g_f == A.pros.p.g_f);
    assert_true(S.pros.p.k_ad < A.pros.p.k_ad);
}

/* `hillwalk simulate` writes every sample to prosthesis.csv; a walker without a prosthesis none. */
static void test_simulate_csv(void **state)
{
    (void)state;
    char dir[256], cmd[1024], out[4096], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "amp"), 0);
    snprintf(cmd, sizeof cmd, "simulate --model %s --duration 0.3 --quiet --out %s/a", AMP, dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/a/prosthesis.csv", dir);
    int lines = 0;
    assert_true(hwt_count_in_file(path, "t_s,ankle_rad,", &lines) == 1);
    assert_int_equal(lines, 1 + 301); /* header, samples at 0, 1, .., 300 ms */
    snprintf(cmd, sizeof cmd, "simulate --model %s --duration 0.05 --quiet --out %s/b", ENDO, dir);
    assert_int_equal(hwt_run(cmd, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/b/prosthesis.csv", dir);
    assert_true(hwt_count_in_file(path, "t_s", NULL) < 0);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* Bad prosthesis sections fail with file:line. */
static void test_bad_section(void **state)
{
    (void)state;
    static const char *const cases[][2] = {
        {"  leg: r\n", "  leg: x\n"},
        {"  clutch: AG_r\n", "  clutch: AG_x\n"},
        {"g_f: 0.98248285911539868,", "g_f: -1.2,"},
        {"delay: 0.033149669100501433,", "delay: 0.2,"},
        {"  knee: knee_r\n", "  knee: kne_r\n"},
    };
    static const char *const want[] = {"unknown leg 'x'", "no clutch 'AG_x'", "params.g_f = -1.2",
                                       "params.delay = 0.2", "knee 'kne_r'"};
    size_t len = 0;
    FILE *f = fopen(AMP, "rb");
    assert_non_null(f);
    static char text[1 << 16], mod[1 << 16];
    len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = '\0';
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const char *at = strstr(text, "prosthesis:\n");
        assert_non_null(at);
        const char *p = strstr(at, cases[c][0]);
        assert_non_null(p);
        snprintf(mod, sizeof mod, "%.*s%s%s", (int)(p - text), text, cases[c][1], p + strlen(cases[c][0]));
        const char *path = "data/models/.test_amputee_bad.yaml";
        f = fopen(path, "wb");
        assert_non_null(f);
        fputs(mod, f);
        fclose(f);
        char err[1024] = "";
        hw_walker_model m;
        assert_true(hw_walker_model_load(&m, path, NULL, err, sizeof err) < 0);
        remove(path);
        if (!strstr(err, want[c]) || !strstr(err, ".test_amputee_bad.yaml:"))
            fprintf(stderr, "case %zu: %s\n", c, err);
        assert_non_null(strstr(err, want[c]));
        assert_non_null(strstr(err, ".test_amputee_bad.yaml:"));
    }
}

/* An AG-on optimum walks the full 20 s inside 1.2-1.35 m/s, every stride with the expected
 * events, the AG engaged once per prosthesis stance, with the R and COT its header states (each to
 * the rounding it is printed with: the walk is the study's own evaluation, so only a change of the
 * model or the engine moves them; pin: R hip, knee, ankle, COT).  20 s of this walker take ~2-8 s
 * of wall clock on a loaded machine.  With the AG off the same walker is printed.  Hands back its AG
 * spring, the energy left in the AG at its releases and the outcome of the walk with the AG off. */
static void optimum_walks(const char *amp, const char *opt, const double pin[4], double *k_ag_out,
                          double *ag_lost, hw_walker_outcome *off)
{
    hw_gait_summary gs, *g = &gs;
    char err[1024] = "";
    static hw_walker_model O;
    int st = hw_walker_model_load(&O, amp, opt, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    assert_true(O.pros.p.ag_on == 1.0);
    const double k_ag = O.secs.sec[O.pros.clutch].k;
    assert_true(k_ag == O.pros.p.k_ag); /* both copies of the AG spring set */
    O.duration = 20.0;
    static hw_walker w;
    assert_int_equal(hw_walker_init(&w, &O, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(hw_gait_summarise(&w, "data/reference/winter1991_normal.csv", g, err, sizeof err), 0);
    const hw_sec_state *ag = &w.sec[O.pros.clutch];
    printf("  %s: %s at %.3f s, %.4f m/s, %d strides, R %.3f/%.3f/%.3f, COT %.3f; AG k %.2f "
           "N*m/rad engaged %d times, %.2f J left in it at release\n", opt,
           hw_walker_outcome_name(w.outcome), w.t_end, g->speed, g->strides, g->R_angle[0], g->R_angle[1],
           g->R_angle[2], g->cot_metab, k_ag, ag->n_engage, ag->lost);
    assert_int_equal((int)g->outcome, HW_WALKER_COMPLETED);
    if (!(g->speed >= 1.2 && g->speed <= 1.35))
        fail_msg("%s walks at %.4f m/s, outside 1.2-1.35", opt, g->speed);
    assert_true(g->strides >= 10 && g->sequence_ok == g->strides);
    assert_true(ag->n_engage >= g->strides && ag->n_engage <= g->strides + 2);
    *k_ag_out = k_ag;
    *ag_lost = ag->lost;
    if (!(fabs(g->R_angle[0] - pin[0]) < 0.0005 && fabs(g->R_angle[1] - pin[1]) < 0.0005 &&
          fabs(g->R_angle[2] - pin[2]) < 0.0005 && fabs(g->cot_metab - pin[3]) < 0.0005))
        fail_msg("%s: R hip/knee/ankle %.4f %.4f %.4f, COT %.4f (header: %.3f %.3f %.3f, %.3f)", opt,
                 g->R_angle[0], g->R_angle[1], g->R_angle[2], g->cot_metab, pin[0], pin[1], pin[2], pin[3]);
    hw_walker_deinit(&w);

    assert_int_equal(hw_walker_set_param(&O, "prosthesis.params.ag_on", 0, err, sizeof err), 0);
    O.duration = 20.0;
    assert_int_equal(hw_walker_init(&w, &O, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&w), 0);
    assert_int_equal(w.sec[O.pros.clutch].n_engage, 0);
    printf("  the same walker, AG off: %s at %.3f s\n", hw_walker_outcome_name(w.outcome), w.t_end);
    *off = w.outcome;
    hw_walker_deinit(&w);
}

static void test_optimum_walks_with_the_ag(void **state)
{
    (void)state;
    static const double pin[4] = {PIN_R_HIP, PIN_R_KNEE, PIN_R_ANKLE, PIN_COT};
    double k_ag, lost;
    hw_walker_outcome off;
    optimum_walks(AMP, AMP_OPT, pin, &k_ag, &lost, &off);
    /* its AG, engaged after the stance maximum (the study bounds flex_hyst above the foot-flat
     * dip), does work the walker needs: without it the same values fall */
    assert_int_not_equal((int)off, HW_WALKER_COMPLETED);
}

/* The spec reading's AG-on optimum: its AG spring moved off the hardware's 120 N·m/rad, released
 * at toe off still stretched (it held the knee while engaged). */
static void test_spec_ap_optimum_walks_with_the_ag(void **state)
{
    (void)state;
    static const double pin[4] = {0.963, 0.842, 0.873, 0.677};
    double k_ag, lost;
    hw_walker_outcome off;
    optimum_walks(AMP_SPEC, AMP_SPEC_OPT, pin, &k_ag, &lost, &off);
    assert_true(k_ag != 120.0 && lost > 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loads),
        cmocka_unit_test(test_closed_loop),
        cmocka_unit_test(test_params_and_ag_off),
        cmocka_unit_test(test_participant_scaling),
        cmocka_unit_test(test_simulate_csv),
        cmocka_unit_test(test_bad_section),
        cmocka_unit_test(test_optimum_walks_with_the_ag),
        cmocka_unit_test(test_spec_ap_optimum_walks_with_the_ag),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
