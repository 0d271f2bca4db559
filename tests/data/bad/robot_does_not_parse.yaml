# expect: robot_does_not_parse.yaml:3: robot: 
# expect: robots/broken.urdf: malformed XML at line 5, column 1
robot: robots/broken.urdf
start: [0.0]
goal:  [1.0]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
