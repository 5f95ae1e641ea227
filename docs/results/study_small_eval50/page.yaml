title: The offline study at the paper's `50` test problems per domain
command: |
  SAMPLERS='offline.eval_samplers=[uniform,specialized,generic,mixture,mixture@competence,cd_generic,cd_mixture,cd_mixture@competence]'
  python -m tamp_ll.run -m experiment=offline study=small seed=0,1,2 offline.num_train_problems=50 \
      offline.num_eval_problems=50 "$SAMPLERS" hydra.sweep.dir=multirun/study_small_eval50/k50
  python -m tamp_ll.run -m experiment=offline study=small seed=0,1,2 offline.num_train_problems=500 \
      offline.num_eval_problems=50 "$SAMPLERS" hydra.sweep.dir=multirun/study_small_eval50/k500
  python -m tamp_ll.run -m experiment=offline study=small seed=0,1,2 offline.num_train_problems=50,500 \
      offline.num_eval_problems=50 'offline.eval_samplers=[nsrt]' hydra.sweep.dir=multirun/study_small_eval50/nsrt
  python -m tamp_ll.analysis.results collect multirun/study_small_eval50 docs/results/study_small_eval50
about: >
  The paper's offline study on the planar suite: each trial collects `K` uniform-solved
  demonstrations per domain, fits every sampler, and plans the same test problems with each.
  The paper's own numbers (its Tables `B.1-B.2`) sit beside ours. Cells differ in their trial
  counts: each table says them.
views:
  - title: Every sampler
    kind: offline
    dirs: [docs/results/study_small_eval50]
    figure: samples_vs_K.png
