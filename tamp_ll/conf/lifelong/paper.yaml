# @package _global_
# The paper's 2D protocol: the five planar domains in an order shuffled by the seed, 500
# problems of each as one block, updates every 50 problems (10 per domain); B = 10,000,
# M = 100, N = 1 (planner=default); 1,000 epochs from scratch, 100 per replay update.
lifelong:
  domains: [books, cups, boxes, sticks, blocks]
  domain_order: shuffled
  problems_per_domain: 500
  update_every: 50
