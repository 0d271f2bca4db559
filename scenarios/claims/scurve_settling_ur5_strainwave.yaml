# Claim under test: "S-curves cut settling time by 40-60% on compliant systems" (the online
# calculator article in the seeds), on the strain-wave UR5 under its servo drives
# (scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml: the arm's sources and
# assumptions, the cascade and why its bandwidths).
#
# The answer is a map (scenarios/sweeps/ur5_strainwave_map.yaml, `trajsim map ... --x
# compliance.stiffness --y profile.jmax`: gear stiffness 5e3..1.1e5 N·m/rad x the S-curve's jerk
# limit 15..480 rad/s^3, 6 x 10 cells, 120 runs, 87 s wall on 2 cores; docs/CLAIMS.md shows it):
#   settling advantage 1 - settle(scurve)/settle(trapezoid): in 40-60% in 3 of 60 cells, above
#   60% in 32, below 40% in 15 (3.5-9% at jmax 330-480 on gears up to 4e4, where t_j is short
#   against the mode's period), undefined in 10 (the 5e3 gear: the trapezoid never settles in
#   the 2 s hold); the S-curve wins the cycle in 33 of the 50 cells where both settle: at every
#   jmax on the soft gears (1e4, 2e4), at jmax 33-220 on 4e4, 70-480 on 6.7e4 and 330 only on
#   1.1e5: on stiff gears the trapezoid's short ring costs less than a soft S-curve's longer move.
#   At the regression file's point (2e4, jmax 60) the S-curve never leaves the band (100%) and
#   its cycle is 35% shorter: far outside the folklore's band, in its favour.
# This file is the cell where the settling claim holds and the cycle claim it implies fails:
# the catalogue gear (K1 = 6.7e4 N·m/rad, 3.35x the shipped one), jmax 22. Measured (trajsim
# compare):
#   profile      move [s]  settling [s]  cycle [s]
#   trapezoidal  0.9167    0.0915        1.0081
#   scurve       1.1889    0.0000        1.1889
# The ringing: 21.80 Hz, zeta 0.0889 (ring-down = the closed-loop prediction, the goal's second
# mode, to 7 digits; the first, 18.13 Hz zeta 0.119, dies sooner).
# The S-curve settles 100% sooner, and the trapezoid finishes the cycle 15.2% sooner: a
# settling time is not a cycle time. Margins: `by` about 2/3 of the measured gain; settling
# +-30%; frequency +-2%, damping +-10%.
name: scurve_settling_ur5_strainwave
robot: ../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 22.0            # [rad/s^3]: t_j = amax / jmax = 0.27 s
controller:
  type: servo
  position_bandwidth: 5    # [Hz]
  velocity_bandwidth: 120  # [Hz]
  integral_bandwidth: 5    # [Hz]
  payload_mass: 0.5     # [kg]
payload:
  mass: 0.5             # [kg]
compliance:
  stiffness: 67000      # [N·m/rad] each spring: HFUC-32-100's catalogue K1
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
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.66
  - compare: cycle_time
    lower: trapezoidal
    than: scurve
    by: 0.10
  - metric: settling.time
    profile: trapezoidal
    min: 0.064
    max: 0.119
  - metric: vibration.frequency       # measured 21.801 Hz (predicted 21.801 Hz): +-2%
    profile: trapezoidal
    min: 21.36
    max: 22.24
  - metric: vibration.damping_ratio   # measured 0.0889 (predicted 0.0889): +-10%
    profile: trapezoidal
    min: 0.080
    max: 0.098
