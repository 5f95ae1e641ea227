# Uniform over each controller's parameter box.
_target_: tamp_ll.samplers.uniform.UniformSampler
