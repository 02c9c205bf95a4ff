# hillwalk — an example study: eight reflex gains of the Geyer & Herr 2010 walker, each within ±20 %
# of its published value, tuned by NSGA-II for net metabolic economy (Eq. 3.13) and human-like joint
# angles (Eq. 3.14) at 1.2–1.35 m/s, the Chapter 3 objectives (ARCHITECTURE.md, "The Chapter 3 study").
#
#   hillwalk optimize --study data/studies/gh2010_reflex.yaml --out out/gh2010_reflex
#   hillwalk optimize --study data/studies/gh2010_reflex.yaml --pop 8 --generations 2 --duration 5 \
#       --out out/tiny          # a tiny study (24 walks, a few seconds)
#
# The format is documented in study/study_load.c; every key below but model, parameters and
# objectives is optional and shown here at its default unless commented otherwise.
name: gh2010_reflex
description: "GH2010 reflex gains, ±20 % of the published values"

model: ../models/gh2010.yaml          # relative to this file
# params: ../params/gh2010_foot_flat.yaml   # optional base params, applied before the free ones
reference: ../reference/winter1991_normal.csv   # R is computed against these curves (--ref overrides)
# duration: 20                        # s per walk (default: the model's run.duration, 20 s)

# Params paths (model/walker_params.c): controllers.terms.<term>.kp sets the gain of every leg copy of a
# named controller term (data/models/gh2010.yaml).  start = GH2010's published value; bounds ±20 %.
parameters:
  - {name: controllers.terms.sol_kf.kp,   lower: 0.96, upper: 1.44, start: 1.2}    # SOL positive force feedback
  - {name: controllers.terms.gas_kf.kp,   lower: 0.88, upper: 1.32, start: 1.1}    # GAS positive force feedback
  - {name: controllers.terms.ta_kl.kp,    lower: 0.88, upper: 1.32, start: 1.1}    # TA length feedback
  - {name: controllers.terms.vas_kf.kp,   lower: 0.96, upper: 1.44, start: 1.2}    # VAS positive force feedback
  - {name: controllers.terms.vas_kphi.kp, lower: 1.6,  upper: 2.4,  start: 2.0}    # VAS knee over-extension feedback
  - {name: controllers.terms.hfl_kl.kp,   lower: 0.4,  upper: 0.6,  start: 0.5}    # HFL swing length feedback
  - {name: controllers.terms.ham_kf.kp,   lower: 0.52, upper: 0.78, start: 0.65}   # HAM swing force feedback
  - {name: controllers.terms.glu_kf.kp,   lower: 0.4,  upper: 0.6,  start: 0.5}    # GLU swing force feedback

objectives: [cot_metab, one_minus_mean_R]   # minimised; also cot_mech, one_minus_mean_R_moment
hypervolume_ref: [1.0, 1.0]           # for the progress line and summary.json
speed_window: [1.2, 1.35]             # m/s; violation = distance of the mean speed to it; or none

# A run that ends before the duration is infeasible with violation base + scale / max(D + N,
# min_progress): D = hip travel / leg length, N = touch-downs of both legs, so more progress is
# less infeasible and every fall ranks below every walker (ARCHITECTURE.md, "The Chapter 3 study").
falls: {base: 10, scale: 10, min_progress: 0.1}

population: 100
generations: 200
seed: 1
crossover: {probability: 0.9, eta: 15}   # SBX on the genes (parameters normalised to [0, 1])
mutation: {eta: 20}                   # polynomial; probability 1 / (number of parameters)
seeding: {fraction: 0.1, spread: 0.05}   # 10 % of the first population at the starts (the first
                                      # exactly, the others within ±5 % of each range)
# The optimum is the best-R walker whose net metabolic COT lies in the human band (the narrowest band
# holding the thesis's nine optima, consistent with "human 0.2"; ARCHITECTURE.md, "The Chapter 3
# study").
cot_band: [0.19, 0.28]
