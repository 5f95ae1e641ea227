# The lifelong=small comparison (issues 16, 17 and 20): what is planned, by label x seeds.
# `python -m tamp_ll.analysis.results status docs/results/lifelong_small` lists what remains.
jobs:
  - {labels: [uniform, mixture+replay, mixture@competence+replay], seeds: [0, 1, 2]}
  - {labels: [mixture@competence_plan+replay, mixture@competence_geometric+replay], seeds: [0]}
  - {labels: [mixture@competence_reset+replay, mixture@competence_decay+replay], seeds: [0]}
  - {labels: [mixture+finetune, mixture+retrain, generic+replay, specialized+replay, nsrt+replay], seeds: [0, 1, 2]}
  - {labels: ["mixture+replay [scene]"], seeds: [0, 1, 2]}
  - {labels: [mixture@competence_next+replay], seeds: [0, 1, 2]}
  - {labels: ["mixture+replay [per-domain models]"], seeds: [0, 1, 2]}
  - {labels: ["mixture+replay [base share 0.2]"], seeds: [0, 1, 2]}
