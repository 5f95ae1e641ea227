# suite_2d: the five planar domains as one domain (shared NavigateTo / Pick / Place).
# Each member keeps its own calibrated config file (conf/domain/<member>.yaml), composed here.
# `active`: a member name, or `mixed` for a uniformly random member per problem.
defaults:
  - /domain@members.books: books
  - /domain@members.cups: cups
  - /domain@members.boxes: boxes
  - /domain@members.sticks: sticks
  - /domain@members.blocks: blocks
  - _self_

_target_: tamp_ll.domains.planar.suite.PlanarSuite
active: mixed
features: ${features}  # the `features` config group (conf/features/)
