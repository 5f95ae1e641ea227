title: The lifelong stream (`lifelong=small`)
command: |
  make lifelong-small             # uniform; mixture + replay / retrain / finetune (forgetting on); generic, specialized, nsrt + replay
  make lifelong-small-competence  # the outcome-aware mixtures, and their variants on seed 0
  make lifelong-small-scene       # mixture + replay under features=scene
  make results-collect STUDY=lifelong_small RESULTS_FROM=multirun/lifelong_small
about: >
  The five planar domains in a seeded order, `60` problems each, an update every `20`
  problems, `300` epochs for a new model and `30` per replay update, `B = 10,000`,
  `M = 100`. The headline is samples per attempted problem, a failure charged B; a ratio
  divides by uniform's on the same seeds only.
views:
  - title: The paper's methods
    kind: lifelong
    dirs: [docs/results/lifelong_small/uniform_seed*, docs/results/lifelong_small/mixture_replay_seed*,
           docs/results/lifelong_small/mixture_finetune_seed*, docs/results/lifelong_small/mixture_retrain_seed*,
           docs/results/lifelong_small/generic_replay_seed*, docs/results/lifelong_small/specialized_replay_seed*,
           docs/results/lifelong_small/nsrt_replay_seed*]
    figure: lifelong.png
    note: >
      The update strategies and the single-model baselines. The forgetting table comes from
      the finetune runs only: no replay or retrain run has the forgetting evaluation yet.
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_small]
    note: >
      The outcome-aware weightings (`sampler/weighting=competence*`) and the scene features
      beside the paper's methods; a method's seed count is in its row.
  - title: Every method, seed `0` only
    kind: lifelong
    dirs: [docs/results/lifelong_small]
    seeds: [0]
  - title: The outcome-aware mixtures against the paper's
    kind: lifelong
    dirs: [docs/results/lifelong_small/uniform_seed*, docs/results/lifelong_small/mixture_replay_seed*,
           docs/results/lifelong_small/mixture_competence_replay_seed*, docs/results/lifelong_small/mixture_competence_plan_replay_seed*,
           docs/results/lifelong_small/mixture_competence_next_replay_seed*]
    figure: competence.png
