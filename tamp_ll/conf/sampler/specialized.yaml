# A diffusion model per typed operator (Pick[book]); the base sampler where none is trained.
# experiment=solve needs a trained bank: sampler.checkpoint=<run dir of experiment=offline>/bank.pt
_target_: tamp_ll.samplers.learned.DiffusionSampler
pooling: specialized
checkpoint: null
base_sampler: auto           # auto (hand-crafted where the domain has one, else uniform) | uniform | handcrafted
candidate_batch_size: null   # null: model.candidate_batch_size of the bank (25) | auto: M (planner.max_samples_per_step) x candidates per call | a positive integer
training_scope: domain       # offline study: trained on the evaluated domain's data
proposal_precheck: auto      # auto (on for features=scene, off for operator) | true | false: redraw learned proposals the domain rejects (household NavigateTo base collisions), each draw charged to B
