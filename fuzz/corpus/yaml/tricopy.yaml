# Three copies without an angle parameter: the copies are rotated by constant angles.
name: tricopy
parameters: { r: 0.04 }
branches:
  - name: arm
    copies: { count: 3 }
    joints:
      - { name: steer, type: revolute, origin: { xyz: [0.3, 0, 0] }, limits: { lower: -1.5, upper: 1.5, velocity: 2 } }
      - { name: spin, type: continuous, origin: { xyz: [0, 0, -0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
