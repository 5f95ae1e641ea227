# Ablation: fixed component frequencies per controller, measured on the executed plan steps of
# a reference run on the same problems (null: the same sampler with the uniform weighting).
_target_: tamp_ll.samplers.weighting.ProportionalWeighting
reference: null
