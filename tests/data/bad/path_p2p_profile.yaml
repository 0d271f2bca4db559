# expect: profile.type: 'trapezoidal' is not a via-point profile (a path scenario takes cubic_spline, lspb, bspline5, scurve, topp)
robot: ../../../models/ur5/ur5.urdf
path:
  orientation: [2.221441469, 2.221441469, 0.0]
  start_near: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
  points:
    - [-0.45, -0.11, 0.30]
    - [-0.40, -0.11, 0.30]
profile: {type: trapezoidal, vmax: 1.0, amax: 4.0, jmax: 30.0}
controller: {type: computed_torque, kp: 400, kd: 40}
