name: gh2010_variant
base: gh2010.yaml
remove: [muscles.list.TA_l]
replace:
  muscles.list.TA_r:
    name: TA_r
    Fmax: 900
    l_opt: 0.06
    v_max: 12
    l_slack: 0.24
    joints:
      - {joint: ankle_r, arm: cos, r: 0.04, phi_max: 80, phi_ref: 110, rho: 0.7, action: -1,
         phi_zero: 90, phi_sign: -1}
set:
  run.duration: 0.5
  controllers.terms.sol_kf.kp: 1.3
  controllers.terms[muscle=TA_$leg].leg: r
add:
  push: {force: 50, angle_deg: 0, duration: 0.1, t: 0.2}
