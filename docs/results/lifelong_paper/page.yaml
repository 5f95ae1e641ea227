title: The paper's protocol end to end (`lifelong=paper`)
command: |
  make lifelong-paper PAPER_SEEDS=0,1      # uniform, then mixture + replay, lifelong.workers=2
  make lifelong-paper-per-domain PAPER_SEEDS=0,1   # mixture + replay, lifelong.model_scope=domain
  make results-collect STUDY=lifelong_paper RESULTS_FROM=multirun/lifelong_paper
about: >
  The paper's planar protocol: the five domains, `2,500` problems, an update every `50`
  problems, `1,000` epochs for a new model and `100` per replay update. The outcome-aware
  mixture crediting the returned plan (`sampler/weighting=competence_plan`) runs beside the
  paper's geometric mixture.
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_paper]
    figure: lifelong.png
  - title: Models per domain against the paper's sharing (issue `32`)
    kind: lifelong
    dirs: [docs/results/lifelong_paper/uniform_seed*, docs/results/lifelong_paper/mixture_replay_seed*,
           docs/results/lifelong_paper/mixture_replay__per-domain_models__seed*]
    figure: per_domain.png
    note: >
      `lifelong.model_scope=domain` gives every domain its own generic models (per controller
      and domain, as the offline study's single-domain samplers): a domain's block never reads
      or changes another domain's models, and a new domain starts from uniform alone. The
      paper's mixture + replay shares one generic model per controller across the stream,
      replaying every earlier domain's data into it and keeping the input ranges of its first
      fit. The per-domain runs ran at a later commit, both at once on one core each (the
      others one at a time with `lifelong.workers=2`), so wall clock and training seconds do
      not compare; gradient steps and samples do (the shared `lifelong=small` runs, rerun at
      that commit, gave the same samples for every problem).
  - title: "`bf16-mixed` fits at the paper's protocol, seed `0` (issue `33`)"
    kind: lifelong
    dirs: [docs/results/lifelong_paper/uniform_seed*, docs/results/lifelong_paper/mixture_replay_seed*,
           docs/results/lifelong_paper/mixture_replay__bf16-mixed__seed*]
    seeds: [0]
    note: >
      `trainer.precision=bf16-mixed` (`bf16` autocast of the forward pass) against the
      default `32-true`, mixture + replay with `lifelong.workers=2`, the same seed. The
      `bf16-mixed` run ran alone on the machine but for about two minutes of one core's
      tests, at a later commit; its end-to-end wall clock is its summary's `wall_time_s`.
      The `32-true` run's wall clock and training seconds are from an older commit and do
      not compare; gradient steps and samples do.
  - title: "The `bf16-mixed` run's wall clock (seconds)"
    kind: include
    command: python -m tamp_ll.run experiment=lifelong lifelong=paper lifelong.workers=2 seed=0 sampler=mixture strategy=replay trainer.precision=bf16-mixed
    files: [mixture_replay__bf16-mixed__seed0_8d9483f2/summary.json]
    keys: [wall_time_s, planning_wall_s, total_train_s]
  - title: "Replay with every row weighted the same, seed `0` (issue `32`)"
    kind: lifelong
    dirs: [docs/results/lifelong_paper/uniform_seed*, docs/results/lifelong_paper/mixture_replay__bf16-mixed__seed*,
           docs/results/lifelong_paper/mixture_replay__bf16-mixed__replay_by_rows__seed*]
    seeds: [0]
    figure: replay_rows.png
    note: >
      The paper's replay sums the mean losses of one old and one new minibatch `1:1`, so at a
      domain's later updates its newest cycle's rows outweigh each older row by the ratio of
      the two sets' sizes. `strategy.replay_weighting=rows` takes the same rows as one
      minibatch, every row weighted the same, with the same gradient steps. Both runs fit
      under `trainer.precision=bf16-mixed` with `lifelong.workers=2`, on the same seed, at
      later commits than the other rows; the replay-by-rows run shared the machine with a
      test suite for part of its time, so its wall clock does not compare.
