# Fit models on one CUDA GPU (fails with a clear message where CUDA is missing).
defaults:
  - cpu
  - _self_
accelerator: gpu
