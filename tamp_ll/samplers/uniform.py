"""The uniform sampler over a controller's parameter box."""

from __future__ import annotations

import numpy as np

from tamp_ll.core.interfaces import Sampler
from tamp_ll.core.structs import GroundOperator, State


class UniformSampler(Sampler):
    """Draws params uniformly from the controller's box."""

    source = "uniform"

    def sample(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str]:
        """Uniform draw; ignores the state."""
        controller = ground_op.controller
        return rng.uniform(controller.low_array, controller.high_array), self.source
