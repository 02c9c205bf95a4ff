# hillwalk — the Endo (2012) thesis Chapter 3 forward-dynamics walker, participant 1, as data.
#
# Source: K. Endo, "A Model of Muscle-Tendon Function in Human Walking", PhD thesis, MIT 2012, §3.1
# (topology, Eq. 3.1–3.11, Fig. 3-4), read with the project's spec of the chapter (every choice
# below where the thesis is silent follows that spec's recommendation unless said otherwise; byte
# offsets @N cite the thesis text file).  The thesis prints no segment, moment-arm, muscle (other
# than Fmax_AP, l_opt_AP), contact, limit or initial-state values: they come from Geyer & Herr 2010
# (the thesis's ref. [21], "the remaining parameters ... from the literature", @82547) and from the
# project's Chapter 2 model (data/models/endo2012_clamped.yaml), scaled to participant 1.
#
# Participant 1 (Table A.1): M = 81.9 kg, leg length L = 0.99 m, height H = L/0.530 = 1.868 m.
# Lengths and moment arms from GH2010's 1.0 m leg are scaled by L/1.0 (arms 0.05 m -> 0.0495 m).
#
# The 27 free parameters of the optimisation (spec §3) start at a walker: the values below are
# data/params/endo2012_p1_walker.yaml (its header gives the continuation that found it, from the
# spec-reading walker in 1–2° steps of the AP reference; it walks 20 s at 1.224 m/s, R 0.865, COT
# 0.387).  The spec reading's start values (data/models/endo2012_walker_spec_ap.yaml) were found by
# an exploratory study from the spec's own starts:
#   hillwalk optimize --study data/studies/endo2012_ch3.yaml --pop 40 --generations 70 --seed 2
# (generation 13, index 12, rounded to 5 digits).  The spec's starts (participant 1's Chapter 2
# clutch fit, AP 4000 N / 0.04 m / 251 120 N/m from Table 3.9, GH2010's reflex gains and
# references) fall within 1.2 s on every variant of this model tried; they were: AD 38.91, KE 201.6,
# KF 602.9 N·m/rad; AKP 30 515, KHA 4476, KHP 18 026 N/m; k_SE AP 251 120, HF 5e5, HE 3e5 N/m;
# ligament 72.7 N·m/rad at 8.8 deg; AP Fmax 4000 N, l_opt 0.04 m; G_F 1.2, G_l 0.5, G_v 0.5, F0
# 0.05, l0 1.0, delay 0.020 s; G_p1 1.91, G_d1 0.2, G_p2 1.0, G_d2 0.2; HAT lean 6 deg, thigh 25
# then 15 deg, theta_k 35 deg.  Angles below are in rad where a parameter sets them.
# data/studies/endo2012_ch3.yaml names them with their bounds.
#
# Angles (controller): generalised coordinates and world angles, ccw + (a forward HAT lean is
# theta < 0; knee flexion = -q_knee; ankle dorsiflexion = +q_ankle; hip flexion = +q_hip; a thigh
# angle > 0 puts the knee ahead of the hip, the spec's "thigh pitch").
name: endo2012_walker

# Another participant (--participant N, Table A.1) is this walker scaled dynamically similar
# (similarity: froude; model/walker.h hw_walker_model_load_as): lengths ∝ leg length, forces ∝ body
# mass, times ∝ √(leg length), so N·m/rad stiffnesses ∝ M·L, N/m ones ∝ M/L, and the scaled
# walker walks participant 1's gait at the same Froude number (test/test_participant.c).  The
# thesis keeps the literature's forces for every participant and scales stiffness bounds per kg
# (similarity: mass would do that); its per-participant optimisation re-tunes them anyway, but
# only the similar scaling carries a walker from one body to another.
anthropometry: {scaling: dempster, mass: 81.9, leg_length: 0.99, similarity: froude}

ground: {law: gh2010, y: 0.0}        # k_y = M g / 0.01, v_y 0.03, k_x = M g / 0.1, mu 0.9 / 0.8

run:
  duration: 20.0
  fall_height: 0.495                 # m: 0.5 L (spec §4.7)
  output_dt: 0.001
  ground_sink: 0.002                 # m: the stance foot starts in contact, as GH2010's

integrator: {solver: klu, rtol: 1.0e-6, atol: 1.0e-8, atol_qd: 1.0e-3, atol_a: 1.0e-5, max_order: 3}

