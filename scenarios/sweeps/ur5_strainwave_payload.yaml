# Robustness of the shapers on the strain-wave UR5 under its servo
# (scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml): every shaper designed once,
# on the dominant closed-loop mode at the nominal 0.5 kg payload (10.1564 Hz natural, zeta
# 0.0507: summary.json model.closed_loop_modes.dominant), and the S-curve tuned to it (jerk
# time t_j = amax / jmax one natural period: jmax = 6 x 10.1564 = 60.94 rad/s^3; the regression
# file's 60 is within 1.5% of it), while the real payload runs 0 .. 2 kg (the controller still
# believes 0.5 kg). The band is 20 um, as in scara_strainwave_payload.yaml.
#   trajsim sweep scenarios/sweeps/ur5_strainwave_payload.yaml --quiet
#   trajsim map output/ur5_strainwave_payload --x payload.mass
# (map with one axis: settling and cycle time against the payload, a line per profile)
name: ur5_strainwave_payload
scenario: ../regression/compliant/ur5_strainwave_servo_p2p.yaml
grid:
  profile: [trapezoidal, trapezoidal+zv, trapezoidal+zvd, trapezoidal+mzv, trapezoidal+ei, trapezoidal+2hump_ei, scurve]
  profile.shaper: [{frequency_hz: 10.1564, damping_ratio: 0.0507}]   # the design target only
  profile.jmax: [60.94]
  band: [0.00002]                 # [m]
  payload.mass: {from: 0, to: 2, step: 0.25}
