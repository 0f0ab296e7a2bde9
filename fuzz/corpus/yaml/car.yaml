# Type (1,1): two fixed rear wheels on one axle and one centred steerable front wheel (a tricycle).
name: car
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: rear_left
    joints:
      - { name: rear_left, type: continuous, origin: { xyz: [0, 0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: rear_right
    joints:
      - { name: rear_right, type: continuous, origin: { xyz: [0, -0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: front
    joints:
      - { name: front_steer, type: revolute, origin: { xyz: [0.4, 0, 0] }, limits: { lower: -1.5, upper: 1.5 } }
      - { name: front, type: continuous, origin: { xyz: [0, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