# Hill muscles (Eq. 3.1–3.4; Table 3.1: N = 1.8, K = 5, w = 0.56, c = ln 0.05), linear series
# elasticity (@77367).  AP = ankle plantar flexor (GH2010 SOL: Fmax 4000 N, l_opt 0.04 m, v_max 6
# l_opt/s), HF = hip flexor (GH2010 HFL), HE = hip extensor (GH2010 GLU with HAM's hip action).  Constant moment arms
# (rho = 1: dl = r·dθ, energy-consistent).  AP's series element ends at the Achilles junction; its
# slack length is GH2010's SOL l_slack 0.26 m × L minus the Achilles rest length 0.2237 m.
# Reference angles (CE at l_opt, springs slack): AP 10 deg DORSIflexion, HF hip 0 deg, HE hip 30
# deg flexion (GH2010 phi_ref 80, 180, 150 deg).  GH2010's ankle angle φ12 is the foot–shank angle,
# 90° neutral, and ankle dorsiflexion = 90° − φ12 (shared gh2010/README.md, "Angles";
# data/models/gh2010_muscles.yaml: phi_zero 90, phi_sign −1), so SOL's φ_ref = 80° is 10°
# dorsiflexion, as the hip's φ_ref convert to the angles here.  The project's Chapter 3 spec (§1.5)
# reads it as 10° plantarflexion: 17 mm more AP path at the 0.0495 m arm, so that at the initial
# posture the AP would hold ≈ 1 kN at activation 0.01.  That reading is kept as
# data/models/endo2012_walker_spec_ap.yaml (docs/RESULTS.md, "The AP reference angle").
# HF and HE take GH2010's hip length map, rho = 0.5 (dl = 0.5·r·dθ, torque arm 0.5·r: energy
# consistent), and the hip torque capacity of the GH2010 muscles they stand for: HE lumps GLU and
# HAM's hip action (1500 N × 0.10 m + 3000 N × 0.08 m = 390 N·m -> Fmax 7800 N at 0.0495 m), HF is
# HFL (2000 N × 0.10 m = 200 N·m -> 4000 N).  The spec's GLU alone at rho = 1 (150 N·m) could not
# hold the trunk: with rho = 1 HE's CE sits at 0.53 l_opt at hip 0 deg (f_l 0.17) and 0.41 l_opt
# at -10 deg (f_l 0.014), so in mid and late stance the HAT PD saturated HE and the trunk pitched
# past 60 deg within 1.2 s whatever the other 27 parameters (pop-40 exploratory studies: no run
# beyond 2 m).
muscles:
  metabolics: minetti
  defaults: {w: 0.56, N: 1.8, K: 5, series: linear, tau: 0.01, a_pre: 0.01,
             torque_arm: consistent}
  list:
    - {name: AP_l, Fmax: 5185.2751772299898, l_opt: 0.024832024371548585, v_max: 6, l_slack: 0.0337, k_se: 480250.46767204191,
       joints: [{joint: ankle_l, arm: const, r: 0.0495, phi_ref: 10, action: -1}]}
    - {name: AP_r, Fmax: 5185.2751772299898, l_opt: 0.024832024371548585, v_max: 6, l_slack: 0.0337, k_se: 480250.46767204191,
       joints: [{joint: ankle_r, arm: const, r: 0.0495, phi_ref: 10, action: -1}]}
    - {name: HF_l, Fmax: 4000, l_opt: 0.11, v_max: 12, l_slack: 0.099, k_se: 790183.03131677781,
       joints: [{joint: hip_l, arm: const, r: 0.099, phi_ref: 0, action: 1, rho: 0.5}]}
    - {name: HF_r, Fmax: 4000, l_opt: 0.11, v_max: 12, l_slack: 0.099, k_se: 790183.03131677781,
       joints: [{joint: hip_r, arm: const, r: 0.099, phi_ref: 0, action: 1, rho: 0.5}]}
    - {name: HE_l, Fmax: 7800, l_opt: 0.11, v_max: 12, l_slack: 0.1287, k_se: 1197851.8402680121,
       joints: [{joint: hip_l, arm: const, r: 0.099, phi_ref: 30, action: -1, rho: 0.5}]}
    - {name: HE_r, Fmax: 7800, l_opt: 0.11, v_max: 12, l_slack: 0.1287, k_se: 1197851.8402680121,
       joints: [{joint: hip_r, arm: const, r: 0.099, phi_ref: 30, action: -1, rho: 0.5}]}

