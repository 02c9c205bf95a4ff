# hillwalk — a participant-1 walker of the Chapter 3 model (data/models/endo2012_walker.yaml) whose
# ankle angle follows Winter's better than the shipped optimum's (data/params/endo2012_p1_optimal.yaml),
# a candidate, not the shipped optimum.  With these 27 values and the ankle swing PD's three (k_p
# 24.49 N·m/rad, k_d 2.003 N·m·s/rad, θ̂_a −0.0014 rad; the model's 30, 1, 0) it walks 20 s at
# 1.264 m/s, 16 strides with the expected events; R hip / knee / ankle 0.988 / 0.949 / 0.841 (mean
# 0.926; the optimum 0.986 / 0.944 / 0.800) against Winter 1991; net metabolic COT 0.2799, inside
# the human band [0.19, 0.28]; toe-off at 61.4 % of the cycle (right leg, strides after 2 s), knee
# 42° at 61 %, loading response 30.7°, mid-stance least 0.8°; the soft limits absorb 13.0 J per
# stride.  The damped swing PD lets the foot return from push-off as Winter's does (ankle −10.4° at
# 70 %, −5.9° at 76 %; the optimum −3.5°, −2.8°); the late-stance dorsiflexion still peaks at 23.2°
# at 50 % (Winter 9.6° at 44 %).
#
# Robustness: `hillwalk robust --model data/models/endo2012_walker.yaml --params <this file>
# --trials 8 --scale 1e-13,1e-9,1e-6 --window 1.2:1.35` walks all 24 copies in the window (COT
# 0.2798–0.2923 across them), but with --trials 32 86 of 96 (the optimum 94 of 96), and the study's
# own robust check (its copies through the normalised coordinates) walked 21 of 24.  It is a less
# robust walker than the optimum, and its COT leaves the band in some perturbed copies.
#
# Produced (commit 0eee18f, build/hillwalk of that tree) by a chain of five studies (docs/RESULTS.md,
# "The ankle angle against Winter's"), each the Chapter 3 study file (data/studies/endo2012_ch3.yaml)
# with `objectives: [cot_metab, one_minus_mean_R, one_minus_R_ankle]`, `hypervolume_ref: [1, 1, 1]`,
# the swing PD's controllers.terms.ankle_pd.kp [−60, −10], .kd [−4, −0.3], .x0 [−0.2, 0.2] as three
# more free parameters, and `seeding: {fraction: 0.5, spread: S, starts: P}`:
#   nice -n 10 hillwalk optimize --study F --pop 40 --generations 15 --seed 1 --workers 1 --out DIR
# (d) S 0.02, P the shipped optimum with the swing PD k_p −25, k_d −2; (e) S 0.02, P (d)'s
# generation 10 evaluation 1; (f) S 0.02, P (e)'s generation 6 evaluation 31; (g) S 0.005, P (f)'s
# generation 15 evaluation 0; (i) S 0.005, P (g)'s generation 12 evaluation 8.  Seed 1 throughout,
# 5 × 640 = 3200 evaluations.  These are (i)'s archive row generation 13, evaluation 10 (the best
# mean R in the band but two, which the study's robust check rejected: 22 and 17 of 24).
#   hillwalk simulate --model data/models/endo2012_walker.yaml --params data/params/endo2012_p1_ankle_candidate.yaml
set:
  secs.AD_$leg.stiffness: 159.43846057702532
  secs.KE_$leg.stiffness: 232.05641604766782
  secs.KF_$leg.stiffness: 147.77600983965985
  secs.AKP_$leg.stiffness: 152.78519021181478
  secs.KHA_$leg.stiffness: 28510.758612591242
  secs.KHP_$leg.stiffness: 138217.34378707872
  muscles.list.AP_$leg.k_se: 593271.78296427825
  muscles.list.HF_$leg.k_se: 849033.63445648912
  muscles.list.HE_$leg.k_se: 1184746.4752274873
  ligaments.lig_$leg.stiffness: 672.12598908600376
  ligaments.lig_$leg.angle: -0.206863217930564
  muscles.list.AP_$leg.Fmax: 3643.6543221801776
  muscles.list.AP_$leg.l_opt: 0.020264652598911557
  controllers.terms.ap_f.kp: 1.0880382202594339
  controllers.terms.ap_l.kp: 0.41836473121641582
  controllers.terms.ap_v.kp: 1.1255431618950971
  controllers.terms.ap_f.x0: 0.14030640035360939
  controllers.terms.ap_l.x0: 1.012062830745633
  controllers.terms.ap_f.delay+controllers.terms.ap_l.delay+controllers.terms.ap_v.delay: 0.03121529511611575
  controllers.terms.hat_pd.kp: 2.7747215023949754
  controllers.terms.hat_pd.kd: 0.44004459319809736
  controllers.terms.thigh_pd1.kp+controllers.terms.thigh_pd2.kp: 0.8900504610163531
  controllers.terms.thigh_pd1.kd+controllers.terms.thigh_pd2.kd: 0.10524347973213453
  controllers.terms.hat_pd.x0: -0.031087651448518883
  controllers.terms.thigh_pd1.x0: 0.72968540266441584
  controllers.terms.thigh_pd2.x0: 0.54461652435181229
  state_machines.knee.transitions.theta_k.ref: -0.31648493714816439
  controllers.terms.ankle_pd.kp: -24.494563045461319
  controllers.terms.ankle_pd.kd: -2.0034812944794504
  controllers.terms.ankle_pd.x0: -0.001437959817305573
  run.duration: 20
