# @package _global_
# domain=household/locking_every_window: the family (conf/household_family/locking_every_window.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: locking_every_window
  - override /planner: household
