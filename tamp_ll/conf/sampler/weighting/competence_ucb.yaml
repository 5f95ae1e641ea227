# competence with the upper-confidence rule instead of Thompson sampling (its own name).
defaults:
  - competence
  - _self_
rule: ucb
