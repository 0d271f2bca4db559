# Claim under test (the online calculator article in the seeds): on a 65 mm die-bonder
# move with vmax 0.8 m/s, amax 12 m/s^2, jmax 80 m/s^3 "the S-curve takes 0.21 s instead
# of the trapezoid's 0.18 s but settles in under 0.01 s instead of 0.04 s", and, in
# general, "S-curves cut settling time by 40-60% on compliant systems".
#
# The machine: a bond head on a flexible mount riding on a stiff linear axis. The axis is
# the validation oscillator's base (models/validation/oscillator.xml: it follows the
# planned profile exactly under computed torque), the bond head the 1 kg mass on its
# spring. Assumed mount: first mode 25 Hz, damping ratio 0.03 (a light-weight bond-head
# bracket; the article does not say). Settled: within 10 um of the target (a die
# placement tolerance).
#
# The planned moves (closed form; `trajsim plan` agrees):
#   trapezoidal: t_a = vmax/amax = 0.0667 s, cruise 0.0146 s, T = 0.1479 s (not 0.18 s)
#   scurve:      amax is out of reach (amax^2/jmax = 1.8 m/s > vmax) and so is vmax (an
#                accel phase reaching it covers 0.08 m > 0.065/2): four pure-jerk phases
#                of t_j with 2 jmax t_j^3 = 0.065 m, t_j = (0.065/160)^(1/3) = 0.07406 s,
#                T = 4 t_j = 0.29625 s (not 0.21 s); peak |v| 0.439 m/s, |a| 5.92 m/s^2
# Independent prediction (a damped-oscillator RK4 integration at 2 us of the closed-form
# base accelerations, written for this file, outside trajsim): peak tool deviation after the
# move 0.260 mm (trapezoidal) and 0.0162 mm (scurve); within 10 um after 0.682 s and
# 0.100 s. (At zeta w T ~ 0.7 the undamped residual formula of
# validation/oscillator.yaml is no guide: it gives 165 um and 27 um.)
#
# Measured here (trajsim compare, RK4 at 0.2 ms):
#   profile      move [s]  settling [s]  cycle [s]  peak dev. [mm]
#   trapezoidal  0.1479    0.6821        0.8300     0.259
#   scurve       0.2963    0.1008        0.3970     0.0158
# The S-curve does take longer to move (2.0x, not 1.17x) and settles 85% sooner (not in
# 0.01 s: in 0.10 s), and it wins the cycle by 52%. Which way the cycle falls depends on
# the mount: `trajsim compare scenarios/claims/die_bonder_65mm.yaml --profiles
# trapezoidal,scurve --sweep compliance.frequency_hz=10,15,20,25,30,40,60` measured
#   f [Hz]             10    15     20     25     30     40     60
#   trapezoid settle   --    1.145  1.379  0.682  0.487  0.452  0.109   (--: not within 1.5 s)
#   scurve settle      --    0.513  0.463  0.101  0.118  0.000  0.000
#   cycle winner       --    scurve scurve scurve scurve scurve trapezoid (0.257 vs 0.296 s)
#
# "S-curves cut settling 40-60%" as a map (scenarios/sweeps/die_bonder_map.yaml: mount frequency
# 10..80 Hz step 1.25 x the S-curve's jmax 20..400 m/s^3 step 20, 1140 cells, 2280 runs; then
# `trajsim map output/die_bonder_map --x compliance.frequency_hz --y profile.jmax`; 9.0 min wall
# for the sweep on 2 shared cores (4.1 min CPU; 106 s on 2 quiet ones), 0.9 s for the map;
# the map's pictures: docs/CLAIMS.md):
#   settling advantage 1 - settle(scurve)/settle(trapezoid): in 40-60% in 10.9% of the cells
#   (12.5 to 47.5 Hz only, along the lobes), above 60% in 73.3% (every cell from ~50 Hz up: the
#   S-curve never leaves the band there), below 40% in 8.0%, undefined in 7.8% (10, 11.25 and
#   17.5 Hz: the trapezoid never settles within the 1.5 s hold). The S-curve wins the cycle in 934
#   of 1051 cells; the trapezoid at high mounts with low jmax: at the claim's jmax 80 at 60-62.5 Hz
#   and 71.25-80 Hz (the S-curve again at 63.75-70 Hz). Along jmax 80 the settling advantage runs
#   42% (16.25 Hz) .. 100%, with the lobes of |sin(pi f t_j)| / (pi f t_j) in f t_j.
#   So the folklore's 40-60% is a thin band of the map, not its typical value: on this machine
#   the S-curve either removes the residual altogether or gains less.
# Checks: move times to 1e-4 s of the closed form; settling within +-0.05 s (two and a
# half natural periods) of the independent prediction; the gains at about 4/5 of those measured.
name: die_bonder_65mm
robot: ../../models/validation/oscillator.xml
start: [0.0]            # [m]
goal:  [0.065]          # [m]
profile:
  type: scurve
  vmax: 0.8             # [m/s]
  amax: 12              # [m/s^2]
  jmax: 80              # [m/s^3]
controller:
  type: computed_torque
  kp: 400               # [1/s^2]
  kd: 40                # [1/s]
compliance:
  frequency_hz: 25.0    # [Hz] bond-head mount, assumed
  damping_ratio: 0.03
timestep: 0.0002        # [s]: 200 steps per natural period
control_period: 0.001   # [s]
hold: 1.5               # [s]
band: 0.00001           # [m]: 10 um
checks:
  - metric: move_time
    profile: trapezoidal
    min: 0.1478           # closed form 0.147917 s
    max: 0.1480
  - metric: move_time
    profile: scurve
    min: 0.2961           # closed form 4 (0.065/160)^(1/3) = 0.296250 s
    max: 0.2963
  - metric: settling.time
    profile: trapezoidal
    min: 0.632            # predicted 0.682 s
    max: 0.732
  - metric: settling.time
    profile: scurve
    min: 0.050            # predicted 0.100 s
    max: 0.150
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.70              # measured 85%
  - compare: cycle_time
    lower: scurve
    than: trapezoidal
    by: 0.40              # measured 52%
