# @package _global_
# domain=household/organizing_file_cabinet: the family (conf/household_family/organizing_file_cabinet.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: organizing_file_cabinet
  - override /planner: household
