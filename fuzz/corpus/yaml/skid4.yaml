# Four fixed wheels (a skid-steer base): along a line only without slip.
name: skid4
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: fl
    joints:
      - { name: fl, type: continuous, origin: { xyz: [0.25, 0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: fr
    joints:
      - { name: fr, type: continuous, origin: { xyz: [0.25, -0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: bl
    joints:
      - { name: bl, type: continuous, origin: { xyz: [-0.25, 0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: br
    joints:
      - { name: br, type: continuous, origin: { xyz: [-0.25, -0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
