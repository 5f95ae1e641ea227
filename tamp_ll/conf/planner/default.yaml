# SeSamE budgets (DESIGN.md §4); paper values for the 2D domains.
max_samples_total: 10000   # B: total sampler calls per problem (null = unbounded)
max_samples_per_step: 100  # M: samples at one step before backtracking
max_skeletons: 1           # N: skeletons tried in turn
task_planner: pyperplan    # pyperplan (GBF + hFF, in process) | fast_downward (lama-first)
