# @package _global_
# The lifelong stream (paper §5): domains in a seeded order, problems planned with the current
# samplers, models updated every lifelong.update_every problems by `strategy`. Presets:
# lifelong=paper (default) | small | demo | household. Settings and their defaults:
# LifelongConfig in tamp_ll/config/schema.py. Writes metrics.jsonl, cycles.jsonl,
# summary.json, lifelong.png (and forgetting.jsonl / forgetting.md with forgetting_eval).
defaults:
  - /lifelong: paper
  - override /sampler: mixture
runner: tamp_ll.experiments.lifelong

hydra:
  run:
    dir: outputs/lifelong/${hydra.runtime.choices.lifelong}/${now:%Y-%m-%d_%H-%M-%S}_${hydra.runtime.choices.sampler}_seed${seed}_${run_id:}
