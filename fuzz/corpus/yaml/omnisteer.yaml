# Type (2,1): one centred steerable wheel (steered and driven) and two passive castors.
name: omnisteer
parameters: { r: 0.05 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: front
    joints:
      - { name: front_steer, type: revolute, origin: { xyz: [0.3, 0, 0] }, limits: { lower: -1.5, upper: 1.5 } }
      - { name: front, type: continuous, origin: { xyz: [0, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
  - name: cl
    joints:
      - { name: cl_swivel, type: continuous, origin: { xyz: [-0.2, 0.2, 0] }, actuated: false }
      - { name: cl, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: false }
  - name: cr
    joints:
      - { name: cr_swivel, type: continuous, origin: { xyz: [-0.2, -0.2, 0] }, actuated: false }
      - { name: cr, type: continuous, origin: { xyz: [-0.04, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: r }, actuated: false }
