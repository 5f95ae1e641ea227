# Primary config. Pick groups on the command line, e.g.
#   python -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0
# Typed schema and defaults: tamp_ll/config/schema.py (planner, model, nsrt, trainer
# and each experiment's section are dataclasses there); `--cfg job` prints the whole config.
defaults:
  - run_schema
  - planner: default   # before domain: a domain config may switch the budgets (household)
  - features: operator  # sampler features; planar domain configs read ${features}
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
  help:
    # --help: the experiments (each described by its config's header comment) and the
    # groups a user picks from (tamp_ll/config/help.py; internal groups are left out).
    app_name: python -m tamp_ll.run
    header: |
      ${hydra.help.app_name} experiment=<name> [group=option ...] [key=value ...]
      Plans task-and-motion problems with SeSamE and learns diffusion samplers from the plans
      (README.md; docs/architecture.md). Bad input: one line on stderr, exit code 2.
    footer: |
      --cfg job prints a run's whole config; -m sweeps (multirun); --hydra-help: Hydra's flags.
    template: |
      ${hydra.help.header}
      == Experiments (experiment=<name>) ==
      ${tamp_ll_experiments:}

      == Configuration groups (group=option) ==
      ${tamp_ll_groups:}

      == Config (defaults: experiment=solve) ==
      Override anything in the config (foo.bar=value)

      $CONFIG

      ${hydra.help.footer}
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
        exclude_keys: [hydra.run.dir, hydra.sweep.dir, progress, aux_norm.cache_dir]
