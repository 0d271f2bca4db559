# ur5_strainwave_p2p's arm and move under the controller a robot drive really runs: the servo
# cascade (physics/controller.hpp ServoController) on each motor, at the drive rate of 8 kHz:
#   position loop P at 5 Hz with velocity feed-forward, velocity loop PI at 120 Hz (integral
#   corner 5 Hz), the velocity gain scaled by each joint's inertia at the reference, and the
#   rigid model's inverse dynamics at the reference as torque feed-forward (acceleration,
#   i.e. inertia, plus gravity and Coriolis).
# The arm (gear ratio, rotor inertia, gear stiffness 2.0e4 N·m/rad and damping 10 N·m·s/rad,
# 0.5 kg payload) and every assumption about it: ur5_strainwave_p2p.yaml's header.
#
# Why these bandwidths (measured with this scenario's closed-loop modal analysis at the goal,
# first mode frequency / zeta, trapezoid run):
#   velocity 120 Hz, position 5, integral 5:   10.14 Hz / 0.051   (shipped)
#   velocity 120 Hz, position 15, integral 5:  10.28 Hz / 0.020
#   velocity 120 Hz, position 15, integral 15: 10.44 Hz / 0.0076
#   velocity  80 Hz, position 15, integral 15: 10.33 Hz / 0.0031
#   velocity  50 Hz, position 10, integral 10:  9.80 Hz / 0.011
#   velocity  20 Hz, position 10, integral 10:  8.84 Hz / -0.011 (unstable)
# Outer loops (position, integral) near the 10-12 Hz link modes take their damping away, and a
# slow velocity loop lets the rotor join the mode; the usual rule for drives on a compliant
# gear, outer loops at about half the first resonance and below, is what keeps the mode at
# the gear's own few percent.
#
# Closed-loop modes (summary.json model.closed_loop_modes), at rest at the goal:
#   10.143 Hz zeta 0.0507 (tool gain 1.05 m/rad), 12.033 Hz zeta 0.0482, 58.5 Hz zeta 0.135
# and at the start 11.10 Hz zeta 0.058, 16.58 Hz zeta 0.075, 42.1 Hz zeta 0.119.
name: ur5_strainwave_servo_p2p
robot: ../../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: servo
  position_bandwidth: 5    # [Hz]
  velocity_bandwidth: 120  # [Hz]
  integral_bandwidth: 5    # [Hz]
  payload_mass: 0.5     # [kg]
payload:
  mass: 0.5             # [kg]
compliance:
  stiffness: 20000      # [N·m/rad] each spring
  damping: 10           # [N·m·s/rad] each spring
timestep: 0.000125      # [s]
control_period: 0.000125  # [s]
hold: 2.0               # [s]
band: 0.0001            # [m]
# Measured (trajsim compare, every profile at its own minimum time; ring = matrix-pencil fit of
# the hold window's tool deviation, spectrum = settling.frequency, the hold window's FFT peak):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  ring [Hz]  ring zeta  spectrum [Hz]
#   cubic        1.0000    0.5873        1.5873     0.861           12.033     0.0482     12.032
#   quintic      1.2500    0.0000        1.2500     0.056           12.033     0.0482     12.032
#   septic       1.4583    0.0000        1.4583     0.005           12.033     0.0482     12.032
#   trapezoidal  0.9167    0.6585        1.5751     0.926           10.143     0.0507     10.145
#   scurve       1.0167    0.0000        1.0167     0.080           12.033     0.0482     12.032
# The ringing is the predicted modes to 5 digits (prediction 10.1433 Hz / 0.05071, measured
# 10.1433 / 0.05071). As under computed torque the S-curve never leaves the band and wins the
# cycle, by 35%. Margins as in ur5_strainwave_p2p: frequency +-2%, damping +-10%, settling
# +-30%, `by` about 2/3 of the gain.
checks:
  - metric: vibration.frequency
    profile: trapezoidal
    min: 9.94
    max: 10.35
  - metric: vibration.damping_ratio
    profile: trapezoidal
    min: 0.0456
    max: 0.0558
  - metric: settling.frequency        # the hold window's spectrum peaks at the predicted mode
    profile: trapezoidal
    min: 9.94
    max: 10.35
  - metric: model.closed_loop_modes.dominant.damping_ratio   # lightly damped: 0.02 <= zeta <= 0.1
    profile: trapezoidal
    min: 0.02
    max: 0.10
  - metric: settling.time
    profile: trapezoidal
    min: 0.46
    max: 0.86
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.67
  - compare: cycle_time
    lower: scurve
    than: trapezoidal
    by: 0.23
