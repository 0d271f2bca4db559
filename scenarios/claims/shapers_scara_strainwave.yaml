# Claim under test: "input shaping beats an S-curve on a lightly damped arm" (input-shaping
# folklore: a shaped trapezoid keeps its acceleration limit and costs only the shaper's
# length), on the strain-wave SCARA under its servo drives
# (scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml: its sources, loop and modes). Each shaper is
# designed on the dominant closed-loop mode at the goal (`trapezoidal+zvd`: no profile.shaper
# block, so the target is the mode summary.json reports as dominant).
#   trajsim compare scenarios/claims/shapers_scara_strainwave.yaml --profiles trapezoidal,\
#     trapezoidal+zv,trapezoidal+zvd,trapezoidal+mzv,trapezoidal+ei,trapezoidal+2hump_ei,scurve,scurve+zvd
# Measured (ring at T: the ring-down's envelope at the end of the move):
#   profile                move [s]  settling [s]  cycle [s]  peak torque  ring at T [mm]
#   trapezoidal            0.8000    0.4041        1.2041     0.667        1.0387
#   trapezoidal+zv         0.8393    0             0.8393     0.496        0.0236
#   trapezoidal+zvd        0.8787    0             0.8787     0.396        0.0083
#   trapezoidal+mzv        0.8590    0             0.8590     0.464        0.0143
#   trapezoidal+ei         0.8787    0             0.8787     0.386        0.0389
#   trapezoidal+2hump_ei   0.9180    0             0.9180     0.399        0.0045
#   scurve                 0.9000    0.0749        0.9749     0.399        0.1541
#   scurve+zvd             0.9787    0             0.9787     0.353        0.0004
# One tool mode (12.71 Hz, zeta 0.070): even ZV, half a period long, removes it. ZV-shaped,
# the trapezoid finishes 13.9% before the S-curve and 30% before itself unshaped, at 74% of
# its peak shoulder torque (ZVD: 59%).
# Margins: `by` about 2/3 of the measured gain; settling +-30%; the shaper's length to 1e-5 s.
name: shapers_scara_strainwave
robot: ../../models/scara/scara_flex.xml
start: [-0.8, 1.2, 0.02, 0.0]     # [rad, rad, m, rad]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: trapezoidal
  vmax: [3.0, 3.0, 0.8, 5.0]      # [rad/s, rad/s, m/s, rad/s]
  amax: [15, 15, 4, 25]
  jmax: [150, 150, 40, 250]       # used by the S-curve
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
# Measured (trajsim compare, every profile at its own minimum time; ring = matrix-pencil fit of
# the hold window's tool deviation, spectrum = settling.frequency, the hold window's FFT peak):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  ring [Hz]  ring zeta  spectrum [Hz]
#   cubic        0.9000    0.3084        1.2084     1.122           13.336     0.0737     13.335
#   quintic      1.1250    0.0620        1.1870     0.170           13.336     0.0737     13.336
#   septic       1.3125    0.0000        1.3125     0.055           13.336     0.0737     — (in band)
#   trapezoidal  0.8000    0.3870        1.1870     1.755           13.336     0.0737     13.335
#   scurve       0.9000    0.1516        1.0516     0.496           13.336     0.0737     13.334
# The S-curve settles 60.8% sooner and wins the cycle by 11.4%. Margins: frequencies +-2%,
# damping +-10%, settling +-30%, `by` about 2/3 of the gain.
# Measured (trajsim compare, every profile at its own minimum time; ring = matrix-pencil fit of
# the hold window's tool deviation, spectrum = settling.frequency, the hold window's FFT peak):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]  ring [Hz]  ring zeta  spectrum [Hz]
#   cubic        0.9000    0.3223        1.2223     0.646           12.715     0.0701     12.714
#   quintic      1.1250    0.0000        1.1250     0.046           12.715     0.0701     12.715
#   septic       1.3125    0.0000        1.3125     0.004           12.715     0.0701     12.715
#   trapezoidal  0.8000    0.4041        1.2041     0.950           12.715     0.0701     12.714
#   scurve       0.9000    0.0749        0.9749     0.126           12.715     0.0701     12.714
# Every profile rings at the predicted first mode (12.7145 Hz, zeta 0.07008; measured 12.7145,
# 0.07008). The S-curve settles 81% sooner than the trapezoid and wins the cycle by 19%.
# Margins: frequency +-2%, damping +-10%, settling +-30%, `by` about 2/3 of the gain.
checks:
  - compare: cycle_time
    lower: trapezoidal+zv
    than: scurve
    by: 0.09
  - compare: cycle_time
    lower: trapezoidal+zv
    than: trapezoidal
    by: 0.2
  - compare: vibration.amplitude
    lower: trapezoidal+zvd
    than: trapezoidal
    by: 0.95                        # measured 99.2% lower
  - compare: torque.peak_fraction[0]   # the shoulder: measured 0.396 vs 0.667 of its limit,
    lower: trapezoidal+zvd              # 40.6% lower (a convex combination of the trapezoid's
    than: trapezoidal                   # amax-limited copies, and no ringing to fight)
    by: 0.27
  - metric: shaper.duration         # ZVD: one damped period of the dominant mode, 1 / 12.7145 Hz
    profile: trapezoidal+zvd
    min: 0.07864
    max: 0.07866
