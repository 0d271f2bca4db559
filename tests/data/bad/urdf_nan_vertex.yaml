# expect: urdf_nan_vertex.yaml:3: robot: 
# expect: vertex 0 of mesh 0 is (nan, 0, 0), not finite
robot: robots/nan_mesh.urdf
start: [0.0]
goal:  [1.0]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: 10}
