"""Books: pick scattered books and pack them all onto a shelf."""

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

BOOK = Type("book", RECT_FEATURES, MOVABLE)
SHELF = Type("shelf", RECT_FEATURES, CONTAINER)


class BooksDomain(PlanarDomain):
    """4-5 books onto one shelf; the books must be packed so that later ones still fit."""

    name = "books"
    object_types = (BOOK,)
    container_types = (SHELF,)

    def __init__(
        self,
        num_objects: Sequence[int] = (4, 5),
        object_width: Sequence[float] = (0.5, 1.0),
        object_length: Sequence[float] = (1.0, 1.5),
        container_width: Sequence[float] = (2.0, 5.0),
        container_length: Sequence[float] = (5.0, 10.0),
        object_gap: float = 0.5,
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

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Shelf anywhere in the room, books scattered on the free floor."""
        shelf = Object("shelf", SHELF)
        shelf_vec = self.place_rect(
            rng, self.container_width.sample(rng), self.container_length.sample(rng), []
        )
        if shelf_vec is None:
            return None
        occupied = [corners_of(shelf_vec)]
        books = {}
        count = sample_count(rng, self.num_objects)
        for i in range(count):
            vec = self.place_rect(
                rng,
                self.object_width.sample(rng),
                self.object_length.sample(rng),
                occupied,
                gap=self.object_gap,
            )
            if vec is None:
                return None
            books[Object(f"book{i}", BOOK)] = vec
            occupied.append(corners_of(vec))
        return self.finish_task(rng, books, {shelf: shelf_vec}, shelf)
