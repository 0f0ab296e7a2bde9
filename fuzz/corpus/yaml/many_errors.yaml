name: many_errors
parameters: { r: 0.05, l: 0.1 }
branches:
  - name: a
    joints:
      - { name: hip, type: hinge, dh: { alpha: 0, a: l, d: 0, theta: 0 } }
      - { name: wheel, type: continuous, axis: [0, 0, 0], wheel: { radius: rr } }
  - name: b
    joints:
      - { name: hip, type: revolute, origin: { xyz: [0, 0, zz] } }
      - { name: wheel_b, type: continuous, origin: { rpy: [pi/2, 0, 0] }, wheel: { radius: -r } }
