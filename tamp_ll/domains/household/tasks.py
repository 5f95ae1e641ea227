"""Household problem generation: a family's generator retried until its layout is valid.

The generators themselves live with their families (one module each), built from the
room, placement and robot helpers of scene.py and family.py.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tamp_ll.core.structs import Task

GENERATE_TRIES = 1000  # random layouts tried before a family gives up

# One attempt at a problem; None if the random layout was infeasible.
Generator = Callable[[np.random.Generator], Task | None]


def sample_valid_task(name: str, generate: Generator, rng: np.random.Generator) -> Task:
    """The first valid layout `generate` draws from `rng`."""
    for _ in range(GENERATE_TRIES):
        task = generate(rng)
        if task is not None:
            return task
    raise RuntimeError(f"{name}: could not generate a problem in {GENERATE_TRIES} tries")
