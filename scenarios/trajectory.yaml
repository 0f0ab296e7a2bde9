# A trajectory from a file (`lane-change.csv`, next to this file): a lane change of 1 m over
# 3.6 m in 12 s, sampled every 0.25 s: columns t (s), x, y (m), heading (rad); a file may
# add columns named after posture joints (rad). Interpolated by cubic splines. Here the
# robot faces along the path (`tangent`); `mode: given` follows the file's heading column.
name: trajectory
duration: 14.0         # s (the file ends at 12 s; the reference then holds its last row)
dt: 0.001              # s
transient: 3.0         # s
reference:
  kind: trajectory
  file: lane-change.csv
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
