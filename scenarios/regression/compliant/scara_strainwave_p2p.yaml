# The scara_p2p move on the SCARA with strain-wave flexible shoulder and elbow joints
# (models/scara/scara_flex.xml), carrying 1 kg, under a STIFF motor-side PD + gravity at
# the drive rate: the arm that rings.
#
# Why this and not scara_flex_p2p: there the PD (kd 250 N·m·s/rad at 1 kHz) damps the joint
# spring near its optimum, between the free-motor limit J_m w_f ~ 75 and the locked-motor
# limit k / w_l ~ 290 N·m·s/rad: the closed-loop first mode is 7.5 Hz at zeta 0.50 (the
# ring-down of its hold window measures 7.505 Hz, zeta 0.495) and nothing rings. Here the
# motor's velocity gain (kd 2500) is ~9x the locked limit: the rotor is held and the link
# swings on the gear spring at nearly the locked-motor frequency, damped by the gear and by
# the small loss k / (2 w kd) the loop still adds (~0.06).
#
# Numbers and where they come from (P: published, A: assumed by us, stated):
#   rotor inertia 0.2 / 0.05 kg·m²      A: models/scara/scara.xml (reflected, ~100:1 drives)
#   gear stiffness 2.5e4 / 8.0e3 N·m/rad A: models/scara/scara_flex.xml; of the order of the K3
#                                          figures of size-20..32 cup-type strain-wave gears
#                                          (Harmonic Drive CSF/CSG catalogue; exact values not at
#                                          hand in this work)
#   gear damping 6 / 2 N·m·s/rad         A: ~1% of critical on each joint alone (strain-wave gears'
#                                          structural damping is of the order of a percent; the
#                                          three-mass identification of Wernholt & Gunnarsson 2006,
#                                          an ABB arm, uses the same linear spring-damper structure)
#   loop: PD kp [3e4, 1e4] N·m/rad, kd [2500, 600] N·m·s/rad on shoulder and elbow at 8 kHz
#         (kd h / J_m = 1.6 and 1.5 < 2: the sampled velocity loop is stable)
#
# Closed-loop modes at rest at the goal (summary.json model.closed_loop_modes):
#   13.34 Hz zeta 0.074 (the tool's), 46.5 Hz zeta 0.057
name: scara_strainwave_p2p
robot: ../../../models/scara/scara_flex.xml
start: [-0.8, 1.2, 0.02, 0.0]     # [rad, rad, m, rad]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: trapezoidal
  vmax: [3.0, 3.0, 0.8, 5.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [15, 15, 4, 25]
  jmax: [150, 150, 40, 250]       # used by the S-curve
controller:
  type: pd
  kp: [30000, 10000, 40000, 300]  # [N·m/rad, N·m/rad, N/m, N·m/rad]
  kd: [2500, 600, 1500, 8]        # [N·m·s/rad, ..., N·s/m, N·m·s/rad]
  payload_mass: 1.0               # [kg]
payload:
  mass: 1.0
compliance:                       # shoulder_spring, elbow_spring
  stiffness: [25000, 8000]        # [N·m/rad]
  damping: [6, 2]                 # [N·m·s/rad]
timestep: 0.000125                # [s]
control_period: 0.000125          # [s]
hold: 2.0
band: 0.0001
# Measured (trajsim compare, every profile at its own minimum time; ring = matrix-pencil fit of
# the hold window's tool deviation, spectrum = settling.frequency, the hold window's FFT peak):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  ring [Hz]  ring zeta  spectrum [Hz]
#   cubic        0.9000    0.3084        1.2084     1.122           13.336     0.0737     13.335
#   quintic      1.1250    0.0620        1.1870     0.170           13.336     0.0737     13.336
#   septic       1.3125    0.0000        1.3125     0.055           13.336     0.0737     — (in band)
#   trapezoidal  0.8000    0.3870        1.1870     1.755           13.336     0.0737     13.335
#   scurve       0.9000    0.1516        1.0516     0.496           13.336     0.0737     13.334
# The S-curve settles 60.8% sooner and wins the cycle by 11.4%. Margins: frequencies +-2%,
# damping +-10%, settling +-30%, `by` about 2/3 of the gain.
checks:
  - metric: vibration.frequency
    profile: trapezoidal
    min: 13.07
    max: 13.60
  - metric: vibration.damping_ratio
    profile: trapezoidal
    min: 0.0663
    max: 0.0811
  - metric: settling.frequency
    profile: trapezoidal
    min: 13.07
    max: 13.60
  - metric: model.closed_loop_modes.dominant.damping_ratio   # lightly damped: 0.02 <= zeta <= 0.1
    profile: trapezoidal
    min: 0.02
    max: 0.10
  - metric: settling.time
    profile: trapezoidal
    min: 0.271
    max: 0.503
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.40
  - compare: cycle_time
    lower: scurve
    than: trapezoidal
    by: 0.07
