# SeSamE budgets of the household families (paper §5.2): B = 1,000, M = 10, N = 1.
defaults:
  - default
  - _self_
max_samples_total: 1000    # B: total samples per problem, internal hand-crafted tries included
max_samples_per_step: 10   # M: sampler calls at one step before backtracking
