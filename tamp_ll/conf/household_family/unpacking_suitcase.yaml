# unpacking_suitcase: open the suitcase, 1-2 clothes onto the bed, 3-4 shoes under it.
# Calibrated (docs/household.md): hand-crafted sampler, B=1000, M=10, 48 problems, seed 0:
# 100% solved, 238 (above the band) samples per solved problem.
_target_: tamp_ll.domains.household.unpacking_suitcase.UnpackingSuitcase
settle_steps: 20
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [2, 3]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_clothes: [1, 2]
num_shoes: [3, 4]
clothing_extents: [[0.24, 0.3], [0.2, 0.25], [0.03, 0.05]]
shoe_extents: [[0.26, 0.3], [0.1, 0.12], [0.12, 0.16]]
bed_extents: [[1.9, 2.0], [1.2, 1.6], [0.45, 0.55]]   # length from the wall, width, height
suitcase_extents: [[0.9, 1.0], [0.55, 0.6], [0.22, 0.26]]
