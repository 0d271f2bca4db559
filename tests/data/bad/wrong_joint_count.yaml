# expect: wrong_joint_count.yaml:3: start: 3 values for a robot with 6 joints
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0]
goal:  [1.0, -0.6, 0.4]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
