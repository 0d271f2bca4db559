# A die-bonding style pick-to-place move on the SCARA with a flexible forearm
# (models/scara/scara_flexarm.xml: four lumped segments bending in the arm
# plane), carrying a 0.3 kg bond head and die, under computed torque.
name: scara_flexarm_bond
robot: ../../../models/scara/scara_flexarm.xml
start: [-0.6, 1.4, 0.05, 0.0]     # [rad, rad, m, rad]
goal:  [0.5, 0.6, 0.05, 0.8]
profile:
  type: trapezoidal
  vmax: [4.0, 6.0, 0.8, 8.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [30, 40, 4, 50]
  jmax: [600, 800, 80, 1000]      # used by the S-curve
controller:
  type: computed_torque
  kp: 400                         # [1/s^2]
  kd: 40                          # [1/s]
  payload_mass: 0.3               # [kg]
payload:
  mass: 0.3                       # [kg]
compliance:                       # forearm_bend_1 .. forearm_bend_4
  stiffness: 3000                 # [N·m/rad] per hinge: EI = 3000 * 0.06 m = 180 N·m²
  damping_ratio: 0.02             # each hinge alone: c = 2 zeta sqrt(k M_ii)
  # natural frequencies (summary.json "model"; linearisation, checked by ring-downs in
  # tests/sim/compliance_test.cpp), with the payload:
  #   motors locked: 12.87, 115.7, 308.2, 552.5 Hz (first mode in the 5-40 Hz band; the same
  #                  at start and goal: with the motors locked the forearm's in-plane modes
  #                  do not depend on the arm's pose)
  #   motors free, at the goal: 35.75, 126.2, 313.8, 554.5 Hz
  # damping_ratio 0.02 gives 1.08, 0.78, 0.50, 0.24 N·m·s/rad from root to tip
timestep: 0.0002                  # [s]: the lumped segments' highest mode is ~550 Hz (RK4 needs w h <= 2)
control_period: 0.001             # [s]
hold: 1.5
band: 0.0001
# Regression checks. Measured (this scenario, every profile at its own minimum time):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]
#   cubic        0.4690    0.1520        0.6210     1.733
#   quintic      0.5156    0.1174        0.6330     0.492
#   septic       0.6016    0.0724        0.6740     0.114
#   trapezoidal  0.4083    0.1547        0.5630     1.067
#   scurve       0.4583    0.1297        0.5880     0.348
# The S-curve settles 16.2% sooner (far from the "40-60%" folklore); the trapezoid's cycle
# is 4.3% shorter. Margins: settling +30%, `by` about 2/3 of the measured gain.
checks:
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.10
  - compare: cycle_time
    lower: trapezoidal
    than: scurve
  - compare: settling.time
    lower: septic
    than: scurve
    by: 0.3                    # measured 44%
  - metric: settling.time
    profile: septic
    max: 0.094
