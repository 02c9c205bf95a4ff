# hillwalk — Geyer & Herr 2010 muscles (7 per leg), a `muscles:` fragment for data/models/gh2010.yaml.
#
# Source of the numbers: Geyer H, Herr H (2010) IEEE TNSRE 18(3):263-273, the published Simulink
# initialisation files (BodyMechParams.m) as collected in the shared gh2010/README.md (cross-checked
# there against the SCONE port).  Figures only; cite Geyer & Herr 2010.  Slow-twitch fractions: same
# README (metabolics only).
#
# Schema of the `muscles:` section (read by muscle/muscle_load.c, hw_muscles_from_doc; unknown keys are
# errors with file:line; SI units unless stated):
#   metabolics: minetti | umberger | bhargava       (optional, default minetti; ARCHITECTURE.md)
#   defaults: {...}    any muscle key except name/joints, used where a muscle does not set it
#   list: sequence of muscles, each
#     name          unique name (referred to by controllers)
#     Fmax          N, > 0                      l_opt    m, > 0 (CE optimal length)
#     v_max         l_opt/s, > 0 (magnitude of the maximum shortening speed)
#     l_slack       m, > 0 (SE slack length)
#     w, c, N, K    f_l width (0.56), f_l shape (ln 0.05), eccentric f_v plateau (1.5), Hill curvature (5)
#     series        quadratic (GH2010, eps_ref, default) | linear (Endo 2012, needs k_se N/m > 0)
#     eps_ref       SE strain at F = Fmax (0.04)          k_se   N/m (linear series only)
#     pe, be        1/0: parallel / buffer elasticity on (default 1)
#     tau           s, excitation-contraction time constant (0.01)
#     s_min, s_max  stimulation clamp (0.01, 1)            a_pre  pre-stimulation / initial activation (0.01)
#     slow_twitch   fraction 0..1 (metabolics)             mass   kg (0 = from Fmax, l_opt; metabolics)
#     torque_arm    consistent (tau = -F dl/dphi, includes rho; energy exact) |
#                   gh2010 (tau = r cos(phi - phi_max) F, as the Simulink model; not energy consistent)
#     joints: 1..3 entries {joint, arm, r, phi_max, phi_ref, rho, action, phi_zero, phi_sign}:
#       joint     skeleton joint name (hip_l, knee_l, ankle_l, ...)
#       arm       const (dl = -action rho r (phi - phi_ref)) | cos (GH2010:
#                 dl = -action rho r [sin(phi - phi_max) - sin(phi_ref - phi_max)], arm r cos(phi - phi_max))
#       r m > 0; phi_max, phi_ref in degrees; rho > 0 (default 1)
#       action    +1: the muscle drives phi up (lengthens as phi goes down); -1: drives phi down
#       phi_zero (deg), phi_sign (+-1): the angle frame, phi = phi_zero + phi_sign * clinical angle
#                 (default 0, +1: clinical angles).  GH2010 internal angles are used here:
#                 ankle phi12 = 90 - dorsiflexion, knee phi23 = 180 - flexion, hip phi34 = 180 - flexion.
#   At phi = phi_ref for every spanned joint the MTU length is l_opt + l_slack.
#
# Actions in GH2010 internal angles: SOL, GAS plantarflex (+phi12); TA dorsiflexes (-phi12); VAS extends
# the knee (+phi23), GAS and HAM flex it (-phi23); GLU and HAM extend the hip (+phi34), HFL flexes it.
# torque_arm: gh2010 reproduces the published walker; change to consistent for exact energy audits.
muscles:
  metabolics: minetti
  defaults: {w: 0.56, N: 1.5, K: 5, series: quadratic, eps_ref: 0.04, tau: 0.01,
             a_pre: 0.01, torque_arm: gh2010}
  list:
    - name: SOL_l
      Fmax: 4000
      l_opt: 0.04
      v_max: 6
      l_slack: 0.26
      slow_twitch: 0.89
      joints:
        - {joint: ankle_l, arm: cos, r: 0.05, phi_max: 110, phi_ref: 80, rho: 0.5, action: 1,
           phi_zero: 90, phi_sign: -1}
    - name: TA_l
      Fmax: 800
      l_opt: 0.06
      v_max: 12
      l_slack: 0.24
      slow_twitch: 0.734
      joints:
        - {joint: ankle_l, arm: cos, r: 0.04, phi_max: 80, phi_ref: 110, rho: 0.7, action: -1,
           phi_zero: 90, phi_sign: -1}
    - name: GAS_l
      Fmax: 1500
      l_opt: 0.05
      v_max: 12
      l_slack: 0.4
      slow_twitch: 0.51
      joints:
        - {joint: ankle_l, arm: cos, r: 0.05, phi_max: 110, phi_ref: 80, rho: 0.7, action: 1,
           phi_zero: 90, phi_sign: -1}
        - {joint: knee_l, arm: cos, r: 0.05, phi_max: 140, phi_ref: 165, rho: 0.7, action: -1,
           phi_zero: 180, phi_sign: -1}
    - name: VAS_l
      Fmax: 6000
      l_opt: 0.08
      v_max: 12
      l_slack: 0.23
      slow_twitch: 0.437
      joints:
        - {joint: knee_l, arm: cos, r: 0.06, phi_max: 165, phi_ref: 125, rho: 0.7, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: HAM_l
      Fmax: 3000
      l_opt: 0.1
      v_max: 12
      l_slack: 0.31
      slow_twitch: 0.354
      joints:
        - {joint: knee_l, arm: cos, r: 0.05, phi_max: 180, phi_ref: 180, rho: 0.7, action: -1,
           phi_zero: 180, phi_sign: -1}
        - {joint: hip_l, arm: const, r: 0.08, phi_ref: 155, rho: 0.7, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: GLU_l
      Fmax: 1500
      l_opt: 0.11
      v_max: 12
      l_slack: 0.13
      slow_twitch: 0.524
      joints:
        - {joint: hip_l, arm: const, r: 0.1, phi_ref: 150, rho: 0.5, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: HFL_l
      Fmax: 2000
      l_opt: 0.11
      v_max: 12
      l_slack: 0.1
      slow_twitch: 0.492
      joints:
        - {joint: hip_l, arm: const, r: 0.1, phi_ref: 180, rho: 0.5, action: -1,
           phi_zero: 180, phi_sign: -1}
    - name: SOL_r
      Fmax: 4000
      l_opt: 0.04
      v_max: 6
      l_slack: 0.26
      slow_twitch: 0.89
      joints:
        - {joint: ankle_r, arm: cos, r: 0.05, phi_max: 110, phi_ref: 80, rho: 0.5, action: 1,
           phi_zero: 90, phi_sign: -1}
    - name: TA_r
      Fmax: 800
      l_opt: 0.06
      v_max: 12
      l_slack: 0.24
      slow_twitch: 0.734
      joints:
        - {joint: ankle_r, arm: cos, r: 0.04, phi_max: 80, phi_ref: 110, rho: 0.7, action: -1,
           phi_zero: 90, phi_sign: -1}
    - name: GAS_r
      Fmax: 1500
      l_opt: 0.05
      v_max: 12
      l_slack: 0.4
      slow_twitch: 0.51
      joints:
        - {joint: ankle_r, arm: cos, r: 0.05, phi_max: 110, phi_ref: 80, rho: 0.7, action: 1,
           phi_zero: 90, phi_sign: -1}
        - {joint: knee_r, arm: cos, r: 0.05, phi_max: 140, phi_ref: 165, rho: 0.7, action: -1,
           phi_zero: 180, phi_sign: -1}
    - name: VAS_r
      Fmax: 6000
      l_opt: 0.08
      v_max: 12
      l_slack: 0.23
      slow_twitch: 0.437
      joints:
        - {joint: knee_r, arm: cos, r: 0.06, phi_max: 165, phi_ref: 125, rho: 0.7, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: HAM_r
      Fmax: 3000
      l_opt: 0.1
      v_max: 12
      l_slack: 0.31
      slow_twitch: 0.354
      joints:
        - {joint: knee_r, arm: cos, r: 0.05, phi_max: 180, phi_ref: 180, rho: 0.7, action: -1,
           phi_zero: 180, phi_sign: -1}
        - {joint: hip_r, arm: const, r: 0.08, phi_ref: 155, rho: 0.7, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: GLU_r
      Fmax: 1500
      l_opt: 0.11
      v_max: 12
      l_slack: 0.13
      slow_twitch: 0.524
      joints:
        - {joint: hip_r, arm: const, r: 0.1, phi_ref: 150, rho: 0.5, action: 1,
           phi_zero: 180, phi_sign: -1}
    - name: HFL_r
      Fmax: 2000
      l_opt: 0.11
      v_max: 12
      l_slack: 0.1
      slow_twitch: 0.492
      joints:
        - {joint: hip_r, arm: const, r: 0.1, phi_ref: 180, rho: 0.5, action: -1,
           phi_zero: 180, phi_sign: -1}
