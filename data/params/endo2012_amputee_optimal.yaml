# hillwalk — the amputee forward walker (data/models/endo2012_amputee_walker.yaml, on the corrected
# Chapter 3 walker: GH2010's AP reference) with its artificial gastrocnemius (AG) on: the optimum
# of data/studies/endo2012_amputee.yaml (NOT in the thesis: spec §6.6's forward extension of
# Appendix C).  20 s at 1.242 m/s, 16 strides; joint-angle R against Winter 1991 hip 0.992, knee
# 0.899, ankle 0.683 (mean 0.858); net metabolic COT 0.354, outside the human band [0.19, 0.28] (no
# walker of the study reached it: the best-R walker in the speed window whose 24 perturbed copies
# walk, the study's fallback choice with its robust: entry; two better-R candidates were rejected).
#
# The AG does nothing in it: the study moved the detector's hysteresis from the model file's 3°
# to 0.22°, below the depth of this walker's loading-response dip, so the AG engages at the dip (23.7°,
# before the 26.3° stance maximum) and the knee flexing on releases it 5 ms later (0.00 J stored
# per stride); its spring went from 120 to 26.5 N·m/rad.  The same values with the AG off walk
# 1.242 m/s, R 0.992 / 0.899 / 0.684, COT 0.354.  No evaluation of the study with the AG engaged
# at the stance maximum walked 20 s (docs/RESULTS.md, Appendix C).
#
# Produced by (build/hillwalk of c19b397, the flex_hyst detector's commit before its rebase onto
# main, with the model and study files of this file's commit):
#   nice -n 10 hillwalk optimize --study data/studies/endo2012_amputee.yaml --workers 1 --out DIR
# seed 1, population 16, 30 generations (the study file's: 496 evaluations, 199 walkers of 20 s, 198
# in the speed window, 297 fallers), 926 s wall on 1 worker of a loaded 2-core machine;
# generation 29, evaluation 2.  The lines below are the run's DIR/optimal.yaml (its run.duration,
# the model's, left out).
#   hillwalk simulate --model data/models/endo2012_amputee_walker.yaml \
#        --params data/params/endo2012_amputee_optimal.yaml
set:
  secs.AG_r.stiffness+prosthesis.params.k_ag: 26.468191520436644
  prosthesis.params.g_f: 1.6167400936594343
  prosthesis.params.g_l: 1.9687853900607439
  prosthesis.params.g_v: 2.0966889575843837
  prosthesis.params.f0: 0.27707715193442473
  prosthesis.params.l0: 0.96816881017049794
  prosthesis.params.k_ad: 939.8098605694355
  prosthesis.params.kp: 22.847424693883511
  prosthesis.params.kd: 0.94056897389765026
  prosthesis.params.flex_arm: 0.70368584570022485
  prosthesis.params.flex_hyst: 0.0038846382752646806
