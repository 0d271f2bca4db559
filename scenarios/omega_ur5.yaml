# The Omega test: the UR5's tool draws an "Ω" through unequally spaced Cartesian via points
# (denser on the arc than on the feet) with a fixed tool orientation, under computed torque.
# The via points go through the UR5's analytic IK (branch nearest path.start_near, then each
# the nearest its predecessor); the joint path is planned with one of cubic_spline, lspb,
# bspline5. Timing policy: bspline5's intervals come from the time/jerk optimizer (weights
# below, limits from the profile block); cubic_spline and lspb pass the via points at the
# same times, so the three are compared at equal execution time.
#   trajsim run scenarios/omega_ur5.yaml                 # bspline5 (profile.type)
#   trajsim run scenarios/omega_ur5.yaml --profile lspb
#   trajsim compare scenarios/omega_ur5.yaml             # all three, and the Pareto table
# Positions in [m] in the DH base frame (the model's world), angles in [rad], all else SI.
name: omega_ur5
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
  type: bspline5        # cubic_spline lspb bspline5 (a path scenario takes via-point profiles only)
  vmax: 1.0             # [rad/s] per joint (UR5 limit: pi), imposed on the bspline5 control points
  amax: 4.0             # [rad/s^2]
  jmax: 30.0            # [rad/s^3]
  weight_time: 1.0      # W_T [1/s] of W_T T + W_J sum_j int q_j'''^2 dt
  weight_jerk: 0.001    # W_J [s^5/rad^2]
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
checks:                 # `trajsim check scenarios/omega_ur5.yaml`; thresholds: measured values with the margin stated
  - metric: path.max_deviation    # [m] measured 1.039e-3 (the spline between via points; tracking adds < 1e-7)
    profile: bspline5
    max: 1.25e-3                  # +20 %
  - metric: path.max_deviation    # [m] measured 1.605e-3
    profile: cubic_spline
    max: 1.9e-3                   # +18 %
  - compare: path.rms_deviation   # measured bspline5 0.263 mm vs cubic_spline 0.468 mm: 43.7 % lower
    lower: bspline5
    than: cubic_spline
    by: 0.3                       # needs 30 %
  - metric: tracking.tool_max     # [m] measured 9.1e-8 (exact model: discretization only)
    profile: bspline5
    max: 3.0e-7                   # x3
  - metric: planner.peak_jerk     # [rad/s^3] measured 15.99: the optimum keeps well inside jmax
    profile: bspline5
    max: 30.0                     # the scenario's jmax (the bound itself, no margin: it must hold)
  - metric: planner.execution_time  # [s] measured 3.4675
    profile: bspline5
    min: 3.43                     # -1 %
    max: 3.50                     # +1 %
