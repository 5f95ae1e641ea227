# @package _global_
# Plan `num_problems` fresh problems with a fixed sampler; writes metrics.jsonl, summary.json
# and plan PNGs.
runner: tamp_ll.experiments.solve
