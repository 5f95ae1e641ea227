# @package _global_
# Learn samplers from the plans of K uniform-solved problems per domain, then plan fresh
# problems with each sampler in offline.eval_samplers on the same seeds. Writes bank.pt,
# metrics_<sampler>.jsonl, summary.json, results.md and samplers.png. Settings and their
# defaults: OfflineConfig in tamp_ll/config/schema.py.
runner: tamp_ll.experiments.offline
offline: {}
