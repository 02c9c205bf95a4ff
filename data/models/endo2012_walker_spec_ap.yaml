# hillwalk — the Endo 2012 Chapter 3 walker (data/models/endo2012_walker.yaml) with the ankle plantar
# flexor's reference angle as the project's Chapter 3 spec reads it (§1.5, "10° plantarflexion
# (GH2010 φ_ref = 80°)"): the AP's CE at l_opt, its series spring and the Achilles slack at 10 deg
# ankle PLANTARflexion.  That reading converts GH2010's SOL φ_ref = 80° with the wrong sign (the base
# file's header gives the conversion); this file keeps it so that the studies run on it stay
# reproducible: data/params/endo2012_spec_ap_p1_optimal.yaml (its full-budget optimum),
# data/params/endo2012_spec_ap_p1_gen50.yaml, the nine-participant study
# (data/studies/endo2012_ch3_nine_spec_ap.yaml) and the amputee walker of this reading
# (data/models/endo2012_amputee_walker_spec_ap.yaml)
# are of this reading (docs/RESULTS.md, "The AP reference angle, and the stance knee").
#
# At the initial posture (5° dorsiflexion, activation 0.01) the left AP holds 1051 N with the
# spec-reading optimum's parameters, against 39 N in the base file with its optimum: the 20° are
# 17 mm of AP path at the 0.0495 m heel arm (ρ = 1).  The base file's start values do not walk
# here: this file sets the spec reading's own (below), found on it as the base file's header says for
# the walker it starts at now.
name: endo2012_walker_spec_ap
base: endo2012_walker.yaml
set:
  "muscles.list.AP_l.joints[joint=ankle_l].phi_ref": -10
  "muscles.list.AP_r.joints[joint=ankle_r].phi_ref": -10
  achilles.achilles_l.ref_angle_deg: -10
  achilles.achilles_r.ref_angle_deg: -10
  # the spec reading's own 27 start values (the walker this file had as the base before the
  # reference was corrected; the base file's header gives their provenance)
  secs.AD_$leg.stiffness: 51.107
  secs.KE_$leg.stiffness: 248.13
  secs.KF_$leg.stiffness: 283.4
  secs.AKP_$leg.stiffness: 5031.7
  secs.KHA_$leg.stiffness: 8443.3
  secs.KHP_$leg.stiffness: 280480
  muscles.list.AP_$leg.k_se: 278180
  muscles.list.HF_$leg.k_se: 745670
  muscles.list.HE_$leg.k_se: 942710
  ligaments.lig_$leg.stiffness: 195.63
  ligaments.lig_$leg.angle: -0.34307937106452535          # -19.657 deg
  muscles.list.AP_$leg.Fmax: 5663.2
  muscles.list.AP_$leg.l_opt: 0.021848
  controllers.terms.ap_f.kp: 1.6775
  controllers.terms.ap_l.kp: 1.5542
  controllers.terms.ap_v.kp: 1.6489
  controllers.terms.ap_f.x0: 0.17882
  controllers.terms.ap_l.x0: 0.97956
  controllers.terms.ap_f.delay: 0.029911
  controllers.terms.ap_l.delay: 0.029911
  controllers.terms.ap_v.delay: 0.029911
  controllers.terms.hat_pd.kp: 4.1041
  controllers.terms.hat_pd.kd: 0.69342
  controllers.terms.hat_pd.x0: -0.07758686656815593      # -4.4454 deg
  controllers.terms.thigh_pd1.kp: 1.2582
  controllers.terms.thigh_pd1.kd: 0.048562
  controllers.terms.thigh_pd1.x0: 0.7434753547645445      # 42.598 deg
  controllers.terms.thigh_pd2.kp: 1.2582
  controllers.terms.thigh_pd2.kd: 0.048562
  controllers.terms.thigh_pd2.x0: 0.5873032932960919      # 33.65 deg
  state_machines.knee.transitions.theta_k.ref: -0.4798957311283608      # -27.496 deg
