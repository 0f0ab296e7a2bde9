name: flat_axle
parameters: { r: 0.1 }
branches:
  - name: main
    joints:
      - { name: wheel, type: continuous, origin: { xyz: [0, 0, 0.1] }, axis: [0, 0, 1], wheel: { radius: r } }
