# A figure-eight (lemniscate of Gerono) for any planar robot: 4 m wide, 2 m high, one eight
# in 24 s (top speed 0.74 m/s at the crossing), facing along the path, so a differential
# drive can follow it as well as an omnidirectional robot (`awr simulate ROBOT --scenario
# scenarios/figure-eight.yaml`). docs/simulation.md describes every reference kind.
name: figure-eight
duration: 24.0         # s: one eight
dt: 0.001              # s
transient: 3.0         # s
reference:
  kind: figure_eight
  center: [0.0, 0.0]   # m, where the path crosses itself (the reference at t = 0)
  width: 4.0           # m, along x
  height: 2.0          # m, along y
  period: 24.0         # s per eight
heading:
  mode: tangent        # face along the path (heading at t = 0: 45°)
  value: 0.0
start:
  pose: [-0.1, -0.1, 0.785398]   # 0.14 m from the reference, facing along it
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
