# Issue 17: the feature groups side by side on books (offline, seed 0, 20 evaluation problems):
# the paper's operator features, scene with the k-nearest summary, scene with the
# container-occupancy summary (+features.summary=occupancy). README, "Scene features".
jobs:
  - {labels: [uniform, mixture, specialized, generic], k: [50, 200], seeds: [0]}
  - {labels: ["uniform [scene]", "mixture [scene]", "specialized [scene]", "generic [scene]"], k: [50, 200], seeds: [0]}
  - {labels: ["uniform [scene[summary=occupancy]]", "mixture [scene[summary=occupancy]]", "specialized [scene[summary=occupancy]]", "generic [scene[summary=occupancy]]"], k: [50, 200], seeds: [0]}
