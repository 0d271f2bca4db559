# Regression: UR5, computed torque with an exact model (payload known), every profile family.
# Thresholds: measured values (see the comments) with the margin stated per check.
name: reg_ur5_ct
robot: ../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: scurve, vmax: 1.5, amax: 6.0, jmax: 60.0}
controller: {type: computed_torque, kp: 400, kd: 40, payload_mass: 0.5}
payload: {mass: 0.5}
hold: 0.3
checks:
  # exact model: tracking is limited by time discretization only (measured 1.5e-7 rad)
  - metric: tracking.joint_max
    profile: quintic
    max: 1.0e-6             # the bound of the issue
  # a rigid arm under an exact computed torque is settled when the move ends (measured 0 s for all)
  - metric: settling.time
    profile: trapezoidal
    max: 0.005
  - metric: tracking.tool_max
    profile: trapezoidal
    max: 1.5e-6             # measured 5.3e-7 m; x3 margin
  - compare: tracking.tool_max
    lower: septic           # measured 1.34e-7 m
    than: trapezoidal       # measured 5.31e-7 m
    by: 0.5
  # the verdict: an exact computed torque within the limits raises no flag (a bool reads 1 or 0)
  - metric: verdict.torque_saturated
    profile: quintic
    max: 0
  - metric: verdict.not_settled
    profile: quintic
    max: 0
