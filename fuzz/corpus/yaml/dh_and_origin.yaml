name: dh_and_origin
parameters: { r: 0.05 }
branches:
  - name: leg
    joints:
      - name: wheel
        type: continuous
        dh: { alpha: pi/2, a: 0.1, d: 0, theta: 0 }
        origin: { xyz: [0.1, 0, 0], rpy: [pi/2, 0, 0] }
        wheel: { radius: r }
