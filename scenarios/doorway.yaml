# awr plan robots/roamer.yaml --scenario scenarios/doorway.yaml (docs/planning.md)
#
# The ROAMeR drives straight through a doorway 0.75 m wide: narrower than its footprint at
# the paper's nominal posture (hips at 0: 1.07 m across, wheels included) but wider than its
# most compact one (rear legs swept back: 0.55 m). Past the door it carries a 6 kg payload
# 0.25 m to its left. The planner chooses the three hip angles over time so that the whole
# footprint stays 3 cm clear of the walls and the least stability margin over the run is
# as large as it can be; Scheme II executes the plan.
name: doorway
path:
  waypoints: [[-1.5, 0.0], [2.0, 0.0]]   # m: 3.5 m along +x, the door at x = 0
  speed: 0.3                             # m/s cruise
  ramp: 1.0                              # s: half-cosine speed-up and slow-down
  heading: 0.0                           # rad: the ROAMeR translates, facing +x
walls:
  - name: door-left                      # the wall left of the door, 0.1 m thick
    polygon: [[-0.05, 0.375], [0.05, 0.375], [0.05, 1.5], [-0.05, 1.5]]
  - name: door-right
    polygon: [[-0.05, -1.5], [0.05, -1.5], [0.05, -0.375], [-0.05, -0.375]]
clearance: 0.03                          # m: least distance from the footprint to a wall
payload:
  - { mass: 6.0, offset: [0.0, 0.25], from: 9.0, to: 14.0 }  # kg, m (chassis frame), s
com_height: 0.15                         # m: tipping shift h·a/g of the centre of mass
settle: 1.0                              # s standing at the end
plan:
  rate_fraction: 0.4                     # of each hip's 3 rad/s
