# competence with the "ended in the returned plan" outcome (its own name, so lifelong and
# offline tables label it apart from competence).
defaults:
  - competence
  - _self_
outcome: plan
