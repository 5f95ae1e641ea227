title: The lifelong stream (`lifelong=small`)
command: |
  make lifelong-small             # uniform; mixture + replay / retrain / finetune (forgetting on); generic, specialized, nsrt + replay
  make lifelong-small-competence  # the outcome-aware mixtures, and their variants on seed 0
  make lifelong-small-scene       # mixture + replay under features=scene
  make lifelong-small-per-domain  # mixture + replay, no model shared across domains (lifelong.model_scope=domain)
  make lifelong-small-base-share  # mixture + replay, a fifth of the calls to the base sampler (sampler.base_share=0.2)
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
      the finetune runs of this study; replay and retrain with the forgetting evaluation, on
      the same seeds, are in [forgetting_control](../forgetting_control/README.md).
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
  - title: Models per domain against the paper's sharing (issue `32`)
    kind: lifelong
    dirs: [docs/results/lifelong_small/uniform_seed*, docs/results/lifelong_small/mixture_replay_seed*,
           docs/results/lifelong_small/mixture_replay__per-domain_models__seed*]
    figure: per_domain.png
    note: >
      `lifelong.model_scope=domain` gives every domain its own generic models (per controller
      and domain, as the offline study's single-domain samplers), so a domain's block never
      reads or changes another domain's models and a new domain starts from uniform alone.
      The paper's mixture + replay shares one generic model per controller across the stream.
      The per-domain runs ran at a later commit than the shared ones; the shared runs,
      rerun at that commit, gave the same samples for every problem of every seed.
  - title: An exploration share for the base sampler (issue `32`)
    kind: lifelong
    dirs: [docs/results/lifelong_small/uniform_seed*, docs/results/lifelong_small/mixture_replay_seed*,
           docs/results/lifelong_small/mixture_replay__base_share_0.2__seed*]
    figure: base_share.png
    note: >
      `sampler.base_share=0.2` gives a fifth of the mixture's calls to the base sampler
      (uniform) before any weighting, so that the learner's own plans keep uniform-sampled
      data and a domain where uniform is the cheapest keeps it (`make
      lifelong-small-base-share`). The paper's mixture + replay gives the base sampler only
      what the geometric weighting does. Where no model serves an operator, the share draws
      nothing, so before its first update every method plans as uniform does. The
      base-share runs ran at a later commit than the paper's; the study's committed jobs
      re-plan their prefixes identically at it (`make results-check`).
