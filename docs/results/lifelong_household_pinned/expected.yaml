# Household lifelong on the pinned hash seed (issues 17 and 20): operator against scene features.
jobs:
  - {labels: [handcrafted, mixture+replay, "mixture+replay [scene]"], seeds: [0, 1]}