# Achilles junction (§1.7): k_A = Y·CSA/l (Eq. 2.4) with Y 1.2 GPa, CSA 46 mm² × M/71.3 kg, l 0.20 m
# × H/1.67 m (Magnusson 2003, the thesis's ref. [36]) = 283 kN/m, rest length 0.224 m for p1; it
# carries the AP series spring and the ankle–knee posterior clutch.
achilles:
  - {name: achilles_l, ankle: ankle_l, arm: 0.0495, participant: {mass: 81.9, height: 1.868},
     muscle: AP_l, muscle_mode: ce, ref_angle_deg: 10, sec: AKP_l}
  - {name: achilles_r, ankle: ankle_r, arm: 0.0495, participant: {mass: 81.9, height: 1.868},
     muscle: AP_r, muscle_mode: ce, ref_angle_deg: 10, sec: AKP_r}

# Six series-elastic clutches per leg (§2.1.2): pull-only springs engaged by the state machines at
# the current angles, released when their stretch returns to zero.  Signed arms (muscle/sec.h): +
# means increasing the clinical angle stretches the unit.  Stiffnesses: the walking start (header).
secs:
  - {name: AD_l, joint: ankle_l, sign: -1, stiffness: 886.83066662240253}      # ankle dorsiflexor (TA)
  - {name: AD_r, joint: ankle_r, sign: -1, stiffness: 886.83066662240253}
  - {name: KE_l, joint: knee_l, sign: 1, stiffness: 241.64049382846912}        # knee extensor (VAS)
  - {name: KE_r, joint: knee_r, sign: 1, stiffness: 241.64049382846912}
  - {name: KF_l, joint: knee_l, sign: -1, stiffness: 175.03537328230797}       # knee flexor (BFsh)
  - {name: KF_r, joint: knee_r, sign: -1, stiffness: 175.03537328230797}
  - {name: AKP_l, arms: {ankle_l: 0.0495, knee_l: -0.0495}, stiffness: 81.90000000000002}   # GAS, via the junction
  - {name: AKP_r, arms: {ankle_r: 0.0495, knee_r: -0.0495}, stiffness: 81.90000000000002}
  - {name: KHA_l, arms: {knee_l: 0.0495, hip_l: -0.0495}, stiffness: 23044.463851840432}      # knee–hip anterior (RF)
  - {name: KHA_r, arms: {knee_r: 0.0495, hip_r: -0.0495}, stiffness: 23044.463851840432}
  - {name: KHP_l, arms: {knee_l: -0.0495, hip_l: 0.0792}, stiffness: 267132.74116855039}     # knee–hip posterior (HAM)
  - {name: KHP_r, arms: {knee_r: -0.0495, hip_r: 0.0792}, stiffness: 267132.74116855039}

