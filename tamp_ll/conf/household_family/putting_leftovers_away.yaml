# putting_leftovers_away: open the fridge, put 2-3 leftovers and 0-1 mug from the table in it,
# close it. Rule (docs/household.md): the fridge door has a shelf per level on its inside
# that reaches 3 cm into the level when closed (bodies.DOOR_BIN_DEPTH). PlaceInside accepts
# any spot inside, but a leftover left at the front of a level keeps the door from closing:
# a dead end found only at the final Close, too many steps later to undo.
# The mug is pybullet_data's objects/mug.urdf at globalScaling mug_scale.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 56% solved, 675 samples per attempted problem
# (421 per solved).
_target_: tamp_ll.domains.household.putting_leftovers_away.PuttingLeftoversAway
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [1, 2]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_items: [2, 3]
item_extents: [[0.12, 0.2], [0.12, 0.18], [0.08, 0.2]]
num_mugs: [0, 1]
mug_scale: [1.1, 1.5]             # globalScaling: 0.09-0.12 x 0.13-0.18 x 0.11-0.15
table_extents: [[0.8, 1.0], [1.2, 1.5], [0.72, 0.76]]
fridge_extents: [[0.45, 0.55], [0.5, 0.6], [1.3, 1.5]]   # depth, width, height; 3 levels
features: ${features}  # the `features` config group (conf/features/)
