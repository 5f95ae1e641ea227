# push (paper Fig. 2): NavigateTo(block) then Push(block, goal) upward into the goal region.
# Navigation makes the block reachable from all around (valid), but the push follows the
# robot's heading, so only approaches from below succeed. Block yaw is fixed at 0.
_target_: tamp_ll.domains.planar.push.PushDomain
block_size: [0.8, 1.2]   # block side (square)
block_x: [6.0, 14.0]     # block centre
block_y: [6.0, 8.0]
goal_size: [4.0, 3.0]    # goal region width (x) and length (y)
goal_offset: 4.5         # goal centre this far above the block centre
