# organizing_file_cabinet: open a file cabinet, put 1-2 folders from a desk in it, close it.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 56% solved, 636 samples per attempted problem
# (353 per solved).
_target_: tamp_ll.domains.household.organizing_file_cabinet.OrganizingFileCabinet
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [0, 1]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_folders: [1, 2]               # 2-3 folders: 25% (24 problems) since issue 18
folder_extents: [[0.3, 0.32], [0.22, 0.24], [0.01, 0.02]]
desk_extents: [[0.6, 0.7], [1.0, 1.3], [0.72, 0.76]]
cabinet_extents: [[0.45, 0.5], [0.45, 0.5], [0.7, 0.8]]   # depth, width, height; 2 drawers
features: ${features}  # the `features` config group (conf/features/)
