# hillwalk — a participant-1 walker of the Chapter 3 model (data/models/endo2012_walker.yaml) with
# its ankle swing PD re-tuned: the optimum of data/studies/endo2012_ch3_pd.yaml (the Chapter 3 study
# with the PD's k_p, k_d and reference free, 30 parameters), not the shipped optimum, which is the
# 27-parameter study's (data/params/endo2012_p1_optimal.yaml).  With these 30 values it walks 20 s
# at 1.246 m/s, 16 strides; R hip / knee / ankle 0.989 / 0.949 / 0.844 (mean 0.927; the shipped
# optimum 0.986 / 0.944 / 0.800, the thesis 0.96 / 0.95 / 0.85) against Winter 1991; net metabolic
# COT 0.2799, inside the human band [0.19, 0.28]; swing PD k_p 24.49 N·m/rad, k_d 2.003 N·m·s/rad,
# reference −0.0014 rad (the model's 30, 1, 0).  Right leg's mean cycle: loading-response knee 30.5°
# at 11 %, mid-stance least 1.0° at 44 % (inside the 5° soft limit), ankle 23.2° at 50 % (into its
# 20° limit; Winter 9.6° at 44 %), −10.5° / −6.0° at 70 / 76 % (Winter −15.3° / −6.0°); the soft
# limits absorb 12.8 J per stride.  Robust: `hillwalk robust --model data/models/endo2012_walker.yaml
# --params THIS --trials 8 --scale 1e-13,1e-9,1e-6 --window 1.2:1.35` walks all 24 copies in the
# window (COT 0.2798–0.2845), and at tolerances × 0.1 (COT 0.2798).
#
# Produced (commit 21cbf4d, build/hillwalk of that tree) by
#   hillwalk optimize --study data/studies/endo2012_ch3_pd.yaml --generations 100 --workers 2 --out DIR
# seed 1, population 100, 100 generations, 10 100 evaluations (2 689 walkers, 2 677 in the speed
# window); 10 min 30 s wall on the 2-core machine.  This is DIR/optimal.yaml (generation 93,
# evaluation 85; the study's robust choice after 34 candidates fell in a perturbed copy):
# hillwalk optimize: the optimum of study 'endo2012_ch3_pd' (data/studies/endo2012_ch3_pd.yaml), generation 93, evaluation 85.
# The best mean joint-angle R (0.9272) of the walkers in the speed window whose net metabolic COT (0.2799)
# lies in the human band [0.19, 0.28].
# Robust: the first of the candidates in that order whose 8 perturbed copies at each scale
# (every free parameter x (1 +- S), S = 1e-13, 1e-09, 1e-06; study/robust.h) walk the duration in the
# speed window; 34 before it rejected (34: a copy fell or stopped walking, 0: a copy left
# the window; 24 of them repeat an earlier candidate's parameters), robust.csv.
# Speed 1.2462 m/s.  Base params (none) and the free parameters; the run's duration.
# Simulate it: hillwalk simulate --model data/studies/../models/endo2012_walker.yaml --params <this file>
set:
  secs.AD_$leg.stiffness: 149.51861201061996
  secs.KE_$leg.stiffness: 232.05636249385628
  secs.KF_$leg.stiffness: 147.77600983858534
  secs.AKP_$leg.stiffness: 152.78519021181478
  secs.KHA_$leg.stiffness: 28523.537477161524
  secs.KHP_$leg.stiffness: 138217.34384860954
  muscles.list.AP_$leg.k_se: 591897.57173267426
  muscles.list.HF_$leg.k_se: 849636.26325539802
  muscles.list.HE_$leg.k_se: 1184746.476734211
  ligaments.lig_$leg.stiffness: 672.1595935266073
  ligaments.lig_$leg.angle: -0.20691113499429234
  muscles.list.AP_$leg.Fmax: 3643.370733649188
  muscles.list.AP_$leg.l_opt: 0.02006660196161696
  controllers.terms.ap_f.kp: 1.0880276934325652
  controllers.terms.ap_l.kp: 0.41836451761242188
  controllers.terms.ap_v.kp: 1.1275850118481263
  controllers.terms.ap_f.x0: 0.14030723958200944
  controllers.terms.ap_l.x0: 1.012062830745633
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.031215957582747429
  controllers.terms.hat_pd.kp: 2.7747741889222981
  controllers.terms.hat_pd.kd: 0.4400450513772432
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.8900504610163531
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.10524347970029443
  controllers.terms.hat_pd.x0: -0.031435122641830626
  controllers.terms.thigh_pd1.x0: 0.72968540266441584
  controllers.terms.thigh_pd2.x0: 0.54461661748274726
  state_machines.knee.transitions.theta_k.ref: -0.3170420807828821
  controllers.terms.ankle_pd.kp: -24.494564071338907
  controllers.terms.ankle_pd.kd: -2.0034727836053552
  controllers.terms.ankle_pd.x0: -0.001437959817305573
  run.duration: 20
