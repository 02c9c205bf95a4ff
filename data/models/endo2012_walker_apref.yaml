# hillwalk — the Endo 2012 Chapter 3 walker (data/models/endo2012_walker.yaml) with the ankle plantar
# flexor's reference angle at GH2010's value: the AP's CE is at l_opt with its series spring and the
# Achilles slack at 10 deg ankle DORSIflexion, not 10 deg plantarflexion.
#
# Why: the base file (after the project's Chapter 3 spec, §1.5, "10° plantarflexion (GH2010 φ_ref =
# 80°)") converts GH2010's SOL φ_ref = 80° with the wrong sign.  GH2010's ankle angle φ12 is the
# foot–shank angle, 90° neutral, and the project convention is ankle dorsiflexion = 90° − φ12
# (shared gh2010/README.md, "Angles"; data/models/gh2010_muscles.yaml: phi_zero 90, phi_sign −1), so
# φ_ref = 80° is 10° dorsiflexion — as for the hip, where the same file's HE (GLU φ_ref 150° → 30°
# flexion) and HF (HFL 180° → 0°) are converted correctly.  With ρ = 1 and the 0.0495 m heel arm the
# 20° is 17 mm of AP path: at the initial posture (5° dorsiflexion, activation 0.01) the left AP
# holds 1084 N with the base file's start values (1051 N with the shipped optimum), here 48 N (39 N).
#
# The base file's 27 start values were found on the base reading and do not walk here (they fall
# at 1.4 s); docs/RESULTS.md ("The AP reference angle") gives the studies run on this model.
name: endo2012_walker_apref
base: endo2012_walker.yaml
set:
  "muscles.list.AP_l.joints[joint=ankle_l].phi_ref": 10
  "muscles.list.AP_r.joints[joint=ankle_r].phi_ref": 10
  achilles.achilles_l.ref_angle_deg: 10
  achilles.achilles_r.ref_angle_deg: 10
