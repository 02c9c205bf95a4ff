# hillwalk — the control of data/studies/endo2012_amputee.yaml: the same study of the amputee forward
# walker's prosthesis with its artificial gastrocnemius OFF (base params
# data/params/endo2012_amputee_ag_off.yaml), so the AG on / off contrast compares two walkers each
# tuned for its own condition, not one tuned with the AG and run without it.  The free parameters,
# bounds, starts, objectives, budget and seed are the AG-on study's, less the AG spring and the
# detector's flex_arm and flex_hyst (no clutch engages, so none acts).  NOT in the thesis (spec §6.6).
# data/studies/endo2012_amputee_spec_ap_ag_off.yaml is this study on the spec's reading of the AP
# reference (data/models/endo2012_amputee_walker_spec_ap.yaml).
#
#   nice hillwalk optimize --study data/studies/endo2012_amputee_ag_off.yaml \
#        --out out/endo2012_amputee_ag_off --workers 2
name: endo2012_amputee_ag_off
description: "Endo 2012 Appendix C, forward extension: prosthesis reflex and swing PD, AG off"

model: ../models/endo2012_amputee_walker.yaml
params: ../params/endo2012_amputee_ag_off.yaml
reference: ../reference/winter1991_normal.csv

parameters:
  - {name: prosthesis.params.g_f,  lower: 0.0, upper: 3.0, start: 0.98248285911539868}        # G_F
  - {name: prosthesis.params.g_l,  lower: 0.0, upper: 3.0, start: 0.64383261944181536}        # G_l
  - {name: prosthesis.params.g_v,  lower: 0.0, upper: 3.0, start: 1.7205806830035173}        # G_v
  - {name: prosthesis.params.f0,   lower: 0.0, upper: 0.5, start: 0.1164138355038426}       # F̂0
  - {name: prosthesis.params.l0,   lower: 0.8, upper: 1.3, start: 0.94439252353571423}       # l̂0
  - {name: prosthesis.params.k_ad, lower: 0.0, upper: 1228.5, start: 886.83066662240253}     # N·m/rad
  - {name: prosthesis.params.kp,   lower: 0.0, upper: 100.0, start: 30.0}        # swing PD, N·m/rad
  - {name: prosthesis.params.kd,   lower: 0.0, upper: 5.0, start: 1.0}           # N·m·s/rad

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
