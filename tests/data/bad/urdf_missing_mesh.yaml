# expect: link 'arm': mesh 'meshes/no_such_arm.stl' not found (looked for 
robot: robots/missing_mesh.urdf
start: [0.0]
goal:  [1.0]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
