# Claim under test: "the tuner's best is real": the profile `trajsim tune` found for the
# strain-wave UR5 under its servo drives (scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml:
# its sources, loop and modes) keeps its cycle time, within its torque limits, on every build.
#   trajsim tune scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml   (default box,
#   448 points, 449 runs, 181 s on 2 cores) chose the MZV-shaped trapezoid at k_a = 1.6302
#   (amax 6 x 1.6302 = 9.7814 rad/s^2), the shaper designed on the dominant closed-loop mode
#   of the scenario as given (10.1564 Hz natural, zeta 0.0507):
#   candidate (at its own best factors)  move [s]  settling [s]  cycle [s]
#   scenario as given (scurve, k = 1)     1.0167    0             1.0167
#   trapezoidal (k_a 1.5339)              0.8297    0.5055        1.3351
#   scurve (k_a 1.1069, k_j 1.2725)       0.9795    0             0.9795   the best unshaped
#   trapezoidal+mzv (k_a 1.6302)          0.8940    0             0.8940   the best: 8.7% sooner
# This file is the tuner's best.yaml with its header rewritten; the checks hold the best's
# cycle to +-1% and its torque below the limits, and the unshaped trapezoid at the same
# limits behind it (`by` about 2/3 of the measured gain). At these limits (trajsim compare
# --profiles trapezoidal+mzv,trapezoidal,scurve):
#   trapezoidal+mzv   move 0.8940 s, settling 0      , cycle 0.8940 s, peak torque 0.51 of the limit
#   trapezoidal       move 0.8200 s, settling 0.6685 s, cycle 1.4885 s (39.9% longer), 0.64
#   scurve            move 0.9829 s, settling 0.0627 s, cycle 1.0456 s (its own best is k_j 1.27 above)
name: tuned_ur5_strainwave
robot: ../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: trapezoidal+mzv
  vmax: 1.5                      # [rad/s]
  amax: 9.781397657943813        # [rad/s^2]: 6 x k_a
  jmax: 60.0
  shaper: [{frequency_hz: 10.156355288418775, damping_ratio: 0.05071022662818134}]
controller:
  type: servo
  position_bandwidth: 5
  velocity_bandwidth: 120
  integral_bandwidth: 5
  payload_mass: 0.5
payload:
  mass: 0.5
compliance:
  stiffness: 20000
  damping: 10
timestep: 0.000125
control_period: 0.000125
hold: 2.0
band: 0.0001
checks:
  - metric: cycle_time
    profile: trapezoidal+mzv
    min: 0.8850
    max: 0.9030
  - metric: torque.saturated_time
    profile: trapezoidal+mzv
    max: 0
  - metric: torque.peak_fraction
    profile: trapezoidal+mzv
    max: 1
  - compare: cycle_time
    lower: trapezoidal+mzv
    than: trapezoidal
    by: 0.27
