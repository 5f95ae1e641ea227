# Ablation: the aux head learns a single label, the distance of the navigation target, gripper
# tip or placed centre to its object (cups: the handle edge; trays: the nearer pocket),
# normalized by the mean |d1 - d2| over random pairs.
_target_: tamp_ll.samplers.weighting.DistanceWeighting
