# hillwalk — the thesis's Chapter 3 study (Endo 2012 §3.2) for any of the nine participants of
# Table A.1 on the walker with the spec's reading of the AP reference angle: endo2012_ch3.yaml
# with three bounds widened so that participant 1's optimum, scaled dynamically similar to each
# participant (the model's similarity: froude), lies inside them:
#
#   hillwalk optimize --study data/studies/endo2012_ch3_nine_spec_ap.yaml --participant all \
#       --starts data/params/endo2012_spec_ap_p1_optimal.yaml --out out/endo2012_nine_spec_ap
#
# It is of data/models/endo2012_walker_spec_ap.yaml, whose participant-1 optimum it starts from (the
# spec reading's results in docs/RESULTS.md, "The nine participants", are of it); its starts are
# that model file's.  The corrected walker's nine-participant study is endo2012_ch3_nine.yaml.
#
# Similar scaling turns N/m stiffnesses per kg into per kg / λ (λ = L/0.99 m, down to 0.758 for
# participants 5 and 8) and lengths into λ times: participant 1's KHP (3538 N/m/kg) and HE series
# stiffness (14 744 N/m/kg) exceed the participant-1 study's upper bounds 4000 and 15 000 for
# several participants, its AP l_opt (0.0200 m) falls below the lower bound 0.02 m for all eight
# others; the thesis prints no bounds.  Here KHP ≤ 6000, HE k_se ≤ 20 000 (/kg) and AP l_opt
# ≥ 0.01 m; everything else as in endo2012_ch3.yaml (whose notes on the parameters apply).
name: endo2012_ch3_nine_spec_ap
description: "Endo 2012 Chapter 3: the 27-parameter forward walker (spec reading of the AP reference), any participant of Table A.1"

model: ../models/endo2012_walker_spec_ap.yaml
reference: ../reference/winter1991_normal.csv   # the participants' own curves are not public

parameters:
  # 10 spring constants
  - {name: "secs.AD_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 0.62401709, per_kg: true}   # N·m/rad
  - {name: "secs.KE_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 3.0296703, per_kg: true}
  - {name: "secs.KF_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 3.4603175, per_kg: true}
  - {name: "secs.AKP_$leg.stiffness", lower: 1.0,  upper: 4000.0, start: 61.437118, per_kg: true}   # N/m
  - {name: "secs.KHA_$leg.stiffness", lower: 1.0,  upper: 4000.0, start: 103.0928, per_kg: true}
  - {name: "secs.KHP_$leg.stiffness", lower: 1.0,  upper: 6000.0, start: 3424.6642, per_kg: true}
  - {name: "muscles.list.AP_$leg.k_se", lower: 20.0, upper: 15000.0, start: 3396.5812, per_kg: true}
  - {name: "muscles.list.HF_$leg.k_se", lower: 20.0, upper: 15000.0, start: 9104.6398, per_kg: true}
  - {name: "muscles.list.HE_$leg.k_se", lower: 20.0, upper: 20000.0, start: 11510.501, per_kg: true}
  - {name: "ligaments.lig_$leg.stiffness", lower: 0.01, upper: 10.0, start: 2.3886447, per_kg: true}
  # the hip ligament engagement angle (rad; [-25, 10] deg)
  - {name: "ligaments.lig_$leg.angle", lower: -0.43633, upper: 0.17453, start: -0.34307937}
  # 12 Hill-type muscle control parameters
  - {name: "muscles.list.AP_$leg.Fmax",  lower: 1000.0, upper: 8000.0, start: 5663.2}
  - {name: "muscles.list.AP_$leg.l_opt", lower: 0.01, upper: 0.08, start: 0.021848}
  - {name: controllers.terms.ap_f.kp,    lower: 0.0, upper: 3.0, start: 1.6775}      # G_F
  - {name: controllers.terms.ap_l.kp,    lower: 0.0, upper: 3.0, start: 1.5542}      # G_l
  - {name: controllers.terms.ap_v.kp,    lower: 0.0, upper: 3.0, start: 1.6489}      # G_v
  - {name: controllers.terms.ap_f.x0,    lower: 0.0, upper: 0.5, start: 0.17882}     # F̂0
  - {name: controllers.terms.ap_l.x0,    lower: 0.8, upper: 1.3, start: 0.97956}      # l̂0
  - {name: "controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay", lower: 0.005, upper: 0.040, start: 0.029911}  # Δt_AP
  - {name: controllers.terms.hat_pd.kp,  lower: 0.0, upper: 6.0, start: 4.1041}     # G_p1
  - {name: controllers.terms.hat_pd.kd,  lower: 0.0, upper: 1.0, start: 0.69342}      # G_d1
  - {name: "controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp", lower: 0.0, upper: 6.0, start: 1.2582}   # G_p2
  - {name: "controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd", lower: 0.0, upper: 1.0, start: 0.048562}   # G_d2
  # 4 reference angles (rad)
  - {name: controllers.terms.hat_pd.x0,    lower: -0.26180, upper: 0.08727, start: -0.077586867}  # θ̂_HAT lean [-5, 15] deg
  - {name: controllers.terms.thigh_pd1.x0, lower: 0.0,      upper: 0.78540, start: 0.74347535}   # θ̂_thigh1 [0, 45] deg
  - {name: controllers.terms.thigh_pd2.x0, lower: -0.17453, upper: 0.61087, start: 0.58730329}   # θ̂_thigh2 [-10, 35] deg
  - {name: state_machines.knee.transitions.theta_k.ref,  lower: -1.04720, upper: -0.17453, start: -0.47989573} # θ_k [10, 60] deg

objectives: [cot_metab, one_minus_mean_R]
hypervolume_ref: [1.0, 1.0]
speed_window: [1.2, 1.35]
falls: {base: 10, scale: 10, min_progress: 0.1}

population: 100
generations: 200
seed: 1
crossover: {probability: 0.9, eta: 15}
mutation: {eta: 20}
seeding: {fraction: 0.3, spread: 0.05}   # 0.1 in endo2012_ch3.yaml: more of a small population starts near the seeded walker
cot_band: [0.19, 0.28]
