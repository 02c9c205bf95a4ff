# hillwalk — GH2010 joint soft limits, a `joint_limits:` fragment (read by muscle/sec_load.c,
# hw_secs_from_doc; schema in that file's header comment).
#
# Source of the numbers: Geyer H, Herr H (2010) IEEE TNSRE 18(3):263-273, the published Simulink
# initialisation files as collected in the shared gh2010/README.md: ankle phi12 in [70, 130] deg,
# knee phi23 < 175 deg, hip phi34 < 230 deg; stiffness 0.3 N m/deg; maximum relaxation speed 1 deg/s
# (torque = spring x (1 + rate/relaxation speed), only resisting).  Converted to the project's
# clinical angles: ankle dorsiflexion = 90 - phi12 in [-40, 20] deg, knee flexion = 180 - phi23 > 5
# deg, hip flexion = 180 - phi34 > -50 deg.  Figures only; cite Geyer & Herr 2010.
joint_limits:
  defaults: {stiffness_per_deg: 0.3, relax_speed_deg: 1}
  list:
    - {joint: ankle_l, min_deg: -40, max_deg: 20}
    - {joint: knee_l, min_deg: 5}
    - {joint: hip_l, min_deg: -50}
    - {joint: ankle_r, min_deg: -40, max_deg: 20}
    - {joint: knee_r, min_deg: 5}
    - {joint: hip_r, min_deg: -50}
