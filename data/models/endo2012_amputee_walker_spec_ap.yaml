# hillwalk — the amputee forward walker (data/models/endo2012_amputee_walker.yaml) on the spec's
# reading of the AP reference angle (10° plantarflexion): the Chapter 3 walker of that reading
# (data/models/endo2012_walker_spec_ap.yaml, participant 1; its parameters were tuned on it), its
# virtual AP's reference angle and every number the prosthesis copies from the intact leg that
# file's.  Kept so that the results of that reading stay reproducible:
# data/params/endo2012_amputee_spec_ap_optimal.yaml (data/studies/endo2012_amputee_spec_ap.yaml),
# data/params/endo2012_amputee_spec_ap_ag_off.yaml (data/studies/endo2012_amputee_spec_ap_ag_off.yaml)
# and docs/RESULTS.md, Appendix C, "the spec reading".
#
# The Chapter 3 walker with its right leg's ankle units replaced by a
# powered ankle prosthesis and its knee's ankle–knee posterior clutch by the artificial
# gastrocnemius (AG).  This forward simulation is NOT in the thesis: the thesis fits the amputee's
# knee and hip kinematically (Appendix C.1, data/models/endo2012_amputee.yaml) and tests the
# prosthesis on one person (C.3); the project's spec (§6.6) proposes this walker to contrast AG off
# and on.
#
# A variant of endo2012_walker_spec_ap.yaml (base:, model/derive.c): everything not named below is
# that file's (and through it endo2012_walker.yaml's), read at every load, so a retune there is a
# retune here: the left (intact) leg,
# the hips, the right knee's KE, KF, KHA, KHP clutches, the segments (the intact leg's masses: the
# thesis gives none for the prosthesis), contact, limits and the state machines.
#
# Right leg, changed (spec §6.4, §6.6; thesis Fig. C-4, @146015–147529):
#   - removed: the AP muscle, its Achilles junction, the AD clutch, the AKP clutch and the ankle
#     swing PD (the machines' actions and terms on them get `leg: l`: the intact leg keeps its copy);
#   - added: the prosthesis controller (prosthesis/prosthesis.h), sampled at 1 kHz by the
#     integrator (zero-order hold): ankle torque = AD spring emulation from HS + a virtual AP (the
#     walker's AP: same Hill law, series spring and Achilles in series, arm, reference angle) with
#     the Eq. 3.5 reflex from FF (the same gains, thresholds and delay) + the swing PD from TO; its
#     clutch command drives AG_r;
#   - AG_r: a monoarticular knee flexor clutch, 120 N·m/rad (@145362), engaged by the controller at
#     the maximum stance knee flexion, released when the knee returns to that angle (zero stretch);
#     it takes AKP_r's place in the list of clutches.
# With these values it walks 20 s with the AG off (`prosthesis.params.ag_on: 0`) and falls with it
# on; data/params/endo2012_amputee_spec_ap_optimal.yaml (data/studies/endo2012_amputee_spec_ap.yaml) retunes the
# prosthesis and the AG spring so that it walks with the AG on (docs/RESULTS.md, Appendix C).
name: endo2012_amputee_walker_spec_ap
base: endo2012_walker_spec_ap.yaml

remove:
  - muscles.list.AP_r
  - achilles.achilles_r
  - secs.AD_r

replace:
  secs.AKP_r: {name: AG_r, joint: knee_r, sign: -1, stiffness: 120}   # artificial gastrocnemius

set:
  state_machines.ankle.entry[engage=AD_$leg].leg: l
  state_machines.knee.entry[engage=AKP_$leg].leg: l
  controllers.terms.s0_ap.leg: l
  controllers.terms.ap_f.leg: l
  controllers.terms.ap_l.leg: l
  controllers.terms.ap_v.leg: l
  controllers.terms.ankle_pd.leg: l

# The prosthesis (model/walker_prosthesis.c; every parameter in prosthesis/prosthesis.h).  Its
# virtual AP is the intact AP above with its series spring and the Achilles (k_A = Y·CSA/l = 283 428
# N/m, rest 0.2237 m for participant 1) as one spring; the AD spring is AD_l's stiffness, the swing
# PD ankle_pd's gains.  Contact switches: the right heel and ball points at or below the ground.
# Its numbers are copies of the base's (AP_l, achilles_l, AD_l, ankle_pd): the controller is a
# device with its own parameter table; test_amputee_walker holds them equal to the intact leg's.
add:
  prosthesis:
    leg: r
    ankle: ankle_r
    knee: knee_r
    clutch: AG_r
    params: {dt: 0.001, fmax: 5663.2, l_opt: 0.021848, v_max: 6, n_ecc: 1.8, k_hill: 5, w: 0.56, tau: 0.01,
             k_se: 278180, l_slack: 0.0337, k_tendon: 283428, l_tendon: 0.2237, arm: 0.0495,
             theta_ref: -0.17453292519943295, s0: 0.01, s_min: 0.01, s_max: 1.0,
             g_f: 1.6775, f0: 0.17882, g_l: 1.5542, l0: 0.97956, g_v: 1.6489, v0: 0.0, delay: 0.029911,
             k_ad: 51.107, kp: 30.0, kd: 1.0, theta_pd: 0.0, k_ag: 120, t_bounce: 0.01}
