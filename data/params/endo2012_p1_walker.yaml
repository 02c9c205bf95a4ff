# hillwalk — the participant-1 walker that data/models/endo2012_walker.yaml starts at (its 27 values
# are the model file's, and the Chapter 3 study seeds from this file: `seeding: {starts:}`).  With
# these 27 parameters it walks 20 s at 1.224 m/s, 16 strides; R hip / knee / ankle 0.995 / 0.881 /
# 0.720 (mean 0.865), net metabolic COT 0.387; toe-off at 62 % of the cycle, knee 30° at toe-off;
# the soft limits absorb 22.1 J per stride (knee 7.6 / 8.7 J); the mid-stance knee is 6° inside its
# soft limit (least flexion −1.0°).  It is a fragile walker: with every parameter × (1 ± k·1e-13),
# k = 1..8, it falls within the 20 s in 3 of the 8 trials (at 12.4–15.4 s).
#
# Produced (commit 630f522, build/hillwalk of that tree) by a continuation in the AP reference
# angle from the spec reading (docs/RESULTS.md, "The AP reference angle, and the stance knee"): the
# Chapter 3 study file (data/studies/endo2012_ch3.yaml) with `model:` the spec-reading walker
# (data/models/endo2012_walker_spec_ap.yaml) with
# achilles.achilles_$leg.ref_angle_deg = 0, every start at endo2012_spec_ap_p1_optimal.yaml, `--pop 40
# --generations 12`; then at +2, +3, +4, +5, +6, +7, +8, +9, +10 degrees, each with every start at
# the previous study's best-mean-R walker in the speed window and `seeding: {fraction: 0.5, spread:
# 0.02}`, `--pop 40 --generations 10`; last, on the walker with the +10° reference (this project's endo2012_walker.yaml) from the +10 study's
# best-R walker, the same seeding, `--pop 40 --generations 15`:
#   nice -n 10 hillwalk optimize --study F --pop 40 --generations G --seed 1 --workers 1 --out DIR
# seed 1 throughout; 520 + 9 × 440 + 640 = 5120 evaluations.  This is the last study's optimum
# (generation 12, evaluation 19); the lines below are its DIR/optimal.yaml.
#   hillwalk simulate --model data/models/endo2012_walker.yaml --params data/params/endo2012_p1_walker.yaml
set:
  secs.AD_$leg.stiffness: 886.83066662240253
  secs.KE_$leg.stiffness: 241.64049382846912
  secs.KF_$leg.stiffness: 175.03537328230797
  secs.AKP_$leg.stiffness: 81.90000000000002
  secs.KHA_$leg.stiffness: 23044.463851840432
  secs.KHP_$leg.stiffness: 267132.74116855039
  muscles.list.AP_$leg.k_se: 480250.46767204191
  muscles.list.HF_$leg.k_se: 790183.03131677781
  muscles.list.HE_$leg.k_se: 1197851.8402680121
  ligaments.lig_$leg.stiffness: 414.12658483913845
  ligaments.lig_$leg.angle: -0.25971829303936
  muscles.list.AP_$leg.Fmax: 5185.2751772299898
  muscles.list.AP_$leg.l_opt: 0.024832024371548585
  controllers.terms.ap_f.kp: 0.98248285911539868
  controllers.terms.ap_l.kp: 0.64383261944181536
  controllers.terms.ap_v.kp: 1.7205806830035173
  controllers.terms.ap_f.x0: 0.1164138355038426
  controllers.terms.ap_l.x0: 0.94439252353571423
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.033149669100501433
  controllers.terms.hat_pd.kp: 3.0286613750243072
  controllers.terms.hat_pd.kd: 0.54097802501937875
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.92304287170874844
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.086914923203530017
  controllers.terms.hat_pd.x0: -0.033448255156781959
  controllers.terms.thigh_pd1.x0: 0.73005342313548094
  controllers.terms.thigh_pd2.x0: 0.54782584250567912
  state_machines.knee.transitions.theta_k.ref: -0.34549325038956158
  run.duration: 20
