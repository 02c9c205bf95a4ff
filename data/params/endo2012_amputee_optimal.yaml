# hillwalk — the amputee forward walker (data/models/endo2012_amputee_walker.yaml, on the corrected
# Chapter 3 walker: GH2010's AP reference) with its artificial gastrocnemius (AG) on: the optimum
# of data/studies/endo2012_amputee.yaml (NOT in the thesis: spec §6.6's forward extension of
# Appendix C).  20 s at 1.280 m/s, 16 strides; joint-angle R against Winter 1991 hip 0.991, knee
# 0.907, ankle 0.776 (mean 0.891); net metabolic COT 0.347, outside the human band [0.19, 0.28] (no
# walker of the study reached it: the best-R walker in the speed window whose 24 perturbed copies,
# every free parameter x (1 +- 1e-13, 1e-9, 1e-6), walk, the study's fallback choice with its
# robust: entry; 46 better-R candidates before it were rejected, a copy of each falling, 17 of them
# repeats of an earlier candidate's parameters).
#
# The AG works in it as Appendix C designs it: the detector's hysteresis is 8.8° (the study's
# bounds 2-10°, above this walker's foot-flat dip of the knee), so the AG engages in every stance
# after the maximum stance knee flexion (at 17.8-18.4° after the 26.8-27.2° maximum, 0.14 s after
# heel strike, in the strides after 5 s), holds at most 3.7 N·m with its spring at 10.2 N·m/rad
# (the hardware's is 120), stores and returns 0.73 J per stride, and is released at zero stretch
# 0.61 s after heel strike, before toe off.  The same values with the AG off
# (prosthesis.params.ag_on: 0) fall at 4.761 s.  `hillwalk robust ... --trials 8 --scale
# 1e-13,1e-9,1e-6,1e-3 --tight 0.1` (docs/RESULTS.md): it walks at 10x tighter tolerances and in
# 8 of 8 copies at 1e-13, 1e-9 and 1e-6 (COT 0.343-0.351), 6 of 8 at 1e-3.
#
# Produced by (build/hillwalk of 6bdadb7, with the model file of this file's commit and its study
# file but for the name, then endo2012_amputee_hyst2, and comments, which do not enter the search:
# this commit's study file gives the run's first 160 evaluations bit for bit):
#   nice -n 10 hillwalk optimize --study data/studies/endo2012_amputee.yaml --workers 1 --out DIR
# seed 1, population 16, 30 generations (the study file's: 496 evaluations, 172 walkers of 20 s, 169
# in the speed window, 324 fallers), 1 025 s of CPU, 23 min wall on 1 worker of a loaded 2-core
# machine; generation 25, evaluation 9.  The lines below are the run's DIR/optimal.yaml (its
# run.duration, the model's, left out).
#   hillwalk simulate --model data/models/endo2012_amputee_walker.yaml \
#        --params data/params/endo2012_amputee_optimal.yaml
set:
  secs.AG_r.stiffness+prosthesis.params.k_ag: 10.248513461270003
  prosthesis.params.g_f: 2.2738727487520274
  prosthesis.params.g_l: 2.3060403754356851
  prosthesis.params.g_v: 2.0481428772698469
  prosthesis.params.f0: 0.026198436463542467
  prosthesis.params.l0: 0.88939970922280576
  prosthesis.params.k_ad: 901.98821079962647
  prosthesis.params.kp: 19.408453969805983
  prosthesis.params.kd: 2.6204476037362641
  prosthesis.params.flex_arm: 0.073491588387281537
  prosthesis.params.flex_hyst: 0.15291896136177746
