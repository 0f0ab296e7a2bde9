# Straight lines with turns: 1.5 m ahead, a left turn of 90° on a 0.5 m radius, 1 m ahead, a
# right turn of 90° on 0.3 m, 1 m ahead; from rest to rest at up to 0.4 m/s, 0.4 m/s² along
# the path and 0.2 m/s² on the turns. Facing along the path.
name: lines
duration: 16.0         # s
dt: 0.001              # s
transient: 3.0         # s
reference:
  kind: lines
  start: [0.0, 0.0, 0.0]     # x, y (m), direction (rad)
  segments:
    - {forward: 1.5}
    - {turn: 1.5707963267948966, radius: 0.5}
    - {forward: 1.0}
    - {turn: -1.5707963267948966, radius: 0.3}
    - {forward: 1.0}
  max_speed: 0.4
  max_accel: 0.4
  max_lateral_accel: 0.2
heading:
  mode: tangent
  value: 0.0
start:
  pose: [-0.1, 0.1, 0.0]
gains:
  k_xi: [4.0, 4.0, 4.0]
  k_eta: 10.0
  k_v: 10000.0
actuator:
  model: first_order
  tau: 0.005
  accel_limit: 500.0
  kp: 5.0
  ki: 50.0
noise:
  pose_sigma: 0.0
  seed: 1
