# hillwalk — the ankle swing PD of the Chapter 3 walker (data/models/endo2012_walker.yaml,
# controllers.terms.ankle_pd: the ideal, metabolically free ankle torque of ankle state 3) as the
# Chapter 3 study holds it: the base params of data/studies/endo2012_ch3.yaml and
# endo2012_ch3_nine.yaml.  The thesis gives no values for this PD (CH3-SPEC §1.9); the model file's
# own (k_p 30 N·m/rad, k_d 1 N·m·s/rad, reference 0) let the swing foot spring back from push-off
# faster than Winter's does.  These three are the optimum of the study with the PD free as well,
# data/studies/endo2012_ch3_pd.yaml (30 parameters, seed 1, population 100, 200 generations:
#   hillwalk optimize --study data/studies/endo2012_ch3_pd.yaml --workers 2 --out DIR
# ), the PD values of data/params/endo2012_p1_swing_pd_optimal.yaml: k_p 23.2 N·m/rad, k_d 2.10
# N·m·s/rad (damping ratio ≈ 1.2 for the foot's 0.031 kg·m² about the ankle), reference −0.08°.
# Written for the model file's own body (participant 1); a study scales them for another
# participant as the model scales its own values (a joint torque gain × μλ, the damping × μλ√λ).
set:
  controllers.terms.ankle_pd.kp: -23.192305958623528
  controllers.terms.ankle_pd.kd: -2.103473087413219
  controllers.terms.ankle_pd.x0: -0.0014380666735511194
