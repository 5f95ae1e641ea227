title: Re-executing a learned household lifelong run (issue `35`)
command: |
  PYTHONHASHSEED=0 python -m tamp_ll.run experiment=lifelong lifelong=household seed=0 sampler=mixture \
      strategy=replay model.epochs=300 model.replay_epochs=30 features=operator lifelong.workers=1 \
      progress=false hydra.run.dir=/tmp/hh_learned
  python -m tamp_ll.run experiment=verify verify.run_dir=/tmp/hh_learned hydra.run.dir=/tmp/hh_verify
about: >
  One lifelong run with the learned samplers under each household physics, then
  `experiment=verify` on it: every solved plan re-executed from its stored params in a fresh
  world, then `2 s` of free simulation, and the largest drift of any object. `after/` is the
  rest rule (`docs/household.md`, "At rest"); `before/` the same commands on the physics
  before it. Each folder holds the lifelong run's `summary.json` and `run.json` and verify's
  own `verify.json` and `verify.md`.
views:
  - title: After the rest rule
    kind: include
    command: python -m tamp_ll.run experiment=verify verify.run_dir=<the lifelong run>
    files: [after/verify.md]
    tables: 1
    note: The per-plan table is in `after/verify.md`.
  - title: Before it
    kind: include
    command: python -m tamp_ll.run experiment=verify verify.run_dir=<the lifelong run>
    files: [before/verify.md]
    tables: 1
    note: The per-plan table is in `before/verify.md`.
  - title: The lifelong runs, before and after
    kind: include
    command: PYTHONHASHSEED=0 python -m tamp_ll.run experiment=lifelong lifelong=household seed=0 sampler=mixture ...
    note: Each lifelong run's own `summary.json`, under the physics before the rest rule and after it.
    files: [before/summary.json, after/summary.json]
    keys: [num_problems, num_solved, total_samples, mean_samples_per_attempted]
  - title: Plans re-executed, before and after
    kind: include
    command: python -m tamp_ll.run experiment=verify verify.run_dir=<the lifelong run>
    note: Verify's own `verify.json` of each run, over every solved plan.
    files: [before/verify.json, after/verify.json]
    keys: [num_plans, num_reexecuted]
