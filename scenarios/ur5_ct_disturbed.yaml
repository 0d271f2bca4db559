# The ur5_p2p move under computed torque, with faults: encoder noise throughout, the
# payload growing from 0.5 to 1.0 kg mid-move (the controller keeps believing 0.5 kg), and
# a 20 N·m, 10 ms knock on the elbow in the hold window. The loop (w = 20 rad/s, critically
# damped) rejects the knock over a few hundred ms; the unmodelled 0.5 kg leaves a static
# offset (no integral action), so the tool does not settle within the 0.1 mm band. summary.json lists what was applied under
# "disturbances". Joint values in [rad]; every other quantity SI.
# `trajsim run scenarios/ur5_ct_disturbed.yaml`, `trajsim compare scenarios/ur5_ct_disturbed.yaml`.
name: ur5_ct_disturbed
robot: ../models/ur5/ur5.urdf     # resolved against this file's directory
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile:
  type: scurve          # cubic quintic septic trapezoidal scurve
  vmax: 1.5             # [rad/s]
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: computed_torque
  kp: 400               # [1/s^2]
  kd: 40                # [1/s]
  payload_mass: 0.5     # [kg] the controller's model of the payload, before and after the change
payload:
  mass: 0.5             # [kg] at the tool from the start
disturbances:
  sensor_noise:         # zero-mean Gaussian white noise on the encoders, one draw per control update
    position: 1.0e-5    # std dev [rad] (scalar, or one per joint), >= 0
    velocity: 1.0e-3    # std dev [rad/s], >= 0
    seed: 1             # same seed, same run bit for bit
  torque_impulses:      # rectangular pulses added on the plant (mjData::qfrc_applied), unseen by the controller
    - joint: elbow_joint  # a controlled joint's name, or its index from 0 (here 2)
      time: 1.5         # start [s], >= 0: on physics steps starting in [time, time + duration)
      duration: 0.01    # [s], > 0
      torque: 20        # [N·m] (or [N] on a prismatic joint)
  payload_change:       # the plant's payload becomes `mass` from the first step at or after `time`
    time: 0.5           # [s], >= 0
    mass: 1.0           # [kg], >= 0, a point mass at the tool like payload.mass
timestep: 0.001         # physics step [s]
control_period: 0.001   # controller period [s], a multiple of timestep
hold: 1.5               # simulated after the move [s]
band: 0.0001            # settling band on the tool [m]
