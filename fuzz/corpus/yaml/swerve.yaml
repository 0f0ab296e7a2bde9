# Four-wheel independently steered (swerve) base in "plus" layout, written with symmetric
# copies: one module on the chassis x axis, copied four times about the chassis z axis
# (angle parameter `psi0`: modules at 0°, 90°, 180°, 270°).
name: swerve_yaml
parameters:
  d: 0.35       # chassis centre to steering axis (m)
  h: 0.05       # steering frame above the wheel centre (m)
  r: 0.05       # wheel radius (m)
chassis:
  inertial: { mass: 25.0, inertia: [0.78, 0, 0, 0.78, 0, 1.5] }
branches:
  - name: module
    copies: { count: 4, angle: psi0 }
    joints:
      - name: place
        type: fixed
        dh: { alpha: 0, a: d, d: 0, theta: psi0 }
      - name: steer
        type: continuous
        link: { inertial: { mass: 0.8, inertia: [0.0004, 0, 0, 0.0004, 0, 0.0004] } }
      - name: wheel
        type: continuous
        origin: { xyz: [0, 0, -h], rpy: [pi/2, 0, 0] }
        wheel: { radius: r, width: 0.04 }
        link: { inertial: { mass: 0.6, inertia: [0.0005, 0, 0, 0.0005, 0, 0.00075] } }
