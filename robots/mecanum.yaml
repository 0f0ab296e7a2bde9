# A four-wheel mecanum base (the Swedish wheels of Campion, Bastin and d'Andrea-Novel's
# fourth class): fixed wheels at the corners of a 0.5 m × 0.4 m rectangle, axles along the
# chassis y axis, rollers at ±45° to the rolling direction in the usual "X" arrangement, so
# the base moves in every direction with no steering. Each wheel keeps one constraint row,
# `wheel_*.a`: no slip along its roller axis.
name: mecanum
parameters:
  a: 0.25       # chassis centre to the front/rear axle (m)
  b: 0.2        # chassis centre to a wheel's mid-plane (m)
  r: 0.05       # wheel radius (m)
chassis:
  inertial: { mass: 20.0, inertia: [0.35, 0, 0, 0.5, 0, 0.8] }
branches:
  - name: front_left
    joints:
      - name: wheel_fl
        type: continuous
        origin: { xyz: [a, b, 0], rpy: [-pi/2, 0, 0] }
        wheel: { radius: r, width: 0.05, roller: -pi/4 }
  - name: front_right
    joints:
      - name: wheel_fr
        type: continuous
        origin: { xyz: [a, -b, 0], rpy: [-pi/2, 0, 0] }
        wheel: { radius: r, width: 0.05, roller: pi/4 }
  - name: rear_left
    joints:
      - name: wheel_rl
        type: continuous
        origin: { xyz: [-a, b, 0], rpy: [-pi/2, 0, 0] }
        wheel: { radius: r, width: 0.05, roller: pi/4 }
  - name: rear_right
    joints:
      - name: wheel_rr
        type: continuous
        origin: { xyz: [-a, -b, 0], rpy: [-pi/2, 0, 0] }
        wheel: { radius: r, width: 0.05, roller: -pi/4 }
