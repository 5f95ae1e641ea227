# NSRT baseline (Chitnis et al. 2022): Gaussian regressor + rejection classifier per typed
# operator; the base sampler where none is trained. Hyperparameters: the nsrt group.
_target_: tamp_ll.samplers.learned.NSRTSampler
checkpoint: null
base_sampler: auto
training_scope: domain
proposal_precheck: auto      # auto (on for features=scene, off for operator) | true | false: redraw learned proposals the domain rejects (household NavigateTo base collisions), each draw charged to B
