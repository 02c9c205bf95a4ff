# hillwalk — the amputee forward walker's prosthesis and artificial gastrocnemius (AG) study: NSGA-II
# over the right leg's prosthesis controller (prosthesis/prosthesis.h) and the AG spring of
# data/models/endo2012_amputee_walker.yaml, with the AG on, for net metabolic economy (Eq. 3.13)
# and human-like joint angles (Eq. 3.14) at 1.2–1.35 m/s.  This study is NOT in the thesis (spec
# §6.6: the forward amputee walker is the project's extension); the intact leg, the hips and the
# right knee's other clutches keep the Chapter 3 walker's values.
#
#   nice hillwalk optimize --study data/studies/endo2012_amputee.yaml --out out/endo2012_amputee \
#        --workers 2
#
# The AG spring is one parameter on both of its copies: the clutch the walker simulates
# (secs.AG_r.stiffness) and the controller's expected AG torque (prosthesis.params.k_ag).  The
# reflex gains, thresholds and the swing PD have the Chapter 3 study's bounds; the dorsiflexor
# spring emulation k_ad the AD clutch's (15 N·m/rad/kg × 81.9 kg); flex_arm (the stance knee
# flexion velocity that arms the maximum-flexion detector) 0..3 rad/s; flex_hyst (how far the knee
# must extend below its stance maximum before the detector engages the AG) 2..10°: the lower bound
# is above this walker's foot-flat dip of the knee (at most 1.85°, in the first stance), which the
# detector must pass to engage the AG after the maximum stance knee flexion as Appendix C's
# controller does; below it the AG engages in the loading response and is released within 15 ms,
# and with 0..10° every walker the study finds takes that way (flex_hyst ≤ 1.04°) and stores
# nothing in its AG.  Within the bounds the study weighs a later engagement against the stretch
# it costs.
# flex_t_min stays 0: a time gate past the wobble depends on the cadence the study changes.
# Every start is the model file's value (k_ag 120 N·m/rad, the thesis's @145362; the gains the
# Chapter 3 walker's).  data/studies/endo2012_amputee_spec_ap.yaml is this study on the spec's
# reading of the AP reference (data/models/endo2012_amputee_walker_spec_ap.yaml).
name: endo2012_amputee
description: "Endo 2012 Appendix C, forward extension: prosthesis reflex, swing PD and AG spring, AG on"

model: ../models/endo2012_amputee_walker.yaml
reference: ../reference/winter1991_normal.csv

parameters:
  - {name: "secs.AG_r.stiffness+prosthesis.params.k_ag", lower: 5.0, upper: 250.0, start: 120.0}  # N·m/rad
  - {name: prosthesis.params.g_f,  lower: 0.0, upper: 3.0, start: 0.98248285911539868}        # G_F
  - {name: prosthesis.params.g_l,  lower: 0.0, upper: 3.0, start: 0.64383261944181536}        # G_l
  - {name: prosthesis.params.g_v,  lower: 0.0, upper: 3.0, start: 1.7205806830035173}        # G_v
  - {name: prosthesis.params.f0,   lower: 0.0, upper: 0.5, start: 0.1164138355038426}       # F̂0
  - {name: prosthesis.params.l0,   lower: 0.8, upper: 1.3, start: 0.94439252353571423}       # l̂0
  - {name: prosthesis.params.k_ad, lower: 0.0, upper: 1228.5, start: 886.83066662240253}     # N·m/rad
  - {name: prosthesis.params.kp,   lower: 0.0, upper: 100.0, start: 30.0}        # swing PD, N·m/rad
  - {name: prosthesis.params.kd,   lower: 0.0, upper: 5.0, start: 1.0}           # N·m·s/rad
  - {name: prosthesis.params.flex_arm, lower: 0.0, upper: 3.0, start: 0.0}       # rad/s
  - {name: prosthesis.params.flex_hyst, lower: 0.03490658503988659, upper: 0.17453292519943295, start: 0.052359877559829883}  # rad (2..10°)

objectives: [cot_metab, one_minus_mean_R]
hypervolume_ref: [1.0, 1.0]
speed_window: [1.2, 1.35]
falls: {base: 10, scale: 10, min_progress: 0.1}

population: 16
generations: 30
seed: 1
crossover: {probability: 0.9, eta: 15}
mutation: {eta: 20}
seeding: {fraction: 0.25, spread: 0.2}
cot_band: [0.19, 0.28]
robust:   # the optimum must walk 20 s in the window in all 8 copies x (1 +- S) at each S (study_load.c)
  trials: 8
  scale: [1.0e-13, 1.0e-9, 1.0e-6]
