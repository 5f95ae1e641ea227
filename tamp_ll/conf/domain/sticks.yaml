# Sticks (paper appendix): 2-3 long sticks wholly inside a container, so they must be aligned
# with it lengthwise. Calibrated with sampler=uniform, B=10000, M=100, 50 problems, seed 0
# (docs/planar_suite.md): 80% solved, ~3,900 samples per solved problem. The paper's full
# ranges (stick w [0.5, 1], l [5, 6]; container w [3, 5], l [7, 10], anywhere) solved ~45%:
# NavigateTo faces the container's centre, so only a narrow wedge of approach directions
# aligns a held stick; the sub-ranges below and a central container widen that wedge.
_target_: tamp_ll.domains.planar.sticks.SticksDomain
num_objects: [2, 3]
object_width: [0.5, 0.6]       # paper: [0.5, 1.0]
object_length: [5.0, 5.5]      # paper: [5, 6]
container_width: [4.0, 5.0]    # paper: [3, 5]
container_length: [9.0, 10.0]  # paper: [7, 10]
object_gap: 1.0                # minimum clearance between initial objects
container_wall_gap: 3.0        # container at least this far from every wall
num_obstacles: 0               # clutter: obstacles that are not in the goal
obstacle_size: [0.5, 1.5]
features: ${features}  # the `features` config group (conf/features/)
