# The Omega test (scenarios/omega_ur5.yaml, every path key explained there) on the strain-wave
# UR5 that rings (10.3 / 11.9 Hz closed-loop modes, zeta 0.04 / 0.05): how much path deviation
# the vibration adds, per profile. `trajsim compare scenarios/omega_ur5_strainwave.yaml`.
# Measured (all three run 3.4675 s, the bspline5 optimum's times; rigid = scenarios/omega_ur5.yaml):
#   profile       tool max err [mm]      path max dev [mm]      path RMS dev [mm]   reference max dev [mm]  ring at T [mm]
#                 strain-wave  rigid     strain-wave  rigid     strain-wave rigid   strain-wave  rigid
#   cubic_spline  0.110        9.1e-5    1.919        1.605     1.057       0.468   1.917        1.605       0.0412
#   lspb          0.459        3.7e-4    1.444        0.744     0.891       0.320   1.385        0.744       0.0619
#   bspline5      0.099        9.1e-5    1.546        1.039     0.983       0.263   1.565        1.039       0.0013
# Closed-loop modes at the goal: 12.77 Hz zeta 0.056, 16.82 Hz zeta 0.090, 31.1 Hz zeta 0.21; the
# hold window rings at 12.77 Hz, zeta 0.056 for all three. The path deviation here is mostly the
# planner's own (between via points) plus the static sag of the gear springs under gravity (the
# reference's deviation includes it: 0.3-0.6 mm more than the rigid arm's); the vibration's share
# is the tool tracking error, 0.1-0.46 mm, largest for LSPB's acceleration steps, and the ringing
# after the move, 30-50x smaller for bspline5 than for the cubic spline and LSPB: bounding jerk
# reduces the residual vibration, measured; during the move bspline5's tool error (0.099 mm) is
# close to the cubic spline's (0.110 mm), so the path deviation hardly differs.
# The bspline5 Pareto front in physics (`trajsim compare scenarios/omega_ur5_strainwave.yaml
# --pareto-runs`, 23 s): each jerk weight's optimum run on this arm.
#   W_J [s^5/rad^2]  time [s]  path max dev [mm]  path RMS dev [mm]  tool max err [mm]  ring at T [um]
#   0                2.9502    1.434              0.966              0.154              1.571
#   1e-05            2.9503    1.434              0.967              0.154              1.573
#   1e-04            2.9597    1.433              0.965              0.148              1.569
#   1e-03            3.4675    1.546              0.983              0.099              1.337
#   1e-02            5.0896    1.556              0.976              0.046              0.276
#   1e-01            7.4705    1.561              0.974              0.021              0.059
# Bounding jerk harder buys, for 2.5x the time, 7x less tool error and 26x less ringing; the
# path deviation, the planner's own plus the gears' sag, does not follow it (1.43-1.56 mm).
name: omega_ur5_strainwave
robot: ../models/ur5/ur5_flex.urdf  # the strain-wave UR5 (as regression/compliant/ur5_strainwave_p2p.yaml)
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
  type: computed_torque # the stiff motor-side loop of ur5_strainwave_p2p (a 32 Hz loop at 8 kHz)
  kp: 40000             # [1/s^2]
  kd: 400               # [1/s]
  payload_mass: 0.5     # [kg]
payload:
  mass: 0.5             # [kg] a pen holder at the flange
render:                 # --render: from above the glyph, framed on the whole arm, see-through
  camera: auto          # the nearest view at these angles that holds the arm over the run
  azimuth: 90           # [deg] looking along +y: the Ω upright, the base on the right
  elevation: -70        # [deg] from above
  robot_alpha: 0.35     # the wrist is right above the tool: see the Ω through it
compliance:             # the gear springs of ur5_strainwave_p2p (sources and assumptions there)
  stiffness: 20000      # [N·m/rad]
  damping: 10           # [N·m·s/rad]
timestep: 0.000125      # [s]
control_period: 0.000125  # [s]
hold: 1.0               # [s]
band: 0.0001            # settling band on the tool [m]
