# Regression: SCARA, computed torque, controller's payload 20% light (1.0 kg believed, 1.25 kg carried).
name: reg_scara_ct
robot: ../../models/scara/scara.xml
start: [-0.8, 1.2, 0.02, 0.0]
goal:  [0.9, -0.6, 0.12, 1.2]
profile:
  type: scurve
  vmax: [3.0, 3.0, 0.8, 5.0]
  amax: [15, 15, 4, 25]
  jmax: [150, 150, 40, 250]
controller: {type: computed_torque, kp: 900, kd: 60, payload_mass: 1.0}
payload: {mass: 1.25}
hold: 0.6
checks:
  # computed torque without integral action holds a static offset when its payload is wrong:
  # no profile settles within 0.1 mm (measured offset ~0.8 mm)
  - metric: settling.settled
    profile: scurve
    max: 0
  - metric: tracking.tool_max
    profile: quintic
    min: 0.0005
    max: 0.0012             # measured 0.82 mm; x1.5
  # but the residual vibration still depends on the profile (measured from the arrival on:
  # 0.0138 vs 0.0986 mm)
  - compare: settling.residual_pp
    lower: septic
    than: trapezoidal
    by: 0.5
