# Fresh weights and optimizer, input ranges refitted, on all data so far, model.epochs.
_target_: tamp_ll.learning.strategies.RetrainStrategy
buffer_size: null   # null: all old data; N: a reservoir sample of N rows
