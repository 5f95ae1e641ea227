"""A stand-in diffusion model whose candidates are known in advance."""

import numpy as np


class ScriptedModel:
    """Stands in for a diffusion model: hands out a script's values in order, cycling."""

    def __init__(self, values, aux_offset: float = 0.0) -> None:
        self.values = [np.atleast_1d(np.asarray(v, dtype=float)) for v in values]
        self.aux_offset, self.position, self.calls = aux_offset, 0, 0

    def draw_candidates(self, x, num, generator):
        """The DiffusionModel interface: the next `num` (params, predicted aux)."""
        self.calls += 1
        rows = [self.values[(self.position + i) % len(self.values)] for i in range(num)]
        self.position += num
        params = np.stack(rows)
        return params, params + self.aux_offset  # the toy domain's aux signal is the param
