# @package _global_
# The mixture-weighting ablations (paper Fig. 6) on the cross-domain mixture: K = 50 and 200,
# 3 trials, 20 test problems per domain. `@proportional` and `@classifier` are fitted on the
# `@uniform` run of the same problems; `@best_of_5` lets each component's best-scored of 5
# candidates stand for it.
#   python -m tamp_ll.run -m experiment=offline study=ablations
defaults:
  - override /domain: suite_2d
  - override /hydra/launcher: joblib
offline:
  num_eval_problems: 20
  eval_samplers:
    - cd_mixture
    - cd_mixture@uniform
    - cd_mixture@distance
    - cd_mixture@reconstruction
    - cd_mixture@proportional
    - cd_mixture@classifier
    - cd_mixture@best_of_5
  max_other_records: 100
progress: false
hydra:
  launcher:
    n_jobs: 2
  sweeper:
    params:
      offline.num_train_problems: 50,200
      seed: 0,1,2
