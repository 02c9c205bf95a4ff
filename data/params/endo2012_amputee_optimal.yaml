# hillwalk — the amputee forward walker (data/models/endo2012_amputee_walker.yaml, on the corrected
# Chapter 3 walker: GH2010's AP reference) with its artificial gastrocnemius (AG) on: the optimum
# of data/studies/endo2012_amputee.yaml (NOT in the thesis: spec §6.6's forward extension of
# Appendix C).  20 s at 1.229 m/s, 16 strides; joint-angle R against Winter 1991 hip 0.993, knee
# 0.892, ankle 0.795 (mean 0.893); net metabolic COT 0.357, outside the human band [0.19, 0.28] (no
# walker of the study reached it: the best-R walker in the speed window, the study's fallback
# choice).  The model file's start values: R 0.992 / 0.898 / 0.659, COT 0.357 at 1.214 m/s.
#
# The AG spring stays near the hardware's 120 N·m/rad (130.8), but the AG does next to nothing: it
# engages at the stance knee's first pause of flexion in the loading response (25–30°) and is
# released 13 ms later when the knee flexes on through that angle (0.22 s engaged in 20 s, at most
# 3 N·m).  The same walker with the AG off walks 20 s at 1.236 m/s, R 0.994 / 0.871 / 0.792, COT 0.366.
# Every value × (1 ± k·1e-13), k = 1..8 (alternating signs over the ten): 8 of 8 walk 20 s
# (1.2290–1.2296 m/s, R mean 0.8923–0.8932, COT 0.3572–0.3584).
#
# Produced by (build/hillwalk of main at 9f01933 with the study and model files as committed at
# ac0c97f of branch amputee2):
#   nice hillwalk optimize --study data/studies/endo2012_amputee.yaml --workers 2 --out DIR
# seed 1, population 16, 30 generations (the study file's: 496 evaluations, 290 walkers of 20 s, 283
# in the speed window, 206 fallers), 14 min 28 s wall on 2 workers of a loaded 2-core machine;
# generation 29, evaluation 14.  The lines below are the run's DIR/optimal.yaml (its run.duration,
# the model's, left out).
#   hillwalk simulate --model data/models/endo2012_amputee_walker.yaml \
#        --params data/params/endo2012_amputee_optimal.yaml
set:
  secs.AG_r.stiffness+prosthesis.params.k_ag: 130.778536744051
  prosthesis.params.g_f: 1.1791840969161365
  prosthesis.params.g_l: 0.64401150155948961
  prosthesis.params.g_v: 1.7067383686459383
  prosthesis.params.f0: 0.12511681677879632
  prosthesis.params.l0: 0.94435988427412254
  prosthesis.params.k_ad: 880.93364288826547
  prosthesis.params.kp: 10.515289529391017
  prosthesis.params.kd: 1.6421638561230336
  prosthesis.params.flex_arm: 0.24510086626560684
