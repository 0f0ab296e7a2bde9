# Type (1,2): two centred steerable wheels and a passive castor, no fixed wheel.
name: twosteer
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: front
    joints:
      - { name: front_steer, type: revolute, origin: { xyz: [0.3, 0, 0] }, limits: { lower: -1.5, upper: 1.5 } }
      - { name: front, type: continuous, origin: { xyz: [0, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: back
    joints:
      - { name: back_steer, type: revolute, origin: { xyz: [-0.3, 0, 0] }, limits: { lower: -1.5, upper: 1.5 } }
      - { name: back, type: continuous, origin: { xyz: [0, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: side
    joints:
      - { name: side_swivel, type: continuous, origin: { xyz: [0, 0.3, 0] }, actuated: false }
      - { name: side, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: false }
