# What roamer.urdf cannot say: the hips are the posture joints (paper §4).
# awr-build and the awr CLI pick up `<file>.overlay.yaml` beside a description.
posture_joints: [hip_1, hip_2, hip_3]
