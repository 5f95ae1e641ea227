# Books (paper appendix): 4-5 books packed onto one shelf.
# Calibrated with sampler=uniform, B=10000, M=100, 50 problems, seed 0 (docs/planar_suite.md):
# 88% solved, ~1,900 samples per solved problem; the paper's ranges as is.
_target_: tamp_ll.domains.planar.books.BooksDomain
num_objects: [4, 5]
object_width: [0.5, 1.0]
object_length: [1.0, 1.5]
container_width: [2.0, 5.0]
container_length: [5.0, 10.0]
object_gap: 0.5        # minimum clearance between initial objects
num_obstacles: 0       # clutter: obstacles that are not in the goal
obstacle_size: [0.5, 1.5]
features: ${features}  # the `features` config group (conf/features/)
