# The domain's hand-crafted sampler (household scenes): the base sampler there.
_target_: tamp_ll.samplers.handcrafted.HandcraftedSampler
