# @package _global_
# domain=household/boxing_books_up_for_storage: the family (conf/household_family/boxing_books_up_for_storage.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: boxing_books_up_for_storage
  - override /planner: household
