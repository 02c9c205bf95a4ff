# hillwalk — the Chapter 3 study (endo2012_ch3.yaml, its base) as it was before it held the ankle
# swing PD at data/params/endo2012_swing_pd.yaml: the model file's own PD (k_p 30 N·m/rad, k_d 1
# N·m·s/rad, reference 0), the seeds centred on the model file's walker, up to 100 robust
# candidates.  Its full budget, seed 1,
#   hillwalk optimize --study data/studies/endo2012_ch3_model_pd.yaml --workers 2 --out DIR
# gives data/params/endo2012_p1_model_pd_optimal.yaml (the run under the base's name and file, which
# this file repeats evaluation for evaluation); docs/RESULTS.md's runs from the soft-AD start and
# with seeds 2 and 3 are of this study too (`--starts`, `--seed`).
base: endo2012_ch3.yaml
name: endo2012_ch3_model_pd
description: "Endo 2012 Chapter 3: the 27-parameter forward walker with the model file's swing PD, participant 1"

params: ~   # the model file's swing PD

seeding: {fraction: 0.1, spread: 0.05, starts: ../params/endo2012_p1_walker.yaml}
robust:   # the optimum must walk 20 s in the window in all 8 copies x (1 +- S) at each S (study_load.c)
  trials: 8
  scale: [1.0e-13, 1.0e-9, 1.0e-6]
