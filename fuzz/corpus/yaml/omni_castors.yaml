# Type (3,0): three actuated off-centred castors (trail 0.04 m), no fixed or centred steerable wheel.
name: omni_castors
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: c1
    joints:
      - { name: c1_swivel, type: continuous, origin: { xyz: [0.3, 0, 0] }, actuated: true }
      - { name: c1, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: true }
  - name: c2
    joints:
      - { name: c2_swivel, type: continuous, origin: { xyz: [-0.15, 0.26, 0] }, actuated: true }
      - { name: c2, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: true }
  - name: c3
    joints:
      - { name: c3_swivel, type: continuous, origin: { xyz: [-0.15, -0.26, 0] }, actuated: true }
      - { name: c3, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: true }
