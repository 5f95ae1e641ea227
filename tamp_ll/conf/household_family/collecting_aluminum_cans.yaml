# collecting_aluminum_cans: 3-4 cans from a table, the floor and under the table into a bin.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 81% solved, 492 samples per attempted problem
# (375 per solved).
_target_: tamp_ll.domains.household.collecting_aluminum_cans.CollectingAluminumCans
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [0, 1]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_cans: [3, 4]
cans_on_table: [1, 2]
cans_under_table: [0, 1]
can_extents: [[0.06, 0.07], [0.06, 0.07], [0.11, 0.13]]   # diameter (x), unused y, height
table_extents: [[0.6, 0.8], [1.0, 1.4], [0.7, 0.75]]
bin_extents: [[0.3, 0.36], [0.3, 0.36], [0.45, 0.55]]
features: ${features}  # the `features` config group (conf/features/)
