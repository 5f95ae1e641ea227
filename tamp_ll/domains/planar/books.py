"""Books: pick scattered books and pack them all onto a shelf."""

from __future__ import annotations

from collections.abc import Sequence

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Type
from tamp_ll.domains.planar.features import FeatureSpec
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
        num_objects: Sequence[int],
        object_width: Sequence[float],
        object_length: Sequence[float],
        container_width: Sequence[float],
        container_length: Sequence[float],
        object_gap: float,
        num_obstacles: int,
        obstacle_size: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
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
            features=features,
        )
