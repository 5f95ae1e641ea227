# lifelong=household at the paper's epochs (1,000 from scratch, 100 per replay update; issue 20),
# on the pinned hash seed: hand-crafted against the paper's geometric mixture and the best
# household mixture at 300 / 30 (competence_plan + features=scene). The hand-crafted sampler
# trains nothing, so its jobs are lifelong_household_pinned's (the same job hashes, copied
# with `analysis.results collect`).
# `python -m tamp_ll.analysis.results status docs/results/lifelong_household_paper_epochs`
jobs:
  - {labels: [handcrafted, mixture+replay, "mixture@competence_plan+replay [scene]"], seeds: [0, 1]}
