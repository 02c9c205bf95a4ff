# hillwalk — the participant-1 start walker (endo2012_p1_walker.yaml) with one value changed: the
# ankle dorsiflexor clutch AD at 191.9 N·m/rad (2.34 N·m/rad/kg) instead of 886.8 (10.83), the AD
# of the first walker below 500 N·m/rad that the Chapter 3 study's seed-1 search found (generation
# 7, evaluation 21, of the study at data/studies/endo2012_ch3.yaml's full budget).  A mutation of
# eta 20 carries AD from the stiff start this far only rarely, and the searches that never left it
# (seeds 2 and 3) ended with no walker in the COT band (docs/RESULTS.md, "Other seeds").  With
# these 27 parameters the walker walks 20 s at 1.323 m/s; R hip / knee / ankle 0.995 / 0.914 /
# 0.647 (mean 0.852), net metabolic COT 0.346 (the stiff start: 0.387); the soft limits absorb
# 16.5 J per stride:
#   hillwalk simulate --model data/models/endo2012_walker.yaml --params THIS --ch3 --out DIR
# The Chapter 3 study from this start (`optimize --starts THIS`), seeds 1-3 at the full budget:
# docs/RESULTS.md, "From a soft-AD start".
set:
  secs.AD_$leg.stiffness: 191.91591441922563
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
