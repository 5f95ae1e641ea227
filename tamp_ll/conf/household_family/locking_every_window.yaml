# locking_every_window: close and lock each of 2-3 open windows; a dresser stands under some.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 65% solved, 569 samples per attempted problem
# (332 per solved).
_target_: tamp_ll.domains.household.locking_every_window.LockingEveryWindow
settle_steps: 240
room_width: [3.5, 5.0]
room_length: [3.5, 5.0]
num_clutter: [1, 2]
clutter_extents: [[0.3, 0.6], [0.3, 0.6], [0.4, 1.0]]
num_windows: [2, 3]
window_extents: [[0.04, 0.04], [0.6, 1.0], [0.6, 0.9]]
sill_height: [0.8, 1.0]
dresser_probability: 0.7
dresser_extents: [[0.55, 0.7], [0.9, 1.3], [0.6, 0.75]]   # below the sill
features: ${features}  # the `features` config group (conf/features/)
