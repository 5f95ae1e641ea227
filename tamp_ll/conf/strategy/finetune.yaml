# From the previous weights and Adam state, on the new cycle's data only, model.epochs.
_target_: tamp_ll.learning.strategies.FinetuneStrategy
