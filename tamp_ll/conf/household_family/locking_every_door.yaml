# locking_every_door: navigate to each of 2-3 doors and lock it; boxes crowd the doors.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 52% solved, 580 samples per attempted problem
# (194 per solved).
_target_: tamp_ll.domains.household.locking_every_door.LockingEveryDoor
settle_steps: 240
room_width: [3.5, 5.0]
room_length: [3.5, 5.0]
num_clutter: [0, 1]
clutter_extents: [[0.3, 0.6], [0.3, 0.6], [0.4, 1.0]]
num_doors: [2, 3]
door_extents: [[0.04, 0.04], [0.8, 0.95], [2.0, 2.05]]
clutter_per_door: [1, 3]
door_clutter_distance: [0.3, 0.7]   # centre of a blocker in front of its door
features: ${features}  # the `features` config group (conf/features/)
