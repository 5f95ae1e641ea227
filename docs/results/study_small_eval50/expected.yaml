# The offline study at the paper's 50 test problems per domain (issue 20): K = 50 and 500,
# 3 trials, every sampler (offline.num_eval_problems=50; NSRT in its own job per trial).
# `python -m tamp_ll.analysis.results status docs/results/study_small_eval50`
jobs:
  - {labels: [uniform, specialized, generic, mixture, mixture@competence, cd_generic, cd_mixture, cd_mixture@competence, nsrt], k: [50, 500], seeds: [0, 1, 2]}
