# hillwalk — the thesis's Chapter 3 study (Endo 2012 §3.2) for any of the nine participants of
# Table A.1: data/studies/endo2012_ch3.yaml (its base: every entry below is a difference from it)
# as it was with the model file's own ankle swing PD (no base params), with two bounds widened so
# that participant 1's optimum of that study (data/params/endo2012_p1_model_pd_optimal.yaml),
# scaled dynamically similar to each participant (the model's similarity: froude), lies inside
# them, and seeded from that optimum:
#
#   hillwalk optimize --study data/studies/endo2012_ch3_nine.yaml --participant all --out DIR
#
# Similar scaling turns N/m stiffnesses per kg into per kg / λ (λ = L/0.99 m, down to 0.758 for
# participants 5 and 8) and lengths into λ times.  Participant 1's HE series stiffness (14 346
# N/m/kg) then exceeds the participant-1 study's upper bound 15 000 for participants 2–9 (up to
# 18 936 for 5 and 8) and its AP l_opt (0.0203 m) falls below the lower bound 0.02 m for them (down
# to 0.0154 m); its other 25 values stay inside their bounds for all nine (KHP, 1708 N/m/kg, at most
# 2255).  The thesis prints no bounds.  Here HE k_se ≤ 20 000 (/kg) and AP l_opt ≥ 0.01 m, the
# values of the spec reading's nine-participant study (endo2012_ch3_nine_spec_ap.yaml, a variant
# of this file, which also needs KHP ≤ 6000); everything else is endo2012_ch3.yaml's, whose notes
# on the parameters and the `start:` values (the model file's walker per kg) apply.
base: endo2012_ch3.yaml
name: endo2012_ch3_nine
description: "Endo 2012 Chapter 3: the 27-parameter forward walker, any participant of Table A.1"

params: ~   # the model file's own ankle swing PD, not the base's endo2012_swing_pd.yaml

parameters:   # the base's 27, two bounds changed (study/study_derive.c: the other fields stay)
  - {name: "muscles.list.HE_$leg.k_se", upper: 20000.0}
  - {name: "muscles.list.AP_$leg.l_opt", lower: 0.01}

# The seeds' centre is participant 1's optimum (read from its file, to the bit), scaled to the
# participant as the model scales; a seed outside that participant's bounds would be put on the
# bound (none is, with the bounds above).  0.3 of the population is seeded (0.1 in
# endo2012_ch3.yaml): more of a small population starts near the seeded walker.
seeding: {fraction: 0.3, spread: 0.05, starts: ../params/endo2012_p1_model_pd_optimal.yaml}
robust:   # the optimum must walk 20 s in the window in all 8 copies x (1 +- S) at each S (study_load.c)
  trials: 8
  scale: [1.0e-13, 1.0e-9, 1.0e-6]
