"""What every household family's generator shares: the room, clutter and the robot."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import CLUTTER
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    Range,
    Scene,
    as_count,
    as_range,
    flags_for,
    sample_count,
    sample_extents,
)
from tamp_ll.domains.household.world import HouseholdDomain

Extents = Sequence[Sequence[float]]  # [[low, high]] * 3 from a config


def as_extents(value: Extents) -> tuple[Range, Range, Range]:
    """Three [low, high] ranges (x, y, z sizes)."""
    ranges = tuple(as_range(v) for v in value)
    if len(ranges) != 3:
        raise ValueError(f"extents need three [low, high] ranges, got {len(ranges)}")
    return ranges  # type: ignore[return-value]


class HouseholdFamily(HouseholdDomain):
    """A family: a room of random size, optional clutter, a goal over its objects."""

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(settle_steps, features)
        self.room_width = as_range(room_width)
        self.room_length = as_range(room_length)
        self.num_clutter = as_count(num_clutter)
        self.clutter_extents = as_extents(clutter_extents)

    def new_scene(self, rng: np.random.Generator) -> Scene:
        """An empty room."""
        return Scene(rng, self.room_width.sample(rng), self.room_length.sample(rng))

    def extents(self, rng: np.random.Generator, ranges: Sequence[Range]) -> np.ndarray:
        """A size draw."""
        return sample_extents(rng, ranges)

    def add_clutter(self, scene: Scene, gap: float = 0.3) -> bool:
        """Boxes on the floor that no goal mentions (they block approaches)."""
        for i in range(sample_count(scene.rng, self.num_clutter)):
            obj = Object(f"clutter{i}", CLUTTER)
            extents = sample_extents(scene.rng, self.clutter_extents)
            if not scene.add_free(obj, extents, flags_for(CLUTTER), gap=gap):
                return False
        return True

    def finish(self, scene: Scene, goal: Sequence[GroundAtom]) -> Task | None:
        """Clutter, the robot, and the task (None when the layout does not fit)."""
        if not self.add_clutter(scene) or not scene.add_robot():
            return None
        return scene.task(goal, self.name)
