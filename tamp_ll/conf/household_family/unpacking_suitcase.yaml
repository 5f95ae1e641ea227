# unpacking_suitcase: open the suitcase, 1-2 clothes and 0-1 teddy onto the bed, 2-3 shoes
# under it. Rule (docs/household.md): the bed is low (its 0.3 m mattress and frame leave
# 0.2-0.25 m under it) and Under means wholly under the frame, so a shoe goes under only
# held low; a grasp from high above, fine for taking it out of the suitcase, is a dead end
# found at PlaceUnder two steps later. The teddy is pybullet_data's teddy_vhacd.urdf.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 75% solved, 619 samples per attempted problem
# (492 per solved).
_target_: tamp_ll.domains.household.unpacking_suitcase.UnpackingSuitcase
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [2, 3]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_clothes: [1, 2]
num_shoes: [2, 3]                 # 3-4 with the lower bed: 21% (24 problems) since issue 18
num_toys: [0, 1]
clothing_extents: [[0.24, 0.3], [0.2, 0.25], [0.03, 0.05]]
shoe_extents: [[0.26, 0.3], [0.1, 0.12], [0.11, 0.14]]
toy_scale: [2.0, 2.5]             # globalScaling: 0.15-0.19 x 0.19-0.24 x 0.12-0.15
bed_extents: [[1.9, 2.0], [1.2, 1.6], [0.5, 0.55]]   # length from the wall, width, height
suitcase_extents: [[0.9, 1.0], [0.55, 0.6], [0.22, 0.26]]
features: ${features}  # the `features` config group (conf/features/)
