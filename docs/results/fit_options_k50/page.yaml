title: Fit options side by side at `K = 50` (issue `33`)
command: |
  python -m tamp_ll.run -m experiment=offline study=small offline.num_train_problems=50 seed=0,1,2 \
      'offline.eval_samplers=[specialized,generic,mixture]' trainer.precision=bf16-mixed trainer.loop=plain
  python -m tamp_ll.run -m experiment=offline study=small offline.num_train_problems=50 seed=0,1,2 \
      'offline.eval_samplers=[specialized,generic,mixture]' model.holdout_fraction=0.1 model.early_stopping_patience=50
  make results-collect STUDY=fit_options_k50 RESULTS_FROM=multirun/<the sweep dirs>
about: >
  The offline study's `K = 50` trials again, on the same demonstrations (the uniform
  collection is seeded per problem: each domain's solved and attempted counts equal the
  committed trials') and the same evaluation problems, with the fits changed. The plain rows
  are the committed `study_small` trials (`fp32`, every epoch: the paper's protocol).
  `[bf16-mixed]`: `bf16` autocast of the forward pass (Lightning's plugin; the plain loop
  honours it bit for bit). `[holdout ..., early stopping ...]`: a tenth of each fit's rows
  held out by their stable ids, and a fit stopped once that many epochs bring no better
  held-out loss, keeping its best epoch's weights (it also trains on a tenth fewer rows).
  Fit seconds are each job's own; the committed `fp32` trials ran at another time and load, so
  the controlled speed ratio of the two precisions is the training benchmark's
  (`docs/results/speed_issue33`).
views:
  - title: Samples per attempted problem, each fit option beside the paper's fits
    kind: offline
    dirs: [docs/results/fit_options_k50, docs/results/study_small/offline_suite_2d_k50_seed*]
  - title: Fit seconds of the `bf16-mixed` trials
    kind: include
    command: python -m tamp_ll.run -m experiment=offline study=small ... trainer.precision=bf16-mixed trainer.loop=plain
    files: [offline_suite_2d_k50_bf16-mixed_seed0_2d8c0b03/summary.json, offline_suite_2d_k50_bf16-mixed_seed1_f4229f27/summary.json, offline_suite_2d_k50_bf16-mixed_seed2_cf4283c3/summary.json]
    keys: [fit_wall_s, train.books.fit_s, train.cups.fit_s, train.boxes.fit_s, train.sticks.fit_s, train.blocks.fit_s]
  - title: Fit seconds of the `fp32` trials (committed, another time and load)
    kind: include
    command: python -m tamp_ll.run -m experiment=offline study=small
    files: [../study_small/offline_suite_2d_k50_seed0_e914e43e/summary.json, ../study_small/offline_suite_2d_k50_seed1_2bdbb34a/summary.json, ../study_small/offline_suite_2d_k50_seed2_4c1b066e/summary.json]
    keys: [train.books.fit_s, train.cups.fit_s, train.boxes.fit_s, train.sticks.fit_s, train.blocks.fit_s, train.cross_domain.fit_s]
  - title: Fit seconds and held-out losses of the early-stopping trials
    kind: include
    command: python -m tamp_ll.run -m experiment=offline study=small ... model.holdout_fraction=0.1 model.early_stopping_patience=50
    note: >
      These trials ran two at a time, after the `bf16-mixed` ones and with their cache of
      demonstrations; each fit's first, final and best held-out loss is in its `summary.json`
      (`train.<domain>.losses`).
    files: [offline_suite_2d_k50_holdout_0.1_early_stopping_50_seed0_b13235b1/summary.json, offline_suite_2d_k50_holdout_0.1_early_stopping_50_seed1_10734093/summary.json, offline_suite_2d_k50_holdout_0.1_early_stopping_50_seed2_530797b7/summary.json]
    keys: [fit_wall_s, train.books.fit_s, train.cups.fit_s, train.boxes.fit_s, train.sticks.fit_s, train.blocks.fit_s]

