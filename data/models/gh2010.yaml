# hillwalk — the Geyer & Herr 2010 reflex walker (complete model file).
#
# Source of the numbers: Geyer H, Herr H (2010) "A muscle-reflex model that encodes principles of legged
# mechanics produces human walking dynamics and muscle activities", IEEE TNSRE 18(3):263-273.  This
# file follows the published Simulink initialisation files (NMS_Model_MechInit.m,
# nms_model_ControlInit.m, H. Geyer, 2006; values collected in the shared gh2010/README.md), their
# exact expressions where they give one: K_P = 1/(30 deg) = 1.9098593 /rad, theta_ref = 6 deg,
# k_lean = 2/100*180/pi = 1.1459156 /rad, l_off,TA = 1 - 0.5 w = 0.72.  The paper's own parameter
# table differs in eight values; data/params/gh2010_paper.yaml sets them (docs/RESULTS.md compares the
# two walks).  Figures only; cite Geyer & Herr 2010.  Skeleton and muscles come from the two included
# files (GH2010 segments, 7 muscles per leg); this file adds the ground, the joint soft limits and the
# reflex controller.
#
# Angles: the controller works on generalised coordinates (q, rad, ccw +) and the HAT's world angle
# theta (ccw +, so a forward lean is theta < 0).  GH2010's trunk lean theta_GH = -theta; its reference
# lean 6 deg forward is theta_ref = -6 deg.  GH2010's knee angle phi23 = 180 deg + q_knee, so the
# over-extension threshold phi23 > 170 deg is q_knee > -10 deg, "extending" is dq_knee/dt > 0.
# Muscle sensors are normalised: force F/Fmax, length l_CE/l_opt.
name: gh2010
include: [skeleton7.yaml, gh2010_muscles.yaml]

ground: {law: gh2010, y: 0.0}        # k_y = m g / 0.01, v_y 0.03, k_x = m g / 0.1, mu 0.9 / 0.8
joint_limits: gh2010                 # ankle phi12 in [70, 130], knee phi23 < 175, hip phi34 < 230 deg

run:
  duration: 20.0
  fall_height: 0.7                   # m: hip (HAT base) below this ends the run as a fall
  output_dt: 0.001

# Tolerances by the convergence study in bench/bench_walk (docs/RESULTS.md): joint velocities and
# activations get looser absolute tolerances (1e-3 rad/s, 1e-5): the ankle velocities and activations
# were the step-limiting components; results agree with a 100x tighter run to ~1e-4.  Coordinates
# get 1e-6 (m, rad: rtol x 1 m or 1 rad): the ankle angle crosses zero ~100 times in 20 s, where a
# relative tolerance vanishes, and with atol 1e-8 it limited the step there (bench/bench_steps: 12 %
# fewer instructions, the ensemble's and the work-precision errors unchanged or smaller).
# BDF order at most 3 (same study): with orders 4-5 allowed CVODE spends ~half its steps
# there, yet the step count hardly responds to the tolerance (x10 looser: 5 % fewer steps, speed off
# by 11 %) - the high orders are stability-limited on this model.  With max_order 3, vs 100x tighter:
# speed 5.8e-4, step length 9.2e-5, COT 1.6e-5 relative (max_order 5: 1.5e-3, 2.0e-4, 6.2e-5); x3
# looser tolerances still agree to 1.7e-3 (max_order 5: 9.4e-3); and 6 % fewer RHS calls.
integrator: {solver: klu, rtol: 1.0e-6, atol: 1.0e-8, atol_q: 1.0e-6, atol_qd: 1.0e-3, atol_a: 1.0e-5, max_order: 3}

muscle_initial: {a: 0.01}

# Initial state: the published one (nms_model_ControlInit.m, from skeleton7.yaml): 1.3 m/s forward;
# left (stance) leg phi12/phi23/phi34 = 85/175/175 deg, right (swing) leg 90/175/140 deg; the floating
# base placed so that the left ball is at the origin with the left foot flat (the init file builds
# the HAT's position along the chain from the ball), which makes the thigh vertical and puts the HAT
# at 5 deg forward lean (theta = -5 deg) - 1 deg short of the posture reference theta_ref = 6 deg.
# The stance leg's rates are set so its foot starts at rest (run.stance_foot_at_rest).
# (Another start, 6 deg lean with the foot 2 mm into the ground, is the parameter set
# {initial.q.theta_deg: -6, run.ground_sink: 0.002}.)

legs:
  - {name: l, contra: r, heel: heel_l, ball: ball_l}
  - {name: r, contra: l, heel: heel_r, ball: ball_r}

