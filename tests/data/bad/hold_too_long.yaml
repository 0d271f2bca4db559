# expect: hold_too_long.yaml:7: hold / control_period: 99999 s after the 2 s move, sampled every 0.001 s, records 1e+08 rows, about 42.2 GB of run.h5; a run writes at most 4.29 GB
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
hold: 99999
