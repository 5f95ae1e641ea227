# Household lifelong on the pinned hash seed (issues 16, 17 and 20): the hand-crafted samplers
# against mixture + replay with the paper's weighting, the outcome-aware one crediting the
# returned plan (competence_plan, and competence_plan_per_problem: evidence merged after every
# problem; competence_next: credited by the next step), the scene features, and
# competence_plan with scene; 300 / 30 epochs.
jobs:
  - {labels: [handcrafted, mixture+replay, "mixture+replay [scene]"], seeds: [0, 1]}
  - {labels: [mixture@competence_plan+replay], seeds: [0, 1]}
  - {labels: [mixture@competence_plan_per_problem+replay, "mixture@competence_plan+replay [scene]"], seeds: [0, 1]}
  - {labels: [mixture@competence_next+replay], seeds: [0, 1]}
  - {labels: ["mixture+replay [scene[nav_params=world]] [no pre-check]", "mixture+replay [scene] [no pre-check]"], seeds: [0, 1]}
