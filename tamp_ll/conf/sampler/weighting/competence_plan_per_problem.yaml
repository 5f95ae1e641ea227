# competence_plan with its evidence fresh for every problem: the ledger merges after each
# problem (merge_every 1; with lifelong.workers=1, as household runs, it costs no parallelism),
# and a costly call's internal tries count against the plan outcome only when the problem
# ends, with every other call's plan credit (plan_cost_at: end). Under competence_plan a new
# operator's first ten problems are planned from the prior, while within each problem the
# hand-crafted base's rejections count against it at once and the learned components' plan
# evidence waits: household seed 1 gave the generic models 48% of unpacking_suitcase's
# first ten problems (4 solved) and 16% after.
defaults:
  - competence_plan
  - _self_
merge_every: 1
plan_cost_at: end
