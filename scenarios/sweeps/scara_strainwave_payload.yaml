# Robustness of the shapers on the strain-wave SCARA under its servo
# (scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml): every shaper designed once,
# on the closed-loop mode at the nominal 1 kg payload (12.7458 Hz natural, zeta 0.0701:
# summary.json model.closed_loop_modes.dominant), and the S-curve tuned to it (jerk time
# t_j = amax / jmax one natural period: jmax = 15 x 12.7458 = 191.2 rad/s^3 on shoulder and
# elbow), while the real payload runs 0 .. 2 kg (the controller still believes 1 kg). The band
# is 20 um (the regression file's 0.1 mm is met by every shaped move at every payload).
#   trajsim sweep scenarios/sweeps/scara_strainwave_payload.yaml --quiet
#   trajsim map output/scara_strainwave_payload --x payload.mass
# (map with one axis: settling and cycle time against the payload, a line per profile)
name: scara_strainwave_payload
scenario: ../regression/compliant/scara_strainwave_servo_p2p.yaml
grid:
  profile: [trapezoidal, trapezoidal+zv, trapezoidal+zvd, trapezoidal+mzv, trapezoidal+ei, trapezoidal+2hump_ei, scurve]
  profile.shaper: [{frequency_hz: 12.7458, damping_ratio: 0.0701}]   # the design target only
  profile.jmax: [[191.2, 191.2, 40, 250]]
  band: [0.00002]                 # [m]
  payload.mass: {from: 0, to: 2, step: 0.25}
