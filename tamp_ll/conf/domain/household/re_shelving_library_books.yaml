# @package _global_
# domain=household/re_shelving_library_books: the family (conf/household_family/re_shelving_library_books.yaml) with the
# household planner budgets (conf/planner/household.yaml).
defaults:
  - /household_family@domain: re_shelving_library_books
  - override /planner: household
