# Blocks (paper appendix): 9-10 small square blocks, each wholly inside a square bin.
# Calibrated with sampler=uniform, B=10000, M=100, 50 problems, seed 0 (docs/planar_suite.md):
# 86% solved, ~810 samples per solved problem (easy steps, 36 of them); the paper's ranges as is.
_target_: tamp_ll.domains.planar.blocks.BlocksDomain
num_objects: [9, 10]
object_size: [0.25, 0.5]       # block side (square)
container_size: [4.0, 6.0]     # bin side (square)
object_gap: 0.5                # minimum clearance between initial objects
container_wall_gap: 0.0        # bin at least this far from every wall
num_obstacles: 0               # clutter: obstacles that are not in the goal
obstacle_size: [0.5, 1.5]
features: ${features}  # the `features` config group (conf/features/)
