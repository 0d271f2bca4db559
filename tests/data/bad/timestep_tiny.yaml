# expect: timestep_tiny.yaml:7: timestep: 1e-09 s gives 3e+09 physics steps (3 s simulated); a run takes at most 20000000
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
timestep: 1e-9
control_period: 0.001
