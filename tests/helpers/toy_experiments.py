"""The toy domain as a config option, so that experiments run on it end to end in seconds.

`toy_search_path(folder)` writes `domain/toy.yaml` and `domain/toy_wide.yaml` (two toy
domains of 2 and 3 slots, for a lifelong stream) and `sampler/mixture_reuse.yaml` (the
mixture with `reuse_unchosen: true`) under `folder`, and returns the override that adds them.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from tamp_ll.core import GroundOperator, State, Task
from tests.helpers.toy_domain import ToyDomain

DOMAINS = {"toy": 2, "toy_wide": 3}  # config name -> slots
MIXTURE_REUSE = """defaults:
  - weighting: geometric
_target_: tamp_ll.samplers.mixture.MixtureSampler
checkpoint: null
base_sampler: auto
candidate_batch_size: null
training_scope: domain
reuse_unchosen: true
"""


class NamedToyDomain(ToyDomain):
    """The toy domain under a name of its own, with the distance label of the ablation."""

    def __init__(self, name: str = "toy", num_slots: int = 2, blocked: Sequence[int] = ()) -> None:
        super().__init__(num_slots, blocked)
        self.name = name

    def sample_task(self, rng: np.random.Generator) -> Task:
        """The toy task, named after this domain."""
        task = super().sample_task(rng)
        return Task(task.init, task.goal, self.name)

    def aux_distance(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> float:
        """How far the fill value is from the threshold a step needs (0.5)."""
        return abs(float(ground_op.controller.clip(params)[0]) - 0.5)


def toy_search_path(folder: Path) -> str:
    """Write the toy configs under `folder`; the `hydra.searchpath` override that finds them."""
    (folder / "domain").mkdir(parents=True, exist_ok=True)
    (folder / "sampler").mkdir(parents=True, exist_ok=True)
    for name, slots in DOMAINS.items():
        (folder / "domain" / f"{name}.yaml").write_text(
            f"_target_: {__name__}.NamedToyDomain\nname: {name}\nnum_slots: {slots}\n"
        )
    (folder / "sampler" / "mixture_reuse.yaml").write_text(MIXTURE_REUSE)
    return f"hydra.searchpath=[file://{folder}]"
