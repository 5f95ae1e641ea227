# Fit models on the CPU (the default).
accelerator: cpu
devices: 1
precision: 32-true
