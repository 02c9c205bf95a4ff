# hillwalk — the Endo (2012) transtibial amputee as a forward walker: the Chapter 3 walker
# (data/models/endo2012_walker.yaml, participant 1) with the right leg's ankle units replaced by a
# powered ankle prosthesis and its knee's ankle–knee posterior clutch by the artificial
# gastrocnemius (AG).  This forward simulation is NOT in the thesis: the thesis fits the amputee's
# knee and hip kinematically (Appendix C.1, data/models/endo2012_amputee.yaml) and tests the
# prosthesis on one person (C.3); the project's spec (§6.6) proposes this walker to contrast AG off
# and on.  Everything else is endo2012_walker.yaml's, copied: the left (intact) leg, the hips, the
# right knee's KE, KF, KHA, KHP clutches, the segments (the intact leg's masses: the thesis gives
# none for the prosthesis), contact, limits and the state machines.  test_amputee_walker holds the
# shared parts equal to endo2012_walker.yaml's, so a retune there fails until it is copied here.
#
# Right leg, changed (spec §6.4, §6.6; thesis Fig. C-4, @146015–147529):
#   - removed: the AP muscle, its Achilles junction, the AD clutch, the AKP clutch and the ankle
#     swing PD (the machines' actions and terms on them carry `leg: l`);
#   - added: the prosthesis controller (prosthesis/prosthesis.h), sampled at 1 kHz by the
#     integrator (zero-order hold): ankle torque = AD spring emulation from HS + a virtual AP (the
#     walker's AP: same Hill law, series spring and Achilles in series, arm, reference angle) with
#     the Eq. 3.5 reflex from FF (the same gains, thresholds and delay) + the swing PD from TO; its
#     clutch command drives AG_r;
#   - AG_r: a monoarticular knee flexor clutch, 120 N·m/rad (@145362), engaged by the controller at
#     the maximum stance knee flexion, released when the knee returns to that angle (zero stretch).
# With these values it walks 20 s with the AG off (`prosthesis.params.ag_on: 0`) and falls with it
# on; data/params/endo2012_amputee_optimal.yaml (data/studies/endo2012_amputee.yaml) retunes the
# prosthesis and the AG spring so that it walks with the AG on (docs/RESULTS.md, Appendix C).
name: endo2012_amputee_walker

anthropometry: {scaling: dempster, mass: 81.9, leg_length: 0.99}

ground: {law: gh2010, y: 0.0}        # k_y = M g / 0.01, v_y 0.03, k_x = M g / 0.1, mu 0.9 / 0.8

run:
  duration: 20.0
  fall_height: 0.495                 # m: 0.5 L (spec §4.7)
  output_dt: 0.001
  ground_sink: 0.002                 # m: the stance foot starts in contact, as GH2010's

integrator: {solver: klu, rtol: 1.0e-6, atol: 1.0e-8, atol_qd: 1.0e-3, atol_a: 1.0e-5, max_order: 3}

# Hill muscles (Eq. 3.1–3.4; Table 3.1: N = 1.8, K = 5, w = 0.56, c = ln 0.05), linear series
# elasticity (@77367).  AP = ankle plantar flexor (GH2010 SOL: Fmax 4000 N, l_opt 0.04 m, v_max 6
# l_opt/s), HF = hip flexor (GH2010 HFL), HE = hip extensor (GH2010 GLU).  Constant moment arms
# (rho = 1: dl = r·dθ, energy-consistent).  AP's series element ends at the Achilles junction; its
# slack length is GH2010's SOL l_slack 0.26 m × L minus the Achilles rest length 0.2237 m.
# Reference angles (CE at l_opt, springs slack): AP 10 deg plantarflexion, HF hip 0 deg, HE hip 30
# deg flexion (GH2010 phi_ref 80, 180, 150 deg).
muscles:
  metabolics: minetti
  defaults: {w: 0.56, N: 1.8, K: 5, series: linear, tau: 0.01, a_pre: 0.01,
             torque_arm: consistent}
  list:
    - {name: AP_l, Fmax: 5663.2, l_opt: 0.021848, v_max: 6, l_slack: 0.0337, k_se: 278180,
       joints: [{joint: ankle_l, arm: const, r: 0.0495, phi_ref: -10, action: -1}]}
    - {name: HF_l, Fmax: 4000, l_opt: 0.11, v_max: 12, l_slack: 0.099, k_se: 745670,
       joints: [{joint: hip_l, arm: const, r: 0.099, phi_ref: 0, action: 1, rho: 0.5}]}
    - {name: HF_r, Fmax: 4000, l_opt: 0.11, v_max: 12, l_slack: 0.099, k_se: 745670,
       joints: [{joint: hip_r, arm: const, r: 0.099, phi_ref: 0, action: 1, rho: 0.5}]}
    - {name: HE_l, Fmax: 7800, l_opt: 0.11, v_max: 12, l_slack: 0.1287, k_se: 942710,
       joints: [{joint: hip_l, arm: const, r: 0.099, phi_ref: 30, action: -1, rho: 0.5}]}
    - {name: HE_r, Fmax: 7800, l_opt: 0.11, v_max: 12, l_slack: 0.1287, k_se: 942710,
       joints: [{joint: hip_r, arm: const, r: 0.099, phi_ref: 30, action: -1, rho: 0.5}]}