# Hip ligament (§1.8): a flexion torque once the hip extends past theta_lig.
ligaments:
  - {name: lig_l, joint: hip_l, angle: -0.25971829303936, side: below, stiffness: 414.12658483913845}
  - {name: lig_r, joint: hip_r, angle: -0.25971829303936, side: below, stiffness: 414.12658483913845}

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
      - {state: a1, engage: AD_$leg}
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
         ref: -0.34549325038956158, guard: above}
      - {name: theta_k, from: k3b, to: k4, on: q_up, coord: knee_$leg, ref: -0.34549325038956158}
    entry:
      - {state: k1pre, engage: KE_$leg}
      - {state: k1, engage: KE_$leg}
      - {state: k2, engage: AKP_$leg}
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
    - {name: s0_ap, muscle: AP_$leg, const: 0.01}
    - {name: s0_hip, muscle: HF_$leg, machine: hip, states: [h1], const: 0.05}
    - {name: s0_hip, muscle: HE_$leg, machine: hip, states: [h1], const: 0.05}
    - {name: s0_hip_swing, muscle: HF_$leg, machine: hip, states: [h2a, h2b], const: 0.01}
    - {name: s0_hip_swing, muscle: HE_$leg, machine: hip, states: [h2a, h2b], const: 0.01}
    # AP reflex, Eq. 3.5, ankle state 2 only: G·x(t − Δt)·u(x − x0) of the normalised force,
    # length and shortening velocity (v̂ > 0 while shortening, Fig. 3-13)
    - {name: ap_f, muscle: AP_$leg, machine: ankle, states: [a2], form: gated, force: AP_$leg,
       kp: 0.98248285911539868, x0: 0.1164138355038426, delay: 0.033149669100501433}
    - {name: ap_l, muscle: AP_$leg, machine: ankle, states: [a2], form: gated, length: AP_$leg,
       kp: 0.64383261944181536, x0: 0.94439252353571423, delay: 0.033149669100501433}
    - {name: ap_v, muscle: AP_$leg, machine: ankle, states: [a2], form: gated, velocity: AP_$leg,
       negate: 1, kp: 1.7205806830035173, x0: 0.0, delay: 0.033149669100501433}
    # HAT PD in hip state 1, Eq. 3.7–3.8: S = G_p1 (θ_HAT − θ̂) + G_d1 θ̇_HAT with the forward lean
    # positive, i.e. −[kp (θ − x0) + kd θ̇] in the ccw world angle; HE takes its positive part, HF
    # its negative part (the same named gains on both).  Scaled by the leg's share of body weight
    # (GH2010's load sharing; the spec's option for its ambiguity 19, the thesis prints none):
    # unscaled, the trailing leg of double support kept its HE on to hold the trunk, held its hip
    # extended and its toe on the ground (10-30 N) for the rest of the run, so TO, the swing
    # controller and the next step never came — the "step, then stand" runs of the first study.
    - {name: hat_pd, muscle: HE_$leg, machine: hip, states: [h1], body: hat, kp: 3.0286613750243072, kd: 0.54097802501937875,
       x0: -0.033448255156781959, gate: neg, gain: -1, scale: load, delay: 0.005}
    - {name: hat_pd, muscle: HF_$leg, machine: hip, states: [h1], body: hat, kp: 3.0286613750243072, kd: 0.54097802501937875,
       x0: -0.033448255156781959, gate: pos, scale: load, delay: 0.005}
    # thigh PD in hip state 2, Eq. 3.9–3.11: S = G_p2 (θ̂_thigh − θ_thigh) − G_d2 θ̇_thigh; HF its
    # positive part, HE its negative part; reference θ̂_thigh1 (h2a) then θ̂_thigh2 (h2b)
    - {name: thigh_pd1, muscle: HF_$leg, machine: hip, states: [h2a], body: thigh_$leg, kp: 0.92304287170874844,
       kd: 0.086914923203530017, x0: 0.73005342313548094, gate: neg, gain: -1, delay: 0.005}
    - {name: thigh_pd1, muscle: HE_$leg, machine: hip, states: [h2a], body: thigh_$leg, kp: 0.92304287170874844,
       kd: 0.086914923203530017, x0: 0.73005342313548094, gate: pos, delay: 0.005}
    - {name: thigh_pd2, muscle: HF_$leg, machine: hip, states: [h2b], body: thigh_$leg, kp: 0.92304287170874844,
       kd: 0.086914923203530017, x0: 0.54782584250567912, gate: neg, gain: -1, delay: 0.005}
    - {name: thigh_pd2, muscle: HE_$leg, machine: hip, states: [h2b], body: thigh_$leg, kp: 0.92304287170874844,
       kd: 0.086914923203530017, x0: 0.54782584250567912, gate: pos, delay: 0.005}
    # ankle swing PD (ankle state 3): an ideal, metabolically free joint torque to θ̂_a = 0 (spec
    # §1.9: no actuator of the model can dorsiflex).  k_p 30 N·m/rad, k_d 1 N·m·s/rad (damping
    # ratio 0.5 for the foot's 0.031 kg·m² about the ankle), not the spec's 5 / 0.3: in swing the
    # AP's pre-stimulation force (≈ 20 N × 0.05 m) and the foot's weight (≈ 0.9 N·m) load the
    # ankle with ≈ 2 N·m of plantarflexion, which 5 N·m/rad balances only 24° short of θ̂_a, so the
    # swing foot hung plantarflexed and its toe caught the ground; with 30 N·m/rad the swing ankle
    # stays within ≈ 10° of θ̂_a — still a low gain beside the muscles' hundred N·m.
    - {name: ankle_pd, torque: ankle_$leg, machine: ankle, states: [a3], coord: ankle_$leg,
       kp: -30.0, kd: -1.0, x0: 0.0}
