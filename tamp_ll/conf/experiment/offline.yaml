# @package _global_
# Learn samplers from the plans of K uniform-solved problems, then plan fresh problems with
# each sampler on the same seeds. Writes dataset/, bank.pt, metrics_<sampler>.jsonl,
# summary.json, results.md and samplers.png.
runner: tamp_ll.experiments.offline.run
offline:
  num_train_problems: 200     # K: uniform-solved problems whose plans are the training data
  max_train_attempts: 2000    # give up collecting after this many problems
  num_eval_problems: 30
  eval_samplers: [uniform, nsrt, specialized, generic, mixture]
  include_failures: true      # keep failed samples (the NSRT classifier's negatives)
  bank_checkpoint: null       # evaluate an existing bank.pt instead of collecting and fitting
