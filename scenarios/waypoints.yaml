# A waypoint path for any planar robot: straight lines between the waypoints, each corner
# blended by an arc of 0.4 m tangent to both sides, timed from rest to rest at up to
# 0.5 m/s with 0.5 m/s² along the path and 0.3 m/s² sideways on the arcs (so 0.35 m/s
# through a 0.4 m corner). Facing along the path. docs/simulation.md describes every kind.
name: waypoints
duration: 20.0         # s (the speed profile ends at 16.1 s)
dt: 0.001              # s
transient: 3.0         # s
reference:
  kind: waypoints
  points:              # [x, y] m
    - [0.0, 0.0]
    - [2.0, 0.0]
    - [2.5, 1.5]
    - [0.5, 2.0]
    - [-0.5, 1.0]
  corner_radius: 0.4         # m
  max_speed: 0.5             # m/s
  max_accel: 0.5             # m/s², along the path
  max_lateral_accel: 0.3     # m/s², on the arcs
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
