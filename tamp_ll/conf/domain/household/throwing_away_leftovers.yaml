# @package _global_
# domain=household/throwing_away_leftovers: the family (conf/household_family/throwing_away_leftovers.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: throwing_away_leftovers
  - override /planner: household
