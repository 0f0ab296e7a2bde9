# Radii of the mesh wheels of mesh_wheels.urdf.
wheels:
  left_wheel_joint: 0.1
  right_wheel_joint: 0.1
