"""Sticks: long sticks must lie fully inside a container, so they must be aligned with it."""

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

STICK = Type("stick", RECT_FEATURES, MOVABLE)
STICK_CONTAINER = Type("stick_container", RECT_FEATURES, CONTAINER)


class SticksDomain(PlanarDomain):
    """2-3 long sticks into a container barely longer than they are."""

    name = "sticks"
    object_types = (STICK,)
    container_types = (STICK_CONTAINER,)

    def __init__(
        self,
        num_objects: Sequence[int] = (2, 3),
        object_width: Sequence[float] = (0.5, 0.6),
        object_length: Sequence[float] = (5.0, 5.5),
        container_width: Sequence[float] = (4.0, 5.0),
        container_length: Sequence[float] = (9.0, 10.0),
        object_gap: float = 1.0,
        container_wall_gap: float = 3.0,
        num_obstacles: int = 0,
        obstacle_size: Sequence[float] = (0.5, 1.5),
    ) -> None:
        super().__init__(num_obstacles, obstacle_size)
        self.num_objects = as_count_range(num_objects)
        self.object_width = as_range(object_width)
        self.object_length = as_range(object_length)
        self.container_width = as_range(container_width)
        self.container_length = as_range(container_length)
        self.object_gap = float(object_gap)
        self.container_wall_gap = float(container_wall_gap)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Container anywhere in the room, sticks scattered with random headings."""
        container = Object("stick_container", STICK_CONTAINER)
        container_vec = self.place_rect(
            rng,
            self.container_width.sample(rng),
            self.container_length.sample(rng),
            [],
            wall_gap=self.container_wall_gap,
        )
        if container_vec is None:
            return None
        count = sample_count(rng, self.num_objects)
        sticks = self.scatter_movables(
            rng,
            STICK,
            count,
            self.object_width,
            self.object_length,
            [corners_of(container_vec)],
            self.object_gap,
        )
        if sticks is None:
            return None
        return self.finish_task(rng, sticks, {container: container_vec}, container)
