"""Books: pick scattered books and pack them all onto a shelf."""

from __future__ import annotations

from collections.abc import Sequence

from tamp_ll.core.structs import Type
from tamp_ll.domains.planar.world import CONTAINER, MOVABLE, RECT_FEATURES, ContainerDomain

BOOK = Type("book", RECT_FEATURES, MOVABLE)
SHELF = Type("shelf", RECT_FEATURES, CONTAINER)


class BooksDomain(ContainerDomain):
    """4-5 books onto one shelf; the books must be packed so that later ones still fit."""

    name = "books"
    object_type = BOOK
    container_type = SHELF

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
        super().__init__(
            num_objects,
            object_width,
            object_length,
            container_width,
            container_length,
            object_gap,
            container_wall_gap=0.0,
            num_obstacles=num_obstacles,
            obstacle_size=obstacle_size,
        )
