# Claim under test: "input shaping beats an S-curve on a lightly damped arm" (input-shaping
# folklore: a shaped trapezoid keeps its acceleration limit and costs only the shaper's
# length), on the strain-wave UR5 under its servo drives
# (scenarios/regression/compliant/ur5_strainwave_servo_p2p.yaml: its sources, loop and modes). Each shaper is
# designed on the dominant closed-loop mode at the goal (`trapezoidal+zvd`: no profile.shaper
# block, so the target is the mode summary.json reports as dominant).
#   trajsim compare scenarios/claims/shapers_ur5_strainwave.yaml --profiles trapezoidal,\
#     trapezoidal+zv,trapezoidal+zvd,trapezoidal+mzv,trapezoidal+ei,trapezoidal+2hump_ei,scurve,scurve+zvd
# Measured (ring at T: the ring-down's envelope at the end of the move):
#   profile                move [s]  settling [s]  cycle [s]  peak torque  ring at T [mm]
#   trapezoidal            0.9167    0.6585        1.5751     0.505        0.7804
#   trapezoidal+zv         0.9660    0.1080        1.0740     0.462        0.1610  (12.03 Hz left)
#   trapezoidal+zvd        1.0153    0             1.0153     0.438        0.0343
#   trapezoidal+mzv        0.9906    0             0.9906     0.444        0.0786
#   trapezoidal+ei         1.0153    0             1.0153     0.438        0.0325
#   trapezoidal+2hump_ei   1.0645    0             1.0645     0.425        0.0312
#   scurve                 1.0167    0             1.0167     0.437        0.0837
#   scurve+zvd             1.1153    0             1.1153     0.421        0.0037
# Designed on the 10.14 Hz mode, ZV leaves the 12.03 Hz one ringing (0.161 mm, 0.108 s to
# settle); ZVD, EI and MZV are wide enough to cover both. MZV-shaped, the trapezoid finishes
# 2.6% before the S-curve and 37% before itself unshaped. Shaping both modes (profile.shaper:
# [{mode: 1}, {mode: 2}], their ZVs convolved) gives 1.0075 s and 0.0072 mm.
# Margins: `by` about 2/3 of the measured gain; settling +-30%; the shaper's length to 1e-5 s.
name: shapers_ur5_strainwave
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
  - compare: cycle_time
    lower: trapezoidal+mzv
    than: scurve
    by: 0.017
  - compare: cycle_time
    lower: trapezoidal+zvd
    than: trapezoidal
    by: 0.23
  - compare: vibration.amplitude
    lower: trapezoidal+zvd
    than: trapezoidal
    by: 0.9                         # measured 95.6% lower
  - metric: vibration.frequency     # ZV on the 10.14 Hz mode: the 12.03 Hz one rings on (+-2%)
    profile: trapezoidal+zv
    min: 11.79
    max: 12.27
  - metric: settling.time           # measured 0.1080 s: +-30%
    profile: trapezoidal+zv
    min: 0.076
    max: 0.140
  - metric: shaper.duration         # ZVD: one damped period of the dominant mode, 1 / 10.1433 Hz
    profile: trapezoidal+zvd
    min: 0.09858
    max: 0.09860
