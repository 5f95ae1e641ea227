# @package _global_
# Estimate the aux normalization n_d per controller by simulation (cached under
# aux_norm.cache_dir, keyed by the resolved domain config and seed); writes aux_norm.json.
runner: tamp_ll.experiments.aux_norm
