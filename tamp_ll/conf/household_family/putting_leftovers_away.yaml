# putting_leftovers_away: open the fridge, put 2-3 leftovers from the table in it, close it.
# Calibrated (docs/household.md): hand-crafted sampler, B=1000, M=10, 48 problems, seed 0:
# 92% solved, 230 samples per solved problem.
_target_: tamp_ll.domains.household.putting_leftovers_away.PuttingLeftoversAway
settle_steps: 20
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [1, 2]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_items: [3, 4]
item_extents: [[0.12, 0.2], [0.12, 0.18], [0.08, 0.2]]
table_extents: [[0.8, 1.0], [1.2, 1.5], [0.72, 0.76]]
fridge_extents: [[0.45, 0.55], [0.5, 0.6], [1.3, 1.5]]   # depth, width, height; 3 levels
