name: zero_radius
parameters: { r: 0.0 }
branches:
  - name: main
    joints:
      - { name: wheel, type: continuous, origin: { xyz: [0, 0, 0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
