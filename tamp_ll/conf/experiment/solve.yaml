# @package _global_
# Plan fresh problems with a fixed sampler; writes metrics.jsonl, summary.json, plan PNGs.
runner: tamp_ll.experiments.solve.run
