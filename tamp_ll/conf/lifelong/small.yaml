# @package _global_
# A short version of the 2D protocol: 5 domains x 60 problems, updates every 20 problems
# (3 per domain), a third of the paper's epochs.
lifelong:
  domains: [books, cups, boxes, sticks, blocks]
  domain_order: shuffled
  problems_per_domain: 60
  update_every: 20
model:
  epochs: 300
  replay_epochs: 30
nsrt:
  regressor_epochs: 300
  classifier_epochs: 100
  replay_epochs: 30
