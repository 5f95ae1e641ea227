"""Test-wide settings."""

import torch

# Tiny networks: one intra-op thread is fastest and keeps timings stable on 2 cores.
torch.set_num_threads(1)
