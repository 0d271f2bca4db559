# The strain-wave UR5 under its servo drives (scenarios/regression/compliant/
# ur5_strainwave_servo_p2p.yaml) as a map: trapezoid and S-curve over the gear stiffness (every
# joint, 0.25x to 5.5x the shipped 2.0e4 N·m/rad; 6.7e4 and 1.1e5 are HFUC-32-100's catalogue
# K1 and K2) x the S-curve's jerk limit (every joint, 15..480 rad/s^3, so t_j = amax / jmax
# from 0.4 s to 12.5 ms), 6 x 10 cells, 120 runs at 8 kHz.
#   trajsim sweep scenarios/sweeps/ur5_strainwave_map.yaml --quiet
#   trajsim map output/ur5_strainwave_map --x compliance.stiffness --y profile.jmax
# The trapezoid does not depend on jmax (its 6 distinct runs are repeated per row).
name: ur5_strainwave_map
scenario: ../regression/compliant/ur5_strainwave_servo_p2p.yaml
grid:
  profile: [trapezoidal, scurve]
  compliance.stiffness: [5000, 10000, 20000, 40000, 67000, 110000]
  profile.jmax: [15, 22, 33, 48, 70, 100, 150, 220, 330, 480]
