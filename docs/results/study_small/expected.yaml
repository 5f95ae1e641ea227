# The offline study, small preset (issues 16 and 20): what is planned, by label x K x seeds.
# `python -m tamp_ll.analysis.results status docs/results/study_small` lists what remains.
jobs:
  - {labels: [uniform, specialized, generic, mixture, mixture@competence, cd_generic, cd_mixture, cd_mixture@competence], k: [50, 200], seeds: [0, 1, 2]}
  - {labels: [nsrt], k: [50], seeds: [0, 1, 2]}
  # K = 500 (issues 17 and 20): uniform and the single-domain learned samplers first
  - {labels: [uniform, specialized, generic, mixture], k: [500], seeds: [0]}