# Achilles junction (§1.7): k_A = Y·CSA/l (Eq. 2.4) with Y 1.2 GPa, CSA 46 mm² × M/71.3 kg, l 0.20 m
# × H/1.67 m (Magnusson 2003, the thesis's ref. [36]) = 283 kN/m, rest length 0.224 m for p1; it
# carries the AP series spring and the ankle–knee posterior clutch.
achilles:
  - {name: achilles_l, ankle: ankle_l, arm: 0.0495, participant: {mass: 81.9, height: 1.868},
     muscle: AP_l, muscle_mode: ce, ref_angle_deg: -10, sec: AKP_l}

# Six series-elastic clutches per leg (§2.1.2): pull-only springs engaged by the state machines at
# the current angles, released when their stretch returns to zero.  Signed arms (muscle/sec.h): +
# means increasing the clinical angle stretches the unit.  Stiffnesses: Chapter 2 fit of p1.
secs:
  - {name: AD_l, joint: ankle_l, sign: -1, stiffness: 51.107}      # ankle dorsiflexor (TA)
  - {name: KE_l, joint: knee_l, sign: 1, stiffness: 248.13}        # knee extensor (VAS)
  - {name: KE_r, joint: knee_r, sign: 1, stiffness: 248.13}
  - {name: KF_l, joint: knee_l, sign: -1, stiffness: 283.4}       # knee flexor (BFsh)
  - {name: KF_r, joint: knee_r, sign: -1, stiffness: 283.4}
  - {name: AKP_l, arms: {ankle_l: 0.0495, knee_l: -0.0495}, stiffness: 5031.7}   # GAS, via the junction
  - {name: AG_r, joint: knee_r, sign: -1, stiffness: 120}                  # artificial gastrocnemius
  - {name: KHA_l, arms: {knee_l: 0.0495, hip_l: -0.0495}, stiffness: 8443.3}      # knee–hip anterior (RF)
  - {name: KHA_r, arms: {knee_r: 0.0495, hip_r: -0.0495}, stiffness: 8443.3}
  - {name: KHP_l, arms: {knee_l: -0.0495, hip_l: 0.0792}, stiffness: 280480}     # knee–hip posterior (HAM)
  - {name: KHP_r, arms: {knee_r: -0.0495, hip_r: 0.0792}, stiffness: 280480}

# Hip ligament (§1.8): a flexion torque once the hip extends past theta_lig.
ligaments:
  - {name: lig_l, joint: hip_l, angle_deg: -19.657, side: below, stiffness: 195.63}
  - {name: lig_r, joint: hip_r, angle_deg: -19.657, side: below, stiffness: 195.63}

# GH2010 soft limits (0.3 N·m/deg, 1 deg/s): ankle dorsiflexion in [-40, 20] deg, knee flexion > 5
# deg, hip flexion > -50 deg.
joint_limits:
  list:
    - {joint: ankle_l, min_deg: -40, max_deg: 20}
    - {joint: knee_l, min_deg: 5}
    - {joint: hip_l, min_deg: -50}
    - {joint: ankle_r, min_deg: -40, max_deg: 20}
    - {joint: knee_r, min_deg: 5}
    - {joint: hip_r, min_deg: -50}

legs:
  - {name: l, contra: r, heel: heel_l, ball: ball_l}
  - {name: r, contra: l, heel: heel_r, ball: ball_r}

