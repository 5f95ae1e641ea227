title: Speed measurements of issue `33`
command: |
  python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[training]'   # bench_training/, bench_training_logging/ (later)
  python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[household]'  # bench_household/ (in make bench)
  # fit_pool_before/ (the commit before the single fit pool) and fit_pool_after/, on warm caches:
  python -m tamp_ll.run experiment=offline study=small 'offline.eval_samplers=[mixture]' \
      offline.num_train_problems=50 offline.num_eval_problems=1 offline.workers=2 seed=0
about: >
  Generated files only. The training benchmark ran on the quiet machine; the two offline runs
  ran on warm demonstration and aux-norm caches, so their wall clock is the fits' (before:
  per-domain pools, each domain's `train.<domain>.fit_s` its pool's wall clock; after: one
  pool, `fit_wall_s`).
views:
  - title: Training steps per second, each loop
    kind: include
    command: python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[training]'
    files: [bench_training/benchmark.md]
  - title: The same, later, with the cost of a fit's per-epoch loss curve (issue `34`)
    kind: include
    command: python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[training]'
    note: >
      Run on the quiet machine. The last row compares a fit with its loss curve recorded
      and written to a CSV logger against one without: end to end (the best of five fits
      each, so the machine's noise shows in it), and the recording's and the writing's own
      work timed alone against the fit.
    files: [bench_training_logging/benchmark.md]
  - title: Offline fits, per-domain pools against one pool
    kind: include
    command: python -m tamp_ll.run experiment=offline study=small ... offline.workers=2 seed=0
    files: [fit_pool_before/summary.json]
    keys: [wall_time_s, train.books.fit_s, train.cups.fit_s, train.boxes.fit_s, train.sticks.fit_s, train.blocks.fit_s, train.cross_domain.fit_s]
  - title: After, one pool across domains
    kind: include
    command: python -m tamp_ll.run experiment=offline study=small ... offline.workers=2 seed=0
    files: [fit_pool_after/summary.json]
    keys: [wall_time_s, fit_wall_s]
  - title: Household draws sized to the budget, the candidate cache's used share
    kind: include
    command: python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[household]'
    note: >
      One household family's bank fitted here on hand-crafted demonstrations, then the
      hand-crafted samplers, the mixture at the bank's candidate batch and the mixture with
      `sampler.candidate_batch_size=auto` (the batch sized to the per-step budget) plan the
      same problems, timed interleaved; the run shared the machine with other jobs.
    files: [bench_household/benchmark.md]

