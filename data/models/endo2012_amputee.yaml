# Endo (2012) thesis Appendix C: the clamped (Chapter 2 style) model of a transtibial amputee walking
# with a powered ankle prosthesis and an artificial gastrocnemius (AG).  Read by study/clamped.c; used
# by `hillwalk fit --model data/models/endo2012_amputee.yaml [--participant all]` (Table C.1).
#
# Derived from endo2012_clamped.yaml (see that file for the units, the moment arms and the bounds):
#   removed  the ankle dorsiflexor SEC, the ankle plantar-flexor SEA, the Achilles spring and the
#            ankle-knee posterior SEC: the prosthesis (an SEA with a parallel spring) supplies the
#            ankle and is not fitted (thesis @140255: "only the knee and hip are optimised");
#   added    AG, a monoarticular rotary knee-flexor SEC ("a mono knee flexor composed of only a
#            clutch and linear spring", @139041), engagement bounds the ankle-knee posterior's
#            [-5, 50] % (the gastrocnemius window it replaces), stiffness bounds the knee flexor's;
#   kept     knee extensor, knee flexor, knee-hip anterior/posterior SECs, hip extensor/flexor SEAs.
#   hip ligament: removed, so the fit has the thesis's 12 parameters (7 stiffnesses k_KE, k_KF, k_AG,
#            k_KHA, k_KHP, k_HE, k_HF and 5 engagement times); the thesis's count has no ligament.
# The fit is the Chapter 2 procedure: the knee SECs by least squares to the knee moment (GA, then the
# local search), then the hip SEA springs that minimise the hip motors' positive work.
model: endo2012_amputee
arm_reference_leg_length: 1.0
achilles: none

fit:
  ga_population: 100
  ga_generations: 120
  local_max_evals: 4000
  local_starts: 4
  penalty_sea_push: 100.0

units:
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
  - name: artificial_gastrocnemius
    kind: sec
    rotary: true
    arms: {knee: -1}
    stiffness: [0.0, 15.0]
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
