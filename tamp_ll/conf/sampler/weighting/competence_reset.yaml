# competence whose evidence about a model is reset when a lifelong update changes that model
# (issue 16's reset / decay / keep question; its own name, so tables label it apart).
defaults:
  - competence
  - _self_
at_update: reset
