# Type (2,0): two fixed wheels on one axle (driven) and a passive castor.
name: unicycle
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: left
    joints:
      - { name: left, type: continuous, origin: { xyz: [0, 0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: right
    joints:
      - { name: right, type: continuous, origin: { xyz: [0, -0.2, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: caster
    joints:
      - { name: caster_swivel, type: continuous, origin: { xyz: [-0.3, 0, 0] }, actuated: false }
      - { name: caster, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: false }
