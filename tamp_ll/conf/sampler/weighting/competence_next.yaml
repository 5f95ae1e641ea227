# competence with the "next step passed" outcome: a passing call is credited as soon as the
# step after it passes from the state it made (or it completes the plan), and charged when
# that step uses up its M calls there. A bad NavigateTo base pose passes its own step and is
# credited under the pass outcome, while its failure shows only at the Grasp or Place after
# it; the plan outcome sees it only when the problem ends, and then charges every call.
defaults:
  - competence
  - _self_
outcome: next
