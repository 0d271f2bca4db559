# expect: disturbance_unknown_key.yaml:8: disturbances.torque_impulse: unknown key (known here: sensor_noise, torque_impulses, payload_change, stop)
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
disturbances:
  torque_impulse:
    - {joint: 1, time: 0.5, duration: 0.01, torque: 20}
