# hillwalk — participant 1's optimum of the thesis's Chapter 3 study (data/studies/endo2012_ch3.yaml,
# the study's full budget) on the walker data/models/endo2012_walker.yaml with the study's ankle
# swing PD (its base params, data/params/endo2012_swing_pd.yaml: the first three lines below).
# With these values it walks 20 s at 1.246 m/s, 16 strides; R hip / knee / ankle 0.988 / 0.949 /
# 0.851 (mean 0.930; the thesis 0.96 / 0.95 / 0.85) against Winter 1991; net metabolic COT 0.2797,
# inside the human band [0.19, 0.28] (the study's choice: the best mean R in the band of the
# walkers whose perturbed copies walk); toe-off at 61.5 % of the cycle (right leg, events of the
# strides after 2 s), loading-response knee 30.5° at 12 %, mid-stance knee least 1.0° at 45 %
# (inside the 5° soft limit), late-stance ankle 23.3° at 50 % (into its 20° limit); the soft
# limits absorb 13.3 J per stride.  It is a fragile walker (docs/RESULTS.md, "The participant-1
# study and its optimum"): 29 of 32 copies with its 27 values × (1 ± 1e-13) walk the 20 s, and 35
# of 41 starts of the HAT-angle ensemble at the default tolerances (at 10× tighter tolerances
# all 32 and all 41);
# data/params/endo2012_p1_model_pd_optimal.yaml, the optimum with the model file's own PD, is the
# robust one (32 of 32, 40 of 41) at R 0.986 / 0.944 / 0.800.
#
# Produced (the generations by build/hillwalk of commit a5e5684, the choice by that of b3fac06, on
# the data of this file's commit) by
#   hillwalk optimize --study data/studies/endo2012_ch3.yaml --workers 2 --out DIR
# seed 1, population 100, 200 generations, 20 100 evaluations (14 862 falls; 5 238 walkers, 4 770
# in the speed window); 37 min 43 s wall on the 2-core machine shared with other jobs.  The run
# was made from a copy of the study whose starts file held the 27 values of
# data/params/endo2012_p1_swing_pd_optimal.yaml alone, and chose with the default 100 candidates
# (none robust); `--resume` with the study file's `candidates: 2000` then chose this walker, the
# 204th candidate.  The committed study file repeats the run's first 200 evaluations bit for bit.
# This is DIR/optimal.yaml (generation 58, evaluation 70):
# hillwalk optimize: the optimum of study 'endo2012_ch3' (data/studies/endo2012_ch3.yaml), generation 58, evaluation 70.
# The best mean joint-angle R (0.9296) of the walkers in the speed window whose net metabolic COT (0.2797)
# lies in the human band [0.19, 0.28].
# Robust: the first of the candidates in that order whose 8 perturbed copies at each scale
# (every free parameter x (1 +- S), S = 1e-13, 1e-09, 1e-06; study/robust.h) walk the duration in the
# speed window; 203 before it rejected (203: a copy fell or stopped walking, 0: a copy left
# the window; 170 of them repeat an earlier candidate's parameters), robust.csv.
# Speed 1.2458 m/s.  Base params (data/studies/../params/endo2012_swing_pd.yaml) and the free parameters; the run's duration.
# Simulate it: hillwalk simulate --model data/studies/../models/endo2012_walker.yaml --params <this file>
set:
  controllers.terms.ankle_pd.kp: -23.192305958623528
  controllers.terms.ankle_pd.kd: -2.103473087413219
  controllers.terms.ankle_pd.x0: -0.0014380666735511194
  secs.AD_$leg.stiffness: 149.20930112958416
  secs.KE_$leg.stiffness: 232.05650052762627
  secs.KF_$leg.stiffness: 147.77600975474883
  secs.AKP_$leg.stiffness: 96.014931387074739
  secs.KHA_$leg.stiffness: 28494.041720744161
  secs.KHP_$leg.stiffness: 141836.32625824152
  muscles.list.AP_$leg.k_se: 593410.97824769292
  muscles.list.HF_$leg.k_se: 677194.95862149412
  muscles.list.HE_$leg.k_se: 1184746.4752023199
  ligaments.lig_$leg.stiffness: 689.73505392540358
  ligaments.lig_$leg.angle: -0.21232050634876265
  muscles.list.AP_$leg.Fmax: 3643.6018345840585
  muscles.list.AP_$leg.l_opt: 0.020054706513344366
  controllers.terms.ap_f.kp: 1.0881455558353772
  controllers.terms.ap_l.kp: 0.41835309744597649
  controllers.terms.ap_v.kp: 1.1019594984564864
  controllers.terms.ap_f.x0: 0.14029139722142245
  controllers.terms.ap_l.x0: 1.0120628306778379
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.029242670361905195
  controllers.terms.hat_pd.kp: 2.7747233087039396
  controllers.terms.hat_pd.kd: 0.44003793568312866
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.8900504610163531
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.10524348171686346
  controllers.terms.hat_pd.x0: -0.031093560804929893
  controllers.terms.thigh_pd1.x0: 0.7296854560998699
  controllers.terms.thigh_pd2.x0: 0.54461651812736733
  state_machines.knee.transitions.theta_k.ref: -0.31704512519549122
  run.duration: 20
