title: The paper's protocol end to end (`lifelong=paper`)
command: |
  make lifelong-paper PAPER_SEEDS=0,1      # uniform, then mixture + replay, lifelong.workers=2
  make results-collect STUDY=lifelong_paper RESULTS_FROM=multirun/lifelong_paper
about: >
  The paper's planar protocol: the five domains, `2,500` problems, an update every `50`
  problems, `1,000` epochs for a new model and `100` per replay update. The outcome-aware
  mixture crediting the returned plan (`sampler/weighting=competence_plan`) runs beside the
  paper's geometric mixture.
views:
  - title: Every method
    kind: lifelong
    dirs: [docs/results/lifelong_paper]
    figure: lifelong.png
