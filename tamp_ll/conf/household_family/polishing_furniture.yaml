# polishing_furniture: clean 3 dusty pieces with the rag, then leave it by the sink.
# Rule (docs/household.md): Clean wipes with the rag pressed flat under the hand (the hand
# over the rag's face, its underside at most 1 cm above the rag's top: world.WIPE_GAP). Grasp
# takes any hold within 5 cm, so a rag pinched by its edge or held from above fails every
# Clean after it, and only backtracking past the NavigateTo in between re-grasps it. A
# bigger rag leaves more holds over its face (easier). The coffee table is pybullet_data's
# table/table.urdf at globalScaling coffee_table_scale.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 71% solved, 586 samples per attempted problem
# (416 per solved).
_target_: tamp_ll.domains.household.polishing_furniture.PolishingFurniture
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [2, 3]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_dusty: [3, 3]                 # table, shelf, dresser
furniture_extents: [[0.4, 0.6], [0.8, 1.2], [0.7, 0.9]]    # shelf and dresser
coffee_table_scale: [0.62, 0.72]  # globalScaling of table.urdf: 0.93-1.08 x 0.62-0.72 x 0.39-0.45
counter_extents: [[0.55, 0.65], [2.2, 2.6], [0.85, 0.9]]
sink_extents: [[0.3, 0.35], [0.35, 0.4], [0.04, 0.06]]
rag_extents: [[0.14, 0.18], [0.14, 0.18], [0.01, 0.02]]
features: ${features}  # the `features` config group (conf/features/)
