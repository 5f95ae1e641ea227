"""Sticks: long sticks must lie fully inside a container, so they must be aligned with it."""

from __future__ import annotations

from collections.abc import Sequence

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Type
from tamp_ll.domains.planar.features import FeatureSpec
from tamp_ll.domains.planar.world import CONTAINER, MOVABLE, RECT_FEATURES, ContainerDomain

STICK = Type("stick", RECT_FEATURES, MOVABLE)
STICK_CONTAINER = Type("stick_container", RECT_FEATURES, CONTAINER)


class SticksDomain(ContainerDomain):
    """2-3 long sticks into a container barely longer than they are."""

    name = "sticks"
    object_type = STICK
    container_type = STICK_CONTAINER

    def __init__(
        self,
        num_objects: Sequence[int],
        object_width: Sequence[float],
        object_length: Sequence[float],
        container_width: Sequence[float],
        container_length: Sequence[float],
        object_gap: float,
        container_wall_gap: float,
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
            container_wall_gap,
            num_obstacles,
            obstacle_size,
            features,
        )
