# From the previous weights and Adam state, model.replay_epochs; each step sums the loss of
# one minibatch of new and one of old data (1:1 whatever their sizes).
_target_: tamp_ll.learning.strategies.ReplayStrategy
buffer_size: null   # null: replay all old data (the paper); N: a reservoir sample of N rows
replay_weighting: parts   # parts: old and new minibatch losses summed 1:1 (the paper) | rows: one minibatch, every row weighted the same (issue 32)
