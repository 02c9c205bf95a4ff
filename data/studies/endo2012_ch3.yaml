# hillwalk — the thesis's Chapter 3 study (Endo 2012 §3.2): NSGA-II over the 27 parameters of the
# forward walker (data/models/endo2012_walker.yaml, participant 1) for net metabolic economy
# (Eq. 3.13) and human-like joint angles (Eq. 3.14) at 1.2–1.35 m/s.
#
#   hillwalk optimize --study data/studies/endo2012_ch3.yaml --out out/endo2012_ch3
#
# The thesis names the 27 (@88675: "10 spring constants, the hip ligament engagement angle, 12
# Hill-type muscle control parameters, and four reference angles") but prints neither the list nor
# any bound; the list and the bounds are our reading (ARCHITECTURE.md, "The Chapter 3 study").  Stiffness
# bounds "/kg" are per kg of body mass (per_kg: true multiplies bounds and start by 81.9 kg).
# Angles in the params are rad (world/generalised angles, see the model file): the HAT reference
# lean θ̂ (forward +) is x0 = −θ̂ of hat_pd; the knee threshold θ_k (flexion) is ref = −θ_k.
# Every start is the model file's value, inside its bounds.  Stiffness lower bounds sit just above 0
# (0.01 N·m/rad/kg, 1 N/m/kg: practically no spring) because the clutch and ligament laws need k > 0.
name: endo2012_ch3
description: "Endo 2012 Chapter 3: the 27-parameter forward walker, participant 1"

model: ../models/endo2012_walker.yaml
# The ankle swing PD, a model value the thesis does not give and not one of the 27: the values of
# the study that frees it too (endo2012_ch3_pd.yaml), held fixed here (that file's header).
params: ../params/endo2012_swing_pd.yaml
reference: ../reference/winter1991_normal.csv   # the participants' own curves are not public

parameters:
  # 10 spring constants
  - {name: "secs.AD_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 10.8282132676728, per_kg: true}   # N·m/rad
  - {name: "secs.KE_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 2.9504333800789873, per_kg: true}
  - {name: "secs.KF_$leg.stiffness",  lower: 0.01, upper: 15.0,   start: 2.1371840449610247, per_kg: true}
  - {name: "secs.AKP_$leg.stiffness", lower: 1.0,  upper: 4000.0, start: 1.0, per_kg: true}   # N/m
  - {name: "secs.KHA_$leg.stiffness", lower: 1.0,  upper: 4000.0, start: 281.3731850041566, per_kg: true}
  - {name: "secs.KHP_$leg.stiffness", lower: 1.0,  upper: 4000.0, start: 3261.6940313620307, per_kg: true}
  - {name: "muscles.list.AP_$leg.k_se", lower: 20.0, upper: 15000.0, start: 5863.864074139705, per_kg: true}
  - {name: "muscles.list.HF_$leg.k_se", lower: 20.0, upper: 15000.0, start: 9648.144460522315, per_kg: true}
  - {name: "muscles.list.HE_$leg.k_se", lower: 20.0, upper: 15000.0, start: 14625.78559545802, per_kg: true}
  - {name: "ligaments.lig_$leg.stiffness", lower: 0.01, upper: 10.0, start: 5.0564906573765365, per_kg: true}
  # the hip ligament engagement angle (rad; [-25, 10] deg)
  - {name: "ligaments.lig_$leg.angle", lower: -0.43633, upper: 0.17453, start: -0.25971829303936}
  # 12 Hill-type muscle control parameters
  - {name: "muscles.list.AP_$leg.Fmax",  lower: 1000.0, upper: 8000.0, start: 5185.27517722999}
  - {name: "muscles.list.AP_$leg.l_opt", lower: 0.02, upper: 0.08, start: 0.024832024371548585}
  - {name: controllers.terms.ap_f.kp,    lower: 0.0, upper: 3.0, start: 0.9824828591153987}      # G_F
  - {name: controllers.terms.ap_l.kp,    lower: 0.0, upper: 3.0, start: 0.6438326194418154}      # G_l
  - {name: controllers.terms.ap_v.kp,    lower: 0.0, upper: 3.0, start: 1.7205806830035173}      # G_v
  - {name: controllers.terms.ap_f.x0,    lower: 0.0, upper: 0.5, start: 0.1164138355038426}     # F̂0
  - {name: controllers.terms.ap_l.x0,    lower: 0.8, upper: 1.3, start: 0.9443925235357142}      # l̂0
  - {name: "controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay", lower: 0.005, upper: 0.040, start: 0.03314966910050143}  # Δt_AP
  - {name: controllers.terms.hat_pd.kp,  lower: 0.0, upper: 6.0, start: 3.028661375024307}     # G_p1
  - {name: controllers.terms.hat_pd.kd,  lower: 0.0, upper: 1.0, start: 0.5409780250193787}      # G_d1
  - {name: "controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp", lower: 0.0, upper: 6.0, start: 0.9230428717087484}   # G_p2
  - {name: "controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd", lower: 0.0, upper: 1.0, start: 0.08691492320353002}   # G_d2
  # 4 reference angles (rad)
  - {name: controllers.terms.hat_pd.x0,    lower: -0.26180, upper: 0.08727, start: -0.03344825515678196}  # θ̂_HAT lean [-5, 15] deg
  - {name: controllers.terms.thigh_pd1.x0, lower: 0.0,      upper: 0.78540, start: 0.7300534231354809}   # θ̂_thigh1 [0, 45] deg
  - {name: controllers.terms.thigh_pd2.x0, lower: -0.17453, upper: 0.61087, start: 0.5478258425056791}   # θ̂_thigh2 [-10, 35] deg
  - {name: state_machines.knee.transitions.theta_k.ref,  lower: -1.04720, upper: -0.17453, start: -0.3454932503895616} # θ_k [10, 60] deg

objectives: [cot_metab, one_minus_mean_R]
hypervolume_ref: [1.0, 1.0]
speed_window: [1.2, 1.35]
falls: {base: 10, scale: 10, min_progress: 0.1}

population: 100
generations: 200
seed: 1
crossover: {probability: 0.9, eta: 15}
mutation: {eta: 20}
# The seeds' centre is the optimum of the study with the swing PD free as well
# (data/params/endo2012_p1_swing_pd_optimal.yaml: its 27 values seed, its PD values are the base
# params'), read from that file: its values to the bit.  The `start:` values above are the model
# file's own walker (data/params/endo2012_p1_walker.yaml), per kg, what the study would seed from
# without `starts:` (they give that walker to the bit but for the AP series stiffness, 1 ulp off:
# no per-kg double gives it, and that walker is fragile, so from them the first evaluation falls).  For another participant the file's values are scaled as the model scales
# (dynamically similar) and a seed outside that participant's bounds is put on the bound.
seeding: {fraction: 0.1, spread: 0.05, starts: ../params/endo2012_p1_swing_pd_optimal.yaml}
cot_band: [0.19, 0.28]
robust:   # the optimum must walk 20 s in the window in all 8 copies x (1 +- S) at each S (study_load.c)
  trials: 8
  scale: [1.0e-13, 1.0e-9, 1.0e-6]
  candidates: 2000   # the band's best-R walkers are fragile: the pick is the 204th candidate
