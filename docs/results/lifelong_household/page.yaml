title: Household lifelong stream (`lifelong=household`, unpinned hash seed)
command: |
  make lifelong-household HOUSEHOLD_SEEDS=0,1
  make results-collect STUDY=lifelong_household RESULTS_FROM=multirun/lifelong_household
about: >
  The ten household families, hand-crafted samplers against the learned mixture with replay,
  at `300` epochs from scratch and `30` per replay update. These jobs ran before the Python
  hash seed was pinned, so their skeletons differ from the pinned runs' (see
  `lifelong_household_pinned`); the results store refuses to mix the two.
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_household]
    figure: lifelong.png
