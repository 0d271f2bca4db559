# expect: name_dot.yaml:2: name: '.': not a directory name of its own (the name is a directory under the output root)
name: "."
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
controller: {type: pd, kp: 100, kd: 10}
profile: {type: trapezoidal, vmax: 1.5, amax: 6}
