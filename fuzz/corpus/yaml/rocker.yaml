# A planar-looking but spatial two-wheel rocker: the rocker joint is shared by both wheels.
name: rocker
parameters: { r: 0.06, a: 0.15 }
chassis:
  inertial: { mass: 2.0, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
branches:
  - name: front
    joints:
      - { name: rocker, type: continuous, origin: { xyz: [0, 0.2, 0] }, axis: [0, 1, 0], actuated: false }
      - { name: front_wheel, type: continuous, origin: { xyz: [a, 0, -0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: back
    from: rocker
    joints:
      - { name: back_wheel, type: continuous, origin: { xyz: [-a, 0, -0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
