# NSRT baseline: Gaussian regressor + classifier, by rejection (uniform where none is trained).
# Needs a trained bank: sampler.checkpoint=<run dir of experiment=offline>/bank.pt
_target_: tamp_ll.samplers.bank.BankSampler
mode: nsrt
checkpoint: null
candidate_batch_size: null   # null: model.candidate_batch_size of the bank
