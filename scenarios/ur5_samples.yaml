# Bring your own trajectory: scenarios/ur5_p2p.yaml's move as Ruckig planned it (written by
# another tool: scenarios/trajectories/ur5_p2p_ruckig.csv says how), simulated as trajsim's own
# profiles are. start and goal are the file's first and last samples. Between the samples (every
# 10 ms, with position, velocity and acceleration) the reference is the quintic Hermite that
# matches all three at both ends (planners::plan_samples). The limits below are what the other
# families plan within (`trajsim compare` runs samples and every point-to-point family) and what
# the verdict checks the file's trajectory against.
#   trajsim run scenarios/ur5_samples.yaml
#   trajsim compare scenarios/ur5_samples.yaml --profiles samples,scurve
name: ur5_samples
robot: ../models/ur5/ur5.urdf     # resolved against this file's directory
profile:
  type: samples         # the trajectory below, made by another planner
  file: trajectories/ur5_p2p_ruckig.csv  # t, q:JOINT, qd:JOINT, qdd:JOINT per joint; resolved against this file
  vmax: 1.5             # [rad/s], one value or one per joint (UR5 limit: pi)
  amax: 6.0             # [rad/s^2]
  jmax: 60.0            # [rad/s^3]
controller:
  type: pd              # or computed_torque
  kp: [6000, 6000, 3000, 500, 500, 200]   # [N·m/rad] for pd ([1/s^2] for computed torque)
  kd: [250, 250, 120, 25, 25, 8]          # [N·m·s/rad] for pd ([1/s] for computed torque)
  payload_mass: 0.5     # [kg] the controller's model of the payload (its gravity compensation)
payload:
  mass: 0.5             # [kg] actually at the tool
timestep: 0.001         # physics step [s]
control_period: 0.001   # controller period [s], a multiple of timestep
hold: 1.0               # simulated after the move [s]
band: 0.0001            # settling band on the tool [m]
