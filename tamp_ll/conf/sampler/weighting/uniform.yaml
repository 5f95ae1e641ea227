# Ablation: every available component weighs the same.
_target_: tamp_ll.samplers.weighting.UniformWeighting
