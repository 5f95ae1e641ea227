# @package _global_
# Paper Figs. 2-3 on domain=push or domain=lshape: label uniform params of the visualized
# step as valid / success, train one diffusion sampler on each set, compare on fresh problems.
# Settings: VisualizeConfig in tamp_ll/config/schema.py.
defaults:
  - override /domain: push
runner: tamp_ll.experiments.visualize
visualize: {}
