# @package _global_
# The paper's offline study (its Tables B.1-B.2): K = 50, 500 and 5,000 problems per planar
# domain, 10 trials (seeds), 50 test problems per domain. Days of CPU time on 2 cores.
#   python -m tamp_ll.run -m experiment=offline study=paper
#   python -m tamp_ll.analysis.offline_study <the sweep dir>
defaults:
  - override /domain: suite_2d
  - override /hydra/launcher: joblib
offline:
  num_eval_problems: 50
  max_train_attempts: 20000
  eval_samplers: [uniform, nsrt, specialized, generic, mixture, cd_generic, cd_mixture]
  max_other_records: 100
progress: false
hydra:
  launcher:
    n_jobs: 2
  sweeper:
    params:
      offline.num_train_problems: 50,500,5000
      seed: range(10)
