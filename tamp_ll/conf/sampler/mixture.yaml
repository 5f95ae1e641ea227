# Mixture of specialized, generic and uniform, weighted by aux-head reliability.
# Needs a trained bank: sampler.checkpoint=<run dir of experiment=offline>/bank.pt
_target_: tamp_ll.samplers.bank.BankSampler
mode: mixture
checkpoint: null
candidate_batch_size: null   # null: model.candidate_batch_size of the bank
