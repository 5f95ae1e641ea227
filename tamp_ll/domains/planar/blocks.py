"""Blocks: many small square blocks, each wholly inside a square bin."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.structs import Object, Task, Type
from tamp_ll.domains.planar.world import (
    CONTAINER,
    MOVABLE,
    RECT_FEATURES,
    PlanarDomain,
    as_count_range,
    as_range,
    corners_of,
    sample_count,
)

BLOCK = Type("block", RECT_FEATURES, MOVABLE)
BIN = Type("bin", RECT_FEATURES, CONTAINER)


class BlocksDomain(PlanarDomain):
    """9-10 small blocks into one square bin: long skeletons, easy steps."""

    name = "blocks"
    object_types = (BLOCK,)
    container_types = (BIN,)

    def __init__(
        self,
        num_objects: Sequence[int] = (9, 10),
        object_size: Sequence[float] = (0.25, 0.5),
        container_size: Sequence[float] = (4.0, 6.0),
        object_gap: float = 0.5,
        container_wall_gap: float = 0.0,
        num_obstacles: int = 0,
        obstacle_size: Sequence[float] = (0.5, 1.5),
    ) -> None:
        super().__init__(num_obstacles, obstacle_size)
        self.num_objects = as_count_range(num_objects)
        self.object_size = as_range(object_size)
        self.container_size = as_range(container_size)
        self.object_gap = float(object_gap)
        self.container_wall_gap = float(container_wall_gap)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Square bin anywhere in the room, blocks scattered on the free floor."""
        bin_ = Object("bin", BIN)
        side = self.container_size.sample(rng)
        bin_vec = self.place_rect(rng, side, side, [], wall_gap=self.container_wall_gap)
        if bin_vec is None:
            return None
        count = sample_count(rng, self.num_objects)
        blocks = self.scatter_movables(
            rng, BLOCK, count, self.object_size, None, [corners_of(bin_vec)], self.object_gap
        )
        if blocks is None:
            return None
        return self.finish_task(rng, blocks, {bin_: bin_vec}, bin_)
