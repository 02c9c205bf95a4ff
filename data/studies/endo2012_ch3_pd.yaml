# hillwalk — the Chapter 3 study (endo2012_ch3.yaml, its base: every entry below is a difference
# from it) with the ankle swing PD's three values free as well (30 parameters): the PD's
# stiffness, damping and reference are model values (the thesis gives none; the model file has
# k_p 30 N·m/rad, k_d 1 N·m·s/rad, reference 0), and a more damped PD lets the foot come back from
# push-off as Winter's does (docs/RESULTS.md, "The ankle angle against Winter's").  Seeded at
# data/params/endo2012_p1_ankle_candidate.yaml, the walker the seeded chain of that section ended
# on.  Everything else is the Chapter 3 study file's.
#   hillwalk optimize --study data/studies/endo2012_ch3_pd.yaml --workers 2 --out DIR
# (this file's full budget, 200 generations) gives data/params/endo2012_p1_swing_pd_optimal.yaml,
# whose PD values are the base's base params and whose 27 others the base's seeds.
base: endo2012_ch3.yaml
name: endo2012_ch3_pd
description: "Endo 2012 Chapter 3: the 27-parameter forward walker and its ankle swing PD, participant 1"

params: ~   # the swing PD is free here: not the base's endo2012_swing_pd.yaml (its values)

parameters:   # after the base's 27
  - {name: controllers.terms.ankle_pd.kp, lower: -60.0, upper: -10.0, start: -24.494563045461319}
  - {name: controllers.terms.ankle_pd.kd, lower: -4.0, upper: -0.3, start: -2.0034812944794504}
  - {name: controllers.terms.ankle_pd.x0, lower: -0.2, upper: 0.2, start: -0.001437959817305573}

# The seeds' centre is the ankle candidate, read from its file (its 30 values to the bit); more of
# the population is seeded, closer.
seeding: {fraction: 0.3, spread: 0.02, starts: ../params/endo2012_p1_ankle_candidate.yaml}
robust:   # the optimum must walk 20 s in the window in all 8 copies x (1 +- S) at each S (study_load.c)
  trials: 8
  scale: [1.0e-13, 1.0e-9, 1.0e-6]
