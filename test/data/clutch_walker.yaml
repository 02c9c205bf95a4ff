# hillwalk test model: the GH2010 walker (data/models/gh2010.yaml, copied; only the marked lines
# differ) with one monoarticular knee clutch per leg (test/data/clutch_secs.yaml).  The clutch is
# engaged on entering stance (touchdown): the stance knee flexes (loading response), stretching it
# and storing energy, and extends again, so the clutch releases itself when its stretch returns to
# zero (root-found, direction falling).  Used by test/test_robust.c (clutch scenario); 2 s suffice.
name: gh2010_knee_clutch
include: [../../data/models/skeleton7.yaml, ../../data/models/gh2010_muscles.yaml, clutch_secs.yaml]   # changed

ground: {law: gh2010, y: 0.0}        # k_y = m g / 0.01, v_y 0.03, k_x = m g / 0.1, mu 0.9 / 0.8
joint_limits: gh2010                 # ankle phi12 in [70, 130], knee phi23 < 175, hip phi34 < 230 deg

run:
  duration: 2.0                      # changed
  fall_height: 0.7                   # m: hip (HAT base) below this ends the run as a fall
  output_dt: 0.001
  ground_sink: 0.002                 # m: stance foot starts 2 mm into the ground (in contact)

# Tolerances by the convergence study in bench/bench_walk (docs/RESULTS.md): joint velocities and
# activations get looser absolute tolerances (1e-3 rad/s, 1e-5): the ankle velocities and activations
# were the step-limiting components; results agree with a 100x tighter run to ~1e-4.
integrator: {solver: klu, rtol: 1.0e-6, atol: 1.0e-8, atol_qd: 1.0e-3, atol_a: 1.0e-5, max_order: 3}

muscle_initial: {a: 0.01}

# Initial state: GH2010's joint angles and speed (skeleton7.yaml) with the HAT at 6 deg forward lean
# (theta = -6 deg, the stance foot 1 deg toe-down), not the published 5 deg of data/models/gh2010.yaml:
# test_robust's clutch scenario runs from this start (and run.ground_sink 2 mm).  The stance leg's rates are set so its foot
# starts at rest (run.stance_foot_at_rest).
initial:
  q: {theta_deg: -6}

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
    entry:                                                   # added
      - {state: stance, engage: knee_clutch_$leg}            # added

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
    - {name: glu_pd, muscle: GLU_$leg, machine: leg, states: [stance], body: hat, kp: -1.909, kd: -0.2, x0: -0.1047, scale: load, delay: 0.005}
    - {name: ham_pd, muscle: HAM_$leg, machine: leg, states: [stance], body: hat, kp: -1.909, kd: -0.2, x0: -0.1047, scale: load, delay: 0.005}
    - {name: hfl_pd, muscle: HFL_$leg, machine: leg, states: [stance], body: hat, kp: 1.909, kd: 0.2, x0: -0.1047, scale: load, delay: 0.005}
    # swing initiation in trailing double support
    - {name: ds_hfl, muscle: HFL_$leg, machine: leg, states: [ds], const: 0.25}
    - {name: ds_glu, muscle: GLU_$leg, machine: leg, states: [ds], const: -0.25}
    # ---- swing ----
    - {name: hfl_sw0, muscle: HFL_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: hfl_kl, muscle: HFL_$leg, machine: leg, states: [swing], length: HFL_$leg, kp: 0.5, x0: 0.65, gate: pos, delay: 0.005}
    - {name: hfl_ham, muscle: HFL_$leg, machine: leg, states: [swing], length: HAM_$leg, kp: 4.0, x0: 0.85, gate: pos, gain: -1, delay: 0.005}
    - {name: hfl_lean, muscle: HFL_$leg, machine: leg, states: [swing], body: hat, kp: -1.15, x0: -0.1047, latch: 1, delay: 0.005}
    - {name: ham_sw0, muscle: HAM_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: ham_kf, muscle: HAM_$leg, machine: leg, states: [swing], force: HAM_$leg, kp: 0.65, delay: 0.005}
    - {name: glu_sw0, muscle: GLU_$leg, machine: leg, states: [swing], const: 0.01}
    - {name: glu_kf, muscle: GLU_$leg, machine: leg, states: [swing], force: GLU_$leg, kp: 0.5, delay: 0.005}
