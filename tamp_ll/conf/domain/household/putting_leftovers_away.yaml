# @package _global_
# domain=household/putting_leftovers_away: the family (conf/household_family/putting_leftovers_away.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: putting_leftovers_away
  - override /planner: household
