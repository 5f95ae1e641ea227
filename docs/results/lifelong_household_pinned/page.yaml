title: Household lifelong stream on the pinned hash seed
command: |
  PYTHONHASHSEED=0 make lifelong-household HOUSEHOLD_SEEDS=0,1   # and the variants of expected.yaml
  make results-collect STUDY=lifelong_household_pinned RESULTS_FROM=multirun/lifelong_household
about: >
  The household stream with the hash seed pinned (every run since), the hand-crafted samplers
  against mixture + replay under the paper's weighting, the outcome-aware weightings and the
  scene features, at `300` / `30` epochs. Under `features=scene` on household, NavigateTo's
  params are target-frame and the pre-check is on: the scene rows credit three changes at once.
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_household_pinned]
    figure: lifelong.png
