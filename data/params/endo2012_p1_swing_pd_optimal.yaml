# hillwalk — a participant-1 walker of the Chapter 3 model (data/models/endo2012_walker.yaml) with
# its ankle swing PD re-tuned: the optimum of data/studies/endo2012_ch3_pd.yaml (the Chapter 3 study
# with the PD's k_p, k_d and reference free, 30 parameters) at that study's full budget.  Its three
# PD values are the Chapter 3 study's base params (data/params/endo2012_swing_pd.yaml), and its 27
# others the seeds' centre of that study (data/studies/endo2012_ch3.yaml), whose optimum is the
# shipped one (data/params/endo2012_p1_optimal.yaml).  With these 30 values it walks 20 s at
# 1.244 m/s, 16 strides; R hip / knee / ankle 0.989 / 0.949 / 0.847 (mean 0.928; the thesis
# 0.96 / 0.95 / 0.85) against Winter 1991; net metabolic COT 0.2788, inside the human band
# [0.19, 0.28]; swing PD k_p 23.19 N·m/rad, k_d 2.103 N·m·s/rad, reference −0.0014 rad (the model
# file's 30, 1, 0).  Right leg's mean cycle: loading-response knee 30.6° at 12 %, mid-stance least
# 1.0° at 45 % (inside the 5° soft limit), ankle 23.2° at 50 % (into its 20° limit; Winter 9.6° at
# 44 %), −11.5° / −6.7° at 70 / 76 % (Winter −15.3° / −6.0°); the soft limits absorb 13.0 J per
# stride.  Robust: `hillwalk robust --model data/models/endo2012_walker.yaml --params THIS --trials 8
# --scale 1e-13,1e-9,1e-6 --window 1.2:1.35` walks all 24 copies in the window (COT 0.2787–0.2791),
# and at tolerances × 0.1 (COT 0.2788).
#
# Produced (commit 21cbf4d, build/hillwalk of that tree) by
#   hillwalk optimize --study data/studies/endo2012_ch3_pd.yaml --workers 2 --out DIR
# seed 1, population 100, 200 generations, 20 100 evaluations (14 814 falls; 5 286 walkers, 5 258
# in the speed window), run as 100 generations (--generations 100) and then `--extend` to the
# file's 200 (which gives the files of a fresh run of that budget; it was stopped once and
# resumed with --resume, so it has no single wall time).  This is
# DIR/optimal.yaml (generation 178, evaluation 84; the study's robust choice after 53 candidates
# fell in a perturbed copy):
# hillwalk optimize: the optimum of study 'endo2012_ch3_pd' (data/studies/endo2012_ch3_pd.yaml), generation 178, evaluation 84.
# The best mean joint-angle R (0.9284) of the walkers in the speed window whose net metabolic COT (0.2788)
# lies in the human band [0.19, 0.28].
# Robust: the first of the candidates in that order whose 8 perturbed copies at each scale
# (every free parameter x (1 +- S), S = 1e-13, 1e-09, 1e-06; study/robust.h) walk the duration in the
# speed window; 53 before it rejected (53: a copy fell or stopped walking, 0: a copy left
# the window; 34 of them repeat an earlier candidate's parameters), robust.csv.
# Speed 1.2440 m/s.  Base params (none) and the free parameters; the run's duration.
# Simulate it: hillwalk simulate --model data/studies/../models/endo2012_walker.yaml --params <this file>
set:
  secs.AD_$leg.stiffness: 149.20930112958416
  secs.KE_$leg.stiffness: 232.05650052762627
  secs.KF_$leg.stiffness: 147.77600975474883
  secs.AKP_$leg.stiffness: 152.78701597395778
  secs.KHA_$leg.stiffness: 28494.041720744161
  secs.KHP_$leg.stiffness: 137919.58591373439
  muscles.list.AP_$leg.k_se: 593262.97931778838
  muscles.list.HF_$leg.k_se: 677194.95862149412
  muscles.list.HE_$leg.k_se: 1184746.4752023199
  ligaments.lig_$leg.stiffness: 672.53843793868168
  ligaments.lig_$leg.angle: -0.21232050634876265
  muscles.list.AP_$leg.Fmax: 3643.603832897224
  muscles.list.AP_$leg.l_opt: 0.020054706513344366
  controllers.terms.ap_f.kp: 1.0881454929422609
  controllers.terms.ap_l.kp: 0.41835309744597649
  controllers.terms.ap_v.kp: 1.1019902383100331
  controllers.terms.ap_f.x0: 0.14027607686737684
  controllers.terms.ap_l.x0: 1.0120628306778379
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.029242670361905195
  controllers.terms.hat_pd.kp: 2.7747233087039396
  controllers.terms.hat_pd.kd: 0.44004460315136434
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.8900504610163531
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.10524348171686346
  controllers.terms.hat_pd.x0: -0.031093560804929893
  controllers.terms.thigh_pd1.x0: 0.7296854560998699
  controllers.terms.thigh_pd2.x0: 0.54461651812736733
  state_machines.knee.transitions.theta_k.ref: -0.31704512519549122
  controllers.terms.ankle_pd.kp: -23.192305958623528
  controllers.terms.ankle_pd.kd: -2.103473087413219
  controllers.terms.ankle_pd.x0: -0.0014380666735511194
  run.duration: 20
