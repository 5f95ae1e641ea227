# Boxes (paper appendix): 4-5 boxes whose centres must land in the pockets at the two ends of
# a long tray. Calibrated with sampler=uniform, B=10000, M=100, 50 problems, seed 0
# (docs/planar_suite.md): 88% solved, ~2,700 samples per solved problem. With the paper's full
# tray width [3, 5], 2.0-long pockets and the tray allowed against a wall it solved ~70%.
_target_: tamp_ll.domains.planar.boxes.BoxesDomain
num_objects: [4, 5]
object_width: [0.5, 1.0]
object_length: [1.0, 1.5]
container_width: [4.0, 5.0]    # tray width (paper: [3, 5]; upper part keeps the pockets roomy)
container_length: [11.0, 13.0] # tray length
pocket_length: 2.5             # depth of each end pocket along the tray's length
object_gap: 0.5                # minimum clearance between initial objects
container_wall_gap: 2.0        # tray at least this far from every wall
num_obstacles: 0               # clutter: obstacles that are not in the goal
obstacle_size: [0.5, 1.5]
features: ${features}  # the `features` config group (conf/features/)
