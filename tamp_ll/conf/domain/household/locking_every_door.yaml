# @package _global_
# domain=household/locking_every_door: the family (conf/household_family/locking_every_door.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: locking_every_door
  - override /planner: household
