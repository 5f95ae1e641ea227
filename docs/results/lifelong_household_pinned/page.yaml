title: Household lifelong stream on the pinned hash seed
command: |
  PYTHONHASHSEED=0 make lifelong-household HOUSEHOLD_SEEDS=0,1   # and the variants of expected.yaml
  PYTHONHASHSEED=0 make lifelong-household-scene-split HOUSEHOLD_SEEDS=0,1   # its first two sweeps (the third is [scene])
  make results-collect STUDY=lifelong_household_pinned RESULTS_FROM=multirun/lifelong_household
about: >
  The household stream with the hash seed pinned (every run since), the hand-crafted samplers
  against mixture + replay under the paper's weighting, the outcome-aware weightings and the
  scene features, at `300` / `30` epochs. Under `features=scene` on household, NavigateTo's
  params are target-frame and the pre-check is on: the `[scene]` rows credit three changes at
  once, and the last section measures them apart.
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_household_pinned]
    figure: lifelong.png
  - title: The scene group's three changes apart (issue `34`)
    kind: lifelong
    dirs: [docs/results/lifelong_household_pinned/handcrafted_seed*,
           docs/results/lifelong_household_pinned/mixture_replay_seed*,
           docs/results/lifelong_household_pinned/mixture_replay__scene_nav_params_world____no_pre-check__seed*,
           docs/results/lifelong_household_pinned/mixture_replay__scene___no_pre-check__seed*,
           docs/results/lifelong_household_pinned/mixture_replay__scene__seed*]
    figure: scene_split.png
    note: >
      Mixture + replay on the same seeds, one change at a time: `mixture+replay` has the
      `operator` features (the paper's); `[scene[nav_params=world]] [no pre-check]` adds the
      scene features alone, NavigateTo's params kept in the world frame and no pre-check
      (`features=scene +features.nav_params=world sampler.proposal_precheck=false`);
      `[scene] [no pre-check]` also puts NavigateTo's params in the target's frame
      (`features=scene sampler.proposal_precheck=false`); `[scene]` adds the pre-check too
      (`features=scene`, the group as it was). The split rows ran at a later
      commit than the others; every committed job of this study re-plans its prefix
      identically at that commit (`make results-check`).
