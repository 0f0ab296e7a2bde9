name: unknown_parameter
parameters: { l0: 0.2, r: 0.05 }
branches:
  - name: leg
    joints:
      - name: hip
        type: revolute
        dh: { alpha: 0, a: l1, d: 0, theta: 0 }
      - name: wheel
        type: continuous
        dh: { alpha: pi/2, a: 0, d: -height, theta: 0 }
        wheel: { radius: r }
