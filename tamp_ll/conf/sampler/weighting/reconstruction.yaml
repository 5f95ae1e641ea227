# Ablation: the aux head reconstructs x from (x, phi); error ||x - x_hat|| over the mean
# ||x1 - x2|| of random pairs (the base component scores 1).
_target_: tamp_ll.samplers.weighting.ReconstructionWeighting
