# @package _global_
# Paper Figs. 2-3 on domain=push or domain=lshape: label uniform params of the visualized
# step as valid / success, train one diffusion sampler on each set, compare on fresh problems.
defaults:
  - override /domain: push
runner: tamp_ll.experiments.visualize.run
visualize:
  num_collect_problems: 200        # problems whose uniform samples form the two datasets
  samples_per_collect_problem: 25
  num_eval_problems: 50            # fresh problems for the executed rates
  samples_per_eval_problem: 20
  mmd_bandwidth: 0.1               # RBF kernel on params scaled to [0, 1]
  mmd_max_points: 1500
  plot_max_points: 1500
