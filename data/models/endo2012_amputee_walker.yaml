# hillwalk — the Endo (2012) transtibial amputee as a forward walker: the Chapter 3 walker
# (data/models/endo2012_walker.yaml, participant 1, with GH2010's AP reference angle) with the right
# leg's ankle units replaced by a powered ankle prosthesis and its knee's ankle–knee posterior
# clutch by the artificial gastrocnemius (AG).  This forward simulation is NOT in the thesis: the
# thesis fits the amputee's knee and hip kinematically (Appendix C.1, data/models/endo2012_amputee.yaml)
# and tests the prosthesis on one person (C.3); the project's spec (§6.6) proposes this walker to
# contrast AG off and on.  The same walker on the spec's reading of the AP reference (−10°) is
# data/models/endo2012_amputee_walker_spec_ap.yaml (docs/RESULTS.md, Appendix C).
#
# A variant of endo2012_walker.yaml (base:, model/derive.c): everything not named below is that
# file's, read at every load, so a retune there is a retune here: the left (intact) leg,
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
#     it takes AKP_r's place in the list of clutches.  The maximum-flexion detector waits for the
#     knee to extend flex_hyst = 3° below its running stance maximum: this walker's stance knee
#     pauses at foot flat (24°) and dips by 0.5° (1.9° in the first stance, from the initial
#     conditions) before flexing on to its maximum of 26° and extending by 25–29° into mid stance,
#     and the pause rule (flex_hyst 0) would engage the AG at the dip, where the knee flexing on
#     releases it within 15 ms (prosthesis/prosthesis.h).  3° is 1.6× the largest dip and costs
#     3° of the spring's stretch.
# data/studies/endo2012_amputee.yaml (AG on) and endo2012_amputee_ag_off.yaml retune the
# prosthesis (and the AG spring) from these values; docs/RESULTS.md, Appendix C, gives how this
# walker does with the AG off and on and the studies' optima.
name: endo2012_amputee_walker
base: endo2012_walker.yaml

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
# Its numbers are copies of the base's (AP_l with its reference angle, 10° dorsiflexion; achilles_l;
# the ap_f, ap_l, ap_v reflex terms; AD_l; ankle_pd): the controller is a device with its own
# parameter table; test_amputee_walker holds them equal to the intact leg's.
add:
  prosthesis:
    leg: r
    ankle: ankle_r
    knee: knee_r
    clutch: AG_r
    params: {dt: 0.001, fmax: 5185.2751772299898, l_opt: 0.024832024371548585, v_max: 6, n_ecc: 1.8, k_hill: 5,
             w: 0.56, tau: 0.01, k_se: 480250.46767204191, l_slack: 0.0337, k_tendon: 283428, l_tendon: 0.2237,
             arm: 0.0495, theta_ref: 0.17453292519943295, s0: 0.01, s_min: 0.01, s_max: 1.0,
             g_f: 0.98248285911539868, f0: 0.1164138355038426, g_l: 0.64383261944181536, l0: 0.94439252353571423,
             g_v: 1.7205806830035173, v0: 0.0, delay: 0.033149669100501433,
             k_ad: 886.83066662240253, kp: 30.0, kd: 1.0, theta_pd: 0.0, k_ag: 120, t_bounce: 0.01,
             flex_hyst: 0.052359877559829883}   # 3°
