# expect: disturbance_impulse_joint.yaml:9: disturbances.torque_impulses[0].joint: 6 is out of range: the robot has 6 controlled joints (0 to 5)
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
disturbances:
  torque_impulses:
    - {joint: 6, time: 0.5, duration: 0.01, torque: 20}