# State machines (Fig. 3-4, §3.1.6).  `leg` (first) is bookkeeping for the gait measures (swing,
# stance, trailing double support, as GH2010's); the thesis's three follow.  Event definitions
# (spec §2.5): HS = touchdown (first point down), FF = flat_foot (second point down), TO = liftoff.
state_machines:
  - name: leg
    states: [swing, stance, ds]
    initial: {l: stance, r: swing}
    transitions:
      - {from: swing, to: stance, on: touchdown}
      - {from: stance, to: ds, on: contra_touchdown}
      - {from: ds, to: swing, on: liftoff}
      - {from: stance, to: swing, on: liftoff}
  # Ankle: 1 HS→FF (AD clutch engaged at HS), 2 FF→TO (AP reflex on), 3 TO→HS (ankle PD).
  - name: ankle
    states: [a1, a2, a3]
    initial: {l: a2, r: a3}
    transitions:
      - {from: a3, to: a1, on: touchdown}
      - {from: a1, to: a2, on: flat_foot}
      - {from: a3, to: a2, on: flat_foot}
      - {from: a1, to: a3, on: liftoff}
      - {from: a2, to: a3, on: liftoff}
    entry:
      - {state: a1, engage: AD_$leg, leg: l}
  # Knee: 1 from max swing extension (KE engaged; k1pre before HS, k1 after), 2 from max stance
  # flexion (AKP), 3 from TO (KHA), 4 once flexion falls to theta_k after the max swing flexion
  # (KHP, KF).  k3b arms the theta_k crossing at the max swing flexion and leaves at once if the
  # knee is already below theta_k.  Robustness (spec §2.5): HS forces state 1 from 3 or 4, TO
  # forces 3 from 1 or 2; a clutch still engaged and stretched ignores an engage command.
  - name: knee
    states: [k1pre, k1, k2, k3, k3b, k4]
    initial: {l: k2, r: k4}
    transitions:
      - {from: k4, to: k1pre, on: q_max, coord: knee_$leg}
      - {from: k1pre, to: k1, on: touchdown}
      - {from: k3, to: k1, on: touchdown}
      - {from: k3b, to: k1, on: touchdown}
      - {from: k4, to: k1, on: touchdown}
      - {from: k1, to: k2, on: q_min, coord: knee_$leg}
      - {from: k1pre, to: k3, on: liftoff}
      - {from: k1, to: k3, on: liftoff}
      - {from: k2, to: k3, on: liftoff}
      - {from: k3, to: k3b, on: q_min, coord: knee_$leg}
      - {name: theta_k, from: k3b, to: k4, on: entered, state: k3b, coord: knee_$leg,
         ref_deg: -27.496, guard: above}
      - {name: theta_k, from: k3b, to: k4, on: q_up, coord: knee_$leg, ref_deg: -27.496}
    entry:
      - {state: k1pre, engage: KE_$leg}
      - {state: k1, engage: KE_$leg}
      - {state: k2, engage: AKP_$leg, leg: l}
      - {state: k3, engage: KHA_$leg}
      - {state: k4, engage: KHP_$leg}
      - {state: k4, engage: KF_$leg}
  # Hip: 1 FF→TO (HAT PD), 2 TO→FF (thigh PD: reference 1 until the knee's max swing extension,
  # reference 2 after it, @85449).
  - name: hip
    states: [h1, h2a, h2b]
    initial: {l: h1, r: h2a}
    transitions:
      - {from: any, to: h1, on: flat_foot}
      - {from: h1, to: h2a, on: liftoff}
      - {from: h2a, to: h2b, on: entered, machine: knee, state: k1pre}

