# Endo (2012) thesis Chapter 2: the kinematically clamped leg model (§2.1.2–2.1.3), as data.
# Read by study/clamped.c (hw_clamped_load); used by `hillwalk fit`.  Variants (Table 2.2) are copies
# of this file with `enabled: false` on a unit, or `hillwalk fit --remove NAME`.
#
# Units of the numbers below:
#   arms        signed moment arms (sec.h convention: + = increasing the clinical angle — hip flexion,
#               knee flexion, ankle dorsiflexion — stretches the unit).  rotary units: ±1 (k in
#               N·m/rad); linear units: m at leg length `arm_reference_leg_length`, scaled ∝ leg length.
#   stiffness   GA/local search bounds [lo, hi] per kg of body mass: N·m/rad/kg (rotary), N/m/kg (linear).
#   engage      SEC clutch engagement-time bounds [lo, hi], % of the gait cycle (may extend below 0 or
#               above 100: the time wraps around heel strike).
#   angle_deg   ligament engagement-angle bounds, degrees of hip flexion.
#   emg         the unit's anatomical correspondent and its EMG-on intervals (% of the cycle): the
#               usual normal-walking EMG timing of Perry & Schoneberger 1992 (thesis ref. [27]), whose
#               bars thesis Fig. 2-9 draws.  The figure is not legible in the text extraction, so these
#               are Perry's commonly quoted timings, approximate to a few %, not digitised values.
#               The engagement bounds are these windows widened by 10–25 % on both sides (§2.1.3:
#               "significantly larger than the periods of EMG activity"; the thesis takes its EMG
#               periods from Winter 1983, its ref. [61], and prints no bound values, so the windows
#               here are our reading, not the thesis's numbers); stiffness bounds are
#               several times the stiffness that reproduces the peak moment inside each window.
#
# Moment arms (thesis: "from literature [39, 35]", values not printed).  Used here: GH2010's constant
# arms (Geyer & Herr 2010, ../shared/data/gh2010/README.md) for GAS (ankle 0.05, knee 0.05 m), HAM
# (knee 0.05, hip 0.08 m) and the Achilles/soleus heel arm 0.05 m; rectus femoris (not in GH2010):
# knee 0.05 m, hip 0.05 m (order of Delp 1990's RF arms near mid-range).  GH2010's body has a leg
# length of 1.0 m (thigh 0.5 + shank 0.5), so the reference leg length of these arms is 1.0 m.
model: endo2012_clamped
arm_reference_leg_length: 1.0

# Achilles tendon (Eq. 2.4, k = Y·CSA/l): Y = 1.2 GPa, CSA = 46 mm² for the young women of Magnusson
# et al. 2003 (the thesis's ref. [36]; 71.3 kg, 1.67 m), CSA scaled ∝ body mass, l (lower Achilles
# length, heel to the soleus–gastrocnemius junction) 0.20 m at 1.67 m scaled ∝ height — the same numbers
# as muscle/sec.h (HW_ACHILLES_*).  For participant 1 (81.9 kg, H = 0.99/0.53 = 1.87 m):
# k = 1.2e9·52.8e-6/0.224 = 283 kN/m.
achilles:
  youngs_modulus: 1.2e9
  csa: 46.0e-6
  csa_reference_mass: 71.3
  length: 0.20
  length_reference_height: 1.67
  arm: 0.05

fit:
  ga_population: 100
  ga_generations: 120
  local_max_evals: 4000
  local_starts: 4
  penalty_sea_push: 100.0

units:
  - name: ankle_dorsiflexor
    kind: sec
    rotary: true
    arms: {ankle: -1}
    stiffness: [0.0, 15.0]
    engage: [-15.0, 15.0]
    emg: {muscle: TA, on: [[0, 12], [56, 100]]}
  - name: knee_extensor
    kind: sec
    rotary: true
    arms: {knee: 1}
    stiffness: [0.0, 15.0]
    engage: [-15.0, 25.0]
    emg: {muscle: VAS, on: [[0, 15], [95, 100]]}
  - name: knee_flexor
    kind: sec
    rotary: true
    arms: {knee: -1}
    stiffness: [0.0, 15.0]
    engage: [50.0, 105.0]
    emg: {muscle: BFsh, on: [[65, 82]]}
  - name: ankle_knee_posterior
    kind: sec
    rotary: false
    junction: true
    arms: {ankle: 0.05, knee: -0.05}
    stiffness: [0.0, 4000.0]
    engage: [-5.0, 50.0]
    emg: {muscle: GAS, on: [[9, 50]]}
  - name: knee_hip_anterior
    kind: sec
    rotary: false
    arms: {knee: 0.05, hip: -0.05}
    stiffness: [0.0, 4000.0]
    engage: [30.0, 85.0]
    emg: {muscle: RF, on: [[56, 65]]}
  - name: knee_hip_posterior
    kind: sec
    rotary: false
    arms: {knee: -0.05, hip: 0.08}
    stiffness: [0.0, 4000.0]
    engage: [55.0, 110.0]
    emg: {muscle: HAM, on: [[0, 10], [82, 100]]}
  - name: hip_extensor
    kind: sea
    rotary: true
    arms: {hip: 1}
    stiffness: [0.2, 60.0]
    emg: {muscle: GMAX, on: [[0, 24], [95, 100]]}
  - name: hip_flexor
    kind: sea
    rotary: true
    arms: {hip: -1}
    stiffness: [0.2, 60.0]
    emg: {muscle: IL, on: [[50, 75]]}
  - name: ankle_plantar_flexor
    kind: sea
    rotary: false
    junction: true
    arms: {ankle: 0.05}
    stiffness: [20.0, 15000.0]
    emg: {muscle: SOL, on: [[7, 52]]}
  - name: hip_ligament
    kind: ligament
    rotary: true
    arms: {hip: -1}
    stiffness: [0.0, 10.0]
    angle_deg: [-25.0, 10.0]
