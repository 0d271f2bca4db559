# scenarios/omega_ur5_topp.yaml (the Omega at the actuators' limits) on the strain-wave UR5 of
# scenarios/omega_ur5_strainwave.yaml: what the time-optimal bound does to an arm that rings.
# `trajsim compare scenarios/omega_ur5_strainwave_topp.yaml --profiles topp,bspline5`. Measured:
#   profile   move [s]  settling [s]  cycle [s]  ring p-p [mm]  saturated [s]  path max dev [mm]
#   topp      0.5932    0.993         1.586      16.5           0.414          19.76
#   bspline5  3.4675    0             3.4675     0.0024         0              1.546
# The plan is the rigid arm's (RobotPathDynamics holds the gear springs rigid); the stiff motor
# loop pushes the springs to the torque limits (saturated 0.41 s of the move), the tool leaves the
# path by 19.8 mm and rings 16.5 mm peak to peak after its 61 ms approach (the swing from the lag
# at T: 29.5 mm) at the 12.7 Hz mode for 0.99 s. Still a cycle 2.2x shorter than
# bspline5's, for a drawing no one would accept: on this arm the bound is not reachable.
name: omega_ur5_strainwave_topp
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
  type: topp            # the time-optimal motion along the cubic spline's path
  vmax: 3.141592653589793  # [rad/s] the UR5's own velocity limit
  amax: 1000.0          # [rad/s^2] no acceleration limit to speak of: the torque limits bind
  jmax: 30.0            # [rad/s^3]
  weight_time: 1.0      # W_T [1/s] of W_T T + W_J sum_j int q_j'''^2 dt
  weight_jerk: 0.001    # W_J [s^5/rad^2]
  torque_fraction: 0.9  # topp plans within 90 % of the effort limits: 10 % left to the feedback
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
checks:                 # `trajsim check scenarios/omega_ur5_strainwave_topp.yaml`
  - metric: torque.saturated_time   # [s] measured 0.414
    profile: topp
    min: 0.2                        # the actuators saturate
  - metric: path.max_deviation      # [m] measured 0.01976
    profile: topp
    min: 0.01                       # the tool leaves the path by more than 10 mm
  - metric: settling.time           # [s] measured 0.993
    profile: topp
    min: 0.5
  - compare: cycle_time             # measured 1.586 vs 3.4675 s: 54.3 % shorter
    lower: topp
    than: bspline5
    by: 0.4                         # needs 40 %
