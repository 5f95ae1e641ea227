# @package _global_
# Lifelong learning over the ten household families (paper §5.2): 96 problems per family,
# updates every 48, family order shuffled by the seed; B = 1,000, M = 10 (planner=household);
# the hand-crafted samplers are the base sampler (sampler.base_sampler=auto picks them).
defaults:
  - override /planner: household
lifelong:
  domains:
    - household/boxing_books_up_for_storage
    - household/collecting_aluminum_cans
    - household/locking_every_door
    - household/locking_every_window
    - household/organizing_file_cabinet
    - household/polishing_furniture
    - household/putting_leftovers_away
    - household/re_shelving_library_books
    - household/throwing_away_leftovers
    - household/unpacking_suitcase
  domain_order: shuffled
  problems_per_domain: 96
  update_every: 48
