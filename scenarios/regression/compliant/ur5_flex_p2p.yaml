# The ur5_p2p move on the UR5 with flexible shoulder-pan, shoulder-lift and elbow
# joints (models/ur5/ur5_flex.urdf), carrying 0.5 kg, under computed torque on
# the motor side. The tool is beyond the springs: the metrics see the vibration
# the encoders do not. Settling is judged against the tool at rest at the goal
# (the static sag included), the run starts at rest (springs pre-deflected).
name: ur5_flex_p2p
robot: ../../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: computed_torque
  kp: 400               # [1/s^2]: a 3.2 Hz motor loop, well below the structure
  kd: 40                # [1/s]
  payload_mass: 0.5     # [kg] the controller knows the payload
payload:
  mass: 0.5             # [kg]
compliance:             # springs shoulder_pan_joint_spring, shoulder_lift_joint_spring, elbow_joint_spring
  stiffness: 20000      # [N·m/rad] each
  damping: 10           # [N·m·s/rad] each
  # natural frequencies (summary.json "model"; linearisation, checked by ring-downs in
  # tests/sim/compliance_test.cpp), at rest with the payload:
  #   motors locked, at the goal:  10.66, 12.44, 59.44 Hz   (first mode in the 5-40 Hz band)
  #   motors locked, at the start: 11.68, 17.23, 42.98 Hz
  #   motors free, at the goal:    42.10, 42.57, 73.39 Hz
  # static sag at the goal: shoulder lift 2.6 mrad, elbow 0.95 mrad (in the settling target)
timestep: 0.001         # [s]
control_period: 0.001   # [s]
hold: 2.0               # [s]
band: 0.0001            # [m]
# Regression checks. Measured (this scenario, every profile at its own minimum time):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]
#   cubic        1.0000    0.1140        1.1140     0.868
#   quintic      1.2500    0.0000        1.2500     0.052
#   septic       1.4583    0.0000        1.4583     0.028
#   trapezoidal  0.9167    0.1353        1.0520     1.069
#   scurve       1.0167    0.0843        1.1010     0.192
# The S-curve settles 37.7% sooner than the trapezoid, yet the trapezoid's cycle is 4.4%
# shorter. Nothing rings: under this 3.2 Hz motor loop the closed loop has no oscillatory mode
# near the springs' 10-12 Hz at the goal (model.closed_loop_modes: one mode, 72.9 Hz zeta 0.14,
# tool gain 0.08 m/rad): the settling gain is the lag each profile leaves at the end of the
# move. ur5_strainwave_p2p.yaml is the arm that rings. Margins: settling bounds +30% of the measured value, `by` about 2/3 of it.
checks:
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.25
  - compare: cycle_time        # the trapezoid still finishes first
    lower: trapezoidal
    than: scurve
  - metric: settling.time
    profile: scurve
    max: 0.11
  - metric: settling.peak_deviation # [m]: the lag and residual the controller cannot see
    profile: trapezoidal
    min: 0.0007
    max: 0.0014
