# The scara_p2p move on the SCARA with flexible shoulder and elbow joints
# (models/scara/scara_flex.xml), carrying 1 kg, under motor-side PD + gravity.
name: scara_flex_p2p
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
  kp: [8000, 3000, 40000, 300]    # [N·m/rad, N·m/rad, N/m, N·m/rad]
  kd: [250, 90, 1500, 8]
  payload_mass: 1.0               # [kg] the controller knows the payload
payload:
  mass: 1.0
compliance:                       # shoulder_spring, elbow_spring
  stiffness: [25000, 8000]        # [N·m/rad]
  damping: [15, 4]                # [N·m·s/rad]
  # natural frequencies (summary.json "model"; linearisation, checked by ring-downs in
  # tests/sim/compliance_test.cpp), with the payload:
  #   motors locked, at the goal:  13.53, 46.67 Hz   (first mode in the 5-40 Hz band)
  #   motors locked, at the start: 15.20, 34.43 Hz
  #   motors free, at the goal:    59.52, 77.71 Hz
  # (vertical axes: gravity does not load the springs, no static sag)
timestep: 0.001
control_period: 0.001
hold: 2.0
band: 0.0001
# Regression checks. Measured (this scenario, every profile at its own minimum time):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  frequency [Hz]
#   cubic        0.9000    0.1070        1.0070     2.580           7.60
#   quintic      1.1250    0.0200        1.1450     0.351           7.47
#   septic       1.3125    0.0000        1.3125     0.018           7.49
#   trapezoidal  0.8000    0.1080        0.9080     3.343           7.60
#   scurve       0.9000    0.0710        0.9710     0.785           7.45
# The S-curve settles 34.3% sooner; the trapezoid's cycle is 6.5% shorter. The ringing is
# the closed loop's mode (7.5 Hz: the PD loop on the motor against the joint spring), not
# the locked-motor 13.5 Hz; it is heavily damped: model.closed_loop_modes gives 7.505 Hz at
# zeta 0.495 at the goal, and the hold window's ring-down measures the same (vibration.*): no
# ringing to speak of (scara_strainwave_p2p.yaml is the arm that rings). Margins: settling +30%, `by` about 2/3 of the measured gain,
# frequency +-15%.
checks:
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.2
  - compare: cycle_time
    lower: trapezoidal
    than: scurve
  - metric: settling.time
    profile: scurve
    max: 0.093
  - metric: settling.frequency
    profile: trapezoidal
    min: 6.4
    max: 8.7
