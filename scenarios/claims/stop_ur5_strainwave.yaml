# Claim under test: "S-curve stops take longer but ring less" (stop folklore: a jerk-limited
# brake spreads the deceleration's onset over amax / jmax, an acceleration step hits the arm's
# modes at once), on the strain-wave UR5 under its servo drives
# (scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml: its sources, loop and modes).
# At 0.5 s the reference stops (disturbances.stop): every joint brakes to rest from its state,
# time-optimally (planners/stop.hpp). The brake follows the family unless `brake` is given:
# the trapezoid's steps its acceleration to -amax (as its own ramps do), the S-curve's is
# jerk-limited. Both are cruising at vmax on the shoulder pan (1.5 rad/s) at 0.5 s, so the
# stop times are closed forms: vmax / amax = 0.25 s and vmax / amax + amax / jmax = 0.35 s.
# The arm rests where each stopped: settling and the ring-down are measured against that pose,
# and the closed-loop modes are predicted there (they move with the pose).
#   trajsim compare scenarios/claims/stop_ur5_strainwave.yaml
# Measured (stop time and the reference tool's straight-line stopping distance; ring = the
# hold window's ring-down, matrix pencil; mode = the closed-loop mode at rest nearest it):
#   profile      brake                 stop [s]  distance [mm]  settling [s]  ring at T [mm]  ring [Hz] / zeta  mode [Hz] / zeta
#   cubic        acceleration_limited  0.2500    145.9          0.4681        0.6893          13.26 / 0.0557    13.26 / 0.0557
#   quintic      jerk_limited          0.3658    211.4          0.0262        0.1029          13.67 / 0.0582    13.67 / 0.0582
#   septic       jerk_limited          0.3493    171.4          0.0000        0.0717          14.45 / 0.0628    14.45 / 0.0628
#   trapezoidal  acceleration_limited  0.2500    145.5          0.5117        0.4998          13.18 / 0.0552    13.18 / 0.0552
#   scurve       jerk_limited          0.3500    203.6          0.0319        0.1214          13.18 / 0.0552    13.18 / 0.0552
# The stop excites the second closed-loop mode (13.2-14.4 Hz, by pose), and every ring is its
# prediction to 4 digits in frequency and damping. The jerk-limited stop takes 40% longer
# (0.35 against 0.25 s) and runs 40% further (204 against 146 mm), and settles 16x sooner
# (0.032 against 0.512 s) with 4x less ringing (0.121 against 0.500 mm): the folklore holds.
# With the brake swept on the same states (`--sweep disturbances.stop.brake=jerk_limited,
# acceleration_limited`), every family: jerk-limited 0.349-0.366 s, 171-211 mm, settled in
# 0-0.034 s, ring at T 0.072-0.121 mm; acceleration-limited 0.183-0.250 s, 72-146 mm, settled
# in 0.436-0.512 s, ring at T 0.44-0.69 mm.
# Margins: `by` about 2/3 of the measured gain; the stop times to 1e-9 s (closed forms);
# frequency +-2%.
name: stop_ur5_strainwave
robot: ../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: servo
  position_bandwidth: 5    # [Hz]
  velocity_bandwidth: 120  # [Hz]
  integral_bandwidth: 5    # [Hz]
  payload_mass: 0.5     # [kg]
payload:
  mass: 0.5             # [kg]
compliance:
  stiffness: 20000      # [N·m/rad] each spring
  damping: 10           # [N·m·s/rad] each spring
disturbances:
  stop:
    time: 0.5           # [s]: the brake begins here
    # brake: jerk_limited   # or acceleration_limited; unset: by the family
timestep: 0.000125      # [s]
control_period: 0.000125  # [s]
hold: 2.0               # [s]
band: 0.0001            # [m]
checks:
  - metric: disturbances.stop.stop_time   # vmax / amax + amax / jmax
    profile: scurve
    min: 0.349999999
    max: 0.350000001
  - metric: disturbances.stop.stop_time   # vmax / amax
    profile: trapezoidal
    min: 0.249999999
    max: 0.250000001
  - compare: disturbances.stop.stop_time
    lower: trapezoidal
    than: scurve
    by: 0.19
  - compare: disturbances.stop.tool_distance
    lower: trapezoidal
    than: scurve
    by: 0.19
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.62
  - compare: vibration.amplitude
    lower: scurve
    than: trapezoidal
    by: 0.50
  - metric: vibration.frequency       # measured 13.177 Hz, the closed loop's second mode at rest
    profile: trapezoidal
    min: 12.91
    max: 13.44
  - metric: model.closed_loop_modes.goal.frequency[1]   # predicted 13.177 Hz at the rest pose
    profile: trapezoidal
    min: 12.91
    max: 13.44
