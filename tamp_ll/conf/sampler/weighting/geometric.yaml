# The paper's weighting: 1 / (normalized aux error + 1e-6); the base sampler's error is sqrt(D).
_target_: tamp_ll.samplers.weighting.GeometricWeighting
candidates_per_component: 1   # >1: each learned component's best-scored of n candidates stands for it
