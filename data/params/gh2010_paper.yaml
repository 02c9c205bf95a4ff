# The Geyer & Herr 2010 walker with the paper's own parameter table (Geyer H, Herr H (2010) IEEE
# TNSRE 18(3):263-273, as ported with the paper's symbols in SCONE's GH2010 controller,
# scenarios/Examples/data/ControllerGH2010.scone), over data/models/gh2010.yaml, which follows the
# published Simulink initialisation files (nms_model_ControlInit.m).  The table differs from the init
# files in eight values, set here (init file's value in brackets):
#   G_VAS 1.15 (1.2), S0_VAS 0.09 (0.08), stance trunk k_d 0.25 s/rad (0.2), l_off,TA 0.71 (0.72),
#   G_SOL,TA 0.3 (0.4), swing G_HFL 0.35 (0.5), l_off,HFL 0.60 (0.65), swing G_GLU 0.4 (0.5).
# The table's K_P 1.91 /rad, theta_ref 0.105 rad and k_lean 1.15 /rad are the init file's 1/(30 deg),
# 6 deg and 2/100*180/pi rounded; they are not set here (gh2010.yaml's exact values stay).  With all
# three roundings added the walker falls in its first step (t = 0.48 s, hip below 0.7 m; the same at
# 10x tighter tolerances and with the dense solver); with any two of them it walks 20 s.
# Initial state: the published one (gh2010.yaml's default).  docs/RESULTS.md compares the two walks.
# Figures only; cite Geyer & Herr 2010.
set:
  controllers.terms.vas_kf.kp: 1.15
  controllers.terms.vas_s0.const: 0.09
  controllers.terms.glu_pd.kd+controllers.terms.ham_pd.kd: -0.25
  controllers.terms.hfl_pd.kd: 0.25
  controllers.terms.ta_kl.x0: 0.71
  controllers.terms.ta_sol.kp: 0.3
  controllers.terms.hfl_kl.kp: 0.35
  controllers.terms.hfl_kl.x0: 0.60
  controllers.terms.glu_kf.kp: 0.4
