# @package _global_
# domain=household/polishing_furniture: the family (conf/household_family/polishing_furniture.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: polishing_furniture
  - override /planner: household
