# hillwalk — the amputee forward walker on the spec's reading of the AP reference
# (data/models/endo2012_amputee_walker_spec_ap.yaml) that walks with its artificial gastrocnemius
# (AG) on: the optimum of data/studies/endo2012_amputee_spec_ap.yaml (NOT in
# the thesis: spec §6.6's forward extension of Appendix C).  20 s at 1.279 m/s, 16 strides, AG
# engaged in every prosthesis stance; joint-angle R against Winter 1991 hip 0.963, knee 0.842, ankle
# 0.873 (mean 0.893); net metabolic COT 0.677, outside the human band [0.19, 0.28] (no walker of
# the study reached it: the best-R walker in the speed window, the study's fallback choice).
#
# The study moved the AG spring from the hardware's 120 N·m/rad (@145362) to 24.7: with 120 (and
# these gains) the walker falls at 2.21 s.  The same walker with the AG off falls at 2.28 s.
#
# Produced by (build/hillwalk of main at 80cae74 with this study file, as committed beside this file,
# then named data/studies/endo2012_amputee.yaml with the model then named
# data/models/endo2012_amputee_walker.yaml):
#   nice hillwalk optimize --study data/studies/endo2012_amputee_spec_ap.yaml --workers 2 --out DIR
# seed 1, population 16, 30 generations (the study file's: 496 evaluations, 333 fallers), 417 s
# wall on 2 workers of a loaded 2-core machine; generation 30, evaluation 5.  The lines below are
# the run's DIR/optimal.yaml (its run.duration, the model's, left out).
#   hillwalk simulate --model data/models/endo2012_amputee_walker_spec_ap.yaml \
#        --params data/params/endo2012_amputee_spec_ap_optimal.yaml
set:
  secs.AG_r.stiffness+prosthesis.params.k_ag: 24.701139164287561
  prosthesis.params.g_f: 2.2140852523828136
  prosthesis.params.g_l: 2.4422629720146549
  prosthesis.params.g_v: 1.6943510167708431
  prosthesis.params.f0: 0.18030554494803772
  prosthesis.params.l0: 0.88098602292339812
  prosthesis.params.k_ad: 967.40745206383178
  prosthesis.params.kp: 24.258624204714216
  prosthesis.params.kd: 2.6193485101172636
  prosthesis.params.flex_arm: 0.66487685228858684
