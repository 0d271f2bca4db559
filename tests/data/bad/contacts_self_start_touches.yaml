# expect: contacts_self_start_touches.yaml:5: start: with contacts: self, upper_arm_link and wrist_2_link touch (78.4 mm deep; 5 contacts) there
# the elbow folded at 3 rad lays the wrist on the upper arm: with the links colliding
# (adjacent ones excluded) the move would begin in a collision
robot: ../../../models/ur5/ur5.urdf
start: [0.0, -1.5708, 3.0, 0.0, 0.0, 0.0]
goal:  [1.0, -0.6, 0.4, -1.2, -1.0, 0.8]
profile: {type: scurve, vmax: 1.0, amax: 2.0, jmax: 10.0}
controller: {type: pd, kp: 2000, kd: 100}
timestep: 0.001
control_period: 0.001
hold: 0.5
contacts: self
