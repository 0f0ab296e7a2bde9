# awr plan robots/quad_roamer.urdf --posture hip_f --posture hip_l --posture hip_b
#   --posture hip_r --scenario scenarios/quad-corridor.yaml (docs/planning.md)
#
# The four-legged base (robots/quad_roamer.urdf; the URDF does not name its posture joints,
# the flags do) drives down a corridor that narrows from 1.5 m to 0.95 m and widens again;
# its side legs, straight out 1.2 m across, must fold towards the front and back to pass.
# In the wide part after the narrows it carries 3 kg offset to its right and back.
name: quad-corridor
path:
  waypoints: [[0.0, 0.0], [4.0, 0.0]]
  speed: 0.35
  ramp: 1.0
  heading: 0.0
corridor:
  # [distance along the path (m), width (m)], linear in between
  width: [[0.0, 1.5], [1.2, 1.5], [1.6, 0.95], [2.4, 0.95], [2.8, 1.5], [4.0, 1.5]]
  thickness: 0.1
clearance: 0.02
payload:
  - { mass: 3.0, offset: [-0.1, -0.15], from: 10.0, to: 14.0 }
com_height: 0.12
settle: 1.0
plan:
  singularity: 0.005                    # least distance from the singular configurations while moving (docs/planning.md)
