# Cross-domain generic: per controller, trained on every domain's data (offline study "CD generic").
# experiment=solve needs a trained bank: sampler.checkpoint=<run dir of experiment=offline>/bank.pt
_target_: tamp_ll.samplers.learned.DiffusionSampler
pooling: generic
checkpoint: null
base_sampler: auto           # auto (hand-crafted where the domain has one, else uniform) | uniform | handcrafted
candidate_batch_size: null   # null: model.candidate_batch_size of the bank (25) | auto: M (planner.max_samples_per_step) x candidates per call | a positive integer
training_scope: all          # offline study: trained on every domain's data pooled
proposal_precheck: auto      # auto (on for features=scene, off for operator) | true | false: redraw learned proposals the domain rejects (household NavigateTo base collisions), each draw charged to B
