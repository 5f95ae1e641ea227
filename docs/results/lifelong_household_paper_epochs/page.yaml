title: Household lifelong stream at the paper's epochs
command: |
  make lifelong-household-paper-epochs HOUSEHOLD_SEEDS=0,1
  make results-collect STUDY=lifelong_household_paper_epochs RESULTS_FROM=multirun/lifelong_household_paper_epochs
about: >
  The pinned household stream at `1,000` epochs from scratch and `100` per replay update (the
  config default): the paper's geometric mixture and the plan-credited mixture with the scene
  features, each with replay, against the hand-crafted samplers (whose jobs are the pinned
  study's: the hand-crafted sampler trains nothing).
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_household_paper_epochs]
    figure: lifelong.png
