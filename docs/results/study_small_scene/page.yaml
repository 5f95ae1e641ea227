title: The offline study under the scene features (`features=scene`)
command: |
  SAMPLERS='offline.eval_samplers=[uniform,specialized,generic,mixture,mixture@competence,cd_generic,cd_mixture,cd_mixture@competence]'
  for K in 50 200; do
  python -m tamp_ll.run -m experiment=offline study=small seed=0 offline.num_train_problems=$K features=scene \
      "$SAMPLERS" hydra.sweep.dir=multirun/study_small_scene/k$K
  done
  python -m tamp_ll.run -m experiment=offline study=small seed=0 offline.num_train_problems=500 features=scene \
      'offline.eval_samplers=[uniform,specialized,generic,mixture]' hydra.sweep.dir=multirun/study_small_scene/k500
  python -m tamp_ll.analysis.results collect multirun/study_small_scene docs/results/study_small_scene
about: >
  Every sampler of the offline study under `features=scene`, one trial, beside the operator
  features of the same trial in `study_small`.
views:
  - title: Scene features beside the operator features
    kind: offline
    dirs: [docs/results/study_small, docs/results/study_small_scene]
    figure: samples_vs_K.png
