# hillwalk — the participant-1 optimum of the Chapter 3 study on the walker with GH2010's AP
# reference angle (data/models/endo2012_walker_apref.yaml; docs/RESULTS.md, "The AP reference
# angle, and the stance knee").  With these 27 parameters it walks 20 s at 1.231 m/s, 15 strides;
# R hip / knee / ankle 0.991 / 0.947 / 0.806 (mean 0.915), net metabolic COT 0.328 (outside the
# band [0.19, 0.28]: the best-R walker in the window, the study's fallback choice); toe-off at 62 %
# of the cycle; the soft limits absorb 17.5 J per stride.  The mid-stance knee's least flexion is
# 1.1°, still inside the 5° soft limit.
#
# Produced (commit a9af4cb) by the Chapter 3 study file (data/studies/endo2012_ch3.yaml) with
# `model: ../models/endo2012_walker_apref.yaml` and its own seeding (fraction 0.1, spread 0.05),
# started from the variant's walker, at half the study's generations:
#   nice -n 5 hillwalk optimize --study F --starts data/params/endo2012_apref_p1_walker.yaml
#     --generations 100 --workers 2 --out DIR
# seed 1, population 100, 100 generations, 10 100 evaluations (5 668 falls); 14 min 10 s wall,
# 1 681 s CPU.  This is DIR/optimal.yaml (generation 68, evaluation 42):
# hillwalk optimize: the optimum of study 'apref_ch3' (data/studies/apref_ch3.yaml), generation 68, evaluation 42.
# No walker in the speed window had its net metabolic COT in the band [0.19, 0.28]: this is the best
# mean joint-angle R (0.9149) of all of them, COT 0.3283.
# Speed 1.2314 m/s.  Base params (none) and the free parameters; the run's duration.
# Simulate it: hillwalk simulate --model data/studies/../models/endo2012_walker_apref.yaml --params <this file>
set:
  secs.AD_$leg.stiffness: 164.35016777337108
  secs.KE_$leg.stiffness: 199.5489016657246
  secs.KF_$leg.stiffness: 164.97418677555723
  secs.AKP_$leg.stiffness: 81.90000000000002
  secs.KHA_$leg.stiffness: 26204.393816238909
  secs.KHP_$leg.stiffness: 213036.11121124361
  muscles.list.AP_$leg.k_se: 479670.84942655871
  muscles.list.HF_$leg.k_se: 851549.8817113447
  muscles.list.HE_$leg.k_se: 1175639.0776577687
  ligaments.lig_$leg.stiffness: 426.78387713869643
  ligaments.lig_$leg.angle: -0.24106519406877996
  muscles.list.AP_$leg.Fmax: 4484.230277992192
  muscles.list.AP_$leg.l_opt: 0.023760905318083281
  controllers.terms.ap_f.kp: 1.2241842569437751
  controllers.terms.ap_l.kp: 0.61583696696475254
  controllers.terms.ap_v.kp: 1.3040078819282206
  controllers.terms.ap_f.x0: 0.12842953461454706
  controllers.terms.ap_l.x0: 0.94434473413541853
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.031325018325832031
  controllers.terms.hat_pd.kp: 2.8064103652407768
  controllers.terms.hat_pd.kd: 0.54070247310280173
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.92306954725185508
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.094978199922343562
  controllers.terms.hat_pd.x0: -0.031186222618327014
  controllers.terms.thigh_pd1.x0: 0.73123926226785552
  controllers.terms.thigh_pd2.x0: 0.54782596102111769
  state_machines.knee.transitions.theta_k.ref: -0.30352045446471398
  run.duration: 20
