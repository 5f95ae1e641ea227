# @package _global_
# domain=household/unpacking_suitcase: the family (conf/household_family/unpacking_suitcase.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: unpacking_suitcase
  - override /planner: household
