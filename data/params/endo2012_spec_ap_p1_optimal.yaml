# hillwalk — participant 1's optimum of the Chapter 3 study (Endo 2012 §3.2) at the study file's full
# budget, on the spec's reading of the AP reference angle: the walker
# data/models/endo2012_walker_spec_ap.yaml (the model file of the commit below) with these 27
# parameters walks 20 s at
# 1.215 m/s, 15 strides, each with the expected events; toe-off at 58 % of the cycle; joint-angle R
# against Winter 1991 hip 0.966, knee 0.895, ankle 0.877 (mean 0.912); net metabolic COT 0.514,
# OUTSIDE the human band [0.19, 0.28] (no walker of the study reached it, so this is the best-R walker
# in the speed window, the study's fallback choice; the front's lowest COT is 0.341 at R 0.877).
#
# Produced by (commit 370565f, build/hillwalk of that tree):
#   nice -n 5 hillwalk optimize --study data/studies/endo2012_ch3.yaml --workers 2 --out DIR
# seed 1, population 100, 200 generations (the study file's defaults; 20 100 evaluations, 10 346
# falls), 6425 s wall on a machine shared with other jobs (3601 s of CPU); generation 195, evaluation
# 63 of the run (the study file of that commit, whose model was this reading).  The lines below are
# the run's DIR/optimal.yaml.
#   hillwalk simulate --model data/models/endo2012_walker_spec_ap.yaml --params data/params/endo2012_spec_ap_p1_optimal.yaml
set:
  secs.AD_$leg.stiffness: 1029.8730384431699
  secs.KE_$leg.stiffness: 188.03567756732093
  secs.KF_$leg.stiffness: 195.45941765803113
  secs.AKP_$leg.stiffness: 2934.6893969661824
  secs.KHA_$leg.stiffness: 9108.2405420733503
  secs.KHP_$leg.stiffness: 289737.70108335221
  muscles.list.AP_$leg.k_se: 257513.43157095014
  muscles.list.HF_$leg.k_se: 732381.48239127838
  muscles.list.HE_$leg.k_se: 1207538.6290873461
  ligaments.lig_$leg.stiffness: 488.48192147603856
  ligaments.lig_$leg.angle: -0.33506272744278692
  muscles.list.AP_$leg.Fmax: 4769.5390087861888
  muscles.list.AP_$leg.l_opt: 0.020010178289606568
  controllers.terms.ap_f.kp: 1.2542150325998001
  controllers.terms.ap_l.kp: 0.14072723713407465
  controllers.terms.ap_v.kp: 1.4664857077606572
  controllers.terms.ap_f.x0: 0.16318358700810712
  controllers.terms.ap_l.x0: 0.97619258693630784
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.030876243499392962
  controllers.terms.hat_pd.kp: 3.6955581606528982
  controllers.terms.hat_pd.kd: 0.5575504405627284
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.9233492067166793
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.057326360758554865
  controllers.terms.hat_pd.x0: 0.012158899190412187
  controllers.terms.thigh_pd1.x0: 0.73886322175169639
  controllers.terms.thigh_pd2.x0: 0.51991881114423688
  state_machines.knee.transitions.theta_k.ref: -0.34393893045495971
  run.duration: 20
