# Fit models on one CUDA GPU (fails with a clear message where CUDA is missing).
accelerator: gpu
devices: 1
precision: 32-true
