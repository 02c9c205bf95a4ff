# hillwalk — the thesis's Chapter 3 study (Endo 2012 §3.2) for any of the nine participants of
# Table A.1 on the walker with the spec's reading of the AP reference angle: endo2012_ch3.yaml
# with three bounds widened so that participant 1's optimum, scaled dynamically similar to each
# participant (the model's similarity: froude), lies inside them:
#
#   hillwalk optimize --study data/studies/endo2012_ch3_nine_spec_ap.yaml --participant all \
#       --starts data/params/endo2012_spec_ap_p1_optimal.yaml --out out/endo2012_nine_spec_ap
#
# Its base is endo2012_ch3_nine.yaml (the corrected walker's nine-participant study, whose base is
# endo2012_ch3.yaml): every entry below is a difference from it.  It is of
# data/models/endo2012_walker_spec_ap.yaml, whose participant-1 optimum it starts from (the spec
# reading's results in docs/RESULTS.md, "The nine participants", are of it); its starts are that
# model file's.
#
# Similar scaling turns N/m stiffnesses per kg into per kg / λ (λ = L/0.99 m, down to 0.758 for
# participants 5 and 8) and lengths into λ times: participant 1's KHP (3538 N/m/kg) and HE series
# stiffness (14 744 N/m/kg) exceed the participant-1 study's upper bounds 4000 and 15 000 for
# several participants, its AP l_opt (0.0200 m) falls below the lower bound 0.02 m for all eight
# others; the thesis prints no bounds.  Here KHP ≤ 6000, HE k_se ≤ 20 000 (/kg) and AP l_opt
# ≥ 0.01 m (the last two the base's); everything else as in endo2012_ch3.yaml (whose notes on the
# parameters apply).
base: endo2012_ch3_nine.yaml
name: endo2012_ch3_nine_spec_ap
description: "Endo 2012 Chapter 3: the 27-parameter forward walker (spec reading of the AP reference), any participant of Table A.1"

model: ../models/endo2012_walker_spec_ap.yaml

parameters:   # the base's 27 (their bounds), with this model file's values as starts
  # 10 spring constants
  - {name: "secs.AD_$leg.stiffness",  start: 0.62401709}   # N·m/rad/kg
  - {name: "secs.KE_$leg.stiffness",  start: 3.0296703}
  - {name: "secs.KF_$leg.stiffness",  start: 3.4603175}
  - {name: "secs.AKP_$leg.stiffness", start: 61.437118}    # N/m/kg
  - {name: "secs.KHA_$leg.stiffness", start: 103.0928}
  - {name: "secs.KHP_$leg.stiffness", upper: 6000.0, start: 3424.6642}
  - {name: "muscles.list.AP_$leg.k_se", start: 3396.5812}
  - {name: "muscles.list.HF_$leg.k_se", start: 9104.6398}
  - {name: "muscles.list.HE_$leg.k_se", start: 11510.501}
  - {name: "ligaments.lig_$leg.stiffness", start: 2.3886447}
  # the hip ligament engagement angle (rad)
  - {name: "ligaments.lig_$leg.angle", start: -0.34307937}
  # 12 Hill-type muscle control parameters
  - {name: "muscles.list.AP_$leg.Fmax",  start: 5663.2}
  - {name: "muscles.list.AP_$leg.l_opt", start: 0.021848}
  - {name: controllers.terms.ap_f.kp,    start: 1.6775}      # G_F
  - {name: controllers.terms.ap_l.kp,    start: 1.5542}      # G_l
  - {name: controllers.terms.ap_v.kp,    start: 1.6489}      # G_v
  - {name: controllers.terms.ap_f.x0,    start: 0.17882}     # F̂0
  - {name: controllers.terms.ap_l.x0,    start: 0.97956}     # l̂0
  - {name: "controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay", start: 0.029911}  # Δt_AP
  - {name: controllers.terms.hat_pd.kp,  start: 4.1041}      # G_p1
  - {name: controllers.terms.hat_pd.kd,  start: 0.69342}     # G_d1
  - {name: "controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp", start: 1.2582}     # G_p2
  - {name: "controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd", start: 0.048562}   # G_d2
  # 4 reference angles (rad)
  - {name: controllers.terms.hat_pd.x0,    start: -0.077586867}  # θ̂_HAT lean
  - {name: controllers.terms.thigh_pd1.x0, start: 0.74347535}    # θ̂_thigh1
  - {name: controllers.terms.thigh_pd2.x0, start: 0.58730329}    # θ̂_thigh2
  - {name: state_machines.knee.transitions.theta_k.ref, start: -0.47989573}   # θ_k

seeding: {fraction: 0.3, spread: 0.05}   # the starts above (0.1 in endo2012_ch3.yaml: more of a small population starts near the seeded walker)
robust: {trials: 0}   # off: the first choice (the robust choice is not yet run on this walker)
