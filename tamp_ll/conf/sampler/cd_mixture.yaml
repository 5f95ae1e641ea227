# Cross-domain mixture (offline study "CD mixture"): specialized + cross-domain generic + base
# sampler, weighted per call like `mixture`.
defaults:
  - weighting: geometric
_target_: tamp_ll.samplers.mixture.MixtureSampler
checkpoint: null
base_sampler: auto           # auto (hand-crafted where the domain has one, else uniform) | uniform | handcrafted
candidate_batch_size: null   # null: model.candidate_batch_size of the bank (25) | auto: M (planner.max_samples_per_step) x candidates per call | a positive integer
training_scope: all          # offline study: generic models see every domain's data
reuse_unchosen: false      # true: unchosen candidates wait for the next call (fewer reverse passes)
proposal_precheck: auto      # auto (on for features=scene, off for operator) | true | false: redraw learned proposals the domain rejects (household NavigateTo base collisions), each draw charged to B
base_share: 0.0              # the paper's 0 | a share in (0, 1) of calls given to the base sampler before any weighting (exploration, issue 32)
