# hillwalk — 7-segment, 9-DOF planar skeleton with Geyer & Herr 2010 segment values.
#
# Source of the numbers: Geyer H, Herr H (2010) IEEE TNSRE 18(3):263-273, segment parameters of the
# published Simulink model (BodyMechParams.m, as collected in the shared gh2010/README.md): total 80 kg,
#   foot  0.20 m heel-ball line, ankle on it 0.16 m from the ball, CG 0.14 m from the ball, 1.25 kg, 0.005 kg m2
#   shank 0.50 m, CG 0.30 m from the ankle, 3.5 kg, 0.05 kg m2
#   thigh 0.50 m, CG 0.30 m from the knee, 8.5 kg, 0.15 kg m2
#   HAT   0.80 m, CG 0.35 m above the hip, 53.5 kg, 3.0 kg m2
#
# Schema (read by core/body_load.c, hw_skeleton_from_doc; SI units; unknown keys in these sections are
# errors; other top-level sections belong to other modules and are ignored by the skeleton loader):
#   gravity: m/s2 along -y (optional, default 9.81)
#   bodies: list, the first entry is the floating base (keys name, mass, com, inertia only); every
#     other body: name, parent (an earlier body), joint [x, y] (m, in the parent's frame), joint_name,
#     sign (+1/-1, default +1), offset_deg (or offset in rad, default 0), mass (kg), com [x, y] (m, body
#     frame), inertia (kg m2 about the COM).  Clinical angle = sign * q + offset.
#   points: list of {name, body, r: [x, y]} (m, body frame).
#   initial: {q: {...}, qd: {...}} by coordinate name (x, y, theta and the joint names); values in
#     m, rad (m/s, rad/s), or degrees (deg/s) with the suffix _deg.  Missing coordinates are 0.
#     These are generalised coordinates (child rotation relative to parent), not clinical angles.
#
# Frames: world x forward, y up, angles counter-clockwise positive.  Each body frame has its origin at
# its joint (the HAT's at the hip); at q = 0 every frame is aligned with the world: the body stands
# straight, legs vertical, feet flat (heel-ball line horizontal through the ankle, GH2010's
# phi12 = 90 deg).  Clinical angles (ARCHITECTURE.md): hip flexion = +q_hip, knee flexion = -q_knee,
# ankle dorsiflexion = +q_ankle.
gravity: 9.81

bodies:
  - name: hat
    mass: 53.5
    com: [0.0, 0.35]
    inertia: 3.0
  - name: thigh_l
    parent: hat
    joint: [0.0, 0.0]
    joint_name: hip_l
    sign: 1
    offset_deg: 0
    mass: 8.5
    com: [0.0, -0.20]
    inertia: 0.15
  - name: shank_l
    parent: thigh_l
    joint: [0.0, -0.50]
    joint_name: knee_l
    sign: -1
    offset_deg: 0
    mass: 3.5
    com: [0.0, -0.20]
    inertia: 0.05
  - name: foot_l
    parent: shank_l
    joint: [0.0, -0.50]
    joint_name: ankle_l
    sign: 1
    offset_deg: 0
    mass: 1.25
    com: [0.02, 0.0]
    inertia: 0.005
  - name: thigh_r
    parent: hat
    joint: [0.0, 0.0]
    joint_name: hip_r
    sign: 1
    offset_deg: 0
    mass: 8.5
    com: [0.0, -0.20]
    inertia: 0.15
  - name: shank_r
    parent: thigh_r
    joint: [0.0, -0.50]
    joint_name: knee_r
    sign: -1
    offset_deg: 0
    mass: 3.5
    com: [0.0, -0.20]
    inertia: 0.05
  - name: foot_r
    parent: shank_r
    joint: [0.0, -0.50]
    joint_name: ankle_r
    sign: 1
    offset_deg: 0
    mass: 1.25
    com: [0.02, 0.0]
    inertia: 0.005

points:
  - {name: hat_top, body: hat, r: [0.0, 0.80]}
  - {name: hip_l, body: thigh_l, r: [0.0, 0.0]}
  - {name: knee_l, body: shank_l, r: [0.0, 0.0]}
  - {name: ankle_l, body: foot_l, r: [0.0, 0.0]}
  - {name: heel_l, body: foot_l, r: [-0.04, 0.0]}
  - {name: ball_l, body: foot_l, r: [0.16, 0.0]}
  - {name: hip_r, body: thigh_r, r: [0.0, 0.0]}
  - {name: knee_r, body: shank_r, r: [0.0, 0.0]}
  - {name: ankle_r, body: foot_r, r: [0.0, 0.0]}
  - {name: heel_r, body: foot_r, r: [-0.04, 0.0]}
  - {name: ball_r, body: foot_r, r: [0.16, 0.0]}

# GH2010 initial state in the project convention: left (stance) leg phi12/phi23/phi34 = 85/175/175 deg
# -> 5 deg dorsiflexion, 5 deg knee flexion, 5 deg hip flexion; right (swing) leg 90/175/140 deg ->
# 0 deg, 5 deg knee flexion, 40 deg hip flexion; forward speed 1.3 m/s.  GH2010 does not state the
# trunk angle: 5 deg forward lean (theta = -5 deg) is chosen so that the left foot is flat; y puts the
# left heel and ball on the ground: y = 0.5 + 0.5 cos(5 deg) = 0.998097 m.
initial:
  q:
    x: 0.0
    y: 0.998097
    theta_deg: -5
    hip_l_deg: 5
    knee_l_deg: -5
    ankle_l_deg: 5
    hip_r_deg: 40
    knee_r_deg: -5
    ankle_r_deg: 0
  qd:
    x: 1.3
