# Rough ground for a rocker-bogie rover (`awr simulate robots/rocker_bogie.urdf`): a straight
# run along world x over a 0.1 m step (the wheel radius), a 15° ramp and bumps that differ
# left and right. The rover starts on flat ground, resting on its wheels.
name: rover-terrain
duration: 16.0      # s
dt: 0.01            # s, explicit step of the kinematic plant (wheels re-placed on the ground each step)
transient: 0.5      # s
speed: 0.2          # m/s, commanded forward speed (chassis x)
start_x: 0.0        # m
k_y: 1.0            # 1/s, back onto y = 0
k_psi: 2.0          # 1/s, back to heading 0
k_steer: 10.0       # 1/s, naive controller's steering loop
k_x: 1.0            # 1/s, both controllers: back onto the commanded distance (x_ref = start_x + speed t)
gamma_rate: 0.0     # rad/s, contact angles followed as they are (no rate limit): the cap bounds the command
wheel_speed_cap: 2.0  # no wheel rim faster than 2 × the commanded speed: the command scaled as a whole where a wheel meets the step's face
terrain:
  features:
    - {kind: step, x: 0.6, height: 0.1, edge: 0.1}
    - {kind: ramp, x: 1.4, angle: 0.2617993877991494, length: 0.8}   # 15°, rising 0.214 m
    - {kind: bumps, x0: 2.6, x1: 3.4, amplitude: 0.05, wavelength: 0.4, side: 0.5}
