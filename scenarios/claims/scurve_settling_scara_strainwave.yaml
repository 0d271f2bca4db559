# Claim under test: "S-curves cut settling time by 40-60% on compliant systems" (the online
# calculator article in the seeds), on the strain-wave SCARA that rings
# (scenarios/regression/compliant/scara_strainwave_p2p.yaml: its sources, assumptions and loop).
#
# The answer is a map (scenarios/sweeps/scara_strainwave_map.yaml, `trajsim map ... --x
# compliance.stiffness --y profile.jmax`: gear stiffness 0.25x..3x x the S-curve's shoulder and
# elbow jerk limit 50..600 rad/s^3, 6 x 5 cells, 60 runs, 5.0 min wall on 2 loaded cores, 29 s
# on 2 quiet ones; the map's pictures: docs/CLAIMS.md):
#   settling advantage 1 - settle(scurve)/settle(trapezoid): in 40-60% in 6 of 30 cells, above
#   60% in 11, below 40% in 13 (it falls to 1-8% at jmax 600, where t_j is short against the
#   mode's period, and rises to 91-97% where f t_j sits on a null of the S-curve's residual);
#   the S-curve wins the cycle in 14 of 30 cells, all on the softer gears (<= 2.5e4 N·m/rad) or
#   at jmax 300; from 3.75e4 N·m/rad on the trapezoid finishes first at almost every jmax.
#   At the regression file's point (2.5e4, jmax 150): 60.8% sooner, the S-curve's cycle 11.4%
#   shorter: inside the folklore's band, just.
# This file is the cell where the folklore fails: gears 3x stiffer (7.5e4 / 2.4e4 N·m/rad),
# jmax 150 as shipped. Measured (trajsim compare):
#   profile      move [s]  settling [s]  cycle [s]
#   trapezoidal  0.8000    0.1433        0.9433
#   scurve       0.9000    0.0948        0.9948
# The ringing: 23.00 Hz, zeta 0.118 (ring-down = closed-loop prediction to 6 digits).
# The S-curve settles 33.9% sooner (below 40%) and the trapezoid wins the cycle by 5.2%.
# Margins: `by` about 2/3 of the measured gain; settling +-30%.
name: scurve_settling_scara_strainwave
robot: ../../models/scara/scara_flex.xml
start: [-0.8, 1.2, 0.02, 0.0]     # [rad, rad, m, rad]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: trapezoidal
  vmax: [3.0, 3.0, 0.8, 5.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [15, 15, 4, 25]
  jmax: [150, 150, 40, 250]       # used by the S-curve
controller:
  type: pd
  kp: [30000, 10000, 40000, 300]  # [N·m/rad, N·m/rad, N/m, N·m/rad]
  kd: [2500, 600, 1500, 8]        # [N·m·s/rad, ..., N·s/m, N·m·s/rad]
  payload_mass: 1.0               # [kg]
payload:
  mass: 1.0
compliance:                       # shoulder_spring, elbow_spring
  stiffness: [75000, 24000]       # [N·m/rad]: 3x the regression file's gears (a stiffer drive)
  damping: [6, 2]                 # [N·m·s/rad]
timestep: 0.000125                # [s]
control_period: 0.000125          # [s]
hold: 2.0
band: 0.0001
checks:
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.22
  - compare: cycle_time
    lower: trapezoidal
    than: scurve
    by: 0.03
  - metric: settling.time
    profile: scurve
    min: 0.066
    max: 0.123
  - metric: vibration.frequency       # measured 23.004 Hz (predicted 23.004 Hz): +-2%
    profile: trapezoidal
    min: 22.54
    max: 23.46
  - metric: vibration.damping_ratio   # measured 0.1180 (predicted 0.1180): +-10%. The stiffer gear is
    profile: trapezoidal              # damped more by the same loop (its loss k / (2 w kd) grows with
    min: 0.106                        # k): just above the 0.1 of "lightly damped", and the S-curve's
    max: 0.130                        # gain shrinks with it
