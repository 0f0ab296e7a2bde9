# ROAMeR: Reconfigurable Omnidirectional Articulated Mobile Robot
# (Fu and Krovi, "Articulated Wheeled Robots: exploiting reconfigurability and redundancy").
#
# Table 1 of the paper, read as SPEC §6 erratum 1 says: each D-H row is
# Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α), and a joint's rotation acts about the z axis of
# the previous frame before its row. θ0 is the fixed mounting angle of each leg (0, 2π/3,
# 4π/3), θ1 the hip (posture) joint, θ2 the caster steering joint, φ the wheel spin.
# Table 2 gives l0, l1, l2, r and the masses. The paper leaves h (height of the hip plane
# above the wheel centre) open: 0.1 m here; the planar constraints do not depend on it.
name: roamer
parameters:
  l0: 0.2    # chassis centre to hip axis (m)
  l1: 0.3    # leg: hip axis to steering axis (m)
  l2: 0.05   # caster trail: steering axis to wheel centre (m)
  h: 0.1     # hip plane above the wheel centre (m)
  r: 0.05    # wheel radius (m)
chassis:
  name: chassis
  # 7 kg disk, radius 0.25 m, 0.05 m thick
  inertial: { mass: 7.0, com: [0, 0, 0], inertia: [0.110833, 0, 0, 0.110833, 0, 0.21875] }
  shapes:
    - { cylinder: [0.25, 0.05] }
branches:
  - name: leg
    copies: { count: 3, angle: theta0 }   # defines theta0_1 = 0, theta0_2 = 2π/3, theta0_3 = 4π/3
    joints:
      - name: mount                       # row {A0}: fixed mounting at θ0, a = l0
        type: fixed
        dh: { alpha: 0, a: l0, d: 0, theta: theta0 }
        link: { name: mount }
      - name: hip                         # row {A1}: posture joint θ1, a = l1
        type: revolute
        dh: { alpha: 0, a: l1, d: 0, theta: 0 }
        actuated: true
        posture: true
        limits: { lower: -2.2, upper: 2.2, velocity: 3.0 }
        link:
          name: leg                       # 0.237 kg rod of length l1; frame at its distal end
          inertial: { mass: 0.237, com: [-0.15, 0, 0], inertia: [0.00001, 0, 0, 0.0017775, 0, 0.0017775] }
      - name: steer                       # row {W}: caster steering θ2, α = π/2, a = l2, d = -h
        type: continuous
        dh: { alpha: pi/2, a: l2, d: -h, theta: 0 }
        actuated: true
        limits: { velocity: 30.0 }
        link: { name: caster }
      - name: wheel                       # wheel spin φ about the axle w_z
        type: continuous
        actuated: true
        limits: { velocity: 60.0 }
        wheel: { radius: r, width: 0.02 }
        link:
          name: wheel                     # 0.206 kg disk, r = 0.05 m, 0.02 m wide
          inertial: { mass: 0.206, com: [0, 0, 0], inertia: [0.0001356, 0, 0, 0.0001356, 0, 0.0002575] }
          shapes:
            - { cylinder: [0.05, 0.02] }
