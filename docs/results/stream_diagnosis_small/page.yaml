title: Where the stream loses what its data allow (`lifelong=small`, issue `32`)
command: |
  # per seed S: the lifelong=small mixture + replay run of forgetting_control (its store and final bank), then
  python -m tamp_ll.run experiment=offline study=small seed=$S offline.num_train_problems=50 \
      offline.train_from=<its run dir> 'offline.eval_samplers=[specialized,generic,mixture]' \
      hydra.run.dir=multirun/stream_diagnosis_small/stream_data_$S
  python -m tamp_ll.run experiment=offline study=small seed=$S offline.num_train_problems=50 \
      offline.bank_checkpoint=<its run dir>/workspace/bank-0015.pt 'offline.eval_samplers=[specialized,generic,mixture]' \
      hydra.run.dir=multirun/stream_diagnosis_small/stream_bank_$S
  make results-collect STUDY=stream_diagnosis_small RESULTS_FROM=multirun/stream_diagnosis_small
about: >
  The same test problems of each domain (the offline study's evaluation problems of the seed)
  planned with three banks of the same seed. `K=50`: the offline study's own bank, fitted
  from scratch with the offline recipe on uniform-solved demonstrations (the rows without a
  suffix, from `study_small`); `[stream data]`: the same recipe on the records the lifelong
  stream stored for that domain (every problem of its block: the learner's own plans,
  partial plans and kept failures); `[given bank]`: the stream's own bank at the end of the
  stream (fitted from scratch at `300` epochs when a domain is new, then updated by replay at
  `30`). Data: `[stream data]` against the plain rows. Update schedule and the end of the
  stream: `[given bank]` against `[stream data]`. Choice: the mixture against its components
  within each row group.
views:
  - title: Three banks on the same test problems
    kind: offline
    dirs: [docs/results/stream_diagnosis_small, docs/results/study_small/offline_suite_2d_k50_seed*]
  - title: How much of the stream's loss each cause explains
    kind: stream_diagnosis
    k: 50
    method: mixture+replay
    dirs: [docs/results/stream_diagnosis_small, docs/results/study_small/offline_suite_2d_k50_seed*]
    stream: [docs/results/forgetting_control/mixture_replay_seed*, docs/results/lifelong_small/uniform_seed*]
    note: >
      Each ratio is on the trials every bank ran. The differences are in units of uniform's
      samples per attempted problem; a positive one is a loss.
