# The lifelong=household comparison (issues 16 and 18), 300 / 30 epochs for the mixtures.
jobs:
  - {labels: [handcrafted, mixture+replay, mixture@competence+replay], seeds: [0, 1]}
