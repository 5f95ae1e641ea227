# @package _global_
# domain=household/collecting_aluminum_cans: the family (conf/household_family/collecting_aluminum_cans.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: collecting_aluminum_cans
  - override /planner: household
