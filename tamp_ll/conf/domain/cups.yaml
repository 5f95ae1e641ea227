# Cups (paper appendix): 4-5 square cups into a cupboard flush with one of the room's walls.
# A cup is picked only across its handle (local +x edge): the gripper must cross that edge,
# its tip end at most handle_band behind it, and the holding angle obey |theta| <= max_hold_angle.
# Calibrated with sampler=uniform, B=10000, M=100, 50 problems, seed 0 (docs/planar_suite.md):
# 82% solved, ~2,100 samples per solved problem. Without handle_clearance many handles faced a
# wall or another cup (25% solved), so the generator keeps the approach in front of each free.
_target_: tamp_ll.domains.planar.cups.CupsDomain
num_objects: [4, 5]
object_size: [0.5, 1.0]        # cup side (square)
container_width: [2.0, 5.0]    # cupboard depth, away from the wall
container_length: [5.0, 10.0]  # cupboard extent along the wall
handle_band: 0.2               # how far behind the handle edge the gripper tip may end
max_hold_angle: 0.5235987755982988  # pi/6
handle_clearance: 0.25         # a 4x4 square this far in front of each handle stays free
object_gap: 0.5                # minimum clearance between initial objects
num_obstacles: 0               # clutter: obstacles that are not in the goal
obstacle_size: [0.5, 1.5]
features: ${features}  # the `features` config group (conf/features/)
