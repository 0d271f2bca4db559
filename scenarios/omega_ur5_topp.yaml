# The Omega test (scenarios/omega_ur5.yaml, every path key explained there) as fast as the UR5's
# actuators allow: the topp profile within the robot's velocity limit and 90 % of its effort
# limits (150, 150, 150, 28, 28, 28 N·m), the 0.5 kg payload included, no acceleration limit to
# speak of. `trajsim compare scenarios/omega_ur5_topp.yaml --profiles topp,bspline5`.
# Measured (rigid UR5, computed torque):
#   profile   move [s]  peak torque / limit  saturated [s]  tool max err [mm]  path max dev [mm]
#   topp      0.5932    0.92                 0              0.00605            1.605
#   bspline5  3.4675    0.22                 0              0.0000914          1.039
# The planned torque reaches 0.9 of the limit on the shoulder and elbow (0.89, 0.92 simulated:
# the feedback adds 0.02); the path deviation is the cubic spline's own (the same path as the
# cubic_spline profile): the Ω in 0.593 s, 5.8x faster than the jerk-bounded bspline5. The same
# on the strain-wave arm: scenarios/omega_ur5_strainwave_topp.yaml.
name: omega_ur5_topp
robot: ../models/ur5/ur5.urdf     # resolved against this file's directory
path:
  omega:                          # the glyph generator (sim/include/trajsim/sim/glyph.hpp)
    centre: [-0.45, -0.11, 0.30]  # [m] centre of the Ω's arc, in front of the arm, 0.3 m above its base
    plane: xy                     # horizontal: the glyph's width along x, its height along y
    size: 0.20                    # [m] height, foot line to the top of the arc (arc radius 0.110 m)
    arc_spacing: 0.02             # [m] longest step between via points on the arc (28 steps of 19.9 mm)
    line_spacing: 0.05            # [m] longest step on the straight feet (2 steps of 33.0 mm each)
  orientation: [2.221441469, 2.221441469, 0.0]  # [rad] rotation vector: pi about (1, 1, 0)/sqrt 2, flange z down
  start_near: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]  # [rad] picks the IK branch: elbow up, wrist down
  max_joint_step: 0.5             # [rad] a larger joint change between neighbouring via points is a branch switch
  min_manipulability: 0.001       # [m^3] below this at a via point: too near a singularity
profile:
  type: topp            # the time-optimal motion along the cubic spline's path
  vmax: 3.141592653589793  # [rad/s] the UR5's own velocity limit
  amax: 1000.0          # [rad/s^2] no acceleration limit to speak of: the torque limits bind
  jmax: 30.0            # [rad/s^3]
  weight_time: 1.0      # W_T [1/s] of W_T T + W_J sum_j int q_j'''^2 dt
  weight_jerk: 0.001    # W_J [s^5/rad^2]
  torque_fraction: 0.9  # topp plans within 90 % of the effort limits: 10 % left to the feedback
controller:
  type: computed_torque # tau = M(q)(qdd_ref + kd e_dot + kp e) + h(q, qd)
  kp: 400               # [1/s^2]
  kd: 40                # [1/s] (critically damped: kd = 2 sqrt(kp))
  payload_mass: 0.5     # [kg] the controller's model of the payload (exact: no mismatch)
payload:
  mass: 0.5             # [kg] a pen holder at the flange
render:                 # --render: from above the glyph, framed on the whole arm, see-through
  camera: auto          # the nearest view at these angles that holds the arm over the run
  azimuth: 90           # [deg] looking along +y: the Ω upright, the base on the right
  elevation: -70        # [deg] from above
  robot_alpha: 0.35     # the wrist is right above the tool: see the Ω through it
timestep: 0.001         # physics step [s]
control_period: 0.001   # controller period [s], a multiple of timestep
hold: 0.5               # simulated after the move [s]
band: 0.0001            # settling band on the tool [m]
checks:                 # `trajsim check scenarios/omega_ur5_topp.yaml`
  - metric: planner.execution_time  # [s] measured 0.59324
    profile: topp
    min: 0.5873                     # -1 %
    max: 0.5992                     # +1 %
  - metric: torque.peak_fraction    # measured 0.89 and 0.92 at most (shoulder, elbow)
    profile: topp
    max: 0.97                       # the plan's 0.9 and what the feedback adds, below the limit
  - metric: torque.saturated_time   # [s] measured 0
    profile: topp
    max: 0
  - metric: tracking.tool_max       # [m] measured 6.05e-6
    profile: topp
    max: 1.2e-5                     # x2
  - compare: move_time              # measured 0.5932 vs 3.4675 s: 82.9 % shorter
    lower: topp
    than: bspline5
    by: 0.8                         # needs 80 %
