# expect: disturbance_stop_after_move.yaml:8: disturbances.stop: stop time = 2.5 s: must be after the start and before the end of the 2 s move (a stop while it moves) (quintic)
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
disturbances:
  stop: {time: 2.5}
