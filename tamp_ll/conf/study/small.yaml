# @package _global_
# The offline K-problem study, small: K = 50 and 200 problems per planar domain, 3 trials
# (seeds), 20 test problems per domain; two jobs at a time. Run it as a multirun:
#   python -m tamp_ll.run -m experiment=offline study=small
#   python -m tamp_ll.analysis.offline_study <the sweep dir>
defaults:
  - override /domain: suite_2d
  - override /hydra/launcher: joblib
offline:
  num_eval_problems: 20
  eval_samplers: [uniform, nsrt, specialized, generic, mixture, cd_generic, cd_mixture]
  max_other_records: 100
progress: false
hydra:
  launcher:
    n_jobs: 2
  sweeper:
    params:
      offline.num_train_problems: 50,200
      seed: 0,1,2