# Stance follows ground contact; "ds" is the trailing leg of double support: from the other leg's
# touch-down until this leg's lift-off (GH2010 swing initiation).
state_machines:
  - name: leg
    per_leg: 1
    states: [swing, stance, ds]
    initial: {l: stance, r: swing}
    transitions:
      - {from: swing, to: stance, on: touchdown}
      - {from: stance, to: ds, on: contra_touchdown}
      - {from: ds, to: swing, on: liftoff}
      - {from: stance, to: swing, on: liftoff}

controllers:
  s_min: 0.01
  s_max: 1.0
  terms:
    # pre-stimulation S0 = 0.01 of every muscle in every state
    - {name: s0_sol, muscle: SOL_$leg, const: 0.01}
    - {name: s0_ta, muscle: TA_$leg, const: 0.01}
    - {name: s0_gas, muscle: GAS_$leg, const: 0.01}
    # ---- stance (and trailing double support) ----
    - {name: sol_kf, muscle: SOL_$leg, machine: leg, states: [stance, ds], force: SOL_$leg, kp: 1.2, delay: 0.020}
    - {name: ta_kl, muscle: TA_$leg, length: TA_$leg, kp: 1.1, x0: 0.72, gate: pos, delay: 0.020}
    - {name: ta_sol, muscle: TA_$leg, machine: leg, states: [stance, ds], force: SOL_$leg, kp: 0.4, gain: -1, delay: 0.020}
    - {name: gas_kf, muscle: GAS_$leg, machine: leg, states: [stance, ds], force: GAS_$leg, kp: 1.1, delay: 0.020}
    - {name: vas_s0, muscle: VAS_$leg, machine: leg, states: [stance], const: 0.08}
    - {name: vas_kf, muscle: VAS_$leg, machine: leg, states: [stance], force: VAS_$leg, kp: 1.2, delay: 0.010}
    - {name: vas_kphi, muscle: VAS_$leg, machine: leg, states: [stance], coord: knee_$leg, kp: 2.0, x0_deg: -10, gate: pos, vgate: pos, gain: -1, delay: 0.010}
    - {name: vas_swing, muscle: VAS_$leg, machine: leg, states: [swing, ds], const: 0.01}
    # HAT posture (PD on the trunk's world angle), scaled by the leg's share of body weight.  As
    # published (README; SCONE's port): S = 0.05 +/- [K_P (theta - theta_ref) + K_D dtheta], no
    # positive-part gate on the PD term (only the total stimulation is clamped to [0.01, 1]), and the PD
    # acts in stance only: in the trailing leg's double support that leg does swing initiation alone.
    # (An earlier reading gated the PD term positive and kept it on in double support; the trunk then
    # settled at 10.7 deg lean and the walker took fast short steps, 128 /min.)
    - {name: hip_s0, muscle: GLU_$leg, machine: leg, states: [stance, ds], const: 0.05}
    - {name: ham_s0, muscle: HAM_$leg, machine: leg, states: [stance, ds], const: 0.05}
    - {name: hfl_s0, muscle: HFL_$leg, machine: leg, states: [stance, ds], const: 0.05}
    - {name: glu_pd, muscle: GLU_$leg, machine: leg, states: [stance], body: hat, kp: -1.9098593171, kd: -0.2, x0_deg: -6, scale: load, delay: 0.005}
    - {name: ham_pd, muscle: HAM_$leg, machine: leg, states: [stance], body: hat, kp: -1.9098593171, kd: -0.2, x0_deg: -6, scale: load, delay: 0.005}
    - {name: hfl_pd, muscle: HFL_$leg, machine: leg, states: [stance], body: hat, kp: 1.9098593171, kd: 0.2, x0_deg: -6, scale: load, delay: 0.005}
    # swing initiation in trailing double support
    - {name: ds_hfl, muscle: HFL_$leg, machine: leg, states: [ds], const: 0.25}
    - {name: ds_glu, muscle: GLU_$leg, machine: leg, states: [ds], const: -0.25}
    # ---- swing ----
    - {name: hfl_sw0, muscle: HFL_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: hfl_kl, muscle: HFL_$leg, machine: leg, states: [swing], length: HFL_$leg, kp: 0.5, x0: 0.65, gate: pos, delay: 0.005}
    - {name: hfl_ham, muscle: HFL_$leg, machine: leg, states: [swing], length: HAM_$leg, kp: 4.0, x0: 0.85, gate: pos, gain: -1, delay: 0.005}
    - {name: hfl_lean, muscle: HFL_$leg, machine: leg, states: [swing], body: hat, kp: -1.1459155903, x0_deg: -6, latch: 1, delay: 0.005}
    - {name: ham_sw0, muscle: HAM_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: ham_kf, muscle: HAM_$leg, machine: leg, states: [swing], force: HAM_$leg, kp: 0.65, delay: 0.005}
    - {name: glu_sw0, muscle: GLU_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: glu_kf, muscle: GLU_$leg, machine: leg, states: [swing], force: GLU_$leg, kp: 0.5, delay: 0.005}
