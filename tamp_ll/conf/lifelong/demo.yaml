# @package _global_
# `make run`: a few minutes of the stream on two planar domains (mixture + replay by default).
lifelong:
  domains: [books, boxes]
  domain_order: fixed
  problems_per_domain: 30
  update_every: 10
model:
  epochs: 200
  replay_epochs: 20
nsrt:
  regressor_epochs: 200
  classifier_epochs: 60
  replay_epochs: 20
