# Primary config. Pick groups on the command line, e.g.
#   python -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0
# Typed schema and defaults: tamp_ll/config/schema.py (planner, model, nsrt, trainer
# and each experiment's section are dataclasses there); `--cfg job` prints the whole config.
defaults:
  - run_schema
  - planner: default   # before domain: a domain config may switch the budgets (household)
  - domain: books
  - sampler: uniform
  - strategy: replay
  - logger: none
  - model: diffusion
  - nsrt: default
  - trainer: cpu
  - _self_
  - experiment: solve
  - study: null       # presets of the offline study: study=small | paper | ablations

hydra:
  run:
    # Unique per run: a timestamp, the seed and a random run id.
    dir: outputs/${hydra.runtime.choices.experiment}/${hydra.runtime.choices.domain}/${now:%Y-%m-%d_%H-%M-%S}_seed${seed}_${run_id:}
  sweep:
    dir: multirun/${hydra.runtime.choices.experiment}/${now:%Y-%m-%d_%H-%M-%S}_${run_id:}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    name: run        # the log is run.log
    chdir: false
    config:
      override_dirname:
        exclude_keys: [hydra.run.dir, hydra.sweep.dir, progress]
