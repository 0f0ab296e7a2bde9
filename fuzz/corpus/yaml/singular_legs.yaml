# A constructed robot with known singular configurations: the ROAMeR with its caster trail
# l2 set to 0, so each wheel steers about its own contact point. Then Q_i = [[-l1 s2, 0, -r],
# [-l1 c2, 0, 0]]: det(Q_i Q_iᵀ) = r² l1² c2², zero exactly where steer_i = ±π/2 (the leg
# along the wheel's rolling direction, so neither the hip nor the steering can move the
# contact sideways), and Scheme I's Q_C = [[0, -r], [0, 0]] is singular everywhere.
name: singular_legs
parameters:
  l0: 0.2    # chassis centre to hip axis (m)
  l1: 0.3    # leg: hip axis to steering axis (m)
  l2: 0.0    # no caster trail: the steering axis passes through the wheel centre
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
