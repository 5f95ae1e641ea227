# @package _global_
# How fast sampling, training and planning are on this machine (books): uniform samples per
# second, learned us per candidate per k and batch size against the matmul floor, training
# steps per second, uniform vs mixture on one small bank trained here, and on one household
# family the mixture's candidate batch of 25 vs auto (drawn and used). Writes
# benchmark.json and benchmark.md. Settings: BenchmarkConfig in tamp_ll/config/schema.py;
# the mixture samples with the run's model.sampling_* (docs/performance.md).
runner: tamp_ll.experiments.benchmark
benchmark: {}
