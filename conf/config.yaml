# Primary config. Pick groups on the command line, e.g.
#   python -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0
defaults:
  - domain: books
  - sampler: uniform
  - planner: default
  - logger: none
  - _self_
  - experiment: solve

seed: 0            # drives every random generator of the run
num_problems: 20
render_plans: 1    # PNGs of the first N solved plans
progress: true     # tqdm progress bar

runner: ???        # set by the experiment config (dotted path of run(cfg, run_dir))

hydra:
  run:
    dir: outputs/${hydra.runtime.choices.experiment}/${hydra.runtime.choices.domain}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/${hydra.runtime.choices.experiment}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [seed, hydra.run.dir]
