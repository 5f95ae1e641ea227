# The paper's 2D protocol end to end (issue 20): lifelong=paper, 2,500 problems, 50 updates,
# 1,000 / 100 epochs, lifelong.workers=2 (`make lifelong-paper`).
# `python -m tamp_ll.analysis.results status docs/results/lifelong_paper` lists what remains.
jobs:
  - {labels: [uniform, mixture+replay], seeds: [0, 1]}
  - {labels: [mixture@competence_plan+replay], seeds: [0, 1]}
  - {labels: ["mixture+replay [per-domain models]"], seeds: [0, 1]}
  - {labels: ["mixture+replay [bf16-mixed]", "mixture+replay [bf16-mixed, replay by rows]"], seeds: [0]}
