# competence combined with the paper's geometric weights: the mass above the floors is split
# by (sampled rate) x (geometric weight of the call's candidate) (its own name, so tables
# label it apart from competence).
defaults:
  - competence
  - _self_
combine_geometric: true
