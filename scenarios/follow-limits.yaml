# awr simulate --scenario scenarios/follow-limits.yaml (docs/planning.md): the paper's
# experiment with Scheme II following the distance from the joint limits as well as the
# hips' references θ_i1 = (2π/3)·sin(t). The hips' limits are ±2.2 rad, so the paper's
# amplitude of 2.09 rad comes within 0.11 rad of them; the index pulls them towards the
# middle of their range. Everything else is scenarios/paper-circle.yaml's.
name: follow-limits
duration: 7.0          # s (paper)
dt: 0.001              # s, RK4 integration step; the controller runs at every step
transient: 2.0         # s; "after the transient" metrics use t >= 2 s
path:
  center: [0.5, 0.0]   # m (paper)
  radius: 1.0          # m (paper)
  # One full lap in the 7 s of the run, counter-clockwise (0.898 rad/s, 0.90 m/s): the
  # paper's Fig. 6 shows the robot going round the circle once.
  angular_speed: 0.8975979010256552
  # The reference starts at the circle point closest to the start pose, (-0.5, 0).
  start_angle: 3.141592653589793
heading:
  # The ROAMeR is omnidirectional: it keeps its heading while it translates (ψ_r = 0).
  # `tangent` would make it face along the path instead.
  mode: constant
  value: 0.0
start:
  pose: [0.0, 0.0, 0.0]   # x, y, ψ: the world origin, 0.5 m inside the circle
posture:
  amplitude: 2.0943951023931953   # 2π/3 rad (paper)
  frequency: 1.0                  # rad/s: θ_i1 = A sin(ω t) (paper: sin t)
gains:
  k_xi: [4.0, 4.0, 4.0]   # 1/s, path following (Eq. 20)
  k_eta: 10.0             # 1/s, posture regulation (Eq. 19), Scheme I
  # K of V = K Σ (θ_i1 - θ_i1^d)² in Scheme II (Eq. 24). Large on purpose: only the
  # null-space part of Z = -∇V reaches the hips, and for the ROAMeR that is 1/(38 + 12 c2)
  # of it, 2–4 % (docs/simulation.md); K = 10⁴ gives an effective hip gain of 400–800 1/s.
  k_v: 10000.0
  # Extension, off: also add the reference posture rate to Z (the paper's Z is -∇V only).
  posture_feedforward: false
actuator:
  model: first_order      # or `ideal` (joint rates follow commands exactly)
  tau: 0.005              # s, velocity time constant of each joint drive
  accel_limit: 500.0      # rad/s², per joint
  kp: 5.0                 # PI velocity loop around the drive (with command feed-forward)
  ki: 50.0
noise:
  pose_sigma: 0.0         # m and rad, Gaussian noise on the sensed pose (deterministic seed)
  seed: 1
wheel_radius_error: 0.0   # relative error of the true wheel radius (0.02 = 2 % larger)
follow:
  # Weight of the joint-limit index −Σ (θ_i1/2.2)² added to Scheme II's Z = −∇V: its
  # gradient −2θ/2.2² against K_V's −2K(θ − θ_d) settles the hips at θ_d/(1 + w/(K·2.2²)),
  # 0.8 θ_d for w = 0.25·K·2.2² = 12100.
  joint_limits: 12100.0
