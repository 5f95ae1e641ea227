title: Why the mixture does not beat its best component everywhere (`experiment=diagnose`)
command: |
  for D in books boxes; do for F in operator scene; do
  python -m tamp_ll.run experiment=offline domain=$D features=$F offline.num_train_problems=200 \
      hydra.run.dir=runs/${D}200_$F
  python -m tamp_ll.run experiment=diagnose domain=$D features=$F \
      diagnose.bank_checkpoint=runs/${D}200_$F/bank.pt diagnose.num_problems=30 diagnose.max_calls=20000 \
      hydra.run.dir=runs/${D}200_${F}_diagnose
  done; done
about: >
  The mixture plans test problems with a `K = 200` bank; at each probed sampler call every
  component is also probed: its candidate, its aux error, its weight, and whether the
  candidate would be valid; and, per component, how often a valid NavigateTo proposal leaves
  the next step feasible. Each table below is diagnose's own `diagnostics.md` of a committed
  run.
views:
  - title: Books, operator features
    kind: include
    command: python -m tamp_ll.run experiment=diagnose domain=books ...
    files: [books200_operator/diagnostics.md]
  - title: Books, scene features
    kind: include
    command: python -m tamp_ll.run experiment=diagnose domain=books features=scene ...
    files: [books200_scene/diagnostics.md]
  - title: Boxes, operator features
    kind: include
    command: python -m tamp_ll.run experiment=diagnose domain=boxes ...
    files: [boxes200_operator/diagnostics.md]
  - title: Boxes, scene features
    kind: include
    command: python -m tamp_ll.run experiment=diagnose domain=boxes features=scene ...
    files: [boxes200_scene/diagnostics.md]
