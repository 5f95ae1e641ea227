# throwing_away_leftovers: open the trash can, throw in 2-3 leftovers (counter, under the table).
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 54% solved, 685 samples per attempted problem
# (418 per solved).
_target_: tamp_ll.domains.household.throwing_away_leftovers.ThrowingAwayLeftovers
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [0, 1]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_items: [2, 3]
items_under_table: [0, 1]
item_extents: [[0.1, 0.16], [0.1, 0.16], [0.04, 0.1]]
counter_extents: [[0.55, 0.65], [1.2, 1.6], [0.85, 0.9]]
coffee_table_extents: [[0.6, 0.8], [0.9, 1.1], [0.4, 0.45]]
trash_extents: [[0.38, 0.44], [0.38, 0.44], [0.5, 0.6]]
features: ${features}  # the `features` config group (conf/features/)
