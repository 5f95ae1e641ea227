title: Feature groups side by side on books
command: |
  for K in 50 200; do for F in operator scene; do
  python -m tamp_ll.run experiment=offline domain=books offline.num_train_problems=$K offline.num_eval_problems=20 \
      'offline.eval_samplers=[uniform,mixture,specialized,generic]' features=$F seed=0
  done
  python -m tamp_ll.run experiment=offline domain=books offline.num_train_problems=$K offline.num_eval_problems=20 \
      'offline.eval_samplers=[uniform,mixture,specialized,generic]' features=scene +features.summary=occupancy seed=0
  done
about: >
  The paper's operator features, the scene features with the nearest-neighbour summary, and
  the scene features with the container-occupancy summary, on one domain, one trial.
views:
  - title: Every feature group
    kind: offline
    dirs: [docs/results/features_books]
