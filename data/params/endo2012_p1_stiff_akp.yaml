# hillwalk — a participant-1 walker of the Chapter 3 model (data/models/endo2012_walker.yaml) with a
# stiff ankle–knee posterior clutch: AKP 4504.5 N/m (55 N/m/kg; ≈ 11 N·m/rad at the knee and the
# ankle through the 0.0495 m arms), where the shipped optimum (data/params/endo2012_p1_optimal.yaml)
# has the study's lower bound 81.9 N/m and the thesis's optimum 40 783 N/m (Table 3.9).  Not the
# shipped optimum: it beats the optimum's ankle R but not its knee or hip R or their mean.
# With these 27 values it walks 20 s at 1.286 m/s, 16 strides; R hip / knee / ankle 0.977 / 0.922 /
# 0.815 (mean 0.905; the optimum 0.986 / 0.944 / 0.800, mean 0.910) against Winter 1991; net
# metabolic COT 0.274, inside the human band [0.19, 0.28]; toe-off at 62.3 % of the cycle (right
# leg, strides after 2 s).  Right leg's mean cycle: loading-response knee 35.1° at 16 %; the stance
# knee still straightens into its 5° soft limit (least −0.1° at 47 %; the optimum 1.0° at 45 %,
# Winter 7.7°); the ankle still peaks at 23.0° at 52 % (the optimum 23.0° at 50 %, Winter 9.6° at
# 44 %); ankle moment 0.06–0.70 N·m/kg over 10–33 % (mean 0.35; the optimum 0.01–0.31, mean 0.15).
# The AKP stores 2.86 J and returns 2.30 J per stride (the optimum 0.06 / 0.05); the soft limits
# absorb 10.9 J per stride (the optimum 13.6).
#
# Robustness: `hillwalk robust --model data/models/endo2012_walker.yaml --params <this file>
# --trials 8 --scale 1e-13,1e-9,1e-6 --window 1.2:1.35` walks all 24 copies in the window (COT
# 0.2736 in every copy; tolerances × 0.1: 1.286 m/s, COT 0.2736); with --trials 32, 96 of 96 (the
# optimum 94 of 96).
#
# Produced (commit e399ed6, build/hillwalk of that tree) by a continuation in AKP's lower bound
# (docs/RESULTS.md, "A stiff AKP on the current walker"): each step the Chapter 3 study file
# (data/studies/endo2012_ch3.yaml) with the AKP entry's `lower:` and `start:` at X N/m/kg and
# `seeding: {fraction: 0.5, spread: 0.02, starts: P}`, P the previous step's walker with its AKP set
# to X × 81.9 kg, run as
#   nice -n 10 hillwalk optimize --study F --pop 40 --generations 15 --seed 1 --workers 1 --out DIR
# X / P: 1.4 / the shipped optimum; 5 / step 1's generation 9 evaluation 5; 10 / step 2's g14 e3;
# 15 / step 3's g14 e34; 20 / step 4's g15 e17; 25 / step 5's g12 e6; 30 / step 6's g7 e26; 40 /
# step 7's g10 e23; 45 / step 8's g15 e31; 50 / step 9's g14 e22; 55 / step 10's g14 e37.  Seed 1
# throughout, 11 × 640 = 7040 evaluations.  These are step 11's (X 55) archive row generation 15,
# evaluation 21 (the least COT of its walkers in the speed window).
#   hillwalk simulate --model data/models/endo2012_walker.yaml --params data/params/endo2012_p1_stiff_akp.yaml
set:
  secs.AD_$leg.stiffness: 181.90136519596513
  secs.KE_$leg.stiffness: 226.13303006102007
  secs.KF_$leg.stiffness: 40.937886119373701
  secs.AKP_$leg.stiffness: 4504.5000000000009
  secs.KHA_$leg.stiffness: 17029.334206397329
  secs.KHP_$leg.stiffness: 137657.3946748137
  muscles.list.AP_$leg.k_se: 563313.44775475014
  muscles.list.HF_$leg.k_se: 783697.17271787301
  muscles.list.HE_$leg.k_se: 1152210.9771798293
  ligaments.lig_$leg.stiffness: 634.37662332095499
  ligaments.lig_$leg.angle: -0.17608008327851027
  muscles.list.AP_$leg.Fmax: 3631.0008644354061
  muscles.list.AP_$leg.l_opt: 0.020744202959443944
  controllers.terms.ap_f.kp: 0.94220599684314132
  controllers.terms.ap_l.kp: 0.72038724662037268
  controllers.terms.ap_v.kp: 1.2922818483365917
  controllers.terms.ap_f.x0: 0.090617115331789219
  controllers.terms.ap_l.x0: 0.9525449175817291
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.039919293041728289
  controllers.terms.hat_pd.kp: 2.7430402752822087
  controllers.terms.hat_pd.kd: 0.53708295273186657
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 1.466298101502014
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.20516464221392522
  controllers.terms.hat_pd.x0: -0.031197003936888318
  controllers.terms.thigh_pd1.x0: 0.70257420243459934
  controllers.terms.thigh_pd2.x0: 0.52502257037058553
  state_machines.knee.transitions.theta_k.ref: -0.37915963569056121
  run.duration: 20
