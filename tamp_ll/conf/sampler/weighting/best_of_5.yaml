# The paper's geometric weighting, but each learned component proposes 5 candidates per call
# and the one with the lowest aux error stands for it (the authors' unreported
# ebm_aux_n_samples option): 5x the candidates, better-scored proposals.
_target_: tamp_ll.samplers.weighting.GeometricWeighting
candidates_per_component: 5
