# Knee clutches of test/data/clutch_walker.yaml (muscle/sec.h schema): rotary, flexion stretches them
# (sign +1), 40 N*m/rad: about 10 N*m at 15 deg of stance flexion, a small fraction of the stance
# knee moment, so the walker keeps walking.
secs:
  - {name: knee_clutch_l, joint: knee_l, sign: 1, stiffness: 40}
  - {name: knee_clutch_r, joint: knee_r, sign: 1, stiffness: 40}
