# The ur5_p2p move on the UR5 with strain-wave (harmonic-drive) flexible shoulder-pan,
# shoulder-lift and elbow joints (models/ur5/ur5_flex.urdf), carrying 0.5 kg, under a
# STIFF motor-side computed torque at the drive rate: the arm that rings.
#
# Why this and not ur5_flex_p2p: there the 3.2 Hz motor loop (kp 400, kd 40 at 1 kHz) sits
# right at the optimum of a tuned damper against the joint springs (motor-side damping
# M kd ~ 110 N·m·s/rad between the free-motor limit J_m w_f ~ 80 and the locked-motor limit
# k / w_l ~ 220): its closed-loop first mode has zeta ~ 0.5 and nothing rings. A drive
# closes its loops on the motor far faster than that; with the rotor held, the link swings
# on the gear spring with little more than the gear's own damping, which is what real
# strain-wave arms show after a stop.
#
# Numbers and where they come from (P: published, A: assumed by us, stated):
#   gear ratio 101 (size-3 joints)       A: the ratio commonly reported for UR joints (as
#                                           models/ur5/ur5.urdf); UR does not publish it
#   rotor inertia 3.0e-5 kg·m² -> 0.306  A: models/ur5/ur5.urdf (armature = J_r 101²)
#   gear stiffness 2.0e4 N·m/rad         A: the joint's stiffness, gear and what carries it. P, for
#                                           the gear alone: a size-32, ratio-100 unit (HFUC-32-100-2UH)
#                                           has K1 = 6.7e4 (0..T1 = 29 N·m), K2 = 1.1e5 (to T2 = 108 N·m),
#                                           K3 = 1.2e5 N·m/rad (Harmonic Drive, CSD-2A Component Sets
#                                           Engineering Data, doc 1019659, 11/2014, p. 23, worked example
#                                           "Calculation of the Torsion Angle"). 2.0e4 = 0.3 K1 stands for
#                                           the gear in series with the output bearing, housing and link,
#                                           which no catalogue gives: an assumption, stated. (K1 alone
#                                           would put the locked-motor first mode near 19.6 Hz, x sqrt(3.35).)
#                                           Gives a locked-motor first mode of 10.7 Hz at the goal
#   gear damping 10 N·m·s/rad            A: ~2% of critical on the first mode (strain-wave gears'
#                                           structural damping is a few percent); Madsen et al.
#                                           2020 (Math. Probl. Eng. 2020:8709870) identify UR e-series
#                                           joints with an encoder on each side of the gear, the
#                                           structure modelled here
#   loop: computed torque kp 4.0e4 1/s², kd 400 1/s (a critically damped 32 Hz motor loop) at
#         8 kHz (timestep = control period = 125 us: a drive's velocity-loop rate)
#
# Closed-loop modes (summary.json model.closed_loop_modes; modal.hpp: the sampled loop
# linearized by finite differences of mj_step + the controller), at rest at the goal:
#   10.26 Hz zeta 0.038 (tool gain 1.03 m/rad), 11.86 Hz zeta 0.049, 59.8 Hz zeta 0.28
# and at the start 11.17 Hz zeta 0.044, 16.07 Hz zeta 0.084, 39.7 Hz zeta 0.26.
name: ur5_strainwave_p2p
robot: ../../../models/ur5/ur5_flex.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: computed_torque
  kp: 40000             # [1/s^2]
  kd: 400               # [1/s]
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
#   cubic        1.0000    0.5941        1.5941     0.859           11.859     0.0494     11.858
#   quintic      1.2500    0.0000        1.2500     0.056           11.859     0.0494     11.858
#   septic       1.4583    0.0000        1.4583     0.005           11.859     0.0494     11.858
#   trapezoidal  0.9167    0.8481        1.7648     0.999           10.258     0.0381     10.259
#   scurve       1.0167    0.0000        1.0167     0.075           11.859     0.0494     11.858
# The ringing is the predicted closed-loop modes to 6 digits (the trapezoid's end excites the
# 10.26 Hz mode most, the smoother profiles the 11.86 Hz one). The S-curve (t_j = amax/jmax =
# 0.1 s, f t_j = 1.03: near the first null of its residual spectrum) never leaves the band and
# wins the cycle by 42%. Margins: frequencies +-2%, damping +-10% (prediction and measurement
# agree to 1e-5: the margin is for model changes), settling +-30%, `by` about 2/3 of the gain.
checks:
  - metric: vibration.frequency
    profile: trapezoidal
    min: 10.05
    max: 10.46
  - metric: vibration.damping_ratio
    profile: trapezoidal
    min: 0.0343
    max: 0.0419
  - metric: settling.frequency        # the hold window's spectrum peaks at the predicted mode
    profile: trapezoidal
    min: 10.05
    max: 10.46
  - metric: model.closed_loop_modes.dominant.damping_ratio   # lightly damped: 0.02 <= zeta <= 0.1
    profile: trapezoidal
    min: 0.02
    max: 0.10
  - metric: settling.time
    profile: trapezoidal
    min: 0.59
    max: 1.10
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.67
  - compare: cycle_time
    lower: scurve
    than: trapezoidal
    by: 0.28
