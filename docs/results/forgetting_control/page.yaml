title: Forgetting, with its controls (`lifelong=small`, `lifelong.forgetting_eval=true`)
command: |
  python -m tamp_ll.run -m experiment=lifelong lifelong=small progress=false seed=0,1,2 sampler=mixture \
      strategy=replay,retrain lifelong.forgetting_eval=true hydra.sweep.dir=multirun/forgetting_control
  make results-collect STUDY=forgetting_control RESULTS_FROM=multirun/forgetting_control
  # the finetune jobs are lifelong_small's (collected from docs/results/lifelong_small/mixture_finetune_seed*)
about: >
  After each domain's block, held-out problems of every domain seen so far are planned again
  with the current samplers; "old domains" are every domain but the last of the order. The
  finetune runs of `lifelong_small` had this evaluation on; replay and retrain ran it here on
  the same seeds, so the rise on old domains can be read against its controls.
views:
  - title: The three update strategies
    kind: lifelong
    dirs: [docs/results/forgetting_control]
    note: Every strategy ran seeds `0-2`.