controllers:
  s_min: 0.01
  s_max: 1.0
  terms:
    # pre-stimulation S0 (Eq. 3.4's prestim, 0.01; hip 0.05 in stance as GH2010)
    - {name: s0_ap, muscle: AP_$leg, leg: l, const: 0.01}
    - {name: s0_hip, muscle: HF_$leg, machine: hip, states: [h1], const: 0.05}
    - {name: s0_hip, muscle: HE_$leg, machine: hip, states: [h1], const: 0.05}
    - {name: s0_hip_swing, muscle: HF_$leg, machine: hip, states: [h2a, h2b], const: 0.01}
    - {name: s0_hip_swing, muscle: HE_$leg, machine: hip, states: [h2a, h2b], const: 0.01}
    # AP reflex, Eq. 3.5, ankle state 2 only: G·x(t − Δt)·u(x − x0) of the normalised force,
    # length and shortening velocity (v̂ > 0 while shortening, Fig. 3-13)
    - {name: ap_f, muscle: AP_$leg, leg: l, machine: ankle, states: [a2], form: gated, force: AP_$leg,
       kp: 1.6775, x0: 0.17882, delay: 0.029911}
    - {name: ap_l, muscle: AP_$leg, leg: l, machine: ankle, states: [a2], form: gated, length: AP_$leg,
       kp: 1.5542, x0: 0.97956, delay: 0.029911}
    - {name: ap_v, muscle: AP_$leg, leg: l, machine: ankle, states: [a2], form: gated, velocity: AP_$leg,
       negate: 1, kp: 1.6489, x0: 0.0, delay: 0.029911}
    # HAT PD in hip state 1, Eq. 3.7–3.8: S = G_p1 (θ_HAT − θ̂) + G_d1 θ̇_HAT with the forward lean
    # positive, i.e. −[kp (θ − x0) + kd θ̇] in the ccw world angle; HE takes its positive part, HF
    # its negative part (the same named gains on both)
    - {name: hat_pd, muscle: HE_$leg, machine: hip, states: [h1], body: hat, kp: 4.1041, kd: 0.69342,
       x0_deg: -4.4454, gate: neg, gain: -1, scale: load, delay: 0.005}
    - {name: hat_pd, muscle: HF_$leg, machine: hip, states: [h1], body: hat, kp: 4.1041, kd: 0.69342,
       x0_deg: -4.4454, gate: pos, scale: load, delay: 0.005}
    # thigh PD in hip state 2, Eq. 3.9–3.11: S = G_p2 (θ̂_thigh − θ_thigh) − G_d2 θ̇_thigh; HF its
    # positive part, HE its negative part; reference θ̂_thigh1 (h2a) then θ̂_thigh2 (h2b)
    - {name: thigh_pd1, muscle: HF_$leg, machine: hip, states: [h2a], body: thigh_$leg, kp: 1.2582,
       kd: 0.048562, x0_deg: 42.598, gate: neg, gain: -1, delay: 0.005}
    - {name: thigh_pd1, muscle: HE_$leg, machine: hip, states: [h2a], body: thigh_$leg, kp: 1.2582,
       kd: 0.048562, x0_deg: 42.598, gate: pos, delay: 0.005}
    - {name: thigh_pd2, muscle: HF_$leg, machine: hip, states: [h2b], body: thigh_$leg, kp: 1.2582,
       kd: 0.048562, x0_deg: 33.65, gate: neg, gain: -1, delay: 0.005}
    - {name: thigh_pd2, muscle: HE_$leg, machine: hip, states: [h2b], body: thigh_$leg, kp: 1.2582,
       kd: 0.048562, x0_deg: 33.65, gate: pos, delay: 0.005}
    # ankle swing PD (ankle state 3): an ideal, metabolically free joint torque to θ̂_a = 0 (spec
    # §1.9: no actuator of the model can dorsiflex), k_p 5 N·m/rad, k_d 0.3 N·m·s/rad
    - {name: ankle_pd, torque: ankle_$leg, leg: l, machine: ankle, states: [a3], coord: ankle_$leg,
       kp: -30.0, kd: -1.0, x0: 0.0}

# The prosthesis (model/walker_prosthesis.c; every parameter in prosthesis/prosthesis.h).  Its
# virtual AP is the intact AP above with its series spring and the Achilles (k_A = Y·CSA/l = 283 428
# N/m, rest 0.2237 m for participant 1) as one spring; the AD spring is AD_l's stiffness, the swing
# PD ankle_pd's gains.  Contact switches: the right heel and ball points at or below the ground.
prosthesis:
  leg: r
  ankle: ankle_r
  knee: knee_r
  clutch: AG_r
  params: {dt: 0.001, fmax: 5663.2, l_opt: 0.021848, v_max: 6, n_ecc: 1.8, k_hill: 5, w: 0.56, tau: 0.01,
           k_se: 278180, l_slack: 0.0337, k_tendon: 283428, l_tendon: 0.2237, arm: 0.0495,
           theta_ref: -0.17453292519943295, s0: 0.01, s_min: 0.01, s_max: 1.0,
           g_f: 1.6775, f0: 0.17882, g_l: 1.5542, l0: 0.97956, g_v: 1.6489, v0: 0.0, delay: 0.029911,
           k_ad: 51.107, kp: 30.0, kd: 1.0, theta_pd: 0.0, k_ag: 120, t_bounce: 0.01}
