# @package _global_
# domain=household_suite: the ten household families as one domain (shared controllers and
# rules), with the household planner budgets. Each member keeps its calibrated config file
# (conf/household_family/<family>.yaml), composed here.
# `domain.active`: a family name, or `mixed` for a uniformly random family per problem.
defaults:
  - /household_family@domain.members.boxing_books_up_for_storage: boxing_books_up_for_storage
  - /household_family@domain.members.collecting_aluminum_cans: collecting_aluminum_cans
  - /household_family@domain.members.locking_every_door: locking_every_door
  - /household_family@domain.members.locking_every_window: locking_every_window
  - /household_family@domain.members.organizing_file_cabinet: organizing_file_cabinet
  - /household_family@domain.members.polishing_furniture: polishing_furniture
  - /household_family@domain.members.putting_leftovers_away: putting_leftovers_away
  - /household_family@domain.members.re_shelving_library_books: re_shelving_library_books
  - /household_family@domain.members.throwing_away_leftovers: throwing_away_leftovers
  - /household_family@domain.members.unpacking_suitcase: unpacking_suitcase
  - _self_
  - override /planner: household   # overrides come last in a defaults list

domain:
  _target_: tamp_ll.domains.household.suite.HouseholdSuite
  active: mixed
  settle_steps: 240  # the suite simulates every member's problems with its own client
  features: ${features}  # the `features` config group; every member reads it too
