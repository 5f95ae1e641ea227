title: The mixture-weighting ablations at `K = 50` (the paper's Fig. `6`)
command: |
  # the last step of `make study-small` (ABLATION_K=50), on its own:
  python -m tamp_ll.run -m experiment=offline study=ablations seed=0,1,2 offline.num_train_problems=50
  make results-collect STUDY=ablations_k50 RESULTS_FROM=multirun/ablations_k50
about: >
  The cross-domain mixture's component choice, each weighting on the same banks and the same
  evaluation problems: the offline study's `K = 50` trials (the same demonstrations, fitted
  with the same seeds, so the banks are the study's) and its test problems, `20` per domain.
  `cd_mixture` is the paper's inverse normalized aux error; `@uniform` picks a component at
  random; `@distance` and `@reconstruction` score another aux target; `@proportional` and
  `@classifier` are fitted on the `@uniform` run of the same problems; `@best_of_5` lets each
  component's best-scored of five candidates stand for it. This replaces an ablation table
  the README once typed by hand from a run that was never collected.
views:
  - title: Every weighting on the same banks and problems
    kind: offline
    dirs: [docs/results/ablations_k50]
    note: >
      Trial `2` ran at a later commit than trials `0-1`. The `cd_mixture` row is the study's
      own weighting on the study's banks and problems: its samples per attempted problem
      equal `study_small`'s on every trial, to the last digit
      (the store keeps the two apart: jobs at different commits).
