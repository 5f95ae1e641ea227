# competence whose evidence about a model is halved (decay: 0.5) when a lifelong update
# changes that model (issue 16's reset / decay / keep question; its own name, so tables
# label it apart).
defaults:
  - competence
  - _self_
at_update: decay
