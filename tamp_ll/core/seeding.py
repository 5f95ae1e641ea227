"""One seed drives every random generator: problem streams and library seeds."""

from __future__ import annotations

import random

import numpy as np

MAX_SEED = 2**63 - 1


def problem_rngs(
    seed: int, index: int, stream: int = 0
) -> tuple[np.random.Generator, np.random.Generator]:
    """(task rng, planner rng) of problem `index` of a stream: same seed, same problems."""
    return (
        np.random.default_rng([seed, stream, index, 0]),
        np.random.default_rng([seed, stream, index, 1]),
    )


def seed_everything(seed: int, torch_threads: int | None = None, torch_too: bool = True) -> None:
    """Seed Python, NumPy and torch from one integer (and cap torch's intra-op threads).

    `torch_too=False` for a run that uses no network: importing torch costs seconds.
    """
    random.seed(seed)
    np.random.seed(seed % 2**32)
    if not torch_too:
        return
    import torch

    torch.manual_seed(seed)
    if torch_threads:
        # The reverse process is a chain of tiny matrix products: extra threads only add
        # synchronization, and they fight parallel jobs for the cores. Fitted weights can
        # differ in the last bits between thread counts, so the same metrics need the same
        # torch_threads as well as the same seed.
        torch.set_num_threads(int(torch_threads))
