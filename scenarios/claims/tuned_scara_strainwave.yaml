# Claim under test: "the tuner's best is real", on the strain-wave SCARA under its servo drives
# (scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml: its sources, loop and modes):
# the profile `trajsim tune` found keeps its cycle time, within the torque limits, on every build.
#   trajsim tune scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml --amax-scale 0.5:4
#   (the default box, k_a <= 2, held most candidates at its edge with the torque below 85%;
#   484 points, 485 runs, 122 s on 2 cores) chose the ZV-shaped trapezoid at k_a = 1.9662, the
#   shaper designed on the dominant closed-loop mode of the scenario as given (12.7458 Hz
#   natural, zeta 0.0701):
#   candidate (at its own best factors)  move [s]  settling [s]  cycle [s]  peak torque
#   scenario as given (trapezoidal, k = 1) 0.8000  0.4041        1.2041
#   trapezoidal (k_a 1.1534)              0.7734    0.2387        1.0121     0.78
#   scurve (k_a 2.6269, k_j 3.3993)       0.7534    0             0.7534     0.93  the best unshaped
#   trapezoidal+zv (k_a 1.9662)           0.7410    0             0.7410     0.96  the best: 1.6% sooner
# At the torque limits a well-tuned S-curve is nearly as good; the tuned pair both cut the cycle
# of the scenario as given by 37-38%. This file is the tuner's best.yaml with its header
# rewritten; the checks hold the best's cycle to +-1%, its torque below the limits, and the
# unshaped trapezoid at the same limits behind it (`by` about 2/3 of the measured gain). At
# these limits (trajsim compare --profiles trapezoidal+zv,trapezoidal,scurve):
#   trapezoidal+zv   move 0.7410 s, settling 0      , cycle 0.7410 s, peak torque 0.96 of the limit
#   trapezoidal      move 0.7017 s, settling 0.4020 s, cycle 1.1038 s (the ZV's 32.9% shorter), 1.00
#   scurve           move 0.8828 s, settling 0.0934 s, cycle 0.9763 s (its own best is k_j 3.40 above)
name: tuned_scara_strainwave
robot: ../../models/scara/scara_flex.xml
start: [-0.8, 1.2, 0.02, 0.0]     # [rad, rad, m, rad]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: trapezoidal+zv
  vmax: [3.0, 3.0, 0.8, 5.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [29.49244291303603, 29.49244291303603, 7.864651443476275, 49.15407152172671]   # [15, 15, 4, 25] x k_a
  jmax: [150, 150, 40, 250]
  shaper: [{frequency_hz: 12.745849386343624, damping_ratio: 0.07007533280687638}]
controller:
  type: servo
  position_bandwidth: 5
  velocity_bandwidth: 120
  integral_bandwidth: 5
  payload_mass: 1.0
payload:
  mass: 1.0
compliance:                       # shoulder_spring, elbow_spring
  stiffness: [25000, 8000]        # [N·m/rad]
  damping: [6, 2]                 # [N·m·s/rad]
timestep: 0.000125                # [s]
control_period: 0.000125          # [s]
hold: 2.0
band: 0.0001
checks:
  - metric: cycle_time
    profile: trapezoidal+zv
    min: 0.7336
    max: 0.7484
  - metric: torque.saturated_time
    profile: trapezoidal+zv
    max: 0
  - metric: torque.peak_fraction
    profile: trapezoidal+zv
    max: 1
  - compare: cycle_time
    lower: trapezoidal+zv
    than: trapezoidal
    by: 0.22
