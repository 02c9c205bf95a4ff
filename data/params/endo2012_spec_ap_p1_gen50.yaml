# hillwalk — participant 1's 50-generation optimum of the Chapter 3 study (Endo 2012 §3.2), kept
# because docs/RESULTS.md's analyses of the optimum's cost and knee were measured on it (the shipped
# optimum of this reading is endo2012_spec_ap_p1_optimal.yaml, from the study's full 200
# generations): the walker with the spec's reading of the AP reference angle,
# data/models/endo2012_walker_spec_ap.yaml (the model file of the commit below), with these 27 parameters walks 20 s at 1.244 m/s, 16 strides, each
# with the expected events; joint-angle R against Winter 1991 hip 0.969, knee 0.871, ankle 0.827
# (mean 0.889); net metabolic COT 0.641, OUTSIDE the human band [0.19, 0.28] (no walker of the study
# reached it, so this is the best-R walker in the speed window, the study's fallback choice).
#
# Produced by (commit 87f4c97, build/hillwalk of that tree):
#   nice hillwalk optimize --study data/studies/endo2012_ch3.yaml --generations 50 --workers 2 \
#        --out DIR
# seed 1 (the study file's), population 100, 50 generations (5100 evaluations; the study file's
# default is 200 generations, which at the measured 3.45 evaluations/s on this shared machine would
# take about 100 min), 1477 s wall; generation 43, evaluation 39 of the run.  The lines below are
# the run's DIR/optimal.yaml.
#   hillwalk simulate --model data/models/endo2012_walker_spec_ap.yaml --params data/params/endo2012_spec_ap_p1_gen50.yaml
set:
  secs.AD_$leg.stiffness: 971.35091780767823
  secs.KE_$leg.stiffness: 188.30615391247872
  secs.KF_$leg.stiffness: 312.21544463090947
  secs.AKP_$leg.stiffness: 144.16423661986983
  secs.KHA_$leg.stiffness: 9090.7818215133502
  secs.KHP_$leg.stiffness: 281494.0641841531
  muscles.list.AP_$leg.k_se: 278175.37573587714
  muscles.list.HF_$leg.k_se: 598226.18392859353
  muscles.list.HE_$leg.k_se: 992514.12646438379
  ligaments.lig_$leg.stiffness: 467.87459485809791
  ligaments.lig_$leg.angle: -0.3925859258202205
  muscles.list.AP_$leg.Fmax: 5548.4416373489566
  muscles.list.AP_$leg.l_opt: 0.02005934656638474
  controllers.terms.ap_f.kp: 1.6913237588160177
  controllers.terms.ap_l.kp: 0.21591083002781467
  controllers.terms.ap_v.kp: 1.7898718078862113
  controllers.terms.ap_f.x0: 0.19572564690693589
  controllers.terms.ap_l.x0: 1.0042349502912014
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.032576442077658641
  controllers.terms.hat_pd.kp: 4.1490876762877384
  controllers.terms.hat_pd.kd: 0.69301028355541339
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.9990204390295977
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.048563063199159748
  controllers.terms.hat_pd.x0: -0.029730356157697063
  controllers.terms.thigh_pd1.x0: 0.76871368569078691
  controllers.terms.thigh_pd2.x0: 0.58919231300587127
  state_machines.knee.transitions.theta_k.ref: -0.47000263125517416
  run.duration: 20
