# Primary config. Pick groups on the command line, e.g.
#   python -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0
defaults:
  - planner: default
  - domain: books
  - sampler: uniform
  - logger: none
  - model: diffusion
  - nsrt: default
  - trainer: cpu
  - _self_
  - experiment: solve

seed: 0            # drives every random generator of the run
torch_threads: 1   # torch intra-op threads (tiny networks: 1 is fastest; null = torch default)
num_problems: 20
render_plans: 1    # PNGs of the first N solved plans
progress: true     # tqdm progress bar

# Aux-signal normalization n_d (estimated by simulation, cached per domain set and seed).
aux_norm:
  num_problems: 20
  states_per_problem: 50
  params_per_state: 4
  num_pairs: 20000
  max_samples_total: 2000
  cache_dir: ${hydra:runtime.cwd}/outputs/cache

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
