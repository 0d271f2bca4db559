# scara_strainwave_p2p's arm and move under the servo cascade of a robot drive on each motor
# (physics/controller.hpp ServoController) at the drive rate of 8 kHz, with the bandwidths of
# ur5_strainwave_servo_p2p: position loop P at 5 Hz with velocity feed-forward, velocity loop
# PI at 120 Hz (integral corner 5 Hz), the velocity gain scaled by each joint's inertia at the
# reference, the rigid model's inverse dynamics at the reference as torque feed-forward.
# The arm (rotor inertias, gear springs 2.5e4 / 8.0e3 N·m/rad and dampers 6 / 2 N·m·s/rad,
# 1 kg payload) and its assumptions: scara_strainwave_p2p.yaml's header. For scale, P: a size-20
# cup-type strain-wave gear at ratio 50 has K1 = 1.3e4 N·m/rad (0..T1 = 7 N·m) and K2 = 1.8e4
# (to T2 = 25 N·m); size 25: K1 = 2.5e4, K2 = 3.4e4 (Harmonic Drive LLC, CSF & CSG Series
# catalogue, Table 42 "Torsional Stiffness for Ratio 1/50"); the shoulder's 2.5e4 is a size-25
# gear's K1, the elbow's 8.0e3 below a size-20's (A: the SCARA's gear sizes are not published).
#
# Bandwidths measured with this scenario's modal analysis at the goal (first mode, zeta):
#   velocity 120 Hz, position 5, integral 5:  12.71 Hz / 0.070   (shipped)
#   velocity 120 Hz, position 8, integral 5:  12.68 Hz / 0.053
#   velocity 200 Hz, position 5, integral 5:  13.06 Hz / 0.046
#   velocity  80 Hz, position 5, integral 5:  12.26 Hz / 0.099
#
# Closed-loop modes (summary.json model.closed_loop_modes), at rest at the goal:
#   12.715 Hz zeta 0.0701 (tool gain 0.64 m/rad), 46.1 Hz zeta 0.070
# and at the start 14.33 Hz zeta 0.078, 33.8 Hz zeta 0.073.
name: scara_strainwave_servo_p2p
robot: ../../../models/scara/scara_flex.xml
start: [-0.8, 1.2, 0.02, 0.0]     # [rad, rad, m, rad]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: trapezoidal
  vmax: [3.0, 3.0, 0.8, 5.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [15, 15, 4, 25]
  jmax: [150, 150, 40, 250]       # used by the S-curve
controller:
  type: servo
  position_bandwidth: 5
  velocity_bandwidth: 120
  integral_bandwidth: 5
  payload_mass: 1.0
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
# Measured (trajsim compare, every profile at its own minimum time; ring = matrix-pencil fit of
# the hold window's tool deviation, spectrum = settling.frequency, the hold window's FFT peak):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  ring [Hz]  ring zeta  spectrum [Hz]
#   cubic        0.9000    0.3223        1.2223     0.646           12.715     0.0701     12.714
#   quintic      1.1250    0.0000        1.1250     0.046           12.715     0.0701     12.715
#   septic       1.3125    0.0000        1.3125     0.004           12.715     0.0701     12.715
#   trapezoidal  0.8000    0.4041        1.2041     0.950           12.715     0.0701     12.714
#   scurve       0.9000    0.0749        0.9749     0.126           12.715     0.0701     12.714
# Every profile rings at the predicted first mode (12.7145 Hz, zeta 0.07008; measured 12.7145,
# 0.07008). The S-curve settles 81% sooner than the trapezoid and wins the cycle by 19%.
# Margins: frequency +-2%, damping +-10%, settling +-30%, `by` about 2/3 of the gain.
checks:
  - metric: vibration.frequency
    profile: trapezoidal
    min: 12.46
    max: 12.97
  - metric: vibration.damping_ratio
    profile: trapezoidal
    min: 0.0631
    max: 0.0771
  - metric: settling.frequency        # the hold window's spectrum peaks at the predicted mode
    profile: trapezoidal
    min: 12.46
    max: 12.97
  - metric: model.closed_loop_modes.dominant.damping_ratio   # lightly damped: 0.02 <= zeta <= 0.1
    profile: trapezoidal
    min: 0.02
    max: 0.10
  - metric: settling.time
    profile: trapezoidal
    min: 0.28
    max: 0.53
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.54
  - compare: cycle_time
    lower: scurve
    than: trapezoidal
    by: 0.13
