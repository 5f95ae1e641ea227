# Issue 17: the offline study (study=small) with every sampler under features=scene, beside
# docs/results/study_small (operator features). README, "Scene features".
# `python -m tamp_ll.analysis.results status docs/results/study_small_scene` lists what remains.
jobs:
  - {labels: ["uniform [scene]", "specialized [scene]", "generic [scene]", "mixture [scene]", "mixture@competence [scene]", "cd_generic [scene]", "cd_mixture [scene]", "cd_mixture@competence [scene]"], k: [50, 200], seeds: [0]}
  - {labels: ["uniform [scene]", "specialized [scene]", "generic [scene]", "mixture [scene]"], k: [500], seeds: [0]}
