# hillwalk — participant 1's optimum of the thesis's Chapter 3 study (data/studies/endo2012_ch3.yaml,
# the study's full budget) on the walker data/models/endo2012_walker.yaml with the model file's own
# ankle swing PD (k_p 30 N·m/rad, k_d 1 N·m·s/rad, reference 0) and seeded at the model file's
# walker (data/params/endo2012_p1_walker.yaml), as the study was before it held the PD of
# data/params/endo2012_swing_pd.yaml and seeded at data/params/endo2012_p1_swing_pd_optimal.yaml:
# data/studies/endo2012_ch3_model_pd.yaml is that study now (it repeats the run below).
# Shipped as the optimum until then; the shipped one is data/params/endo2012_p1_optimal.yaml.
# This file's figures and docs/RESULTS.md's sections that name it are of this walker.
# With these 27 parameters
# it walks 20 s at 1.301 m/s, 16 strides; R hip / knee / ankle 0.986 / 0.944 / 0.800 (mean 0.910)
# against Winter 1991; net metabolic COT 0.280, inside the human band [0.19, 0.28] (the study's
# choice: the best mean R in the band); toe-off at 61.4 % of the cycle (right leg, events of the
# strides after 2 s; 59 % where the mean cycle's vertical force falls below 0.01 BW), the knee at
# 37–41° around it, loading
# response knee 32°, mid-stance knee least 1.0° (inside the 5° soft limit); the soft limits absorb
# 13.6 J per stride.  It still walks 20 s with every parameter × (1 ± k·1e-13), k = 1..8
# (1.302–1.305 m/s).
#
# Produced (commit 09c78c6 + the reference correction, build/hillwalk of that tree) by
#   hillwalk optimize --study data/studies/endo2012_ch3.yaml --workers 2 --out DIR
# seed 1, population 100, 200 generations, 20 100 evaluations (12 029 falls; 8 071 walkers, 7 463 in
# the speed window); 42 min 42 s wall on the shared 2-core machine, 3 155 s CPU.  (Run with the
# starts given as `--starts data/params/endo2012_p1_walker.yaml`, which is what the study file's
# `seeding: {starts:}` said then: same identity values, same run.)  This is DIR/optimal.yaml
# (generation 185, evaluation 46):
# hillwalk optimize: the optimum of study 'endo2012_ch3' (data/studies/endo2012_ch3.yaml), generation 185, evaluation 46.
# The best mean joint-angle R (0.9103) of the walkers in the speed window whose net metabolic COT (0.2798)
# lies in the human band [0.19, 0.28].
# Speed 1.3014 m/s.  Base params (none) and the free parameters; the run's duration.
# Simulate it: hillwalk simulate --model data/studies/../models/endo2012_walker.yaml --params <this file>
set:
  secs.AD_$leg.stiffness: 169.9974941574439
  secs.KE_$leg.stiffness: 232.75124142210132
  secs.KF_$leg.stiffness: 145.89460299398596
  secs.AKP_$leg.stiffness: 81.927305714446561
  secs.KHA_$leg.stiffness: 26074.999017946753
  secs.KHP_$leg.stiffness: 139889.42983265547
  muscles.list.AP_$leg.k_se: 629917.30668073869
  muscles.list.HF_$leg.k_se: 849034.80761868844
  muscles.list.HE_$leg.k_se: 1174907.6221778991
  ligaments.lig_$leg.stiffness: 657.57599581899979
  ligaments.lig_$leg.angle: -0.21042421851074977
  muscles.list.AP_$leg.Fmax: 3523.4557521744596
  muscles.list.AP_$leg.l_opt: 0.020288824528070664
  controllers.terms.ap_f.kp: 1.1368141720774079
  controllers.terms.ap_l.kp: 0.45030649093056019
  controllers.terms.ap_v.kp: 1.1473258463705078
  controllers.terms.ap_f.x0: 0.1410768731276176
  controllers.terms.ap_l.x0: 1.0069582449237338
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.031197649019549249
  controllers.terms.hat_pd.kp: 2.7896739838326763
  controllers.terms.hat_pd.kd: 0.54089537108226005
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.89004334016116626
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.10358113170476807
  controllers.terms.hat_pd.x0: -0.031109166335249933
  controllers.terms.thigh_pd1.x0: 0.72968537903981878
  controllers.terms.thigh_pd2.x0: 0.54782526316750046
  state_machines.knee.transitions.theta_k.ref: -0.33184100640111946
  run.duration: 20
